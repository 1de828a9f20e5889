"""Every public Python name has a docstring: each name of ``goma.__all__`` and of the public
modules' ``__all__`` (classes, functions, exceptions), the PettingZoo environments and policies of
``goma.envs``, and every public method and property of each such class, native or not."""

import inspect
from typing import Any, Iterator, List, Tuple

import goma
import goma.envs
import goma.llm
import goma.sweeps

# The environments and their policies, whose methods users call through PettingZoo.
ENV_CLASSES = [
    goma.envs.OvercookedEnv,
    goma.envs.HouseholdEnv,
    goma.envs.HouseholdHumanPolicy,
    goma.envs.HouseholdAssistantPolicy,
    goma.envs.OvercookedHumanPolicy,
    goma.envs.OvercookedAssistantPolicy,
]


def public_names() -> Iterator[Tuple[str, Any]]:
    """Each documented object a user can reach by a public name, with that name."""
    for module in (goma, goma.llm, goma.sweeps):
        for name in module.__all__:
            obj = getattr(module, name)
            if inspect.isclass(obj) or inspect.isroutine(obj):
                yield f"{module.__name__}.{name}", obj
    for cls in ENV_CLASSES:
        yield f"goma.envs.{cls.__name__}", cls


def own_members(cls: type) -> Iterator[Tuple[str, Any]]:
    """The public methods and properties of `cls` that goma defines: its own and those of its
    goma bases (not those of PettingZoo's or Python's, documented there)."""
    seen = set()
    for base in cls.__mro__:
        if not base.__module__.startswith("goma"):
            continue
        for name, member in vars(base).items():
            if name.startswith("_") or name in seen:
                continue
            seen.add(name)
            if inspect.isroutine(member) or isinstance(member, property) or inspect.isdatadescriptor(member):
                yield name, member


def undocumented() -> List[str]:
    """The public names, methods and properties without a docstring."""
    missing = []
    for name, obj in public_names():
        if not (obj.__doc__ or "").strip():
            missing.append(name)
        if inspect.isclass(obj):
            for member_name, member in own_members(obj):
                if not (getattr(member, "__doc__", None) or "").strip():
                    missing.append(f"{name}.{member_name}")
    return missing


def test_every_public_name_has_a_docstring() -> None:
    assert undocumented() == []


def test_the_walk_reaches_the_native_classes_and_their_methods() -> None:
    # The walk is not vacuous: it sees the native classes and the environments' own methods.
    names = dict(public_names())
    assert "goma.OvercookedKitchen" in names and "goma.envs.HouseholdEnv" in names
    assert "step" in dict(own_members(goma.OvercookedKitchen))
    assert "reset" in dict(own_members(goma.envs.HouseholdEnv))
