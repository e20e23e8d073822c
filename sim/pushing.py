"""Box pushing (§7.3): `PushBox` pushes a box to its goal from behind, several robots at
lateral offsets together, each inside the friction cone of the face it touches.
"""

from __future__ import annotations

import math

from demircf.mission.model import Point
from sim.controllers import (
    DONE,
    FAILED,
    RUNNING,
    ControlOutcome,
    GoTo,
    Status,
    failed_if_crashed,
)
from sim.world import World, distance

PUSH_STALL_WINDOW = 20.0
"""Seconds of pushing without the box getting `PUSH_PROGRESS` nearer its goal after
which `PushBox` lets go and approaches the box afresh."""

PUSH_PROGRESS = 0.1
"""Progress, in robot radii, that counts for `PUSH_STALL_WINDOW`: a box that creeps on
(against another, say) keeps its pushers; one that does not move at all does not."""

PUSH_STALLS = 5
"""Fresh approaches after which `PushBox` gives up as stalled (its robot abandons)."""

PUSH_CONE = math.radians(15.0)
"""How far off the normal of the face it touches a robot pushes: inside the cone that
robot-box friction (0.3, about 17°) holds, so it neither slides off the face nor wastes
its force on sideways drift."""


class PushBox:
    """Push `box` to `goal` from behind, at `offset` sideways of its centre line (§7.3)."""

    def __init__(
        self,
        robot: str,
        box: str,
        goal: Point,
        offset: float = 0.0,
        tolerance: float | None = None,
    ) -> None:
        self.robot = robot
        self.box = box
        self.goal = (float(goal[0]), float(goal[1]))
        self.offset = offset
        self.tolerance = tolerance
        self.approach: GoTo | None = None
        self.pushing = False
        self._best = math.inf
        self._since: float | None = None
        self._stalls = 0

    def _stalled(self, world: World, gap: float, radius: float) -> bool:
        """Whether a push that has stopped bringing the box nearer its goal for
        `PUSH_STALL_WINDOW` s should start over: the robot lets go and approaches the
        box afresh (from behind it as it lies now)."""
        if not self.pushing:
            self._since = None
            return False
        if self._since is None or gap < self._best - PUSH_PROGRESS * radius:
            self._best, self._since = gap, world.time
            return False
        if world.time - self._since < PUSH_STALL_WINDOW:
            return False
        self._stalls += 1
        self.pushing, self.approach, self._since = False, None, None
        return True

    def _against_occupant(self, world: World) -> bool:
        """Whether the box touches another box that already lies at the goal: the spot
        is taken, and the box is as close to it as it gets (two boxes bound for the same
        place, as in the box-mailing mission)."""
        box = world.boxes[self.box]
        for edge in box.body.contacts:
            if not edge.contact.touching:
                continue
            for other in world.boxes.values():
                if other is not box and edge.other is other.body:
                    reach = other.half_diagonal
                    if distance(world.position(other.id), self.goal) <= reach:
                        return True
        return False

    def step(self, world: World) -> Status:
        if (dead := failed_if_crashed(world, self.robot)) is not None:
            return dead
        box = world.boxes[self.box]
        robot = world.robots[self.robot]
        bx, by, angle = world.pose(self.box)
        tolerance = (
            max(robot.radius, 0.05 * max(box.size)) if self.tolerance is None else (self.tolerance)
        )
        gap = distance((bx, by), self.goal)
        if gap <= tolerance or self._against_occupant(world):
            return DONE
        dx, dy = (self.goal[0] - bx) / gap, (self.goal[1] - by) / gap
        px, py = -dy, dx
        # Half the box's extent along the push direction (its farthest back corner), and
        # the depth of its back on this robot's own line of push: on a push off the box's
        # axes the back is a corner, and a robot off the centre line meets it nearer the
        # centre than the farthest corner. Both from the box's pose now (it turns).
        cos, sin = math.cos(angle), math.sin(angle)
        extent = 0.5 * (
            box.size[0] * abs(dx * cos + dy * sin) + box.size[1] * abs(-dx * sin + dy * cos)
        )
        depth = box_depth(box.size, angle, (dx, dy), self.offset)
        rx, ry = world.position(self.robot)
        behind = (bx - rx) * dx + (by - ry) * dy
        lateral = (rx - bx) * px + (ry - by) * py - self.offset
        in_place = (
            depth + 0.5 * robot.radius <= behind <= extent + 2.0 * robot.radius
            and abs(lateral) <= robot.radius
        )
        if self.pushing and not (behind >= depth and abs(lateral) <= 2.0 * robot.radius):
            self.pushing = False
        if not self.pushing and in_place:
            self.pushing, self.approach = True, None
        if self._stalled(world, gap, robot.radius) and self._stalls >= PUSH_STALLS:
            return FAILED("stalled")
        if self.pushing:
            steer = -lateral / max(robot.radius, 1e-9)
            _, normal = back_face(box.size, angle, (dx, dy), lateral + self.offset)
            push = within((dx + steer * px, dy + steer * py), normal, PUSH_CONE)
            world.push(self.robot, push)
            return RUNNING
        spot = (
            bx - dx * (extent + 1.2 * robot.radius) + px * self.offset,
            by - dy * (extent + 1.2 * robot.radius) + py * self.offset,
        )
        # Go round the box, not through it, when it stands between the robot and the spot.
        if behind < extent + robot.radius:
            side = 1.0 if lateral + self.offset >= 0 else -1.0
            clear = box.half_diagonal + 1.5 * robot.radius
            spot = (bx + side * px * clear - dx * clear, by + side * py * clear - dy * clear)
        if self.approach is None or distance(self.approach.point, spot) > 0.5 * robot.radius:
            self.approach = GoTo(self.robot, spot, tolerance=0.3 * robot.radius)
        status = self.approach.step(world)
        if status.reason == "stalled":
            # Held up (by a partner, or by the box as it turns): start the approach afresh.
            self.approach = None
        elif status.outcome is ControlOutcome.FAILED:
            return status
        return RUNNING


def box_depth(size: tuple[float, float], angle: float, direction: Point, offset: float) -> float:
    """How far behind the centre of a `size` box turned by `angle` its boundary meets the
    line along the unit `direction` at `offset` sideways (to the left) of the centre;
    a line that misses the box is moved in to graze its outermost corner."""
    return back_face(size, angle, direction, offset)[0]


def back_face(
    size: tuple[float, float], angle: float, direction: Point, offset: float
) -> tuple[float, Point]:
    """`box_depth`, and the inward normal of the face the line enters the box by."""
    cos, sin = math.cos(angle), math.sin(angle)
    dx, dy = direction
    # The direction and the sideways unit vector in the box's frame.
    d = (dx * cos + dy * sin, -dx * sin + dy * cos)
    p = (-d[1], d[0])
    half = (0.5 * size[0], 0.5 * size[1])
    reach = half[0] * abs(p[0]) + half[1] * abs(p[1])
    offset = max(-reach, min(reach, offset))
    # Slabs: the line o·p + s·d is inside the box for s in [low, high]; it enters
    # through the face of the slab whose near end is the latest.
    low, entry = -math.inf, 0
    for axis in (0, 1):
        if abs(d[axis]) > 1e-12:
            ends = (
                (-half[axis] - offset * p[axis]) / d[axis],
                (half[axis] - offset * p[axis]) / d[axis],
            )
            if min(ends) > low:
                low, entry = min(ends), axis
    sign = 1.0 if d[entry] > 0 else -1.0
    axes = ((cos, sin), (-sin, cos))
    return -low, (sign * axes[entry][0], sign * axes[entry][1])


def within(vector: Point, axis: Point, limit: float) -> Point:
    """`vector` (any length) turned toward the unit `axis` until at most `limit` radians
    off it; a unit vector."""
    heading = math.atan2(vector[1], vector[0])
    base = math.atan2(axis[1], axis[0])
    off = (heading - base + math.pi) % (2.0 * math.pi) - math.pi
    turned = base + max(-limit, min(limit, off))
    return (math.cos(turned), math.sin(turned))
