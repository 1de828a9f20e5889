"""`goma serve` (the human study) from outside, over HTTP: a load test (50 scripted participants
for 60 s: no error, no lost row), crash safety (`kill -9` then a restart on the same file loses
nothing committed and the trial goes on), a clean stop on SIGTERM, and the API's checks (admin
token, participant tokens and trial ownership, CSRF and Origin, body sizes and shapes, step
numbers, ratings, static files, loopback address).

Every test starts its own server (`--addr 127.0.0.1:0`, a temporary database) and always stops it;
every HTTP call has a timeout. The binary is $GOMA_BIN (default target/debug/goma).
"""

from __future__ import annotations

import http.client
import json
import os
import re
import socket
import sqlite3
import subprocess
import threading
import time
from pathlib import Path
from typing import Any, Callable, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple

import pytest

import study_load
from study_load import Client, Response, Server

ROOT = Path(__file__).resolve().parents[2]
ADMIN = "study-server-test-admin"
JSON = {"Content-Type": "application/json"}
TABLES = ["messages", "participants", "ratings", "steps", "trials"]

StartServer = Callable[..., Server]


@pytest.fixture(scope="module")
def goma() -> Path:
    path = Path(os.environ.get("GOMA_BIN", str(ROOT / "target" / "debug" / "goma")))
    if not path.is_file():
        pytest.skip(f"no goma binary at {path} (set GOMA_BIN)")
    return path


def design(parts: Sequence[Tuple[str, Sequence[str]]], seed: int = 0) -> str:
    """A study.toml: `[[part]]`s of (domain, methods)."""
    out = [f"seed = {seed}", ""]
    for domain, methods in parts:
        out += ["[[part]]", f"domain = {json.dumps(domain)}", f"methods = {json.dumps(list(methods))}", ""]
    return "\n".join(out)


@pytest.fixture
def serve(goma: Path, tmp_path: Path) -> Iterator[StartServer]:
    """`serve(parts=[("household", ["goma"])], db=None)`: a started server (stopped at the end of
    the test, whatever happens)."""
    started: List[Server] = []

    def start(parts: Optional[Sequence[Tuple[str, Sequence[str]]]] = None, db: Optional[Path] = None) -> Server:
        config = None
        if parts is not None:
            config = tmp_path / "study.toml"
            config.write_text(design(parts))
        s = Server(goma, db or tmp_path / "study.sqlite", tmp_path / f"serve{len(started)}.log", config, ADMIN)
        started.append(s)
        return s

    try:
        yield start
    finally:
        for s in started:
            s.close()


class Person:
    """A participant of `server`, on its own connection."""

    def __init__(self, server: Server, consent: bool = True) -> None:
        self.server = server
        self.client = server.client(retry_stale=True)
        self.token = server.new_participant(self.client)
        me = self.get("")
        assert me.status == 200, me.text
        self.csrf: str = me.body["csrf"]
        self.trials: List[str] = [t["id"] for t in me.body["trials"]]
        if consent:
            r = self.post("/consent", {})
            assert r.status == 204, r.text

    @property
    def trial(self) -> str:
        return self.trials[0]

    def get(self, path: str) -> Response:
        return self.client.request("GET", f"/api/p/{self.token}{path}")

    def post(self, path: str, body: Any, headers: Optional[Mapping[str, Optional[str]]] = None,
             raw: Optional[bytes] = None) -> Response:
        """A POST with this participant's CSRF header (`headers` override it; None drops one)."""
        given: Dict[str, Optional[str]] = {"X-Goma-Csrf": self.csrf}
        given.update(headers or {})
        h = {k: v for k, v in given.items() if v is not None}
        return self.client.request("POST", f"/api/p/{self.token}{path}", body, h, raw)

    def state(self, trial: Optional[str] = None) -> Dict[str, Any]:
        r = self.get(f"/trial/{trial or self.trial}")
        assert r.status == 200, r.text
        state: Dict[str, Any] = r.body
        return state

    def step(self, action: Optional[str] = None, trial: Optional[str] = None) -> Dict[str, Any]:
        s = self.state(trial)
        a = action if action is not None else first_action(s)
        r = self.post(f"/trial/{trial or self.trial}/step", {"t": s["t"], "action": a})
        assert r.status == 200, r.text
        assert r.body["t"] == s["t"] + 1
        new: Dict[str, Any] = r.body
        return new

    def chat(self, text: str, trial: Optional[str] = None) -> Response:
        return self.post(f"/trial/{trial or self.trial}/chat", {"text": text})

    def reconnect(self, server: Server) -> None:
        """Go on with `server` (a restart of this one's)."""
        self.client.close()
        self.server, self.client = server, server.client(retry_stale=True)

    def close(self) -> None:
        self.client.close()


def first_action(state: Mapping[str, Any]) -> str:
    """A legal action: household's first non-wait action, else wait; overcooked's `stay`."""
    actions = state["view"]["actions"]
    if state["domain"] == "household":
        moves = [a["action"] for a in actions if a["action"] != "0"]
        return str(moves[0] if moves else "0")
    return "stay"


def understood_chat(p: Person) -> str:
    """A chat message the trial's templates understand."""
    if p.state()["domain"] == "household":
        return "Help me with the plates"
    r = p.chat("the weather is nice today")  # never understood: the answer names the level's items
    m = re.search(r"Name an item \(([^)]*)\)", r.text)
    assert r.status == 422 and m, r.text
    return f"How far is your {m.group(1).split(',')[0].strip()}?"


def ro(db: Path) -> sqlite3.Connection:
    return sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=10)


def rows(db: Path, sql: str, args: Sequence[Any] = ()) -> List[Tuple[Any, ...]]:
    conn = ro(db)
    try:
        return [tuple(r) for r in conn.execute(sql, args)]
    finally:
        conn.close()


def count(db: Path, table: str, where: str = "1", args: Sequence[Any] = ()) -> int:
    return int(rows(db, f"SELECT COUNT(*) FROM {table} WHERE {where}", args)[0][0])


def snapshot(db: Path) -> Dict[str, List[Tuple[Any, ...]]]:
    return {
        "participants": rows(db, "SELECT * FROM participants ORDER BY id"),
        "trials": rows(db, "SELECT * FROM trials ORDER BY id"),
        "steps": rows(db, "SELECT * FROM steps ORDER BY trial, t"),
        "messages": rows(db, "SELECT * FROM messages ORDER BY id"),
        "ratings": rows(db, "SELECT * FROM ratings ORDER BY trial"),
    }


def tables(db: Path) -> List[str]:
    return sorted(str(r[0]) for r in rows(db, "SELECT name FROM sqlite_master WHERE type = 'table'"))


def trial_steps(db: Path, public_id: str) -> int:
    return count(db, "steps", "trial = (SELECT id FROM trials WHERE public_id = ?)", [public_id])


def participant_messages(db: Path) -> List[str]:
    return [str(r[0]) for r in rows(db, "SELECT text FROM messages WHERE sender = 'participant' ORDER BY id")]


def error_of(r: Response) -> str:
    assert isinstance(r.body, dict) and isinstance(r.body.get("error"), str) and r.body["error"], (r.status, r.text)
    return str(r.body["error"])


# ---- load --------------------------------------------------------------------------------------


def test_fifty_participants_for_a_minute_lose_nothing(goma: Path, tmp_path: Path) -> None:
    out = tmp_path / "load.json"
    code = study_load.main(["--goma", str(goma), "--participants", "50", "--seconds", "60", "--think", "0.5:1.5",
                            "--json", str(out)])
    report = json.loads(out.read_text())
    assert report["errors"] == 0, (report["errors_by_status"], report["error_examples"], report["server_errors"])
    assert report["lost_rows"] == 0, report["lost"]
    assert report["extra_rows"] == 0, report["extra"]
    assert report["steps"] > 0
    assert report["server_exit"] == 0
    assert report["tables"] == TABLES
    assert code == 0


# ---- crashes and stops ------------------------------------------------------------------------


@pytest.mark.parametrize("domain", ["household", "overcooked"])
def test_kill_9_then_restart_loses_nothing_committed(serve: StartServer, tmp_path: Path, domain: str) -> None:
    parts = [(domain, ["goma"])]
    server = serve(parts)
    p = Person(server)
    text = understood_chat(p)
    k = 6
    for i in range(k):
        if i == 2:
            r = p.chat(text)
            assert r.status == 200, r.text
            assert r.body["understood"], r.text
            assert r.body["state"]["pending"] == [text]
        p.step()
    r = p.chat(text + " now")  # still pending at the kill
    assert r.status == 200, r.text
    before = p.state()
    assert before["t"] == k
    assert any(c["from"] == "you" and c["text"] == text for c in before["chat"]), before["chat"]
    rows_before = snapshot(server.db)
    assert len(rows_before["steps"]) == k
    assert before["pending"] == [text + " now"]
    p.close()

    server.kill9()
    assert server.proc.returncode == -9
    assert snapshot(server.db) == rows_before, "rows committed before kill -9 are gone or changed"

    again = serve(parts, db=server.db)
    p.reconnect(again)
    after = p.state()
    assert after["t"] == k
    assert after["chat"] == before["chat"]
    assert after["pending"] == before["pending"]
    assert after["view"] == before["view"]
    assert after["done"] == before["done"]
    assert snapshot(again.db) == rows_before, "a restart changed the file before any request wrote"
    new = p.step()
    assert new["t"] == k + 1
    assert new["pending"] == []
    after_step = snapshot(again.db)
    assert after_step["steps"][:k] == rows_before["steps"] and len(after_step["steps"]) == k + 1
    if before["pending"]:
        assert any(c["from"] == "you" and c["text"] == before["pending"][0] for c in new["chat"]), new["chat"]
    p.close()


def test_kill_9_during_steps_loses_at_most_the_step_in_flight(serve: StartServer) -> None:
    parts = [("overcooked", ["goma"])]
    server = serve(parts)
    p = Person(server)
    trial = p.trial
    answered: List[int] = []
    stop = threading.Event()

    def hammer() -> None:
        c = server.client(timeout_s=10)
        try:
            t = 0
            while not stop.is_set() and t < 90:
                try:
                    r = c.request("POST", f"/api/p/{p.token}/trial/{trial}/step", {"t": t, "action": "stay"},
                                  {"X-Goma-Csrf": p.csrf})
                except (OSError, http.client.HTTPException):
                    return
                if r.status != 200:
                    return
                answered.append(t)
                t += 1
        finally:
            c.close()

    th = threading.Thread(target=hammer, daemon=True)
    th.start()
    deadline = time.monotonic() + 20
    while len(answered) < 15 and time.monotonic() < deadline and th.is_alive():
        time.sleep(0.01)
    server.kill9()
    stop.set()
    th.join(15)
    assert not th.is_alive()
    assert len(answered) >= 15, "the steps were too slow to test a kill in the middle"
    stored = [int(r[0]) for r in rows(server.db, "SELECT s.t FROM steps s JOIN trials t ON t.id = s.trial "
                                                   "WHERE t.public_id = ? ORDER BY s.t", [trial])]
    assert stored == list(range(len(stored))), "the stored steps have a gap"
    assert len(answered) <= len(stored) <= len(answered) + 1, (len(answered), len(stored))

    again = serve(parts, db=server.db)
    p.reconnect(again)
    state = p.state()
    assert state["t"] == len(stored)
    new = p.step("stay")
    assert new["t"] == len(stored) + 1
    p.close()


def test_kill_9_under_load_then_every_trial_resumes_where_its_file_says(serve: StartServer) -> None:
    """Ten scripted participants (the paper's design: chats too) step without pause; `kill -9`
    in the middle; per trial the file has every answered step and chat and at most the one in
    flight more, with no gap; after a restart each trial's state matches its file."""
    server = serve()
    players = [study_load.Participant(server, server.new_participant(), 100 + i, (0.0, 0.0)) for i in range(10)]
    stop = threading.Event()
    threads = [threading.Thread(target=pl.run, args=(stop,), daemon=True) for pl in players]
    for th in threads:
        th.start()
    try:
        deadline = time.monotonic() + 30
        while sum(sum(pl.tally.steps.values()) for pl in players) < 150 and time.monotonic() < deadline:
            time.sleep(0.05)
        server.kill9()
    finally:
        stop.set()
        for th in threads:
            th.join(40)
    assert not any(th.is_alive() for th in threads)
    steps = {str(k): int(n) for k, n in rows(server.db, "SELECT t.public_id, COUNT(*) FROM steps s JOIN trials t "
                                                         "ON t.id = s.trial GROUP BY t.public_id")}
    chats = {str(k): int(n) for k, n in rows(server.db, "SELECT t.public_id, COUNT(*) FROM messages m JOIN trials t "
                                                         "ON t.id = m.trial WHERE m.sender = 'participant' "
                                                         "GROUP BY t.public_id")}
    answered_steps = sum(sum(pl.tally.steps.values()) for pl in players)
    assert answered_steps >= 100, [pl.tally.errors for pl in players]
    for pl in players:
        for trial, n in pl.tally.steps.items():
            assert n <= steps.get(trial, 0) <= n + 1, (trial, n, steps.get(trial))
        for trial, n in pl.tally.chats.items():
            assert n <= chats.get(trial, 0) <= n + 1, (trial, n, chats.get(trial))
    for trial, n in steps.items():
        ts = [int(r[0]) for r in rows(server.db, "SELECT s.t FROM steps s JOIN trials t ON t.id = s.trial "
                                                 "WHERE t.public_id = ? ORDER BY s.t", [trial])]
        assert ts == list(range(n)), f"trial {trial}: stored steps {ts}"

    again = serve(db=server.db)
    c = again.client(retry_stale=True)
    try:
        for pl in players:
            me = c.request("GET", f"/api/p/{pl.token}")
            assert me.status == 200, me.text
            for trial in me.body["trials"]:
                r = c.request("GET", f"/api/p/{pl.token}/trial/{trial['id']}")
                if trial["id"] != me.body["current"]:
                    # Only the current trial is loaded (replayed); the others are refused.
                    assert r.status == 409 and "not the current trial" in error_of(r), r.text
                    continue
                assert r.status == 200, r.text
                assert r.body["t"] == steps.get(trial["id"], 0), (trial["id"], r.body["t"])
                pending = [str(x[0]) for x in rows(
                    again.db, "SELECT m.text FROM messages m JOIN trials t ON t.id = m.trial WHERE t.public_id = ? "
                              "AND m.sender = 'participant' AND m.heard_at IS NULL ORDER BY m.id", [trial["id"]])]
                assert r.body["pending"] == pending
            current = me.body["current"]
            s = c.request("GET", f"/api/p/{pl.token}/trial/{current}").body
            if not s["done"]:
                r = c.request("POST", f"/api/p/{pl.token}/trial/{current}/step",
                              {"t": s["t"], "action": first_action(s)}, {"X-Goma-Csrf": me.body["csrf"]})
                assert r.status == 200, r.text
                assert r.body["t"] == s["t"] + 1
    finally:
        c.close()


def test_the_same_step_sent_many_times_at_once_is_taken_once(serve: StartServer) -> None:
    """A double click or a second tab: of concurrent steps with one `t`, one is taken (200), the
    others answer 409 with the current state; the file has one row per step."""
    server = serve([("household", ["goma"])])
    p = Person(server)
    try:
        for _ in range(4):
            s = p.state()
            body = {"t": s["t"], "action": first_action(s)}
            answers: List[Response] = []
            lock = threading.Lock()
            go = threading.Barrier(8)

            def click() -> None:
                c = server.client()
                try:
                    go.wait(10)
                    r = c.request("POST", f"/api/p/{p.token}/trial/{p.trial}/step", body, {"X-Goma-Csrf": p.csrf})
                    with lock:
                        answers.append(r)
                finally:
                    c.close()

            clicks = [threading.Thread(target=click, daemon=True) for _ in range(8)]
            for th in clicks:
                th.start()
            for th in clicks:
                th.join(40)
            statuses = sorted(r.status for r in answers)
            assert statuses == [200] + [409] * 7, statuses
            for r in answers:
                if r.status == 409:
                    assert "taken already" in error_of(r)
                    assert r.body["state"]["t"] == s["t"] + 1
            assert trial_steps(server.db, p.trial) == s["t"] + 1
            assert p.state()["t"] == s["t"] + 1
    finally:
        p.close()


def test_sigterm_stops_it_within_30_seconds_with_exit_0(serve: StartServer) -> None:
    server = serve([("household", ["goma"])])
    p = Person(server)
    p.step()
    idle = server.client()  # a browser's keep-alive connection, left open
    assert idle.request("GET", f"/api/p/{p.token}").status == 200
    try:
        code, seconds = server.terminate(30.0)
        assert code == 0, server.log_text()
        assert seconds < 30
    finally:
        idle.close()
        p.close()


def test_it_listens_on_the_loopback_address_it_prints(serve: StartServer, goma: Path) -> None:
    server = serve()
    assert server.first_line.startswith("listening on http://127.0.0.1:")
    assert server.host == "127.0.0.1" and server.port > 0
    c = server.client()
    try:
        assert c.request("GET", "/api/admin/progress", headers=server.admin()).status == 200
    finally:
        c.close()
    help_text = subprocess.run([str(goma), "serve", "--help"], capture_output=True, text=True, timeout=30).stdout
    assert "127.0.0.1:8080" in help_text  # the default address is the loopback one


# ---- security ---------------------------------------------------------------------------------


ADMIN_ROUTES = [("GET", "/api/admin/progress"), ("POST", "/api/admin/participants"), ("GET", "/api/admin/summary"),
                ("GET", "/api/admin/fig3.svg")]


def test_admin_routes_need_the_admin_token(serve: StartServer) -> None:
    server = serve([("household", ["goma"])])
    c = server.client()
    try:
        for method, path in ADMIN_ROUTES:
            body: Optional[Dict[str, Any]] = {} if method == "POST" else None
            for headers in [{}, {"Authorization": "Bearer wrong"}, {"Authorization": f"Bearer {ADMIN}x"},
                            {"Authorization": f"Bearer {ADMIN[:-1]}"}, {"Authorization": ADMIN},
                            {"Authorization": f"Basic {ADMIN}"}, {"Authorization": "Bearer "},
                            {"X-Admin-Token": ADMIN}]:
                r = c.request(method, path, body, headers)
                assert r.status == 401, (method, path, headers, r.status, r.text)
                assert "token" in error_of(r)
        assert count(server.db, "participants") == 0, "a refused request created a participant"
        r = c.request("GET", "/api/admin/progress", headers=server.admin())
        assert r.status == 200, r.text
    finally:
        c.close()


def test_unknown_and_malformed_participant_tokens_are_404(serve: StartServer) -> None:
    server = serve([("household", ["goma"])])
    p = Person(server)
    c = server.client()
    try:
        unknown = "0123456789abcdef" * 2
        for token in [unknown, p.token.upper() if p.token != p.token.upper() else unknown, p.token[:-1],
                      p.token + "0", "%27%20OR%20%271%27%3D%271", "..%2f..%2fadmin"]:
            for path in [f"/api/p/{token}", f"/p/{token}", f"/api/p/{token}/trial/{p.trial}"]:
                r = c.request("GET", path)
                assert r.status == 404, (path, r.status, r.text)
            r = c.request("POST", f"/api/p/{token}/consent", {}, {"X-Goma-Csrf": p.csrf})
            assert r.status == 404, (token, r.status, r.text)
            r = c.request("POST", f"/api/p/{token}/trial/{p.trial}/step", {"t": 0, "action": "0"},
                          {"X-Goma-Csrf": p.csrf})
            assert r.status == 404, (token, r.status, r.text)
        assert trial_steps(server.db, p.trial) == 0
    finally:
        c.close()
        p.close()


def test_a_participant_cannot_touch_another_ones_trial(serve: StartServer) -> None:
    server = serve([("household", ["goma"])])
    a, b = Person(server), Person(server)
    try:
        b.step()
        b.step()
        b_state = b.state()
        b_rows = snapshot(server.db)
        other = b.trial
        for r in [
            a.get(f"/trial/{other}"),
            a.post(f"/trial/{other}/step", {"t": b_state["t"], "action": first_action(b_state)}),
            a.post(f"/trial/{other}/chat", {"text": "Help me with the plates"}),
            a.post(f"/trial/{other}/rating", {"helpful": 1, "understands": 1, "useful": 1, "too_much": 1}),
            a.get("/trial/" + "0" * 16),
            a.post("/trial/" + "0" * 16 + "/step", {"t": 0, "action": "0"}),
        ]:
            assert r.status == 404, (r.status, r.text)
            assert "trial" in error_of(r)
        # B's csrf with A's token is refused too (each participant has its own).
        r = a.post(f"/trial/{a.trial}/step", {"t": 0, "action": "0"}, headers={"X-Goma-Csrf": b.csrf})
        assert r.status == 403, r.text
        assert snapshot(server.db) == b_rows
        assert trial_steps(server.db, other) == 2
        assert b.state() == b_state
        assert a.state()["t"] == 0
    finally:
        a.close()
        b.close()


def test_chat_bodies_are_checked_and_refused_ones_store_nothing(serve: StartServer) -> None:
    server = serve([("household", ["goma"])])
    p = Person(server)
    chat = f"/trial/{p.trial}/chat"
    try:
        cases: List[Tuple[Response, Sequence[int], Sequence[str]]] = [
            (p.chat("a" * 501), [413], ["500"]),
            (p.chat("é" * 251), [413], ["500"]),  # 502 bytes, 251 characters
            (p.post(chat, {"text": "x" * 20000}), [413], []),  # over the body limit
            (p.post(chat, None, raw=b'{"text": "Help me', headers=JSON), [400], ["JSON"]),
            (p.post(chat, None, raw=b"Help me", headers=JSON), [400], ["JSON"]),
            (p.post(chat, None, raw=b'{"text": "Help me"}', headers={"Content-Type": "text/plain"}), [415], ["Content-Type"]),
            (p.client.request("POST", f"/api/p/{p.token}{chat}", None, {"X-Goma-Csrf": p.csrf},
                              raw=b'{"text": "Help me"}'), [415], ["Content-Type"]),
            (p.post(chat, {"txt": "Help me"}), [422], ["txt"]),
            (p.post(chat, {"text": "Help me", "to": "all"}), [422], ["to"]),
            (p.post(chat, {}), [422], ["text"]),
            (p.post(chat, {"text": 5}), [422], ["type"]),
            (p.post(chat, {"text": None}), [422], ["type"]),
            (p.post(chat, {"text": ["Help me"]}), [422], ["type"]),
            (p.chat(""), [422], ["empty"]),
            (p.chat("   "), [422], ["empty"]),
            (p.chat("Help me\x00"), [422], ["control"]),
            (p.chat("Help \x1b[31mme"), [422], ["control"]),
            (p.chat("the weather is nice"), [422], ["I did not understand"]),
            (p.chat("qwerty asdf"), [422], ["I did not understand"]),
        ]
        for r, statuses, words in cases:
            assert r.status in statuses, (r.status, r.text[:300])
            err = error_of(r)
            for w in words:
                assert w.lower() in err.lower(), (w, err)
        assert count(server.db, "messages") == 0, participant_messages(server.db)
        assert p.state()["pending"] == []
        r = p.chat("Help me with the plates")
        assert r.status == 200, r.text
        assert count(server.db, "messages") == 1
        # A social line is chat with nothing to act on: accepted, stored, never refused.
        for text in ["thanks!", "hello", "ok cool"]:
            r = p.chat(text)
            assert r.status == 200 and r.body["understood"] == [], r.text
        assert count(server.db, "messages") == 4
    finally:
        p.close()


def test_sql_looking_text_is_stored_verbatim_and_the_tables_stay(serve: StartServer) -> None:
    server = serve([("household", ["goma"])])
    p = Person(server)
    texts = [
        "Where is the plate'); DROP TABLE messages;--?",
        "Help me with the plates'); DROP TABLE participants; --",
        'Help me" OR 1=1; DELETE FROM steps WHERE ("1"="1',
        "Help me with the plates 🍽️ — ünïcödé\nsecond line %s %d {} \\' \\\" `x` $(id)",
    ]
    try:
        stored: List[str] = []
        for text in texts:
            r = p.chat(text)
            assert r.status in (200, 422), r.text
            if r.status == 200:
                stored.append(text)
                assert r.body["state"]["pending"] == stored
            else:
                assert "I did not understand" in error_of(r)
            assert tables(server.db) == TABLES
        assert len(stored) >= 3  # the three "Help me" ones always are
        assert participant_messages(server.db) == stored
        raw = rows(server.db, "SELECT CAST(text AS BLOB) FROM messages WHERE sender = 'participant' ORDER BY id")
        assert [bytes(r[0]) for r in raw] == [t.encode() for t in stored]
        assert p.state()["pending"] == stored
        p.step()
        assert count(server.db, "participants") == 1 and tables(server.db) == TABLES
        assert [c["text"] for c in p.state()["chat"] if c["from"] == "you"] == stored
    finally:
        p.close()


def test_posts_need_the_csrf_header_and_no_foreign_origin(serve: StartServer) -> None:
    server = serve([("household", ["goma"])])
    p = Person(server, consent=False)
    other = Person(server)
    try:
        s = p.state()
        posts: List[Tuple[str, Any]] = [
            ("/consent", {}),
            (f"/trial/{p.trial}/step", {"t": 0, "action": first_action(s)}),
            (f"/trial/{p.trial}/chat", {"text": "Help me with the plates"}),
            (f"/trial/{p.trial}/rating", {"helpful": 4, "understands": 4, "useful": 4, "too_much": 4}),
        ]
        bad_headers: List[Dict[str, Optional[str]]] = [
            {"X-Goma-Csrf": None}, {"X-Goma-Csrf": ""}, {"X-Goma-Csrf": "0" * 32}, {"X-Goma-Csrf": p.csrf + "0"},
            {"X-Goma-Csrf": p.csrf[:-1]}, {"X-Goma-Csrf": other.csrf}, {"X-Goma-Csrf": p.token},
            {"Origin": "http://evil.example"}, {"Origin": "null"}, {"Origin": f"http://127.0.0.1:{server.port + 1}"},
            {"Origin": f"https://127.0.0.1:{server.port}"}, {"Origin": f"http://localhost:{server.port}"},
        ]
        for path, body in posts:
            for h in bad_headers:
                r = p.post(path, body, headers=h)
                assert r.status == 403, (path, h, r.status, r.text)
                error_of(r)
        after = snapshot(server.db)
        assert [row for row in after["participants"] if row[2] == p.token][0][5] is None, "consent was stored"
        assert after["steps"] == [] and after["messages"] == [] and after["ratings"] == []
        # The page's own origin is fine.
        r = p.post("/consent", {}, headers={"Origin": server.base})
        assert r.status == 204, r.text
        assert p.step()["t"] == 1
    finally:
        p.close()
        other.close()


def test_steps_need_the_right_t_and_an_action_the_trial_has(serve: StartServer) -> None:
    server = serve([("household", ["goma", "single"])])
    p = Person(server, consent=False)
    step = f"/trial/{p.trial}/step"
    try:
        s = p.state()
        r = p.post(step, {"t": 0, "action": first_action(s)})
        assert r.status == 409 and "consent" in error_of(r), r.text
        assert p.post("/consent", {}).status == 204
        # The second trial is not playable before the first is over and rated.
        r = p.post(f"/trial/{p.trials[1]}/step", {"t": 0, "action": "0"})
        assert r.status == 409, r.text
        p.step()
        p.step()
        s = p.state()
        before = snapshot(server.db)
        for t in [s["t"] - 1, s["t"] - 2, s["t"] + 1, s["t"] + 100]:
            r = p.post(step, {"t": t, "action": first_action(s)})
            assert r.status == 409, (t, r.status, r.text)
            assert r.body["state"]["t"] == s["t"], r.text
            said = "that step was taken already" if t < s["t"] else f"the trial is at step {s['t']}"
            assert error_of(r) == said, (t, r.text)
        # An action number the view does not offer (though the action table has it).
        offered = {a["action"] for a in s["view"]["actions"]}
        unoffered = next(str(i) for i in range(1, 100000) if str(i) not in offered)
        r = p.post(step, {"t": s["t"], "action": unoffered})
        assert r.status == 422 and f'action "{unoffered}" is not offered now' in error_of(r), r.text
        for body in [{"t": s["t"], "action": "99999"}, {"t": s["t"], "action": "-1"}, {"t": s["t"], "action": "walk"},
                     {"t": s["t"], "action": ""}, {"t": s["t"], "action": "1" * 1000}]:
            r = p.post(step, body)
            assert r.status == 422, (body["action"][:20], r.status, r.text)
            assert "action" in error_of(r)
        shapes: List[Dict[str, Any]] = [{"t": -1, "action": "0"}, {"t": 2**40, "action": "0"}, {"t": "2", "action": "0"},
                     {"t": 2.5, "action": "0"}, {"action": "0"}, {"t": s["t"]}, {"t": s["t"], "action": 0},
                     {"t": s["t"], "action": "0", "extra": 1}]
        for shape in shapes:
            r = p.post(step, shape)
            assert r.status == 422, (shape, r.status, r.text)
            error_of(r)
        assert snapshot(server.db) == before
        assert p.state() == s
        assert p.step()["t"] == s["t"] + 1
    finally:
        p.close()


def test_ratings_come_after_the_trial_once_each_from_1_to_7(serve: StartServer) -> None:
    server = serve([("overcooked", ["goma"])])
    p = Person(server)
    rate = f"/trial/{p.trial}/rating"
    good = {"helpful": 7, "understands": 1, "useful": 4, "too_much": 2}
    try:
        r = p.post(rate, good)
        assert r.status == 409 and "not over" in error_of(r), r.text
        s = p.state()
        c = p.client
        t = s["t"]
        while not s["done"]:
            r = c.request("POST", f"/api/p/{p.token}/trial/{p.trial}/step", {"t": t, "action": "stay"},
                          {"X-Goma-Csrf": p.csrf})
            assert r.status == 200, r.text
            s, t = r.body, t + 1
            assert t <= s["steps_limit"]
        r = p.post(f"/trial/{p.trial}/step", {"t": t, "action": "stay"})
        assert r.status == 409 and "over" in error_of(r), r.text
        r = p.chat("How far is your tomato?")
        assert r.status == 409, r.text
        bads: List[Dict[str, Any]] = [
            dict(good, helpful=0), dict(good, too_much=8), dict(good, useful=-1), dict(good, understands=300),
            dict(good, helpful=1.5), dict(good, helpful="7"), dict(good, helpful=None), dict(good, helpful=True),
            {k: v for k, v in good.items() if k != "useful"}, dict(good, extra=1), {},
        ]
        for body in bads:
            r = p.post(rate, body)
            assert r.status == 422, (body, r.status, r.text)
            error_of(r)
        assert count(server.db, "ratings") == 0
        r = p.post(rate, good)
        assert r.status == 204, r.text
        stored = rows(server.db, "SELECT helpful, understands, useful, too_much FROM ratings")
        assert stored == [(7, 1, 4, 2)]
        r = p.post(rate, dict(good, helpful=1))
        assert r.status == 409 and "rated" in error_of(r), r.text
        assert rows(server.db, "SELECT helpful, understands, useful, too_much FROM ratings") == [(7, 1, 4, 2)]
        me = p.get("")
        assert me.body["finished"] is True and me.body["current"] is None, me.text
    finally:
        p.close()


TRAVERSALS = [
    "/static/..%2f..%2fetc%2fpasswd",
    "/static/..%2F..%2F..%2F..%2Fetc%2Fpasswd",
    "/static/../../etc/passwd",
    "/static/%2e%2e/%2e%2e/etc/passwd",
    "/static/%2e%2e%2f%2e%2e%2fCargo.toml",
    "/static/..%5c..%5cCargo.toml",
    "/static/....//....//etc/passwd",
    "/static/study.js%00.png",
    "/static/study.js/..%2f..%2fCargo.toml",
    "/static/%252e%252e%252fCargo.toml",
    "/static//etc/passwd",
    "/static/",
    "/static/Cargo.toml",
    "/static/pages.rs",
    "//etc/passwd",
    "/../../etc/passwd",
]


def test_static_files_are_only_the_pages_own(serve: StartServer) -> None:
    server = serve([("household", ["goma"])])
    c = server.client()
    try:
        assert c.request("GET", "/static/study.js").status == 200
        for path in TRAVERSALS:
            r = c.request("GET", path)
            assert r.status == 404, (path, r.status, r.text[:200])
            assert "root:" not in r.text and "[workspace]" not in r.text and "[package]" not in r.text
    finally:
        c.close()


def test_bodies_must_be_json_objects_not_arrays(serve: StartServer) -> None:
    """The API's bodies are objects (docs/study.md): a JSON array of the fields in order (which
    serde's derived structs would read as the object) is refused."""
    server = serve([("household", ["goma"])])
    p = Person(server)
    try:
        s = p.state()
        answers = [
            ("chat", p.post(f"/trial/{p.trial}/chat", ["Help me with the plates"])),
            ("step", p.post(f"/trial/{p.trial}/step", [s["t"], first_action(s)])),
            ("rating", p.post(f"/trial/{p.trial}/rating", [1, 2, 3, 4])),
        ]
        # 422, as for any body of the wrong shape (a 409 from the rating means it was read).
        wrong = [(what, r.status) for what, r in answers if r.status != 422]
        assert wrong == [], f"a JSON array was taken as the body: {wrong}"
        assert count(server.db, "messages") == 0 and trial_steps(server.db, p.trial) == 0
    finally:
        p.close()


def test_a_chat_answer_says_what_that_message_was_understood_as(serve: StartServer) -> None:
    """Two tabs chatting at once: each answer's `understood` must be its own message's symbolic
    form, and the file has the right one per message. At most `MAX_PENDING` (5) messages wait
    for the next step (429 beyond): a tab told so takes a step (409 when another tab took it)."""
    server = serve([("household", ["goma"])])
    p = Person(server)
    kinds = {"Help me with the plates": "request_help", "Where is the plate?": "ask_info"}
    try:
        for text, kind in kinds.items():
            r = p.chat(text)
            assert r.status == 200 and r.body["understood"] and r.body["understood"][0].startswith(kind), r.text
        wrong: List[Tuple[str, List[str]]] = []
        accepted = [0]
        lock = threading.Lock()

        def tab(text: str) -> None:
            c = server.client()
            base = f"/api/p/{p.token}/trial/{p.trial}"
            try:
                for _ in range(60):
                    r = c.request("POST", f"{base}/chat", {"text": text}, {"X-Goma-Csrf": p.csrf})
                    if r.status == 429:
                        t = c.request("GET", base).body["t"]
                        step = c.request("POST", f"{base}/step", {"t": t, "action": "0"}, {"X-Goma-Csrf": p.csrf})
                        assert step.status in (200, 409), step.text
                        continue
                    assert r.status == 200, r.text
                    with lock:
                        accepted[0] += 1
                        if not all(u.startswith(kinds[text]) for u in r.body["understood"]):
                            wrong.append((text, r.body["understood"]))
            finally:
                c.close()

        tabs = [threading.Thread(target=tab, args=(text,), daemon=True) for text in kinds for _ in range(2)]
        for th in tabs:
            th.start()
        for th in tabs:
            th.join(120)
        stored = rows(server.db, "SELECT text, symbolic FROM messages WHERE sender = 'participant'")
        assert accepted[0] > 20 and len(stored) == 2 + accepted[0]
        assert all(json.loads(sym)[0].startswith(kinds[text]) for text, sym in stored)
        assert wrong == [], f"{len(wrong)} of {accepted[0]} answers named another message's meaning: {wrong[:3]}"
    finally:
        p.close()


@pytest.mark.parametrize("half", ["headers", "body"])
def test_sigterm_stops_it_within_30_seconds_even_with_a_half_sent_request(serve: StartServer, half: str) -> None:
    """A browser that lost its network in the middle of a request (the headers, or a body shorter
    than its Content-Length) must not keep the server from stopping: the graceful shutdown gives
    requests in flight 10 s, then stops."""
    server = serve([("household", ["goma"])])
    p = Person(server)
    sock = socket.create_connection((server.host, server.port), timeout=10)
    try:
        head = f"POST /api/p/{p.token}/trial/{p.trial}/chat HTTP/1.1\r\nHost: {server.host}:{server.port}\r\n"
        if half == "headers":
            sock.sendall(head.encode())
        else:
            sock.sendall((head + f"Content-Type: application/json\r\nX-Goma-Csrf: {p.csrf}\r\n"
                          "Content-Length: 100\r\n\r\n{\"text\": ").encode())
        time.sleep(0.5)
        code, seconds = server.terminate(30.0)
        assert code == 0, f"still running {seconds:.0f} s after SIGTERM (exit {code}):\n{server.log_text()}"
    finally:
        sock.close()
        p.close()
