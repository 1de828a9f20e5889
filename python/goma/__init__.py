"""goma: an embodied assistant that decides when to speak, what to share and what to ask.

Goal-Oriented Mental Alignment (GOMA) on two domains — a VirtualHome-style household and a
two-room Overcooked kitchen with cooling dishes — with the paper's baselines. This package runs
episodes and whole evaluations with the same engine as the ``goma`` command line tool, so the
same seed gives the same records::

    import goma
    record = goma.run_episode("overcooked", "goma", scenario="burger")
    result = goma.evaluate("overcooked", ["single", "no-comm", "goma"], runs=2)
    result["summary"]["domains"]["overcooked"]["methods"]["goma"]["cost_mean"]

GOMA's settings (``particles``, ``beta``, ``epsilon``, ``h_max``, ``comm_cost``; goma-value's
play-outs: ``playouts``, ``horizon``, ``candidates``, ``confidence``) and the domains'
(household: ``human_knows``, ``assistant_knows``, ``known_goal``, ``knowledge="random"`` or
``"complementary"``; Overcooked: ``planner="eager"`` or ``"prior"``, ``dawdle``, ``ask_every``) are
keyword arguments. Pictures: :func:`plot` draws the paper's Fig. 3 from a results folder or
what :func:`evaluate` returns, :func:`render_episode` a household floor plan (SVG/PNG) or an
Overcooked episode (GIF/PNG), methods side by side (the same code as ``goma plot`` and ``goma
render``). :data:`EXAMPLE_EPISODE` is a tiny household episode file to try ``path=`` with. Every error is a :class:`GomaError`; an object
called while another call of it runs (from another thread) raises :class:`BusyError`. PettingZoo
environments are in :mod:`goma.envs` (``pip install goma[envs]``), translators to and from
natural language (and an LLM chat adapter) in :mod:`goma.llm`. :func:`sweep` runs a grid of
experiments on this machine or on Ray (``pip install goma[ray]``), resumably (:mod:`goma.sweeps`).
"""

from __future__ import annotations

from typing import Any, Dict, Mapping, Optional, Sequence, Union
import os
import pathlib

from . import _goma
from ._goma import (
    ActionError,
    BusyError,
    EpisodeError,
    GomaError,
    HouseholdAssistant,
    HouseholdHuman,
    HouseholdWorld,
    LevelError,
    MessageError,
    OvercookedAssistant,
    OvercookedHuman,
    OvercookedKitchen,
    PictureError,
    SettingsError,
    SweepError,
    builtin_scenarios,
)

from .llm import CallbackError
from .sweeps import sweep

__version__: str = _goma.__version__

#: A tiny household episode in the WAH format (one kitchen, a table to set), shipped with the
#: package: ``goma.run_episode("household", path=goma.EXAMPLE_EPISODE)``.
EXAMPLE_EPISODE: pathlib.Path = pathlib.Path(__file__).parent / "data" / "tiny_kitchen.json"

__all__ = [
    "ActionError",
    "BusyError",
    "CallbackError",
    "EXAMPLE_EPISODE",
    "EpisodeError",
    "GomaError",
    "HouseholdAssistant",
    "HouseholdHuman",
    "HouseholdWorld",
    "LevelError",
    "MessageError",
    "OvercookedAssistant",
    "OvercookedHuman",
    "OvercookedKitchen",
    "PictureError",
    "SettingsError",
    "SweepError",
    "builtin_scenarios",
    "evaluate",
    "plot",
    "render_episode",
    "run_episode",
    "sweep",
    "__version__",
]

PathLike = Union[str, "os.PathLike[str]"]


def run_episode(
    domain: str,
    method: str = "goma",
    *,
    scenario: Optional[str] = None,
    path: Optional[PathLike] = None,
    run: int = 0,
    seed: int = 0,
    log: bool = False,
    **settings: Union[float, int, bool, str],
) -> Dict[str, Any]:
    """Run one episode and return its record, as one line of ``episodes.jsonl``.

    ``domain`` is ``"household"`` or ``"overcooked"``. The scenario is a built-in one by name
    (``scenario``; see :func:`builtin_scenarios`), or the first of a level / episode file or
    folder (``path``), or the domain's first built-in. ``log=True`` adds ``"log"``: the step log
    ``goma overcooked run`` / ``goma household run`` print, one dict a step with the same keys in
    both domains (``t``, ``human``, ``assistant``, ``messages``, ``goal``, ``belief``, ``scores``,
    ``state``; "Step logs" in docs/guide/src/usage.md says what each holds). Ctrl-C raises
    ``KeyboardInterrupt`` within a tenth of a second; the episode itself cannot be stopped
    part-way: it runs on to its end in the background, its record dropped.
    """
    return _goma.run_episode(
        domain,
        method,
        scenario=scenario,
        path=None if path is None else os.fspath(path),
        run=run,
        seed=seed,
        settings=settings,
        log=log,
    )


def evaluate(
    domain: Optional[str] = None,
    methods: Optional[Sequence[str]] = None,
    *,
    runs: Optional[int] = None,
    seed: int = 0,
    path: Optional[PathLike] = None,
    jobs: Optional[int] = None,
    **settings: Union[float, int, bool, str],
) -> Dict[str, Any]:
    """Evaluate methods as ``goma eval`` does and return ``{"records": [...], "summary": {...}}``.

    ``records`` are the lines of ``episodes.jsonl`` and ``summary`` the document of
    ``summary.json`` (per-method table, the paired tests of ``goma`` and ``goma-value``, and the
``bounds`` of the reference methods that ran; without the results folder's ``complete`` and
``plan``). Ctrl-C stops it after the episodes in flight and raises ``KeyboardInterrupt``. Both domains when ``domain`` is
    None; ``methods`` default to the domain's methods, ``runs`` to 3 (household) or 10
    (Overcooked); ``path`` is a level or episode file or folder; ``jobs`` threads (all cores
    when None — the records do not depend on it).
    """
    return _goma.evaluate(
        domain,
        None if methods is None else list(methods),
        runs=runs,
        seed=seed,
        path=None if path is None else os.fspath(path),
        jobs=jobs,
        settings=settings,
    )


def plot(result_or_dir: Union[PathLike, Mapping[str, Any]], path: PathLike) -> pathlib.Path:
    """Draw the paper's Fig. 3 into ``path`` (``.svg`` or ``.png``) and return that path.

    ``result_or_dir`` is a results folder (``summary.json`` from ``goma eval --out``, or
    ``grid.json`` from ``goma grid --out``: one cost panel per condition), what :func:`evaluate`
    returns (its ``"summary"`` is drawn), or a summary or grid document itself. The same code as
    ``goma plot``: per domain, speedup with its 95% interval, total cost and (Overcooked)
    coldness per method; ``*`` marks goma's paired tests, ``†`` goma-value's. Raises
    :class:`PictureError` for a folder without results, a malformed summary or an unknown format.
    """
    if isinstance(result_or_dir, Mapping):
        document = result_or_dir.get("summary", result_or_dir)
        _goma.plot_summary(document, os.fspath(path))
        return pathlib.Path(path)
    return _goma.plot_dir(os.fspath(result_or_dir), os.fspath(path))


def render_episode(
    domain: str,
    method: Union[str, Sequence[str]] = "goma",
    *,
    out: PathLike,
    scenario: Optional[str] = None,
    path: Optional[PathLike] = None,
    run: int = 0,
    seed: int = 0,
    **settings: Union[float, int, bool, str],
) -> Dict[str, Any]:
    """Play the episode :func:`run_episode` plays and draw it into ``out``, as ``goma render`` does.

    ``method`` is one method, or several drawn side by side on the same scenario, run and seed.
    Household: ``out`` ending ``.svg`` or ``.png`` is the floor plan seen from above (the
    paper's Fig. 5): rooms and furniture from the episode's geometry, both agents' paths, what
    they opened, grabbed and put, the messages numbered where they were said and written out
    below. Overcooked: ``.gif`` is an animated GIF (the start, then one frame a step, each with
    the step's messages in a comment block), ``.png`` the last frame. Returns ``{"path":
    pathlib.Path, "frames": frames in the file, "records": each method's episode record}``.
    """
    methods = [method] if isinstance(method, str) else list(method)
    return _goma.render_episode(
        domain,
        methods,
        out=os.fspath(out),
        scenario=scenario,
        path=None if path is None else os.fspath(path),
        run=run,
        seed=seed,
        settings=settings,
    )
