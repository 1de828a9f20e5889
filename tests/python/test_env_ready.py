"""The envs as a MARL library needs them: seeds, copies, state, masks, one-hot views, messages."""

from __future__ import annotations

import copy
import pickle
from typing import Any, Dict, List, Tuple

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test, parallel_seed_test  # type: ignore[import-untyped]

import goma
from goma.envs import (
    UTTERANCE_COST,
    HouseholdAssistantPolicy,
    HouseholdEnv,
    HouseholdHumanPolicy,
    OvercookedAssistantPolicy,
    OvercookedEnv,
    OvercookedHumanPolicy,
)

HOUSEHOLD = goma.builtin_scenarios("household")


def household_episode(env: HouseholdEnv, human: HouseholdHumanPolicy, seed: int) -> Tuple[List[Any], List[Any]]:
    """The human's choices and the human's observations of one episode with ``reset(seed=seed)``."""
    obs, _ = env.reset(seed=seed)
    views = [obs["human"]["observation"]]
    choices = []
    while env.agents:
        a = human()
        choices.append(a)
        obs, *_ = env.step({"human": a})
        if obs:
            views.append(obs["human"]["observation"])
    return choices, views


def test_household_reset_seeds_the_human_policy() -> None:
    env = HouseholdEnv(HOUSEHOLD[0])
    human = HouseholdHumanPolicy(env)
    first, views = household_episode(env, human, 1)
    again, views_again = household_episode(env, human, 1)
    assert first == again and all((a == b).all() for a, b in zip(views, views_again))
    assert env.seed == 1
    others = [household_episode(env, human, s)[0] for s in range(2, 8)]
    assert any(o != first for o in others), "different seeds, different choices of the human"
    fixed = HouseholdHumanPolicy(env, seed=1)
    assert household_episode(env, fixed, 5)[0] == first, "an explicit seed wins over the env's"


def test_overcooked_reset_seeds_both_policies() -> None:
    def episode(env: OvercookedEnv, seed: int) -> List[Tuple[Any, Any]]:
        env.reset(seed=seed)
        out = []
        while env.agents:
            actions = {"human": human(), "assistant": helper()}
            out.append((actions["human"], actions["assistant"]))
            env.step(actions)
        return out

    env = OvercookedEnv("steak_fries")
    human = OvercookedHumanPolicy(env, "human")
    helper = OvercookedHumanPolicy(env, "assistant", dawdle=0.3)
    first = episode(env, 4)
    assert episode(env, 4) == first
    assert any(episode(env, s) != first for s in range(5, 9))


def test_a_seeded_env_loop_reproduces_the_batch_runner_for_run_and_seed() -> None:
    env = HouseholdEnv(HOUSEHOLD[2])
    human = HouseholdHumanPolicy(env, run=1)
    for seed in (0, 3):
        steps = len(household_episode(env, human, seed)[0])
        assert steps == goma.run_episode("household", "single", scenario=HOUSEHOLD[2], run=1, seed=seed)["steps"]


def play(env: Any, players: Dict[str, Any], steps: int) -> List[Any]:
    out = []
    for _ in range(steps):
        if not env.agents:
            break
        obs, rewards, terms, truncs, _ = env.step({a: p() for a, p in players.items()})
        out.append((obs, rewards, terms, truncs))
    return out


def same(a: Any, b: Any) -> bool:
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, np.ndarray):
        return bool(np.array_equal(a, b))
    return bool(a == b)


@pytest.mark.parametrize("how", ["pickle", "deepcopy"])
def test_copies_mid_episode_continue_identically(how: str) -> None:
    def clone(x: Any) -> Any:
        return pickle.loads(pickle.dumps(x)) if how == "pickle" else copy.deepcopy(x)

    env = OvercookedEnv("burger", messages=True)
    env.reset(seed=2)
    human = OvercookedHumanPolicy(env, "human")
    helper = OvercookedAssistantPolicy(env, "goma", settings={"particles": 5})
    play(env, {"human": human, "assistant": helper}, 12)
    env2, human2, helper2 = clone((env, human, helper))
    assert same(env.state(), env2.state())
    a = play(env, {"human": human, "assistant": helper}, 200)
    b = play(env2, {"human": human2, "assistant": helper2}, 200)
    assert a and same(a, b)

    home = HouseholdEnv(HOUSEHOLD[1], messages=True)
    home.reset(seed=7)
    person = HouseholdHumanPolicy(home)
    aide = HouseholdAssistantPolicy(home, "goma", settings={"particles": 5})
    play_household(home, person, aide, 5)
    home2, person2, aide2 = clone((home, person, aide))
    assert home2.heard("human") == home.heard("human") and aide2.mind() == aide.mind()
    a = play_household(home, person, aide, 200)
    b = play_household(home2, person2, aide2, 200)
    assert a and same(a, b)
    assert len(pickle.dumps(home)) < 20_000, "an env pickles as its source and its steps"


def play_household(env: HouseholdEnv, human: Any, helper: Any, steps: int) -> List[Any]:
    """Up to ``steps`` steps of the human and an assistant given the human's action."""
    out = []
    for _ in range(steps):
        if not env.agents:
            break
        a = human()
        out.append(env.step({"human": a, "assistant": helper(a)})[:4])
    return out


def test_state_is_both_views_in_the_state_space() -> None:
    for env in (OvercookedEnv("ramen"), HouseholdEnv()):
        env.reset()
        s = env.state()
        assert env.state_space.contains(s), type(env)


def test_household_observations_carry_the_action_mask() -> None:
    env = HouseholdEnv()
    obs, infos = env.reset()
    space = env.observation_space("human")
    assert space.contains(obs["human"])
    mask = obs["human"]["action_mask"]
    assert mask.dtype == np.int8 and mask.shape == (len(env.world.action_names()) + 1,)
    assert mask[0] == 1 and 0 < mask.sum() < len(mask) and (infos["human"]["action_mask"] == mask).all()


@pytest.mark.parametrize("seats", [("human",), ("assistant",)])
def test_a_random_masked_policy_never_errs(seats: Tuple[str, ...]) -> None:
    rng = np.random.default_rng(0)
    env = HouseholdEnv(HOUSEHOLD[4])
    obs, _ = env.reset(seed=0)
    for _ in range(1000):
        if not env.agents:
            obs, _ = env.reset()
        actions = {a: int(rng.choice(np.flatnonzero(obs[a]["action_mask"]))) for a in seats}
        obs, _, _, _, infos = env.step(actions)
        for a in seats:
            if a in infos:
                assert infos[a]["error"] is None, (a, infos[a]["error"])


def test_both_masked_agents_err_only_when_the_human_took_the_action_away() -> None:
    rng = np.random.default_rng(1)
    env = HouseholdEnv(HOUSEHOLD[0])
    obs, _ = env.reset()
    errors = 0
    for _ in range(300):
        if not env.agents:
            obs, _ = env.reset()
        actions = {a: int(rng.choice(np.flatnonzero(obs[a]["action_mask"]))) for a in env.agents}
        obs, _, _, _, infos = env.step(actions)
        if infos:
            assert infos["human"]["error"] is None
            errors += infos["assistant"]["error"] is not None
    assert errors < 30


def test_overcooked_observations_are_one_hot_channels_with_names() -> None:
    env = OvercookedEnv()
    obs, _ = env.reset()
    grid = obs["human"]
    assert grid.dtype == np.uint8 and grid.shape == (env.kitchen.height, env.kitchen.width, len(env.channels))
    assert env.observation_space("human").contains(grid) and grid.max() == 1
    ch = {name: i for i, name in enumerate(env.channels)}
    assert grid[:, :, ch["agent:self"]].sum() == 1 and grid[:, :, ch["agent:other"]].sum() == 0
    assert grid[:, :, ch["object:patty_fresh"]].sum() >= 1
    seen = grid[:, :, ch["visible"]] == 1
    kinds = grid[:, :, [i for n, i in ch.items() if n.startswith("cell:")]].sum(axis=2)
    assert (kinds[seen] == 1).all() and (kinds[~seen] == 0).all()


@pytest.mark.parametrize("messages", [False, True])
def test_the_message_envs_pass_the_pettingzoo_tests(messages: bool) -> None:
    parallel_api_test(OvercookedEnv("burger", messages=messages), num_cycles=100)
    parallel_seed_test(lambda: OvercookedEnv("pasta", messages=messages))
    parallel_api_test(HouseholdEnv(HOUSEHOLD[3], messages=messages), num_cycles=30)
    parallel_seed_test(lambda: HouseholdEnv(HOUSEHOLD[4], messages=messages))


def kitchen_loop(env: OvercookedEnv, human: Any, helper: Any, seed: int) -> Tuple[int, float]:
    """Play an episode with ``reset(seed=seed)``: the assistant's messages and its cost (minus
    its return)."""
    env.reset(seed=seed)
    said, cost = 0, 0.0
    while env.agents:
        _, rewards, *_ = env.step({"human": human(), "assistant": helper()})
        said += len(env.heard("human"))
        cost -= rewards["assistant"]
    return said, cost


@pytest.mark.parametrize("method", ["goma", "no-comm", "heur-comm"])
def test_a_kitchen_message_loop_reproduces_the_batch_runner(method: str) -> None:
    for scenario, run, seed in (("burger", 0, 0), ("steak_fries", 2, 5)):
        env = OvercookedEnv(scenario, messages=True)
        human = OvercookedHumanPolicy(env, "human", run=run)
        helper = OvercookedAssistantPolicy(env, method, run=run)
        said, cost = kitchen_loop(env, human, helper, seed)
        record = goma.run_episode("overcooked", method, scenario=scenario, run=run, seed=seed)
        assert (env.kitchen.step_count if env.kitchen.all_delivered else env.kitchen.max_steps) == record["steps"]
        assert said == record["utterances"], (scenario, method)
        assert cost == pytest.approx(record["cost"]), (scenario, method)
        assert UTTERANCE_COST == 1.0


def household_loop(env: HouseholdEnv, human: Any, helper: Any, seed: int) -> Tuple[int, int, float]:
    """Play an episode with ``reset(seed=seed)``, the assistant in seat 1 given the human's
    action: steps, the assistant's messages and its cost (minus its return)."""
    env.reset(seed=seed)
    said, cost = 0, 0.0
    while env.agents:
        a = human()
        _, rewards, *_ = env.step({"human": a, "assistant": helper(a)})
        said += len(env.heard("human"))
        cost -= rewards["assistant"]
    return env.world.step_count, said, cost


@pytest.mark.parametrize("method", ["goma", "no-comm", "goal-agnostic", "coela"])
def test_a_household_message_loop_reproduces_the_batch_runner(method: str) -> None:
    for scenario, run, seed in ((HOUSEHOLD[0], 0, 0), (HOUSEHOLD[6], 1, 3), (HOUSEHOLD[13], 2, 5)):
        env = HouseholdEnv(scenario, messages=True)
        human = HouseholdHumanPolicy(env, run=run)
        helper = HouseholdAssistantPolicy(env, method, run=run)
        steps, said, cost = household_loop(env, human, helper, seed)
        record = goma.run_episode("household", method, scenario=scenario, run=run, seed=seed)
        assert (steps, said) == (record["steps"], record["utterances"]), (scenario, method)
        assert cost == pytest.approx(record["cost"]), (scenario, method)


def test_heard_messages_reach_the_other_agent() -> None:
    env = OvercookedEnv("burger", messages=True)
    env.reset()
    ask = env.vocabulary.index("ask_info patty")
    obs, rewards, *_ = env.step(
        {"human": env.action_of("human", 4), "assistant": env.action_of("assistant", 4, ["ask_info patty"])}
    )
    assert obs["human"]["heard"][ask] == 1 and obs["human"]["heard"].sum() == 1
    assert obs["assistant"]["heard"].sum() == 0
    assert rewards["assistant"] == rewards["human"] - UTTERANCE_COST
    with pytest.raises(goma.ActionError, match=r"is \(move, utterances\)"):
        env.step({"human": 4})
    with pytest.raises(goma.ActionError, match=r"24 bits of 0/1"):
        env.step({"human": (4, [0, 1])})


def test_a_household_request_is_one_message_of_its_predicates() -> None:
    env = HouseholdEnv(HOUSEHOLD[0], messages=True)
    env.reset()
    goal = env.world.goal
    request = "request_help " + " ".join(goal)
    ask = next(m for m in env.vocabulary if m.startswith("ask_info "))
    action = env.action_of("human", 0, [request, ask])
    assert isinstance(action, tuple)
    move, bits = action
    assert bits.sum() == len(goal) + 1
    obs, rewards, *_ = env.step({"human": (move, bits)})
    heard = env.heard("assistant")
    assert len(heard) == 2 and heard[0].startswith("request_help ") and heard[1].startswith("ask_info ")
    assert sorted(heard[0].split()[1:]) == sorted(goal)
    assert rewards["human"] == -1.0 - 2 * UTTERANCE_COST and rewards["assistant"] == -1.0
    assert (obs["assistant"]["heard"] == bits).all()
    with pytest.raises(goma.MessageError, match="no node 999999"):
        env.action_of("human", 0, ["ask_info plate_999999"])
    room = next(i for i, c in env.world.node_classes.items() if c == "kitchen")
    with pytest.raises(goma.MessageError, match="not in this episode's vocabulary"):
        env.action_of("human", 0, [f"ask_info kitchen_{room}"])


@pytest.mark.parametrize("make", [lambda: OvercookedEnv("burger"), lambda: HouseholdEnv()])
def test_supersuit_runs_two_copies_in_two_processes(make: Any) -> None:
    import supersuit as ss  # type: ignore[import-untyped]  # a test dependency (pyproject: test)
    vec = ss.concat_vec_envs_v1(ss.pettingzoo_env_to_vec_env_v1(make()), 2, num_cpus=2, base_class="gymnasium")
    try:
        vec.reset(seed=0)
        for _ in range(3):
            _, rewards, *_ = vec.step(np.array([vec.action_space.sample() for _ in range(4)]))
        assert list(rewards) == [-1.0] * 4
    finally:
        vec.close()
