"""From an agent's executing task to a controller of `sim.controllers`, by task type.

The scenario maps each task type to one of ``goto``, ``push``, ``carry``, ``cover`` and
``spiral``. Members of a coalition pushing one box take lateral offsets by their rank in
the coalition, so that two robots push side by side (§7.3).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from demircf.mission import Task
from sim.controllers import (
    DONE,
    FAILED,
    Carry,
    Controller,
    CoverRegion,
    Drop,
    GoTo,
    Outcome,
    PickUp,
    PushBox,
    SpiralSearch,
    Status,
)
from sim.scenario import Scenario
from sim.world import World


class Chain:
    """Controllers run one after another; the first failure ends the chain."""

    def __init__(self, steps: Sequence[Controller]) -> None:
        self.steps = list(steps)

    def step(self, world: World) -> Status:
        while self.steps:
            status = self.steps[0].step(world)
            if status.outcome is not Outcome.DONE:
                return status
            self.steps.pop(0)
        return DONE


class Unplannable:
    """A task the scenario cannot execute (e.g. no location): it fails at once."""

    def __init__(self, reason: str) -> None:
        self.reason = reason

    def step(self, world: World) -> Status:
        return FAILED(self.reason)


class Idle:
    """Stand still: a task whose work is only being there (no location to reach)."""

    def step(self, world: World) -> Status:
        return DONE


def controller_for(
    scenario: Scenario, world: World, robot: str, task: Task, rank: int, team: int
) -> Controller:
    """The controller that makes `robot` execute `task` as member `rank` of `team` robots."""
    kind = scenario.controller(task.type)
    info = task.relinfo
    radius = world.robots[robot].radius
    if kind == "push":
        goal = info.destination or info.location
        if info.object not in world.boxes or goal is None:
            return Unplannable("no box or goal")
        width = max(world.boxes[info.object].size)
        offset = 0.0 if team == 1 else width * (rank / (team - 1) - 0.5) * 0.8
        return PushBox(robot, info.object, goal, offset=offset)
    if kind == "carry":
        goal = info.destination or info.location
        if info.object not in world.items or goal is None:
            return Unplannable("no item or goal")
        return Chain([PickUp(robot, info.object), Carry(robot, goal), Drop(robot)])
    if kind == "cover":
        if not info.area:
            return Unplannable("no area")
        spacing = 2.0 * scenario.body(robot).sensor_range
        return CoverRegion(robot, info.area, spacing)
    if kind == "spiral":
        if info.location is None:
            return Unplannable("no location")
        sensor = scenario.body(robot).sensor_range
        deadline = world.time + 60.0 * max(1.0, sensor)
        return SpiralSearch(robot, info.location, 0.0, sensor / math.pi, deadline)
    return _goto(world, robot, task, radius, rank)


def _goto(world: World, robot: str, task: Task, radius: float, rank: int) -> Controller:
    info = task.relinfo
    if info.object in world.boxes:
        box = world.boxes[info.object]
        spot = world.position(info.object)
        return GoTo(robot, spot, tolerance=box.half_diagonal + (2 + 2 * rank) * radius)
    if info.location is None:
        return Idle()
    return GoTo(robot, info.location, tolerance=(1 + 2 * rank) * radius)
