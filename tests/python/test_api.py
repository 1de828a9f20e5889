"""The Python API: same records as the CLI, errors as goma exceptions, usable after an error."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path
from typing import Any

import pytest

import goma


def cli(goma_bin: Path, *args: str) -> "subprocess.CompletedProcess[str]":
    return subprocess.run([str(goma_bin), *args], capture_output=True, text=True, check=False)


def test_the_package_imports_with_its_version_and_scenarios() -> None:
    assert goma.__version__.count(".") == 2
    assert goma.builtin_scenarios("overcooked") == ["burger", "pasta", "ramen", "steak_fries"]
    household = goma.builtin_scenarios("household")
    assert len(household) == 25 and len(set(household)) == 25


def test_evaluate_gives_the_records_and_summary_of_goma_eval(goma_bin: Path, tmp_path: Path) -> None:
    out = cli(goma_bin, "eval", "overcooked", "--runs", "2", "--methods", "no-comm,heur-comm,goma", "--out", str(tmp_path))
    assert out.returncode == 0, out.stderr
    expected = [json.loads(line) for line in (tmp_path / "episodes.jsonl").read_text().splitlines()]
    summary = json.loads((tmp_path / "summary.json").read_text())
    got = goma.evaluate("overcooked", ["no-comm", "heur-comm", "goma"], runs=2, jobs=1)
    assert got["records"] == expected
    assert summary.pop("complete") is True and set(summary.pop("plan")) == {"overcooked"}
    assert got["summary"] == summary
    table = got["summary"]["domains"]["overcooked"]["methods"]
    assert set(table) == {"no-comm", "heur-comm", "goma"}
    assert "goma_vs_no-comm" in got["summary"]["domains"]["overcooked"]["tests"]


def test_household_evaluation_matches_the_cli_too(goma_bin: Path, tmp_path: Path) -> None:
    out = cli(goma_bin, "eval", "household", "--runs", "1", "--methods", "no-comm,goma", "--out", str(tmp_path))
    assert out.returncode == 0, out.stderr
    expected = [json.loads(line) for line in (tmp_path / "episodes.jsonl").read_text().splitlines()]
    got = goma.evaluate("household", ["no-comm", "goma"], runs=1)
    assert got["records"] == expected
    assert len(expected) == 50


def test_run_episode_is_the_record_of_the_cli_run_and_settings_change_it(goma_bin: Path) -> None:
    out = cli(goma_bin, "overcooked", "run", "--recipe", "ramen", "--method", "heur-comm", "--run", "3", "--dawdle", "0.2")
    assert out.returncode == 0, out.stderr
    cli_record = json.loads(out.stdout.strip().splitlines()[-1])
    record = goma.run_episode("overcooked", "heur-comm", scenario="ramen", run=3, dawdle=0.2)
    assert record == cli_record
    assert record["coldness"] is not None and record["success"]
    # The setting reaches the human: another dawdling rate, another episode.
    assert goma.run_episode("overcooked", "heur-comm", scenario="ramen", run=3, dawdle=0.0) != record


STEP_KEYS = ["t", "human", "assistant", "messages", "goal", "belief", "scores", "state"]


def test_run_episode_can_return_the_step_log() -> None:
    record = goma.run_episode("overcooked", "goma", scenario="burger", log=True)
    steps = record.pop("log")
    assert len(steps) == record["steps"]
    assert steps[0]["t"] == 0 and steps[0]["human"]["action"] and steps[0]["assistant"]["action"]
    assert steps[0]["goal"] == ["Burger"]
    assert record == goma.run_episode("overcooked", "goma", scenario="burger")


def test_both_domains_log_steps_of_the_same_shape() -> None:
    logs = {d: goma.run_episode(d, "goma", log=True)["log"] for d in ("household", "overcooked")}
    for domain, steps in logs.items():
        for step in steps:
            assert list(step) == STEP_KEYS, (domain, step)
            for agent in (step["human"], step["assistant"]):
                assert list(agent) == ["action", "error", "holding"], (domain, step)
            assert all(list(m) == ["from", "message"] for m in step["messages"]), (domain, step)
            assert all(list(s) == ["utterance", "score"] for s in step["scores"]), (domain, step)
    household, overcooked = logs["household"][1], logs["overcooked"][1]
    assert list(household) == list(overcooked)
    assert list(household["belief"]) == ["request", "inferred", "goals"]
    assert list(overcooked["belief"]) == ["stages"] and list(overcooked["state"]) == ["stages", "coldness"]
    single = goma.run_episode("household", "single", log=True)["log"]
    assert all(s["assistant"] is None and s["belief"] is None for s in single)


def test_household_episode_from_a_file_equals_the_built_in(goma_bin: Path, tmp_path: Path) -> None:
    out = cli(goma_bin, "household", "export", "--out", str(tmp_path))
    assert out.returncode == 0, out.stderr
    name = goma.builtin_scenarios("household")[0]
    files = sorted(tmp_path.iterdir())
    assert files, "export wrote nothing"
    built_in = goma.run_episode("household", "goma", scenario=name)
    from_file = goma.run_episode("household", "goma", path=files[0])
    assert from_file["steps"] == built_in["steps"] and from_file["scenario"] == built_in["scenario"]


def test_errors_name_what_was_wrong_and_the_next_call_still_works(tmp_path: Path) -> None:
    with pytest.raises(goma.SettingsError, match="unknown overcooked method `chatty`"):
        goma.run_episode("overcooked", "chatty")
    with pytest.raises(goma.SettingsError, match="unknown domain `kitchen`"):
        goma.evaluate("kitchen")
    with pytest.raises(goma.SettingsError, match="particles must be at least 1"):
        goma.run_episode("household", "goma", particles=0)
    with pytest.raises(goma.SettingsError, match="unknown setting `particels`"):
        goma.run_episode("household", "goma", particels=5)
    with pytest.raises(goma.SettingsError, match="dawdle must be a probability"):
        goma.evaluate("overcooked", dawdle=1.5)
    with pytest.raises(goma.SettingsError, match="unknown household scenario `nowhere`"):
        goma.run_episode("household", scenario="nowhere")
    bad = tmp_path / "bad.txt"
    bad.write_text("-----\n-  x-\n-----\n\nSalad\n\n1 1\n")
    with pytest.raises(goma.LevelError, match=r"bad\.txt:2:4"):
        goma.run_episode("overcooked", "no-comm", path=bad)
    with pytest.raises(goma.EpisodeError, match="cannot read"):
        goma.evaluate("household", path=tmp_path / "missing.json")
    for cls in (goma.SettingsError, goma.LevelError, goma.EpisodeError):
        assert issubclass(cls, goma.GomaError)
    # Nothing is left broken.
    assert goma.run_episode("overcooked", "no-comm", scenario="burger")["success"]


def test_goma_value_runs_from_python() -> None:
    record = goma.run_episode("overcooked", "goma-value", scenario="burger")
    assert record["method"] == "goma-value" and record["success"]


def test_other_python_threads_run_while_episodes_are_played() -> None:
    import threading

    finished = threading.Event()
    result: dict[str, Any] = {}

    def work() -> None:
        result["r"] = goma.evaluate("overcooked", ["no-comm", "goma"], runs=3, jobs=1)
        finished.set()

    worker = threading.Thread(target=work)
    worker.start()
    ticks = 0
    while not finished.is_set():
        ticks += 1
    worker.join()
    assert len(result["r"]["records"]) == 24
    # With the GIL held through the evaluation this loop could not have run meanwhile.
    assert ticks > 200_000, ticks


def test_named_settings_and_bounds_reach_python(goma_bin: Path, tmp_path: Path) -> None:
    args = ("--runs", "2", "--methods", "goma,oracle", "--planner", "prior", "--out", str(tmp_path))
    out = cli(goma_bin, "eval", "overcooked", *args)
    assert out.returncode == 0, out.stderr
    got = goma.evaluate("overcooked", ["goma", "oracle"], runs=2, planner="prior")
    summary = json.loads((tmp_path / "summary.json").read_text())
    del summary["complete"], summary["plan"]
    assert got["summary"] == summary
    bound = got["summary"]["domains"]["overcooked"]["bounds"]["oracle"]
    assert set(bound) == {"gain", "gain_p", "captured"} and "goma" in bound["captured"]
    with pytest.raises(goma.GomaError, match="unknown planner `lazy`"):
        goma.evaluate("overcooked", ["goma"], runs=1, planner="lazy")


def test_goma_value_evaluates_from_python_with_its_play_out_settings() -> None:
    """goma-value runs through goma.evaluate with its play-out settings as keywords; a setting
    out of range is an error naming it."""
    result = goma.evaluate(
        "household", ["no-comm", "goma-value"], runs=1, path=goma.EXAMPLE_EPISODE, playouts=4, candidates=3
    )
    methods = {r["method"] for r in result["records"]}
    assert methods == {"no-comm", "goma-value"}
    settings = result["summary"]["settings"]
    assert (settings["playouts"], settings["candidates"], settings["horizon"]) == (4, 3, 100)
    with pytest.raises(goma.GomaError, match="confidence"):
        goma.evaluate("household", ["goma-value"], runs=1, path=goma.EXAMPLE_EPISODE, confidence=1.5)
