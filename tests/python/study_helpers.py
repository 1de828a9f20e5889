"""Shared helpers for tests of `goma serve` (the human study): start a server on a free loopback
port with a design written in a temporary folder, wait until it answers, call its JSON API, and
always stop it.

    with StudyServer.start(goma_bin, tmp_path, parts=[household_part(), overcooked_part()]) as srv:
        p = srv.new_participant()
        srv.get(f"/api/p/{p['token']}")
"""

from __future__ import annotations

import json
import socket
import subprocess
import time
import urllib.error
import urllib.request
from dataclasses import dataclass, field
from pathlib import Path
from types import TracebackType
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Type

# How long a server may take to answer after it starts (it opens and migrates its SQLite file).
START_TIMEOUT_S = 30.0
# How long it may take to stop after SIGTERM before it is killed.
STOP_TIMEOUT_S = 10.0
ADMIN_TOKEN = "study-test-admin-token"


def free_port() -> int:
    """A loopback port that was free a moment ago (bound to port 0, then closed). `goma serve
    --addr 127.0.0.1:0` would pick one itself and print it; these tests name theirs, so that the
    URL is known before the server answers."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def household_part(methods: Sequence[str] = ("goma",), scenarios: Sequence[str] = ()) -> Dict[str, Any]:
    """A household `[[part]]` of the design."""
    return {"domain": "household", "methods": list(methods), "scenarios": list(scenarios)}


def overcooked_part(methods: Sequence[str] = ("goma",), scenarios: Sequence[str] = ()) -> Dict[str, Any]:
    """An Overcooked `[[part]]` of the design (its scenarios are built-in level names)."""
    return {"domain": "overcooked", "methods": list(methods), "scenarios": list(scenarios)}


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)  # a JSON string is a valid TOML basic string
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"no TOML for {v!r}")


def design_toml(parts: Sequence[Mapping[str, Any]], seed: int = 0,
                translator: Optional[Mapping[str, Any]] = None) -> str:
    """The text of a `study.toml` with these parts and, when given, a `[translator]` (see
    docs/study.md)."""
    lines = [f"seed = {seed}", ""]
    for part in parts:
        lines.append("[[part]]")
        lines.extend(f"{k} = {_toml_value(v)}" for k, v in part.items())
        lines.append("")
    if translator is not None:
        lines.append("[translator]")
        lines.extend(f"{k} = {_toml_value(v)}" for k, v in translator.items())
        lines.append("")
    return "\n".join(lines)


class ApiError(Exception):
    """An HTTP answer with a 4xx/5xx status."""

    def __init__(self, status: int, body: Any) -> None:
        super().__init__(f"HTTP {status}: {body!r}")
        self.status = status
        self.body = body


@dataclass
class StudyServer:
    """A running `goma serve` (use `StudyServer.start`, as a context manager)."""

    proc: "subprocess.Popen[bytes]"
    base: str
    db: Path
    admin_token: str
    log: Path
    _log_file: Any = field(repr=False, default=None)

    @classmethod
    def start(
        cls,
        goma_bin: Path,
        folder: Path,
        parts: Optional[Sequence[Mapping[str, Any]]] = None,
        admin_token: str = ADMIN_TOKEN,
        seed: int = 0,
        db: Optional[Path] = None,
        timeout_s: float = START_TIMEOUT_S,
        translator: Optional[Mapping[str, Any]] = None,
    ) -> "StudyServer":
        """Start `goma serve` on a free loopback port, with its database (`study.sqlite` unless
        `db` is given) and, when `parts` are given, a `study.toml` in `folder`; return once it
        answers (at most `timeout_s`), else stop it and raise with its log."""
        db = db if db is not None else folder / "study.sqlite"
        cmd = [str(goma_bin), "serve", "--db", str(db), "--admin-token", admin_token]
        if parts is not None:
            config = folder / "study.toml"
            config.write_text(design_toml(parts, seed, translator))
            cmd += ["--config", str(config)]
        log = folder / "serve.log"
        last: Optional[BaseException] = None
        for _ in range(3):  # a port taken between free_port() and the bind: try another
            port = free_port()
            log_file = open(log, "ab")
            proc = subprocess.Popen(
                cmd + ["--addr", f"127.0.0.1:{port}"], stdout=log_file, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL
            )
            server = cls(proc, f"http://127.0.0.1:{port}", db, admin_token, log, log_file)
            try:
                server._wait_ready(timeout_s)
                return server
            except RuntimeError as e:
                last = e
                server.stop()
                if "address" not in log.read_text(errors="replace").lower():
                    raise
        raise RuntimeError(f"goma serve did not start: {last}")

    def _wait_ready(self, timeout_s: float) -> None:
        deadline = time.monotonic() + timeout_s
        while True:
            if self.proc.poll() is not None:
                raise RuntimeError(f"goma serve exited with {self.proc.returncode}:\n{self.log_text()}")
            try:
                self.admin_get("/api/admin/progress")
                return
            except (urllib.error.URLError, ConnectionError, OSError):
                pass
            if time.monotonic() > deadline:
                raise RuntimeError(f"goma serve did not answer within {timeout_s:.0f} s:\n{self.log_text()}")
            time.sleep(0.1)

    def log_text(self) -> str:
        """What the server printed so far."""
        try:
            return self.log.read_text(errors="replace")
        except OSError:
            return ""

    def stop(self) -> int:
        """Stop the server (SIGTERM, then SIGKILL after a while); its exit code."""
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(STOP_TIMEOUT_S)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(STOP_TIMEOUT_S)
        if self._log_file is not None:
            self._log_file.close()
            self._log_file = None
        return self.proc.returncode

    def __enter__(self) -> "StudyServer":
        return self

    def __exit__(
        self, exc_type: Optional[Type[BaseException]], exc: Optional[BaseException], tb: Optional[TracebackType]
    ) -> None:
        self.stop()

    # ---- the JSON API ------------------------------------------------------------------------

    def request(
        self, method: str, path: str, body: Any = None, headers: Optional[Mapping[str, str]] = None
    ) -> Tuple[int, Any]:
        """One request; (status, parsed JSON body or None). Raises only when nothing answers."""
        data = None if body is None else json.dumps(body).encode()
        h = dict(headers or {})
        if data is not None:
            h.setdefault("Content-Type", "application/json")
        req = urllib.request.Request(self.base + path, data=data, method=method, headers=h)
        try:
            with urllib.request.urlopen(req, timeout=30) as res:
                status: int = res.status
                raw: bytes = res.read()
        except urllib.error.HTTPError as e:
            status, raw = e.code, e.read()
            e.close()
        text = raw.decode(errors="replace")
        try:
            parsed: Any = json.loads(text) if text else None
        except ValueError:
            parsed = text
        return status, parsed

    def _ok(self, status: int, body: Any) -> Any:
        if status >= 400:
            raise ApiError(status, body)
        return body

    def admin_headers(self) -> Dict[str, str]:
        return {"Authorization": f"Bearer {self.admin_token}"}

    def admin_get(self, path: str) -> Any:
        return self._ok(*self.request("GET", path, headers=self.admin_headers()))

    def admin_post(self, path: str, body: Any = None) -> Any:
        return self._ok(*self.request("POST", path, {} if body is None else body, headers=self.admin_headers()))

    def new_participant(self) -> Dict[str, Any]:
        """`POST /api/admin/participants`: `{"token", "link"}` of a new participant."""
        p: Dict[str, Any] = self.admin_post("/api/admin/participants")
        return p

    def link(self, participant: Mapping[str, Any]) -> str:
        """The participant's page as an absolute URL on this server."""
        link = str(participant.get("link") or f"/p/{participant['token']}")
        if link.startswith("http://") or link.startswith("https://"):
            return link
        return self.base + (link if link.startswith("/") else "/" + link)

    def participant_get(self, token: str, path: str = "") -> Any:
        return self._ok(*self.request("GET", f"/api/p/{token}{path}"))

    def participant_post(self, token: str, csrf: str, path: str, body: Any) -> Tuple[int, Any]:
        return self.request("POST", f"/api/p/{token}{path}", body, headers={"X-Goma-Csrf": csrf})


def table_columns(conn: Any, table: str) -> List[str]:
    """The columns of a SQLite table (for assertions that name them)."""
    return [str(row[1]) for row in conn.execute(f"PRAGMA table_info({table})")]
