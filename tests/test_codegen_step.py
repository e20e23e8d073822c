"""``step()`` of the generated FSMs: guards are asked, rows are taken, defaults are explicit."""

from __future__ import annotations

import shutil
import subprocess
import sys
from itertools import product
from pathlib import Path

import pytest

from demircf.cli.main import main
from generated import robot_fsm, task_fsm
from generated.message_types import MODELLED_MSG_TYPES, MsgType, Recipient
from generated.robot_fsm import RobotEvent, RobotState
from generated.task_fsm import (
    TASK_TABLE,
    TASK_TIMERS,
    TASK_TRANSITIONS,
    Emit,
    LocalTaskEvent,
    MessageTaskEvent,
    OwnerUpdate,
    TaskEffect,
    TaskGuard,
    TaskState,
    TaskTimer,
)

EVENTS = [*LocalTaskEvent, *MessageTaskEvent]
BASE = Path(__file__).resolve().parent / "fixtures" / "broken_specs" / "_base"


class Hooks:
    """Guard hooks under which exactly the named guards hold; records what step() asks."""

    def __init__(self, *holding: TaskGuard) -> None:
        self.holding = {guard.name.lower() for guard in holding}
        self.asked: list[str] = []

    def __getattr__(self, method: str):  # one method per guard of TaskGuardHooks
        if method.upper() not in TaskGuard.__members__:
            raise AttributeError(method)

        def guard() -> bool:
            self.asked.append(method)
            return method in self.holding

        return guard


def test_each_row_is_taken_when_its_guard_holds() -> None:
    for row in TASK_TRANSITIONS:
        result = task_fsm.step(row.from_, row.on, Hooks(row.guard))
        assert result.row == row
        assert (result.state, result.emit, result.owner, result.do) == (
            row.to,
            row.emit,
            row.owner,
            row.do,
        )
        assert result.timers == TASK_TIMERS.get(row.to, ())
        assert not result.ignored


def test_pairs_the_spec_leaves_out_are_ignored_without_asking_a_guard() -> None:
    missing = [(s, e) for s, e in product(TaskState, EVENTS) if (s, e) not in TASK_TABLE]
    assert missing, "the spec leaves most pairs out"
    for state, event in missing:
        hooks = Hooks(*TaskGuard)
        result = task_fsm.step(state, event, hooks)
        assert result.ignored and result.state is state
        assert (result.emit, result.owner, result.do, result.timers) == (
            (),
            OwnerUpdate.KEEP,
            frozenset(),
            (),
        )
        assert hooks.asked == []


def test_a_pair_whose_guards_all_fail_is_ignored() -> None:
    hooks = Hooks()
    result = task_fsm.step(TaskState.OTHERS_AUCTIONED, MessageTaskEvent.RECV_CONFIRM, hooks)
    assert result.ignored and result.state is TaskState.OTHERS_AUCTIONED
    assert hooks.asked == ["sender_is_owner"]


def test_guards_are_asked_in_row_order_until_one_holds() -> None:
    state, event = TaskState.AVAILABLE, MessageTaskEvent.RECV_AUCTION
    first = Hooks(TaskGuard.CAN_BID)
    assert task_fsm.step(state, event, first).emit == (Emit(MsgType.BID, Recipient.SENDER),)
    assert first.asked == ["can_bid"]
    second = Hooks(TaskGuard.CANNOT_BID)
    result = task_fsm.step(state, event, second)
    assert result.state is TaskState.OTHERS_AUCTIONED and result.emit == ()
    assert second.asked == ["can_bid", "cannot_bid"]


def test_select_opens_an_auction_with_its_deadline_and_asks_no_guard() -> None:
    hooks = Hooks()
    result = task_fsm.step(TaskState.AVAILABLE, LocalTaskEvent.SELECT, hooks)
    assert result.state is TaskState.SELF_AUCTIONED and result.owner is OwnerUpdate.SELF
    assert result.emit == (Emit(MsgType.AUCTION, Recipient.ALL),)
    assert result.do == {TaskEffect.OPEN_AUCTION}
    assert result.timers == (TaskTimer.AUCTION_DEADLINE,)
    assert hooks.asked == []


@pytest.mark.parametrize("guard", list(TaskGuard))
def test_achieved_is_absorbing_whatever_the_event_and_guards(guard: TaskGuard) -> None:
    for event in EVENTS:
        assert task_fsm.step(TaskState.ACHIEVED, event, Hooks(guard)).state is TaskState.ACHIEVED


def test_every_modelled_message_raises_a_robot_event_and_all_but_warning_a_task_event() -> None:
    assert set(robot_fsm.MSG_ROBOT_EVENT) == MODELLED_MSG_TYPES
    assert set(task_fsm.MSG_TASK_EVENT) == MODELLED_MSG_TYPES - {MsgType.WARNING}


def test_robot_rows_are_taken_and_other_pairs_keep_the_state() -> None:
    for row in robot_fsm.ROBOT_TRANSITIONS:
        assert robot_fsm.step(row.from_, row.on) == robot_fsm.RobotStep(row.to, row)
    kept = robot_fsm.step(RobotState.IDLE, RobotEvent.HEARD_OTHER)
    assert kept.kept and kept.state is RobotState.IDLE
    assert robot_fsm.step(RobotState.FAILED, RobotEvent.HEARD_OTHER).state is RobotState.IDLE
    for state, event in product(RobotState, RobotEvent):
        if (state, event) not in robot_fsm.ROBOT_TABLE:
            assert robot_fsm.step(state, event) == robot_fsm.RobotStep(state, None)


def test_an_error_default_in_the_spec_makes_step_raise(tmp_path: Path) -> None:
    spec = tmp_path / "spec"
    shutil.copytree(BASE, spec)
    for module, old, new in (
        ("DemircfTaskFSM.tla", 'TaskDefault == "ignore"', 'TaskDefault == "error"'),
        ("DemircfRobotFSM.tla", 'RobotDefault == "keep"', 'RobotDefault == "error"'),
    ):
        path = spec / module
        path.write_text(path.read_text().replace(old, new))
    assert main(["generate", "--spec", str(spec), "--out", str(tmp_path / "generated")]) == 0
    script = (
        "import pytest\n"
        "from generated import robot_fsm as r, task_fsm as t\n"
        "assert t.TASK_DEFAULT == 'error' and r.ROBOT_DEFAULT == 'error'\n"
        "with pytest.raises(t.UnhandledTaskEvent):\n"
        "    t.step(t.TaskState.DONE, t.LocalTaskEvent.START, object())\n"
        "with pytest.raises(r.UnhandledRobotEvent):\n"
        "    r.step(r.RobotState.IDLE, r.RobotEvent.HEARD)\n"
        "assert r.step(r.RobotState.IDLE, r.RobotEvent.SILENCE).state is r.RobotState.FAILED\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", script], cwd=tmp_path, capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stderr
