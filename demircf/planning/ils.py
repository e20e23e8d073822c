"""One robot's own route, repaired well: an iterated local search over open paths.

The thesis's single-robot route (§5.5.1, Table 5.1) is FAC's, repaired in §5.5.2 by a
"2-OR exchange". `improve` here is the robot's local planning made as good as a
library's: 2-opt and Or-opt (segments of 1 to 3 targets, moved either way round) over
each target's nearest neighbours with don't-look bits, iterated from segment-local
double-bridge kicks (Martin, Otto and Felten 1991; Johnson and McGeoch 1997) that are
kept when the repaired route is no longer. It changes nothing in the allocation: a route
is an order of one robot's own targets.

The robot starts on the route's first target and does not return: the path runs from
that target to a virtual end at distance 0 from every target, so that the last target
is free. Everything is plain Python over a distance table; the result depends on the
points, the route, the kicks and the seed only.
"""

from __future__ import annotations

import random
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from demircf.planning.costs import pairwise_distances

NEIGHBOURS = 10
"""Nearest neighbours each target's moves are tried with."""
KICK_SPAN = 30
"""How far along the route, in targets, a kick's three cuts lie from its first."""
SEGMENT = 3
"""The longest segment Or-opt moves."""
_EPS = 1e-10


class _Path:
    """An open path p[0..n] from the fixed start p[0] to the virtual end p[n] = n."""

    def __init__(self, dist: list[list[float]], route: Sequence[int]) -> None:
        self.d = dist
        self.p = [*route, len(route)]
        self.pos = [0] * len(self.p)
        self.gain = 0.0
        """What the moves applied so far shortened the path by (kicks count negative)."""
        self._index(0, len(self.p) - 1)

    def _index(self, lo: int, hi: int) -> None:
        p, pos = self.p, self.pos
        for i in range(lo, hi + 1):
            pos[p[i]] = i

    def length(self) -> float:
        d, p = self.d, self.p
        return sum(d[p[i]][p[i + 1]] for i in range(len(p) - 1))

    def reverse(self, i: int, j: int) -> None:
        """Reverse p[i..j] (2-opt), 1 <= i <= j <= n - 1."""
        self.p[i : j + 1] = self.p[i : j + 1][::-1]
        self._index(i, j)

    def two_opt(self, a: int, near: Sequence[int]) -> tuple[int, ...] | None:
        """The first 2-opt move that shortens the path through target `a` and one of its
        neighbours: apply it and return the targets whose edges changed."""
        d, p, pos = self.d, self.p, self.pos
        n = len(p) - 1
        i = pos[a]
        for b in near:
            j = pos[b]
            # Successor edges: (a, a+) and (b, b+) become (a, b) and (a+, b+).
            if i < j and i < n:
                a1, b1 = p[i + 1], p[j + 1]
                gain = d[a][a1] + d[b][b1] - d[a][b] - d[a1][b1]
                if gain > _EPS:
                    self.reverse(i + 1, j)
                    self.gain += gain
                    return a, a1, b, b1
            elif j < i and j < n:
                b1, a1 = p[j + 1], p[i + 1]
                gain = d[b][b1] + d[a][a1] - d[b][a] - d[b1][a1]
                if gain > _EPS:
                    self.reverse(j + 1, i)
                    self.gain += gain
                    return a, a1, b, b1
            # Predecessor edges: (a-, a) and (b-, b) become (a-, b-) and (a, b).
            if 1 < i < j:
                a0, b0 = p[i - 1], p[j - 1]
                gain = d[a0][a] + d[b0][b] - d[a0][b0] - d[a][b]
                if gain > _EPS:
                    self.reverse(i, j - 1)
                    self.gain += gain
                    return a, a0, b, b0
            elif 1 < j < i:
                b0, a0 = p[j - 1], p[i - 1]
                gain = d[b0][b] + d[a0][a] - d[b0][a0] - d[b][a]
                if gain > _EPS:
                    self.reverse(j, i - 1)
                    self.gain += gain
                    return a, a0, b, b0
        return None

    def or_opt(self, a: int, near: Sequence[int]) -> tuple[int, ...] | None:
        """The first Or-opt move of a segment starting or ending at target `a` (1 to
        `SEGMENT` targets) next to one of `a`'s neighbours, either way round."""
        d, p, pos = self.d, self.p, self.pos
        n = len(p) - 1
        i = pos[a]
        if i == 0:
            return None
        for size in range(1, SEGMENT + 1):
            for s in (i, i - size + 1):
                e = s + size - 1
                if s < 1 or e > n - 1:
                    continue
                prev, nxt = p[s - 1], p[e + 1]
                first, last = p[s], p[e]
                removed = d[prev][first] + d[last][nxt] - d[prev][nxt]
                other = last if a == first else first
                for b in near:
                    k = pos[b]
                    if s - 1 <= k <= e:
                        continue
                    # `a` next to `b`: after b (b, a .. other, b+) or before it
                    # (b-, other .. a, b).
                    for x, y in ((k, k + 1), (k - 1, k)):
                        if x < 0 or y > n or s - 1 <= x <= e:
                            continue
                        u, v = p[x], p[y]
                        if x == k:
                            added = d[u][a] + d[other][v] - d[u][v]
                            flip = a != first
                        else:
                            added = d[u][other] + d[a][v] - d[u][v]
                            flip = a == first
                        if removed - added > _EPS:
                            self._move(s, e, x, flip)
                            self.gain += removed - added
                            return prev, nxt, first, last, u, v
                if size == 1:
                    break
        return None

    def _move(self, s: int, e: int, x: int, flip: bool) -> None:
        """Move p[s..e] to just after p[x] (x outside s-1..e), reversed if `flip`."""
        p = self.p
        segment = p[s : e + 1]
        if flip:
            segment.reverse()
        if x < s:
            p[x + 1 : e + 1] = segment + p[x + 1 : s]
            self._index(x + 1, e)
        else:
            p[s : x + 1] = p[e + 1 : x + 1] + segment
            self._index(s, x)

    def double_bridge(self, rng: random.Random) -> list[int]:
        """A segment-local double bridge: A B C D -> A C B D with the three cuts within
        `KICK_SPAN` targets. Returns the ends of the three new edges (none when the path
        is too short for a kick)."""
        n = len(self.p) - 1
        if n < 8:
            return []
        a = rng.randint(1, n - 3)
        top = min(n, a + KICK_SPAN)
        b, c = sorted(rng.sample(range(a + 1, top + 1), 2))
        p, d = self.p, self.d
        self.gain += (
            d[p[a - 1]][p[a]]
            + d[p[b - 1]][p[b]]
            + d[p[c - 1]][p[c]]
            - d[p[a - 1]][p[b]]
            - d[p[c - 1]][p[a]]
            - d[p[b - 1]][p[c]]
        )
        p[a:c] = p[b:c] + p[a:b]
        self._index(a, c - 1)
        middle = a + c - b
        return [p[a - 1], p[a], p[middle - 1], p[middle], p[c - 1], p[c]]


def improve(points: ArrayLike, route: Sequence[int], kicks: int = 2000, seed: int = 0) -> list[int]:
    """`route` (a permutation of the points' indices, starting where the robot stands)
    shortened by 2-opt/Or-opt with neighbour lists, iterated from `kicks` segment-local
    double-bridge kicks seeded by `seed`; never longer than `route`, the first target
    kept first."""
    order = list(route)
    if len(order) < 4:
        return order
    apart = pairwise_distances(points)
    n = len(order)
    table = np.zeros((n + 1, n + 1))
    table[:n, :n] = apart
    dist: list[list[float]] = table.tolist()
    ranked = np.argsort(apart + np.diag(np.full(n, np.inf)), axis=1)[:, :NEIGHBOURS]
    near: list[list[int]] = ranked.tolist()
    path = _Path(dist, order)
    start_length = path.length()
    _descend(path, near, list(order))
    best, best_length = list(path.p), start_length - path.gain
    rng = random.Random(seed)
    for _ in range(kicks):
        touched = path.double_bridge(rng)
        if not touched:
            break
        _descend(path, near, touched)
        length = start_length - path.gain
        if length < best_length - _EPS:
            best, best_length = list(path.p), length
        elif length > best_length + _EPS:
            path.p = list(best)
            path._index(0, n)
            path.gain = start_length - best_length
        else:
            best = list(path.p)
    return best[:-1]


def _descend(path: _Path, near: list[list[int]], queue: list[int]) -> None:
    """Apply improving moves until none is left among the queued targets (don't-look bits:
    a target is tried again only when one of its edges changed)."""
    n = len(near)
    waiting = set(queue)
    todo = list(reversed(queue))
    while todo:
        a = todo.pop()
        waiting.discard(a)
        if a >= n:
            continue
        changed = path.two_opt(a, near[a]) or path.or_opt(a, near[a])
        if changed:
            for t in (a, *changed):
                if t < n and t not in waiting:
                    waiting.add(t)
                    todo.append(t)
