"""The trace mapping (demircf/runtime/trace.py, docs/trace-format.md) on hand-made hooks
and lines: the behaviours mutation testing (issue 30, `make mutate`) found that the
golden traces of tests/test_trace_format.py do not exercise.

The recorder turns agent transitions into the lines `spec/TraceDemircf.tla` matches;
`annotate` marks the copies the spec's FIFO links drop (``lost``, `NetworkDropMessage`)
or keep in flight (``dup``, the spec's duplication); `header` gives the constants
`Demircf` is instantiated with.
"""

from __future__ import annotations

import json
import locale
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from demircf.mission.model import Dependency, RelInfo, Robot, Task
from demircf.runtime.hooks import ActionBegun, ActionEnded, CopySent, TaskStepped, TimerFired
from demircf.runtime.hooks import RobotStepped as RobotStep
from demircf.runtime.messages import Message
from demircf.runtime.trace import (
    TraceRecorder,
    annotate,
    header,
    read_trace,
    table_problems,
    write_trace,
)
from generated.message_types import MsgType
from generated.robot_fsm import ROBOT_TABLE
from generated.task_fsm import LocalTaskEvent, TaskState, TaskTimer

NOTHING: frozenset[str] = frozenset()


def begin(robot: str, name: str, now: float = 1.0, msg: Message | None = None) -> ActionBegun:
    return ActionBegun(name, robot, now, task=0, msg=msg)


def end(name: str) -> ActionEnded:
    return ActionEnded(name, NOTHING, NOTHING, NOTHING)


def stepped(task: int = 0) -> TaskStepped:
    return TaskStepped(
        task,
        LocalTaskEvent.SELECT,
        TaskState.AVAILABLE,
        TaskState.SELF_AUCTIONED,
        "Always",
        None,
        {"R1": 2.0},
    )


# --- the recorder (docs/trace-format.md, "Action lines") -----------------------------------


def test_a_receive_that_only_changed_the_senders_robot_model_is_a_hear_line() -> None:
    """A receive that stepped no task model but changed the robot model of its sender is
    written as a `Hear` line (TraceDemircf's `Hear`, Table 4.6 row 1)."""
    (state, event), row = next((key, row) for key, row in ROBOT_TABLE.items() if row.to != key[0])
    recorder = TraceRecorder()
    hook = recorder.hook("R1")
    beacon = Message(MsgType.MY_LOCATION, "R2", "R1", 0)
    hook(begin("R1", "RobotReceive", msg=beacon))
    hook(RobotStep("R2", event, state, row.to))
    hook(end("RobotReceive"))
    assert [line["action"] for line in recorder.lines] == ["Hear"]
    assert recorder.lines[0]["heard"] == [
        {"about": "R2", "on": str(event), "from": str(state), "to": str(row.to)}
    ]


def test_times_are_written_to_the_microsecond() -> None:
    """Every line's `t` is the robot's clock rounded to 6 decimals, so that equal runs
    give equal files whatever the float noise below a microsecond."""
    recorder = TraceRecorder()
    hook = recorder.hook("R1")
    hook(begin("R1", "RobotSelectTask", now=1.23456789))
    hook(end("RobotSelectTask"))
    recorder.crash("R2", 2.34567891)
    assert [line["t"] for line in recorder.lines] == [1.234568, 2.345679]


def test_geometry_copies_and_copies_outside_an_action_are_not_sent_copies() -> None:
    """`sent` holds the modelled copies of the action (geometry types are not in the
    spec); a copy sent outside any action (a beacon) belongs to no line."""
    recorder = TraceRecorder()
    hook = recorder.hook("R1")
    executing = Message(MsgType.EXECUTING, "R1", "R2", 0)
    hook(CopySent(executing))
    hook(begin("R1", "RobotBroadcastExecuting"))
    hook(CopySent(Message(MsgType.MY_LOCATION, "R1", "R2", 0)))
    hook(CopySent(executing))
    hook(TimerFired(0, next(iter(TaskTimer))))
    hook(end("RobotBroadcastExecuting"))
    hook(CopySent(executing))
    assert len(recorder.lines) == 1
    assert recorder.lines[0]["sent"] == [
        {"type": "EXECUTING", "src": "R1", "dst": "R2", "task": "t0", "arg": []}
    ]


def test_each_robots_steps_go_to_its_own_open_action() -> None:
    """The recorder keeps one stack of open actions per robot: a step of R1 while R2's
    action is open belongs to R1's line."""
    recorder = TraceRecorder()
    one, two = recorder.hook("R1"), recorder.hook("R2")
    one(begin("R1", "RobotSelectTask"))
    two(begin("R2", "RobotSelectTask"))
    one(stepped())
    two(end("RobotSelectTask"))
    one(end("RobotSelectTask"))
    by_robot = {line["robot"]: line for line in recorder.lines}
    assert [line["robot"] for line in recorder.lines] == ["R2", "R1"]
    assert by_robot["R2"]["steps"] == []
    assert [s["on"] for s in by_robot["R1"]["steps"]] == ["Select"]
    assert by_robot["R1"]["costs"] == {"t0": {"R1": 1}}


# --- the header (spec constants HardDeps, SoftDeps; TraceDemircf InitialModels) -----------


def test_the_header_splits_hard_and_soft_predecessors_and_names_unknown_robots() -> None:
    """`hard` and `soft` are the spec's `HardDeps` and `SoftDeps`, each task's own kind
    only; `unknown` lists per robot the robots its agent did not know at the start
    (TraceDemircf `InitialModels` starts it believing them failed)."""
    robots = [Robot(name, frozenset({"X"}), speed=1.0, start=(0.0, 0.0)) for name in "ABC"]
    deps = (Dependency.parse("H0"), Dependency.parse("S1"))
    tasks = [
        Task(0, "VISIT", frozenset({"X"}), (), 1, RelInfo()),
        Task(1, "VISIT", frozenset({"X"}), (), 1, RelInfo()),
        Task(2, "VISIT", frozenset({"X"}), deps, 1, RelInfo()),
    ]
    head = header(robots, tasks, ["X"], late=["C"], unknown={"A": ["C"], "B": ["C"]})
    assert head["hard"] == {"t0": [], "t1": [], "t2": ["t0"]}
    assert head["soft"] == {"t0": [], "t1": [], "t2": ["t1"]}
    assert head["late"] == ["C"]
    assert head["unknown"] == {"A": ["C"], "B": ["C"], "C": []}


# --- lost and duplicated copies (spec/README.md, "FIFO links") ----------------------------


def copy(dst: str, task: str, src: str = "R1", kind: str = "AUCTION") -> dict[str, Any]:
    return {"type": kind, "src": src, "dst": dst, "task": task, "arg": []}


def sends(*copies: dict[str, Any]) -> dict[str, Any]:
    return {"robot": copies[0]["src"], "action": "RobotSelectTask", "sent": list(copies)}


def receives(msg: dict[str, Any]) -> dict[str, Any]:
    return {"robot": msg["dst"], "action": "RobotReceive", "msg": msg, "sent": []}


def marks(lines: list[dict[str, Any]]) -> list[Any]:
    """Per line: its `lost` copies when it sends, its `dup` flag when it receives."""
    return [
        line["dup"] if line["action"] == "RobotReceive" else line["lost"]
        for line in annotate(lines)
    ]


def test_one_lines_copies_on_a_link_are_delivered_in_any_order() -> None:
    """The copies one line sends on one link form a bundle: taking the later one first
    loses none of them."""
    x, y = copy("R2", "t0"), copy("R2", "t1")
    assert marks([sends(x, y), receives(y), receives(x)]) == [[], False, False]


def test_a_bundle_copy_never_delivered_is_lost_once() -> None:
    """The copy of a bundle that never arrives is lost, once, on the line that sent it;
    the delivered one is not."""
    x, y = copy("R2", "t0"), copy("R2", "t1")
    assert marks([sends(x, y), receives(y)]) == [[x], False]


def test_a_copy_waiting_behind_a_later_lines_delivered_copy_is_lost() -> None:
    """FIFO links: a delivery of the second line's copy means the first line's copy on
    that link, still waiting ahead of it, was lost."""
    x, y = copy("R2", "t0"), copy("R2", "t1")
    assert marks([sends(x), sends(y), receives(y)]) == [[x], [], False]


def test_every_delivery_but_the_last_of_a_copy_sent_once_is_a_duplicate() -> None:
    """A copy delivered three times after one send stayed in flight (the spec's
    duplication) at its first and second deliveries, not at its last."""
    x = copy("R2", "t0")
    assert marks([sends(x), receives(x), receives(x), receives(x)]) == [[], True, True, False]


def test_a_delivery_of_a_copy_no_line_sent_marks_nothing() -> None:
    """A copy sent outside any spec action (no line has it in `sent`) may be delivered:
    on a link no line sent on, or after another copy's delivery, it neither makes the
    earlier delivery a duplicate nor is itself one."""
    x, stray = copy("R2", "t0"), copy("R2", "t1")
    elsewhere = copy("R1", "t2", src="R3")
    lines = [receives(elsewhere), sends(x), receives(x), receives(stray)]
    assert marks(lines) == [False, [], False, False]


def test_copies_match_by_content_whatever_the_order_of_their_keys() -> None:
    """A trace line is a JSON object: the copy a receive handled matches the copy sent
    whatever the order of its keys (lines read back from JSON, as `demircf.transport.
    merge` reads them, have their keys sorted)."""
    x = copy("R2", "t0")
    read_back = dict(sorted(x.items()))
    assert list(read_back) != list(x)
    assert marks([sends(x), receives(read_back)]) == [[], False]


def test_lines_without_copies_or_steps_are_taken_as_they_are() -> None:
    """`read_trace` requires only `robot` and `action`: `annotate` and `table_problems`
    take a line without `sent` or `steps` as one that sends and steps nothing."""
    line = {"robot": "R1", "action": "RobotCrash"}
    assert annotate([line]) == [line]
    assert table_problems([line]) == []


# --- the file (docs/trace-format.md: JSON lines) ------------------------------------------


@pytest.fixture
def ascii_locale() -> Iterator[None]:
    """The process's character type locale set to C (ASCII) for the test."""
    before = locale.setlocale(locale.LC_CTYPE)
    locale.setlocale(locale.LC_CTYPE, "C")
    try:
        yield
    finally:
        locale.setlocale(locale.LC_CTYPE, before)


@pytest.mark.usefixtures("ascii_locale")
def test_a_trace_is_read_and_written_as_utf8_whatever_the_locale(tmp_path: Path) -> None:
    """A trace file is UTF-8 JSON lines: a line with a non-ASCII name is read the same
    under an ASCII locale, and written back as ASCII escapes."""
    path = tmp_path / "trace.jsonl"
    head = {"format": "demircf-trace", "version": 1}
    line = {"robot": "Rø", "action": "RobotCrash"}
    path.write_bytes((json.dumps(head) + "\n" + json.dumps(line, ensure_ascii=False)).encode())
    assert read_trace(path) == (head, [line])
    write_trace(path, head, [line])
    assert path.read_bytes().isascii()
    assert read_trace(path) == ({**head, "untraversable": [], "link_changes": 0}, [line])
