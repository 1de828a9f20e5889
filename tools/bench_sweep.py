"""Benchmark of goma.sweep's backends on this machine (a benchmark, not a test): records per
second of the same grid on threads (``local``) and on a local Ray, each with 1 and 2 workers, the
median of ``--reps`` runs into fresh folders; Ray's start-up is timed apart. Then the two costs
that bound a sweep beyond one machine: the driver's work per shard (appending its records,
finishing cells), and Ray's round trip of an empty task.

    python tools/bench_sweep.py [--reps 3] [--workers 1,2] [--json]

Build the module with ``maturin develop --release`` first: a debug build measures the compiler.
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any, Dict, List

import goma
from goma import _goma

#: The issue-13 household conditions at three levels of what the human knows, with no-comm,
#: goma and the oracle's bound, two base seeds: 6 cells, 600 episodes.
GRID: Dict[str, Any] = {
    "conditions": ["household:human_knows=0", "household:human_knows=0.15", "household:human_knows=0.5"],
    "methods": ["no-comm", "goma", "oracle"],
    "runs": 1,
    "seeds": [0, 1],
}


def timed_sweep(backend: str, workers: int, reps: int) -> Dict[str, Any]:
    import ray

    seconds: List[float] = []
    start_up = 0.0
    episodes = 0
    for _ in range(reps):
        out = Path(tempfile.mkdtemp(prefix="goma-bench-sweep-"))
        if backend == "ray":
            t = time.perf_counter()
            ray.init(num_cpus=workers, include_dashboard=False, logging_level="warning")
            start_up = time.perf_counter() - t
        try:
            t = time.perf_counter()
            r = goma.sweep(GRID, out=out, backend=backend, workers=workers, progress=False)
            seconds.append(time.perf_counter() - t)
            episodes = r["episodes"]
        finally:
            if backend == "ray":
                ray.shutdown()
            shutil.rmtree(out, ignore_errors=True)
    median = statistics.median(seconds)
    return {
        "backend": backend,
        "workers": workers,
        "episodes": episodes,
        "seconds_median": median,
        "seconds": seconds,
        "records_per_s": episodes / median,
        "ray_start_s": start_up if backend == "ray" else None,
    }


def driver_cost(shard_size: int = 16) -> Dict[str, float]:
    """Seconds the driver spends per shard beside the episodes: appending a shard's records to
    its cell's journal (and, once per cell, finishing it)."""
    cells = _goma.sweep_cells(GRID)
    out = Path(tempfile.mkdtemp(prefix="goma-bench-driver-"))
    try:
        lines = {}
        folder = _goma.SweepFolder(str(out), GRID, cells)
        for i in range(len(cells)):
            episodes = [tuple(e) for e in folder.open_cell(i)["episodes"]]
            lines[i] = [_goma.run_shard(cells[i], episodes[k : k + shard_size]) for k in range(0, len(episodes), shard_size)]
        t = time.perf_counter()
        shards = 0
        for i, chunks in lines.items():
            for chunk in chunks:
                folder.append(i, chunk)
                shards += 1
            folder.finish_cell(i)
        folder.finish()
        elapsed = time.perf_counter() - t
        folder.close()
        return {"shards": shards, "seconds_per_shard": elapsed / shards}
    finally:
        shutil.rmtree(out, ignore_errors=True)


def ray_round_trip(tasks: int = 500) -> Dict[str, float]:
    """Seconds per empty Ray task, submitted and gathered by one driver (2 local CPUs)."""
    import ray

    ray.init(num_cpus=2, include_dashboard=False, logging_level="warning")
    try:
        nothing = ray.remote(lambda: None)
        ray.get([nothing.remote() for _ in range(50)])  # workers up
        t = time.perf_counter()
        ray.get([nothing.remote() for _ in range(tasks)])
        return {"tasks": tasks, "seconds_per_task": (time.perf_counter() - t) / tasks}
    finally:
        ray.shutdown()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--workers", default="1,2")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    rows = [timed_sweep(b, int(w), args.reps) for b in ("local", "ray") for w in args.workers.split(",")]
    report = {"grid": GRID, "sweeps": rows, "driver": driver_cost(), "ray_task": ray_round_trip()}
    if args.json:
        print(json.dumps(report, indent=2))
        return
    base = {r["workers"]: r["records_per_s"] for r in rows if r["backend"] == "local"}
    for r in rows:
        start = f", Ray start {r['ray_start_s']:.1f} s (not counted)" if r["ray_start_s"] is not None else ""
        print(
            f"{r['backend']:<5} {r['workers']} worker(s): {r['episodes']} episodes in {r['seconds_median']:.2f} s "
            f"(median of {len(r['seconds'])}), {r['records_per_s']:.1f} records/s, "
            f"x{r['records_per_s'] / base[r['workers']]:.2f} of local{start}"
        )
    d, t = report["driver"], report["ray_task"]
    print(f"driver: {1000 * d['seconds_per_shard']:.2f} ms per shard of 16 ({d['shards']} shards)")
    print(f"ray: {1000 * t['seconds_per_task']:.2f} ms per empty task ({t['tasks']} tasks)")


if __name__ == "__main__":
    main()
