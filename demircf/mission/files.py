"""Mission files: load and save the YAML/JSON mission format (Sariel 2007, §4.2).

The format is published as a JSON Schema (`demircf/mission/schemas/mission.schema.json`) and
documented in ``docs/mission-format.md``. Loading checks the schema first and then the
rules a schema cannot express (`demircf.mission.model.mission_problems`). Every problem is
reported in one `MissionError` whose lines read ``FILE:LINE: FIELD.PATH: problem``.

Example:
    >>> mission = load_mission("examples/missions/box_mailing.yaml")
    >>> sorted(mission.hard_predecessors(3))
    [1, 2]
"""

from __future__ import annotations

import functools
import json
import os
from collections.abc import Mapping
from dataclasses import replace
from importlib import resources
from pathlib import Path
from typing import Any, Literal

import yaml
from jsonschema import Draft202012Validator

from demircf.mission.located import (
    line_of,
    parse_json_with_lines,
    parse_yaml_with_lines,
    schema_problem,
)
from demircf.mission.model import (
    Dependency,
    DepKind,
    FieldPath,
    Mission,
    MissionError,
    Objective,
    Point,
    PrecInfo,
    Problem,
    RelInfo,
    Robot,
    Task,
    WorldBounds,
)

__all__ = [
    "Format",
    "dump_mission",
    "format_of",
    "load_mission",
    "mission_from_data",
    "mission_schema",
    "mission_to_data",
    "parse_mission",
    "save_mission",
]

Format = Literal["yaml", "json"]
"""A mission file format."""

_SUFFIXES: dict[str, Format] = {".yaml": "yaml", ".yml": "yaml", ".json": "json"}


@functools.cache
def mission_schema() -> dict[str, Any]:
    """The published JSON Schema (draft 2020-12) of the mission format."""
    text = resources.files("demircf.mission").joinpath("schemas", "mission.schema.json").read_text()
    schema: dict[str, Any] = json.loads(text)
    return schema


@functools.cache
def _validator() -> Draft202012Validator:
    schema = mission_schema()
    return Draft202012Validator(_inlined(schema, schema.get("$defs", {})))


def _inlined(node: Any, defs: Mapping[str, Any]) -> Any:
    """`node` with every ``#/$defs/...`` reference replaced by its definition (the schema
    has no recursive ones), so that validating a large mission does not resolve a
    reference per item; a definition's keywords win over those beside its ``$ref``."""
    if isinstance(node, list):
        return [_inlined(item, defs) for item in node]
    if not isinstance(node, dict):
        return node
    ref = node.get("$ref")
    if isinstance(ref, str) and ref.startswith("#/$defs/"):
        siblings = {k: _inlined(v, defs) for k, v in node.items() if k != "$ref"}
        return {**siblings, **_inlined(defs[ref.removeprefix("#/$defs/")], defs)}
    return {key: _inlined(value, defs) for key, value in node.items()}


def format_of(path: str | os.PathLike[str]) -> Format:
    """The format of a mission file by its extension (.yaml, .yml or .json)."""
    suffix = Path(path).suffix.lower()
    if suffix not in _SUFFIXES:
        raise ValueError(f"{os.fspath(path)}: unknown mission file extension {suffix!r}")
    return _SUFFIXES[suffix]


def load_mission(path: str | os.PathLike[str]) -> Mission:
    """Read and validate a mission file; raise `MissionError` naming the file on any problem."""
    source = os.fspath(path)
    try:
        fmt = format_of(path)
    except ValueError:
        message = "unknown file extension (expected .yaml, .yml or .json)"
        raise MissionError([Problem((), message)], source) from None
    try:
        text = Path(path).read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise MissionError([Problem((), "the file is not UTF-8 text")], source) from None
    except OSError as error:
        raise MissionError([Problem((), f"cannot read: {error.strerror}")], source) from None
    return parse_mission(text, fmt, source)


def parse_mission(text: str, fmt: Format, source: str = "<string>") -> Mission:
    """Validate mission text in `fmt`; `source` names it in error messages."""
    parse = parse_yaml_with_lines if fmt == "yaml" else parse_json_with_lines
    data, lines = parse(text, source)
    try:
        return mission_from_data(data)
    except MissionError as error:
        located = [
            replace(problem, line=line_of(problem.path, lines)) for problem in error.problems
        ]
        located.sort(key=lambda problem: problem.line or 0)
        raise MissionError(located, source) from None


MAX_TASKS = 5_000
"""The most tasks a mission file may hold."""

MAX_ROBOTS = 1_000
"""The most robots a mission file may hold."""

MAX_DEPENDENCIES = 50_000
"""The most dependencies, over all tasks, a mission file may hold."""


def _size_problems(data: Any) -> list[Problem]:
    """Refuse, before the schema (whose check grows with the size), a mission too large
    to validate and run in reasonable time."""
    if not isinstance(data, Mapping):
        return []
    problems = []
    for key, most in (("tasks", MAX_TASKS), ("robots", MAX_ROBOTS)):
        entries = data.get(key)
        if isinstance(entries, list) and len(entries) > most:
            problems.append(Problem((key,), f"{len(entries)} {key}, more than {most:,}"))
    tasks = data.get("tasks")
    if isinstance(tasks, list):
        deps = sum(
            len(t["deplist"])
            for t in tasks
            if isinstance(t, Mapping) and isinstance(t.get("deplist"), list)
        )
        if deps > MAX_DEPENDENCIES:
            message = f"{deps} dependencies in all, more than {MAX_DEPENDENCIES:,}"
            problems.append(Problem(("tasks",), message))
    return problems


def mission_from_data(data: Any) -> Mission:
    """Build a mission from parsed JSON/YAML data after validating it against the schema."""
    problems = _size_problems(data)
    if problems:
        raise MissionError(problems)
    problems = [schema_problem(error) for error in _validator().iter_errors(data)]
    if problems:
        raise MissionError(problems)
    return Mission(
        [_task(index, entry) for index, entry in enumerate(data["tasks"])],
        [_robot(index, entry) for index, entry in enumerate(data["robots"])],
        data.get("capabilities"),
        name=data.get("name", ""),
        description=data.get("description", ""),
        world=_world(data["world"]) if "world" in data else None,
        objective=Objective(data.get("objective", Objective.PATH)),
        bid=data.get("bid"),
        task_switching=data.get("task_switching"),
    )


def mission_to_data(mission: Mission) -> dict[str, Any]:
    """The canonical file form of a mission: plain dicts and lists, unset options left out."""
    order = {cap: index for index, cap in enumerate(mission.capabilities)}

    def caps(names: frozenset[str]) -> list[str]:
        return sorted(names, key=order.__getitem__)

    data: dict[str, Any] = {"version": 1}
    if mission.name:
        data["name"] = mission.name
    if mission.description:
        data["description"] = mission.description
    if mission.world is not None:
        data["world"] = {"width": mission.world.width, "height": mission.world.height}
    if mission.objective is not Objective.PATH:
        data["objective"] = mission.objective.value
    if mission.bid_field is not None:
        data["bid"] = mission.bid_field
    if mission.task_switching is not None:
        data["task_switching"] = mission.task_switching
    data["capabilities"] = list(mission.capabilities)
    data["robots"] = [_robot_data(robot, caps(robot.capabilities)) for robot in mission.robots]
    data["tasks"] = [_task_data(task, caps(task.reqcap)) for task in mission.tasks]
    return data


def dump_mission(mission: Mission, fmt: Format) -> str:
    """The mission as YAML or JSON text in the canonical form."""
    data = mission_to_data(mission)
    if fmt == "json":
        return json.dumps(data, indent=2, ensure_ascii=False) + "\n"
    dumped: str = yaml.safe_dump(data, sort_keys=False, default_flow_style=None, allow_unicode=True)
    return dumped


def save_mission(mission: Mission, path: str | os.PathLike[str]) -> None:
    """Write the mission to `path` in the format its extension names."""
    Path(path).write_text(dump_mission(mission, format_of(path)), encoding="utf-8")


def _number(value: Any, path: FieldPath) -> float:
    """A schema-checked number as a float; integers too large for a float are errors."""
    try:
        return float(value)
    except OverflowError:
        raise MissionError([Problem(path, f"number {value} is too large")]) from None


def _point(value: Any, path: FieldPath) -> Point:
    return (_number(value[0], (*path, 0)), _number(value[1], (*path, 1)))


def _world(entry: Mapping[str, Any]) -> WorldBounds:
    return WorldBounds(
        _number(entry["width"], ("world", "width")),
        _number(entry["height"], ("world", "height")),
    )


def _robot(index: int, entry: Mapping[str, Any]) -> Robot:
    path: FieldPath = ("robots", index)
    capacity = entry.get("capacity")
    return Robot(
        id=entry["id"],
        capabilities=frozenset(entry.get("capabilities", ())),
        speed=_number(entry["speed"], (*path, "speed")),
        start=_point(entry["start"], (*path, "start")),
        capacity=None if capacity is None else _number(capacity, (*path, "capacity")),
    )


def _task(index: int, entry: Mapping[str, Any]) -> Task:
    path: FieldPath = ("tasks", index)
    return Task(
        id=int(entry["id"]),
        type=entry["type"],
        reqcap=frozenset(entry.get("reqcap", ())),
        deplist=tuple(_dependency(dep) for dep in entry.get("deplist", ())),
        reqno=int(entry.get("reqno", 1)),
        relinfo=_relinfo(entry.get("relinfo", {}), (*path, "relinfo")),
        precinfo=_precinfo(entry.get("precinfo", {}), (*path, "precinfo")),
    )


def _dependency(entry: str | Mapping[str, Any]) -> Dependency:
    if isinstance(entry, str):
        return Dependency.parse(entry)
    return Dependency(int(entry["task"]), DepKind(entry["kind"]))


def _relinfo(entry: Mapping[str, Any], path: FieldPath) -> RelInfo:
    def point(name: str) -> Point | None:
        return _point(entry[name], (*path, name)) if name in entry else None

    area = entry.get("area", ())
    return RelInfo(
        location=point("location"),
        destination=point("destination"),
        area=tuple(_point(corner, (*path, "area", i)) for i, corner in enumerate(area)),
        object=entry.get("object"),
        reqcs=_number(entry["reqcs"], (*path, "reqcs")) if "reqcs" in entry else None,
    )


def _precinfo(entry: Mapping[str, Any], path: FieldPath) -> PrecInfo:
    def number(name: str) -> float | None:
        return _number(entry[name], (*path, name)) if name in entry else None

    return PrecInfo(
        state=entry.get("state", "available"),
        estimated_achievement_time=number("estimated_achievement_time"),
        execution_cost=number("execution_cost"),
    )


def _robot_data(robot: Robot, capabilities: list[str]) -> dict[str, Any]:
    data: dict[str, Any] = {
        "id": robot.id,
        "capabilities": capabilities,
        "speed": robot.speed,
        "start": list(robot.start),
    }
    if robot.capacity is not None:
        data["capacity"] = robot.capacity
    return data


def _task_data(task: Task, reqcap: list[str]) -> dict[str, Any]:
    data: dict[str, Any] = {
        "id": task.id,
        "type": task.type,
        "reqcap": reqcap,
        "deplist": [{"task": dep.task, "kind": dep.kind.value} for dep in task.deplist],
        "reqno": task.reqno,
    }
    info = task.relinfo
    relinfo: dict[str, Any] = {}
    if info.location is not None:
        relinfo["location"] = list(info.location)
    if info.destination is not None:
        relinfo["destination"] = list(info.destination)
    if info.area:
        relinfo["area"] = [list(corner) for corner in info.area]
    if info.object is not None:
        relinfo["object"] = info.object
    if info.reqcs is not None:
        relinfo["reqcs"] = info.reqcs
    if relinfo:
        data["relinfo"] = relinfo
    if task.precinfo != PrecInfo():
        precinfo: dict[str, Any] = {"state": task.precinfo.state}
        if task.precinfo.estimated_achievement_time is not None:
            precinfo["estimated_achievement_time"] = task.precinfo.estimated_achievement_time
        if task.precinfo.execution_cost is not None:
            precinfo["execution_cost"] = task.precinfo.execution_cost
        data["precinfo"] = precinfo
    return data
