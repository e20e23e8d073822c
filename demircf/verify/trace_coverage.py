"""Spec coverage by real runs: which actions of Demircf.tla and which rows of its
`TaskTransitions` table the recorded traces exercised.

An action is exercised by a trace line of its name (a `RobotReceive` line by each
delivered copy; `NetworkDropMessage` by a lost copy). A row is exercised by a logged
task-model step that took it: its (from, on, guard, to) is the row's key, since the
guards of one (from, on) pair are exclusive. `UNEXERCISABLE` lists the rows real runs
cannot take, each with the reason.
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from demircf.runtime.trace import NO_ROW, Line
from generated.task_fsm import TASK_TRANSITIONS

RowKey = tuple[str, str, str, str]

_NEVER_BOTH = (
    "no behaviour of the spec takes it: a robot believes a task unachievable only when the "
    "task is untraversable (RobotFindUnachievable, then UNACHIEVABLE copies), an "
    "untraversable task is never achieved (RobotAchieveTask), and only a robot that "
    "believes the task achieved sends ACHIEVED or a WARNING naming no holder (ArgOf), "
    "so neither reaches a robot that believes it unachievable (a dead row of the table)"
)

UNEXERCISABLE: dict[RowKey, str] = {
    ("unachievable", "RecvAchieved", "Always", "achieved"): _NEVER_BOTH,
    ("unachievable", "RecvWarningAchieved", "Always", "achieved"): _NEVER_BOTH,
}
"""The rows of the task table no real run can take, with the reason; `demircf coverage`
prints them apart from the rows that runs have yet to take."""

_ACTION = re.compile(r"^\\\* ACTION:[^\n]*\n(?:\\\*[^\n]*\n)*(\w+)\(", re.M)


def spec_actions(spec: Path) -> list[str]:
    """The actions Demircf.tla marks with an ``\\* ACTION:`` comment, in order."""
    return _ACTION.findall(spec.read_text(encoding="utf-8"))


def row_keys() -> list[RowKey]:
    """Every row of the generated task table, as (from, on, guard, to)."""
    return sorted((str(r.from_), str(r.on), str(r.guard), str(r.to)) for r in TASK_TRANSITIONS)


@dataclass
class TraceCoverage:
    """Counts over a set of traces."""

    actions: Counter[str]
    rows: Counter[RowKey]
    traces: int = 0

    def add(self, lines: Iterable[Line]) -> None:
        """Count the actions and rows of one trace."""
        self.traces += 1
        for line in lines:
            self.actions[line["action"]] += 1
            if line.get("lost"):
                self.actions["NetworkDropMessage"] += len(line["lost"])
            for s in line.get("steps", ()):
                if s["guard"] != NO_ROW:
                    self.rows[(s["from"], s["on"], s["guard"], s["to"])] += 1


def measure(traces: Iterable[list[Line]]) -> TraceCoverage:
    """The coverage of `traces`."""
    cover = TraceCoverage(Counter(), Counter())
    for lines in traces:
        cover.add(lines)
    return cover


def percent(hit: int, total: int) -> float:
    """`hit` of `total` as a percentage (100 for an empty total)."""
    return 100.0 * hit / total if total else 100.0
