"""Scenario files: a mission plus the simulated world, radio, faults and limits it runs in.

The format (YAML or JSON) is published as `sim/scenario.schema.json` and documented in
``docs/scenario-format.md``. The mission part is the mission format of
`demircf.mission.files`, inline or by a path relative to the scenario file. Loading checks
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

import Box2D
from jsonschema import Draft202012Validator

from demircf.mission.files import load_mission, mission_from_data
from demircf.mission.located import line_of, parse_yaml_with_lines, schema_problem
from demircf.mission.model import FieldPath, Mission, MissionError, Point, Problem, Robot
from demircf.runtime.agent import Timing
from sim.bodies import convex, inside_convex
from sim.faults import Arrive, Crash, FaultError, FaultSchedule, OnlineTask, Trap, fault_from_data
from sim.radio import RadioConfig
from sim.search_grid import interest_points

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
    """A robot's body: a disc of `radius` m, its motor force (N), mass and sensor range.

    The default 0.5 N motor is the one every small-robot scenario uses: one robot cannot
    push heavy_box.yaml's box (0.74 N of ground friction) alone, two can (§7.3)."""

    radius: float = 0.035
    max_force: float = 0.5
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
    """An item, a mine or a mine-like object at a point; an item is a disc of `radius`
    m and `mass` kg, held on the ground by friction (`sim.bodies.make_item`)."""

    id: str
    at: Point
    kind: str = "item"
    radius: float = 0.05
    mass: float = 0.1


@dataclass(frozen=True)
class DiverSpec:
    """A hostile diver looping along `path` at `speed`; it damages robots within
    `weapon_range`, at most `shots` of them (None: any), who then need a repair (§6.4)."""

    id: str
    path: tuple[Point, ...]
    speed: float
    weapon_range: float | None = None
    shots: int | None = None


@dataclass(frozen=True)
class DiscoveryRule:
    """Sensing an object reported as `sensed` creates an online task of `type` (§4.2)."""

    sensed: str
    type: str
    reqcap: frozenset[str] = frozenset()


@dataclass(frozen=True)
class McmConfig:
    """How the Naval MCM survey runs (§6.2, `sim.mcm`).

    Attributes:
        variant: ``regions``: the mission's VISIT tasks are waypoints that the UUVs cut
            into REGION tasks (Eq. 6.1, 6.2); ``waypoints``: each VISIT task is a task.
        dwell: seconds a robot surveys a contact's location to identify it (§6.2.3).
        local_search: radius of the small area around where it was deployed that a
            crawler told of no contact searches by itself, and then the rings of cells
            around it, outward (§6.3, `sim.mcm.LocalSearch`); 0 for none: such a crawler
            waits where it is.
    """

    variant: str = "waypoints"
    dwell: float = 0.0
    local_search: float = 0.0

    @property
    def regions(self) -> bool:
        """Whether the survey runs by regions."""
        return self.variant == "regions"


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
    mcm: McmConfig = field(default_factory=McmConfig)
    faults: FaultSchedule = field(default_factory=FaultSchedule)
    time_limit: float = 600.0
    tick: float = 0.1
    dt: float = 0.05
    lines: Mapping[FieldPath, int] = field(default_factory=dict, compare=False, repr=False)
    """The line of each field of the scenario file, to locate warnings (`sim.lint`)."""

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

    def search_spacing(self) -> float:
        """The grid of a split search's interest points: two sensor ranges of the default
        body, the width one pass of a robot sees (§6.4)."""
        return 2.0 * self.body("").sensor_range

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
        try:
            scenario = replace(self, mission=_rebuild(self.mission, robots[:count]))
            problems = _cross_problems(scenario)
        except MissionError as error:
            problems = list(error.problems)
        if problems:
            problems = [replace(p, message=f"with --robots {count}: {p.message}") for p in problems]
            raise ScenarioError(problems, self.source)
        return scenario

    def validate(self) -> Scenario:
        """The scenario itself, after checking what overrides may break (a time limit, a
        robot count); raises `ScenarioError`."""
        problems = _cross_problems(self)
        if problems:
            raise ScenarioError(problems, self.source)
        return self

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
        data, lines = parse_yaml_with_lines(text, source)
    except MissionError as error:
        raise ScenarioError(error.problems, source) from None
    try:
        return replace(_scenario(data, source, Path(path).parent), lines=lines)
    except MissionError as error:
        if error.source not in (None, source):
            raise
        located = [replace(p, line=p.line or line_of(p.path, lines)) for p in error.problems]
        located.sort(key=lambda problem: problem.line or 0)
        raise ScenarioError(located, source) from None


def _scenario(data: Any, source: str, folder: Path) -> Scenario:
    validator = Draft202012Validator(scenario_schema())
    problems = list(_non_finite(data, ()))
    problems += [schema_problem(error) for error in validator.iter_errors(data)]
    if problems:
        raise ScenarioError(problems)
    obstacles = data.get("world", {}).get("obstacles", [])
    problems = [
        Problem(("world", "obstacles", index), problem)
        for index, entry in enumerate(obstacles)
        if (problem := _obstacle_problem(entry))
    ]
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
        items=tuple(
            Thing(i["id"], _pt(i["at"]), "item", i.get("radius", 0.05), i.get("mass", 0.1))
            for i in world.get("items", [])
        ),
        mines=tuple(
            Thing(m["id"], _pt(m["at"]), m.get("kind", "mine")) for m in world.get("mines", [])
        ),
        divers=tuple(
            DiverSpec(
                d["id"],
                tuple(_pt(p) for p in d["path"]),
                d["speed"],
                d.get("weapon_range"),
                d.get("shots"),
            )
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
        mcm=McmConfig(**data.get("mcm", {})),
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


_INFINITE_OK: frozenset[FieldPath] = frozenset(
    {("radio", "range_m"), ("radio", "baud"), ("timing", "max_age")}
)
"""Fields where infinity means "no limit"; every other number must be finite."""


def _non_finite(data: Any, path: FieldPath) -> Any:
    """Problems for NaN and infinite numbers anywhere in `data`."""
    if isinstance(data, float) and not math.isfinite(data):
        if not (data == math.inf and path in _INFINITE_OK):
            yield Problem(path, f"must be a finite number, got {data}")
    elif isinstance(data, Mapping):
        for key, value in data.items():
            yield from _non_finite(value, (*path, str(key)))
    elif isinstance(data, list):
        for index, value in enumerate(data):
            yield from _non_finite(value, (*path, index))


def _obstacle_problem(entry: Mapping[str, Any]) -> str | None:
    """Why an obstacle entry is no simple convex polygon Box2D can take, or None."""
    if "rect" in entry:
        x0, y0, x1, y1 = entry["rect"]
        return None if x0 < x1 and y0 < y1 else "a rect is [x0, y0, x1, y1] with x0 < x1, y0 < y1"
    corners = [_pt(point) for point in entry["polygon"]]
    most = Box2D.b2_maxPolygonVertices
    if len(corners) > most:
        return f"a polygon has at most {most} corners, got {len(corners)}; split it"
    if not convex(corners) or abs(_winding(corners)) != 1:
        return "the polygon is not convex (or crosses itself, or has collinear corners); split it"
    return None


def _winding(corners: list[Point]) -> int:
    """How many times the polygon's edges turn round: ±1 for a simple polygon."""
    total = 0.0
    for index, (ax, ay) in enumerate(corners):
        bx, by = corners[(index + 1) % len(corners)]
        cx, cy = corners[(index + 2) % len(corners)]
        turn = math.atan2(by - ay, bx - ax) - math.atan2(cy - by, cx - bx)
        total += (turn + math.pi) % (2.0 * math.pi) - math.pi
    return round(total / (2.0 * math.pi))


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
    if scenario.mcm.regions and not any(
        task.type == "VISIT" and task.relinfo.location is not None for task in mission.tasks
    ):
        message = "the regions variant needs VISIT tasks with a relinfo.location (the waypoints)"
        problems.append(Problem(("mcm", "variant"), message))
    if not math.isfinite(scenario.time_limit):
        problems.append(Problem(("time_limit",), "must be finite"))
    problems += _limit_problems(scenario)
    problems += _body_problems(scenario)
    problems += _placement_problems(scenario)
    problems += _controller_problems(scenario)
    return problems


MAX_STEPS = 2_000_000
"""The most physics steps (time_limit / dt) one run may take."""

MAX_BODIES = 2_000
"""The most bodies (robots, boxes, items, mines, divers) a world may hold."""

MAX_ROBOTS = 50
"""The most robots a simulated run may have: every tick each agent runs and every
broadcast reaches every robot, so the work grows with the square of the team (about
20 s of wall time for 20 simulated seconds of 30 robots)."""

MAX_PAIRS = 50_000
"""The most robot x task pairs a simulated run may have (each agent weighs every task)."""


def _limit_problems(scenario: Scenario) -> list[Problem]:
    """Ticks and steps: dt no longer than the tick, and a bounded number of steps."""
    problems = []
    if scenario.dt > scenario.tick:
        problems.append(Problem(("dt",), f"dt {scenario.dt} exceeds the tick {scenario.tick}"))
    if scenario.time_limit <= 0:
        problems.append(Problem(("time_limit",), "must be > 0"))
    robots, tasks = len(scenario.mission.robots), len(scenario.mission.tasks)
    if robots > MAX_ROBOTS:
        message = (
            f"{robots} robots, more than the {MAX_ROBOTS} the simulator runs in reasonable time"
        )
        problems.append(Problem(("mission", "robots"), message))
    elif robots * tasks > MAX_PAIRS:
        message = (
            f"{robots} robots x {tasks} tasks = {robots * tasks:,} pairs, more than {MAX_PAIRS:,}"
        )
        problems.append(Problem(("mission", "tasks"), message))
    steps = scenario.time_limit / scenario.dt
    if steps > MAX_STEPS:
        problems.append(
            Problem(
                ("dt",),
                f"time_limit / dt = {steps:.3g} physics steps, more than {MAX_STEPS:,}: "
                "raise dt or lower the time limit",
            )
        )
    return problems


def _body_problems(scenario: Scenario) -> list[Problem]:
    """Unique body ids; robots that fit in the world, outside the obstacles."""
    problems: list[Problem] = []
    width, height = scenario.size
    named: dict[str, str] = {}
    groups = [
        ("robots", [robot.id for robot in scenario.mission.robots]),
        ("world.boxes", [box.id for box in scenario.boxes]),
        ("world.items", [item.id for item in scenario.items]),
        ("world.mines", [mine.id for mine in scenario.mines]),
        ("world.divers", [diver.id for diver in scenario.divers]),
    ]
    for group, ids in groups:
        for name in ids:
            if name in named:
                where = ("world",) if group.startswith("world") else ("mission",)
                message = f"duplicate body id {name!r} (in {named[name]} and {group})"
                problems.append(Problem(where, message))
            named.setdefault(name, group)
    if len(named) > MAX_BODIES:
        problems.append(Problem((), f"{len(named)} bodies, more than {MAX_BODIES}"))
    for index, robot in enumerate(scenario.mission.robots):
        path: FieldPath = ("mission", "robots", index, "start")
        radius = scenario.body(robot.id).radius
        x, y = robot.start
        if not (radius <= x <= width - radius and radius <= y <= height - radius):
            message = (
                f"robot {robot.id} (radius {radius:g}) at {list(robot.start)} does not fit "
                f"in the {width:g} x {height:g} world"
            )
            problems.append(Problem(path, message))
        for k, outline in enumerate(scenario.obstacles):
            if inside_convex(robot.start, outline):
                message = f"robot {robot.id} starts inside world.obstacles[{k}]"
                problems.append(Problem(path, message))
    return problems


def _placement_problems(scenario: Scenario) -> list[Problem]:
    """Loose bodies outside the walls of the world, and boxes pushed to where no box can
    be (outside the world, into an obstacle): a push there is never achieved nor found
    unachievable (its pushers stall, give it up and take it again), so the run could
    only end at its time limit."""
    problems: list[Problem] = []
    width, height = scenario.size
    for index, box in enumerate(scenario.boxes):
        (x, y), (w, h) = box.at, box.size
        if not (w / 2 <= x <= width - w / 2 and h / 2 <= y <= height - h / 2):
            message = (
                f"box {box.id} ({w:g} x {h:g}) at {list(box.at)} does not lie inside the "
                f"{width:g} x {height:g} world"
            )
            problems.append(Problem(("world", "boxes", index, "at"), message))
    for group, things in (("items", scenario.items), ("mines", scenario.mines)):
        for index, thing in enumerate(things):
            x, y = thing.at
            if not (0.0 <= x <= width and 0.0 <= y <= height):
                message = (
                    f"{thing.id} at {list(thing.at)} lies outside the {width:g} x {height:g} world"
                )
                problems.append(Problem(("world", group, index, "at"), message))
    for index, task in enumerate(scenario.mission.tasks):
        goal = task.relinfo.destination
        if scenario.controller(task.type) != "push" or goal is None:
            continue
        path: FieldPath = ("mission", "tasks", index, "relinfo", "destination")
        if not (0.0 < goal[0] < width and 0.0 < goal[1] < height):
            message = f"task {task.id} pushes its box to {list(goal)}, outside the world"
            problems.append(Problem(path, message))
        for k, outline in enumerate(scenario.obstacles):
            if inside_convex(goal, outline):
                message = (
                    f"task {task.id} pushes its box to {list(goal)}, inside "
                    f"world.obstacles[{k}]: it can never get there"
                )
                problems.append(Problem(path, message))
    return problems


def _controller_problems(scenario: Scenario) -> list[Problem]:
    """Tasks whose controller lacks what it works on (an item, a diver, an area, a
    location), and online tasks outside the world or of a type a point cannot make."""
    problems: list[Problem] = []
    items = {item.id for item in scenario.items}
    divers = {diver.id for diver in scenario.divers}
    for index, task in enumerate(scenario.mission.tasks):
        path: FieldPath = ("mission", "tasks", index, "relinfo")
        info, kind = task.relinfo, scenario.controller(task.type)
        if kind == "carry" and info.object not in items:
            message = (
                f"task {task.id} ({task.type}) carries {info.object!r}, which is no world item"
            )
            problems.append(Problem((*path, "object"), message))
        elif kind == "intercept" and info.object not in divers:
            message = f"task {task.id} ({task.type}) chases {info.object!r}, which is no diver"
            problems.append(Problem((*path, "object"), message))
        elif kind in ("cover", "search") and not info.area:
            problems.append(Problem(path, f"task {task.id} ({task.type}) needs an area"))
        elif kind == "search" and not interest_points(info.area, scenario.search_spacing()):
            message = (
                f"task {task.id} ({task.type}): the area holds no interest point of the "
                f"{scenario.search_spacing():g} grid (two sensor ranges of bodies.sensor_range)"
            )
            problems.append(Problem((*path, "area"), message))
        elif kind == "spiral" and info.location is None:
            problems.append(Problem(path, f"task {task.id} ({task.type}) needs a location"))
    problems += _instance_search_problems(scenario)
    for index, rule in enumerate(scenario.discover):
        if not any(rule.reqcap <= robot.capabilities for robot in scenario.mission.robots):
            caps = ", ".join(sorted(rule.reqcap))
            message = f"no robot has {caps} for the {rule.type} tasks this rule makes"
            problems.append(Problem(("discover", index, "reqcap"), message))
    world = scenario.mission.world
    for index, fault in enumerate(scenario.faults.faults):
        if not isinstance(fault, OnlineTask) or fault.location is None:
            continue
        path = ("faults", index)
        if world is not None and not world.contains(fault.location):
            message = f"the online task's location {list(fault.location)} is outside the world"
            problems.append(Problem(path, message))
        if scenario.controller(fault.type) not in ("goto", "spiral"):
            message = f"an online {fault.type} task needs more than a location"
            problems.append(Problem(path, message))
    return problems


def _instance_search_problems(scenario: Scenario) -> list[Problem]:
    """A search task of reqno 1 is auctioned as instance tasks cut like the survey's
    regions (§6.4, `sim.search.SearchTeam.by_instances`): one such task per mission, and
    none beside ``mcm: {variant: regions}``, whose regions the same machinery cuts."""
    problems: list[Problem] = []
    tasks = [
        (index, task)
        for index, task in enumerate(scenario.mission.tasks)
        if scenario.controller(task.type) == "search" and task.reqno == 1
    ]
    for index, task in tasks[1:]:
        first = tasks[0][1].id
        message = (
            f"task {task.id} ({task.type}): a mission splits one search task of reqno 1 "
            f"into instances, and task {first} is already one"
        )
        problems.append(Problem(("mission", "tasks", index, "reqno"), message))
    if tasks and scenario.mcm.regions:
        index, task = tasks[0]
        message = (
            f"task {task.id} ({task.type}): a search task of reqno 1 is split into "
            "instances like the survey's regions, which mcm: {variant: regions} cuts already"
        )
        problems.append(Problem(("mission", "tasks", index, "reqno"), message))
    return problems


def _members(fault: object) -> list[str]:
    groups = getattr(fault, "groups", ())
    return [robot for group in groups for robot in group] + list(getattr(fault, "robots", ()))
