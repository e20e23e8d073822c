"""Bodies of the simulated world: robots, obstacles, boxes, items, markers and a diver.

Top-down physics (DESIGN.md §6): there is no gravity, so ground friction is a Box2D
friction joint from each loose body to the static ground. Its maximum force is the
Coulomb friction `mu * mass * g`; a box therefore moves only when the pushing forces
exceed it, which is what makes a heavy box need a coalition (§7.3).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import StrEnum

import Box2D

from demircf.mission.model import Point

GRAVITY = 9.81
"""Gravity (m/s²) pressing loose bodies to the ground, for their friction only."""

GROUND_FRICTION = 0.5
"""Default coefficient of ground friction of boxes and items."""


class MarkerKind(StrEnum):
    """What a point of interest is (targets of the MTRP, MCM waypoints and mines, §6.3)."""

    TARGET = "target"
    WAYPOINT = "waypoint"
    MINE_LIKE = "mine_like"
    MINE = "mine"


@dataclass
class RobotBody:
    """A robot: a disc driven by a motor of bounded speed and force."""

    id: str
    body: Box2D.b2Body
    capabilities: frozenset[str]
    radius: float
    max_speed: float
    max_force: float
    heading: float = 0.0
    crashed: bool = False
    trapped_until: float = -math.inf
    carrying: str | None = None


@dataclass
class Box:
    """A box lying on the ground with Coulomb friction `friction_force` (N)."""

    id: str
    body: Box2D.b2Body
    size: Point
    friction_force: float
    friction: Box2D.b2FrictionJoint

    @property
    def half_diagonal(self) -> float:
        """Distance from the box's centre to a corner."""
        return 0.5 * math.hypot(*self.size)


@dataclass
class Item:
    """A small object a robot with a gripper picks up; carried with a weld joint."""

    id: str
    body: Box2D.b2Body
    friction: Box2D.b2FrictionJoint
    friction_force: float
    carrier: str | None = None
    joint: Box2D.b2WeldJoint | None = None


@dataclass(frozen=True)
class Marker:
    """A point of interest without physics: a target, waypoint, mine-like object or mine."""

    id: str
    pos: Point
    kind: MarkerKind


@dataclass
class Diver:
    """A moving hostile (§6.4): a kinematic body looping along `path` at `speed`."""

    id: str
    body: Box2D.b2Body
    path: tuple[Point, ...]
    speed: float
    leg: int = 0
    heading: float = 0.0


@dataclass(frozen=True)
class Obstacle:
    """A static convex polygon."""

    vertices: tuple[Point, ...]
    body: Box2D.b2Body = field(compare=False)


def rect(center: Point, size: Point) -> tuple[Point, ...]:
    """The corners of an axis-aligned rectangle, counter-clockwise."""
    cx, cy = center
    hw, hh = 0.5 * size[0], 0.5 * size[1]
    return ((cx - hw, cy - hh), (cx + hw, cy - hh), (cx + hw, cy + hh), (cx - hw, cy + hh))


def ground_friction(
    world: Box2D.b2World, ground: Box2D.b2Body, body: Box2D.b2Body, force: float, torque: float
) -> Box2D.b2FrictionJoint:
    """A friction joint holding `body` to the ground with at most `force` and `torque`."""
    return world.CreateFrictionJoint(
        bodyA=ground,
        bodyB=body,
        localAnchorA=ground.GetLocalPoint(body.position),
        localAnchorB=(0.0, 0.0),
        maxForce=force,
        maxTorque=torque,
    )


def make_robot(
    world: Box2D.b2World,
    id: str,
    pos: Point,
    capabilities: frozenset[str],
    radius: float,
    max_speed: float,
    max_force: float,
    mass: float,
) -> RobotBody:
    """A dynamic disc of `mass`; its motor (`World.drive`/`World.push`) does the rest."""
    body = world.CreateDynamicBody(position=pos, fixedRotation=True, bullet=False)
    body.CreateCircleFixture(radius=radius, density=mass / (math.pi * radius**2), friction=0.3)
    body.userData = id
    return RobotBody(id, body, frozenset(capabilities), radius, max_speed, max_force)


def make_obstacle(world: Box2D.b2World, vertices: Sequence[Point]) -> Obstacle:
    """A static convex polygon of at most `b2_maxPolygonVertices` corners.

    Box2D would silently take the convex hull of anything else, and the planner would
    then disagree with the physics; split a concave obstacle into convex ones.
    """
    corners = tuple((float(x), float(y)) for x, y in vertices)
    if not 3 <= len(corners) <= Box2D.b2_maxPolygonVertices or not convex(corners):
        raise ValueError(f"an obstacle must be a convex polygon, not {corners}")
    body = world.CreateStaticBody(shapes=Box2D.b2PolygonShape(vertices=list(corners)))
    return Obstacle(corners, body)


def convex(corners: Sequence[Point]) -> bool:
    """Whether the polygon is strictly convex, in either orientation."""
    turns = set()
    for index, (ax, ay) in enumerate(corners):
        bx, by = corners[(index + 1) % len(corners)]
        cx, cy = corners[(index + 2) % len(corners)]
        cross = (bx - ax) * (cy - by) - (by - ay) * (cx - bx)
        if cross == 0.0:
            return False
        turns.add(cross > 0.0)
    return len(turns) == 1


def inside_convex(point: Point, outline: Sequence[Point]) -> bool:
    """Whether `point` lies strictly inside the convex polygon `outline`."""
    sides = set()
    for index, (ax, ay) in enumerate(outline):
        bx, by = outline[(index + 1) % len(outline)]
        cross = (bx - ax) * (point[1] - ay) - (by - ay) * (point[0] - ax)
        if cross == 0.0:
            return False
        sides.add(cross > 0.0)
    return len(sides) == 1


def make_box(
    world: Box2D.b2World,
    ground: Box2D.b2Body,
    id: str,
    pos: Point,
    size: Point,
    mass: float,
    mu: float,
) -> Box:
    """A dynamic rectangle held by ground friction `mu * mass * g`."""
    body = world.CreateDynamicBody(position=pos)
    body.CreatePolygonFixture(
        box=(0.5 * size[0], 0.5 * size[1]), density=mass / (size[0] * size[1]), friction=0.3
    )
    body.userData = id
    force = mu * mass * GRAVITY
    joint = ground_friction(world, ground, body, force, force * (size[0] + size[1]) / 6.0)
    return Box(id, body, (float(size[0]), float(size[1])), force, joint)


def make_item(
    world: Box2D.b2World, ground: Box2D.b2Body, id: str, pos: Point, radius: float, mass: float
) -> Item:
    """A small disc that does not block robots (a sensor fixture) and rests by friction.

    It may rotate: a weld joint between two bodies that both have fixed rotation is
    singular in Box2D and holds nothing.
    """
    body = world.CreateDynamicBody(position=pos)
    body.CreateCircleFixture(radius=radius, density=mass / (math.pi * radius**2), isSensor=True)
    body.userData = id
    force = GROUND_FRICTION * mass * GRAVITY
    return Item(id, body, ground_friction(world, ground, body, force, force * radius), force)


def make_diver(
    world: Box2D.b2World, id: str, path: Sequence[Point], speed: float, radius: float
) -> Diver:
    """A kinematic disc that robots collide with but cannot push."""
    points = tuple((float(x), float(y)) for x, y in path)
    body = world.CreateKinematicBody(position=points[0])
    body.CreateCircleFixture(radius=radius, density=1.0)
    body.userData = id
    return Diver(id, body, points, speed)
