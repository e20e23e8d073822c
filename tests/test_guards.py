"""The task guards on a hand-made view (spec `TaskGuardHolds`, `HolderRival`, §4.4, §4.7).

Each test states one clause of a guard and checks it both on `Guards` and through the
generated `step()`, so that dropping the clause from `demircf/runtime/guards.py` changes
the row taken.
"""

from __future__ import annotations

import math
from collections.abc import Set
from dataclasses import dataclass, field

import pytest

from demircf.runtime.guards import Guards, cheaper
from demircf.runtime.messages import Message
from generated.message_types import MsgType
from generated.task_fsm import MessageTaskEvent, TaskState, step

TASK = 7


@dataclass
class View:
    """A `GuardView` whose beliefs are set by the test."""

    me: str = "R1"
    coal: Set[str] = field(default_factory=lambda: frozenset({"R1"}))
    owners: dict[int, str] = field(default_factory=dict)
    costs: dict[str, float] = field(default_factory=dict)
    req: int = 1
    is_free: bool = True
    caps: bool = True

    def capable(self, task: int) -> bool:
        return self.caps

    def free(self) -> bool:
        return self.is_free

    def reqno(self, task: int) -> int:
        return self.req

    def owner(self, task: int) -> str | None:
        return self.owners.get(task)

    def cost(self, robot: str, task: int) -> float:
        return self.costs.get(robot, math.inf)

    def partners(self) -> frozenset[str]:
        return frozenset(self.coal) - {self.me}

    def costliest(self, robots: Set[str], task: int) -> str:
        return max(robots, key=lambda robot: (self.cost(robot, task), robot))


def warning(sender: str, holder: str) -> Message:
    """A WARNING from `sender` that `holder` executes the task (RecvWarningHeld)."""
    return Message(MsgType.WARNING, sender, "R1", TASK, arg=frozenset({holder}))


def test_a_warning_naming_a_cheaper_rival_makes_the_executor_yield() -> None:
    view = View(owners={TASK: "R1"}, costs={"R1": 5.0, "R3": 1.0})
    guards = Guards(view, TASK, "R2", warning("R2", "R3"))
    assert guards.holder_cheaper() and not guards.holder_costlier()
    result = step(TaskState.SELF_INEXEC, MessageTaskEvent.RECV_WARNING_HELD, guards)
    assert result.state is TaskState.OTHERS_INEXEC


def test_a_warning_naming_a_costlier_rival_is_ignored() -> None:
    view = View(owners={TASK: "R1"}, costs={"R1": 1.0, "R3": 5.0})
    guards = Guards(view, TASK, "R2", warning("R2", "R3"))
    assert not guards.holder_cheaper()
    result = step(TaskState.SELF_INEXEC, MessageTaskEvent.RECV_WARNING_HELD, guards)
    assert result.state is TaskState.SELF_INEXEC


def test_a_member_does_not_yield_to_a_cheaper_teammate_named_by_a_warning() -> None:
    """HolderRival: a holder in coal[r] is no rival, however cheap (§4.7)."""
    view = View(
        me="R1",
        coal=frozenset({"R1", "R3"}),
        owners={TASK: "R1"},
        costs={"R1": 5.0, "R3": 1.0},
        req=2,
    )
    guards = Guards(view, TASK, "R2", warning("R2", "R3"))
    assert not guards.holder_cheaper()
    assert guards.holder_costlier()
    result = step(TaskState.SELF_INEXEC, MessageTaskEvent.RECV_WARNING_HELD, guards)
    assert result.state is TaskState.SELF_INEXEC


def test_a_robot_does_not_yield_to_its_own_leader_named_by_a_warning() -> None:
    """HolderRival: the holder owner[r][t] is no rival, even outside coal[r] (§4.7)."""
    view = View(
        me="R1",
        coal=frozenset({"R1"}),
        owners={TASK: "L"},
        costs={"R1": 5.0, "L": 1.0},
        req=2,
    )
    guards = Guards(view, TASK, "R2", warning("R2", "L"))
    assert not guards.holder_cheaper()
    result = step(TaskState.SELF_INEXEC, MessageTaskEvent.RECV_WARNING_HELD, guards)
    assert result.state is TaskState.SELF_INEXEC
    # The same holder when r owns the task itself is a rival and is cheaper.
    view.owners[TASK] = "R1"
    assert Guards(view, TASK, "R2", warning("R2", "L")).holder_cheaper()


def test_a_warning_that_the_task_is_achieved_names_no_holder() -> None:
    achieved = Message(MsgType.WARNING, "R2", "R1", TASK)
    guards = Guards(View(costs={"R1": 5.0}), TASK, "R2", achieved)
    assert not guards.holder_cheaper()
    assert not guards.should_join()
    assert Guards(View(costs={"R1": 5.0}), TASK, "R1", None).holder_costlier()


@pytest.mark.parametrize(
    ("costs", "expected"),
    [({"A": 1.0, "B": 2.0}, True), ({"A": 2.0, "B": 1.0}, False), ({"A": 1.0, "B": 1.0}, True)],
)
def test_costs_tie_break_by_robot_id(costs: dict[str, float], expected: bool) -> None:
    assert cheaper(View(costs=costs), "A", "B", TASK) is expected
    assert cheaper(View(costs=costs), "B", "A", TASK) is not expected
