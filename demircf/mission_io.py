"""Mission files: load and save the YAML/JSON mission format (Sariel 2007, §4.2).

The format is published as a JSON Schema (`demircf/schemas/mission.schema.json`) and
documented in ``docs/mission-format.md``. Loading checks the schema first and then the
rules a schema cannot express (`demircf.mission.mission_problems`). Every problem is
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
import re
from collections.abc import Mapping
from dataclasses import replace
from importlib import resources
from pathlib import Path
from typing import Any, Literal

import yaml
from jsonschema import Draft202012Validator, ValidationError
from jsonschema.exceptions import best_match

from demircf.mission import (
    Dependency,
    DepKind,
    FieldPath,
    Mission,
    MissionError,
    Point,
    PrecInfo,
    Problem,
    RelInfo,
    Robot,
    Task,
    World,
)
from demircf.objectives import BidRule, Objective

__all__ = [
    "Format",
    "MissionError",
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

# Validators whose jsonschema message says what is wrong but not what is expected; the
# failing sub-schema's description is added to their message.
_EXPLAINED = frozenset({"pattern", "minItems", "maxItems", "anyOf", "type"})


@functools.cache
def mission_schema() -> dict[str, Any]:
    """The published JSON Schema (draft 2020-12) of the mission format."""
    text = resources.files("demircf").joinpath("schemas", "mission.schema.json").read_text()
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
    data, lines = _read_yaml(text, source) if fmt == "yaml" else _read_json(text, source)
    try:
        return mission_from_data(data)
    except MissionError as error:
        located = [replace(problem, line=_line(problem.path, lines)) for problem in error.problems]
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
    problems = [_schema_problem(error) for error in _validator().iter_errors(data)]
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
        bid=BidRule(data["bid"]) if "bid" in data else None,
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
    if mission.bid is not None:
        data["bid"] = mission.bid.value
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


MAX_NODES = 1_000_000
"""The most values a document may expand to (YAML aliases included)."""

MAX_DEPTH = 64
"""The deepest nesting of lists and mappings a document may have."""


class _Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # type: ignore[misc]
    """PyYAML's safe loader (on libyaml when PyYAML has it), reading exponent floats
    without a dot (``1e12``, ``5e-2``) as numbers as YAML 1.2 and JSON do, not as
    strings as YAML 1.1 does."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


class _TooBig(Exception):
    """The document is too large or too deep to read."""


def _read_yaml(text: str, source: str) -> tuple[Any, dict[FieldPath, int]]:
    """Parse YAML keeping the line of every field; duplicate keys are errors, and so is
    a document expanding to more than `MAX_NODES` values or nesting deeper than
    `MAX_DEPTH` (an alias bomb, a runaway generator)."""
    loader = _Loader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            raise MissionError([Problem((), "the file is empty")], source)
        lines: dict[FieldPath, int] = {}
        try:
            duplicates = _walk(node, (), lines, [0])
        except _TooBig as error:
            raise MissionError([Problem((), str(error))], source) from None
        if duplicates:
            raise MissionError(duplicates, source)
        return loader.construct_document(node), lines
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        problem = Problem((), f"YAML syntax error: {error.problem or error.context}")
        raise MissionError(
            [replace(problem, line=mark.line + 1 if mark else None)], source
        ) from None
    except yaml.YAMLError as error:
        raise MissionError([Problem((), f"YAML error: {error}")], source) from None
    except RecursionError:
        message = f"the document nests deeper than {MAX_DEPTH} levels, or its aliases recurse"
        raise MissionError([Problem((), message)], source) from None
    finally:
        loader.dispose()


def _read_json(text: str, source: str) -> tuple[Any, dict[FieldPath, int]]:
    """Parse JSON; lines of fields come from reading the same text as YAML when it can."""
    repeated: list[str] = []

    def pairs(items: list[tuple[str, Any]]) -> dict[str, Any]:
        keys = [key for key, _ in items]
        repeated.extend(key for index, key in enumerate(keys) if key in keys[:index])
        return dict(items)

    try:
        data = json.loads(text, object_pairs_hook=pairs)
    except json.JSONDecodeError as error:
        problem = Problem((), f"JSON syntax error: {error.msg}", error.lineno)
        raise MissionError([problem], source) from None
    except RecursionError:
        message = f"the document nests deeper than {MAX_DEPTH} levels"
        raise MissionError([Problem((), message)], source) from None
    lines: dict[FieldPath, int] = {}
    duplicates: list[Problem] = []
    try:
        duplicates = _walk(yaml.compose(text, Loader=_Loader), (), lines, [0])
    except (yaml.YAMLError, RecursionError, _TooBig):
        lines.clear()
    if repeated:
        raise MissionError(
            duplicates or [Problem((), f"duplicate key {key!r}") for key in repeated], source
        )
    return data, lines


def _walk(
    node: yaml.Node | None, path: FieldPath, lines: dict[FieldPath, int], count: list[int]
) -> list[Problem]:
    """Record the line of every field and item under `node`; return its duplicate keys.
    `count` counts the values seen; `_TooBig` when there are too many or too deep."""
    count[0] += 1
    if count[0] > MAX_NODES:
        raise _TooBig(f"the document expands to more than {MAX_NODES} values (YAML aliases?)")
    if len(path) > MAX_DEPTH:
        raise _TooBig(f"the document nests deeper than {MAX_DEPTH} levels")
    duplicates: list[Problem] = []
    if isinstance(node, yaml.MappingNode):
        seen: set[str] = set()
        for key_node, value_node in node.value:
            key = str(key_node.value)
            line = key_node.start_mark.line + 1
            if key in seen and key_node.tag != "tag:yaml.org,2002:merge":
                duplicates.append(Problem((*path, key), f"duplicate key {key!r}", line))
            seen.add(key)
            lines.setdefault((*path, key), line)
            duplicates += _walk(value_node, (*path, key), lines, count)
    elif isinstance(node, yaml.SequenceNode):
        for index, item in enumerate(node.value):
            lines.setdefault((*path, index), item.start_mark.line + 1)
            duplicates += _walk(item, (*path, index), lines, count)
    return duplicates


def _line(path: FieldPath, lines: Mapping[FieldPath, int]) -> int | None:
    """The line of the innermost field on `path` whose line is known."""
    for length in range(len(path), 0, -1):
        if path[:length] in lines:
            return lines[path[:length]]
    return None


def _schema_problem(error: ValidationError) -> Problem:
    """Turn a jsonschema error into a problem, preferring the branch that nearly matched."""
    if error.validator == "anyOf" and error.context:
        near = [branch for branch in error.context if branch.validator != "type"]
        if near:
            return _schema_problem(best_match(near))
    message = error.message
    explain = error.validator in _EXPLAINED and error.absolute_path
    if explain and isinstance(error.schema, dict):
        description = error.schema.get("description")
        if description:
            message = f"{message}; expected: {description}"
    return Problem(tuple(error.absolute_path), message)


def _number(value: Any, path: FieldPath) -> float:
    """A schema-checked number as a float; integers too large for a float are errors."""
    try:
        return float(value)
    except OverflowError:
        raise MissionError([Problem(path, f"number {value} is too large")]) from None


def _point(value: Any, path: FieldPath) -> Point:
    return (_number(value[0], (*path, 0)), _number(value[1], (*path, 1)))


def _world(entry: Mapping[str, Any]) -> World:
    return World(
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
