"""Open-loop route of one robot over a set of targets (thesis §5.2.1, §5.5.1, Table 5.1).

`construct_route` is the route a lone DEMiR-CF robot ends up driving: starting on the
first target, it forms its rough schedule over the unvisited targets (Algorithm 3; with
no other active robot Eq. 5.1 keeps them all), takes the top of the schedule under the
CC (Eq. 5.3) or FAC (Eq. 5.4) cost, visits it and repeats from there (Algorithm 4 runs
again whenever its world knowledge changes). It does not return to the start.

`improve` repairs such a route by 2-opt and Or-opt moves on the open path until no move
shortens it. Table 5.1 applies no such repair (§5.5.1); the thesis points to these
exchanges as the way to improve its results further (§5.5.2).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal, get_args

import numpy as np
from numpy.typing import ArrayLike, NDArray

from demircf.costs import (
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


def improve(points: ArrayLike, route: Sequence[int]) -> list[int]:
    """Shorten an open route by 2-opt and Or-opt moves until neither finds a gain.

    The first target stays first (the robot is standing on it); the last target is free.
    The result is a local optimum for both neighbourhoods and never longer than `route`.
    """
    apart = pairwise_distances(points)
    improved = list(route)
    while _two_opt_pass(apart, improved) or _or_opt_pass(apart, improved):
        pass
    return improved


def _two_opt_pass(apart: NDArray[np.float64], route: list[int]) -> bool:
    """Reverse every sub-path route[i..j] whose reversal shortens the route; in place."""
    changed = False
    last = len(route) - 1
    for i in range(1, last):
        for j in range(i + 1, last + 1):
            before, first, end = route[i - 1], route[i], route[j]
            removed = apart[before, first]
            added = apart[before, end]
            if j < last:
                after = route[j + 1]
                removed += apart[end, after]
                added += apart[first, after]
            if added < removed - _EPS:
                route[i : j + 1] = route[j : i - 1 : -1]
                changed = True
    return changed


def _or_opt_pass(apart: NDArray[np.float64], route: list[int]) -> bool:
    """Move one run of up to three targets, possibly reversed, if that shortens the route.

    Applies the first improving move found and returns True, or returns False when there
    is none; `route` is changed in place.
    """
    for length in range(1, OR_OPT_MAX_SEGMENT + 1):
        for i in range(1, len(route) - length + 1):
            segment = route[i : i + length]
            rest = route[:i] + route[i + length :]
            gain = apart[rest[i - 1], segment[0]]
            if i < len(rest):
                gain += apart[segment[-1], rest[i]] - apart[rest[i - 1], rest[i]]
            for k in range(1, len(rest) + 1):
                for piece in (segment, segment[::-1]):
                    if k == i and piece is segment:
                        continue
                    cost = apart[rest[k - 1], piece[0]]
                    if k < len(rest):
                        cost += apart[piece[-1], rest[k]] - apart[rest[k - 1], rest[k]]
                    if cost < gain - _EPS:
                        route[:] = rest[:k] + piece + rest[k:]
                        return True
    return False
