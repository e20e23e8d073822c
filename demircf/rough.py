"""Rough schedules of robots visiting targets (thesis §5.2.1: Eq. 5.1, Algorithms 3-6).

A `RoughPlanner` is one robot's view of the Multiple Traveling Robot Problem: from the
targets it believes unvisited and the latest positions of the robots it believes
active, it forms its rough schedule T_Rj and costs targets under one of three bid rules:

* ``cc`` and ``fac``, the thesis's rule (Algorithm 3): T_Rj holds the targets the robot
  is closer to than any other active robot (Eq. 5.1), costed with CC (Eq. 5.3) or FAC
  (Eq. 5.4) from the robot's latest position. A bid is the same cost of the announced
  target (FAC over T_Rj and that target).
* ``insertion``, a stronger rule: the robot allocates every unvisited target to the
  robots it knows by sequential single-item insertion (SSI, Lagoudakis et al. 2005),
  repairs the routes by 2-opt/Or-opt and, for the path objective, by moving targets
  between routes; T_Rj is its own route, in route order. A bid is the cost of inserting
  the target into that route (for the auctioneer's own target, what leaving it out
  saves): the increase of the route's length for the path objective, the route's
  completion length with the target for the time objective (§5.2.1.3), counted from
  the length the robot has driven when the runner tells it (`driven`).

Either way the planner is also the robot's `Selector`, Algorithm 4: it announces the top
of T_Rj and stays idle when T_Rj is empty; and its responder (`cancels`), Algorithm 5
or 6: an AUCTION of a target cheaper than the robot's own makes it cancel its own
auction or execution, so that it bids.

Robots other than this one are placed where the robot believes they will be next: at
the target they hold (auction or execute), else at their latest position. The
positions come from a callable (the robots' location beacons; the stand-in's truth in a
headless run). Each robot keeps its team plan from one decision to the next and changes
it only as far as its inputs changed (`replan`); plans made anew are memoized on their
inputs, so robots that believe the same things share one computation.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property, lru_cache
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from demircf.costs import farthest_addition_cost, pairwise_distances, rough_target_set
from demircf.messages import Message
from demircf.mission import Task
from demircf.objectives import BidRule, Objective, near_rough_schedule, respond
from demircf.routing import double_bridge, local_search

__all__ = [
    "BidRule",
    "KeptPlan",
    "Objective",
    "RoughPlanner",
    "insert_sequentially",
    "replan",
    "team_plan",
]
from generated.robot_fsm import RobotState
from generated.task_fsm import TaskState

Point = tuple[float, float]
Leads = Sequence[float]
"""Per route, the way its robot still drives to the route's start (time objective)."""
Positions = Callable[[], Mapping[str, Point]]
"""The latest position of every robot."""
Odometry = Callable[[], Mapping[str, float]]
"""The length every robot has driven so far."""

_OPEN = frozenset({TaskState.AVAILABLE, TaskState.UNCERTAIN})
_HELD = frozenset({TaskState.OTHERS_AUCTIONED, TaskState.OTHERS_INEXEC})
_MINE = frozenset(
    {
        TaskState.SELF_AUCTIONED,
        TaskState.AWARDED,
        TaskState.SELF_INEXEC_WAIT_SYNC,
        TaskState.SELF_INEXEC,
    }
)
_AWARDED = _MINE - {TaskState.SELF_AUCTIONED}
_EPS = 1e-9


class Beliefs(Protocol):
    """What the planner reads of its robot's agent (`demircf.agent.RobotAgent`)."""

    @property
    def me(self) -> str:
        """The robot's id."""
        ...

    @property
    def specs(self) -> Mapping[int, Task]:
        """Every task the robot knows."""
        ...

    @property
    def tasks(self) -> Mapping[int, object]:
        """The robot's task models (with `state` and `owner`)."""
        ...

    @property
    def robots(self) -> Mapping[str, object]:
        """The robot's models of the other robots (with `state`)."""
        ...

    def candidates(self) -> Sequence[int]:
        """Tasks the robot may announce now."""
        ...

    @property
    def announced(self) -> Mapping[int, float]:
        """The cost the robot announced its latest auction of each task with."""
        ...


class RoughPlanner:
    """One robot's rough schedule, costs (its `CostModel`) and selection (its `Selector`).

    Args:
        me: the robot's id.
        rule: the bid rule.
        objective: path (Algorithm 5's objective) or time (Algorithm 6's).
        positions: the latest position of every robot.
        driven: the length every robot has driven so far, for the time objective: a
            route then counts from it, so that the plan evens out whole routes (the
            makespan of robots that never wait); without it, routes count from now.
    """

    def __init__(
        self,
        me: str,
        rule: BidRule,
        objective: Objective,
        positions: Positions,
        driven: Odometry | None = None,
    ):
        self.me = me
        self.rule = BidRule(rule)
        self.objective = Objective(objective)
        self.positions = positions
        self.driven = driven
        self.agent: Beliefs | None = None
        self._kept: KeptPlan | None = None

    def bind(self, agent: Beliefs) -> None:
        """Read `agent`'s beliefs from now on (the agent is built with this planner)."""
        self.agent = agent

    # ---- the Selector: Algorithm 4 ----

    def __call__(self, agent: object) -> int | None:
        """Algorithm 4: the top of the rough schedule among the candidates, else idle."""
        beliefs = self._beliefs()
        allowed = set(beliefs.candidates())
        return next((task for task in self.schedule() if task in allowed), None)

    # ---- the CostModel ----

    def cost(self, task: Task) -> float:
        """The robot's cost (its bid) for `task`; 1 for a task without a location, the
        distance to it for a task it is awarded or executes."""
        location = task.relinfo.location
        if location is None:
            return 1.0
        if self._state(task.id) in _AWARDED:
            return math.dist(self.positions()[self.me], location)
        return self._rule_cost(task.id, location)

    # ---- the response to an auction: Algorithms 5 and 6 ----

    def cancels(self, auction: Message, own: int) -> bool:
        """Algorithm 5 (path) or 6 (time), §5.2.1.3: whether `auction`, another robot's
        AUCTION of a target, makes this robot cancel its auction or execution of `own`.

        c_ji is, for an auction of `own`, the cost the robot announced it with (as c_lk
        is the auctioneer's announced cost, the copy's: with costs fixed at the
        announcements, of auctions open at once the cheapest is cancelled by none, so
        one ends, as §5.2.1.2 has it); in execution, what `own` costs the robot under its
        bid rule from where it is (for the insertion rule, what leaving it out of its
        route saves, or the route's length with it for `TIME`). c_jk is its cost for
        the announced target. For `TIME` the
        target or the auctioneer is related when it is near the robot's rough schedule
        (`near_rough_schedule`). Algorithm 6's first case (t_k cheaper for this robot
        than t_i) cancels only when the auctioneer's cost is below c_ji too: else two
        auctioneers can cancel each other's auctions for ever (c_ji > c_jk for one,
        c_ji > c_lk for the other; found on the MTRP instance r5-t50-1).
        """
        beliefs = self._beliefs()
        offered = beliefs.specs.get(auction.task)
        mine = beliefs.specs.get(own)
        if offered is None or mine is None:
            return False
        location, held = offered.relinfo.location, mine.relinfo.location
        if location is None or held is None:
            return False
        positions = self.positions()
        here = positions[self.me]
        state = self._state(own)
        if state is TaskState.SELF_AUCTIONED and own in beliefs.announced:
            keep = beliefs.announced[own]
        elif self.rule is BidRule.INSERTION and state in _AWARDED:
            keep = self._held_cost(held)
        else:
            keep = self._rule_cost(own, held)
        related = False
        if self.objective is Objective.TIME:
            rough = [self._location(t) for t in self.schedule()]
            near = [location] + ([positions[auction.src]] if auction.src in positions else [])
            related = any(near_rough_schedule(p, here, rough) for p in near)
        response = respond(self.objective, True, keep, self.cost(offered), auction.cost, related)
        return response.cancel and keep > auction.cost

    def _held_cost(self, location: Point) -> float:
        """The insertion rule's cost of the target the robot holds, at `location`: what
        leaving it out of its route saves (`PATH`), the route's length (`TIME`)."""
        kept = self._plan()
        here = self.positions()[self.me]
        route = [self._location(t) for t in kept.plan[self.me]]
        if self.objective is Objective.PATH:
            if not route:
                return math.dist(here, location)
            first = route[0]
            return math.dist(here, location) + math.dist(location, first) - math.dist(here, first)
        points = np.asarray([location, *route])
        lead = kept.leads[kept.robots.index(self.me)]
        return float(lead + np.hypot(*(points[1:] - points[:-1]).T).sum())

    def _rule_cost(self, task: int, location: Point) -> float:
        """The bid rule's cost of `task`, at `location`."""
        here = self.positions()[self.me]
        if self.rule is BidRule.CC:
            return math.dist(here, location)
        if self.rule is BidRule.FAC:
            region = self._region()
            points = [self._location(t) for t in region if t != task] + [location]
            return float(farthest_addition_cost(here, points)[-1])
        return self._insertion(task, location)

    # ---- the rough schedule: Algorithm 3 ----

    def schedule(self) -> list[int]:
        """T_Rj, cheapest first (CC, FAC) or in route order (insertion)."""
        if self.rule is BidRule.INSERTION:
            return list(self._plan().plan[self.me])
        region = self._region()
        if not region:
            return []
        here = self.positions()[self.me]
        points = [self._location(t) for t in region]
        if self.rule is BidRule.CC:
            costs = np.hypot(*(np.asarray(points) - np.asarray(here)).T)
        else:
            costs = farthest_addition_cost(here, points)
        order = np.lexsort((np.asarray(region), costs))
        return [region[i] for i in order]

    def _region(self) -> list[int]:
        """Eq. 5.1 over T_U: the unvisited targets nearer to this robot than to any other
        active robot (at its latest position)."""
        unvisited = self._unvisited()
        if not unvisited:
            return []
        positions = self.positions()
        others = [positions[r] for r in self._active_others() if r in positions]
        points = [self._location(t) for t in unvisited]
        chosen = rough_target_set(positions[self.me], np.asarray(others).reshape(-1, 2), points)
        return [unvisited[i] for i in chosen]

    # ---- the insertion rule ----

    def _insertion(self, task: int, location: Point) -> float:
        """The insertion bid: from the robot's start in its plan (where it is, or the
        target it holds), what the task adds to its route (`PATH`), or the route's
        length with it, counted from the lead to that start (`TIME`)."""
        kept = self._plan()
        route = [t for t in kept.plan[self.me] if t != task]
        points = np.asarray([kept.starts[self.me], *(self._location(t) for t in route)])
        step = np.hypot(*(points[1:] - points[:-1]).T) if len(route) else np.zeros(0)
        to_new = np.hypot(*(points - np.asarray(location)).T)
        added = np.append(to_new[:-1] + to_new[1:] - step, to_new[-1])
        if self.objective is Objective.PATH:
            return float(added.min())
        lead = kept.leads[kept.robots.index(self.me)]
        return float(lead + step.sum() + added.min())

    def _plan(self) -> KeptPlan:
        """The team allocation this robot believes in, kept from one decision to the next
        (`replan`).

        A robot holding a target, this one included once it is awarded it, is placed at
        that target, which leaves the plan's targets; the target this robot auctions
        stays in them. For the time objective a route counts from its robot's lead: the
        way it still drives to that target from its latest position, plus the length it
        has driven (with `driven`).
        """
        beliefs = self._beliefs()
        positions = self.positions()
        starts: dict[str, Point] = {self.me: positions[self.me]}
        for robot in self._active_others():
            if robot in positions:
                starts[robot] = positions[robot]
        targets: dict[int, Point] = {}
        timed = self.objective is Objective.TIME
        driven = self.driven() if timed and self.driven is not None else {}
        leads = {robot: driven.get(robot, 0.0) for robot in starts} if timed else {}
        for task, belief in beliefs.tasks.items():
            location = beliefs.specs[task].relinfo.location
            state = getattr(belief, "state", None)
            if location is None:
                continue
            owner = getattr(belief, "owner", None)
            if state in _HELD and owner in starts and owner != self.me:
                holder = owner
            elif state in _AWARDED:
                holder = self.me
            else:
                if state in _OPEN or state is TaskState.SELF_AUCTIONED:
                    targets[task] = location
                continue
            starts[holder] = location
            if timed:
                leads[holder] += math.dist(positions[holder], location)
        self._kept = replan(self._kept, starts, targets, self.objective, leads)
        return self._kept

    # ---- beliefs ----

    def _beliefs(self) -> Beliefs:
        if self.agent is None:
            raise RuntimeError("RoughPlanner.bind(agent) was not called")
        return self.agent

    def _state(self, task: int) -> object:
        return getattr(self._beliefs().tasks.get(task), "state", None)

    def _location(self, task: int) -> Point:
        location = self._beliefs().specs[task].relinfo.location
        assert location is not None
        return location

    def _unvisited(self) -> list[int]:
        """T_U: targets neither finished nor held by another robot, in id order."""
        beliefs = self._beliefs()
        return sorted(
            task
            for task, belief in beliefs.tasks.items()
            if getattr(belief, "state", None) in _OPEN | _MINE
            and beliefs.specs[task].relinfo.location is not None
        )

    def _active_others(self) -> list[str]:
        """The other robots not believed failed."""
        return sorted(
            robot
            for robot, belief in self._beliefs().robots.items()
            if getattr(belief, "state", None) is not RobotState.FAILED
        )


PLAN_KICKS = 30
"""Least perturbations of the iterated repair of a team plan (`team_plan`)."""
KICK_BUDGET = 3000
"""Perturbations times targets of the iterated repair of a team plan: small plans get
more perturbations (300 at 10 targets), which cost little there."""


@lru_cache(maxsize=4096)
def team_plan(
    robots: tuple[tuple[str, Point], ...],
    targets: tuple[tuple[int, Point], ...],
    objective: Objective,
    leads: tuple[float, ...] = (),
) -> tuple[tuple[int, ...], ...]:
    """Open routes of `robots` (id, start) over `targets` (id, point): SSI, then repair.

    Sequential single-item insertion (Lagoudakis et al. 2005): while a target is left,
    the pair (robot, target) with the best bid is taken, the target inserted into that
    robot's route where it costs least; the bid is the insertion cost for `PATH` and the
    route's resulting length for `TIME` (MiniMax), counted from `leads` (per robot, the
    way it still drives to its start; none by default). The routes are then repaired
    (`repair_routes`, with `KICK_BUDGET` over the targets perturbations, at least
    `PLAN_KICKS`). Returns one route of target ids per robot.
    """
    points = np.asarray([p for _, p in robots] + [p for _, p in targets], dtype=float)
    apart = pairwise_distances(points.reshape(-1, 2))
    n_robots = len(robots)
    routes = insert_sequentially(apart, n_robots, objective, leads)
    kicks = max(PLAN_KICKS, KICK_BUDGET // max(1, len(targets)))
    routes = repair_routes(apart, routes, objective, kicks, leads=leads)
    return tuple(tuple(targets[i - n_robots][0] for i in route[1:]) for route in routes)


def insert_sequentially(
    apart: NDArray[np.float64], n_robots: int, objective: Objective, leads: Leads = ()
) -> list[list[int]]:
    """SSI over a distance matrix whose first `n_robots` nodes are the robots' starts and
    the rest targets: one route of node indices per robot, each starting at its robot."""
    routes = [[r] for r in range(n_robots)]
    insert_into(apart, routes, list(range(n_robots, len(apart))), objective, leads)
    return routes


def insert_into(
    apart: NDArray[np.float64],
    routes: list[list[int]],
    left: list[int],
    objective: Objective,
    leads: Leads = (),
) -> None:
    """SSI of the nodes `left` into `routes` (in place): while a node is left, the pair
    (route, node) with the best bid is taken (the lowest route first on a tie within
    1e-9), the node inserted where it costs least. Only the route that took a node has
    its bids computed again."""
    left = list(left)
    if not left:
        return
    lead = _leads(leads, len(routes))
    rows = [_bids(apart, route, left, objective, lead[r]) for r, route in enumerate(routes)]
    while left:
        best: tuple[float, int, int] | None = None
        for r, (bid, _) in enumerate(rows):
            k = int(np.argmin(bid))
            if best is None or bid[k] < best[0] - _EPS:
                best = (float(bid[k]), r, k)
        assert best is not None
        _, r, k = best
        routes[r].insert(int(rows[r][1][k]), left.pop(k))
        rows = [(np.delete(bid, k), np.delete(where, k)) for bid, where in rows]
        if left:
            rows[r] = _bids(apart, routes[r], left, objective, lead[r])


def _bids(
    apart: NDArray[np.float64],
    route: Sequence[int],
    left: Sequence[int],
    objective: Objective,
    lead: float,
) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
    """A route's SSI bid for every node of `left` (its least added length for `PATH`,
    its length from `lead` on with the node for `TIME`) and where each node would go."""
    added, where = _insertions(apart, route, left)
    if objective is Objective.PATH:
        return added, where
    return added + lead + _length(apart, route), where


@dataclass(frozen=True)
class KeptPlan:
    """A team plan kept from one decision to the next (`replan`).

    Attributes:
        starts: each robot's start, as the plan was made.
        targets: each target's point, as the plan was made.
        robots: the robots in route order; node k < len(robots) is robot k's start.
        nodes: the task id of every target node (index len(robots) on).
        points: every node's point.
        apart: the distance matrix of the nodes.
        routes: one route of node indices per robot, starting at its robot's node.
        leads: per robot, the way it still drives to its start (time objective).
    """

    starts: Mapping[str, Point]
    targets: Mapping[int, Point]
    robots: tuple[str, ...]
    nodes: tuple[int, ...]
    points: NDArray[np.float64]
    apart: NDArray[np.float64]
    routes: tuple[tuple[int, ...], ...]
    leads: tuple[float, ...]

    @cached_property
    def plan(self) -> Mapping[str, tuple[int, ...]]:
        """Each robot's route as task ids."""
        n = len(self.robots)
        return {
            robot: tuple(self.nodes[i - n] for i in route[1:])
            for robot, route in zip(self.robots, self.routes, strict=True)
        }


def replan(
    kept: KeptPlan | None,
    starts: Mapping[str, Point],
    targets: Mapping[int, Point],
    objective: Objective,
    leads: Mapping[str, float] | None = None,
) -> KeptPlan:
    """The team plan for `starts` and `targets`, made from `kept` where it can be;
    `leads` (the time objective's): the way a robot still drives to its start.

    Made anew (`team_plan`: SSI and the iterated repair) without a kept plan or when the
    robots are not the kept ones. Otherwise the kept plan is kept when nothing changed,
    else changed as little as it can be: targets gone leave their routes, new (or
    moved) targets are inserted by SSI, starts move; 2-opt/Or-opt then repair the routes
    that changed other than by losing their first targets to a robot now standing on
    the last of them (what remains of a locally optimal route is locally optimal), and
    relocation/2-opt* run between routes when a route was repaired or a target added
    (always for `TIME`: a shorter route changes the longest). No kicks: those belong to
    a plan made anew.
    """
    robots = tuple(sorted(starts))
    leads = leads or {}
    if kept is None or robots != kept.robots:
        return _fresh(robots, starts, targets, objective, leads)
    if (
        starts == kept.starts
        and targets == kept.targets
        and kept.leads == tuple(leads.get(r, 0.0) for r in robots)
    ):
        return kept
    n = len(robots)
    added = sorted(t for t, p in targets.items() if kept.targets.get(t) != p)
    if added:
        nodes = tuple(sorted(targets))
        points = np.asarray([starts[r] for r in robots] + [targets[t] for t in nodes], float)
        apart = pairwise_distances(points)
    else:
        nodes, points, apart = kept.nodes, kept.points.copy(), kept.apart.copy()
        for k, robot in enumerate(robots):
            if starts[robot] != kept.starts[robot]:
                points[k] = starts[robot]
                apart[k, :] = apart[:, k] = np.hypot(*(points - points[k]).T)
    index = {task: n + i for i, task in enumerate(nodes)}
    routes: list[list[int]] = []
    dirty: set[int] = set()
    for k, (robot, old) in enumerate(zip(robots, kept.routes, strict=True)):
        tasks = [kept.nodes[i - n] for i in old[1:]]
        kept_tasks = [t for t in tasks if t in targets and t not in added]
        routes.append([k, *(index[t] for t in kept_tasks)])
        lost = len(tasks) - len(kept_tasks)
        if starts[robot] == kept.starts[robot]:
            clean = lost == 0
        else:
            clean = (
                lost > 0
                and kept_tasks == tasks[lost:]
                and starts[robot] == kept.targets.get(tasks[lost - 1])
            )
        if not clean:
            dirty.add(k)
    if added:
        before = [len(route) for route in routes]
        insert_into(apart, routes, [index[t] for t in added], objective)
        dirty |= {k for k, route in enumerate(routes) if len(route) != before[k]}
    for k in sorted(dirty):
        routes[k] = local_search(apart, routes[k])
    lead = tuple(leads.get(r, 0.0) for r in robots)
    if dirty or objective is Objective.TIME:
        _between_routes(apart, routes, objective, lead)
    return KeptPlan(
        dict(starts), dict(targets), robots, nodes, points, apart, tuple(map(tuple, routes)), lead
    )


def _fresh(
    robots: tuple[str, ...],
    starts: Mapping[str, Point],
    targets: Mapping[int, Point],
    objective: Objective,
    leads: Mapping[str, float],
) -> KeptPlan:
    """A plan made anew by `team_plan` (memoized: robots that believe alike share it)."""
    nodes = tuple(sorted(targets))
    lead = tuple(leads.get(r, 0.0) for r in robots)
    plan = team_plan(
        tuple((r, starts[r]) for r in robots),
        tuple((t, targets[t]) for t in nodes),
        objective,
        lead if any(lead) else (),
    )
    points = np.asarray([starts[r] for r in robots] + [targets[t] for t in nodes], float)
    index = {task: len(robots) + i for i, task in enumerate(nodes)}
    routes = tuple((k, *(index[t] for t in route)) for k, route in enumerate(plan))
    return KeptPlan(
        dict(starts),
        dict(targets),
        robots,
        nodes,
        points,
        pairwise_distances(points),
        routes,
        lead,
    )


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


def repair_routes(
    apart: NDArray[np.float64],
    routes: list[list[int]],
    objective: Objective,
    kicks: int,
    seed: int = 0,
    leads: Leads = (),
) -> list[list[int]]:
    """Repair open routes (each starts at its robot's node, which stays first).

    Local search to a local optimum of: 2-opt and Or-opt within each route, relocation
    of one target to another route, and 2-opt* (two routes swap their tails). Then
    `kicks` times: a random double-bridge or a random relocation of a few targets, local
    search again, kept when the team cost (`team_cost`, from `leads`) is not worse.
    Deterministic for a seed.
    """
    best = _descend(apart, [list(r) for r in routes], objective, leads)
    best_cost = team_cost(apart, best, objective, leads)
    rng = np.random.default_rng(seed)
    movable = sum(len(r) - 1 for r in best)
    if movable < 3:
        return best
    for _ in range(kicks):
        candidate = _descend(apart, _kick(best, rng), objective, leads)
        cost = team_cost(apart, candidate, objective, leads)
        if cost <= (best_cost[0] + _EPS, best_cost[1] + _EPS):
            best, best_cost = candidate, cost
    return best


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


def _descend(
    apart: NDArray[np.float64], routes: list[list[int]], objective: Objective, leads: Leads
) -> list[list[int]]:
    """Apply improving moves until none is left (see `repair_routes`)."""
    routes = [local_search(apart, r) for r in routes]
    _between_routes(apart, routes, objective, leads)
    return routes


def _between_routes(
    apart: NDArray[np.float64], routes: list[list[int]], objective: Objective, leads: Leads
) -> None:
    """Relocation and 2-opt* between routes, in place, until neither improves."""
    while _relocate(apart, routes, objective, leads) or _two_opt_star(apart, routes, objective):
        pass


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
    n = np.asarray(nodes)
    between = apart[r[:-1]][:, n] + apart[r[1:]][:, n] - apart[r[:-1], r[1:]][:, None]
    options = np.vstack([between, apart[r[-1], n][None, :]])
    where = np.argmin(options, axis=0)
    return options[where, np.arange(len(n))], where + 1


def _removals(apart: NDArray[np.float64], route: Sequence[int]) -> NDArray[np.float64]:
    """What leaving out each target of `route` (all but the first node) saves."""
    r = np.asarray(route)
    prev, node = r[:-1], r[1:]
    saved = apart[prev, node].copy()
    saved[:-1] += apart[node[:-1], r[2:]] - apart[prev[:-1], r[2:]]
    return saved


def _flat(
    apart: NDArray[np.float64], routes: Sequence[Sequence[int]]
) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.intp], NDArray[np.intp]]:
    """Every position of every route: its node, its successor (-1 for none), its route
    and its index in the route."""
    nodes = np.concatenate([np.asarray(r, dtype=np.intp) for r in routes])
    succ = np.concatenate([np.asarray([*r[1:], -1], dtype=np.intp) for r in routes])
    owner = np.concatenate([np.full(len(r), k, dtype=np.intp) for k, r in enumerate(routes)])
    index = np.concatenate([np.arange(len(r), dtype=np.intp) for r in routes])
    return nodes, succ, owner, index


def _relocate(
    apart: NDArray[np.float64], routes: list[list[int]], objective: Objective, leads: Leads
) -> bool:
    """Move the one target whose move to another route improves the team cost most."""
    nodes, succ, owner, index = _flat(apart, routes)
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
    if not gain[n, e] > 1e-7:
        return False
    a, i, b, j = int(owner[n]), int(index[n]), int(owner[e]), int(index[e])
    node = routes[a].pop(i)
    routes[b].insert(j + 1, node)
    routes[a] = local_search(apart, routes[a])
    routes[b] = local_search(apart, routes[b])
    return True


def _two_opt_star(
    apart: NDArray[np.float64], routes: list[list[int]], objective: Objective
) -> bool:
    """Swap the tails of the two routes whose swap shortens the total most (`PATH`)."""
    if objective is not Objective.PATH or len(routes) < 2:
        return False
    nodes, succ, owner, index = _flat(apart, routes)
    here = _edge(apart, nodes, succ)
    gain = (
        here[:, None]
        + here[None, :]
        - _edge_grid(apart, nodes, succ)
        - _edge_grid(apart, nodes, succ).T
    )
    gain[owner[:, None] >= owner[None, :]] = -np.inf
    p, q = np.unravel_index(int(np.argmax(gain)), gain.shape)
    if not gain[p, q] > 1e-7:
        return False
    a, i, b, j = int(owner[p]), int(index[p]), int(owner[q]), int(index[q])
    ta, tb = routes[a][i + 1 :], routes[b][j + 1 :]
    routes[a] = local_search(apart, routes[a][: i + 1] + tb)
    routes[b] = local_search(apart, routes[b][: j + 1] + ta)
    return True


def _edge(apart: NDArray[np.float64], u: NDArray[np.intp], v: NDArray[np.intp]):
    """Length of the edges u[k] -> v[k], 0 where v[k] is -1 (no successor)."""
    return np.where(v >= 0, apart[u, np.maximum(v, 0)], 0.0)


def _edge_grid(apart: NDArray[np.float64], u: NDArray[np.intp], v: NDArray[np.intp]):
    """Length of the edges u[i] -> v[j] as a grid, 0 where v[j] is -1."""
    return np.where(v[None, :] >= 0, apart[u][:, np.maximum(v, 0)], 0.0)
