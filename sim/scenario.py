"""Scenario files: a mission plus the simulated world, radio, faults and limits it runs in.

The format (YAML or JSON) is published as `sim/scenario.schema.json` and documented in
``docs/scenario-format.md``. The mission part is the mission format of
`demircf.mission_io`, inline or by a path relative to the scenario file. Loading checks
the schema, the mission and the cross-references (fault robots, withheld tasks, pushed
boxes); every problem is reported as ``FILE:LINE: FIELD.PATH: problem``.
"""

from __future__ import annotations

import functools
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from jsonschema import Draft202012Validator

from demircf.agent import Timing
from demircf.mission import FieldPath, Mission, MissionError, Problem, Robot
from demircf.mission_io import _line, _read_yaml, _schema_problem, load_mission, mission_from_data
from sim.faults import Arrive, Crash, FaultError, FaultSchedule, OnlineTask, Trap, fault_from_data
from sim.radio import RadioConfig

Point = tuple[float, float]

CONTROLLERS: Mapping[str, str] = {
    "VISIT": "goto",
    "GOTO": "goto",
    "IDENTIFY": "goto",
    "INTERCEPT": "intercept",
    "REPAIR": "goto",
    "DROP": "goto",
    "MOVE": "push",
    "PUSH": "push",
    "DELIVER": "carry",
    "PICKUP": "carry",
    "CLEAN": "cover",
    "COVER": "cover",
    "SEARCH": "spiral",
}
"""The controller of each task type unless the scenario's `controllers` says otherwise."""


class ScenarioError(MissionError):
    """An invalid scenario; its lines read ``FILE:LINE: FIELD.PATH: problem``."""


@dataclass(frozen=True)
class Body:
    """A robot's body: a disc of `radius` m, its motor force (N), mass and sensor range."""

    radius: float = 0.035
    max_force: float = 1.0
    mass: float = 1.0
    sensor_range: float = 0.3


@dataclass(frozen=True)
class BoxSpec:
    """A box to push: id, centre, size, mass (kg) and ground friction coefficient."""

    id: str
    at: Point
    size: Point
    mass: float
    mu: float = 0.5


@dataclass(frozen=True)
class Thing:
    """An item, a mine or a mine-like object at a point."""

    id: str
    at: Point
    kind: str = "item"


@dataclass(frozen=True)
class DiverSpec:
    """A hostile diver looping along `path` at `speed`; it damages robots within
    `weapon_range`, who then need a repair (§6.4)."""

    id: str
    path: tuple[Point, ...]
    speed: float
    weapon_range: float | None = None


@dataclass(frozen=True)
class DiscoveryRule:
    """Sensing an object reported as `sensed` creates an online task of `type` (§4.2)."""

    sensed: str
    type: str
    reqcap: frozenset[str] = frozenset()


@dataclass(frozen=True)
class Scenario:
    """A loaded scenario; `mission` holds every robot and task, late ones included."""

    name: str
    source: str
    mission: Mission
    description: str = ""
    obstacles: tuple[tuple[Point, ...], ...] = ()
    boxes: tuple[BoxSpec, ...] = ()
    items: tuple[Thing, ...] = ()
    mines: tuple[Thing, ...] = ()
    divers: tuple[DiverSpec, ...] = ()
    bodies: Mapping[str, Body] = field(default_factory=dict)
    radio: RadioConfig = field(default_factory=RadioConfig)
    timing: Timing = field(default_factory=Timing)
    controllers: Mapping[str, str] = field(default_factory=lambda: dict(CONTROLLERS))
    reach: Mapping[str, float] = field(default_factory=dict)
    search_deadline: float | None = None
    sensors: Mapping[str, float] = field(default_factory=dict)
    discover: tuple[DiscoveryRule, ...] = ()
    faults: FaultSchedule = field(default_factory=FaultSchedule)
    time_limit: float = 600.0
    tick: float = 0.1
    dt: float = 0.05

    @property
    def size(self) -> Point:
        """The world's width and height (the mission's world, else 5 m x 5 m)."""
        world = self.mission.world
        return (world.width, world.height) if world else (5.0, 5.0)

    def body(self, robot: str) -> Body:
        """The body of `robot`."""
        return self.bodies.get(robot, self.bodies.get("", Body()))

    def controller(self, task_type: str) -> str:
        """The controller that executes tasks of `task_type`."""
        return self.controllers.get(task_type, "goto")

    def withheld(self) -> frozenset[int]:
        """Tasks the operator releases later (`task` faults)."""
        return frozenset(f.task for f in self.faults.of(OnlineTask) if f.task is not None)

    def late(self) -> frozenset[str]:
        """Robots that join later (`arrive` faults)."""
        return frozenset(f.robot for f in self.faults.of(Arrive))

    def with_robots(self, count: int) -> Scenario:
        """The first `count` robots; more are copies of the existing ones set side by side."""
        robots = list(self.mission.robots)
        width, height = self.size
        for index in range(len(robots), count):
            model = robots[index % len(self.mission.robots)]
            shift = 0.2 * (index // len(self.mission.robots))
            x = min(max(model.start[0] + shift, 0.1), width - 0.1)
            y = min(max(model.start[1] + shift, 0.1), height - 0.1)
            robots.append(replace(model, id=f"R{index + 1}", start=(x, y)))
            while robots[-1].id in {robot.id for robot in robots[:-1]}:
                robots[-1] = replace(robots[-1], id=robots[-1].id + "x")
        return replace(self, mission=_rebuild(self.mission, robots[:count]))

    def with_loss(self, loss: float) -> Scenario:
        """The same scenario with the radio's base loss set to `loss`."""
        return replace(self, radio=replace(self.radio, loss=loss))

    def with_faults(self, more: FaultSchedule) -> Scenario:
        """The same scenario with `more` faults after its own."""
        scenario = replace(self, faults=self.faults + more)
        problems = _cross_problems(scenario)
        if problems:
            raise ScenarioError(problems, self.source)
        return scenario


def _rebuild(mission: Mission, robots: list[Robot]) -> Mission:
    return Mission(mission.tasks, robots, mission.capabilities, **mission.options())


@functools.cache
def scenario_schema() -> dict[str, Any]:
    """The published JSON Schema of the scenario format."""
    schema: dict[str, Any] = json.loads(
        (Path(__file__).parent / "scenario.schema.json").read_text(encoding="utf-8")
    )
    return schema


def load_scenario(path: str | Path) -> Scenario:
    """Read and check a scenario file; raise `ScenarioError` (or `MissionError`) on a problem."""
    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise ScenarioError([Problem((), f"cannot read: {error}")], source) from None
    try:
        data, lines = _read_yaml(text, source)
    except MissionError as error:
        raise ScenarioError(error.problems, source) from None
    try:
        return _scenario(data, source, Path(path).parent)
    except MissionError as error:
        if error.source not in (None, source):
            raise
        located = [replace(p, line=p.line or _line(p.path, lines)) for p in error.problems]
        located.sort(key=lambda problem: problem.line or 0)
        raise ScenarioError(located, source) from None


def _scenario(data: Any, source: str, folder: Path) -> Scenario:
    validator = Draft202012Validator(scenario_schema())
    problems = [_schema_problem(error) for error in validator.iter_errors(data)]
    if problems:
        raise ScenarioError(problems)
    mission = _mission(data["mission"], folder)
    world = data.get("world", {})
    faults = []
    for index, entry in enumerate(data.get("faults", [])):
        try:
            faults.append(fault_from_data(entry))
        except FaultError as error:
            raise ScenarioError([Problem(("faults", index), str(error))]) from None
    defaults = Body(**data.get("bodies", {}))
    bodies = {"": defaults}
    for robot, entry in data.get("robots", {}).items():
        bodies[robot] = replace(defaults, **entry)
    scenario = Scenario(
        name=data.get("name", mission.name or Path(source).stem),
        source=source,
        mission=mission,
        description=data.get("description", mission.description),
        obstacles=tuple(_obstacle(entry) for entry in world.get("obstacles", [])),
        boxes=tuple(
            BoxSpec(b["id"], _pt(b["at"]), _pt(b["size"]), b["mass"], b.get("mu", 0.5))
            for b in world.get("boxes", [])
        ),
        items=tuple(Thing(i["id"], _pt(i["at"])) for i in world.get("items", [])),
        mines=tuple(
            Thing(m["id"], _pt(m["at"]), m.get("kind", "mine")) for m in world.get("mines", [])
        ),
        divers=tuple(
            DiverSpec(d["id"], tuple(_pt(p) for p in d["path"]), d["speed"], d.get("weapon_range"))
            for d in world.get("divers", [])
        ),
        bodies=bodies,
        radio=_radio(data.get("radio", {})),
        timing=Timing(**data.get("timing", {})),
        controllers={**CONTROLLERS, **data.get("controllers", {})},
        reach=data.get("reach", {}),
        search_deadline=data.get("search_deadline"),
        sensors=data.get("sensors", {}),
        discover=tuple(
            DiscoveryRule(r["sensed"], r["type"], frozenset(r.get("reqcap", ())))
            for r in data.get("discover", [])
        ),
        faults=FaultSchedule(tuple(faults)),
        time_limit=data.get("time_limit", 600.0),
        tick=data.get("tick", 0.1),
        dt=data.get("dt", 0.05),
    )
    problems = _cross_problems(scenario)
    if problems:
        raise ScenarioError(problems)
    return scenario


def _mission(entry: str | Mapping[str, Any], folder: Path) -> Mission:
    if isinstance(entry, str):
        return load_mission(folder / entry)
    try:
        return mission_from_data(entry)
    except MissionError as error:
        problems = [replace(p, path=("mission", *p.path)) for p in error.problems]
        raise ScenarioError(problems) from None


def _radio(entry: Mapping[str, Any]) -> RadioConfig:
    try:
        return RadioConfig(**entry)
    except ValueError as error:
        raise ScenarioError([Problem(("radio",), str(error))]) from None


def _pt(value: Any) -> Point:
    return (float(value[0]), float(value[1]))


def _obstacle(entry: Mapping[str, Any]) -> tuple[Point, ...]:
    if "rect" in entry:
        x0, y0, x1, y1 = entry["rect"]
        return ((x0, y0), (x1, y0), (x1, y1), (x0, y1))
    return tuple(_pt(point) for point in entry["polygon"])


def _cross_problems(scenario: Scenario) -> list[Problem]:
    """What the schema cannot check: names that must refer to robots, tasks and boxes."""
    mission = scenario.mission
    robots = {robot.id for robot in mission.robots}
    tasks = {task.id for task in mission.tasks}
    problems: list[Problem] = []
    for index, fault in enumerate(scenario.faults.faults):
        path: FieldPath = ("faults", index)
        named = getattr(fault, "robot", None)
        if isinstance(fault, Crash | Trap | Arrive) and named not in robots:
            problems.append(Problem((*path, "robot"), f"no robot {named!r} in the mission"))
        for robot in _members(fault):
            if robot not in robots:
                problems.append(Problem(path, f"no robot {robot!r} in the mission"))
        if isinstance(fault, OnlineTask) and fault.task is not None and fault.task not in tasks:
            problems.append(Problem((*path, "task"), f"no task {fault.task} in the mission"))
    withheld = scenario.withheld()
    for task in mission.tasks:
        early = {dep.task for dep in task.deplist} & withheld
        if early and task.id not in withheld:
            problems.append(
                Problem(("mission",), f"task {task.id} depends on withheld task(s) {sorted(early)}")
            )
    if len(scenario.late()) >= len(robots):
        problems.append(Problem(("faults",), "every robot arrives late; none starts the mission"))
    boxes = {box.id for box in scenario.boxes}
    for task in mission.tasks:
        if scenario.controller(task.type) == "push" and task.relinfo.object not in boxes:
            message = f"task {task.id} pushes {task.relinfo.object!r}, which is no world box"
            problems.append(Problem(("world", "boxes"), message))
    if not math.isfinite(scenario.time_limit):
        problems.append(Problem(("time_limit",), "must be finite"))
    return problems


def _members(fault: object) -> list[str]:
    groups = getattr(fault, "groups", ())
    return [robot for group in groups for robot in group] + list(getattr(fault, "robots", ()))
