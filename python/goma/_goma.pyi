"""The native module built from ``crates/goma-py`` (see :mod:`goma` for the documented API)."""

from typing import Any, Dict, List, Optional, Union

__all__ = [
    "EpisodeError",
    "GomaError",
    "LevelError",
    "SettingsError",
    "__version__",
    "builtin_scenarios",
    "evaluate",
    "run_episode",
    "version",
]
__version__: str

class GomaError(Exception): ...
class LevelError(GomaError): ...
class EpisodeError(GomaError): ...
class SettingsError(GomaError): ...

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
    settings: Optional[Dict[str, Union[float, int, bool]]] = None,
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
    settings: Optional[Dict[str, Union[float, int, bool]]] = None,
) -> Dict[str, Any]: ...
