"""The native module built from ``crates/goma-py`` (see :mod:`goma` for the documented API)."""

from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple, Union, final

__all__ = [
    "EpisodeError",
    "GomaError",
    "LevelError",
    "SettingsError",
    "ActionError",
    "MessageError",
    "PictureError",
    "OvercookedAssistant",
    "OvercookedKitchen",
    "OvercookedHuman",
    "HouseholdWorld",
    "HouseholdHuman",
    "HouseholdAssistant",
    "__version__",
    "builtin_scenarios",
    "evaluate",
    "plot_dir",
    "plot_summary",
    "render_episode",
    "run_episode",
    "version",
]
__version__: str

class GomaError(Exception): ...
class LevelError(GomaError): ...
class EpisodeError(GomaError): ...
class SettingsError(GomaError): ...
class ActionError(GomaError): ...
class MessageError(GomaError): ...
class PictureError(GomaError): ...

@final
class OvercookedKitchen:
    def __new__(cls, scenario: Optional[str] = None, path: Optional[str] = None) -> "OvercookedKitchen": ...
    def reset(self) -> None: ...
    def step(self, actions: List[int]) -> bool: ...
    def view(self, seat: int) -> List[int]: ...
    def frame(self) -> Tuple[int, int, bytes]: ...
    @property
    def name(self) -> str: ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def channels(self) -> int: ...
    @property
    def code_limit(self) -> int: ...
    @property
    def step_count(self) -> int: ...
    @property
    def max_steps(self) -> int: ...
    @property
    def coldness(self) -> int: ...
    @property
    def all_delivered(self) -> bool: ...
    @property
    def is_done(self) -> bool: ...

@final
class OvercookedHuman:
    def __new__(
        cls,
        kitchen: OvercookedKitchen,
        seat: int = 0,
        *,
        run: int = 0,
        seed: int = 0,
        settings: Optional[Dict[str, Union[float, int, bool, str]]] = None,
    ) -> "OvercookedHuman": ...
    def step(self, kitchen: OvercookedKitchen, heard: List[str] = ...) -> Tuple[int, List[str]]: ...
    def act(self, kitchen: OvercookedKitchen) -> int: ...

@final
class OvercookedAssistant:
    def __new__(
        cls,
        kitchen: OvercookedKitchen,
        method: str = "goma",
        *,
        run: int = 0,
        seed: int = 0,
        settings: Optional[Dict[str, Union[float, int, bool, str]]] = None,
    ) -> "OvercookedAssistant": ...
    def step(self, kitchen: OvercookedKitchen, heard: List[str] = ...) -> Tuple[int, List[str]]: ...
    @property
    def method(self) -> str: ...
    def mind(self) -> Dict[str, Any]: ...

@final
class HouseholdWorld:
    def __new__(cls, scenario: Optional[str] = None, path: Optional[str] = None) -> "HouseholdWorld": ...
    def reset(self) -> None: ...
    def step(self, actions: List[int]) -> List[Optional[str]]: ...
    def view(self, seat: int) -> List[int]: ...
    def action_names(self) -> List[str]: ...
    @property
    def node_ids(self) -> List[int]: ...
    @property
    def node_classes(self) -> Dict[int, str]: ...
    @property
    def name(self) -> str: ...
    @property
    def goal(self) -> List[str]: ...
    @property
    def step_count(self) -> int: ...
    @property
    def max_steps(self) -> int: ...
    @property
    def goal_satisfied(self) -> bool: ...
    @property
    def is_done(self) -> bool: ...

@final
class HouseholdHuman:
    def __new__(
        cls,
        world: HouseholdWorld,
        *,
        run: int = 0,
        seed: int = 0,
        asks_for_help: bool = False,
        settings: Optional[Dict[str, Union[float, int, bool, str]]] = None,
    ) -> "HouseholdHuman": ...
    def act(self, world: HouseholdWorld) -> int: ...
    def step(self, world: HouseholdWorld, heard: List[str] = ...) -> Tuple[int, List[str]]: ...

@final
class HouseholdAssistant:
    def __new__(
        cls,
        world: HouseholdWorld,
        method: str = "goma",
        *,
        run: int = 0,
        seed: int = 0,
        settings: Optional[Dict[str, Union[float, int, bool, str]]] = None,
        message_likelihood: Optional[Callable[[str, List[List[str]]], Optional[List[float]]]] = None,
    ) -> "HouseholdAssistant": ...
    def step(
        self, world: HouseholdWorld, heard: List[str] = ..., human_action: int = 0
    ) -> Tuple[int, List[str]]: ...
    @property
    def method(self) -> str: ...
    def mind(self) -> Dict[str, Any]: ...

def version() -> str: ...
def builtin_scenarios(domain: str) -> List[str]: ...
def run_episode(
    domain: str,
    method: str = "goma",
    *,
    scenario: Optional[str] = None,
    path: Optional[str] = None,
    run: int = 0,
    seed: int = 0,
    settings: Optional[Dict[str, Union[float, int, bool, str]]] = None,
    log: bool = False,
) -> Dict[str, Any]: ...
def evaluate(
    domain: Optional[str] = None,
    methods: Optional[List[str]] = None,
    *,
    runs: Optional[int] = None,
    seed: int = 0,
    path: Optional[str] = None,
    jobs: Optional[int] = None,
    settings: Optional[Dict[str, Union[float, int, bool, str]]] = None,
) -> Dict[str, Any]: ...
def plot_dir(dir: str, path: str) -> Path: ...
def plot_summary(summary: Mapping[str, Any], path: str) -> None: ...
def render_episode(
    domain: str,
    method: str = "goma",
    *,
    out: str,
    scenario: Optional[str] = None,
    path: Optional[str] = None,
    run: int = 0,
    seed: int = 0,
    settings: Optional[Dict[str, Union[float, int, bool, str]]] = None,
) -> Dict[str, Any]: ...
