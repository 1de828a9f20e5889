"""Python misuse gets goma's errors: actions that are not ints, a policy on a world it was not
made for, and a KeyboardInterrupt inside a callback that stays a KeyboardInterrupt."""

from __future__ import annotations

from typing import Any, List

import numpy as np
import pytest

import goma
from goma.envs import HouseholdEnv, OvercookedEnv

HOUSEHOLD = goma.builtin_scenarios("household")


@pytest.mark.parametrize("bad", [1.7, True, "1", None, np.float64(2.0), np.bool_(True)])
def test_an_action_must_be_an_int(bad: Any) -> None:
    for env in (OvercookedEnv("burger"), HouseholdEnv()):
        env.reset()
        with pytest.raises(goma.ActionError, match="an action is an int"):
            env.step({"human": bad})
    kitchen = goma.OvercookedKitchen("burger")
    with pytest.raises(goma.ActionError, match="seat 0: an action is an int"):
        kitchen.step([bad, 4])
    assert kitchen.step_count == 0, "a refused action changes nothing"
    world = goma.HouseholdWorld()
    with pytest.raises(goma.ActionError, match="seat 1: an action is an int"):
        world.step([0, bad])


def test_numpy_integers_are_actions() -> None:
    env = OvercookedEnv("burger")
    env.reset()
    env.step({"human": np.int64(4), "assistant": np.uint8(1)})
    assert goma.OvercookedKitchen("burger").step([np.int32(4), 4]) is False


def test_a_policy_refuses_a_world_it_was_not_made_for() -> None:
    burger, ramen = goma.OvercookedKitchen("burger"), goma.OvercookedKitchen("ramen")
    for policy in (goma.OvercookedAssistant(burger, "no-comm"), goma.OvercookedHuman(burger, 0)):
        with pytest.raises(goma.ActionError, match="made for `burger`; it cannot play `ramen`"):
            policy.step(ramen)
        policy.step(goma.OvercookedKitchen("burger"))  # the same level, another object: fine
    first, other = goma.HouseholdWorld(HOUSEHOLD[0]), goma.HouseholdWorld(HOUSEHOLD[1])
    with pytest.raises(goma.ActionError, match="cannot play"):
        goma.HouseholdAssistant(first, "no-comm").step(other)
    with pytest.raises(goma.ActionError, match="cannot play"):
        goma.HouseholdHuman(first).act(other)


def test_a_keyboard_interrupt_in_a_callback_is_not_a_callback_error() -> None:
    def likelihood(message: str, goals: List[List[str]]) -> None:
        raise KeyboardInterrupt

    world = goma.HouseholdWorld(HOUSEHOLD[0])
    human = goma.HouseholdHuman(world, asks_for_help=True)
    assistant = goma.HouseholdAssistant(world, "goma", message_likelihood=likelihood)
    h, says = human.step(world)
    assistant.step(world, [], human_action=h)
    world.step([h, 0])
    before = assistant.mind()
    with pytest.raises(KeyboardInterrupt):
        assistant.step(world, says, human_action=0)
    assert assistant.mind() == before, "the interrupted step never happened"
    action, _ = assistant.step(world, [], human_action=0)
    assert action in range(len(world.action_names()) + 1), "it works on"
