"""A kinematic stand-in for task execution, until the Box2D simulator replaces it.

A task completes after `work(robot, task)` ticks of the robot that finishes it, counted
only while the task is worked: a single-robot task by any robot executing it, a
multi-robot task by its leader while `reqno` live robots execute it at once (spec
`JointlyWorked`). The stand-in is the truth the invariants compare beliefs with: what is
really done (spec `done`) and who executed it when it was (spec `achievers`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Set

from demircf.agent import Perception, RobotAgent
from demircf.mission import Task
from generated.task_fsm import TaskState

Work = Callable[[str, Task], int]
"""Ticks a robot needs to achieve a task."""


class StandIn:
    """Execution progress of every task, and what is really achieved."""

    def __init__(self, specs: Mapping[int, Task], work: Work, untraversable: Set[int]) -> None:
        self.specs = dict(specs)
        self.work = work
        self.untraversable = frozenset(untraversable)
        self.progress: dict[int, int] = {}
        self.done: set[int] = set()
        self.achievers: dict[int, frozenset[str]] = {}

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
                self.progress[task] = self.progress.get(task, 0) + 1
                if self.progress[task] >= self.work(robot, spec):
                    self.done.add(task)
                    self.achievers[task] = frozenset(team)
            if task in self.done:
                achieved.add(task)
        return Perception(achieved=frozenset(achieved), unachievable=frozenset(unachievable))
