"""The Box2D world: a top-down, gravity-free plane stepped at a fixed time step.

Robots are discs moved by a motor of bounded speed and force (`drive` tracks a
velocity, `push` applies the full force), commanded anew every step and braking when
not commanded. Loose bodies rest on the ground by friction joints (`sim.bodies`). The
world is deterministic: the same seed and the same commands give the same poses.
"""

from __future__ import annotations

import math
import random
from collections.abc import Sequence
from typing import Any

import Box2D

from sim.bodies import (
    GROUND_FRICTION,
    Box,
    Diver,
    Item,
    Marker,
    MarkerKind,
    Obstacle,
    Point,
    RobotBody,
    make_box,
    make_diver,
    make_item,
    make_obstacle,
    make_robot,
    rect,
)

VELOCITY_ITERATIONS = 8
POSITION_ITERATIONS = 3
WALL = 1.0
"""Thickness of the walls around the world."""

Pose = tuple[float, float, float]


class World:
    """A rectangle `[0, width] x [0, height]` walled in, stepped every `dt` seconds."""

    def __init__(self, seed: int, size: tuple[float, float], dt: float = 0.05) -> None:
        self.seed = seed
        self.size = (float(size[0]), float(size[1]))
        self.dt = dt
        self.rng = random.Random(seed)
        self.steps = 0
        self.b2 = Box2D.b2World(gravity=(0.0, 0.0), doSleep=True)
        self.ground = self.b2.CreateStaticBody()
        self.robots: dict[str, RobotBody] = {}
        self.boxes: dict[str, Box] = {}
        self.items: dict[str, Item] = {}
        self.markers: dict[str, Marker] = {}
        self.divers: dict[str, Diver] = {}
        self.obstacles: list[Obstacle] = []
        self.static_version = 0
        """Bumped whenever static geometry changes (obstacles, crashed robots)."""
        self.cache: dict[Any, Any] = {}
        """Computations over the static geometry (path planners); cleared when it changes."""
        self.path_resolution = 0.002 * max(self.size)
        self._commands: dict[str, tuple[bool, tuple[float, float]]] = {}
        self._paths: dict[str, list[Point]] = {}
        self._lengths: dict[str, float] = {}
        width, height = self.size
        for x0, y0, x1, y1 in (
            (-WALL, -WALL, width + WALL, 0.0),
            (-WALL, height, width + WALL, height + WALL),
            (-WALL, 0.0, 0.0, height),
            (width, 0.0, width + WALL, height),
        ):
            self.b2.CreateStaticBody(
                shapes=Box2D.b2PolygonShape(vertices=list(rect_corners(x0, y0, x1, y1)))
            )

    @property
    def time(self) -> float:
        """Simulated seconds since the start."""
        return self.steps * self.dt

    # Building the world.

    def add_robot(
        self,
        id: str,
        pos: Point,
        capabilities: frozenset[str],
        radius: float,
        max_speed: float,
        max_force: float,
        mass: float = 1.0,
    ) -> RobotBody:
        """A robot at `pos`; speed in units/s, force in N, mass in kg."""
        self._fresh(id)
        robot = make_robot(self.b2, id, pos, capabilities, radius, max_speed, max_force, mass)
        self.robots[id] = robot
        self._paths[id] = [self._xy(robot.body)]
        self._lengths[id] = 0.0
        return robot

    def add_obstacle(
        self,
        vertices: Sequence[Point] | None = None,
        *,
        rect: tuple[float, float, float, float] | None = None,
    ) -> Obstacle:
        """A static convex polygon, or the rectangle `rect = (x0, y0, x1, y1)`."""
        if (vertices is None) == (rect is None):
            raise ValueError("give either vertices or rect")
        corners = rect_corners(*rect) if rect is not None else vertices
        assert corners is not None
        obstacle = make_obstacle(self.b2, corners)
        self.obstacles.append(obstacle)
        self._static_changed()
        return obstacle

    def add_box(
        self, id: str, pos: Point, size: Point, mass: float, mu: float = GROUND_FRICTION
    ) -> Box:
        """A box of `mass` kg held by ground friction `mu * mass * g` (N)."""
        self._fresh(id)
        box = make_box(self.b2, self.ground, id, pos, size, mass, mu)
        self.boxes[id] = box
        return box

    def add_item(self, id: str, pos: Point, radius: float = 0.05, mass: float = 0.1) -> Item:
        """A small item a robot can pick up (`attach`)."""
        self._fresh(id)
        item = make_item(self.b2, self.ground, id, pos, radius, mass)
        self.items[id] = item
        return item

    def add_marker(self, id: str, pos: Point, kind: MarkerKind | str) -> Marker:
        """A point of interest without physics."""
        self._fresh(id)
        marker = Marker(id, (float(pos[0]), float(pos[1])), MarkerKind(kind))
        self.markers[id] = marker
        return marker

    def add_target(self, id: str, pos: Point) -> Marker:
        """A target to visit (MTRP, §5.5)."""
        return self.add_marker(id, pos, MarkerKind.TARGET)

    def add_waypoint(self, id: str, pos: Point) -> Marker:
        """A waypoint to survey (Naval MCM, §6.3)."""
        return self.add_marker(id, pos, MarkerKind.WAYPOINT)

    def add_mine(self, id: str, pos: Point, kind: MarkerKind | str = MarkerKind.MINE) -> Marker:
        """A mine or a mine-like object (§6.3): sonar detects both, a camera tells them apart."""
        return self.add_marker(id, pos, kind)

    def add_diver(self, id: str, path: Sequence[Point], speed: float, radius: float = 0.5) -> Diver:
        """A hostile diver looping along `path` at `speed` (§6.4)."""
        self._fresh(id)
        if len(path) < 1:
            raise ValueError("a diver needs a path")
        diver = make_diver(self.b2, id, path, speed, radius)
        self.divers[id] = diver
        self._paths[id] = [self._xy(diver.body)]
        self._lengths[id] = 0.0
        return diver

    # Commands.

    def drive(self, id: str, velocity: tuple[float, float]) -> None:
        """Track `velocity` (capped at the robot's maximum speed) during the next step."""
        robot = self.robots[id]
        vx, vy = velocity
        speed = math.hypot(vx, vy)
        if speed > robot.max_speed:
            vx, vy = vx * robot.max_speed / speed, vy * robot.max_speed / speed
        self._commands[id] = (False, (vx, vy))

    def push(self, id: str, direction: tuple[float, float]) -> None:
        """Push with the robot's full force along `direction` during the next step."""
        norm = math.hypot(*direction)
        if norm == 0.0:
            raise ValueError("push needs a direction")
        self._commands[id] = (True, (direction[0] / norm, direction[1] / norm))

    def attach(self, robot_id: str, item_id: str, reach: float | None = None) -> None:
        """Weld `item_id` to the robot; it must lie within `reach` (default: the radius)."""
        robot, item = self.robots[robot_id], self.items[item_id]
        if robot.crashed or robot.carrying is not None or item.carrier is not None:
            raise ValueError(f"{robot_id} cannot pick up {item_id} now")
        limit = robot.radius if reach is None else reach
        if distance(self._xy(robot.body), self._xy(item.body)) > limit:
            raise ValueError(f"{item_id} is out of {robot_id}'s reach")
        item.body.position = robot.body.position
        item.body.linearVelocity = robot.body.linearVelocity
        item.joint = self.b2.CreateWeldJoint(
            bodyA=robot.body, bodyB=item.body, anchor=robot.body.position
        )
        item.friction.maxForce = 0.0
        item.carrier, robot.carrying = robot_id, item_id

    def detach(self, robot_id: str) -> str | None:
        """Put down what the robot carries, where it is; the item's id, if any."""
        robot = self.robots[robot_id]
        if robot.carrying is None:
            return None
        item = self.items[robot.carrying]
        assert item.joint is not None
        self.b2.DestroyJoint(item.joint)
        item.joint, item.carrier, robot.carrying = None, None, None
        item.friction.maxForce = item.friction_force
        return item.id

    # Faults.

    def robot_crash(self, id: str) -> None:
        """The robot stops for good and stays where it is as an obstacle."""
        robot = self.robots[id]
        self.detach(id)
        robot.crashed = True
        robot.body.linearVelocity = (0.0, 0.0)
        robot.body.type = Box2D.b2_staticBody
        self._commands.pop(id, None)
        self._static_changed()

    def trap(self, id: str, until: float) -> None:
        """The robot cannot move until simulated time `until` (it brakes whatever it is told)."""
        self.robots[id].trapped_until = until

    def trapped(self, id: str) -> bool:
        """Whether the robot is trapped now."""
        return self.time < self.robots[id].trapped_until

    # Stepping.

    def step(self) -> None:
        """Apply this step's commands (brake where none), advance physics by `dt`."""
        dt = self.dt
        for robot in self.robots.values():
            if robot.crashed:
                continue
            full, vector = self._commands.get(robot.id, (False, (0.0, 0.0)))
            if self.time < robot.trapped_until:
                full, vector = False, (0.0, 0.0)
            robot.body.ApplyForceToCenter(self._motor(robot, full, vector), True)
        pushing = [self.robots[id] for id, (full, _) in self._commands.items() if full]
        self._commands.clear()
        for diver in self.divers.values():
            self._steer(diver)
        self.b2.Step(dt, VELOCITY_ITERATIONS, POSITION_ITERATIONS)
        self.steps += 1
        for robot in pushing:
            self._cap_speed(robot)
        for robot in self.robots.values():
            if not robot.crashed:
                robot.heading = self._track(robot.id, robot.body, robot.heading)
        for diver in self.divers.values():
            diver.heading = self._track(diver.id, diver.body, diver.heading)

    def run(self, seconds: float) -> None:
        """Step for `seconds` of simulated time with no commands."""
        for _ in range(round(seconds / self.dt)):
            self.step()

    # Observing.

    def pose(self, id: str) -> Pose:
        """`(x, y, heading)` of any robot, box, item, diver or marker."""
        if id in self.robots:
            robot = self.robots[id]
            return (*self._xy(robot.body), robot.heading)
        if id in self.boxes:
            body = self.boxes[id].body
            return (*self._xy(body), float(body.angle))
        if id in self.items:
            return (*self._xy(self.items[id].body), 0.0)
        if id in self.divers:
            diver = self.divers[id]
            return (*self._xy(diver.body), diver.heading)
        if id in self.markers:
            return (*self.markers[id].pos, 0.0)
        raise KeyError(id)

    def position(self, id: str) -> Point:
        """`(x, y)` of any object."""
        x, y, _ = self.pose(id)
        return (x, y)

    def path_length(self, id: str) -> float:
        """Distance a robot or diver has travelled."""
        return self._lengths[id]

    def paths(self) -> dict[str, list[Point]]:
        """Travelled polylines of robots and divers, sampled every `path_resolution`."""
        return {id: [*points, self.position(id)] for id, points in self._paths.items()}

    def static_discs(self) -> list[tuple[Point, float]]:
        """Crashed robots, which now block the way like obstacles."""
        return [
            (self._xy(robot.body), robot.radius) for robot in self.robots.values() if robot.crashed
        ]

    # Internals.

    def _motor(
        self, robot: RobotBody, full: bool, vector: tuple[float, float]
    ) -> tuple[float, float]:
        """The force the robot's motor exerts to follow a command, at most `max_force`.

        Driving tracks the velocity (deadbeat, saturating); pushing spends the whole force
        along the direction, and only what is left on cancelling sideways drift.
        """
        body = robot.body
        mass = body.mass
        if robot.carrying is not None:
            mass += self.items[robot.carrying].body.mass
        vx, vy = body.linearVelocity
        gain = mass / self.dt
        if full:
            dx, dy = vector
            along = vx * dx + vy * dy
            thrust = robot.max_force if along < robot.max_speed else 0.0
            lateral = (-(vx - along * dx) * gain, -(vy - along * dy) * gain)
            room = math.sqrt(max(0.0, robot.max_force**2 - thrust**2))
            size = math.hypot(*lateral)
            scale = min(1.0, room / size) if size > 0.0 else 0.0
            return (thrust * dx + lateral[0] * scale, thrust * dy + lateral[1] * scale)
        fx, fy = (vector[0] - vx) * gain, (vector[1] - vy) * gain
        magnitude = math.hypot(fx, fy)
        if magnitude > robot.max_force:
            fx, fy = fx * robot.max_force / magnitude, fy * robot.max_force / magnitude
        return (fx, fy)

    @staticmethod
    def _cap_speed(robot: RobotBody) -> None:
        """A motor at full force still turns no faster than the robot's top speed."""
        vx, vy = robot.body.linearVelocity
        speed = math.hypot(vx, vy)
        if speed > robot.max_speed:
            scale = robot.max_speed / speed
            robot.body.linearVelocity = (vx * scale, vy * scale)

    def _steer(self, diver: Diver) -> None:
        """Set the diver's velocity toward the next point of its looping path."""
        if len(diver.path) == 1:
            return
        x, y = self._xy(diver.body)
        goal = diver.path[(diver.leg + 1) % len(diver.path)]
        gap = distance((x, y), goal)
        if gap <= diver.speed * self.dt:
            diver.leg = (diver.leg + 1) % len(diver.path)
            diver.body.linearVelocity = ((goal[0] - x) / self.dt, (goal[1] - y) / self.dt)
        else:
            scale = diver.speed / gap
            diver.body.linearVelocity = ((goal[0] - x) * scale, (goal[1] - y) * scale)

    def _track(self, id: str, body: Box2D.b2Body, heading: float) -> float:
        """Record the path and travelled length; the heading of the motion."""
        vx, vy = body.linearVelocity
        here = self._xy(body)
        points = self._paths[id]
        self._lengths[id] += math.hypot(vx, vy) * self.dt
        if distance(points[-1], here) >= self.path_resolution:
            points.append(here)
        return math.atan2(vy, vx) if vx * vx + vy * vy > 1e-8 else heading

    def _fresh(self, id: str) -> None:
        taken = (self.robots, self.boxes, self.items, self.markers, self.divers)
        if any(id in table for table in taken):
            raise ValueError(f"duplicate id {id!r}")

    def _static_changed(self) -> None:
        self.static_version += 1
        self.cache.clear()

    @staticmethod
    def _xy(body: Box2D.b2Body) -> Point:
        position = body.position
        return (float(position[0]), float(position[1]))


def rect_corners(x0: float, y0: float, x1: float, y1: float) -> tuple[Point, ...]:
    """Corners of the rectangle `[x0, x1] x [y0, y1]`, counter-clockwise."""
    return rect((0.5 * (x0 + x1), 0.5 * (y0 + y1)), (abs(x1 - x0), abs(y1 - y0)))


def distance(a: Point, b: Point) -> float:
    """Euclidean distance."""
    return math.hypot(a[0] - b[0], a[1] - b[1])
