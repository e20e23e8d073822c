"""Controllers the agents command: each `step(world)` drives one robot and says how it went.

`GoTo` plans once over the static obstacles (a grid A* with the robot's clearance,
line-of-sight shortcuts) and follows the waypoints; a goal in another connected part
of the free space, or one a crashed robot's body covers, fails as "unreachable", which
the agent reports as UNACHIEVABLE (§5.5.3); a goal it stops getting closer to for
other reasons fails as "stalled", and the robot abandons the task (the planner is
`sim.pathplan`; box pushing, which approaches by `GoTo`, is `sim.pushing`).
`SpiralSearch` follows the Archimedean spiral r = a + b·θ until the object is found or
the deadline passes (§5.4).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import Protocol

from demircf.mission.model import Point
from sim.pathplan import GridPlanner, box_outlines, planner
from sim.world import World, distance

REPLAN_PERIOD = 1.0
"""Seconds between checks that the next waypoint is still in sight."""

STALL_WINDOW = 5.0
"""Seconds without progress after which `GoTo` re-plans, and then gives up as stalled."""

STALL_PROGRESS = 0.5
"""Progress, in robot radii of remaining path, that counts as getting closer."""


class ControlOutcome(StrEnum):
    """Whether a controller is still at work, has finished or has given up."""

    RUNNING = "running"
    DONE = "done"
    FAILED = "failed"


@dataclass(frozen=True)
class Status:
    """What a controller's step came to; `reason` says why it failed."""

    outcome: ControlOutcome
    reason: str = ""


RUNNING = Status(ControlOutcome.RUNNING)
DONE = Status(ControlOutcome.DONE)


def FAILED(reason: str) -> Status:
    """A failure for `reason` (e.g. "unreachable", "deadline", "crashed")."""
    return Status(ControlOutcome.FAILED, reason)


class Controller(Protocol):
    def step(self, world: World) -> Status: ...


def approach_speed(world: World, robot_id: str, gap: float) -> float:
    """Top speed from which the robot can still brake within `gap`."""
    robot = world.robots[robot_id]
    decel = robot.max_force / robot.body.mass
    return min(robot.max_speed, 0.8 * math.sqrt(2.0 * decel * gap))


def head_for(world: World, robot_id: str, point: Point, speed: float) -> None:
    """Drive straight toward `point` at `speed`."""
    x, y = world.position(robot_id)
    gap = math.hypot(point[0] - x, point[1] - y)
    if gap > 1e-9:
        world.drive(robot_id, ((point[0] - x) * speed / gap, (point[1] - y) * speed / gap))


def failed_if_crashed(world: World, robot_id: str) -> Status | None:
    """A failure as "crashed" when the robot has crashed, else None."""
    return FAILED("crashed") if world.robots[robot_id].crashed else None


class Dwell:
    """Stay put for `seconds` surveying the spot (§6.2.3, identification by time limit)."""

    def __init__(self, robot: str, seconds: float) -> None:
        self.robot = robot
        self.seconds = seconds
        self.until: float | None = None

    def step(self, world: World) -> Status:
        if world.robots[self.robot].crashed:
            return FAILED("crashed")
        if self.until is None:
            self.until = world.time + self.seconds
        if world.time >= self.until:
            return DONE
        world.drive(self.robot, (0.0, 0.0))
        return RUNNING


class GoTo:
    """Drive `robot` to `point` around the static obstacles (§5.5.3)."""

    def __init__(
        self,
        robot: str,
        point: Point,
        tolerance: float | None = None,
        timeout: float | None = None,
    ) -> None:
        self.robot = robot
        self.point = (float(point[0]), float(point[1]))
        self.tolerance = tolerance
        self.timeout = timeout
        self.waypoints: list[Point] | None = None
        self._started = 0.0
        self._checked = 0.0
        self._mark = math.inf
        self._since = 0.0
        self._replanned = False

    def step(self, world: World) -> Status:
        if (dead := failed_if_crashed(world, self.robot)) is not None:
            return dead
        robot = world.robots[self.robot]
        here = world.position(self.robot)
        tolerance = robot.radius if self.tolerance is None else self.tolerance
        if self.waypoints is None:
            self._started = self._checked = self._since = world.time
            self.waypoints = self._plan(world, here)
            if self.waypoints is None:
                return FAILED("unreachable")
        if distance(here, self.point) <= tolerance:
            return DONE
        if self.timeout is not None and world.time - self._started >= self.timeout:
            return FAILED("timeout")
        while len(self.waypoints) > 1 and distance(here, self.waypoints[0]) <= robot.radius:
            self.waypoints.pop(0)
        # Stalled: the path left to drive has not shrunk by a little for a while (a goal
        # the robot cannot get within `tolerance` of, something in the way). Re-plan
        # once, then give up.
        remaining = self._remaining(here)
        if remaining < self._mark - STALL_PROGRESS * robot.radius:
            self._mark, self._since = remaining, world.time
        elif world.time - self._since >= STALL_WINDOW:
            if self._replanned:
                return FAILED("unreachable" if self._goal_blocked(world) else "stalled")
            self._replanned = True
            self.waypoints = self._plan(world, here, around_boxes=True)
            if self.waypoints is None:
                return FAILED("unreachable")
            self._mark, self._since = self._remaining(here), world.time
            self._checked = world.time
        if world.time - self._checked >= REPLAN_PERIOD:
            self._checked = world.time
            grid = planner(world, _clearance(robot.radius))
            if not grid.visible(here, self.waypoints[0]):
                self.waypoints = self._plan(world, here)
                if self.waypoints is None:
                    return FAILED("unreachable")
        target = self.waypoints[0]
        speed = robot.max_speed
        if len(self.waypoints) == 1:
            speed = approach_speed(world, self.robot, distance(here, target))
        head_for(world, self.robot, target, speed)
        return RUNNING

    def _goal_blocked(self, world: World) -> bool:
        """Whether the goal itself lies in the static geometry grown by the robot's
        clearance (a crashed robot's body on it, say): no robot can ever get there."""
        grid = planner(world, _clearance(world.robots[self.robot].radius))
        return not grid.is_free(self.point)

    def _remaining(self, here: Point) -> float:
        """Length of the path left: to the next waypoint, then along the rest."""
        assert self.waypoints is not None
        legs = itertools.pairwise([here, *self.waypoints])
        return sum(distance(a, b) for a, b in legs)

    def _plan(self, world: World, here: Point, around_boxes: bool = False) -> list[Point] | None:
        """A path over the static geometry; `around_boxes` also keeps clear of the boxes
        where they lie now (a re-plan after a stall, often against a box)."""
        clearance = _clearance(world.robots[self.robot].radius)
        if not around_boxes or not world.boxes:
            return planner(world, clearance).plan(here, self.point)
        return GridPlanner(world, clearance, box_outlines(world)).plan(here, self.point)


def _clearance(radius: float) -> float:
    return 1.1 * radius


class PickUp:
    """Go to `item` and pick it up with the gripper."""

    def __init__(self, robot: str, item: str) -> None:
        self.robot = robot
        self.item = item
        self.approach: GoTo | None = None

    def step(self, world: World) -> Status:
        if (dead := failed_if_crashed(world, self.robot)) is not None:
            return dead
        robot = world.robots[self.robot]
        if "GRIPPER" not in robot.capabilities:
            return FAILED("no gripper")
        item = world.items[self.item]
        if item.carrier == self.robot:
            return DONE
        if item.carrier is not None:
            return FAILED("carried by another robot")
        spot = world.position(self.item)
        if self.approach is None or distance(self.approach.point, spot) > 0.5 * robot.radius:
            self.approach = GoTo(self.robot, spot, tolerance=0.5 * robot.radius)
        status = self.approach.step(world)
        if status.outcome is ControlOutcome.DONE:
            world.attach(self.robot, self.item)
            return DONE
        return status


class Carry:
    """Carry the held item to `point`."""

    def __init__(self, robot: str, point: Point, tolerance: float | None = None) -> None:
        self.robot = robot
        self.go = GoTo(robot, point, tolerance)

    def step(self, world: World) -> Status:
        if world.robots[self.robot].carrying is None:
            return FAILED("not carrying")
        return self.go.step(world)


class Drop:
    """Put the held item down."""

    def __init__(self, robot: str) -> None:
        self.robot = robot

    def step(self, world: World) -> Status:
        return DONE if world.detach(self.robot) is not None else FAILED("not carrying")


def lawnmower(polygon: Sequence[Point], spacing: float) -> list[Point]:
    """Boustrophedon sweep points over `polygon`: rows `spacing` apart, alternating ends."""
    ys = [y for _, y in polygon]
    points: list[Point] = []
    y = min(ys) + 0.5 * spacing
    row = 0
    edges = list(zip(polygon, [*polygon[1:], polygon[0]], strict=True))
    while y < max(ys):
        xs = sorted(
            ax + (y - ay) * (bx - ax) / (by - ay)
            for (ax, ay), (bx, by) in edges
            if (ay > y) != (by > y)
        )
        if len(xs) >= 2:
            left, right = (xs[0], y), (xs[-1], y)
            points += [left, right] if row % 2 == 0 else [right, left]
            row += 1
        y += spacing
    return points


class CoverRegion:
    """Sweep `polygon` in lanes `spacing` apart; unreachable sweep points are skipped."""

    def __init__(self, robot: str, polygon: Sequence[Point], spacing: float) -> None:
        self.robot = robot
        self.waypoints = lawnmower(polygon, spacing)
        self.skipped: list[Point] = []
        self._next = 0
        self._go: GoTo | None = None

    def step(self, world: World) -> Status:
        while self._next < len(self.waypoints):
            if self._go is None:
                self._go = GoTo(self.robot, self.waypoints[self._next])
            status = self._go.step(world)
            if status.outcome is ControlOutcome.RUNNING:
                return RUNNING
            if status.reason == "crashed":
                return status
            if status.outcome is ControlOutcome.FAILED:
                self.skipped.append(self.waypoints[self._next])
            self._next += 1
            self._go = None
        return DONE


class SpiralSearch:
    """Follow r = a + b·θ around `center` until `found(world)` or the `deadline` (§5.4)."""

    def __init__(
        self,
        robot: str,
        center: Point,
        a: float,
        b: float,
        deadline: float,
        found: Callable[[World], bool] | None = None,
    ) -> None:
        self.robot = robot
        self.center = (float(center[0]), float(center[1]))
        self.a = a
        self.b = b
        self.deadline = deadline
        self.found = found
        self.theta = 0.0

    @property
    def radius(self) -> float:
        """The spiral's radius at the current angle."""
        return self.a + self.b * self.theta

    def point(self, theta: float) -> Point:
        """The spiral's point at angle `theta`."""
        r = self.a + self.b * theta
        return (self.center[0] + r * math.cos(theta), self.center[1] + r * math.sin(theta))

    def step(self, world: World) -> Status:
        if (dead := failed_if_crashed(world, self.robot)) is not None:
            return dead
        if self.found is not None and self.found(world):
            return DONE
        if world.time >= self.deadline:
            return FAILED("deadline")
        robot = world.robots[self.robot]
        here = world.position(self.robot)
        lookahead = 2.0 * robot.radius
        # Advance the carrot along the arc (ds = sqrt(r² + b²) dθ) while it is too close.
        for _ in range(64):
            if distance(here, self.point(self.theta)) > lookahead:
                break
            self.theta += 0.5 * lookahead / math.hypot(self.radius, self.b)
        head_for(world, self.robot, self.point(self.theta), robot.max_speed)
        return RUNNING
