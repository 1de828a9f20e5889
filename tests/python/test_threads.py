"""The native objects used from several Python threads at once: a call that finds its object in
use by another call raises ``goma.BusyError`` (never pyo3's bare ``RuntimeError: Already
borrowed``), and the object works on afterwards exactly as one used from a single thread."""

from __future__ import annotations

import threading
from typing import Any, Callable, List, Optional, Tuple

import goma

THREADS = 4
CALLS = 5


def storm(call: Callable[[], Any]) -> Tuple[List[Any], List[BaseException]]:
    """``call`` from THREADS threads at once, CALLS times each: the results and the errors."""
    barrier = threading.Barrier(THREADS)
    results: List[Any] = []
    errors: List[BaseException] = []

    def hammer() -> None:
        barrier.wait()
        for _ in range(CALLS):
            try:
                results.append(call())
            except BaseException as e:  # noqa: BLE001 - every kind is checked below
                errors.append(e)

    threads = [threading.Thread(target=hammer) for _ in range(THREADS)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=60)
    assert not any(t.is_alive() for t in threads), "a thread hung"
    return results, errors


def household_team() -> Tuple[goma.HouseholdWorld, goma.HouseholdAssistant, int, List[str]]:
    world = goma.HouseholdWorld()
    human = goma.HouseholdHuman(world, asks_for_help=True)
    assistant = goma.HouseholdAssistant(world, "goma", run=1, seed=3)
    h, says = human.step(world)
    return world, assistant, h, says


def test_an_assistant_stepped_from_several_threads_raises_busy_error_and_stays_sound() -> None:
    world, assistant, h, says = household_team()
    results, errors = storm(lambda: assistant.step(world, says, human_action=h))
    assert errors, "the threads' steps overlapped (each plans off the GIL)"
    for e in errors:
        assert isinstance(e, goma.BusyError), repr(e)
        assert "HouseholdAssistant is in use by another call" in str(e)
    assert len(results) + len(errors) == THREADS * CALLS
    # The steps that ran ran whole, one at a time: a single thread's run of as many steps
    # of the same seed gives the same results, and the next step and the mind agree too.
    world2, single, h2, says2 = household_team()
    alone = [single.step(world2, says2, human_action=h2) for _ in results]
    assert sorted(results) == sorted(alone)
    assert assistant.step(world, says, human_action=h) == single.step(world2, says2, human_action=h2)
    assert assistant.mind() == single.mind()


def test_an_overcooked_assistant_and_human_stepped_from_several_threads() -> None:
    kitchen = goma.OvercookedKitchen("burger")
    for policy in (goma.OvercookedAssistant(kitchen, "goma"), goma.OvercookedHuman(kitchen, 0)):
        results, errors = storm(lambda: policy.step(kitchen))
        assert all(isinstance(e, goma.BusyError) for e in errors), errors
        assert len(results) + len(errors) == THREADS * CALLS
        assert policy.step(kitchen)[0] in range(5), "it works on after the storm"


def test_a_world_stepped_and_read_from_several_threads_stays_consistent() -> None:
    world = goma.HouseholdWorld()
    fresh_mask = goma.HouseholdWorld().action_mask(0)

    def step_and_read() -> Tuple[List[Optional[str]], bytes, int]:
        # Doing nothing changes no mask; the mask is computed off the GIL while others step.
        return world.step([0, 0]), world.action_mask(0), world.step_count

    results, errors = storm(step_and_read)
    assert all(isinstance(e, goma.BusyError) for e in errors), errors
    steps = sum(1 for r in results if r[0] == [None, None])
    assert all(mask == fresh_mask for _, mask, _ in results)
    assert world.step_count == steps == len(world.history)
    assert goma.HouseholdWorld().step([0, 0]) == [None, None]


def test_a_callback_that_calls_its_own_assistant_gets_busy_error() -> None:
    seen: List[BaseException] = []
    holder: List[goma.HouseholdAssistant] = []

    def likelihood(message: str, goals: List[List[str]]) -> None:
        try:
            holder[0].mind()
        except goma.BusyError as e:
            seen.append(e)
        return None

    world = goma.HouseholdWorld()
    human = goma.HouseholdHuman(world, asks_for_help=True)
    holder.append(goma.HouseholdAssistant(world, "goma", message_likelihood=likelihood))
    h, says = human.step(world)
    plain = goma.HouseholdAssistant(world, "goma")
    assert holder[0].step(world, says, human_action=h) == plain.step(world, says, human_action=h)
    assert len(seen) == 1 and "in use by another call" in str(seen[0])
    assert holder[0].mind() == plain.mind(), "the step went on with the built-in likelihood"
