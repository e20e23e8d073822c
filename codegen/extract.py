"""From the parsed spec modules to the IR: the definitions codegen reads, and their shapes.

The inputs are the four FSM and vocabulary modules; ``Demircf.tla`` (the protocol)
steps through the same tables but is not read here.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

from codegen.errors import Loc, SpecError, SpecErrors
from codegen.ir import (
    EmitPair,
    GuardGroup,
    Messages,
    Name,
    Pairs,
    RobotFSM,
    RobotRow,
    Roles,
    SourceModule,
    Spec,
    TaskFSM,
    TaskRow,
    Timer,
    Vocabulary,
)
from codegen.tla import Evaluator, Module, Rec, SetV, Str, Tup, Value, parse_module

MODULES = ("DemircfTaskFSM", "DemircfRobotFSM", "DemircfMessages", "DemircfRoles")
TASK_ROW_FIELDS = ("from", "on", "guard", "to", "owner", "emit", "do")
ROBOT_ROW_FIELDS = ("from", "on", "to")
STATE_SET_SUFFIX = "TaskStates"
"""A constant of DemircfTaskFSM named ``<Name>TaskStates`` is a named set of task states."""

T = TypeVar("T")


class Shape(Exception):
    """A value is not of the shape codegen reads (caught per row or per definition)."""

    def __init__(self, value: Value, message: str) -> None:
        super().__init__(message)
        self.error = SpecError(value.loc, message)


def shown_path(path: Path) -> str:
    """The path as messages show it: relative to the working directory when inside it."""
    try:
        return path.resolve().relative_to(Path.cwd().resolve()).as_posix()
    except ValueError:
        return path.as_posix()


def load_modules(spec_dir: Path) -> list[Module]:
    """Parse the four input modules of ``spec_dir``."""
    modules, errors = [], []
    for name in MODULES:
        path = spec_dir / f"{name}.tla"
        if not path.is_file():
            errors.append(SpecError(Loc(shown_path(path), 1, name), "module file not found"))
            continue
        try:
            modules.append(parse_module(path, shown_path(path)))
        except SpecErrors as failure:
            errors.extend(failure.errors)
    if errors:
        raise SpecErrors(errors)
    return modules


def read_spec(spec_dir: Path) -> Spec:
    """Read the spec into the IR; SpecErrors lists every shape problem found."""
    modules = load_modules(spec_dir)
    reader = _Reader(Evaluator(modules), {module.name: module for module in modules})
    task = reader.task()
    robot = reader.robot()
    messages = reader.messages()
    roles = reader.roles()
    if reader.errors:
        raise SpecErrors(reader.errors)
    assert task and robot and messages and roles
    sources = tuple(SourceModule(m.name, m.filename, m.sha256, m.doc) for m in modules)
    return Spec(task, robot, messages, roles, sources)


def _string(value: Value) -> Name:
    if not isinstance(value, Str):
        raise Shape(value, f"expected a string, found {value.label or type(value).__name__}")
    return Name(value.text, value.loc, value.note)


def _set(value: Value) -> tuple[Value, ...]:
    if not isinstance(value, SetV):
        raise Shape(value, f"expected a set, found {value.label or type(value).__name__}")
    return value.items


def _fields(value: Value, expected: tuple[str, ...]) -> dict[str, Value]:
    if not isinstance(value, Rec):
        raise Shape(value, f"expected a record with fields {', '.join(expected)}")
    fields = dict(value.fields)
    if tuple(sorted(fields)) != tuple(sorted(expected)):
        written = ", ".join(name for name, _ in value.fields)
        raise Shape(
            value, f"row {value.label} has fields {written}; expected {', '.join(expected)}"
        )
    return fields


class _Reader:
    """Reads each definition, collecting shape errors instead of stopping at the first."""

    def __init__(self, evaluator: Evaluator, modules: dict[str, Module]) -> None:
        self.evaluator = evaluator
        self.modules = modules
        self.errors: list[SpecError] = []

    def _read(self, module: str, name: str, convert: Callable[[Value], T]) -> T | None:
        try:
            return convert(self.evaluator.value(name, self.modules[module]))
        except SpecErrors as failure:
            self.errors.extend(failure.errors)
        except Shape as shape:
            self.errors.append(shape.error)
        return None

    def _doc(self, module: str, name: str) -> tuple[str, ...]:
        definition = self.modules[module].definitions.get(name)
        return definition.doc if definition else ()

    def _loc(self, module: str, name: str) -> Loc:
        definition = self.modules[module].definitions.get(name)
        return Loc(self.modules[module].file, definition.line if definition else 1, name)

    def vocabulary(self, module: str, name: str) -> Vocabulary | None:
        members = self._read(module, name, lambda v: tuple(_string(i) for i in _set(v)))
        if members is None:
            return None
        return Vocabulary(name, self._loc(module, name), self._doc(module, name), members)

    def state_sets(self, module: str) -> tuple[Vocabulary, ...] | None:
        """The named sets of task states: every constant ``<Name>TaskStates`` of the
        module but ``TaskStates`` itself, in written order."""
        names = [
            name
            for name, definition in self.modules[module].definitions.items()
            if name.endswith(STATE_SET_SUFFIX)
            and name != STATE_SET_SUFFIX
            and not definition.params
        ]
        found = [self.vocabulary(module, name) for name in names]
        sets = tuple(vocabulary for vocabulary in found if vocabulary is not None)
        return sets if len(sets) == len(found) else None

    def name(self, module: str, name: str) -> Name | None:
        return self._read(module, name, _string)

    def pairs(self, module: str, name: str) -> Pairs | None:
        def convert(value: Value) -> tuple[tuple[Name, Name], ...]:
            if not isinstance(value, Rec):
                raise Shape(value, "expected a record [key |-> value, ...]")
            return tuple((Name(k, v.loc), _string(v)) for k, v in value.fields)

        pairs = self._read(module, name, convert)
        if pairs is None:
            return None
        return Pairs(name, self._loc(module, name), self._doc(module, name), pairs)

    def guard_groups(self) -> tuple[GuardGroup, ...] | None:
        def convert(value: Value) -> tuple[GuardGroup, ...]:
            groups = []
            for group in _set(value):
                members = tuple(_string(item) for item in _set(group))
                groups.append(GuardGroup(group.loc, group.note, members))
            return tuple(groups)

        return self._read("DemircfTaskFSM", "TaskGuardGroups", convert)

    def timers(self) -> tuple[Timer, ...] | None:
        def convert(value: Value) -> tuple[Timer, ...]:
            timers = []
            for item in _set(value):
                fields = _fields(item, ("state", "timer"))
                timers.append(Timer(_string(fields["state"]), _string(fields["timer"])))
            return tuple(timers)

        return self._read("DemircfTaskFSM", "TaskTimers", convert)

    def _rows(self, module: str, name: str, row: Callable[[Value], T]) -> tuple[T, ...] | None:
        def convert(value: Value) -> tuple[T, ...]:
            rows = []
            for item in _set(value):
                try:
                    rows.append(row(item))
                except Shape as shape:
                    self.errors.append(shape.error)
            return tuple(rows)

        return self._read(module, name, convert)

    def task(self) -> TaskFSM | None:
        m = "DemircfTaskFSM"
        parts: dict[str, Any] = {
            "states": self.vocabulary(m, "TaskStates"),
            "initial": self.name(m, "InitialTaskState"),
            "state_sets": self.state_sets(m),
            "local_events": self.vocabulary(m, "LocalTaskEvents"),
            "message_events": self.vocabulary(m, "MessageTaskEvents"),
            "events": self.vocabulary(m, "TaskEvents"),
            "msg_event": self.pairs(m, "MsgTaskEvent"),
            "guard_groups": self.guard_groups(),
            "guards": self.vocabulary(m, "TaskGuards"),
            "owner_updates": self.vocabulary(m, "OwnerUpdates"),
            "effects": self.vocabulary(m, "TaskEffects"),
            "default": self.name(m, "TaskDefault"),
            "timers": self.timers(),
            "rows": self._rows(m, "TaskTransitions", _task_row),
        }
        if any(part is None for part in parts.values()):
            return None
        return TaskFSM(
            **parts,
            guard_groups_loc=self._loc(m, "TaskGuardGroups"),
            guard_groups_doc=self._doc(m, "TaskGuardGroups"),
            timers_loc=self._loc(m, "TaskTimers"),
            timers_doc=self._doc(m, "TaskTimers"),
            rows_loc=self._loc(m, "TaskTransitions"),
        )

    def robot(self) -> RobotFSM | None:
        m = "DemircfRobotFSM"
        parts: dict[str, Any] = {
            "states": self.vocabulary(m, "RobotStates"),
            "initial": self.name(m, "InitialRobotState"),
            "events": self.vocabulary(m, "RobotEvents"),
            "msg_event": self.pairs(m, "MsgRobotEvent"),
            "default": self.name(m, "RobotDefault"),
            "rows": self._rows(m, "RobotTransitions", _robot_row),
        }
        if any(part is None for part in parts.values()):
            return None
        return RobotFSM(**parts, rows_loc=self._loc(m, "RobotTransitions"))

    def messages(self) -> Messages | None:
        m = "DemircfMessages"
        parts: dict[str, Any] = {
            "types": self.vocabulary(m, "MsgTypes"),
            "geometry": self.vocabulary(m, "GeometryMsgTypes"),
            "modelled": self.vocabulary(m, "ModelledMsgTypes"),
            "arg_meaning": self.pairs(m, "MsgArgMeaning"),
            "recipients": self.vocabulary(m, "Recipients"),
        }
        if any(part is None for part in parts.values()):
            return None
        return Messages(**parts)

    def roles(self) -> Roles | None:
        m = "DemircfRoles"
        parts: dict[str, Any] = {
            "roles": self.vocabulary(m, "Roles"),
            "exclusive": self.vocabulary(m, "ExclusiveRoles"),
            "role_of_state": self.pairs(m, "RoleOfState"),
        }
        if any(part is None for part in parts.values()):
            return None
        return Roles(**parts)


def _emit(value: Value) -> EmitPair:
    if not isinstance(value, Tup) or len(value.items) != 2:
        raise Shape(value, f"emit {value.label} is not a pair <<type, recipient>>")
    return EmitPair(_string(value.items[0]), _string(value.items[1]))


def _task_row(value: Value) -> TaskRow:
    f = _fields(value, TASK_ROW_FIELDS)
    return TaskRow(
        label=value.label,
        loc=value.loc,
        lead=value.lead,
        from_=_string(f["from"]),
        on=_string(f["on"]),
        guard=_string(f["guard"]),
        to=_string(f["to"]),
        owner=_string(f["owner"]),
        emit=tuple(_emit(item) for item in _set(f["emit"])),
        do=tuple(_string(item) for item in _set(f["do"])),
    )


def _robot_row(value: Value) -> RobotRow:
    f = _fields(value, ROBOT_ROW_FIELDS)
    return RobotRow(
        value.label, value.loc, value.lead, _string(f["from"]), _string(f["on"]), _string(f["to"])
    )
