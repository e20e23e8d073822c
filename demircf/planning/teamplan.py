"""Team plans of the MTRP in bounded steps: SSI construction and iterated repair.

A team plan gives every robot an open route over the targets (thesis §5.2.1; the
insertion bid rule of `demircf.runtime.rough`). It is built by sequential single-item insertion
(SSI, Lagoudakis et al. 2005) and repaired by §5.5.2's "2-OR exchange" made stronger:
2-opt and Or-opt within a route, relocation of a target to another route and 2-opt*
between routes, iterated from random kicks. Every part runs as `Steps` (a generator
whose items count the candidate moves a step evaluated), so that a robot can spread the
work over its decisions (`demircf.planning.anytime`); run to the end (`team_plan`), the steps do
exactly what a one-shot planner does.

What a plan still owes is explicit (`Work`): the targets not inserted yet, the routes
not repaired yet, whether moves between routes are pending, and the kicks left. Between
any two steps the routes are whole, so the work can be stopped there, its routes
changed (targets gone, targets added), and resumed.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from demircf.mission.model import Objective, Point
from demircf.planning.routing import Steps, double_bridge, finish, local_search_steps

Leads = Sequence[float]
"""Per route, the way its robot still drives to the route's start (time objective)."""

PLAN_KICKS = 30
"""Least perturbations of the iterated repair of a team plan (`fresh_work`)."""
KICK_BUDGET = 3000
"""Perturbations times targets of the iterated repair of a team plan: small plans get
more perturbations (300 at 10 targets), which cost little there."""

_EPS = 1e-9


@dataclass
class Work:
    """What a team plan still owes, over a distance matrix whose first len(routes) nodes
    are the robots' starts.

    Attributes:
        routes: one route of node indices per robot, starting at its robot's node; the
            best plan known, short of `left`.
        left: nodes not inserted yet, in the order SSI takes them up.
        dirty: routes not repaired (2-opt/Or-opt) since they changed.
        between: whether moves between routes are pending.
        kicks: perturbations of the iterated repair still owed.
        rng: the perturbations' random generator.
        insertion: the SSI under way, if any (for `Insertion.completed`).
    """

    routes: list[list[int]]
    left: list[int] = field(default_factory=list)
    dirty: set[int] = field(default_factory=set)
    between: bool = False
    kicks: int = 0
    rng: np.random.Generator = field(default_factory=lambda: np.random.default_rng(0))
    insertion: Insertion | None = None

    @property
    def pending(self) -> bool:
        """Whether any work is left."""
        return bool(self.left or self.dirty or self.between or self.kicks > 0)


def fresh_work(n_robots: int, n_nodes: int) -> Work:
    """The work of a plan made anew: SSI of every target, then the iterated repair with
    `KICK_BUDGET` over the targets kicks, at least `PLAN_KICKS`."""
    targets = n_nodes - n_robots
    return Work(
        routes=[[r] for r in range(n_robots)],
        left=list(range(n_robots, n_nodes)),
        dirty=set(range(n_robots)),
        between=True,
        kicks=max(PLAN_KICKS, KICK_BUDGET // max(1, targets)),
    )


def work_steps(
    apart: NDArray[np.float64], work: Work, objective: Objective, leads: Leads = ()
) -> Steps:
    """Everything `work` owes, in order: SSI of `left` (a route that takes a node needs
    repair, and so do the moves between routes), 2-opt/Or-opt of the dirty routes,
    relocation/2-opt* between routes, then the kicks."""
    if work.left:
        work.insertion = Insertion(apart, work, objective, leads)
        yield from work.insertion.steps()
        work.insertion = None
    for k in sorted(work.dirty):
        yield from local_search_steps(apart, work.routes[k])
        work.dirty.discard(k)
    if work.between:
        yield from between_steps(apart, work.routes, objective, leads, work.dirty)
        work.between = False
    yield from kick_steps(apart, work, objective, leads)
    return True


def distance_matrix(points: NDArray[np.float64]) -> NDArray[np.float64]:
    """The Euclidean distances between all rows of `points` (square root of the summed
    squares: a fourth of `np.hypot`'s time, at most an ulp apart from it)."""
    x, y = points[:, 0], points[:, 1]
    return np.sqrt((x[:, None] - x[None, :]) ** 2 + (y[:, None] - y[None, :]) ** 2)


def distances_from(points: NDArray[np.float64], point: NDArray[np.float64]) -> NDArray[np.float64]:
    """The distances from `point` to every row of `points`, as `distance_matrix` has them."""
    return np.sqrt((points[:, 0] - point[0]) ** 2 + (points[:, 1] - point[1]) ** 2)


def team_plan(
    robots: tuple[tuple[str, Point], ...],
    targets: tuple[tuple[int, Point], ...],
    objective: Objective,
    leads: tuple[float, ...] = (),
) -> tuple[tuple[int, ...], ...]:
    """Open routes of `robots` (id, start) over `targets` (id, point), made in one go:
    SSI, then the iterated repair (`fresh_work`). Returns one route of target ids per
    robot. The bid of SSI is the insertion cost for `PATH` and the route's resulting
    length for `TIME` (MiniMax), counted from `leads` (per robot, the way it still
    drives to its start; none by default)."""
    points = np.asarray([p for _, p in robots] + [p for _, p in targets], dtype=float)
    apart = distance_matrix(points.reshape(-1, 2))
    n_robots = len(robots)
    work = fresh_work(n_robots, len(apart))
    finish(work_steps(apart, work, objective, leads))
    return tuple(tuple(targets[i - n_robots][0] for i in route[1:]) for route in work.routes)


def insert_sequentially(
    apart: NDArray[np.float64], n_robots: int, objective: Objective, leads: Leads = ()
) -> list[list[int]]:
    """SSI over a distance matrix whose first `n_robots` nodes are the robots' starts and
    the rest targets: one route of node indices per robot, each starting at its robot."""
    work = Work([[r] for r in range(n_robots)], list(range(n_robots, len(apart))))
    finish(Insertion(apart, work, objective, leads).steps())
    return work.routes


class Insertion:
    """SSI of `work.left` into `work.routes`, one node per step: while a node is left,
    the pair (route, node) with the best bid is taken (the lowest route first on a tie
    within 1e-9), the node inserted where it costs least, its route marked dirty. Only
    the route that took a node has its bids computed again."""

    def __init__(
        self, apart: NDArray[np.float64], work: Work, objective: Objective, leads: Leads
    ) -> None:
        self.apart = apart
        self.work = work
        self.objective = objective
        self.lead = _leads(leads, len(work.routes))
        self.bids: NDArray[np.float64] | None = None
        """Per route (row), its bid for every node left (column)."""
        self.where: NDArray[np.intp] | None = None
        """Per route, where in it each node left would go."""
        self.filled = 0
        """Routes whose rows are computed (the rows come one route per step)."""

    def _fill(self, r: int) -> None:
        """Route r's row of `bids` and `where`."""
        if self.bids is None or self.where is None:
            shape = (len(self.work.routes), len(self.work.left))
            self.bids, self.where = np.full(shape, np.inf), np.zeros(shape, dtype=np.intp)
        self.bids[r], self.where[r] = self._bids(r, self.work.routes[r])
        self.filled = r + 1

    def _bids(self, r: int, route: Sequence[int]) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
        """Route r's bid for every node left (its least added length for `PATH`, its
        length from its lead on with the node for `TIME`) and where it would go."""
        added, where = _insertions(self.apart, route, self.work.left)
        if self.objective is Objective.PATH:
            return added, where
        return added + self.lead[r] + _length(self.apart, route), where

    def steps(self) -> Steps:
        """The insertions, one per step (the bids of every route first)."""
        work = self.work
        for r in range(self.filled, len(work.routes)):
            self._fill(r)
            yield len(work.routes[r]) * len(work.left)
        assert self.bids is not None and self.where is not None
        while work.left:
            columns = np.argmin(self.bids, axis=1)
            least = self.bids[np.arange(len(columns)), columns]
            r = 0
            for route in range(1, len(columns)):
                if least[route] < least[r] - _EPS:
                    r = route
            k = int(columns[r])
            work.routes[r].insert(int(self.where[r, k]), work.left.pop(k))
            work.dirty.add(r)
            work.between = True
            self.bids = np.delete(self.bids, k, axis=1)
            self.where = np.delete(self.where, k, axis=1)
            if work.left:
                self.bids[r], self.where[r] = self._bids(r, work.routes[r])
            yield (len(columns) + len(work.routes[r])) * (len(work.left) + 1)
        return True

    def completed(self) -> list[list[int]]:
        """The routes with every node still left where its best bid among the routes bid
        so far would put it now, nodes bound for one place nearest to the node before it
        first (a cheap insertion): a whole plan while SSI runs."""
        routes = [list(route) for route in self.work.routes]
        left = self.work.left
        if not left:
            return routes
        if self.filled == 0:
            self._fill(0)
        assert self.bids is not None and self.where is not None
        best = np.argmin(self.bids, axis=0)
        places = self.where[best, np.arange(len(best))]
        starts = np.cumsum([0] + [len(route) for route in routes])
        flat = np.concatenate([np.asarray(route, dtype=np.intp) for route in routes])
        near = self.apart[flat[starts[best] + places - 1], np.asarray(left, dtype=np.intp)]
        order = np.lexsort((-np.arange(len(left)), -near, -places))
        moves = zip(best[order].tolist(), places[order].tolist(), order.tolist(), strict=True)
        for r, place, j in moves:
            routes[r].insert(place, left[j])
        return routes


def team_cost(
    apart: NDArray[np.float64],
    routes: Sequence[Sequence[int]],
    objective: Objective,
    leads: Leads = (),
) -> tuple[float, float]:
    """Sum of the route lengths (`PATH`), or the longest counted from its lead with the
    sum as tie-break (`TIME`)."""
    lengths = _lengths(apart, routes, leads)
    total = float(lengths.sum())
    return (total, 0.0) if objective is Objective.PATH else (float(lengths.max()), total)


def kick_steps(apart: NDArray[np.float64], work: Work, objective: Objective, leads: Leads) -> Steps:
    """The iterated part of the repair, for `work.kicks` kicks: a random double-bridge or
    a random relocation of a few targets (`_kick`), local search again (`descend_steps`),
    kept when the team cost (`team_cost`, from `leads`) is not worse. A kick counts once
    its local search is over. Deterministic for the generator `work.rng`."""
    if sum(len(r) - 1 for r in work.routes) < 3:
        work.kicks = 0
    if work.kicks <= 0:
        return False
    best_cost = team_cost(apart, work.routes, objective, leads)
    while work.kicks > 0:
        candidate = _kick(work.routes, work.rng)
        yield from descend_steps(apart, candidate, objective, leads)
        work.kicks -= 1
        cost = team_cost(apart, candidate, objective, leads)
        if cost <= (best_cost[0] + _EPS, best_cost[1] + _EPS):
            work.routes, best_cost = candidate, cost
        yield len(apart)
    return True


def _kick(routes: list[list[int]], rng: np.random.Generator) -> list[list[int]]:
    """A double-bridge move in a random route of five targets or more, or (half of the
    time, or without such a route) two or three random targets moved to random places."""
    kicked = [list(r) for r in routes]
    long = [i for i, r in enumerate(kicked) if len(r) > 5]
    if long and rng.random() < 0.5:
        a = long[int(rng.integers(len(long)))]
        kicked[a] = double_bridge(kicked[a], rng)
        return kicked
    for _ in range(int(rng.integers(2, 4))):
        sources = [i for i, r in enumerate(kicked) if len(r) > 1]
        a = sources[int(rng.integers(len(sources)))]
        node = kicked[a].pop(int(rng.integers(1, len(kicked[a]))))
        b = int(rng.integers(len(kicked)))
        kicked[b].insert(int(rng.integers(1, len(kicked[b]) + 1)), node)
    return kicked


def descend_steps(
    apart: NDArray[np.float64], routes: list[list[int]], objective: Objective, leads: Leads
) -> Steps:
    """Apply improving moves until none is left: 2-opt/Or-opt within every route, then
    moves between routes (`between_steps`)."""
    for route in routes:
        yield from local_search_steps(apart, route)
    yield from between_steps(apart, routes, objective, leads, set())
    return True


def between_steps(
    apart: NDArray[np.float64],
    routes: list[list[int]],
    objective: Objective,
    leads: Leads,
    dirty: set[int],
) -> Steps:
    """Relocation and 2-opt* between routes, in place, until neither improves; a route a
    move changed is in `dirty` until its own repair is over."""
    changed = False
    while True:
        moved = yield from _relocate_steps(apart, routes, objective, leads, dirty)
        if not moved:
            moved = yield from _two_opt_star_steps(apart, routes, objective, dirty)
        if not moved:
            return changed
        changed = True


def _repair_both(
    apart: NDArray[np.float64], routes: list[list[int]], pair: tuple[int, int], dirty: set[int]
) -> Steps:
    """2-opt/Or-opt of the two routes of `pair`, dirty until repaired."""
    dirty.update(pair)
    for k in pair:
        yield from local_search_steps(apart, routes[k])
        dirty.discard(k)
    return True


def _length(apart: NDArray[np.float64], route: Sequence[int]) -> float:
    index = np.asarray(route)
    return float(apart[index[:-1], index[1:]].sum())


def _leads(leads: Leads, count: int) -> NDArray[np.float64]:
    """One lead per route (zeros for none given)."""
    return np.asarray(leads, dtype=float) if len(leads) else np.zeros(count)


def _lengths(
    apart: NDArray[np.float64], routes: Sequence[Sequence[int]], leads: Leads
) -> NDArray[np.float64]:
    """Every route's length from its lead on."""
    return np.asarray([_length(apart, r) for r in routes]) + _leads(leads, len(routes))


def _insertions(
    apart: NDArray[np.float64], route: Sequence[int], nodes: Sequence[int]
) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
    """For every node: the least added length of inserting it into `route` after its
    first element, and the position it goes to."""
    r = np.asarray(route)
    n = np.asarray(nodes, dtype=np.intp)
    between = apart[r[:-1]][:, n] + apart[r[1:]][:, n] - apart[r[:-1], r[1:]][:, None]
    options = np.vstack([between, apart[r[-1], n][None, :]])
    where = np.argmin(options, axis=0)
    return options[where, np.arange(len(n))], where + 1


def _flat(
    routes: Sequence[Sequence[int]],
) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.intp], NDArray[np.intp]]:
    """Every position of every route: its node, its successor (-1 for none), its route
    and its index in the route."""
    nodes = np.concatenate([np.asarray(r, dtype=np.intp) for r in routes])
    succ = np.concatenate([np.asarray([*r[1:], -1], dtype=np.intp) for r in routes])
    owner = np.concatenate([np.full(len(r), k, dtype=np.intp) for k, r in enumerate(routes)])
    index = np.concatenate([np.arange(len(r), dtype=np.intp) for r in routes])
    return nodes, succ, owner, index


def _relocate_steps(
    apart: NDArray[np.float64],
    routes: list[list[int]],
    objective: Objective,
    leads: Leads,
    dirty: set[int],
) -> Steps:
    """Move the one target whose move to another route improves the team cost most,
    then repair both routes."""
    nodes, succ, owner, index = _flat(routes)
    lengths = _lengths(apart, routes, leads)
    movable = index > 0
    prev = np.roll(nodes, 1)
    saved = apart[prev, nodes] + _edge(apart, nodes, succ) - _edge(apart, prev, succ)
    # inserting node n after position e (between nodes[e] and succ[e])
    added = (
        apart[nodes][:, nodes] + _edge_grid(apart, nodes, succ) - _edge(apart, nodes, succ)[None, :]
    )
    if objective is Objective.PATH:
        gain = saved[:, None] - added
    else:
        old = np.maximum(lengths[owner][:, None], lengths[owner][None, :])
        new = np.maximum((lengths[owner] - saved)[:, None], lengths[owner][None, :] + added)
        gain = old - new
    gain[~movable, :] = -np.inf
    gain[owner[:, None] == owner[None, :]] = -np.inf
    n, e = np.unravel_index(int(np.argmax(gain)), gain.shape)
    yield 2 * len(nodes) ** 2
    if not gain[n, e] > 1e-7:
        return False
    a, i, b, j = int(owner[n]), int(index[n]), int(owner[e]), int(index[e])
    node = routes[a].pop(i)
    routes[b].insert(j + 1, node)
    yield from _repair_both(apart, routes, (a, b), dirty)
    return True


def _two_opt_star_steps(
    apart: NDArray[np.float64], routes: list[list[int]], objective: Objective, dirty: set[int]
) -> Steps:
    """Swap the tails of the two routes whose swap shortens the total most (`PATH`), then
    repair both routes."""
    if objective is not Objective.PATH or len(routes) < 2:
        return False
    nodes, succ, owner, index = _flat(routes)
    here = _edge(apart, nodes, succ)
    grid = _edge_grid(apart, nodes, succ)
    gain = here[:, None] + here[None, :] - grid - grid.T
    gain[owner[:, None] >= owner[None, :]] = -np.inf
    p, q = np.unravel_index(int(np.argmax(gain)), gain.shape)
    yield len(nodes) ** 2
    if not gain[p, q] > 1e-7:
        return False
    a, i, b, j = int(owner[p]), int(index[p]), int(owner[q]), int(index[q])
    ta, tb = routes[a][i + 1 :], routes[b][j + 1 :]
    routes[a] = routes[a][: i + 1] + tb
    routes[b] = routes[b][: j + 1] + ta
    yield from _repair_both(apart, routes, (a, b), dirty)
    return True


def _edge(apart: NDArray[np.float64], u: NDArray[np.intp], v: NDArray[np.intp]):
    """Length of the edges u[k] -> v[k], 0 where v[k] is -1 (no successor)."""
    return np.where(v >= 0, apart[u, np.maximum(v, 0)], 0.0)


def _edge_grid(apart: NDArray[np.float64], u: NDArray[np.intp], v: NDArray[np.intp]):
    """Length of the edges u[i] -> v[j] as a grid, 0 where v[j] is -1."""
    return np.where(v[None, :] >= 0, apart[u][:, np.maximum(v, 0)], 0.0)
