"""A composable fault schedule: from the scenario file and from `--fault SPEC` strings.

Each fault is a small frozen record (the loss, partition and blackout windows are
`demircf.harness.windows`'s); a `FaultSchedule` is just their tuple, and two
schedules compose with ``+``. Command-line specs read ``KIND:ARGS``:

=====================================  ==================================================
``crash:R3@40``                        R3 fails (fail-stop) at t = 40 s
``crash:R3#1``                         R3 fails right after its 1st achieved task
``trap:R2@30+20``                      R2 is stuck from t = 30 s for 20 s
``loss:0.5@10-60``                     the loss probability is 0.5 from 10 s to 60 s
``partition:R1,R2|R3@10-50``           R3 cannot talk to R1 and R2 from 10 s to 50 s
``blackout:R1@10-20``                  R1's radio is dead from 10 s to 20 s (``*``: all)
``arrive:R4@60``                       R4 of the scenario joins the team at t = 60 s
``task:7@30``                          the operator adds task 7 of the mission at 30 s
``task:VISIT@30:2.5,1.0``              the operator adds a new VISIT task at (2.5, 1.0) at 30 s
=====================================  ==================================================

Every kind has one name in a scenario file (``kind:``), on the command line and in a
summary's ``faults`` block: an online task (§4.2) is a ``task`` fault, whether it adds a
task of the mission withheld until then or a new one.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from demircf.harness.windows import Blackout, LossWindow, Partition


class FaultError(ValueError):
    """A fault that cannot be read; the message says what is wrong."""


@dataclass(frozen=True)
class Crash:
    """`robot` fails at time `at`, or right after achieving its `after_tasks`-th task."""

    robot: str
    at: float | None = None
    after_tasks: int | None = None


@dataclass(frozen=True)
class Trap:
    """`robot` cannot move from `at` for `duration` seconds."""

    robot: str
    at: float
    duration: float


@dataclass(frozen=True)
class Arrive:
    """`robot` of the scenario is released into the mission at `at`."""

    robot: str
    at: float


@dataclass(frozen=True)
class OnlineTask:
    """The operator adds a task at `at` (§4.2): task `task` of the scenario's mission,
    withheld until then, or a new task of `type` at `location`."""

    at: float
    task: int | None = None
    type: str = ""
    location: tuple[float, float] | None = None


Fault = Crash | Trap | LossWindow | Partition | Blackout | Arrive | OnlineTask
"""A fault of the schedule: an event, or a fault window of `demircf.harness.windows`."""

_KINDS: dict[type, str] = {
    Crash: "crash",
    Trap: "trap",
    LossWindow: "loss",
    Partition: "partition",
    Blackout: "blackout",
    Arrive: "arrive",
    OnlineTask: "task",
}
"""Each fault's kind in `FaultSchedule.describe` (the summary's ``faults`` block)."""


@dataclass(frozen=True)
class FaultSchedule:
    """Faults in the order they were given."""

    faults: tuple[Fault, ...] = ()

    def __add__(self, other: FaultSchedule) -> FaultSchedule:
        return FaultSchedule(self.faults + other.faults)

    def of(self, kind: type[Fault]) -> list[Any]:
        """The faults of one kind."""
        return [fault for fault in self.faults if isinstance(fault, kind)]

    def describe(self) -> list[dict[str, Any]]:
        """The schedule as plain data, for summaries."""
        return [{"kind": _KINDS[type(f)], **_fields(f)} for f in self.faults]


def _fields(fault: Fault) -> dict[str, Any]:
    fields = {name: getattr(fault, name) for name in fault.__dataclass_fields__}
    if isinstance(fault, OnlineTask):  # a mission task, or a new one: only what it has
        fields = {name: value for name, value in fields.items() if value not in (None, "")}
    return fields


_NUM = r"(\d+(?:\.\d*)?|\.\d+)"
_ID = r"([A-Za-z][\w-]*)"
_SPECS: dict[str, re.Pattern[str]] = {
    "crash": re.compile(rf"{_ID}(?:@{_NUM}|#(\d+))"),
    "trap": re.compile(rf"{_ID}@{_NUM}\+{_NUM}"),
    "loss": re.compile(rf"{_NUM}@{_NUM}-{_NUM}"),
    "partition": re.compile(r"([\w,|-]+)" + rf"@{_NUM}-{_NUM}"),
    "blackout": re.compile(r"(\*|[\w,-]+)" + rf"@{_NUM}-{_NUM}"),
    "arrive": re.compile(rf"{_ID}@{_NUM}"),
    "task": re.compile(rf"(?:(\d+)@{_NUM}|{_ID}@{_NUM}:(-?{_NUM}),(-?{_NUM}))"),
}


def parse_fault(spec: str) -> Fault:
    """Read one `--fault` spec (see the module docstring)."""
    kind, _, args = spec.partition(":")
    pattern = _SPECS.get(kind)
    if pattern is None:
        raise FaultError(f"{spec!r}: unknown fault kind {kind!r} (one of {', '.join(_SPECS)})")
    match = pattern.fullmatch(args)
    if match is None:
        raise FaultError(f"{spec!r}: cannot read {kind} arguments {args!r}; see --help")
    return _checked(_from_spec, kind, match.groups())


def _from_spec(kind: str, g: tuple[str, ...]) -> Fault:
    if kind == "crash":
        return Crash(g[0], float(g[1]) if g[1] else None, int(g[2]) if g[2] else None)
    if kind == "trap":
        return Trap(g[0], float(g[1]), float(g[2]))
    if kind == "loss":
        return LossWindow(float(g[0]), float(g[1]), float(g[2]))
    if kind == "partition":
        groups = tuple(tuple(part.split(",")) for part in g[0].split("|"))
        return Partition(groups, float(g[1]), float(g[2]))
    if kind == "blackout":
        robots = () if g[0] == "*" else tuple(g[0].split(","))
        return Blackout(robots, float(g[1]), float(g[2]))
    if kind == "arrive":
        return Arrive(g[0], float(g[1]))
    if g[0] is not None:  # task:7@30, a task of the mission
        return OnlineTask(float(g[1]), task=int(g[0]))
    return OnlineTask(float(g[3]), type=g[2], location=(float(g[4]), float(g[6])))


def fault_from_data(entry: Mapping[str, Any]) -> Fault:
    """Build a fault from a scenario file's `faults` entry (already schema-checked)."""
    return _checked(_from_data, entry)


def _from_data(entry: Mapping[str, Any]) -> Fault:
    kind = entry["kind"]
    if kind == "crash":
        return Crash(entry["robot"], entry.get("at"), entry.get("after_tasks"))
    if kind == "trap":
        return Trap(entry["robot"], entry["at"], entry["duration"])
    if kind == "loss":
        return LossWindow(entry["loss"], entry["start"], entry["end"])
    if kind == "partition":
        groups = tuple(tuple(group) for group in entry["groups"])
        return Partition(groups, entry["start"], entry["end"])
    if kind == "blackout":
        return Blackout(tuple(entry.get("robots", ())), entry["start"], entry["end"])
    if kind == "arrive":
        return Arrive(entry["robot"], entry["at"])
    if "task" in entry:
        return OnlineTask(entry["at"], task=entry["task"])
    location = entry["location"]
    return OnlineTask(entry["at"], type=entry["type"], location=(location[0], location[1]))


def _checked(build: Callable[..., Fault], *args: Any) -> Fault:
    """`build(*args)`, a fault window's `ValueError` turned into a `FaultError`, checked."""
    try:
        fault = build(*args)
    except ValueError as error:
        raise FaultError(str(error)) from None
    check_fault(fault)
    return fault


def check_fault(fault: Fault) -> None:
    """Raise `FaultError` for values a pattern or a schema cannot rule out (a fault window
    checks its own when it is made)."""
    match fault:
        case Crash(at=None, after_tasks=None):
            raise FaultError("a crash needs a time (at) or a task count (after_tasks)")
        case Crash(after_tasks=int(k)) if k < 1:
            raise FaultError(f"after_tasks counts achieved tasks from 1, got {k}")
        case _:
            pass
