"""A load test of `goma serve` (the human study): scripted participants, one thread and one
keep-alive connection each, play their trials for a fixed time; then the server is stopped with
SIGTERM and its SQLite file is compared with what the server answered (no committed row lost, no
row stored for a refused request).

    python tests/python/study_load.py --goma target/release/goma --participants 50 --seconds 60 \
        [--think 0.5:1.5] [--config study.toml] [--json report.json]

It starts its own server (`--addr 127.0.0.1:0`, a temporary database, an admin token), bounded in
time and count, and stops by itself. Exit 0 when there were no errors and no lost rows, else 1.
Standard library only; the pieces (`Server`, `Client`, `Participant`) are shared with
`test_study_server.py`.
"""

from __future__ import annotations

import argparse
import http.client
import json
import os
import queue
import random
import re
import signal
import sqlite3
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any, Dict, List, Mapping, Optional, Sequence, Tuple

# How long `goma serve` may take to print its address.
START_TIMEOUT_S = 30.0
# How long it may take to exit after SIGTERM.
STOP_TIMEOUT_S = 30.0
# Every HTTP request's timeout.
HTTP_TIMEOUT_S = 30.0
ADMIN_TOKEN = "study-load-admin-token"

# Chat messages the templates understand (household: crates/goma-envs/src/household/phrase.rs)
# or may not (overcooked: the item may not be in the level; a 422 is counted as not understood).
HOUSEHOLD_CHATS = ("Help me with the plates", "Where is the plate?")
OVERCOOKED_CHATS = ("How far is your tomato?",)

LISTENING = re.compile(r"^listening on http://(\d+\.\d+\.\d+\.\d+):(\d+)\s*$")


class ServerError(RuntimeError):
    """`goma serve` did not start, or did not stop as it should."""


class Server:
    """A `goma serve` on 127.0.0.1 (a free port, `--addr 127.0.0.1:0`), its address read from the
    first line it prints. Always `close()` it (or use it as a context manager)."""

    def __init__(
        self,
        goma: Path,
        db: Path,
        log: Path,
        config: Optional[Path] = None,
        admin_token: str = ADMIN_TOKEN,
        extra: Sequence[str] = (),
        timeout_s: float = START_TIMEOUT_S,
    ) -> None:
        self.goma, self.db, self.log, self.config, self.admin_token = goma, db, log, config, admin_token
        cmd = [str(goma), "serve", "--db", str(db), "--addr", "127.0.0.1:0", "--admin-token", admin_token]
        if config is not None:
            cmd += ["--config", str(config)]
        cmd += list(extra)
        self.lines: "queue.Queue[Optional[str]]" = queue.Queue()
        self.stdout: List[str] = []
        self._log: IO[bytes] = open(log, "ab")
        self.proc: "subprocess.Popen[bytes]" = subprocess.Popen(
            cmd, stdout=subprocess.PIPE, stderr=self._log, stdin=subprocess.DEVNULL
        )
        self._reader = threading.Thread(target=self._read, name="serve-stdout", daemon=True)
        self._reader.start()
        try:
            first = self.lines.get(timeout=timeout_s)
        except queue.Empty:
            self.close()
            raise ServerError(f"goma serve printed nothing within {timeout_s:.0f} s:\n{self.log_text()}") from None
        m = LISTENING.match(first or "")
        if m is None:
            self.close()
            raise ServerError(f"goma serve's first line is {first!r}, not `listening on http://ADDR`:\n{self.log_text()}")
        self.first_line = first or ""
        self.host, self.port = m.group(1), int(m.group(2))

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for raw in self.proc.stdout:
            line = raw.decode(errors="replace").rstrip("\n")
            self.stdout.append(line)
            self.lines.put(line)
        self.lines.put(None)

    @property
    def base(self) -> str:
        return f"http://{self.host}:{self.port}"

    def log_text(self) -> str:
        """What the server wrote to stderr so far."""
        self._log.flush()
        try:
            return self.log.read_text(errors="replace")
        except OSError:
            return ""

    def client(self, timeout_s: float = HTTP_TIMEOUT_S, retry_stale: bool = False) -> "Client":
        return Client(self.host, self.port, timeout_s, retry_stale)

    def terminate(self, timeout_s: float = STOP_TIMEOUT_S) -> Tuple[Optional[int], float]:
        """SIGTERM, and wait at most `timeout_s`: (exit code or None when it did not exit, seconds)."""
        start = time.monotonic()
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        try:
            code: Optional[int] = self.proc.wait(timeout_s)
        except subprocess.TimeoutExpired:
            code = None
        return code, time.monotonic() - start

    def kill9(self) -> None:
        """SIGKILL, and wait for it."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGKILL)
        self.proc.wait(STOP_TIMEOUT_S)

    def close(self) -> None:
        """Make sure the server is gone (SIGTERM, then SIGKILL) and release its pipes and log."""
        if self.proc.poll() is None:
            code, _ = self.terminate(10.0)
            if code is None:
                self.kill9()
        self._reader.join(5.0)
        if self.proc.stdout is not None:
            self.proc.stdout.close()
        self._log.close()

    def __enter__(self) -> "Server":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ---- the admin API ---------------------------------------------------------------------

    def admin(self) -> Dict[str, str]:
        return {"Authorization": f"Bearer {self.admin_token}"}

    def new_participant(self, client: Optional["Client"] = None) -> str:
        """`POST /api/admin/participants`: the new participant's token."""
        c = client or self.client()
        try:
            r = c.request("POST", "/api/admin/participants", {}, self.admin())
        finally:
            if client is None:
                c.close()
        if r.status != 200 or not isinstance(r.body, dict) or "token" not in r.body:
            raise ServerError(f"POST /api/admin/participants: {r.status} {r.text[:300]}")
        return str(r.body["token"])


@dataclass
class Response:
    status: int
    body: Any
    text: str
    seconds: float
    headers: Dict[str, str] = field(default_factory=dict)


class Client:
    """One keep-alive HTTP/1.1 connection (http.client), reopened after a failure. With
    `retry_stale`, a request that fails because the server had closed the kept-alive connection
    (a broken pipe or reset while sending, or no answer at all) is sent once more on a new one;
    without it (the load test), that is an error like any other."""

    def __init__(self, host: str, port: int, timeout_s: float = HTTP_TIMEOUT_S, retry_stale: bool = False) -> None:
        self.host, self.port, self.timeout_s, self.retry_stale = host, port, timeout_s, retry_stale
        self.conn = http.client.HTTPConnection(host, port, timeout=timeout_s)

    def close(self) -> None:
        self.conn.close()

    def request(
        self,
        method: str,
        path: str,
        body: Any = None,
        headers: Optional[Mapping[str, str]] = None,
        raw: Optional[bytes] = None,
    ) -> Response:
        """One request: JSON `body` (or `raw` bytes as is). Raises OSError / HTTPException when
        the connection fails (the connection is then reopened for the next request)."""
        h = dict(headers or {})
        data = raw
        if data is None and body is not None:
            data = json.dumps(body).encode()
            h.setdefault("Content-Type", "application/json")
        start = time.perf_counter()
        reused = self.conn.sock is not None
        try:
            self.conn.request(method, path, body=data, headers=h)
            res = self.conn.getresponse()
            payload = res.read()
        except (OSError, http.client.HTTPException) as e:
            self.conn.close()
            self.conn = http.client.HTTPConnection(self.host, self.port, timeout=self.timeout_s)
            stale = isinstance(e, (BrokenPipeError, ConnectionResetError, http.client.RemoteDisconnected))
            if not (self.retry_stale and reused and stale):
                raise
            start = time.perf_counter()
            self.conn.request(method, path, body=data, headers=h)
            res = self.conn.getresponse()
            payload = res.read()
        seconds = time.perf_counter() - start
        text = payload.decode(errors="replace")
        parsed: Any
        try:
            parsed = json.loads(text) if text else None
        except ValueError:
            parsed = None
        return Response(res.status, parsed, text, seconds, {k.lower(): v for k, v in res.getheaders()})


def household_action(view: Mapping[str, Any], rng: random.Random) -> str:
    return str(rng.choice([a["action"] for a in view["actions"]]))


def choose_action(state: Mapping[str, Any], rng: random.Random) -> str:
    """A random action among those the state's view offers."""
    view = state["view"]
    if state["domain"] == "household":
        return household_action(view, rng)
    return str(rng.choice(list(view["actions"])))


def chat_text(state: Mapping[str, Any], rng: random.Random) -> str:
    return rng.choice(HOUSEHOLD_CHATS if state["domain"] == "household" else OVERCOOKED_CHATS)


@dataclass
class Tally:
    """What one scripted participant did and was answered (merged into the report)."""

    latencies: Dict[str, List[float]] = field(default_factory=dict)
    errors: Counter[str] = field(default_factory=Counter)
    error_examples: List[str] = field(default_factory=list)
    steps: Counter[str] = field(default_factory=Counter)  # trial id -> steps answered 200
    chats: Counter[str] = field(default_factory=Counter)  # trial id -> chats answered 200
    ratings: Counter[str] = field(default_factory=Counter)  # trial id -> ratings answered 204
    not_understood: int = 0
    trials_done: int = 0

    def latency(self, kind: str, seconds: float) -> None:
        self.latencies.setdefault(kind, []).append(seconds)

    def error(self, what: str, detail: str) -> None:
        self.errors[what] += 1
        if len(self.error_examples) < 5:
            self.error_examples.append(f"{what}: {detail[:300]}")


class Participant:
    """A scripted participant: its token, connection and random choices."""

    def __init__(self, server: Server, token: str, seed: int, think: Tuple[float, float]) -> None:
        self.token, self.think = token, think
        self.client = server.client()
        self.rng = random.Random(seed)
        self.tally = Tally()
        self.csrf = ""

    def call(self, kind: str, method: str, path: str, body: Any = None) -> Optional[Response]:
        headers = {"X-Goma-Csrf": self.csrf} if method == "POST" else {}
        try:
            r = self.client.request(method, f"/api/p/{self.token}{path}", body, headers)
        except (OSError, http.client.HTTPException) as e:
            self.tally.error(f"{kind}:{type(e).__name__}", str(e))
            return None
        self.tally.latency(kind, r.seconds)
        return r

    def run(self, stop: threading.Event) -> None:
        try:
            self._run(stop)
        except Exception as e:  # a bug of this script or an answer of an unexpected shape
            self.tally.error(f"crash:{type(e).__name__}", repr(e))
        finally:
            self.client.close()

    def _run(self, stop: threading.Event) -> None:
        t = self.tally
        r = self.call("participant", "GET", "")
        if r is None or r.status != 200:
            if r is not None:
                t.error(f"participant:{r.status}", r.text)
            return
        self.csrf = r.body["csrf"]
        current: Optional[str] = r.body["current"]
        r = self.call("consent", "POST", "/consent", {})
        if r is None or r.status != 204:
            if r is not None:
                t.error(f"consent:{r.status}", r.text)
            return
        while not stop.is_set() and current is not None:
            r = self.call("state", "GET", f"/trial/{current}")
            if r is None or r.status != 200:
                if r is not None:
                    t.error(f"state:{r.status}", r.text)
                if stop.wait(0.5):
                    break
                continue
            state = r.body
            if state["done"]:
                if not state["rated"]:
                    ratings = {k: self.rng.randint(1, 7) for k in ("helpful", "understands", "useful", "too_much")}
                    r = self.call("rating", "POST", f"/trial/{current}/rating", ratings)
                    if r is not None and r.status == 204:
                        t.ratings[current] += 1
                        t.trials_done += 1
                    elif r is not None:
                        t.error(f"rating:{r.status}", r.text)
                r = self.call("participant", "GET", "")
                if r is None or r.status != 200:
                    if r is not None:
                        t.error(f"participant:{r.status}", r.text)
                    continue
                current = r.body["current"]
                continue
            if state["has_chat"] and self.rng.random() < 0.1:
                r = self.call("chat", "POST", f"/trial/{current}/chat", {"text": chat_text(state, self.rng)})
                if r is not None and r.status == 200:
                    t.chats[current] += 1
                elif r is not None and r.status == 422 and "I did not understand" in r.text:
                    t.not_understood += 1
                elif r is not None:
                    t.error(f"chat:{r.status}", r.text)
            action = choose_action(state, self.rng)
            r = self.call("step", "POST", f"/trial/{current}/step", {"t": state["t"], "action": action})
            if r is not None and r.status == 200:
                t.steps[current] += 1
                if r.body["t"] != state["t"] + 1:
                    t.error("step:t", f"after step {state['t']} the state's t is {r.body['t']}")
            elif r is not None:
                t.error(f"step:{r.status}", r.text)
            lo, hi = self.think
            if hi > 0 and stop.wait(self.rng.uniform(lo, hi)):
                break


def percentiles_ms(values: Sequence[float]) -> Dict[str, float]:
    """p50/p95/p99/max of `values` (seconds) in milliseconds."""
    if not values:
        return {"n": 0, "p50": 0.0, "p95": 0.0, "p99": 0.0, "max": 0.0}
    ms = sorted(v * 1e3 for v in values)
    if len(ms) == 1:
        q = [ms[0]] * 99
    else:
        q = statistics.quantiles(ms, n=100, method="inclusive")
    return {"n": len(ms), "p50": round(q[49], 2), "p95": round(q[94], 2), "p99": round(q[98], 2), "max": round(ms[-1], 2)}


def stored_counts(db: Path) -> Tuple[Counter[str], Counter[str], Counter[str], List[str]]:
    """Per trial (public id): rows of steps, participant messages, ratings; and the tables."""
    conn = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=10)
    try:
        steps = Counter({str(k): int(n) for k, n in conn.execute(
            "SELECT t.public_id, COUNT(*) FROM steps s JOIN trials t ON t.id = s.trial GROUP BY t.public_id")})
        messages = Counter({str(k): int(n) for k, n in conn.execute(
            "SELECT t.public_id, COUNT(*) FROM messages m JOIN trials t ON t.id = m.trial "
            "WHERE m.sender = 'participant' GROUP BY t.public_id")})
        ratings = Counter({str(k): int(n) for k, n in conn.execute(
            "SELECT t.public_id, COUNT(*) FROM ratings r JOIN trials t ON t.id = r.trial GROUP BY t.public_id")})
        tables = sorted(str(r[0]) for r in conn.execute("SELECT name FROM sqlite_master WHERE type = 'table'"))
    finally:
        conn.close()
    return steps, messages, ratings, tables


def compare(answered: Counter[str], stored: Counter[str]) -> Tuple[int, int]:
    """(rows answered but not stored, rows stored but not answered), summed over trials."""
    lost = sum(max(0, n - stored.get(k, 0)) for k, n in answered.items())
    extra = sum(max(0, n - answered.get(k, 0)) for k, n in stored.items())
    return lost, extra


def parse_think(text: str) -> Tuple[float, float]:
    try:
        lo, hi = (float(x) for x in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--think is LO:HI seconds, e.g. 0.5:1.5, not {text!r}") from None
    if not (0 <= lo <= hi <= 60):
        raise argparse.ArgumentTypeError(f"--think needs 0 <= LO <= HI <= 60, not {text!r}")
    return lo, hi


def run(
    goma: Path,
    participants: int = 50,
    seconds: float = 60.0,
    think: Tuple[float, float] = (0.5, 1.5),
    config: Optional[Path] = None,
    seed: int = 0,
    folder: Optional[Path] = None,
) -> Dict[str, Any]:
    """The load test; its report (a JSON-able dict)."""
    if not 1 <= participants <= 1000:
        raise ValueError("participants: 1 to 1000")
    if not 0 < seconds <= 3600:
        raise ValueError("seconds: more than 0, at most 3600")
    with tempfile.TemporaryDirectory(prefix="goma-study-load-") as tmp:
        work = folder or Path(tmp)
        db = work / "study.sqlite"
        server = Server(goma, db, work / "serve.log", config)
        server_exit: Optional[int] = None
        stop_seconds = 0.0
        hung = 0
        try:
            admin = server.client()
            try:
                tokens = [server.new_participant(admin) for _ in range(participants)]
            finally:
                admin.close()
            players = [Participant(server, tok, seed + i, think) for i, tok in enumerate(tokens)]
            stop = threading.Event()
            threads = [threading.Thread(target=p.run, args=(stop,), name=f"participant-{i}", daemon=True)
                       for i, p in enumerate(players)]
            start = time.monotonic()
            for th in threads:
                th.start()
            stop.wait(seconds)
            stop.set()
            join_by = time.monotonic() + HTTP_TIMEOUT_S + 10
            for th in threads:
                th.join(max(0.1, join_by - time.monotonic()))
            elapsed = time.monotonic() - start
            hung = sum(th.is_alive() for th in threads)
            server_exit, stop_seconds = server.terminate(STOP_TIMEOUT_S)
            log = server.log_text()
        finally:
            server.close()
        total = Tally()
        for p in players:
            for k, v in p.tally.latencies.items():
                total.latencies.setdefault(k, []).extend(v)
            total.errors.update(p.tally.errors)
            total.error_examples.extend(p.tally.error_examples[: max(0, 10 - len(total.error_examples))])
            total.steps.update(p.tally.steps)
            total.chats.update(p.tally.chats)
            total.ratings.update(p.tally.ratings)
            total.not_understood += p.tally.not_understood
            total.trials_done += p.tally.trials_done
        if hung:
            total.errors["thread still running"] += hung
        if server_exit != 0:
            total.errors[f"server exit {server_exit} after SIGTERM"] += 1
        if server_exit is None:
            # Still running: the file may still change, but compare what is there.
            pass
        s_steps, s_messages, s_ratings, tables = stored_counts(db)
        lost_steps, extra_steps = compare(total.steps, s_steps)
        lost_chats, extra_chats = compare(total.chats, s_messages)
        lost_ratings, extra_ratings = compare(total.ratings, s_ratings)
        server_errors = [line for line in log.splitlines() if line.startswith("error")][:10]
    steps = sum(total.steps.values())
    report: Dict[str, Any] = {
        "binary": str(goma),
        "participants": participants,
        "seconds": round(elapsed, 2),
        "think": list(think),
        "steps": steps,
        "steps_per_s": round(steps / elapsed, 2) if elapsed > 0 else 0.0,
        "step_latency_ms": percentiles_ms(total.latencies.get("step", [])),
        "state_latency_ms": percentiles_ms(total.latencies.get("state", [])),
        "chat_latency_ms": percentiles_ms(total.latencies.get("chat", [])),
        "requests": sum(len(v) for v in total.latencies.values()),
        "chats": sum(total.chats.values()),
        "chats_not_understood": total.not_understood,
        "ratings": sum(total.ratings.values()),
        "trials_done": total.trials_done,
        "errors": sum(total.errors.values()),
        "errors_by_status": dict(sorted(total.errors.items())),
        "error_examples": total.error_examples,
        "server_errors": server_errors,
        "server_exit": server_exit,
        "server_stop_s": round(stop_seconds, 2),
        "stored": {"steps": sum(s_steps.values()), "messages": sum(s_messages.values()), "ratings": sum(s_ratings.values())},
        "lost_rows": lost_steps + lost_chats + lost_ratings,
        "extra_rows": extra_steps + extra_chats + extra_ratings,
        "lost": {"steps": lost_steps, "messages": lost_chats, "ratings": lost_ratings},
        "extra": {"steps": extra_steps, "messages": extra_chats, "ratings": extra_ratings},
        "tables": tables,
    }
    return report


def failed(report: Mapping[str, Any]) -> bool:
    return bool(report["errors"] or report["lost_rows"] or report["extra_rows"])


def format_report(r: Mapping[str, Any]) -> str:
    lat = r["step_latency_ms"]
    st = r["state_latency_ms"]
    lines = [
        f"goma serve load test ({r['binary']})",
        f"  participants   {r['participants']} (think {r['think'][0]}:{r['think'][1]} s)",
        f"  seconds        {r['seconds']}",
        f"  steps          {r['steps']} ({r['steps_per_s']} steps/s)",
        f"  step latency   p50 {lat['p50']} ms, p95 {lat['p95']} ms, p99 {lat['p99']} ms, max {lat['max']} ms",
        f"  state latency  p50 {st['p50']} ms, p95 {st['p95']} ms, p99 {st['p99']} ms, max {st['max']} ms",
        f"  requests       {r['requests']}",
        f"  chats          {r['chats']} stored ({r['chats_not_understood']} not understood)",
        f"  ratings        {r['ratings']} ({r['trials_done']} trials done)",
        f"  errors         {r['errors']} {r['errors_by_status'] or ''}",
        f"  server         exit {r['server_exit']} {r['server_stop_s']} s after SIGTERM",
        f"  stored rows    {r['stored']}",
        f"  lost rows      {r['lost_rows']} {r['lost']}; rows stored for refused requests {r['extra_rows']}",
    ]
    lines += [f"  example error  {e}" for e in r["error_examples"]]
    lines += [f"  server said    {e}" for e in r["server_errors"]]
    return "\n".join(lines)


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--goma", type=Path, default=Path(os.environ.get("GOMA_BIN", "target/debug/goma")))
    ap.add_argument("--participants", type=int, default=50)
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--think", type=parse_think, default=(0.5, 1.5), help="LO:HI seconds between steps (0:0: none)")
    ap.add_argument("--config", type=Path, default=None, help="the study design (default: the paper's)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", type=Path, default=None, help="also write the report here")
    args = ap.parse_args(argv)
    if not 1 <= args.participants <= 1000:
        ap.error("--participants: 1 to 1000")
    if not 0 < args.seconds <= 3600:
        ap.error("--seconds: more than 0, at most 3600")
    try:
        report = run(args.goma, args.participants, args.seconds, args.think, args.config, args.seed)
    except ServerError as e:
        print(f"study_load: {e}", file=sys.stderr)
        return 1
    print(format_report(report), flush=True)
    if args.json is not None:
        args.json.write_text(json.dumps(report, indent=2) + "\n")
    return 1 if failed(report) else 0


if __name__ == "__main__":
    sys.exit(main())
