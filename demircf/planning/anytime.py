"""A robot's team plan kept between decisions and improved in bounded slices (§5.2.1).

The insertion bid rule of `demircf.runtime.rough` costs a target against the robot's team plan
(`demircf.planning.teamplan`). Made in one go, that plan takes hundreds of milliseconds at 100
targets; a DPTSS decision must not. An `AnytimePlan` is the plan as an anytime
algorithm: every decision first folds the robot's new beliefs into the best plan known
(targets gone leave their routes, new ones join the targets still to insert, a route
whose robot moved other than onto its own first targets needs repair), then does at
most `DECISION_OPS` elementary operations of the work the plan still owes (SSI, then
2-opt/Or-opt, moves between routes and the kicks of the iterated repair, in that order),
and answers with the best plan known: while SSI runs, the targets not inserted yet sit
where their best bid would put them. The budget counts operations, not time, so that a
seed gives one trace. With no new beliefs a plan made anew converges to the one-shot
plan (`team_plan`) step for step; a changed plan is made anew in the background while
the team is stalled (`AnytimePlan.advance`).
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from demircf.mission.model import Objective, Point
from demircf.planning.routing import STEP_OPS, Steps
from demircf.planning.teamplan import distance_matrix, distances_from, fresh_work, work_steps

DECISION_OPS = 15_000
"""Elementary operations (candidate moves evaluated) of plan work per decision; each
step counts `STEP_OPS` on top of its moves, so that many small steps are bounded too."""
TICK_OPS = 3_000_000
"""Operations of plan work a robot does between decisions, per tick of its runner."""


class AnytimePlan:
    """A team plan for `starts` (robot -> start) and `targets` (task -> point), made in
    bounded slices; `leads` (the time objective's): the way a robot still drives to its
    start; `me`: the robot that keeps the plan (`advance`), None for none.

    Attributes:
        starts: each robot's start, as last told.
        targets: each target's point, as last told.
        robots: the robots in route order; node k < len(robots) is robot k's start.
        nodes: the task id of every target node (index len(robots) on).
        leads: per robot, the way it still drives to its start.
        points: every node's point (a target gone keeps its node until targets come).
        apart: the distance matrix of the nodes.
        work: the best routes known and what they still owe.
        ops: operations done so far.
        canonical: whether the plan is the one made anew for what it was last told
            (no change folded in since).
    """

    def __init__(
        self,
        starts: Mapping[str, Point],
        targets: Mapping[int, Point],
        objective: Objective,
        leads: Mapping[str, float] | None = None,
        me: str | None = None,
    ) -> None:
        self.objective = objective
        self.me = me
        self.stalled = True
        self.robots = tuple(sorted(starts))
        self.starts = dict(starts)
        self.targets = dict(targets)
        self.leads = tuple((leads or {}).get(r, 0.0) for r in self.robots)
        self.nodes = tuple(sorted(targets))
        self.points, self.apart = self._matrix()
        self.work = fresh_work(len(self.robots), len(self.apart))
        self.ops = 0
        self.canonical = True
        self._steps: Steps | None = None
        self._anew: AnytimePlan | None = None

    def _matrix(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Every node's point and the distance matrix of the nodes."""
        points = [self.starts[r] for r in self.robots] + [self.targets[t] for t in self.nodes]
        array = np.asarray(points, dtype=float).reshape(-1, 2)
        return array, distance_matrix(array)

    @property
    def done(self) -> bool:
        """Whether the plan owes no more work: its own is over, and no plan made anew is
        due (`advance`)."""
        return not self.work.pending and not self._settles()

    @property
    def ready(self) -> bool:
        """Whether the plan's own work is over: built, repaired, kicked (a plan made anew
        may still be under way in the background, `advance`)."""
        return not self.work.pending

    @cached_property
    def routes(self) -> tuple[tuple[int, ...], ...]:
        """The best plan known: one route of node indices per robot, every target in
        one (SSI under way: the targets left where their best bid would put them)."""
        insertion = self.work.insertion
        routes = insertion.completed() if insertion is not None else self.work.routes
        return tuple(map(tuple, routes))

    @cached_property
    def plan(self) -> Mapping[str, tuple[int, ...]]:
        """Each robot's route as task ids (`routes`)."""
        n = len(self.robots)
        return {
            robot: tuple(self.nodes[i - n] for i in route[1:])
            for robot, route in zip(self.robots, self.routes, strict=True)
        }

    def _changed(self) -> None:
        self.__dict__.pop("routes", None)
        self.__dict__.pop("plan", None)

    def advance(self, budget: int = DECISION_OPS, stalled: bool = True) -> None:
        """Do at most `budget` operations of the work owed (the step that crosses the
        budget ends first; each step counts `STEP_OPS` more than its candidate moves).

        Once the plan's own work is over, a plan that was changed since it was made
        anew is made anew in the background while the team is `stalled` (the robot
        believes no target held by any robot) and `me`'s route in it is empty (`me`
        None: always), and replaces it when done: robots with nothing to do that
        believe the same things then hold the same plan (`team_plan` of those beliefs),
        whatever their histories; else two idle robots can each leave targets to the
        other for ever. While any robot works, plans stay as their changes left them.
        """
        self.stalled = stalled
        if self.work.pending:
            self._changed()
            self.ops += self._run(budget)
        elif self._settles():
            if self._anew is None:
                leads = dict(zip(self.robots, self.leads, strict=True))
                self._anew = AnytimePlan(self.starts, self.targets, self.objective, leads)
            anew = self._anew
            before = anew.ops
            anew.advance(budget)
            self.ops += anew.ops - before
            if anew.done:
                self.nodes, self.points, self.apart = anew.nodes, anew.points, anew.apart
                self.work, self.canonical, self._anew = anew.work, True, None
                self._changed()

    def _settles(self) -> bool:
        """Whether a plan made anew is due (see `advance`)."""
        due = not self.canonical and self.stalled
        return due and (self.me is None or not self.plan[self.me])

    def _run(self, budget: int) -> int:
        """At most `budget` operations of the plan's own work; the operations done."""
        if self._steps is None:
            self._steps = work_steps(self.apart, self.work, self.objective, self.leads)
        spent = 0
        while spent < budget:
            try:
                spent += STEP_OPS + next(self._steps)
            except StopIteration:
                self._steps = None
                break
        return spent

    def update(
        self,
        starts: Mapping[str, Point],
        targets: Mapping[int, Point],
        leads: Mapping[str, float] | None = None,
    ) -> None:
        """Fold new beliefs into the plan, with the same robots (`replan` makes a plan
        anew for others): targets gone leave their routes, new or moved ones join the
        targets left to insert (in id order), starts move; a route that changed other
        than by losing its first targets to a robot now standing on the last of them
        (what remains of a repaired route is repaired) needs repair, and so do the
        moves between routes (always for `TIME`: a shorter route changes the longest).
        Work under way stops there, to resume from the changed plan."""
        lead = tuple((leads or {}).get(r, 0.0) for r in self.robots)
        if starts == self.starts and targets == self.targets and lead == self.leads:
            return
        work, n = self.work, len(self.robots)
        added = sorted(t for t, p in targets.items() if self.targets.get(t) != p)
        old_nodes, old_starts, old_targets = self.nodes, self.starts, self.targets
        self.starts, self.targets, self.leads = dict(starts), dict(targets), lead
        if added:
            self.nodes = tuple(sorted(targets))
            self.points, self.apart = self._matrix()
        else:
            self.points, self.apart = self.points.copy(), self.apart.copy()
            for k, robot in enumerate(self.robots):
                if starts[robot] != old_starts[robot]:
                    self.points[k] = starts[robot]
                    self.apart[k, :] = self.apart[:, k] = distances_from(
                        self.points, self.points[k]
                    )
        index = {task: n + i for i, task in enumerate(self.nodes)}

        def keep(tasks: list[int]) -> list[int]:
            return [t for t in tasks if t in targets and t not in added]

        changed = False
        for k, robot in enumerate(self.robots):
            tasks = [old_nodes[i - n] for i in work.routes[k][1:]]
            kept = keep(tasks)
            work.routes[k] = [k, *(index[t] for t in kept)]
            lost = len(tasks) - len(kept)
            if starts[robot] == old_starts[robot]:
                clean = lost == 0
            else:
                clean = (
                    lost > 0
                    and kept == tasks[lost:]
                    and starts[robot] == old_targets.get(tasks[lost - 1])
                )
            if not clean:
                work.dirty.add(k)
                changed = True
        left = keep([old_nodes[i - n] for i in work.left]) + added
        work.left = [index[t] for t in left]
        work.between = work.between or changed or self.objective is Objective.TIME
        work.insertion = None
        self._steps = None
        self.canonical, self._anew = False, None
        self._changed()


def replan(
    kept: AnytimePlan | None,
    starts: Mapping[str, Point],
    targets: Mapping[int, Point],
    objective: Objective,
    leads: Mapping[str, float] | None = None,
    budget: int = DECISION_OPS,
    me: str | None = None,
    stalled: bool = True,
) -> AnytimePlan:
    """One decision of robot `me`: `kept` with the new beliefs folded in, made anew when
    there is none or the robots are not the kept ones; then `budget` operations of the
    work it owes (`AnytimePlan.advance`, with `stalled`)."""
    if kept is None or tuple(sorted(starts)) != kept.robots or objective is not kept.objective:
        kept = AnytimePlan(starts, targets, objective, leads, me)
    else:
        kept.update(starts, targets, leads)
        kept.me = me
    kept.advance(budget, stalled)
    return kept


__all__ = ["DECISION_OPS", "TICK_OPS", "AnytimePlan", "replan"]
