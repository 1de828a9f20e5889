"""Integer arguments out of range: a goma.SettingsError naming the argument, not an OverflowError."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

import goma


def test_run_and_seed_out_of_range_name_the_argument() -> None:
    with pytest.raises(goma.SettingsError, match="run must be a whole number from 0 to 99999, got -1"):
        goma.run_episode("overcooked", "no-comm", run=-1)
    with pytest.raises(goma.SettingsError, match=r"seed must be a whole number from 0 to 18446744073709551615, got 18446744073709551616"):
        goma.run_episode("overcooked", "no-comm", seed=2**64)
    with pytest.raises(goma.SettingsError, match="seed must be"):
        goma.run_episode("household", "no-comm", seed=-1)
    world = goma.HouseholdWorld()
    with pytest.raises(goma.SettingsError, match="run must be"):
        goma.HouseholdHuman(world, run=-1)
    with pytest.raises(goma.SettingsError, match="seed must be"):
        goma.HouseholdAssistant(world, "no-comm", seed=2**64)
    kitchen = goma.OvercookedKitchen("burger")
    with pytest.raises(goma.SettingsError, match="run must be"):
        goma.OvercookedHuman(kitchen, run=100_000)
    with pytest.raises(goma.SettingsError, match="seed must be"):
        goma.OvercookedAssistant(kitchen, "no-comm", seed=-5)
    # The largest values are fine.
    record = goma.run_episode("overcooked", "no-comm", run=99_999, seed=2**64 - 1)
    assert record["run"] == 99_999


def test_batch_counts_are_bounded(tmp_path: Path) -> None:
    with pytest.raises(goma.SettingsError, match="runs must be a whole number from 1 to 100000, got 1000000000"):
        goma.evaluate("overcooked", runs=10**9)
    with pytest.raises(goma.SettingsError, match="runs must be a whole number from 1 to 100000, got 0"):
        goma.evaluate("overcooked", runs=0)
    with pytest.raises(goma.SettingsError, match=r"jobs must be a whole number from 1 to \d+ \(4 per core"):
        goma.evaluate("overcooked", runs=1, jobs=10**9)
    with pytest.raises(goma.SettingsError, match="particles must be at most 10000, got 1000000"):
        goma.run_episode("overcooked", "goma", particles=10**6)
    with pytest.raises(goma.SettingsError, match="seed must be"):
        goma.evaluate("overcooked", runs=1, seed=-1)


def test_files_that_are_not_regular_are_refused(tmp_path: Path) -> None:
    with pytest.raises(goma.LevelError, match="/dev/zero: not a regular file"):
        goma.run_episode("overcooked", "no-comm", path="/dev/zero")
    pipe = tmp_path / "pipe.json"
    os.mkfifo(pipe)
    with pytest.raises(goma.EpisodeError, match="pipe.json: not a regular file \\(a FIFO\\)"):
        goma.HouseholdWorld(path=str(pipe))
