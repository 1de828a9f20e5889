"""The PettingZoo environments: the API and seed tests, and goma's human playing both seats."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test, parallel_seed_test  # type: ignore[import-untyped]

import goma
from goma.envs import OvercookedEnv, OvercookedHumanPolicy


@pytest.mark.parametrize("scenario", ["burger", "ramen"])
def test_overcooked_passes_the_pettingzoo_api_test(scenario: str) -> None:
    parallel_api_test(OvercookedEnv(scenario), num_cycles=200)


def test_rgb_array_frames_have_a_fixed_shape_and_pass_the_api_test() -> None:
    parallel_api_test(OvercookedEnv("ramen", render_mode="rgb_array"), num_cycles=100)
    env = OvercookedEnv("burger", render_mode="rgb_array")
    assert env.metadata["render_modes"] == ["ansi", "rgb_array"]
    env.reset()
    human = OvercookedHumanPolicy(env, "human", seed=0)
    helper = OvercookedHumanPolicy(env, "assistant", seed=0)
    shape = (env.kitchen.height * 32, env.kitchen.width * 32, 3)

    def frame() -> np.ndarray:
        f = env.render()
        assert isinstance(f, np.ndarray) and f.dtype == np.uint8 and f.shape == shape
        return f

    frames = [frame()]
    while env.agents:
        env.step({"human": human(), "assistant": helper()})
        frames.append(frame())
    assert any(not np.array_equal(a, b) for a, b in zip(frames, frames[1:])), "the agents move"
    assert isinstance(OvercookedEnv(render_mode="ansi").render(), str)


def test_overcooked_passes_the_pettingzoo_seed_test() -> None:
    parallel_seed_test(lambda: OvercookedEnv("pasta"))


def test_the_default_env_is_built_in_and_views_show_only_the_own_room() -> None:
    env = OvercookedEnv()
    obs, infos = env.reset(seed=1)
    assert env.kitchen.name == "burger"
    human, assistant = obs["human"], obs["assistant"]
    assert human.shape == (env.kitchen.height, env.kitchen.width, len(env.channels))
    ch = {name: i for i, name in enumerate(env.channels)}
    seen_h, seen_a = human[:, :, ch["visible"]] == 1, assistant[:, :, ch["visible"]] == 1
    assert seen_h.any() and seen_a.any()
    floor = ch["cell:floor"]
    assert not (seen_h & seen_a & (human[:, :, floor] == 1)).any(), "no floor cell is seen from both rooms"
    assert human[:, :, ch["agent:self"]].sum() == 1 and human[:, :, ch["agent:other"]].sum() == 0
    # The integer codes of the Rust view stay available.
    codes = np.asarray(env.kitchen.view(0)).reshape(env.kitchen.height, env.kitchen.width, 4)
    assert ((codes[:, :, 0] > 0) == seen_h).all()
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
    assert np.asarray(obs["human"]).dtype == np.uint8


def drive(scenario: str, method: str, run: int) -> dict[str, object]:
    """Play one episode step by step from Python: goma's human, the assistant, messages."""
    kitchen = goma.OvercookedKitchen(scenario)
    human = goma.OvercookedHuman(kitchen, 0, run=run)
    assistant = goma.OvercookedAssistant(kitchen, method, run=run)
    to_human: list[str] = []
    to_assistant: list[str] = []
    utterances = 0
    while not kitchen.is_done:
        h, human_says = human.step(kitchen, to_human)
        a, assistant_says = assistant.step(kitchen, to_assistant)
        kitchen.step([h, a])
        utterances += len(assistant_says)
        to_human, to_assistant = assistant_says, human_says
    steps = kitchen.step_count if kitchen.all_delivered else kitchen.max_steps
    return {"steps": steps, "utterances": utterances, "coldness": float(kitchen.coldness)}


@pytest.mark.parametrize("method", ["goma", "goma-value", "heur-comm", "no-comm"])
def test_a_python_loop_of_human_and_assistant_reproduces_the_batch_runner(method: str) -> None:
    for scenario, run in (("burger", 0), ("steak_fries", 2)):
        record = goma.run_episode("overcooked", method, scenario=scenario, run=run)
        got = drive(scenario, method, run)
        assert got == {k: record[k] for k in ("steps", "utterances", "coldness")}, (scenario, run)


def test_the_assistants_mind_is_plain_data() -> None:
    kitchen = goma.OvercookedKitchen("burger")
    assistant = goma.OvercookedAssistant(kitchen, "goma", settings={"particles": 5})
    assistant.step(kitchen, [])
    mind = assistant.mind()
    assert mind["particles"] == 5
    assert set(mind["belief"]) == {"tomato", "lettuce", "patty", "potato"}
    assert all(abs(sum(p.values()) - 1.0) < 1e-9 for p in mind["belief"].values())
    assert set(mind["belief"]["patty"]) == {"fresh", "held", "cooking", "ready", "assembled"}
    assert "lettuce" in mind["knowledge"] and mind["scores"][0] == {"utterance": "none", "score": 0.0}


def test_bad_messages_name_themselves_and_the_assistant_goes_on() -> None:
    kitchen = goma.OvercookedKitchen("burger")
    assistant = goma.OvercookedAssistant(kitchen, "heur-comm")
    with pytest.raises(goma.MessageError, match="no item `soup`"):
        assistant.step(kitchen, ["ask_info soup"])
    with pytest.raises(goma.MessageError, match="unknown kind `shout`"):
        assistant.step(kitchen, ["shout patty"])
    action, said = assistant.step(kitchen, ["share_info patty_cooking"])
    assert 0 <= action < 5 and isinstance(said, list)
    with pytest.raises(goma.SettingsError, match="not an assistant one can drive"):
        goma.OvercookedAssistant(kitchen, "oracle")


def test_household_passes_the_pettingzoo_api_and_seed_tests() -> None:
    from goma.envs import HouseholdEnv

    parallel_api_test(HouseholdEnv(), num_cycles=60)
    parallel_seed_test(lambda: HouseholdEnv(goma.builtin_scenarios("household")[3]))


def test_household_frames_have_a_fixed_shape_and_ansi_is_the_plan_as_text() -> None:
    from goma.envs import HouseholdEnv, HouseholdHumanPolicy

    parallel_api_test(HouseholdEnv(render_mode="rgb_array"), num_cycles=40)
    env = HouseholdEnv(goma.builtin_scenarios("household")[2], render_mode="rgb_array")
    assert env.metadata["render_modes"] == ["ansi", "rgb_array"]
    env.reset()
    human = HouseholdHumanPolicy(env)
    first = env.render()
    assert isinstance(first, np.ndarray) and first.dtype == np.uint8
    assert first.ndim == 3 and first.shape[1] == 480 and first.shape[2] == 3
    frames = [first]
    while env.agents:
        env.step({"human": human()})
        f = env.render()
        assert isinstance(f, np.ndarray) and f.shape == first.shape
        frames.append(f)
    assert not np.array_equal(frames[0], frames[-1]), "the human's path is drawn"
    text_env = HouseholdEnv(render_mode="ansi")
    text_env.reset()
    text = text_env.render()
    assert isinstance(text, str) and "kitchen" in text and "H" in text and "human: in " in text
    with pytest.raises(goma.SettingsError, match="render_mode"):
        HouseholdEnv(render_mode="human")


def test_the_household_human_alone_replays_the_single_method(tmp_path: Path, goma_bin: Path) -> None:
    from goma.envs import HouseholdEnv, HouseholdHumanPolicy

    name = goma.builtin_scenarios("household")[2]
    env = HouseholdEnv(name)
    env.reset()
    human = HouseholdHumanPolicy(env, seed=0, run=1)
    steps = 0
    while env.agents:
        _, rewards, terms, _, infos = env.step({"human": human(), "assistant": 0})
        steps += 1
        assert infos["human"]["error"] is None, infos["human"]["error"]
    assert terms["human"]
    record = goma.run_episode("household", "single", scenario=name, run=1)
    assert steps == record["steps"]
    # An exported episode file gives the same world as its built-in scenario.
    subprocess.run([str(goma_bin), "household", "export", "--out", str(tmp_path)], check=True, capture_output=True)
    from_file = HouseholdEnv(path=tmp_path)
    built_in = HouseholdEnv(from_file.world.name)
    assert from_file.world.action_names() == built_in.world.action_names()
    assert (from_file.reset()[0]["human"]["observation"] == built_in.reset()[0]["human"]["observation"]).all()


def test_household_bad_actions_are_errors_and_failed_ones_change_nothing() -> None:
    from goma.envs import HouseholdEnv

    env = HouseholdEnv()
    obs, _ = env.reset()
    n = len(env.world.action_names()) + 1
    with pytest.raises(goma.ActionError, match=f"action {n} is not one of 0..{n}"):
        env.step({"human": n})
    grab = next(i for i, a in enumerate(env.world.action_names(), 1) if a.startswith("[grab]"))
    obs2, _, _, _, infos = env.step({"human": grab, "assistant": 0})
    assert infos["human"]["error"]
    assert (obs2["human"]["observation"][:, 1] == obs["human"]["observation"][:, 1]).all()


@pytest.mark.parametrize("method", ["goma", "goma-value", "coela", "goal-agnostic", "no-comm"])
def test_a_python_household_loop_reproduces_the_batch_runner(method: str) -> None:
    for name in goma.builtin_scenarios("household")[:2]:
        world = goma.HouseholdWorld(name)
        human = goma.HouseholdHuman(world, run=1, asks_for_help=True)
        assistant = goma.HouseholdAssistant(world, method, run=1)
        to_human: list[str] = []
        to_assistant: list[str] = []
        said = 0
        while not world.is_done:
            h, human_says = human.step(world, to_human)
            a, assistant_says = assistant.step(world, to_assistant, h)
            world.step([h, a])
            said += len(assistant_says)
            to_human, to_assistant = assistant_says, human_says
        record = goma.run_episode("household", method, scenario=name, run=1)
        assert (world.step_count, said, world.goal_satisfied) == (record["steps"], record["utterances"], record["success"])


def test_the_household_assistants_mind_and_bad_messages() -> None:
    world = goma.HouseholdWorld()
    human = goma.HouseholdHuman(world, asks_for_help=True)
    assistant = goma.HouseholdAssistant(world, "goma")
    h, request = human.step(world, [])
    assert request and request[0].startswith("request_help")
    world.step([h, 0])
    assistant.step(world, request, 0)
    mind = assistant.mind()
    assert mind["request"] and mind["goal_posterior"]
    assert mind["belief"] and all(abs(sum(p.values()) - 1.0) < 1e-6 for p in mind["belief"].values())
    assert all("(" in o and all(v.startswith("held_by_") or "(" in v for v in p) for o, p in mind["belief"].items())
    assert mind["knowledge"] and all(k.endswith(")") and "(" in k for k in mind["knowledge"])
    assert abs(sum(g["p"] for g in mind["goal_posterior"])) <= 1.0 + 1e-9
    with pytest.raises(goma.MessageError, match="message `share_info nothing`"):
        assistant.step(world, ["share_info nothing"], 0)
    with pytest.raises(goma.SettingsError, match="reference, not an assistant"):
        goma.HouseholdAssistant(world, "oracle")
    a, _ = assistant.step(world, [], 0)
    assert 0 <= a <= len(world.action_names())
