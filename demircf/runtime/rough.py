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
of T_Rj and stays idle when T_Rj is empty (but for orphaned targets, below); and its
responder (`cancels`), Algorithm 5
or 6: an AUCTION of a target cheaper than the robot's own makes it cancel its own
auction or execution, so that it bids.

Robots other than this one are placed where the robot believes they will be next: at
the target they hold (auction or execute), else at their latest position. The
positions come from a callable (the robots' location beacons; the stand-in's truth in a
headless run). Each robot keeps its team plan from one decision to the next
(`demircf.planning.anytime`): a decision folds in what changed and does a bounded slice of the
work the plan owes (construction, repair), so that no decision makes a plan in one go.

Orphaned targets (issue 29). Eq. 5.1's sets cover every unvisited target only when the
robots share one view of the team: of the positions, of who is active, of which targets
are open. Views differ in a real team (beacons lag, copies are lost, a robot is believed
failed by some): robot A may place B nearer to t while B places A nearer, and neither puts
t in its set; the insertion rule's team plans can likewise give t to B in A's plan and to
A in B's. Then, by Algorithm 3, no robot ever selects t. So a robot also takes the open
targets it knows once the team has been quiet for `orphan_after` seconds in its view: no
task held by anyone (auctioned or executed, by it or by a robot it believes active) and
the same set of unvisited targets all that time (`RoughPlanner.orphans`). Those targets
follow its rule's own T_Rj in its schedule, nearest first, and the auction of one goes to
its cheapest bidder as any other. While the views agree the rule is the thesis's: every
open target lies in one free robot's set, which announces within its back-off (Timing's
`retry` and `auction_deadline`, seconds), so the team is never quiet that long while a
target is open and the extension never acts.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import Protocol

import numpy as np

from demircf.mission.model import BidRule, Objective, Point, Task
from demircf.planning.anytime import DECISION_OPS, TICK_OPS, AnytimePlan, replan
from demircf.planning.costs import farthest_addition_cost, rough_target_set
from demircf.planning.objectives import near_rough_schedule, respond
from demircf.runtime.messages import Message
from generated.robot_fsm import RobotState
from generated.task_fsm import (
    EXCLUSIVE_TASK_STATES,
    EXECUTION_TASK_STATES,
    HELD_BY_OTHERS_TASK_STATES,
    OPEN_TASK_STATES,
    TaskState,
)

Positions = Callable[[], Mapping[str, Point]]
"""The latest position of every robot."""
Odometry = Callable[[], Mapping[str, float]]
"""The length every robot has driven so far."""

ORPHAN_AFTER = 60.0
"""Seconds of a quiet team (no task held by anyone, the same unvisited targets) after which
a robot takes the open targets no rough set of its team took (issue 29). Well above the
longest pause of a team whose views agree: a failed auction's back-off (Timing's `retry`,
8 s) plus an auction's deadline (3 s)."""


class PlannerView(Protocol):
    """What the planner reads of its robot's agent (`demircf.runtime.agent.RobotAgent`)."""

    @property
    def me(self) -> str:
        """The robot's id."""
        ...

    @property
    def now(self) -> float:
        """The robot's clock, in seconds."""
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
        orphan_after: seconds of a quiet team after which the robot also takes the open
            targets no rough set took (`orphans`); math.inf for the thesis's rule alone.
    """

    def __init__(
        self,
        me: str,
        rule: BidRule,
        objective: Objective,
        positions: Positions,
        driven: Odometry | None = None,
        orphan_after: float = ORPHAN_AFTER,
    ):
        if not orphan_after > 0:
            raise ValueError(f"orphan_after must be > 0 seconds, got {orphan_after}")
        self.me = me
        self.rule = BidRule(rule)
        self.objective = Objective(objective)
        self.positions = positions
        self.driven = driven
        self.orphan_after = orphan_after
        self.agent: PlannerView | None = None
        self._kept: AnytimePlan | None = None
        self._quiet: tuple[float, tuple[int, ...]] | None = None

    def bind(self, agent: PlannerView) -> None:
        """Read `agent`'s beliefs from now on (the agent is built with this planner)."""
        self.agent = agent

    # ---- the Selector: Algorithm 4 ----

    def __call__(self, agent: object) -> int | None:
        """Algorithm 4: the top of the rough schedule among the candidates, else idle.

        Under the insertion rule the robot also stays idle while its plan still owes the
        work of its last change (`AnytimePlan.ready`): it commits to a target only from a
        plan as good as one made in one go, and answers bids meanwhile from the best
        plan known. Once the team has been quiet for `orphan_after`, the open targets
        follow T_Rj (`orphans`)."""
        beliefs = self._beliefs()
        self._watch()
        allowed = set(beliefs.candidates())
        if self.rule is BidRule.INSERTION and not self._plan().ready:
            return None
        if not allowed and self.rule is not BidRule.INSERTION:
            return None  # CC and FAC schedules have no side effect: none to compute
        return next((task for task in self.schedule() + self.orphans() if task in allowed), None)

    def think(self, budget: int = TICK_OPS) -> None:
        """Between decisions (a runner's tick): `budget` operations of the work the
        insertion rule's plan owes; nothing under the other rules."""
        if self.rule is BidRule.INSERTION:
            self._plan(budget)

    # ---- the CostModel ----

    def cost(self, task: Task) -> float:
        """The robot's cost (its bid) for `task`; 1 for a task without a location, the
        distance to it for a task it is awarded or executes."""
        location = task.relinfo.location
        if location is None:
            return 1.0
        if self._state(task.id) in EXECUTION_TASK_STATES:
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
        elif self.rule is BidRule.INSERTION and state in EXECUTION_TASK_STATES:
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

    # ---- orphaned targets (issue 29) ----

    def _watch(self) -> None:
        """Note, at the robot's clock, whether the team is quiet in its view: no task held
        by anyone (auctioned or executed, by this robot or another), and since when the
        unvisited targets T_U are the ones they are now."""
        beliefs = self._beliefs()
        busy = any(
            getattr(b, "state", None) in HELD_BY_OTHERS_TASK_STATES | EXCLUSIVE_TASK_STATES
            for b in beliefs.tasks.values()
        )
        if busy:
            self._quiet = None
            return
        unvisited = tuple(self._unvisited())
        if self._quiet is None or self._quiet[1] != unvisited:
            self._quiet = (beliefs.now, unvisited)

    def orphans(self) -> list[int]:
        """The open targets this robot takes beyond T_Rj: once the team has been quiet for
        `orphan_after` seconds (`_watch`, at each decision), every unvisited target,
        nearest first (ties by id); else none.

        Eq. 5.1 (§5.2.1) covers T_U only under one shared view of the team; a quiet team
        with a target open is one whose views left that target in no set (or no plan),
        since a robot holding an open target in its set announces it within its back-off.
        Every robot that sees the team quiet takes the target, so it lies in some live
        robot's schedule whatever the views; its auction goes to the cheapest bidder.
        """
        quiet = self._quiet
        if quiet is None or self._beliefs().now - quiet[0] < self.orphan_after:
            return []
        region = list(quiet[1])
        if not region:
            return []
        here = np.asarray(self.positions()[self.me])
        points = np.asarray([self._location(t) for t in region])
        order = np.lexsort((np.asarray(region), np.hypot(*(points - here).T)))
        return [region[i] for i in order]

    def _region(self) -> list[int]:
        """Eq. 5.1 over T_U: the unvisited targets nearer to this robot than to any other
        active robot (at its latest position); a target as near to several robots goes to
        the first of them by id (`rough_target_set`'s `precedes`), so that the sets of
        robots sharing one view of the positions cover every unvisited target (issue 29:
        with Eq. 5.1's strict inequality alone, two robots on one spot left the targets
        nearest them in no set, and those targets were never selected)."""
        unvisited = self._unvisited()
        if not unvisited:
            return []
        positions = self.positions()
        active = [r for r in self._active_others() if r in positions]
        others = np.asarray([positions[r] for r in active]).reshape(-1, 2)
        points = [self._location(t) for t in unvisited]
        precedes = [self.me < r for r in active]
        chosen = rough_target_set(positions[self.me], others, points, precedes)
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

    def _plan(self, budget: int = DECISION_OPS) -> AnytimePlan:
        """The team allocation this robot believes in, kept from one decision to the next
        and improved by a bounded slice at each (`demircf.planning.anytime.replan`).

        A robot holding a target, this one included once it is awarded it, is placed at
        that target, which leaves the plan's targets; the target this robot auctions
        stays in them. For the time objective a route counts from its robot's lead: the
        way it still drives to that target from its latest position, plus the length it
        has driven (with `driven`). The team is stalled when no robot holds or auctions
        a target (`AnytimePlan.advance`).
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
            if state in HELD_BY_OTHERS_TASK_STATES and owner in starts and owner != self.me:
                holder = owner
            elif state in EXECUTION_TASK_STATES:
                holder = self.me
            else:
                if state in OPEN_TASK_STATES or state is TaskState.SELF_AUCTIONED:
                    targets[task] = location
                continue
            starts[holder] = location
            if timed:
                leads[holder] += math.dist(positions[holder], location)
        held = any(
            getattr(b, "state", None) in HELD_BY_OTHERS_TASK_STATES | EXCLUSIVE_TASK_STATES
            for b in beliefs.tasks.values()
        )
        self._kept = replan(
            self._kept, starts, targets, self.objective, leads, budget, self.me, not held
        )
        return self._kept

    # ---- beliefs ----

    def _beliefs(self) -> PlannerView:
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
            if getattr(belief, "state", None) in OPEN_TASK_STATES | EXCLUSIVE_TASK_STATES
            and beliefs.specs[task].relinfo.location is not None
        )

    def _active_others(self) -> list[str]:
        """The other robots not believed failed."""
        return sorted(
            robot
            for robot, belief in self._beliefs().robots.items()
            if getattr(belief, "state", None) is not RobotState.FAILED
        )
