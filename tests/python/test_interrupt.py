"""Ctrl-C during a long ``goma.evaluate``: it stops after the episodes in flight and raises
``KeyboardInterrupt`` (not a goma error), and the interpreter goes on."""

from __future__ import annotations

import signal
import subprocess
import sys
import time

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
