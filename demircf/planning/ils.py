"""One robot's own route, repaired well: an iterated local search over open paths.

The thesis's single-robot route (§5.5.1, Table 5.1) is FAC's, repaired in §5.5.2 by a
"2-OR exchange". `repair` here is the robot's local planning made as good as a
library's (issue 29 item 6):

* moves: 2-opt (with the tail reversal an open path allows), Or-opt (segments of 1 to 3
  targets, moved either way round) and the pure 3-opt segment swap (Or-3opt), each over
  a target's `NEIGHBOURS` nearest neighbours, pruned by the gain criterion (a new edge
  must be shorter than the edge it replaces) and queued by don't-look bits;
* kicks: segment-local double bridges (Martin, Otto and Felten 1991; Johnson and
  McGeoch 1997), the three cuts within `KICK_SPAN` targets;
* acceptance: a repaired kick is walked on while it is within `THRESHOLD` of the best
  route found, and the walk goes back to its last accepted route otherwise;
* budget: at most `kicks` kicks within `seconds` of wall clock.

It changes nothing in the allocation: a route is an order of one robot's own targets.
The robot starts on the route's first target and does not return: the path runs from
that target to a virtual end at distance 0 from every target, so that the last target
is free. The representation is an array path with a position index (2-opt reverses a
slice) over a distance table of Python floats, which plain Python reads fastest; the
result depends on the points, the route, the kicks and the seed only, unless the clock
ends the search first (`Repair.out_of_time`).
"""

from __future__ import annotations

import random
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from demircf.planning.costs import pairwise_distances

NEIGHBOURS = 10
"""Nearest neighbours each target's moves are tried with."""
KICK_SPAN = 60
"""How far along the route, in targets, a kick's three cuts lie from its first."""
SEGMENT = 3
"""The longest segment Or-opt moves."""
STALL = 300
"""Kicks without a shorter route after which the walk restarts from the best route,
kicked anywhere along it (a double bridge whose cuts may lie far apart)."""
THRESHOLD = 0.002
"""How much longer than the best route, as a fraction of it (0.2 %), a repaired kick may
be and still be walked on."""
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
        neighbours `b` closer to `a` than the edge of `a` it removes (the neighbour-list
        gain criterion: a later neighbour cannot pay for the new edge (a, b)): apply it
        and return the targets whose edges changed. Reversing the tail from `a`'s
        successor or from `a` (its edge to the virtual end is free) is tried too."""
        d, p, pos = self.d, self.p, self.pos
        n = len(p) - 1
        i = pos[a]
        da = d[a]
        if i < n:
            a1 = p[i + 1]
            limit = da[a1]
            for b in near:
                dab = da[b]
                if dab >= limit:
                    break
                j = pos[b]
                # Successor edges: (a, a+) and (b, b+) become (a, b) and (a+, b+).
                if i < j:
                    b1 = p[j + 1]
                    gain = limit + d[b][b1] - dab - d[a1][b1]
                    if gain > _EPS:
                        self.reverse(i + 1, j)
                        self.gain += gain
                        return a, a1, b, b1
                elif j < i:
                    b1 = p[j + 1]
                    gain = d[b][b1] + limit - dab - d[b1][a1]
                    if gain > _EPS:
                        self.reverse(j + 1, i)
                        self.gain += gain
                        return a, a1, b, b1
        if i > 0:
            a0 = p[i - 1]
            limit = da[a0]
            for b in near:
                dab = da[b]
                if dab >= limit:
                    break
                j = pos[b]
                # Predecessor edges: (a-, a) and (b-, b) become (a-, b-) and (a, b).
                if i < j:
                    b0 = p[j - 1]
                    gain = limit + d[b0][b] - d[a0][b0] - dab
                    if gain > _EPS:
                        self.reverse(i, j - 1)
                        self.gain += gain
                        return a, a0, b, b0
                elif 0 < j < i:
                    b0 = p[j - 1]
                    gain = d[b0][b] + limit - d[b0][a0] - dab
                    if gain > _EPS:
                        self.reverse(j, i - 1)
                        self.gain += gain
                        return a, a0, b, b0
            # The tail from `a` reversed: (a-, a) becomes (a-, last), (last, end) (a, end).
            last = p[n - 1]
            if i < n - 1:
                gain = limit - d[a0][last]
                if gain > _EPS:
                    self.reverse(i, n - 1)
                    self.gain += gain
                    return a, a0, last
        return None

    def or_opt(self, a: int, near: Sequence[int]) -> tuple[int, ...] | None:
        """The first Or-opt move of a segment starting or ending at target `a` (1 to
        `SEGMENT` targets) next to one of `a`'s neighbours `b`, either way round; only the
        neighbours closer to `a` than the segment's edge at `a` that the move removes."""
        d, p, pos = self.d, self.p, self.pos
        n = len(p) - 1
        i = pos[a]
        if i == 0:
            return None
        da = d[a]
        head_limit, tail_limit = da[p[i - 1]], da[p[i + 1]]
        top = max(head_limit, tail_limit)
        # (s, e, prev, nxt, other end, limit, what removing p[s..e] saves, a is first)
        closest = da[near[0]]
        if closest >= top:
            return None
        heads, tails = closest < head_limit, closest < tail_limit
        segments = []
        for size in range(1, SEGMENT + 1):
            for s in (i,) if size == 1 else (i, i - size + 1):
                e = s + size - 1
                if s < 1 or e > n - 1:
                    continue
                if size > 1 and not (heads if s == i else tails):
                    continue  # no neighbour is closer than the edge the move removes
                prev, nxt, first, last = p[s - 1], p[e + 1], p[s], p[e]
                saved = d[prev][first] + d[last][nxt] - d[prev][nxt]
                if size == 1:
                    segments.append((s, e, prev, nxt, a, top, saved, True))
                elif s == i:
                    segments.append((s, e, prev, nxt, last, head_limit, saved, True))
                else:
                    segments.append((s, e, prev, nxt, first, tail_limit, saved, False))
        for b in near:
            dab = da[b]
            if dab >= top:
                break
            k = pos[b]
            db = d[b]
            for s, e, prev, nxt, other, limit, saved, head in segments:
                if dab >= limit or s - 1 <= k <= e:
                    continue
                do = d[other]
                # After b: (b, a .. other, b+).
                v = p[k + 1]
                gain = saved - dab - do[v] + db[v]
                if gain > _EPS:
                    self._move(s, e, k, not head)
                    self.gain += gain
                    return prev, nxt, a, other, b, v
                # Before b: (b-, other .. a, b).
                if k > 0 and k != e + 1:
                    u = p[k - 1]
                    gain = saved - dab - do[u] + d[u][b]
                    if gain > _EPS:
                        self._move(s, e, k - 1, head)
                        self.gain += gain
                        return prev, nxt, a, other, u, b
        return None

    def segment_swap(self, a: int, near: list[list[int]]) -> tuple[int, ...] | None:
        """The first pure 3-opt move (Or-3opt: two consecutive segments swapped, neither
        reversed) whose first new edge joins `a` to a neighbour `c` and whose second
        joins `a`'s successor `a1` to one of its neighbours `e`, each closer than the
        edges removed so far (the sequential gain criterion of Lin and Kernighan 1973):
        a a1 .. pj c .. e f becomes a c .. e a1 .. pj f."""
        d, p, pos = self.d, self.p, self.pos
        n = len(p) - 1
        i = pos[a]
        if i >= n - 2:
            return None
        a1 = p[i + 1]
        da, da1 = d[a], d[a1]
        base = da[a1]
        for c in near[a]:
            g1 = base - da[c]
            if g1 <= _EPS:
                break
            jc = pos[c]
            if jc <= i + 1:
                continue
            pj = p[jc - 1]
            g1 += d[pj][c]
            dpj = d[pj]
            for e in near[a1]:
                g2 = g1 - da1[e]
                if g2 <= _EPS:
                    break
                k = pos[e]
                if k < jc:
                    continue
                f = p[k + 1]
                gain = g2 + d[e][f] - dpj[f]
                if gain > _EPS:
                    p[i + 1 : k + 1] = p[jc : k + 1] + p[i + 1 : jc]
                    self._index(i + 1, k)
                    self.gain += gain
                    return a, a1, pj, c, e, f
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

    def double_bridge(self, rng: random.Random, span: int = KICK_SPAN) -> list[int]:
        """A segment-local double bridge: A B C D -> A C B D with the three cuts within
        `span` targets. Returns the ends of the three new edges (none when the path is
        too short for a kick)."""
        n = len(self.p) - 1
        if n < 8:
            return []
        a = rng.randint(1, n - 3)
        top = min(n, a + span)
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


KICKS = 4000
"""Kicks `improve` makes at most by default: about 1 s of one core at 150 targets."""
SECONDS = 1.8
"""Wall-clock budget of `improve` by default, in seconds (the issue's bound is 2 s; the
rest is left for reading the file and building the route)."""


@dataclass(frozen=True)
class Repair:
    """What `repair` did: the route, the kicks it made and why it stopped."""

    route: list[int]
    kicks: int
    seconds: float
    out_of_time: bool
    """True when the wall-clock budget, not the kick count, ended the search: only then
    can the route depend on the machine's speed."""


def improve(
    points: ArrayLike,
    route: Sequence[int],
    kicks: int = KICKS,
    seed: int = 0,
    seconds: float | None = None,
) -> list[int]:
    """`route` (a permutation of the points' indices, starting where the robot stands)
    shortened by 2-opt/Or-opt with neighbour lists, iterated from at most `kicks`
    segment-local double-bridge kicks seeded by `seed` within `seconds` of wall clock
    (None: no clock); never longer than `route`, the first target kept first."""
    return repair(points, route, kicks, seed, seconds).route


def repair(
    points: ArrayLike,
    route: Sequence[int],
    kicks: int = KICKS,
    seed: int = 0,
    seconds: float | None = SECONDS,
) -> Repair:
    """`improve` with its account: the search stops after `kicks` kicks or once
    `seconds` of wall clock have passed, whichever comes first. The same points, route,
    kicks and seed give the same route whenever the clock does not stop it."""
    started = time.perf_counter()
    deadline = None if seconds is None else started + seconds
    order = list(route)
    if len(order) < 4:
        return Repair(order, 0, time.perf_counter() - started, False)
    apart = pairwise_distances(points)
    n = len(order)
    table = np.zeros((n + 1, n + 1))
    table[:n, :n] = apart
    dist: list[list[float]] = table.tolist()
    ranked = np.argsort(apart + np.diag(np.full(n, np.inf)), axis=1, kind="stable")
    near: list[list[int]] = ranked[:, :NEIGHBOURS].tolist()
    path = _Path(dist, order)
    start_length = path.length()
    _descend(path, near, list(order))
    best, best_length = list(path.p), start_length - path.gain
    current, current_length = best, best_length
    rng = random.Random(seed)
    done, improved, out_of_time = 0, 0, False
    while done < kicks:
        if deadline is not None and time.perf_counter() >= deadline:
            out_of_time = True
            break
        stalled = done - improved >= STALL
        if stalled:  # restart the walk from the best route, kicked anywhere
            path.p = list(best)
            path._index(0, n)
            path.gain = start_length - best_length
            improved = done
        touched = path.double_bridge(rng, n if stalled else KICK_SPAN)
        if not touched:
            break
        done += 1
        _descend(path, near, touched)
        length = start_length - path.gain
        if stalled:
            current, current_length = list(path.p), length
        if length < best_length - _EPS:
            improved = done
            best, best_length = list(path.p), length
            current, current_length = best, length
        elif length <= best_length * (1.0 + THRESHOLD) + _EPS:
            current, current_length = list(path.p), length
            if length <= best_length + _EPS:
                best = current
        else:
            path.p = list(current)
            path._index(0, n)
            path.gain = start_length - current_length
    result = best[:-1]
    if _length(dist, result) > _length(dist, order):  # rounding only; never longer
        result = order
    return Repair(result, done, time.perf_counter() - started, out_of_time)


def _length(dist: list[list[float]], route: Sequence[int]) -> float:
    """Length of the open path `route` over the table `dist`."""
    return sum(dist[route[k]][route[k + 1]] for k in range(len(route) - 1))


def _descend(path: _Path, near: list[list[int]], queue: list[int]) -> None:
    """Apply improving moves until none is left among the queued targets (don't-look bits:
    a target is tried again only when one of its edges changed)."""
    n = len(near)
    waiting = bytearray(n + 1)
    todo = [t for t in reversed(queue) if t < n]
    for t in todo:
        waiting[t] = 1
    two_opt, or_opt, swap = path.two_opt, path.or_opt, path.segment_swap
    while todo:
        a = todo.pop()
        waiting[a] = 0
        changed = two_opt(a, near[a]) or or_opt(a, near[a]) or swap(a, near)
        if changed:
            for t in (a, *changed):
                if t < n and not waiting[t]:
                    waiting[t] = 1
                    todo.append(t)
