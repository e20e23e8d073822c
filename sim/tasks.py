"""From an agent's executing task to a controller of `sim.controllers`, by task type.

The scenario maps each task type to one of ``goto``, ``push``, ``carry``, ``cover``,
``spiral`` and ``intercept`` (and ``search``, whose instances `sim.search` controls);
with an ``mcm.dwell``, a robot reaching the object of a discovered task surveys it that
long (§6.2.3); REGION tasks are `sim.mcm`'s. Members of a coalition pushing one box take
lateral offsets by their rank in the coalition, so that two robots push side by side
(§7.3).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from demircf.mission.model import Task
from sim.controllers import (
    DONE,
    FAILED,
    RUNNING,
    Carry,
    Controller,
    ControlOutcome,
    CoverRegion,
    Drop,
    Dwell,
    GoTo,
    PickUp,
    SpiralSearch,
    Status,
    head_for,
)
from sim.pushing import PushBox
from sim.scenario import Scenario
from sim.world import World, distance


class Chain:
    """Controllers run one after another; the first failure ends the chain."""

    def __init__(self, steps: Sequence[Controller]) -> None:
        self.steps = list(steps)

    def step(self, world: World) -> Status:
        while self.steps:
            status = self.steps[0].step(world)
            if status.outcome is not ControlOutcome.DONE:
                return status
            self.steps.pop(0)
        return DONE


class Unplannable:
    """A task the scenario cannot execute (e.g. no location): it fails at once."""

    def __init__(self, reason: str) -> None:
        self.reason = reason

    def step(self, world: World) -> Status:
        return FAILED(self.reason)


class SearchToDeadline:
    """A search that runs to its deadline has searched its area: done (§5.4)."""

    def __init__(self, search: SpiralSearch) -> None:
        self.search = search

    def step(self, world: World) -> Status:
        status = self.search.step(world)
        return DONE if status.reason == "deadline" else status


class Intercept:
    """Chase moving `target` at full speed until within `reach` of it (§6.4, Table 6.2)."""

    def __init__(self, robot: str, target: str, reach: float) -> None:
        self.robot = robot
        self.target = target
        self.reach = reach

    def step(self, world: World) -> Status:
        if world.robots[self.robot].crashed:
            return FAILED("crashed")
        there = world.position(self.target)
        if distance(world.position(self.robot), there) <= self.reach:
            return DONE
        head_for(world, self.robot, there, world.robots[self.robot].max_speed)
        return RUNNING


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
        return _carry(world, robot, task)
    if kind == "cover":
        if not info.area:
            return Unplannable("no area")
        spacing = 2.0 * scenario.body(robot).sensor_range
        return CoverRegion(robot, info.area, spacing)
    if kind == "spiral":
        if info.location is None:
            return Unplannable("no location")
        sensor = scenario.body(robot).sensor_range
        deadline = world.time + (scenario.search_deadline or 60.0 * max(1.0, sensor))
        return SearchToDeadline(SpiralSearch(robot, info.location, 0.0, sensor / math.pi, deadline))
    if kind == "intercept":
        if info.object not in world.divers:
            return Unplannable("no diver")
        size = world.divers[info.object].body.fixtures[0].shape.radius
        return Intercept(robot, info.object, 2.0 * (radius + size))
    reach = scenario.reach.get(task.type, radius)
    goto = _goto(world, robot, task, reach, radius, rank)
    if scenario.mcm.dwell > 0 and task.type in {rule.type for rule in scenario.discover}:
        return Chain([goto, Dwell(robot, scenario.mcm.dwell)])  # §6.2.3 survey time
    return goto


def _carry(world: World, robot: str, task: Task) -> Controller:
    """PICKUP picks the item up and keeps it; DELIVER (a destination) also carries it
    there and drops it. A robot holding another item puts it down first."""
    info = task.relinfo
    if info.object not in world.items:
        return Unplannable("no item")
    held = world.robots[robot].carrying
    steps: list[Controller] = []
    if held not in (None, info.object):
        steps.append(Drop(robot))
    if held != info.object:
        steps.append(PickUp(robot, info.object))
    if info.destination is not None:
        steps += [Carry(robot, info.destination), Drop(robot)]
    return Chain(steps)


def _goto(
    world: World, robot: str, task: Task, reach: float, radius: float, rank: int
) -> Controller:
    info = task.relinfo
    if info.object in world.boxes:
        box = world.boxes[info.object]
        spot = world.position(info.object)
        return GoTo(robot, spot, tolerance=box.half_diagonal + (2 + 2 * rank) * radius)
    if info.location is None:
        return Idle()
    return GoTo(robot, info.location, tolerance=reach + 2 * rank * radius)
