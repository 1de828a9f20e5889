"""The PettingZoo environments: the API and seed tests, and goma's human playing both seats."""

from __future__ import annotations

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test, parallel_seed_test  # type: ignore[import-untyped]

import goma
from goma.envs import OvercookedEnv, OvercookedHumanPolicy


@pytest.mark.parametrize("scenario", ["burger", "ramen"])
def test_overcooked_passes_the_pettingzoo_api_test(scenario: str) -> None:
    parallel_api_test(OvercookedEnv(scenario), num_cycles=200)


def test_overcooked_passes_the_pettingzoo_seed_test() -> None:
    parallel_seed_test(lambda: OvercookedEnv("pasta"))


def test_the_default_env_is_built_in_and_views_show_only_the_own_room() -> None:
    env = OvercookedEnv()
    obs, infos = env.reset(seed=1)
    assert env.kitchen.name == "burger"
    human, assistant = obs["human"], obs["assistant"]
    assert human.shape == (env.kitchen.height, env.kitchen.width, 4)
    seen_h, seen_a = human[:, :, 0] > 0, assistant[:, :, 0] > 0
    assert seen_h.any() and seen_a.any()
    assert not (seen_h & seen_a & (human[:, :, 0] == 1)).any(), "no floor cell is seen from both rooms"
    assert (human[:, :, 1] == 1).sum() == 1 and (human[:, :, 1] == 2).sum() == 0
    assert infos["human"] == {"step": 0, "coldness": 0}


def test_two_simulated_humans_cook_the_dish_and_the_return_is_the_cost() -> None:
    env = OvercookedEnv("steak_fries")
    env.reset()
    players = {a: OvercookedHumanPolicy(env, a, seed=3) for a in env.possible_agents}
    total = 0.0
    terminated = False
    while env.agents:
        _, rewards, terms, _, infos = env.step({a: players[a]() for a in env.agents})
        total += rewards["human"]
        terminated = terms["human"]
        last = infos["human"]
    assert terminated, "not delivered within the step limit"
    assert total == -(last["step"] + last["coldness"])


def test_bad_actions_and_agents_are_goma_errors_and_the_env_goes_on() -> None:
    env = OvercookedEnv("burger")
    env.reset()
    with pytest.raises(goma.ActionError, match="action 7 is not one of 0..5"):
        env.step({"human": 7, "assistant": 4})
    with pytest.raises(goma.ActionError, match="no such agent"):
        env.step({"chef": 0})
    obs, *_ = env.step({"human": 4, "assistant": 4})
    assert env.kitchen.step_count == 1 and set(obs) == {"human", "assistant"}
    with pytest.raises(goma.LevelError, match="no built-in level `soup`"):
        OvercookedEnv("soup")
    assert np.asarray(obs["human"]).dtype == np.int64
