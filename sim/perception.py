"""What robots sense: objects within the range of each sensor capability they have.

The Naval MCM mission (§6.3) separates detection from identification: a side-scan
sonar detects mine-like contacts (30 ft in the thesis) without telling mines from
clutter, a camera identifies them (20 ft). Ranges are configurable, in world units,
and there is no occlusion. Optional Gaussian sensor and odometry noise draws on the
world's seeded RNG, so noisy runs are deterministic too.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from demircf.mission.model import Point
from sim.bodies import MarkerKind
from sim.world import Pose, World, distance

DIVER = "diver"
"""The kind a sensor reports for a hostile diver."""

CONTACT = "contact"
"""The kind a sensor that detects but does not identify reports."""


@dataclass(frozen=True)
class Sensor:
    """A sensor capability: what kinds it senses, how far, whether it identifies them."""

    capability: str
    range: float
    kinds: frozenset[str]
    identifies: bool


MINES = frozenset({MarkerKind.MINE.value, MarkerKind.MINE_LIKE.value})

DEFAULT_SENSORS: dict[str, Sensor] = {
    "SIDE_SCAN_SONAR": Sensor("SIDE_SCAN_SONAR", 30.0, MINES, identifies=False),
    "CAMERA": Sensor("CAMERA", 20.0, MINES | {MarkerKind.TARGET.value, DIVER}, identifies=True),
}


@dataclass(frozen=True)
class Detection:
    """One sensed object; `kind` is CONTACT unless the sensor identified it."""

    id: str
    kind: str
    pos: Point
    distance: float
    sensor: str

    @property
    def identified(self) -> bool:
        return self.kind != CONTACT


class RobotSensors:
    """Sensing for every robot of `world` with `sensors` and noise deviations (world units)."""

    def __init__(
        self,
        world: World,
        sensors: Mapping[str, Sensor] | None = None,
        sensor_noise: float = 0.0,
        odometry_noise: float = 0.0,
    ) -> None:
        self.world = world
        self.sensors = dict(DEFAULT_SENSORS if sensors is None else sensors)
        self.sensor_noise = sensor_noise
        self.odometry_noise = odometry_noise

    def sense(self, robot_id: str) -> list[Detection]:
        """Everything in range of the robot's sensors, by sensor then by id; none if crashed."""
        robot = self.world.robots[robot_id]
        if robot.crashed:
            return []
        here = self.world.position(robot_id)
        candidates = [(marker.id, marker.kind.value) for marker in self.world.markers.values()]
        candidates += [(diver, DIVER) for diver in self.world.divers]
        found: list[Detection] = []
        for name in sorted(robot.capabilities & self.sensors.keys()):
            sensor = self.sensors[name]
            for id, kind in candidates:
                if kind not in sensor.kinds:
                    continue
                pos = self.world.position(id)
                gap = distance(here, pos)
                if gap <= sensor.range:
                    found.append(
                        Detection(
                            id, kind if sensor.identifies else CONTACT, self._noisy(pos), gap, name
                        )
                    )
        return found

    def odometry(self, robot_id: str) -> Pose:
        """The robot's pose as its odometry believes it."""
        x, y, heading = self.world.pose(robot_id)
        if self.odometry_noise <= 0.0:
            return (x, y, heading)
        rng = self.world.rng
        sigma = self.odometry_noise
        turn = rng.gauss(0.0, sigma)
        return (x + rng.gauss(0.0, sigma), y + rng.gauss(0.0, sigma), _wrap(heading + turn))

    def _noisy(self, pos: Point) -> Point:
        if self.sensor_noise <= 0.0:
            return pos
        rng = self.world.rng
        return (
            pos[0] + rng.gauss(0.0, self.sensor_noise),
            pos[1] + rng.gauss(0.0, self.sensor_noise),
        )


def _wrap(angle: float) -> float:
    return math.atan2(math.sin(angle), math.cos(angle))
