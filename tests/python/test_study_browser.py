"""The human study in a real browser: `goma serve` with a household and an Overcooked part, one
participant played by a script through the pages (headless Chromium driven by Playwright), and
the SQLite file checked against what the script did.

Needs Playwright for Python (`pip install playwright`) and Debian's Chromium (`apt-get install
chromium`); Playwright's own browser download is not used. Without them the test is skipped,
except under CI (CI=true), where it fails.
"""

from __future__ import annotations

import importlib.util
import json
import os
import re
import sqlite3
import tempfile
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Set, Tuple

import pytest

from study_helpers import StudyServer, household_part, overcooked_part, table_columns

if TYPE_CHECKING:
    # Playwright is no dependency of the package: without it the types are Any (and the test skips).
    from playwright.sync_api import Page  # type: ignore[import-not-found, unused-ignore]

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM = Path(os.environ.get("GOMA_CHROMIUM", "/usr/bin/chromium"))
# Headless flags for this closed network: without the background-networking ones Chromium keeps
# trying to reach Google's hosts.
CHROMIUM_FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
HOUSEHOLD_SCENARIO = "builtin00_setup_table_apt0"
OVERCOOKED_LEVEL = "burger"
# The two play pages are photographed every run; `GOMA_SCREENSHOTS=docs` puts them where the
# README shows them (docs/study-household.png, docs/study-overcooked.png), else a temp folder.
SHOTS = Path(os.environ.get("GOMA_SCREENSHOTS", "")) if os.environ.get("GOMA_SCREENSHOTS") else None
STEP_TIMEOUT_MS = 30_000
RATINGS = {
    "household": {"helpful": 6, "understands": 5, "useful": 6, "too_much": 2},
    "overcooked": {"helpful": 5, "understands": 6, "useful": 4, "too_much": 3},
}
NOT_UNDERSTOOD = "the weather is nice today"
CHOPPED = {"tomato", "lettuce", "onion", "basil", "scallion", "parsley"}
COOKED = {"patty", "potato", "spaghetti", "mushroom", "cream", "noodle", "egg", "beef"}


def on_ci() -> bool:
    return os.environ.get("CI", "").strip().lower() not in ("", "0", "false", "no")


def require_browser() -> None:
    """Skip (fail under CI) without Playwright for Python or Debian's Chromium."""
    missing = []
    if importlib.util.find_spec("playwright") is None:
        missing.append("Playwright for Python (pip install playwright)")
    if not CHROMIUM.is_file():
        missing.append(f"Chromium at {CHROMIUM} (apt-get install chromium)")
    if missing:
        reason = "the browser test needs " + " and ".join(missing)
        if on_ci():
            pytest.fail(reason + " (CI is set: a missing browser is a failure)")
        pytest.skip(reason)


@dataclass
class Played:
    """What the scripted participant did in one trial, as the page showed it."""

    domain: str
    title: str = ""
    steps: int = 0  # steps the server accepted (the step counter went up by one)
    actions: List[str] = field(default_factory=list)  # the action of each accepted step, as sent
    said: List[str] = field(default_factory=list)  # chat messages the server understood
    heard: List[str] = field(default_factory=list)  # the assistant's messages in the chat log
    success: bool = False
    t_end: int = 0
    steps_limit: int = 0
    ratings: Dict[str, int] = field(default_factory=dict)


# ---- reading the page ------------------------------------------------------------------------

READ_JS = r"""() => {
  const q = (s) => document.querySelector(s);
  const counter = q('#step-counter');
  const holdingEl = q('#hh-holding');
  return {
    t: Number(counter.dataset.t),
    limit: Number(counter.textContent.split('/')[1]),
    busy: document.body.dataset.busy === 'true',
    done: !q('#trial-done').hidden,
    success: q('#trial-done').dataset.success === 'true',
    title: q('#trial-title').textContent,
    goal: q('#goal').dataset.goal || '',
    room: q('#hh-room').dataset.room || '',
    holding: holdingEl.dataset.holding ? JSON.parse(holdingEl.dataset.holding) : [],
    rooms: [...document.querySelectorAll('#hh-rooms li')].map((li) => li.dataset.room),
    seen: [...document.querySelectorAll('#hh-seen li[data-name]')].map((li) => ({
      name: li.dataset.name, where: li.dataset.where, open: li.dataset.open || '', object: li.dataset.object || ''})),
    actions: [...document.querySelectorAll('#household-view button[data-action]')]
      .filter((b) => !b.disabled).map((b) => ({action: b.dataset.action, text: b.dataset.text || b.textContent, kind: b.dataset.kind})),
    rows: JSON.parse(q('#oc-grid').dataset.rows || '[]'),
    ocHolding: q('#oc-holding').dataset.holding ?? q('#oc-holding').textContent,
    legend: Object.fromEntries([...document.querySelectorAll('#oc-legend li')].map((li) => [
      li.dataset.char ?? (li.querySelector('.cell').textContent || ' '),
      li.dataset.meaning ?? li.lastChild.textContent.replace(/^\(blank\) /, '')])),
    chat: [...document.querySelectorAll('#chat-log li[data-from]')].map((li) => ({
      from: li.dataset.from, pending: li.dataset.pending === 'true',
      text: li.querySelector('.text').textContent})),
  };
}"""


def wait_until(page: "Page", predicate: str, arg: Any = None, timeout: float = STEP_TIMEOUT_MS) -> None:
    """Poll `predicate` (a JS expression, or a function of `arg`) in the page until it holds.
    Playwright's `wait_for_function` runs its predicate through `eval`, which the pages' Content
    Security Policy forbids (as it should); `evaluate` goes through the DevTools protocol."""
    deadline = time.monotonic() + timeout / 1000
    while not (page.evaluate(predicate, arg) if arg is not None else page.evaluate(predicate)):
        if time.monotonic() > deadline:
            raise AssertionError(f"waited {timeout / 1000:.0f} s for {predicate} ({arg!r})")
        page.wait_for_timeout(20)


def read(page: "Page") -> Dict[str, Any]:
    wait_until(page, "document.body.dataset.busy !== 'true'")
    state: Dict[str, Any] = page.evaluate(READ_JS)
    return state


def assistant_lines(state: Dict[str, Any]) -> List[str]:
    return [m["text"] for m in state["chat"] if m["from"] == "assistant"]


def wait_for_step(page: "Page", t: int) -> bool:
    """Wait until the step counter passes `t`; whether it went to exactly `t + 1`."""
    wait_until(
        page,
        "(t) => Number(document.getElementById('step-counter').dataset.t) > t && document.body.dataset.busy !== 'true'",
        t,
    )
    now: int = page.evaluate("Number(document.getElementById('step-counter').dataset.t)")
    return now == t + 1


def say(page: "Page", played: Played, text: str) -> None:
    """Type a chat message, send it with Enter, and wait until it shows as pending."""
    before = len([m for m in read(page)["chat"] if m["from"] == "you"])
    page.fill("#chat-input", text)
    page.press("#chat-input", "Enter")
    wait_until(page, "(n) => document.querySelectorAll('#chat-log li[data-from=\"you\"]').length > n", before)
    assert page.input_value("#chat-input") == "", "a sent message stays in the box"
    pending = [m["text"] for m in read(page)["chat"] if m["pending"]]
    assert text in pending, pending
    assert "heard at your next move" in page.inner_text("#chat-log")
    played.said.append(text)


def check_not_understood(page: "Page") -> None:
    """A sentence no template parses: the server's 422 text shows by the box, the text stays."""
    page.fill("#chat-input", NOT_UNDERSTOOD)
    page.click("#chat-send")
    wait_until(page, "document.getElementById('chat-error').textContent.length > 0")
    assert page.inner_text("#chat-error").startswith("I did not understand"), page.inner_text("#chat-error")
    assert page.input_value("#chat-input") == NOT_UNDERSTOOD
    page.fill("#chat-input", "")


def rate(page: "Page", played: Played) -> None:
    """The four ratings: submit stays disabled until all four are answered."""
    page.wait_for_selector("#trial-done:not([hidden])", timeout=STEP_TIMEOUT_MS)
    values = RATINGS[played.domain]
    items = list(values.items())
    for key, v in items[:-1]:
        page.check(f"#rate-{key}-{v}")
        assert page.is_disabled("#submit-ratings"), "submit enabled before every item is answered"
    key, v = items[-1]
    page.check(f"#rate-{key}-{v}")
    assert page.is_enabled("#submit-ratings")
    page.click("#submit-ratings")
    played.ratings = dict(values)


def screenshot(page: "Page", domain: str) -> None:
    folder = SHOTS if SHOTS is not None else Path(tempfile.gettempdir()) / "goma-study-screenshots"
    path = (folder if folder.is_absolute() else ROOT / folder) / f"study-{domain}.png"
    path.parent.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(path))
    assert path.stat().st_size > 10_000, f"{path}: an empty screenshot"


# ---- the household participant ---------------------------------------------------------------

GOAL_PART = re.compile(r"(\d+)\s+([a-z_]+)\s+(on|inside)\s+([a-z_]+\(\d+\))", re.I)


HINT = re.compile(r"([a-z_]+\(\d+\)) is (inside|on) ([a-z_]+\(\d+\))", re.I)


def class_of(name: str) -> str:
    return name.split("(", 1)[0].lower()


@dataclass
class HouseholdMemory:
    visited: Set[str] = field(default_factory=set)
    tried: Counter[str] = field(default_factory=Counter)
    placed: Dict[str, str] = field(default_factory=dict)  # object put -> where (rel target)


def household_choice(s: Dict[str, Any], mem: HouseholdMemory) -> str:
    """A simple participant: put a held goal object on its target when it can; else carry it
    there; else grab a goal object it sees; else open a closed container; else explore."""
    goals = [(int(n), cls.lower(), rel.lower(), target) for n, cls, rel, target in GOAL_PART.findall(s["goal"])]
    mem.visited.add(s["room"])
    actions: Dict[str, str] = {a["text"]: a["action"] for a in s["actions"]}

    def placed(cls: str, rel: str, target: str) -> int:
        at = f"{rel} {target}"
        here = {o["name"] for o in s["seen"] if class_of(o["name"]) == cls and o["where"] == at}
        return len(here | {o for o, where in mem.placed.items() if class_of(o) == cls and where == at})

    todo = [(cls, rel, target) for n, cls, rel, target in goals if placed(cls, rel, target) < n]
    classes = {cls for cls, _, _ in todo}

    def pick(text: str, most: int = 1_000_000) -> Optional[str]:
        if text in actions and mem.tried[text] < most:
            mem.tried[text] += 1
            return actions[text]
        return None

    held = [h for h in s["holding"] if class_of(h) in classes]
    for h in held:
        for cls, rel, target in todo:
            if cls == class_of(h):
                a = pick(f"put {h} {rel} {target}")
                if a is not None:
                    mem.placed[h] = f"{rel} {target}"
                    return a
    for h in held:
        for cls, rel, target in todo:
            if cls == class_of(h):
                a = pick(f"walk to {target}", 3)
                if a is not None:
                    return a
    if len(s["holding"]) < 2:
        wanted = [
            o
            for o in s["seen"]
            if class_of(o["name"]) in classes
            and o["name"] not in mem.placed
            and o["where"] not in {f"{rel} {target}" for cls, rel, target in todo if cls == class_of(o["name"])}
        ]
        for o in wanted:
            a = pick(f"grab {o['name']}")
            if a is not None:
                return a
        for o in wanted:
            a = pick(f"walk to {o['name']}", 2)
            if a is not None:
                return a
    # What the assistant told: `wineglass(108) is inside kitchencabinet(30).`
    for m in s["chat"]:
        if m["from"] != "assistant":
            continue
        for obj, _, place in HINT.findall(m["text"]):
            if class_of(obj) not in classes or obj in mem.placed or len(s["holding"]) >= 2:
                continue
            for text, most in ((f"grab {obj}", 2), (f"open {place}", 1), (f"walk to {place}", 1), (f"walk to {obj}", 1)):
                a = pick(text, most)
                if a is not None:
                    return a
    for o in s["seen"]:
        if o["open"] == "false" and o["object"] != "true":
            a = pick(f"open {o['name']}", 1)
            if a is not None:
                return a
            a = pick(f"walk to {o['name']}", 1)
            if a is not None:
                return a
    for room in s["rooms"]:
        if room not in mem.visited:
            a = pick(f"walk to {room}")
            if a is not None:
                return a
    mem.visited = {s["room"]}  # every room seen: go round again
    for room in s["rooms"]:
        if room != s["room"]:
            a = pick(f"walk to {room}")
            if a is not None:
                return a
    return actions.get("wait", s["actions"][0]["action"] if s["actions"] else "0")


def play_household(page: "Page") -> Played:
    played = Played("household")
    mem = HouseholdMemory()
    s = read(page)
    played.title = s["title"]
    played.steps_limit = s["limit"]
    goal_classes = [m[1].lower() for m in GOAL_PART.findall(s["goal"])]
    assert goal_classes, f"no goal parsed from {s['goal']!r}"
    check_not_understood(page)
    say(page, played, f"Help me with the {goal_classes[0]}s")
    asked = other_tab = False
    shot = False
    while not s["done"]:
        if s["t"] == 1 and not asked:
            say(page, played, f"Where is the {goal_classes[-1]}?")
            asked = True
        if s["t"] == 2 and not other_tab:
            other_tab = True
            s = step_in_another_tab(page, played, mem)
            continue
        a = household_choice(s, mem)
        button = f'#household-view button[data-action="{a}"]'
        page.eval_on_selector(button, "b => { const d = b.closest('details'); if (d) d.open = true; }")
        page.click(button)
        if wait_for_step(page, s["t"]):
            played.steps += 1
            played.actions.append(a)
        s = read(page)
        if not shot and not s["done"] and (assistant_lines(s) and s["t"] >= 3 or s["t"] >= 12):
            page.evaluate("window.scrollTo(0, 0); document.getElementById('hh-seen').scrollTop = 0")
            screenshot(page, "household")
            shot = True
    if not shot:
        screenshot(page, "household")
    played.heard = assistant_lines(s)
    played.success, played.t_end = s["success"], s["t"]
    assert played.heard, "the assistant said nothing in the chat during the household trial"
    assert not [m for m in s["chat"] if m["pending"]], "a message is still pending after the trial"
    rate(page, played)
    return played


def step_in_another_tab(page: "Page", played: Played, mem: HouseholdMemory) -> Dict[str, Any]:
    """The same link in a second tab takes a step; the first tab, now behind, clicks "wait": the
    server answers 409 with the current state, which the page shows (no step is taken). A reload
    then resumes at the same step."""
    t = read(page)["t"]
    other = page.context.new_page()
    try:
        other.goto(page.url)
        other.wait_for_selector("#household-view button[data-action]", timeout=STEP_TIMEOUT_MS)
        s2 = read(other)
        assert s2["t"] == t
        a = household_choice(s2, mem)
        other.eval_on_selector(f'#household-view button[data-action="{a}"]', "b => { const d = b.closest('details'); if (d) d.open = true; }")
        other.click(f'#household-view button[data-action="{a}"]')
        assert wait_for_step(other, t)
        played.steps += 1
        played.actions.append(a)
    finally:
        other.close()
    page.click('#hh-actions button[data-action="0"]')  # "wait", from the stale tab
    wait_until(page, "(t) => Number(document.getElementById('step-counter').dataset.t) === t + 1", t)
    assert page.is_hidden("#error-banner"), page.inner_text("#error-banner")
    page.reload()
    page.wait_for_selector("#household-view button[data-action]", timeout=STEP_TIMEOUT_MS)
    s = read(page)
    assert s["t"] == t + 1, "a reload did not resume at the server's step"
    return s


# ---- the Overcooked participant --------------------------------------------------------------

MOVES = {"up": (0, -1), "down": (0, 1), "left": (-1, 0), "right": (1, 0)}
KEYS = {"up": ["ArrowUp", "w"], "down": ["ArrowDown", "s"], "left": ["ArrowLeft", "a"], "right": ["ArrowRight", "d"]}
Cell = Tuple[int, int]


def grid_of(rows: List[str]) -> Dict[Cell, str]:
    return {(x, y): ch for y, row in enumerate(rows) for x, ch in enumerate(row)}


def find_path(grid: Dict[Cell, str], start: Cell, targets: Set[Cell]) -> Optional[Tuple[str, Cell]]:
    """BFS over floor from `start` to a floor cell next to one of `targets`: the first move to make
    (a move into the target itself when next to it) and the target reached."""
    from collections import deque

    def next_to(c: Cell) -> Optional[Tuple[str, Cell]]:
        for move, (dx, dy) in MOVES.items():
            n = (c[0] + dx, c[1] + dy)
            if n in targets:
                return move, n
        return None

    first: Dict[Cell, Optional[str]] = {start: None}
    queue = deque([start])
    while queue:
        c = queue.popleft()
        hit = next_to(c)
        if hit is not None:
            move = first[c]
            return (hit[0] if move is None else move), hit[1]
        for move, (dx, dy) in MOVES.items():
            n = (c[0] + dx, c[1] + dy)
            if n not in first and grid.get(n) == " ":
                first[n] = move if first[c] is None else first[c]
                queue.append(n)
    return None


@dataclass
class KitchenMemory:
    on_stove: Set[Cell] = field(default_factory=set)  # stoves the participant put something on


def kitchen_choice(s: Dict[str, Any], mem: KitchenMemory) -> str:
    """A simple cook for its own room: cook what cooks on its stove, chop what chops on its board,
    hand what is done over on a counter next to the hidden room, then wait."""
    grid = grid_of(s["rows"])
    legend: Dict[str, str] = s["legend"]
    me = next(c for c, ch in grid.items() if legend.get(ch) == "you")
    hidden = {c for c, ch in grid.items() if ch == "?"}
    holding = s["ocHolding"].strip().lower()
    empty_hands = holding in ("", "nothing", "—")

    def cells(pred: Any) -> Set[Cell]:
        return {c for c, ch in grid.items() if pred(ch)}

    def go(targets: Set[Cell]) -> Optional[str]:
        found = find_path(grid, me, targets)
        return None if found is None else found[0]

    if not empty_hands:
        parts = holding.split(" and ")
        fresh = [p.split("_")[0] for p in parts if p.endswith("_fresh")]
        if len(parts) == 1 and fresh and fresh[0] in COOKED:
            stoves = cells(lambda ch: ch == "S")
            found = find_path(grid, me, stoves)
            if found is not None:
                if sum(abs(a - b) for a, b in zip(me, found[1])) == 1:
                    mem.on_stove.add(found[1])
                return found[0]
        if len(parts) == 1 and fresh and fresh[0] in CHOPPED:
            a = go(cells(lambda ch: ch == "/"))
            if a is not None:
                return a
        # Done (or nothing to do with it here): a counter between the rooms, or the window.
        passes = {
            c for c, ch in grid.items() if ch == "-" and any((c[0] + dx, c[1] + dy) in hidden for dx, dy in MOVES.values())
        }
        a = go(passes) or go(cells(lambda ch: ch == "*"))
        return a or "stay"
    fresh_cells = cells(lambda ch: legend.get(ch, "").startswith("fresh "))
    a = go(fresh_cells)
    if a is not None:
        return a
    if mem.on_stove:
        a = go(set(c for c in mem.on_stove if grid.get(c) != "S"))  # something is still on it
        if a is not None:
            return a
    return "stay"


def press_while_offline(page: "Page", key: str, t: int) -> None:
    """A move whose request fails (the network is down): a visible error with Retry, the step
    counter unchanged; Retry, once the network is back, sends the same move."""
    page.route("**/step", lambda route: route.abort("connectionfailed"))
    try:
        page.keyboard.press(key)
        page.wait_for_selector("#error-banner:not([hidden])", timeout=STEP_TIMEOUT_MS)
        assert "Could not send your move" in page.inner_text("#error-text")
        assert page.is_visible("#error-retry")
        assert read(page)["t"] == t
    finally:
        page.unroute("**/step")
    page.click("#error-retry")


def play_overcooked(page: "Page") -> Played:
    played = Played("overcooked")
    mem = KitchenMemory()
    page.wait_for_selector("#oc-grid .cell", timeout=STEP_TIMEOUT_MS)
    s = read(page)
    played.title = s["title"]
    played.steps_limit = s["limit"]
    # Ask about an item that is not in the participant's room (the assistant's).
    mine = set("".join(s["rows"]))
    theirs = [m[len("fresh "):] for ch, m in s["legend"].items() if m.startswith("fresh ") and ch not in mine]
    check_not_understood(page)
    say(page, played, f"How far is your {theirs[0] if theirs else 'tomato'}?")
    page.evaluate("document.activeElement && document.activeElement.blur()")
    presses = Counter[str]()
    shot = failed_once = False
    while not s["done"]:
        move = kitchen_choice(s, mem)
        key = " " if move == "stay" else KEYS[move][presses[move] % 2]  # arrows and WASD in turn
        presses[move] += 1
        if s["t"] == 3 and not failed_once:
            failed_once = True
            press_while_offline(page, key, s["t"])
        else:
            page.keyboard.press(key)
        if wait_for_step(page, s["t"]):
            played.steps += 1
            played.actions.append(move)
        s = read(page)
        if not shot and not s["done"] and s["t"] >= 8 and s["ocHolding"] not in ("nothing", "", "—"):
            page.evaluate("window.scrollTo(0, 0)")
            screenshot(page, "overcooked")
            shot = True
    if not shot:
        screenshot(page, "overcooked")
    played.heard = assistant_lines(s)
    played.success, played.t_end = s["success"], s["t"]
    assert played.heard, "the assistant said nothing in the chat during the Overcooked trial"
    rate(page, played)
    return played


# ---- the test --------------------------------------------------------------------------------


def test_a_scripted_participant_plays_both_domains_and_the_database_holds_what_it_did(
    goma_bin: Path, tmp_path: Path
) -> None:
    require_browser()
    from playwright.sync_api import sync_playwright  # type: ignore[import-not-found, unused-ignore]

    started = time.monotonic()
    parts = [household_part(["goma"], [HOUSEHOLD_SCENARIO]), overcooked_part(["goma"], [OVERCOOKED_LEVEL])]
    page_errors: List[str] = []
    with StudyServer.start(goma_bin, tmp_path, parts) as server:
        participant = server.new_participant()
        token = str(participant["token"])
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=str(CHROMIUM), headless=True, args=CHROMIUM_FLAGS)
            try:
                context = browser.new_context(viewport={"width": 1280, "height": 800})
                page = context.new_page()
                page.on("pageerror", lambda e: page_errors.append(str(e)))
                # The pages keep to their Content Security Policy: a violation is an error too.
                page.on("console", lambda m: page_errors.append(m.text) if "Content Security Policy" in m.text else None)
                page.goto(server.link(participant))
                page.click("#consent-agree")
                page.wait_for_selector("#hh-actions button[data-action]", timeout=STEP_TIMEOUT_MS)
                assert page.inner_text("#trial-title") == "Trial 1 of 2 — Assistant A"
                household = play_household(page)
                page.wait_for_selector("#oc-grid .cell", timeout=STEP_TIMEOUT_MS)
                assert page.inner_text("#trial-title") == "Trial 2 of 2 — Assistant B"
                overcooked = play_overcooked(page)
                page.wait_for_selector("#screen-thanks:not([hidden])", timeout=STEP_TIMEOUT_MS)
                # A reload resumes where the server says: still the thank-you.
                page.reload()
                page.wait_for_selector("#screen-thanks:not([hidden])", timeout=STEP_TIMEOUT_MS)
            finally:
                browser.close()
        info = server.participant_get(token)
        assert info["finished"] is True and all(t["done"] and t["rated"] for t in info["trials"]), info
        assert server.stop() is not None
    assert page_errors == []
    played = {"household": household, "overcooked": overcooked}
    for p in played.values():
        print(
            f"{p.domain}: {p.steps} steps ({'goal reached' if p.success else 'step limit'}, t={p.t_end}/"
            f"{p.steps_limit}), said {p.said}, heard {p.heard}"
        )
    print(f"browser test took {time.monotonic() - started:.1f} s")
    check_database(server.db, token, played)


def check_database(db: Path, token: str, played: Dict[str, Played]) -> None:
    """The SQLite file holds exactly the steps, messages and ratings the participant made."""
    conn = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        conn.row_factory = sqlite3.Row
        assert conn.execute("PRAGMA user_version").fetchone()[0] >= 1
        (pid,) = conn.execute("SELECT id FROM participants WHERE token = ?", (token,)).fetchone()
        trials = {row["domain"]: row for row in conn.execute("SELECT * FROM trials WHERE participant = ?", (pid,))}
        assert sorted(trials) == ["household", "overcooked"], [dict(r) for r in trials.values()]
        for domain, p in played.items():
            trial = trials[domain]["id"]
            steps = conn.execute("SELECT t, human_action FROM steps WHERE trial = ? ORDER BY t", (trial,)).fetchall()
            assert [r["t"] for r in steps] == list(range(p.steps)), (domain, len(steps), p.steps)
            assert [r["human_action"] for r in steps] == p.actions, domain
            assert p.steps == p.t_end
            rows = conn.execute("SELECT sender, text, heard_at FROM messages WHERE trial = ? ORDER BY id", (trial,)).fetchall()
            mine = [r["text"] for r in rows if r["sender"] == "participant"]
            theirs = [r["text"] for r in rows if r["sender"] == "assistant"]
            assert mine == p.said, (domain, mine, p.said)
            assert all(r["heard_at"] is not None for r in rows), "a message was never heard"
            assert theirs == p.heard, (domain, theirs, p.heard)
            ratings = conn.execute("SELECT * FROM ratings WHERE trial = ?", (trial,)).fetchall()
            assert len(ratings) == 1, (domain, [dict(r) for r in ratings])
            assert {k: ratings[0][k] for k in p.ratings} == p.ratings
            record = json.loads(trials[domain]["record"])
            assert (record["steps"], record["success"]) == (p.t_end, p.success), record
            assert trials[domain]["method"] == "goma"
    finally:
        conn.close()
