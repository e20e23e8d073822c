"""A kinematic stand-in for task execution, until the Box2D simulator replaces it.

A task completes after `work(robot, task)` ticks of the robot that finishes it, counted
only while the task is worked: a single-robot task by any robot executing it, a
multi-robot task by its leader while `reqno` live robots execute it at once (spec
`JointlyWorked`). Progress belongs to the robot, not to the task: a task handed over
starts again from nothing for the robot that takes it, and a robot that comes back to a
task it left goes on from where it stopped. The ticks a robot needs are fixed when it
starts (its `work` from where it stands then).

With `positions` (each robot's start), the stand-in also moves the robots: a robot
working a task with a location drives a straight leg from where it started the task to
that location, reached when its ticks are up, and the length it drives is added to its
path. A robot that leaves a leg for another task stops where it is.

The stand-in is the truth the invariants compare beliefs with: what is really done
(spec `done`) and who executed it when it was (spec `achievers`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Set
from dataclasses import dataclass

from demircf.mission.model import Point, Task
from demircf.runtime.agent import Perception, RobotAgent
from generated.task_fsm import TaskState

Work = Callable[[str, Task], int]
"""Ticks a robot needs to achieve a task."""


@dataclass
class Leg:
    """One robot's progress on one task: where it started, ticks needed and done."""

    origin: Point | None
    needed: int
    ticks: int = 0


class StandIn:
    """Execution progress of every robot on every task, and what is really achieved."""

    def __init__(
        self,
        specs: Mapping[int, Task],
        work: Work,
        untraversable: Set[int],
        positions: Mapping[str, Point] | None = None,
    ) -> None:
        self.specs = dict(specs)
        self.work = work
        self.untraversable = frozenset(untraversable)
        self.legs: dict[tuple[str, int], Leg] = {}
        self.done: set[int] = set()
        self.achievers: dict[int, frozenset[str]] = {}
        self.positions: dict[str, Point] = dict(positions or {})
        self.paths: dict[str, float] = dict.fromkeys(self.positions, 0.0)
        self.visits: dict[int, str] = {}

    def position(self, robot: str) -> Point:
        """Where `robot` is now: on its unfinished leg, or where its last one ended."""
        for (owner, task), leg in self.legs.items():
            if owner == robot and leg.origin is not None:
                return self._along(leg, self.specs[task])
        return self.positions[robot]

    def driven(self, robot: str) -> float:
        """The length `robot` has driven so far, its unfinished leg included."""
        total = self.paths.get(robot, 0.0)
        for (owner, task), leg in self.legs.items():
            if owner == robot and leg.origin is not None:
                total += math.dist(leg.origin, self._along(leg, self.specs[task]))
        return total

    def executors(self, task: int, agents: Mapping[str, RobotAgent], alive: Set[str]) -> set[str]:
        """Live robots executing `task` (state self_inexec)."""
        return {
            robot
            for robot in alive
            if task in agents[robot].tasks and agents[robot].state(task) is TaskState.SELF_INEXEC
        }

    def perceive(self, robot: str, agents: Mapping[str, RobotAgent], alive: Set[str]) -> Perception:
        """Advance the work `robot` does this tick and say what it sees."""
        agent = agents[robot]
        achieved: set[int] = set()
        unachievable: set[int] = set()
        for task, belief in agent.tasks.items():
            if belief.state is not TaskState.SELF_INEXEC or task not in self.specs:
                continue
            spec = self.specs[task]
            leads = spec.reqno == 1 or belief.owner == robot
            if not leads:
                continue
            if task in self.untraversable:
                unachievable.add(task)
                continue
            team = self.executors(task, agents, alive)
            if task not in self.done and (spec.reqno == 1 or len(team) >= spec.reqno):
                self._advance(robot, spec, team)
            if task in self.done:
                achieved.add(task)
        return Perception(achieved=frozenset(achieved), unachievable=frozenset(unachievable))

    def settle(self) -> None:
        """Stop every robot on its unfinished leg (the end of a run)."""
        for robot, task in list(self.legs):
            self._stop(robot, task)

    def _advance(self, robot: str, spec: Task, team: Set[str]) -> None:
        key = (robot, spec.id)
        leg = self.legs.get(key)
        if leg is None:
            for other in [k for k in self.legs if k[0] == robot]:
                self._stop(*other)
            origin = self.positions.get(robot) if spec.relinfo.location is not None else None
            leg = self.legs[key] = Leg(origin, self.work(robot, spec))
        leg.ticks += 1
        if leg.ticks >= leg.needed:
            self._stop(robot, spec.id)
            self.done.add(spec.id)
            self.achievers[spec.id] = frozenset(team)
            self.visits[spec.id] = robot

    def _stop(self, robot: str, task: int) -> None:
        """End `robot`'s leg for `task` where it is now, adding what it drove to its path."""
        leg = self.legs.pop((robot, task))
        if leg.origin is None:
            return
        here = self._along(leg, self.specs[task])
        self.paths[robot] = self.paths.get(robot, 0.0) + math.dist(leg.origin, here)
        self.positions[robot] = here

    @staticmethod
    def _along(leg: Leg, spec: Task) -> Point:
        location = spec.relinfo.location
        assert leg.origin is not None and location is not None
        share = min(1.0, leg.ticks / leg.needed)
        x0, y0 = leg.origin
        return (x0 + share * (location[0] - x0), y0 + share * (location[1] - y0))
