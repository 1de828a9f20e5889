"""PettingZoo environments of goma's domains (needs ``pip install goma[envs]``).

:class:`OvercookedEnv` is the two-room Overcooked kitchen with cooling dishes as a PettingZoo
``ParallelEnv``: agents ``"human"`` (seat 0) and ``"assistant"`` (seat 1), one per room. Each
observes only its own room (pass-through counters included) as a ``height × width × C`` ``uint8``
array of one-hot channels named by ``env.channels`` (``visible``; ``cell:<kind>``; ``agent:self``,
``agent:other``; ``object:plate`` and ``object:<ingredient>_<stage>`` for what lies on the cell;
``held:...`` the same for what the agent standing there holds) — the integer codes of
``Kitchen::view_grid`` stay available as ``env.kitchen.view(seat)`` — and acts with
``Discrete(5)``: up, down, left, right, stay (moving into a counter, board, stove or the delivery
window interacts with it). Both agents get the team's reward: ``-1`` a step, and at the end minus
the dishes' coldness, so an episode's return is ``-(steps + coldness)``, the paper's cost without
utterances. The episode terminates when every recipe is delivered and is truncated at the step
limit (100).

**Messages.** With ``messages=True`` (either env) each agent's action is ``(move, utterances)``
(``Tuple(<the move space>, MultiBinary(len(env.vocabulary)))``: bit ``i`` says
``env.vocabulary[i]``, all zeros says nothing), its observation gains ``"heard"``
(``MultiBinary(len(env.vocabulary))``: what the other agent said last step, also
``env.heard(agent)`` as symbolic messages), and a speaker pays :data:`UTTERANCE_COST` per
message in its own reward. The Overcooked vocabulary is, per item, ``share_info <item>_<stage>``
of each stage, then ``ask_info <item>``. The household's (a few thousand entries) is
``request_help <predicate>:<count>`` of each single predicate a goal of the apartment may hold,
then, per object that can be carried, ``ask_info``, ``dont_know`` and ``share_info`` at every
place; the ``request_help`` bits said in one step make one request (one message).
``env.action_of(agent, move, says)`` turns symbolic messages into an action. goma's policies
say what they would say in the batch runner, so a loop of them reproduces its records.

:class:`OvercookedHumanPolicy` is goma's simulated human as a policy for either seat,
:class:`OvercookedAssistantPolicy` goma's assistant (or a baseline) for seat ``"assistant"``.

:class:`HouseholdEnv` is a VirtualHome-style household episode (built-in scenario or a
Watch-And-Help episode file) as a ``ParallelEnv`` with the same two agents. Actions are a fixed
numbered list of script lines per episode (``env.world.action_names()``; 0 does nothing): walk to
any node, open/close, grab, put on a surface or in a container, switch on/off; one that cannot be
done now fails (the executor's message is in ``infos[agent]["error"]``) and changes nothing.
Each agent observes a dict: ``"observation"``, one row of 4 codes per node
(``env.world.node_ids``): seen, held by (1 the agent, 2 the other), openness (1 closed, 2 open)
and the room it is in; and ``"action_mask"``, an ``int8`` array of ``action_space(agent).n`` with
1 for each action the executor would do now (also in ``infos[agent]["action_mask"]``). The human
acts first within a step, so an assistant's masked action can still fail when the human's action
of the same step takes it away. Reward ``-1`` a step; the episode terminates when the goal holds
and is truncated at 100 steps. :class:`HouseholdHumanPolicy` is the simulated human (seat
``"human"``), pursuing its goal; :class:`HouseholdAssistantPolicy` goma's assistant (or a
baseline) for seat ``"assistant"``, given the human's action of the step.

**Seeds.** ``env.reset(seed=s)`` sets the episode's seed ``env.seed`` (``reset()`` keeps the last
one; 0 at first). The policies made from an env (``HouseholdHumanPolicy(env)``,
``HouseholdAssistantPolicy(env)``, ``OvercookedHumanPolicy(env, agent)``,
``OvercookedAssistantPolicy(env)``) register with it and
start afresh at every ``env.reset``, seeded with ``env.seed`` unless given ``seed=`` themselves;
with ``run=r`` they are seeded as episode ``r`` of the batch runner with base seed ``env.seed``.

**Copies.** Envs and their policies pickle and ``copy.deepcopy`` mid-episode: a native world is
re-created from its scenario or path and its steps are replayed (the dynamics are deterministic);
a policy replays its own calls on that history (so a copy of a policy is slower the later in the
episode). Copy an env and its policies together (``copy.deepcopy((env, human))``) to keep them
linked. ``env.state()`` is both agents' observations stacked (``state_space``).
"""

from __future__ import annotations

import functools
import os
import weakref
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union, cast

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv  # type: ignore[import-untyped]

from . import _goma

AGENTS = ["human", "assistant"]
UTTERANCE_COST: float = _goma.UTTERANCE_COST
"""What a speaker pays for one utterance (the batch runner's cost per message)."""

StepResult = Tuple[
    Dict[str, Any],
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
    return [_index(agent, actions.get(agent, idle)) for agent in AGENTS]


def _index(agent: str, action: Any) -> int:
    """``action`` as an index: an ``int`` or numpy integer, never a ``bool`` or a float."""
    if isinstance(action, (bool, np.bool_)) or not isinstance(action, (int, np.integer)):
        raise _goma.ActionError(f"{agent}: an action is an int (numpy integers too), got {action!r}")
    return int(action)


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
EnvAction = Union[int, Tuple[int, np.ndarray]]
"""An env action: the move, or ``(move, utterances)`` with the message channel."""


class _Seeded:
    """What both envs share: the episode's seed, the policies that follow it, pickling, and the
    message channel (``messages=True``)."""

    seed: int
    messages: bool
    vocabulary: List[str]
    agents: List[str]
    _policies: "weakref.WeakSet[_Policy]"
    _said: List[List[str]]

    def _init_env(self, render_mode: Optional[str], messages: bool) -> None:
        """What both envs set up once their native world exists."""
        self.render_mode = render_mode
        self.possible_agents: List[str] = list(AGENTS)
        self.agents = []
        self.seed = 0
        self._policies = weakref.WeakSet()
        self.messages = messages
        self._said = [[], []]
        self._init_vocabulary()

    def _init_vocabulary(self) -> None:
        """``vocabulary`` from the native world (what the message channel numbers)."""
        self.vocabulary = self._native_vocabulary()
        self._index = {m: i for i, m in enumerate(self.vocabulary)}

    def _native_vocabulary(self) -> List[str]:
        raise NotImplementedError

    def _new_episode(self, seed: Optional[int]) -> None:
        if seed is not None:
            self.seed = int(seed)
        self._said = [[], []]
        for policy in list(self._policies):
            policy.reset()

    def __getstate__(self) -> Dict[str, Any]:
        # The policies are not part of the env: they register again when they are restored.
        # The vocabulary is the native world's, made again.
        state = dict(self.__dict__)
        del state["_policies"], state["state_space"], state["vocabulary"], state["_index"]
        return state

    def __setstate__(self, state: Dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._policies = weakref.WeakSet()
        self._init_vocabulary()
        self.state_space = self._state_space()

    def _state_space(self) -> spaces.Box:
        raise NotImplementedError

    # The message channel.

    def _messages_of(self, said: List[int]) -> List[str]:
        """The messages said by naming vocabulary entries ``said``."""
        raise NotImplementedError

    def _indices_of(self, messages: List[str]) -> List[int]:
        """The vocabulary entries that say ``messages``."""
        raise NotImplementedError

    def _utterance_space(self) -> spaces.MultiBinary:
        return spaces.MultiBinary(len(self.vocabulary))

    def heard(self, agent: str) -> List[str]:
        """What the other agent said last step (symbolic messages), what ``agent`` hears now."""
        return list(self._said[1 - AGENTS.index(agent)])

    def _heard_bits(self, agent: str) -> np.ndarray:
        bits = np.zeros(len(self.vocabulary), dtype=np.int8)
        bits[self._indices_of(self.heard(agent))] = 1
        return bits

    def _split(self, actions: Dict[str, Any]) -> Tuple[Dict[str, Any], List[List[str]]]:
        """Moves and what each seat says, from ``(move, utterances)`` actions."""
        if not self.messages:
            return actions, [[], []]
        moves: Dict[str, Any] = {}
        said: List[List[str]] = [[], []]
        for agent, action in actions.items():
            try:
                move, bits = action
                bits = np.asarray(bits)
            except (TypeError, ValueError):
                raise _goma.ActionError(
                    f"{agent}: with messages=True an action is (move, utterances), got {action!r}"
                ) from None
            n = len(self.vocabulary)
            if bits.shape != (n,) or not np.isin(bits, (0, 1)).all():
                raise _goma.ActionError(
                    f"{agent}: utterances are {n} bits of 0/1 (one per env.vocabulary entry), "
                    f"got an array of shape {bits.shape}"
                )
            moves[agent] = move
            if agent in AGENTS:
                said[AGENTS.index(agent)] = self._messages_of([int(i) for i in np.flatnonzero(bits)])
        return moves, said

    def _pay(self, said: List[List[str]], result: StepResult) -> StepResult:
        """Each speaker pays for what it said this step (``said``, already in ``_said``)."""
        for agent in result[1]:
            result[1][agent] -= UTTERANCE_COST * len(said[AGENTS.index(agent)])
        return result

    def action_of(self, agent: str, move: int, says: Sequence[str] = ()) -> EnvAction:
        """The env action of ``agent`` doing ``move`` and saying ``says`` (symbolic messages of
        ``env.vocabulary``): ``move`` itself without messages, else ``(move, utterances)``."""
        if not self.messages:
            return int(move)
        bits = np.zeros(len(self.vocabulary), dtype=np.int8)
        bits[self._indices_of(list(says))] = 1
        return int(move), bits


def _world_of(env: Any) -> Any:
    return env.kitchen if isinstance(env, OvercookedEnv) else env.world


class _Policy:
    """A native policy made from an env: seeded from ``env.seed`` at each ``env.reset`` (unless
    ``seed`` is given), its calls recorded so that a copy can replay them."""

    def __init__(self, env: Any, seed: Optional[int], run: int) -> None:
        self.env, self.seed, self.run = env, seed, run
        self._calls: List[Tuple[int, List[str], int]] = []
        self._pending = False
        env._policies.add(self)
        self.reset()

    def reset(self) -> None:
        """Start afresh at the start of ``env``'s episode (``env.reset`` calls it)."""
        self._seed_used = self.env.seed if self.seed is None else self.seed
        self._native = self._make(_world_of(self.env), self._seed_used)
        self._calls = []
        self._pending = False

    def _make(self, world: Any, seed: int) -> Any:
        raise NotImplementedError

    def _invoke(self, native: Any, world: Any, heard: List[str], extra: int) -> Tuple[int, List[str]]:
        action, says = native.step(world, heard)
        return int(action), list(says)

    def _step(self, heard: Sequence[str] = (), extra: int = 0) -> Tuple[int, List[str]]:
        self._restore()
        world = _world_of(self.env)
        self._calls.append((int(world.step_count), list(heard), extra))
        return self._invoke(self._native, world, list(heard), extra)

    def _restore(self) -> None:
        """After unpickling: the native policy again, by replaying its calls on the env's steps."""
        if not self._pending:
            return
        world = _world_of(self.env)
        cls, args, history = world.__reduce__()
        scratch = cls(*args)
        self._native = self._make(scratch, self._seed_used)
        for t, heard, extra in self._calls:
            while scratch.step_count < t:
                scratch.step(history[scratch.step_count])
            self._invoke(self._native, scratch, heard, extra)
        self._pending = False

    def __getstate__(self) -> Dict[str, Any]:
        state = dict(self.__dict__)
        state["_native"] = None
        state["_pending"] = True
        return state

    def __setstate__(self, state: Dict[str, Any]) -> None:
        self.__dict__.update(state)
        policies = getattr(self.env, "_policies", None)
        if policies is not None:
            policies.add(self)


class _AssistantPolicy(_Policy):
    """A native assistant made from an env: a policy with a mind."""

    def mind(self) -> Dict[str, Any]:
        """Its mind now (the native ``mind()``: belief, knowledge, scores, ...)."""
        self._restore()
        return dict(self._native.mind())


class OvercookedEnv(_Seeded, ParallelEnv):  # type: ignore[misc]
    """The Overcooked kitchen of a built-in recipe (``scenario``) or a level file (``path``);
    ``messages=True`` adds the message channel (see the module docs)."""

    metadata = {"name": "goma_overcooked_v0", "render_modes": ["ansi", "rgb_array"], "is_parallelizable": True}

    def __init__(
        self,
        scenario: Optional[str] = None,
        path: Optional[PathLike] = None,
        render_mode: Optional[str] = None,
        messages: bool = False,
    ) -> None:
        _check_render_mode(render_mode)
        self.kitchen = _goma.OvercookedKitchen(scenario, None if path is None else os.fspath(path))
        self.channels: List[str] = self.kitchen.channel_names
        self._shape = (self.kitchen.height, self.kitchen.width, len(self.channels))
        self._init_env(render_mode, messages)
        self.state_space = self._state_space()

    def _state_space(self) -> spaces.Box:
        return spaces.Box(low=0, high=1, shape=(len(AGENTS), *self._shape), dtype=np.uint8)

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str) -> spaces.Space:  # type: ignore[type-arg]
        """``agent``'s observation space (the same object every call): the kitchen's one-hot grid,
        with ``messages=True`` a ``Dict`` of it and the utterances ``heard``."""
        grid = spaces.Box(low=0, high=1, shape=self._shape, dtype=np.uint8)
        if not self.messages:
            return grid
        return spaces.Dict({"observation": grid, "heard": self._utterance_space()})

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str) -> spaces.Space:  # type: ignore[type-arg]
        """``agent``'s action space (the same object every call): the five moves, with
        ``messages=True`` a ``Tuple`` of a move and the utterances said."""
        if not self.messages:
            return spaces.Discrete(5)
        return spaces.Tuple((spaces.Discrete(5), self._utterance_space()))

    def _native_vocabulary(self) -> List[str]:
        return self.kitchen.vocabulary()

    def _messages_of(self, said: List[int]) -> List[str]:
        return [self.vocabulary[i] for i in sorted(set(said))]

    def _indices_of(self, messages: List[str]) -> List[int]:
        try:
            return [self._index[m] for m in messages]
        except KeyError as e:
            raise _goma.MessageError(f"{e.args[0]!r} is not a message of this kitchen") from None

    def _grid(self, seat: int) -> np.ndarray:
        return np.frombuffer(self.kitchen.view_one_hot(seat), dtype=np.uint8).reshape(self._shape).copy()

    def _observe(self) -> Dict[str, Any]:
        out: Dict[str, Any] = {}
        for agent in self.agents:
            grid = self._grid(AGENTS.index(agent))
            out[agent] = {"observation": grid, "heard": self._heard_bits(agent)} if self.messages else grid
        return out

    def state(self) -> np.ndarray:
        """Both agents' one-hot views stacked: ``(2, height, width, C)`` (``state_space``)."""
        return np.stack([self._grid(seat) for seat in range(len(AGENTS))])

    def _infos(self) -> Dict[str, Dict[str, Any]]:
        info = {"step": self.kitchen.step_count, "coldness": self.kitchen.coldness}
        return {agent: dict(info) for agent in self.agents}

    def reset(
        self, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[Dict[str, Any], Dict[str, Dict[str, Any]]]:
        """Back to the level's start; ``seed`` becomes ``env.seed``, the seed of the policies
        made from this env (the kitchen itself has no randomness)."""
        self.kitchen.reset()
        self.agents = list(AGENTS)
        self._new_episode(seed)
        return self._observe(), self._infos()

    def step(self, actions: Dict[str, Any]) -> StepResult:
        """Both agents act at once; an agent missing from ``actions`` stays (and says nothing)."""
        moves, said = self._split(actions)
        indices = _indices(self, moves, idle=4)
        before = self.kitchen.coldness
        done = self.kitchen.step(indices)
        self._said = said
        reward = -1.0 - float(self.kitchen.coldness - before)
        return self._pay(said, _result(self, reward, self.kitchen.all_delivered, done))

    def render(self) -> Union[str, np.ndarray, None]:
        """``"ansi"``: the kitchen as text; ``"rgb_array"``: the whole kitchen drawn as a
        ``(height * 32, width * 32, 3)`` ``uint8`` array (the same size every step)."""
        if self.render_mode == "ansi":
            return str(self.kitchen)
        if self.render_mode == "rgb_array":
            return _array(*self.kitchen.frame())
        return None

    def close(self) -> None:
        """Nothing to release: the native world holds no file or window."""


class HouseholdEnv(_Seeded, ParallelEnv):  # type: ignore[misc]
    """A household episode: a built-in scenario (``scenario``) or an episode file (``path``);
    ``messages=True`` adds the message channel (see the module docs)."""

    metadata = {"name": "goma_household_v0", "render_modes": ["ansi", "rgb_array"], "is_parallelizable": True}

    def __init__(
        self,
        scenario: Optional[str] = None,
        path: Optional[PathLike] = None,
        render_mode: Optional[str] = None,
        messages: bool = False,
    ) -> None:
        _check_render_mode(render_mode)
        self.world = _goma.HouseholdWorld(scenario, None if path is None else os.fspath(path))
        self._rows = len(self.world.node_ids)
        self._actions = len(self.world.action_names()) + 1
        self._errors: List[Optional[str]] = [None, None]
        self._init_env(render_mode, messages)
        self.state_space = self._state_space()

    def _state_space(self) -> spaces.Box:
        return spaces.Box(low=0, high=max(self._rows, 2), shape=(len(AGENTS), self._rows, 4), dtype=np.int64)

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str) -> spaces.Dict:
        """``agent``'s observation space (the same object every call): a ``Dict`` of the
        ``observation`` rows and the ``action_mask``, with ``messages=True`` also the mask of
        what may be said and the utterances ``heard``."""
        moves = spaces.Box(low=0, high=1, shape=(self._actions,), dtype=np.int8)
        parts: Dict[str, spaces.Space] = {  # type: ignore[type-arg]
            "observation": spaces.Box(low=0, high=max(self._rows, 2), shape=(self._rows, 4), dtype=np.int64),
            "action_mask": moves,
        }
        if self.messages:
            free = spaces.Box(low=0, high=2, shape=(len(self.vocabulary),), dtype=np.int8)
            parts["action_mask"] = spaces.Tuple((moves, free))
            parts["heard"] = self._utterance_space()
        return spaces.Dict(parts)

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str) -> spaces.Space:  # type: ignore[type-arg]
        """``agent``'s action space (the same object every call): an action index (0 does
        nothing), with ``messages=True`` a ``Tuple`` of it and the utterances said."""
        if not self.messages:
            return spaces.Discrete(self._actions)
        return spaces.Tuple((spaces.Discrete(self._actions), self._utterance_space()))

    def _native_vocabulary(self) -> List[str]:
        return self.world.vocabulary()

    def _messages_of(self, said: List[int]) -> List[str]:
        return self.world.messages_of(said)

    def _indices_of(self, messages: List[str]) -> List[int]:
        return self.world.indices_of(messages)

    def _view(self, seat: int) -> np.ndarray:
        return np.asarray(self.world.view(seat), dtype=np.int64).reshape(self._rows, 4)

    def action_mask(self, agent: str) -> np.ndarray:
        """``agent``'s action mask now: ``int8``, 1 for each action the executor would do."""
        return np.frombuffer(self.world.action_mask(AGENTS.index(agent)), dtype=np.int8).copy()

    def _mask(self, agent: str) -> Union[np.ndarray, Tuple[np.ndarray, np.ndarray]]:
        """The mask of ``agent``'s action space: the move mask, paired with gymnasium's
        MultiBinary mask of the utterances (2 everywhere: any message may be said) when the
        env has the message channel."""
        if not self.messages:
            return self.action_mask(agent)
        free = np.full(len(self.vocabulary), 2, dtype=np.int8)
        return self.action_mask(agent), free

    def _observe(self) -> Dict[str, Dict[str, Any]]:
        out: Dict[str, Dict[str, Any]] = {}
        for agent in self.agents:
            seen: Dict[str, Any] = {"observation": self._view(AGENTS.index(agent)), "action_mask": self._mask(agent)}
            if self.messages:
                seen["heard"] = self._heard_bits(agent)
            out[agent] = seen
        return out

    def state(self) -> np.ndarray:
        """Both agents' views stacked: ``(2, len(node_ids), 4)`` (``state_space``)."""
        return np.stack([self._view(seat) for seat in range(len(AGENTS))])

    def _infos(self) -> Dict[str, Dict[str, Any]]:
        return {
            agent: {
                "step": self.world.step_count,
                "error": self._errors[AGENTS.index(agent)],
                "action_mask": self._mask(agent),
            }
            for agent in self.agents
        }

    def reset(
        self, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[Dict[str, Dict[str, Any]], Dict[str, Dict[str, Any]]]:
        """Back to the episode's start; ``seed`` becomes ``env.seed``, the seed of the policies
        made from this env (the world itself is deterministic)."""
        self.world.reset()
        self.agents = list(AGENTS)
        self._errors = [None, None]
        self._new_episode(seed)
        return self._observe(), self._infos()

    def step(self, actions: Dict[str, Any]) -> StepResult:
        """Both agents act, the human first; an agent missing from ``actions`` does nothing
        (and says nothing)."""
        moves, said = self._split(actions)
        self._errors = self.world.step(_indices(self, moves, idle=0))
        self._said = said
        return self._pay(said, _result(self, -1.0, self.world.goal_satisfied, self.world.is_done))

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
        """Nothing to release: the native world holds no file or window."""


class HouseholdHumanPolicy(_Policy):
    """goma's simulated household human (seat ``"human"``) of ``env``: ``policy()`` is its action
    (``(move, utterances)`` with ``messages=True``: it hears the assistant, asks it for help at
    the first step and answers its questions). It starts afresh at each ``env.reset``, seeded
    with ``env.seed`` unless ``seed`` is given, as episode ``run`` of the batch runner. It asks
    for help (and leaves the requested part to the assistant) when ``asks_for_help``, by default
    when the env has the message channel."""

    def __init__(
        self, env: HouseholdEnv, seed: Optional[int] = None, run: int = 0, asks_for_help: Optional[bool] = None
    ) -> None:
        self.asks_for_help = env.messages if asks_for_help is None else asks_for_help
        super().__init__(env, seed, run)

    def _make(self, world: Any, seed: int) -> Any:
        return _goma.HouseholdHuman(world, run=self.run, seed=seed, asks_for_help=self.asks_for_help)

    def __call__(self, env: Optional[HouseholdEnv] = None) -> EnvAction:
        return cast(EnvAction, self.env.action_of("human", *self._step(self.env.heard("human"))))


class HouseholdAssistantPolicy(_AssistantPolicy):
    """goma's household assistant (``method`` ``"goma"``, ``"goma-value"``, or the
    ``"no-comm"``, ``"goal-agnostic"``, ``"coela"`` baselines) for seat ``"assistant"`` of
    ``env``: ``policy(human_action)`` is its action (``(move, utterances)`` with
    ``messages=True``, hearing the human), where ``human_action`` is the human's action of this
    step — the human acts first within a step and the assistant infers its goal from what it
    sees of it, as in the batch runner. Seeded as :class:`HouseholdHumanPolicy`; ``mind()`` is
    ``HouseholdAssistant.mind()``; ``message_likelihood`` as for ``goma.HouseholdAssistant``.
    """

    def __init__(
        self,
        env: HouseholdEnv,
        method: str = "goma",
        seed: Optional[int] = None,
        run: int = 0,
        settings: Optional[Dict[str, Union[float, int, bool, str]]] = None,
        message_likelihood: Optional[Any] = None,
    ) -> None:
        self.method, self.settings, self.message_likelihood = method, settings, message_likelihood
        super().__init__(env, seed, run)

    def _make(self, world: Any, seed: int) -> Any:
        return _goma.HouseholdAssistant(
            world,
            self.method,
            run=self.run,
            seed=seed,
            settings=self.settings,
            message_likelihood=self.message_likelihood,
        )

    def _invoke(self, native: Any, world: Any, heard: List[str], extra: int) -> Tuple[int, List[str]]:
        action, says = native.step(world, heard, human_action=extra)
        return int(action), list(says)

    def __call__(self, human_action: Any = 0) -> EnvAction:
        move = human_action[0] if isinstance(human_action, tuple) else human_action
        return cast(EnvAction, self.env.action_of("assistant", *self._step(self.env.heard("assistant"), int(move))))


class OvercookedHumanPolicy(_Policy):
    """goma's simulated human playing ``agent`` (``"human"`` or ``"assistant"``) of ``env``:
    ``policy()`` is its action (``(move, utterances)`` with ``messages=True``: it hears what the
    other agent said and answers its questions). It starts afresh at each ``env.reset``, seeded
    with ``env.seed`` unless ``seed`` is given, as episode ``run`` of the batch runner.
    """

    def __init__(
        self,
        env: OvercookedEnv,
        agent: str = "human",
        seed: Optional[int] = None,
        run: int = 0,
        dawdle: float = 0.1,
    ) -> None:
        if agent not in AGENTS:
            raise _goma.SettingsError(f"agent must be one of {AGENTS}, got {agent!r}")
        self.agent, self.dawdle = agent, dawdle
        super().__init__(env, seed, run)

    def _make(self, world: Any, seed: int) -> Any:
        return _goma.OvercookedHuman(
            world, AGENTS.index(self.agent), run=self.run, seed=seed, settings={"dawdle": self.dawdle}
        )

    def __call__(self, env: Optional[OvercookedEnv] = None) -> EnvAction:
        return cast(EnvAction, self.env.action_of(self.agent, *self._step(self.env.heard(self.agent))))


class OvercookedAssistantPolicy(_AssistantPolicy):
    """goma's assistant (``method`` ``"goma"``, ``"goma-value"``, or the ``"no-comm"`` /
    ``"heur-comm"`` baselines) for seat ``"assistant"`` of ``env``: ``policy()`` is its action
    (``(move, utterances)`` with ``messages=True``, hearing the human). Seeded as
    :class:`OvercookedHumanPolicy`; ``mind()`` is ``OvercookedAssistant.mind()``.
    """

    def __init__(
        self,
        env: OvercookedEnv,
        method: str = "goma",
        seed: Optional[int] = None,
        run: int = 0,
        settings: Optional[Dict[str, Union[float, int, bool, str]]] = None,
    ) -> None:
        self.method, self.settings = method, settings
        super().__init__(env, seed, run)

    def _make(self, world: Any, seed: int) -> Any:
        return _goma.OvercookedAssistant(world, self.method, run=self.run, seed=seed, settings=self.settings)

    def __call__(self, env: Optional[OvercookedEnv] = None) -> EnvAction:
        return cast(EnvAction, self.env.action_of("assistant", *self._step(self.env.heard("assistant"))))
