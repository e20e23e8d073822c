"""Box pushing (§7.3): `PushBox` pushes a box to its goal on one of its faces, several
robots at offsets along that face together, each inside the friction cone of the face.

The thesis says only that a coalition pushes the heavy box synchronously; the geometry is
ours. Robots on different faces of a box turned off the way to its goal squeeze it (one's
cone turns its force across the other's), so partners always share a face: the one whose
normal is nearest the goal's bearing, kept while the bearing lies within
`PUSH_KEEP_FACE` of it (a goal outside the face's cone is reached in two legs, the
second straight along the neighbouring face's normal). Their offsets shift together so
that the combined line of push runs through the box's centre and does not turn it. A push
whose progress towards the goal is slower than `PUSH_MIN_RATE` is a stall.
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
"""Seconds of pushing over which `PushBox` measures the box's progress towards its goal;
a push slower than `PUSH_MIN_RATE` over one lets go and approaches the box afresh."""

PUSH_MIN_RATE = 0.1
"""The slowest progress towards the goal, as a fraction of the pusher's top speed, that
counts as pushing: a box held still, or squeezed by two pushers so that it only creeps
(about 1 mm/s at a robot speed of 0.1 m/s), is stalled, and after `PUSH_STALLS` fresh
approaches its robot gives the task up (Plan B, §4.8: another robot or coalition may
take it over)."""

PUSH_STALLS = 5
"""Fresh approaches after which `PushBox` gives up as stalled (its robot abandons)."""

PUSH_CONE = math.radians(15.0)
"""How far off the normal of the face it touches a robot pushes: inside the cone that
robot-box friction (0.3, about 17°) holds, so it neither slides off the face nor wastes
its force on sideways drift."""

PUSH_STANDOFF = 4.0
"""How far behind the face, in robot radii, a robot off its line of push goes before
it closes in on the face: behind a partner that already pushes, not through it."""

PUSH_KEEP_FACE = 0.5 * math.pi - PUSH_CONE
"""How far the goal may lie off the normal of the face being pushed before the pushers
move to another face: while it is farther off than `PUSH_CONE` the box goes along the
edge of the cone and the goal's bearing turns further off, until the neighbouring face
pushes it straight at the goal."""


class PushBox:
    """Push `box` to `goal` on one of its faces, at `offset` along that face from its
    centre (§7.3): several robots with their own offsets push side by side on the same
    face, and their combined line of push passes through the box's centre."""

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
        self.face: int | None = None
        self._since: float | None = None
        self._start: float | None = None
        self._stalls = 0

    def _stalled(self, world: World, gap: float, speed: float) -> bool:
        """Whether a push that has brought the box nearer its goal by less than
        `PUSH_MIN_RATE` of `speed` over a window of `PUSH_STALL_WINDOW` s should start
        over: the robot lets go and approaches the box afresh (on the face that suits
        it as it lies now).

        The windows are whole multiples of `PUSH_STALL_WINDOW` of simulated time, the
        same for every pusher: partners of a coalition measure the one box over the
        same windows, so that they give up at the same step, not one a tick after the
        other (a member that hears its partner abandon first no longer executes the
        task, and spec `RobotAbandonTask` does not take its abandoning then)."""
        if not self.pushing:
            self._since, self._start = None, None
            return False
        if self._since is None:
            self._since = PUSH_STALL_WINDOW * math.ceil(world.time / PUSH_STALL_WINDOW - 1e-9)
        if world.time < self._since - 1e-9:
            return False
        if self._start is None:
            self._start = gap
            return False
        if world.time - self._since < PUSH_STALL_WINDOW - 1e-9:
            return False
        moved = self._start - gap
        self._since, self._start = self._since + PUSH_STALL_WINDOW, gap
        if moved >= PUSH_MIN_RATE * speed * PUSH_STALL_WINDOW:
            return False
        self._stalls += 1
        self.pushing, self.approach, self._since, self._start = False, None, None, None
        self.face = None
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
                # Box2D hands out a new proxy of a body at each access: compare, not `is`.
                if other is not box and edge.other == other.body:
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
        direction = ((self.goal[0] - bx) / gap, (self.goal[1] - by) / gap)
        self.face = push_face(angle, direction, self.face)
        (nx, ny), depth, half = face_frame(box.size, angle, self.face)
        tx, ty = -ny, nx
        # The goal's bearing off the face's normal, held to the cone; the offsets move
        # along the face so that the combined line of push runs through the centre.
        dx, dy = direction
        off = math.atan2(nx * dy - ny * dx, nx * dx + ny * dy)
        aim = max(-PUSH_CONE, min(PUSH_CONE, off))
        shift = -depth * math.tan(aim)
        reach = max(0.0, half - 0.5 * robot.radius)
        room = max(0.0, reach - abs(shift))
        offset = max(-room, min(room, self.offset)) + shift
        rx, ry = world.position(self.robot)
        behind = (bx - rx) * nx + (by - ry) * ny
        lateral = (rx - bx) * tx + (ry - by) * ty - offset
        in_place = (
            depth + 0.5 * robot.radius <= behind <= depth + 2.0 * robot.radius
            and abs(lateral) <= robot.radius
        )
        if self.pushing and not (behind >= depth and abs(lateral) <= 2.0 * robot.radius):
            self.pushing = False
        if not self.pushing and in_place:
            self.pushing, self.approach = True, None
        if self._stalled(world, gap, robot.max_speed) and self._stalls >= PUSH_STALLS:
            return FAILED("stalled")
        if self.pushing:
            steer = -lateral / max(robot.radius, 1e-9)
            cos, sin = math.cos(aim), math.sin(aim)
            heading = (cos * nx + (sin + steer) * tx, cos * ny + (sin + steer) * ty)
            push = within(heading, (nx, ny), PUSH_CONE)
            world.push(self.robot, push)
            return RUNNING
        # Up to the face from straight behind its spot, so as not to cut across a partner
        # already pushing beside it: a robot off its line first goes farther back.
        back = depth + (1.2 if abs(lateral) <= robot.radius else PUSH_STANDOFF) * robot.radius
        spot = (bx - nx * back + tx * offset, by - ny * back + ty * offset)
        # Go round the box, not through it, when it stands between the robot and the spot.
        if behind < depth + robot.radius:
            side = 1.0 if lateral + offset >= 0 else -1.0
            clear = box.half_diagonal + 1.5 * robot.radius
            spot = (bx + side * tx * clear - nx * clear, by + side * ty * clear - ny * clear)
        if self.approach is None or distance(self.approach.point, spot) > 0.5 * robot.radius:
            self.approach = GoTo(self.robot, spot, tolerance=0.3 * robot.radius)
        status = self.approach.step(world)
        if status.reason == "stalled":
            # Held up (by a partner, or by the box as it turns): start the approach afresh.
            self.approach = None
        elif status.outcome is ControlOutcome.FAILED:
            return status
        return RUNNING


def push_face(angle: float, direction: Point, current: int | None) -> int:
    """The face of a box turned by `angle` to push on towards the unit `direction`, as
    the index k of its inward normal, at `angle + k·90°`: the `current` face while the
    direction lies within `PUSH_KEEP_FACE` of its normal, else the face nearest it."""
    heading = math.atan2(direction[1], direction[0])
    if current is not None:
        off = (heading - angle - current * 0.5 * math.pi + math.pi) % (2.0 * math.pi) - math.pi
        if abs(off) <= PUSH_KEEP_FACE:
            return current
    return round((heading - angle) / (0.5 * math.pi)) % 4


def face_frame(size: tuple[float, float], angle: float, face: int) -> tuple[Point, float, float]:
    """Face `face` of a `size` box turned by `angle` (see `push_face`): its inward unit
    normal, how far behind the centre it lies and half its length."""
    turn = angle + face * 0.5 * math.pi
    along, across = (size[0], size[1]) if face % 2 == 0 else (size[1], size[0])
    return (math.cos(turn), math.sin(turn)), 0.5 * along, 0.5 * across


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
