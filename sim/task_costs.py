"""What a task costs a simulated robot, for its agent's bids (§5.2, §6.4).

Closest Cost (Eq. 5.3) from where the robot is now; pushing adds the box's way; a split
search costs the way to its nearest unsearched point (`sim.search`), a survey region its
own cost (`sim.mcm.Survey`), an interception the expected time to catch the diver
(Table 6.2). A damaged robot's cost of any task but its repair is large.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from demircf.mission.model import Task
from demircf.planning.costs import closest_cost, intercept_expected_time
from demircf.planning.regions import REGION_TYPE
from sim.run_state import RunState

REPAIR_PENALTY = 1e6
"""Added to the cost of a REPAIR task for any robot but the damaged one, and to a
damaged robot's cost of any other task until it is repaired (§6.4)."""


def task_cost(state: RunState, robot: str) -> Callable[[Task], float]:
    """The cost function of `robot`'s agent over the run `state`, as things are when it
    is called."""

    def cost(task: Task) -> float:
        if task.type == REGION_TYPE and state.survey is not None:
            penalty = REPAIR_PENALTY if robot in state.repairing else 0.0
            return state.survey.cost(robot, task, state.now) + penalty
        if task.type == "REPAIR":
            return plain(task) if task.relinfo.object == robot else REPAIR_PENALTY
        return plain(task) + (REPAIR_PENALTY if robot in state.repairing else 0.0)

    def plain(task: Task) -> float:
        world = state.world
        here = world.position(robot)
        info = task.relinfo
        if state.search.handles(task):
            return state.search.cost(robot, task)
        if info.object in world.divers:
            return intercept_time(state, robot, info.object)
        points = [p for p in (info.location, info.destination) if p is not None]
        if info.object in world.items:
            points = [world.position(info.object), *points[-1:]]
        if info.area:
            points = [info.area[0]]
        if not points:
            return 1.0
        way = float(closest_cost(here, [points[0]])[0])
        return way + (math.dist(points[0], points[1]) if len(points) == 2 else 0.0)

    return cost


def intercept_time(state: RunState, robot: str, diver: str) -> float:
    """Table 6.2: expected distance over expected closing speed; large if never."""
    world = state.world
    speed = world.divers[diver].speed
    here, there = world.position(robot), world.position(diver)
    time = intercept_expected_time(here, there, world.robots[robot].max_speed, speed)
    return min(time, REPAIR_PENALTY)
