"""Shrink a failing campaign case to a minimal fault list (delta debugging, ddmin).

The elements are the case's fault specs plus, when it sets one, its base loss. A
candidate fails when re-running it (with its feasibility judged again) finds at least
one of the oracles the original run failed. `ddmin` (Zeller and Hildebrandt, 2002)
removes chunks of elements while the failure persists, then single elements, so the
result is 1-minimal: dropping any one element left makes the failure go away (within
the budget of runs).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from sim.fault_campaign import FaultCase, FaultCaseResult, execute, with_faults

LOSS = "<loss>"
"""The element that stands for the case's base loss."""


@dataclass(frozen=True)
class Shrunk:
    """The smallest failing case found and how many runs it took."""

    case: FaultCase
    outcome: FaultCaseResult
    runs: int


def ddmin(items: Sequence[str], fails: Callable[[list[str]], bool], budget: int) -> list[str]:
    """A 1-minimal sublist of `items` on which `fails` holds (`fails(items)` is assumed),
    calling `fails` at most `budget` times."""
    current = list(items)
    chunks = 2
    calls = 0
    while len(current) >= 1 and calls < budget:
        size = max(1, len(current) // chunks)
        parts = [current[i : i + size] for i in range(0, len(current), size)]
        reduced = False
        for part in parts:
            rest = [item for item in current if item not in part]
            calls += 1
            if fails(rest):
                current, chunks, reduced = rest, max(chunks - 1, 2), True
                break
            if calls >= budget:
                break
        if not reduced:
            if size == 1:
                break
            chunks = min(len(current), chunks * 2)
    return current


def shrink(case: FaultCase, failed: FaultCaseResult, budget: int = 40) -> Shrunk:
    """The smallest variant of `case` that still fails one of `failed`'s oracles."""
    wanted = set(failed.oracles())
    items = [*case.faults, *([LOSS] if case.loss is not None else [])]
    failing: dict[tuple[str, ...], FaultCaseResult] = {tuple(items): failed}
    runs = 0

    def fails(subset: list[str]) -> bool:
        nonlocal runs
        loss = case.loss if LOSS in subset else None
        try:
            candidate = with_faults(case, [item for item in subset if item != LOSS], loss)
        except ValueError:
            return False  # e.g. a fault left that refers to a task another one withheld
        runs += 1
        outcome = execute(candidate)
        if wanted & set(outcome.oracles()):
            failing[tuple(subset)] = outcome
            return True
        return False

    kept = ddmin(items, fails, budget) if items else []
    final = failing[tuple(kept)]
    return Shrunk(final.case, final, runs)
