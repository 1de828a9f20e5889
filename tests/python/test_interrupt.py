"""Ctrl-C during long native work raises ``KeyboardInterrupt`` (not a goma error) and the
interpreter goes on: ``goma.evaluate`` stops after the episodes in flight; a long assistant step
and ``goma.run_episode`` return at once, and the interrupted step leaves its assistant as it was."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from typing import List, Tuple

import pytest

SCRIPT = """
import goma, time
print("started", flush=True)
start = time.monotonic()
try:
    goma.evaluate(runs=50)          # both domains, minutes of work
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted after", round(time.monotonic() - start, 2), flush=True)
print(goma.run_episode("overcooked", "single")["steps"] > 0, flush=True)
"""


def test_ctrl_c_stops_evaluate_after_the_episodes_in_flight() -> None:
    p = subprocess.Popen([sys.executable, "-c", SCRIPT], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout is not None
        assert p.stdout.readline().strip() == "started"
        time.sleep(1.0)
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=60)
        stopped = time.monotonic() - sent
    finally:
        p.kill()
    lines = out.strip().splitlines()
    assert lines[0].startswith("interrupted after"), (out, err)
    assert lines[-1] == "True", "the interpreter and goma work on after the interrupt"
    assert stopped < 30, f"took {stopped:.1f} s to stop"


STEP_SCRIPT = """
import goma, time

def team():
    world = goma.HouseholdWorld()
    human = goma.HouseholdHuman(world, asks_for_help=True)
    assistant = goma.HouseholdAssistant(world, "goma", settings={"particles": 2000})
    h, says = human.step(world)
    return world, assistant, h, says

world, assistant, h, says = team()
before = assistant.mind()
print("started", flush=True)
start = time.monotonic()
try:
    assistant.step(world, says, human_action=h)   # the request heard: seconds of planning
    print("finished after", round(time.monotonic() - start, 2), flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
print("unchanged" if assistant.mind() == before else "changed", flush=True)
start = time.monotonic()
after = assistant.step(world, says, human_action=h)
print("took", round(time.monotonic() - start, 2), flush=True)
world2, other, h2, says2 = team()
same = after == other.step(world2, says2, human_action=h2) and assistant.mind() == other.mind()
print("same" if same else "different", flush=True)
"""

EPISODE_SCRIPT = """
import goma
print("started", flush=True)
try:
    goma.run_episode("household", "goma", particles=2000)
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
print(goma.run_episode("overcooked", "single")["steps"] > 0, flush=True)
"""


def interrupted(script: str, after: float) -> Tuple[List[str], float]:
    """Run `script`, send SIGINT `after` seconds after it printed "started": its lines after
    that, and how long after the signal the first of them came."""
    with subprocess.Popen(
        [sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    ) as p:
        assert p.stdout is not None and p.stderr is not None
        try:
            assert p.stdout.readline().strip() == "started"
            time.sleep(after)
            sent = time.monotonic()
            p.send_signal(signal.SIGINT)
            lines = [p.stdout.readline().strip()]
            seen = time.monotonic() - sent
            # Line by line: `communicate` would lose what `readline` buffered.
            lines += [line.strip() for line in p.stdout]
            err = p.stderr.read()
            p.wait(timeout=120)
        finally:
            p.kill()
    assert p.returncode == 0, err
    return lines, seen


def test_ctrl_c_stops_a_long_assistant_step_at_once_and_the_step_never_happened() -> None:
    lines, seen = interrupted(STEP_SCRIPT, 0.3)
    if lines[0].startswith("finished"):
        pytest.skip(f"the step ({lines[0]}) ended before the signal came: a fast build")
    assert lines[0] == "interrupted", lines
    assert seen < 2.0, f"took {seen:.2f} s to stop"
    assert lines[1] == "unchanged", "an interrupted step changes nothing"
    took = float(lines[2].split()[1])
    assert took > 0.3, f"the whole step ({took} s) is longer than the wait before the signal"
    assert lines[3] == "same", "the same step afterwards gives what an uninterrupted assistant gives"


def test_ctrl_c_stops_run_episode_at_once() -> None:
    lines, seen = interrupted(EPISODE_SCRIPT, 0.3)
    assert lines[0] == "interrupted", lines
    assert seen < 2.0, f"took {seen:.2f} s to stop"
    assert lines[-1] == "True", "the interpreter and goma work on after the interrupt"
