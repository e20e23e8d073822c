"""Open-loop route of one robot over a set of targets (thesis §5.2.1, §5.5.1, Table 5.1).

`construct_route` is the route a lone DEMiR-CF robot ends up driving: starting on the
first target, it forms its rough schedule over the unvisited targets (Algorithm 3; with
no other active robot Eq. 5.1 keeps them all), takes the top of the schedule under the
CC (Eq. 5.3) or FAC (Eq. 5.4) cost, visits it and repeats from there (Algorithm 4 runs
again whenever its world knowledge changes). It does not return to the start.

`improve` repairs such a route by 2-opt and Or-opt moves on the open path until no move
shortens it, and optionally iterates that repair from double-bridge kicks (iterated local
search, the perturbation of iterated Lin-Kernighan). Table 5.1 applies no such repair
(§5.5.1); the thesis points to these exchanges as the way to improve its results further
(§5.5.2).
"""

from __future__ import annotations

from collections.abc import Generator, Sequence
from typing import Literal, get_args

import numpy as np
from numpy.typing import ArrayLike, NDArray

from demircf.planning.costs import (
    FAC_ALPHA,
    as_points,
    closest_cost,
    farthest_addition_cost,
    pairwise_distances,
)

Heuristic = Literal["cc", "fac"]
HEURISTICS: tuple[Heuristic, ...] = get_args(Heuristic)

OR_OPT_MAX_SEGMENT = 3
"""Longest run of consecutive targets an Or-opt move relocates."""

KICK_SPAN = 10
"""Longest run of targets a double-bridge kick of `improve` moves."""

_EPS = 1e-9
"""A move must shorten the route by more than this to count as an improvement."""


def construct_route(
    points: ArrayLike, heuristic: Heuristic = "fac", alpha: float = FAC_ALPHA, start: int = 0
) -> list[int]:
    """Greedy open-loop route (indices into `points`) from `start`, no return.

    At each step the robot stands on the last target it visited and picks, among all
    unvisited targets, the one with the lowest cost under `heuristic` (`alpha` only
    matters for FAC). Equal costs go to the lowest index.
    """
    targets = as_points(points)
    if not 0 <= start < len(targets):
        raise ValueError(f"start {start} is not a target index (there are {len(targets)})")
    if heuristic not in HEURISTICS:
        raise ValueError(f"unknown heuristic {heuristic!r}; choose one of {HEURISTICS}")
    route = [start]
    unvisited = [index for index in range(len(targets)) if index != start]
    while unvisited:
        here = targets[route[-1]]
        candidates = targets[unvisited]
        if heuristic == "cc":
            costs = closest_cost(here, candidates)
        else:
            costs = farthest_addition_cost(here, candidates, alpha)
        route.append(unvisited.pop(int(np.argmin(costs))))
    return route


def route_length(points: ArrayLike, route: Sequence[int]) -> float:
    """Length of the open path visiting `points` in `route` order (no closing edge)."""
    steps = np.diff(as_points(points)[list(route)], axis=0)
    return float(np.hypot(steps[:, 0], steps[:, 1]).sum())


def improve(points: ArrayLike, route: Sequence[int], kicks: int = 0, seed: int = 0) -> list[int]:
    """Shorten an open route by 2-opt and Or-opt moves until neither finds a gain.

    The first target stays first (the robot is standing on it); the last target is free.
    The result is a local optimum for both neighbourhoods and never longer than `route`.
    With `kicks` > 0 the search is iterated (§5.5.2's "2-OR exchange" made stronger): the
    best route so far is perturbed by a random double-bridge move, a 4-opt move that
    2-opt and Or-opt cannot undo in one step, and repaired again; a repaired route that
    is no longer replaces the best. `seed` seeds the perturbations: same seed, same route.
    """
    apart = pairwise_distances(points)
    best = local_search(apart, list(route))
    if len(best) < 5 or kicks <= 0:
        return best
    best_length = _length(apart, best)
    rng = np.random.default_rng(seed)
    for _ in range(kicks):
        candidate = local_search(apart, double_bridge(best, rng))
        length = _length(apart, candidate)
        if length <= best_length - _EPS or (length <= best_length + _EPS and candidate != best):
            best, best_length = candidate, min(length, best_length)
    return best


Steps = Generator[int, None, bool]
"""Work in bounded steps: each item is how many candidate moves the step evaluated (its
elementary operations, what `demircf.planning.anytime` budgets); the return value tells whether
the work changed anything."""

STEP_OPS = 6_000
"""What one step's fixed part (a pass of numpy calls) costs, counted in candidate moves
(measured: about 40 us against 0.0066 us a move at 100 targets)."""


def finish(steps: Steps) -> bool:
    """Run `steps` to the end; whether they changed anything."""
    while True:
        try:
            next(steps)
        except StopIteration as stop:
            return bool(stop.value)


def local_search(apart: NDArray[np.float64], route: list[int]) -> list[int]:
    """Apply the best 2-opt move, else the best Or-opt move, until none shortens `route`.

    `apart` is the distance matrix; the first element of `route` stays first.
    """
    finish(local_search_steps(apart, route))
    return route


def local_search_steps(apart: NDArray[np.float64], route: list[int]) -> Steps:
    """`local_search` in steps: one 2-opt move, or the Or-opt moves of one run length.

    `route` changes in place, move by move, so that it is a whole route between steps.
    A route of one target or none (after its fixed first node) takes no step.
    """
    if len(route) <= 2:
        return False
    changed = False
    while True:
        moved = _best_two_opt(apart, route)
        yield max(1, len(route) - 1) ** 2
        if not moved:
            moved = yield from _or_opt_steps(apart, route)
        if not moved:
            return changed
        changed = True


def _length(apart: NDArray[np.float64], route: Sequence[int]) -> float:
    index = np.asarray(route)
    return float(apart[index[:-1], index[1:]].sum())


def double_bridge(route: Sequence[int], rng: np.random.Generator) -> list[int]:
    """A B C D -> A C B D, B and C short runs after the fixed first target (5 or more).

    B and C hold at most `KICK_SPAN` targets each, so that a kick stays local and the
    repair keeps most of the route (the segment-reversal-free kick of iterated LK).
    """
    n = len(route)
    a = int(rng.integers(1, n - 2))
    b = int(rng.integers(a + 1, min(a + KICK_SPAN, n - 1) + 1))
    c = int(rng.integers(b + 1, min(b + KICK_SPAN, n) + 1))
    return [*route[:a], *route[b:c], *route[a:b], *route[c:]]


def _best_two_opt(apart: NDArray[np.float64], route: list[int]) -> bool:
    """Reverse the sub-path route[i..j] (1 <= i < j) that shortens the route most; in place.

    Returns False when no reversal shortens it.
    """
    n = len(route)
    if n < 3:
        return False
    r = np.asarray(route)
    i = np.arange(1, n)[:, None]
    j = np.arange(1, n)[None, :]
    before, first, end = r[i - 1], r[i], r[j]
    nxt = np.minimum(j + 1, n - 1)
    has_next = j < n - 1
    after = r[nxt]
    gain = apart[before, first] - apart[before, end]
    gain = gain + np.where(has_next, apart[end, after] - apart[first, after], 0.0)
    gain = np.where(j > i, gain, -np.inf)
    flat = int(np.argmax(gain))
    if gain.flat[flat] <= _EPS:
        return False
    bi, bj = divmod(flat, n - 1)
    lo, hi = bi + 1, bj + 1
    route[lo : hi + 1] = route[lo : hi + 1][::-1]
    return True


def _or_opt_steps(apart: NDArray[np.float64], route: list[int]) -> Steps:
    """Move the run of up to three targets, possibly reversed, whose move gains most; one
    step per run length. Returns False when no such move shortens the route; `route` is
    changed in place."""
    best_gain, best_move = _EPS, None
    r = np.asarray(route)
    for length in range(1, OR_OPT_MAX_SEGMENT + 1):
        found = _best_run_move(apart, r, length)
        yield 2 * max(1, len(route) - length) ** 2
        if found is not None and found[0] > best_gain:
            best_gain, best_move = found
    if best_move is None:
        return False
    i, length, k, reverse = best_move
    run = route[i : i + length]
    kept = route[:i] + route[i + length :]
    route[:] = kept[:k] + (run[::-1] if reverse else run) + kept[k:]
    return True


def _best_run_move(
    apart: NDArray[np.float64], r: NDArray[np.intp], length: int
) -> tuple[float, tuple[int, int, int, bool]] | None:
    """The best Or-opt move of a run of `length` targets of route `r`: (gain, (start of
    the run, length, where it goes in the route without it, reversed)); the first best
    in the order (start, forward before reversed, place). None without such a run.

    Row i - 1 is the run r[i : i + length]; column k, the place after the k-th node of
    the route without the run (`rest`), before the next one if any."""
    n = len(r)
    m = n - length
    if m < 1:
        return None
    i = np.arange(1, m + 1)[:, None]
    k = np.arange(m)[None, :]
    head, tail = r[i[:, 0]], r[i[:, 0] + length - 1]
    left = r[np.where(k < i, k, k + length)]
    closing = k + 1 < m
    right = r[np.where(k + 1 < i, k + 1, np.minimum(k + 1 + length, n - 1))]
    removed = apart[r[i[:, 0] - 1], head]
    inner = i[:, 0] < m
    after = r[np.minimum(i[:, 0] + length, n - 1)]
    removed = removed + np.where(inner, apart[tail, after] - apart[r[i[:, 0] - 1], after], 0.0)
    base = np.where(closing, apart[left, right], 0.0)
    forward = apart[left, head[:, None]] + np.where(closing, apart[tail[:, None], right], 0.0)
    forward = forward - base
    backward = apart[left, tail[:, None]] + np.where(closing, apart[head[:, None], right], 0.0)
    backward = backward - base
    forward[np.arange(m), np.arange(m)] = np.inf  # putting the run back where it was
    where = np.stack([np.argmin(forward, axis=1), np.argmin(backward, axis=1)], axis=1)
    least = np.stack([forward.min(axis=1), backward.min(axis=1)], axis=1)
    gain = removed[:, None] - least
    flat = int(np.argmax(gain))
    row, reverse = divmod(flat, 2)
    return float(gain.flat[flat]), (row + 1, length, int(where[row, reverse]) + 1, bool(reverse))
