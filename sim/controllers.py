"""Controllers the agents command: each `step(world)` drives one robot and says how it went.

`GoTo` plans once over the static obstacles (a grid A* with the robot's clearance,
line-of-sight shortcuts) and follows the waypoints; a goal in another connected part
of the free space, or one a crashed robot's body covers, fails as "unreachable", which
the agent reports as UNACHIEVABLE (§5.5.3); a goal it stops getting closer to for
other reasons fails as "stalled", and the robot abandons the task. `PushBox` pushes
from behind the box relative to its goal, several robots
at lateral offsets together (§7.3). `SpiralSearch` follows the Archimedean spiral
r = a + b·θ until the object is found or the deadline passes (§5.4).
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import Protocol

import numpy as np

from sim.bodies import Point
from sim.world import World, distance

MAX_CELLS = 160
"""Cells along the longer side of the planning grid, at most."""

REPLAN_PERIOD = 1.0
"""Seconds between checks that the next waypoint is still in sight."""

STALL_WINDOW = 5.0
"""Seconds without progress after which `GoTo` re-plans, and then gives up as stalled."""

STALL_PROGRESS = 0.5
"""Progress, in robot radii of remaining path, that counts as getting closer."""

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


class Outcome(StrEnum):
    """Whether a controller is still at work, has finished or has given up."""

    RUNNING = "running"
    DONE = "done"
    FAILED = "failed"


@dataclass(frozen=True)
class Status:
    """What a controller's step came to; `reason` says why it failed."""

    outcome: Outcome
    reason: str = ""


RUNNING = Status(Outcome.RUNNING)
DONE = Status(Outcome.DONE)


def FAILED(reason: str) -> Status:
    """A failure for `reason` (e.g. "unreachable", "deadline", "crashed")."""
    return Status(Outcome.FAILED, reason)


class Controller(Protocol):
    def step(self, world: World) -> Status: ...


# Planning.


class GridPlanner:
    """Free cells of the world for a robot of `clearance`, over the static geometry."""

    def __init__(
        self, world: World, clearance: float, extra: Sequence[Sequence[Point]] = ()
    ) -> None:
        width, height = world.size
        self.cell = max(clearance, max(width, height) / MAX_CELLS)
        self.nx, self.ny = math.ceil(width / self.cell), math.ceil(height / self.cell)
        xs = (np.arange(self.nx) + 0.5) * self.cell
        ys = (np.arange(self.ny) + 0.5) * self.cell
        gx, gy = np.meshgrid(xs, ys)
        margin = clearance + 0.5 * self.cell
        blocked = (gx < margin) | (gy < margin) | (gx > width - margin) | (gy > height - margin)
        for vertices in [*(obstacle.vertices for obstacle in world.obstacles), *extra]:
            blocked |= polygon_distance(gx, gy, vertices) < margin
        for (cx, cy), radius in world.static_discs():
            blocked |= np.hypot(gx - cx, gy - cy) < radius + margin
        self.free: list[bool] = (~blocked).ravel().tolist()
        self.adjacent = [
            self._neighbours(index) if free else [] for index, free in enumerate(self.free)
        ]
        self.component = self._components()

    def plan(self, start: Point, goal: Point) -> list[Point] | None:
        """Waypoints from `start` to `goal` (the last one `goal` itself), or None."""
        begin, end = self._nearest_free(start), self._nearest_free(goal)
        if begin is None or end is None or self.component[begin] != self.component[end]:
            return None
        if self._is_free(start) and self._is_free(goal) and self.visible(start, goal):
            return [goal]
        cells = self._astar(begin, end)
        points = [self.center(index) for index in cells]
        if self._is_free(start):
            points[0] = start
        if self._is_free(goal):
            points[-1] = goal
        waypoints = self._shortcut(points)
        if waypoints[-1] != goal:
            waypoints.append(goal)
        return waypoints[1:]

    def center(self, index: int) -> Point:
        row, col = divmod(index, self.nx)
        return ((col + 0.5) * self.cell, (row + 0.5) * self.cell)

    def visible(self, a: Point, b: Point) -> bool:
        """Whether the segment `a`-`b` stays in free cells."""
        samples = max(1, math.ceil(2.0 * distance(a, b) / self.cell))
        return all(
            self._is_free((a[0] + (b[0] - a[0]) * k / samples, a[1] + (b[1] - a[1]) * k / samples))
            for k in range(samples + 1)
        )

    def _index(self, point: Point) -> int | None:
        col, row = int(point[0] // self.cell), int(point[1] // self.cell)
        if 0 <= col < self.nx and 0 <= row < self.ny:
            return row * self.nx + col
        return None

    def _is_free(self, point: Point) -> bool:
        index = self._index(point)
        return index is not None and self.free[index]

    def _nearest_free(self, point: Point, rings: int = 3) -> int | None:
        """The free cell under `point`, else the nearest within a few rings of cells."""
        index = self._index(point)
        if index is not None and self.free[index]:
            return index
        col, row = int(point[0] // self.cell), int(point[1] // self.cell)
        candidates = [
            (math.hypot(dc, dr), (row + dr) * self.nx + col + dc)
            for dr in range(-rings, rings + 1)
            for dc in range(-rings, rings + 1)
            if 0 <= col + dc < self.nx and 0 <= row + dr < self.ny
        ]
        free = [candidate for candidate in sorted(candidates) if self.free[candidate[1]]]
        return free[0][1] if free else None

    def _neighbours(self, index: int) -> list[tuple[int, float]]:
        row, col = divmod(index, self.nx)
        found = []
        for dr, dc, cost in _MOVES:
            r, c = row + dr, col + dc
            if 0 <= r < self.ny and 0 <= c < self.nx:
                other = r * self.nx + c
                # No corner cutting: both side cells must be free on a diagonal move.
                if self.free[other] and (
                    dr == 0
                    or dc == 0
                    or (self.free[row * self.nx + c] and self.free[r * self.nx + col])
                ):
                    found.append((other, cost))
        return found

    def _components(self) -> list[int]:
        """A label per cell; free cells that connect share it."""
        label = [-1] * len(self.free)
        for seed, free in enumerate(self.free):
            if not free or label[seed] >= 0:
                continue
            label[seed] = seed
            stack = [seed]
            while stack:
                for other, _ in self.adjacent[stack.pop()]:
                    if label[other] < 0:
                        label[other] = seed
                        stack.append(other)
        return label

    def _astar(self, begin: int, end: int) -> list[int]:
        """Cells of a shortest 8-connected path (octile-distance heuristic)."""
        nx = self.nx
        goal_row, goal_col = divmod(end, nx)
        diagonal = math.sqrt(2) - 1
        adjacent = self.adjacent
        cost = {begin: 0.0}
        parent = {begin: begin}
        frontier = [(0.0, begin)]
        done = set()
        while frontier:
            _, index = heapq.heappop(frontier)
            if index == end:
                break
            if index in done:
                continue
            done.add(index)
            here = cost[index]
            for other, step in adjacent[index]:
                new = here + step
                if new < cost.get(other, math.inf):
                    cost[other], parent[other] = new, index
                    row, col = divmod(other, nx)
                    dr, dc = abs(row - goal_row), abs(col - goal_col)
                    estimate = dr + dc + (diagonal - 1) * min(dr, dc)
                    heapq.heappush(frontier, (new + estimate, other))
        cells = [end]
        while cells[-1] != begin:
            cells.append(parent[cells[-1]])
        return cells[::-1]

    def _shortcut(self, points: list[Point]) -> list[Point]:
        """Keep only the points where the line of sight from the last kept one breaks."""
        kept = [points[0]]
        for previous, point in itertools.pairwise(points):
            if previous is not kept[-1] and not self.visible(kept[-1], point):
                kept.append(previous)
        kept.append(points[-1])
        return kept


_MOVES = [
    (dr, dc, math.hypot(dr, dc)) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if (dr, dc) != (0, 0)
]


def polygon_distance(x: np.ndarray, y: np.ndarray, vertices: Sequence[Point]) -> np.ndarray:
    """Distance from each point to a polygon (zero inside)."""
    best = np.full(x.shape, np.inf)
    inside = np.zeros(x.shape, dtype=bool)
    for (ax, ay), (bx, by) in zip(vertices, [*vertices[1:], vertices[0]], strict=True):
        ex, ey = bx - ax, by - ay
        t = np.clip(((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey), 0.0, 1.0)
        best = np.minimum(best, np.hypot(x - ax - t * ex, y - ay - t * ey))
        crosses = (ay > y) != (by > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            inside ^= crosses & (x < ax + (y - ay) * ex / np.where(ey == 0, 1, ey))
    return np.where(inside, 0.0, best)


def planner(world: World, clearance: float) -> GridPlanner:
    """The world's planner for `clearance`, built once per static geometry."""
    key = ("grid", round(clearance, 9))
    if key not in world.cache:
        world.cache[key] = GridPlanner(world, clearance)
    planned: GridPlanner = world.cache[key]
    return planned


# Driving.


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


def _alive(world: World, robot_id: str) -> Status | None:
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
        if (dead := _alive(world, self.robot)) is not None:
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
        return not grid._is_free(self.point)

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


def box_outlines(world: World) -> list[list[Point]]:
    """The corners of every box, where it lies now."""
    outlines = []
    for box in world.boxes.values():
        x, y, angle = world.pose(box.id)
        cos, sin = math.cos(angle), math.sin(angle)
        hx, hy = 0.5 * box.size[0], 0.5 * box.size[1]
        outlines.append(
            [
                (x + u * cos - v * sin, y + u * sin + v * cos)
                for u, v in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))
            ]
        )
    return outlines


def _clearance(radius: float) -> float:
    return 1.1 * radius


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
        if (dead := _alive(world, self.robot)) is not None:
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
        elif status.outcome is Outcome.FAILED:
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


class PickUp:
    """Go to `item` and pick it up with the gripper."""

    def __init__(self, robot: str, item: str) -> None:
        self.robot = robot
        self.item = item
        self.approach: GoTo | None = None

    def step(self, world: World) -> Status:
        if (dead := _alive(world, self.robot)) is not None:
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
        if status.outcome is Outcome.DONE:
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
            if status.outcome is Outcome.RUNNING:
                return RUNNING
            if status.reason == "crashed":
                return status
            if status.outcome is Outcome.FAILED:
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
        if (dead := _alive(world, self.robot)) is not None:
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
