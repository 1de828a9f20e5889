"""PettingZoo environments of goma's domains (needs ``pip install goma[envs]``).

:class:`OvercookedEnv` is the two-room Overcooked kitchen with cooling dishes as a PettingZoo
``ParallelEnv``: agents ``"human"`` (seat 0) and ``"assistant"`` (seat 1), one per room. Each
observes only its own room (pass-through counters included) as a ``height × width × 4`` array of
codes — cell kind, who stands there, the object on the cell, what that agent holds (objects as bit
sets; see ``Kitchen::view_grid`` in the Rust docs) — and acts with ``Discrete(5)``: up, down,
left, right, stay (moving into a counter, board, stove or the delivery window interacts with it).
Both agents get the team's reward: ``-1`` a step, and at the end minus the dishes' coldness, so an
episode's return is ``-(steps + coldness)``, the paper's cost without utterances. The episode
terminates when every recipe is delivered and is truncated at the step limit (100).

:class:`OvercookedHumanPolicy` is goma's simulated human as a policy for either seat.

:class:`HouseholdEnv` is a VirtualHome-style household episode (built-in scenario or a
Watch-And-Help episode file) as a ``ParallelEnv`` with the same two agents. Actions are a fixed
numbered list of script lines per episode (``env.world.action_names()``; 0 does nothing): walk to
any node, open/close, grab, put on a surface or in a container, switch on/off; one that cannot be
done now fails (the executor's message is in ``infos[agent]["error"]``) and changes nothing.
Each agent observes one row of 4 codes per node (``env.world.node_ids``): seen, held by (1 the
agent, 2 the other), openness (1 closed, 2 open) and the room it is in. Reward ``-1`` a step;
the episode terminates when the goal holds and is truncated at 100 steps.
:class:`HouseholdHumanPolicy` is the simulated human (seat ``"human"``), pursuing its goal.
"""

from __future__ import annotations

import functools
import os
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv  # type: ignore[import-untyped]

from . import _goma

AGENTS = ["human", "assistant"]

StepResult = Tuple[
    Dict[str, np.ndarray],
    Dict[str, float],
    Dict[str, bool],
    Dict[str, bool],
    Dict[str, Dict[str, Any]],
]


def _indices(env: Any, actions: Dict[str, int], idle: int) -> List[int]:
    """Both seats' action indices (``idle`` for an agent not in ``actions``), checked."""
    if not env.agents:
        raise _goma.ActionError("the episode is over: call reset()")
    unknown = set(actions) - set(env.agents)
    if unknown:
        raise _goma.ActionError(f"no such agent(s) in play: {sorted(unknown)}")
    return [int(actions.get(agent, idle)) for agent in AGENTS]


def _check_render_mode(render_mode: Optional[str]) -> None:
    if render_mode not in (None, "ansi", "rgb_array"):
        raise _goma.SettingsError(f"render_mode must be None, 'ansi' or 'rgb_array', got {render_mode!r}")


def _array(height: int, width: int, rgb: bytes) -> np.ndarray:
    """A frame of the Rust renderer as a ``(height, width, 3)`` ``uint8`` array of its own."""
    return np.frombuffer(rgb, dtype=np.uint8).reshape(height, width, 3).copy()


def _result(env: Any, reward: float, terminated: bool, done: bool) -> StepResult:
    """The five dicts of a step for the agents in play; the agents leave when it is ``done``."""
    observations = env._observe()
    infos = env._infos()
    agents = list(env.agents)
    if done:
        env.agents = []
    return (
        observations,
        {a: reward for a in agents},
        {a: terminated for a in agents},
        {a: done and not terminated for a in agents},
        infos,
    )

PathLike = Union[str, "os.PathLike[str]"]


class OvercookedEnv(ParallelEnv):  # type: ignore[misc]
    """The Overcooked kitchen of a built-in recipe (``scenario``) or a level file (``path``)."""

    metadata = {"name": "goma_overcooked_v0", "render_modes": ["ansi", "rgb_array"], "is_parallelizable": True}

    def __init__(
        self,
        scenario: Optional[str] = None,
        path: Optional[PathLike] = None,
        render_mode: Optional[str] = None,
    ) -> None:
        _check_render_mode(render_mode)
        self.kitchen = _goma.OvercookedKitchen(scenario, None if path is None else os.fspath(path))
        self.render_mode = render_mode
        self.possible_agents: List[str] = list(AGENTS)
        self.agents: List[str] = []
        self._shape = (self.kitchen.height, self.kitchen.width, self.kitchen.channels)

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str) -> spaces.Box:
        return spaces.Box(low=0, high=self.kitchen.code_limit - 1, shape=self._shape, dtype=np.int64)

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str) -> spaces.Discrete:
        return spaces.Discrete(5)

    def _observe(self) -> Dict[str, np.ndarray]:
        return {
            agent: np.asarray(self.kitchen.view(AGENTS.index(agent)), dtype=np.int64).reshape(self._shape)
            for agent in self.agents
        }

    def _infos(self) -> Dict[str, Dict[str, Any]]:
        info = {"step": self.kitchen.step_count, "coldness": self.kitchen.coldness}
        return {agent: dict(info) for agent in self.agents}

    def reset(
        self, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[Dict[str, np.ndarray], Dict[str, Dict[str, Any]]]:
        """Back to the level's start (the kitchen has no randomness of its own; ``seed`` is accepted
        for the API and seeds nothing)."""
        self.kitchen.reset()
        self.agents = list(AGENTS)
        return self._observe(), self._infos()

    def step(self, actions: Dict[str, int]) -> StepResult:
        """Both agents act at once; an agent missing from ``actions`` stays."""
        indices = _indices(self, actions, idle=4)
        before = self.kitchen.coldness
        done = self.kitchen.step(indices)
        reward = -1.0 - float(self.kitchen.coldness - before)
        return _result(self, reward, self.kitchen.all_delivered, done)

    def render(self) -> Union[str, np.ndarray, None]:
        """``"ansi"``: the kitchen as text; ``"rgb_array"``: the whole kitchen drawn as a
        ``(height * 32, width * 32, 3)`` ``uint8`` array (the same size every step)."""
        if self.render_mode == "ansi":
            return str(self.kitchen)
        if self.render_mode == "rgb_array":
            return _array(*self.kitchen.frame())
        return None

    def close(self) -> None:
        pass


class HouseholdEnv(ParallelEnv):  # type: ignore[misc]
    """A household episode: a built-in scenario (``scenario``) or an episode file (``path``)."""

    metadata = {"name": "goma_household_v0", "render_modes": ["ansi", "rgb_array"], "is_parallelizable": True}

    def __init__(
        self,
        scenario: Optional[str] = None,
        path: Optional[PathLike] = None,
        render_mode: Optional[str] = None,
    ) -> None:
        _check_render_mode(render_mode)
        self.world = _goma.HouseholdWorld(scenario, None if path is None else os.fspath(path))
        self.render_mode = render_mode
        self.possible_agents: List[str] = list(AGENTS)
        self.agents: List[str] = []
        self._rows = len(self.world.node_ids)
        self._actions = len(self.world.action_names()) + 1
        self._errors: List[Optional[str]] = [None, None]

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str) -> spaces.Box:
        return spaces.Box(low=0, high=max(self._rows, 2), shape=(self._rows, 4), dtype=np.int64)

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str) -> spaces.Discrete:
        return spaces.Discrete(self._actions)

    def _observe(self) -> Dict[str, np.ndarray]:
        return {
            agent: np.asarray(self.world.view(AGENTS.index(agent)), dtype=np.int64).reshape(self._rows, 4)
            for agent in self.agents
        }

    def _infos(self) -> Dict[str, Dict[str, Any]]:
        return {
            agent: {"step": self.world.step_count, "error": self._errors[AGENTS.index(agent)]}
            for agent in self.agents
        }

    def reset(
        self, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[Dict[str, np.ndarray], Dict[str, Dict[str, Any]]]:
        """Back to the episode's start (deterministic; ``seed`` seeds nothing)."""
        self.world.reset()
        self.agents = list(AGENTS)
        self._errors = [None, None]
        return self._observe(), self._infos()

    def step(self, actions: Dict[str, int]) -> StepResult:
        """Both agents act, the human first; an agent missing from ``actions`` does nothing."""
        self._errors = self.world.step(_indices(self, actions, idle=0))
        return _result(self, -1.0, self.world.goal_satisfied, self.world.is_done)

    def render(self) -> Union[str, np.ndarray, None]:
        """``"ansi"``: the floor plan as text (rooms, ``H`` and ``A``, what each holds);
        ``"rgb_array"``: the floor plan seen from above with both agents' paths so far, a
        ``uint8`` array of shape ``(height, 480, 3)``, the height fixed by the apartment."""
        if self.render_mode == "ansi":
            return self.world.text_picture()
        if self.render_mode == "rgb_array":
            return _array(*self.world.frame())
        return None

    def close(self) -> None:
        pass


class HouseholdHumanPolicy:
    """goma's simulated household human (seat ``"human"``) of ``env``; call :meth:`reset` after
    each ``env.reset()``, then ``policy()`` for its action index."""

    def __init__(self, env: HouseholdEnv, seed: int = 0, run: int = 0) -> None:
        self.env, self.seed, self.run = env, seed, run
        self.reset()

    def reset(self) -> None:
        self._human = _goma.HouseholdHuman(self.env.world, run=self.run, seed=self.seed)

    def __call__(self, env: Optional[HouseholdEnv] = None) -> int:
        return int(self._human.act((env or self.env).world))


class OvercookedHumanPolicy:
    """goma's simulated human playing ``agent`` (``"human"`` or ``"assistant"``) of ``env``.

    Call :meth:`reset` after each ``env.reset()``, then ``policy(env)`` for the agent's action.
    """

    def __init__(
        self, env: OvercookedEnv, agent: str = "human", seed: int = 0, run: int = 0, dawdle: float = 0.1
    ) -> None:
        if agent not in AGENTS:
            raise _goma.SettingsError(f"agent must be one of {AGENTS}, got {agent!r}")
        self.env, self.agent, self.seed, self.run, self.dawdle = env, agent, seed, run, dawdle
        self.reset()

    def reset(self) -> None:
        self._human = _goma.OvercookedHuman(
            self.env.kitchen, AGENTS.index(self.agent), run=self.run, seed=self.seed, settings={"dawdle": self.dawdle}
        )

    def __call__(self, env: Optional[OvercookedEnv] = None) -> int:
        return int(self._human.act((env or self.env).kitchen))
