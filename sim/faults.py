"""A composable fault schedule: from the scenario file and from `--fault SPEC` strings.

Each fault is a small frozen record; a `FaultSchedule` is just their tuple, and two
schedules compose with ``+``. Command-line specs read ``KIND:ARGS``:

=====================================  ==================================================
``crash:R3@40``                        R3 fails (fail-stop) at t = 40 s
``crash:R3#1``                         R3 fails right after its 1st achieved task
``trap:R2@30+20``                      R2 is stuck from t = 30 s for 20 s
``loss:0.5@10-60``                     the loss probability is 0.5 from 10 s to 60 s
``partition:R1,R2|R3@10-50``           R3 cannot talk to R1 and R2 from 10 s to 50 s
``blackout:R1@10-20``                  R1's radio is dead from 10 s to 20 s (``*``: all)
``arrive:R4@60``                       R4 of the scenario joins the team at t = 60 s
``task:VISIT@30:2.5,1.0``              the operator adds a VISIT task at (2.5, 1.0) at 30 s
``release:7@30``                       the operator releases task 7 of the mission at 30 s
=====================================  ==================================================
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any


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
class Loss:
    """The radio's loss probability is `loss` from `start` to `end`."""

    loss: float
    start: float
    end: float


@dataclass(frozen=True)
class Split:
    """The team is cut into `groups` from `start` to `end`."""

    groups: tuple[tuple[str, ...], ...]
    start: float
    end: float


@dataclass(frozen=True)
class Blackout:
    """The radios of `robots` (all when empty) are dead from `start` to `end`."""

    robots: tuple[str, ...]
    start: float
    end: float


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


Fault = Crash | Trap | Loss | Split | Blackout | Arrive | OnlineTask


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
        return [{"kind": type(f).__name__.lower(), **_fields(f)} for f in self.faults]


def _fields(fault: Fault) -> dict[str, Any]:
    return {name: getattr(fault, name) for name in fault.__dataclass_fields__}


_NUM = r"(\d+(?:\.\d*)?|\.\d+)"
_ID = r"([A-Za-z][\w-]*)"
_SPECS: dict[str, re.Pattern[str]] = {
    "crash": re.compile(rf"{_ID}(?:@{_NUM}|#(\d+))"),
    "trap": re.compile(rf"{_ID}@{_NUM}\+{_NUM}"),
    "loss": re.compile(rf"{_NUM}@{_NUM}-{_NUM}"),
    "partition": re.compile(r"([\w,|-]+)" + rf"@{_NUM}-{_NUM}"),
    "blackout": re.compile(r"(\*|[\w,-]+)" + rf"@{_NUM}-{_NUM}"),
    "arrive": re.compile(rf"{_ID}@{_NUM}"),
    "task": re.compile(rf"{_ID}@{_NUM}:(-?{_NUM}),(-?{_NUM})"),
    "release": re.compile(rf"(\d+)@{_NUM}"),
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
    g = match.groups()
    fault: Fault
    if kind == "crash":
        fault = Crash(g[0], float(g[1]) if g[1] else None, int(g[2]) if g[2] else None)
    elif kind == "trap":
        fault = Trap(g[0], float(g[1]), float(g[2]))
    elif kind == "loss":
        fault = Loss(float(g[0]), float(g[1]), float(g[2]))
    elif kind == "partition":
        groups = tuple(tuple(part.split(",")) for part in g[0].split("|"))
        fault = Split(groups, float(g[1]), float(g[2]))
    elif kind == "blackout":
        robots = () if g[0] == "*" else tuple(g[0].split(","))
        fault = Blackout(robots, float(g[1]), float(g[2]))
    elif kind == "arrive":
        fault = Arrive(g[0], float(g[1]))
    elif kind == "release":
        fault = OnlineTask(float(g[1]), task=int(g[0]))
    else:
        fault = OnlineTask(float(g[1]), type=g[0], location=(float(g[2]), float(g[4])))
    check_fault(fault)
    return fault


def fault_from_data(entry: Mapping[str, Any]) -> Fault:
    """Build a fault from a scenario file's `faults` entry (already schema-checked)."""
    kind = entry["kind"]
    fault: Fault
    if kind == "crash":
        fault = Crash(entry["robot"], entry.get("at"), entry.get("after_tasks"))
    elif kind == "trap":
        fault = Trap(entry["robot"], entry["at"], entry["duration"])
    elif kind == "loss":
        fault = Loss(entry["loss"], entry["start"], entry["end"])
    elif kind == "partition":
        groups = tuple(tuple(group) for group in entry["groups"])
        fault = Split(groups, entry["start"], entry["end"])
    elif kind == "blackout":
        fault = Blackout(tuple(entry.get("robots", ())), entry["start"], entry["end"])
    elif kind == "arrive":
        fault = Arrive(entry["robot"], entry["at"])
    else:
        fault = OnlineTask(entry["at"], task=entry["task"])
    check_fault(fault)
    return fault


def check_fault(fault: Fault) -> None:
    """Raise `FaultError` for values a pattern or a schema cannot rule out."""
    match fault:
        case Crash(at=None, after_tasks=None):
            raise FaultError("a crash needs a time (at) or a task count (after_tasks)")
        case Crash(after_tasks=int(k)) if k < 1:
            raise FaultError(f"after_tasks counts achieved tasks from 1, got {k}")
        case Loss(loss=p) if not 0.0 <= p <= 1.0:
            raise FaultError(f"loss is a probability in [0, 1], got {p}")
        case Loss(start=a, end=b) | Split(start=a, end=b) | Blackout(start=a, end=b) if b < a:
            raise FaultError(f"an interval must not end ({b}) before it starts ({a})")
        case Split(groups=groups):
            names = [robot for group in groups for robot in group]
            if len(names) != len(set(names)):
                raise FaultError("a robot is in two partition groups")
        case _:
            pass
