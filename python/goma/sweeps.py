"""Sweeps: a grid of experiments on this machine or on a Ray cluster, resumable, with tables.

A grid (a dict, or a TOML, YAML or JSON file) names axes; every point is a *cell*, one ``goma
eval`` run (one domain, its settings, base seed and scenarios, every method)::

    conditions = ["household:human_knows=0", "household:human_knows=0.5"]
    methods = ["no-comm", "goma", "oracle"]   # or a table by domain
    runs = 1                                   # per scenario (default: the domain's)
    seeds = [0, 1]                             # base seeds, one cell each (default [0])
    [settings]                                 # setting axes, crossed with each condition
    particles = [20, 50]                       # whose domain takes them
    [scenarios]                                # scenario files or folders per domain
    household = ["/data/wah/episodes"]         # (default: the built-in ones); a list is an axis

:func:`sweep` splits each cell's episodes into shards of ``(scenario, method, run)`` and runs
them on threads of this process (``backend="local"``) or as Ray tasks (``backend="ray"``: a
local Ray started for the call, one already started with ``ray.init``, or the cluster at
``address``). Episodes are deterministic, so a shard gives the same records wherever it runs.
Records stream into ``out/<cell>/episodes.jsonl`` as shards finish; once a cell has every
episode its folder is exactly what ``goma eval --out`` writes for it (records in order,
``summary.json``). ``out/grid.json`` and ``out/grid.md`` hold the grid table (``goma plot
out`` draws it). Running the same sweep into the same folder again resumes it: finished
shards are skipped and no record is written twice. ``python -m goma sweep GRID --out DIR
[--ray ADDRESS]`` and ``goma sweep`` are the same on the command line.
"""

from __future__ import annotations

import argparse
import concurrent.futures as futures
import json
import logging
import os
import pathlib
import sys
import time
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

from . import _goma
from ._goma import SettingsError, SweepError

PathLike = Union[str, "os.PathLike[str]"]
GridLike = Union[Mapping[str, Any], PathLike]
Episode = Tuple[str, str, int]

#: Episodes a shard runs unless told otherwise: small enough to spread a cell over many
#: workers and to lose little to a lost worker, big enough that a Ray task's overhead (a few ms)
#: stays small beside its episodes (household ~20 ms each, Overcooked ~6 ms on one core).
DEFAULT_SHARD_SIZE = 16

#: Ray retries of a shard whose worker died (a lost node, a killed process).
DEFAULT_RETRIES = 3

__all__ = ["DEFAULT_RETRIES", "DEFAULT_SHARD_SIZE", "load_grid", "main", "sweep"]


def load_grid(grid: GridLike) -> Tuple[Dict[str, Any], Optional[str]]:
    """The grid document and the folder its relative scenario paths are taken from.

    ``grid`` is a mapping, or a ``.toml``, ``.yaml``/``.yml`` (with PyYAML) or ``.json`` file.
    Raises :class:`goma.SettingsError` naming the file and what is wrong with it.
    """
    if isinstance(grid, Mapping):
        return dict(grid), None
    path = pathlib.Path(os.fspath(grid))
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise SettingsError(f"{path}: cannot read the grid: {e}") from None
    try:
        doc = _parse(path, text)
    except SettingsError:
        raise
    except Exception as e:  # each format's own parse error, with its line
        raise SettingsError(f"{path}: not a valid grid file: {e}") from None
    if not isinstance(doc, dict):
        raise SettingsError(f"{path}: a grid is a table of axes, not {type(doc).__name__}")
    return doc, str(path.parent)


def _parse(path: pathlib.Path, text: str) -> Any:
    suffix = path.suffix.lower()
    if suffix == ".toml":
        if sys.version_info >= (3, 11):
            import tomllib
        else:  # pragma: no cover - the package depends on tomli there
            import tomli as tomllib
        return tomllib.loads(text)
    if suffix in (".yaml", ".yml"):
        try:
            import yaml
        except ImportError:
            raise SettingsError(f"{path}: reading YAML needs PyYAML (pip install pyyaml), or write the grid as TOML") from None
        return yaml.safe_load(text)
    if suffix == ".json":
        return json.loads(text)
    raise SettingsError(f"{path}: a grid file ends .toml, .yaml, .yml or .json")


class _Shard:
    """Episodes of one cell run together; ``missing`` are those the folder lacks."""

    def __init__(self, cell: int, number: int, missing: List[Episode]) -> None:
        self.cell = cell
        self.number = number
        self.missing = missing


class _Plan:
    """What a sweep still runs: its ``shards``, the episodes each cell still needs
    (``remaining``), how many shards are done (``skipped``), its episodes in all (``total``) and
    each cell's name in the table (``labels``)."""

    def __init__(self) -> None:
        self.shards: List[_Shard] = []
        self.remaining: List[int] = []
        self.labels: List[str] = []
        self.skipped = 0
        self.total = 0


def _plan(folder: Any, cells: List[Dict[str, Any]], shard_size: int) -> _Plan:
    """The sweep's :class:`_Plan`.

    A cell's episodes, in ``goma eval``'s order, are cut into shards of ``shard_size``; a
    shard whose episodes are all in the folder is skipped, one cut short by a kill runs only
    the episodes it lacks.
    """
    plan = _Plan()
    for i, _ in enumerate(cells):
        state = folder.open_cell(i)
        pending = {tuple(e) for e in state["pending"]}
        episodes = [tuple(e) for e in state["episodes"]]
        plan.remaining.append(len(pending))
        plan.labels.append(state["label"])
        plan.total += len(episodes)
        for k in range(0, len(episodes), shard_size):
            missing = [e for e in episodes[k : k + shard_size] if e in pending]
            if missing:
                plan.shards.append(_Shard(i, k // shard_size, missing))
            else:
                plan.skipped += 1
    return plan


def _run_shard(cell: Dict[str, Any], episodes: List[Episode]) -> Tuple[str, List[str]]:
    """One shard where it runs: goma's version and the records as lines of ``episodes.jsonl``."""
    from goma import _goma as native

    return native.__version__, native.run_shard(cell, episodes)


Outcome = Union[Tuple[str, List[str]], BaseException]


class _Local:
    """Shards on ``workers`` threads of this process (the episodes run without the GIL)."""

    def __init__(self, workers: Optional[int]) -> None:
        self.workers = workers or os.cpu_count() or 1
        self.pool = futures.ThreadPoolExecutor(max_workers=self.workers, thread_name_prefix="goma-sweep")

    def run(self, cells: List[Dict[str, Any]], shards: List[_Shard]) -> Iterator[Tuple[_Shard, Outcome]]:
        running = {self.pool.submit(_run_shard, cells[s.cell], s.missing): s for s in shards}
        while running:
            done, _ = futures.wait(running, timeout=0.2, return_when=futures.FIRST_COMPLETED)
            for f in done:
                shard = running.pop(f)
                error = f.exception()
                yield shard, (error if error is not None else f.result())

    def close(self) -> None:
        self.pool.shutdown(wait=False, cancel_futures=True)


class _Ray:
    """Shards as Ray tasks: on the Ray this process already started, or on a local one started
    for the sweep (``workers`` CPUs), or on the cluster at ``address``."""

    def __init__(self, address: Optional[str], workers: Optional[int], retries: int) -> None:
        try:
            import ray
        except ImportError:
            raise SettingsError('backend="ray" needs Ray: pip install "goma[ray]"') from None
        self.ray = ray
        self.started = not ray.is_initialized()
        if self.started:
            if address is None or address == "local":  # on loopback, as every server of goma
                ray.init(
                    num_cpus=workers,
                    include_dashboard=False,
                    logging_level=logging.WARNING,
                    _node_ip_address="127.0.0.1",
                )
            else:
                ray.init(address=address, logging_level=logging.WARNING)
        self.task = ray.remote(num_cpus=1, max_retries=retries)(_run_shard)
        self.window = 4 * max(1, int(ray.cluster_resources().get("CPU", 1)))
        self.refs: Dict[Any, _Shard] = {}

    def run(self, cells: List[Dict[str, Any]], shards: List[_Shard]) -> Iterator[Tuple[_Shard, Outcome]]:
        ray = self.ray
        cell_refs = {i: ray.put(c) for i, c in enumerate(cells)}
        queue = list(shards)
        queue.reverse()
        while queue or self.refs:
            while queue and len(self.refs) < self.window:
                s = queue.pop()
                self.refs[self.task.remote(cell_refs[s.cell], s.missing)] = s
            ready, _ = ray.wait(list(self.refs), num_returns=1, timeout=0.2)
            for ref in ready:
                shard = self.refs.pop(ref)
                try:
                    outcome: Outcome = ray.get(ref)
                except Exception as e:
                    outcome = _cause(e)
                yield shard, outcome

    def close(self) -> None:
        for ref in self.refs:
            self.ray.cancel(ref, force=True)
        self.refs.clear()
        if self.started:
            self.ray.shutdown()


def _cause(e: BaseException) -> BaseException:
    """A Ray task's own exception when it raised one (a GomaError), else Ray's (a lost worker)."""
    cause = getattr(e, "cause", None)
    return cause if isinstance(cause, BaseException) else e


class _Progress:
    """A progress line on stderr: cells and episodes done, the rate, ETA and failures. On a
    terminal it is redrawn in place; otherwise a line when a cell finishes, at most every 10 s."""

    def __init__(self, cells: int, episodes: int, done_cells: int, done_episodes: int, shown: bool) -> None:
        self.cells, self.episodes = cells, episodes
        self.done_cells, self.done_episodes = done_cells, done_episodes
        self.resumed = done_episodes
        self.failures = 0
        self.shown = shown
        self.tty = shown and sys.stderr.isatty()
        self.start = self.last = time.monotonic()

    def line(self) -> str:
        elapsed = time.monotonic() - self.start
        ran = self.done_episodes - self.resumed
        rate = ran / elapsed if elapsed > 0 else 0.0
        left = self.episodes - self.done_episodes
        eta = f"{left / rate:.0f} s" if rate > 0 else "?"
        width = 24
        filled = width * self.done_episodes // max(1, self.episodes)
        bar = "#" * filled + "." * (width - filled)
        return (
            f"sweep [{bar}] cells {self.done_cells}/{self.cells}, episodes {self.done_episodes}/{self.episodes}, "
            f"{rate:.1f}/s, ETA {eta}, failures {self.failures}"
        )

    def update(self, episodes: int = 0, cells: int = 0, failures: int = 0) -> None:
        self.done_episodes += episodes
        self.done_cells += cells
        self.failures += failures
        if not self.shown:
            return
        now = time.monotonic()
        if self.tty:
            print("\r" + self.line(), end="", file=sys.stderr, flush=True)
        elif cells or failures or now - self.last >= 10:
            print(self.line(), file=sys.stderr, flush=True)
            self.last = now

    def close(self) -> None:
        if self.tty:
            print(file=sys.stderr)


def _checked_count(name: str, value: Optional[int]) -> Optional[int]:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise SettingsError(f"{name}: a whole number of at least 1, got {value!r}")
    return value


def sweep(
    grid: GridLike,
    *,
    out: PathLike,
    backend: str = "local",
    address: Optional[str] = None,
    workers: Optional[int] = None,
    shard_size: int = DEFAULT_SHARD_SIZE,
    retries: int = DEFAULT_RETRIES,
    force: bool = False,
    progress: bool = True,
) -> Dict[str, Any]:
    """Run every cell of ``grid`` into the folder ``out`` and return what was done.

    ``backend="local"`` runs shards on ``workers`` threads (all cores when None);
    ``backend="ray"`` as Ray tasks (``pip install "goma[ray]"``): on the Ray this process
    started (``ray.init``), else on a local Ray of ``workers`` CPUs started for the call (and
    shut down after it), or on the cluster at ``address`` (``"auto"``, ``"ray://host:10001"``,
    ...; every node needs the same goma version and the scenario files at the same paths, which
    shards check). A shard whose worker dies is retried ``retries`` times by Ray.

    ``out`` is a new or empty folder, or one holding this same sweep (resumed: finished shards
    are skipped, episodes a kill cut short rerun, nothing written twice); another grid's folder
    is refused unless ``force`` (start afresh). Returns ``{"out": path, "cells": [{"name",
    "label", "summary"}], "table": the grid table, "shards", "skipped", "ran", "episodes" (run
    now), "resumed" (episodes found done), "failures": [], "seconds"}``. Shards that fail (a
    malformed scenario on a worker, a worker lost for good) do not stop the others: everything
    else is written, then :class:`goma.SweepError` names them; running the sweep again retries
    only them. Ctrl-C stops it (the records of finished shards are kept) and raises
    ``KeyboardInterrupt``; shards running on this machine's threads finish in the background.
    """
    started = time.monotonic()
    if backend not in ("local", "ray"):
        raise SettingsError(f"backend: 'local' or 'ray', got {backend!r}")
    if address is not None and backend != "ray":
        raise SettingsError("address: only for backend='ray'")
    workers = _checked_count("workers", workers)
    shard_size = _checked_count("shard_size", shard_size) or DEFAULT_SHARD_SIZE
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise SettingsError(f"retries: a whole number of at least 0, got {retries!r}")
    doc, base = load_grid(grid)
    cells: List[Dict[str, Any]] = _goma.sweep_cells(doc, base)
    folder = _goma.SweepFolder(os.fspath(out), doc, cells, force=force)
    try:
        return _run(folder, cells, out, backend, address, workers, shard_size, retries, progress, started)
    finally:
        folder.close()


def _run(
    folder: Any,
    cells: List[Dict[str, Any]],
    out: PathLike,
    backend: str,
    address: Optional[str],
    workers: Optional[int],
    shard_size: int,
    retries: int,
    progress: bool,
    started: float,
) -> Dict[str, Any]:
    """The body of :func:`sweep` once its folder is claimed."""
    plan = _plan(folder, cells, shard_size)
    shards, remaining = plan.shards, plan.remaining
    summaries: Dict[int, Dict[str, Any]] = {}
    bar = _Progress(len(cells), plan.total, 0, plan.total - sum(remaining), progress)

    def finish(i: int) -> None:
        summaries[i] = json.loads(folder.finish_cell(i))
        bar.update(cells=1)

    for i, left in enumerate(remaining):
        if left == 0:
            finish(i)
    failures: List[Dict[str, Any]] = []
    ran = 0
    runner: Union[_Local, _Ray] = _Ray(address, workers, retries) if backend == "ray" else _Local(workers)
    try:
        for shard, outcome in runner.run(cells, shards):
            failure = _failure(shard, cells, outcome)
            if failure is not None:
                failures.append(failure)
                bar.update(failures=1)
                continue
            assert not isinstance(outcome, BaseException)
            folder.append(shard.cell, outcome[1])
            ran += 1
            remaining[shard.cell] -= len(shard.missing)
            bar.update(episodes=len(shard.missing))
            if remaining[shard.cell] == 0:
                finish(shard.cell)
    except KeyboardInterrupt:
        folder.finish()  # the table of the cells finished so far
        raise
    finally:
        runner.close()
        bar.close()
    table = folder.finish()
    result = {
        "out": pathlib.Path(os.fspath(out)),
        "cells": [
            {"name": c["name"], "label": plan.labels[i], "summary": summaries.get(i)} for i, c in enumerate(cells)
        ],
        "table": table,
        "shards": len(shards) + plan.skipped,
        "skipped": plan.skipped,
        "ran": ran,
        "episodes": bar.done_episodes - bar.resumed,
        "resumed": bar.resumed,
        "failures": failures,
        "seconds": time.monotonic() - started,
    }
    if failures:
        first = failures[0]
        raise SweepError(
            f"{len(failures)} of {len(shards)} shards failed (first: cell {first['cell']}, shard {first['shard']}: "
            f"{first['error']}); everything else is in {os.fspath(out)}; run the same sweep again to retry them"
        )
    return result


def _failure(shard: _Shard, cells: List[Dict[str, Any]], outcome: Outcome) -> Optional[Dict[str, Any]]:
    """What went wrong with a shard, or None when it gave records of this goma version."""
    if isinstance(outcome, BaseException):
        if isinstance(outcome, (KeyboardInterrupt, SystemExit)):
            raise outcome
        error = f"{type(outcome).__name__}: {outcome}"
    elif outcome[0] != _goma.__version__:
        error = f"the worker runs goma {outcome[0]}, this sweep goma {_goma.__version__}"
    else:
        return None
    return {"cell": cells[shard.cell]["name"], "shard": shard.number, "episodes": len(shard.missing), "error": error}


def main(argv: Optional[Sequence[str]] = None, prog: str = "python -m goma sweep") -> int:
    """``python -m goma sweep GRID --out DIR [--ray ADDRESS]``: :func:`sweep` on the command line.

    Prints the grid table on stdout and progress on stderr; exits 0, 1 on an error (named on
    stderr), 130 on Ctrl-C.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["--prog"] and len(argv) > 1:  # the name `goma sweep` runs it under
        prog, argv = argv[1], argv[2:]
    parser = argparse.ArgumentParser(prog=prog, description="Run a grid of goma experiments, resumably, here or on Ray.")
    parser.add_argument("grid", help="the grid: a .toml, .yaml/.yml or .json file")
    parser.add_argument("--out", required=True, help="results folder (rerun the same sweep into it to resume)")
    parser.add_argument(
        "--ray",
        metavar="ADDRESS",
        help='run the shards on Ray: "local" starts one here, else a cluster address ("auto", "ray://HOST:10001")',
    )
    parser.add_argument("--workers", type=int, help="threads, or a local Ray's CPUs (default: all cores)")
    parser.add_argument("--shard-size", type=int, default=DEFAULT_SHARD_SIZE, help="episodes per shard (default: %(default)s)")
    parser.add_argument("--retries", type=int, default=DEFAULT_RETRIES, help="Ray retries of a shard whose worker died")
    parser.add_argument("--force", action="store_true", help="start afresh in a folder that holds something else")
    parser.add_argument("--quiet", action="store_true", help="no progress line")
    args = parser.parse_args(argv)
    backend, address = ("ray", None if args.ray == "local" else args.ray) if args.ray else ("local", None)
    try:
        result = sweep(
            args.grid,
            out=args.out,
            backend=backend,
            address=address,
            workers=args.workers,
            shard_size=args.shard_size,
            retries=args.retries,
            force=args.force,
            progress=not args.quiet,
        )
    except KeyboardInterrupt:
        print(f"{prog}: stopped; the finished shards are kept in {args.out}: run it again to go on", file=sys.stderr)
        return 130
    except _goma.GomaError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 1
    print(result["table"], end="")
    print(
        f"{len(result['cells'])} cells, {result['episodes']} episodes run ({result['resumed']} resumed, "
        f"{result['skipped']} of {result['shards']} shards skipped) in {result['seconds']:.1f} s; results in {args.out}",
        file=sys.stderr,
    )
    return 0

