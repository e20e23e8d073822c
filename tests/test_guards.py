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
from hypothesis import given, settings
from hypothesis import strategies as st

from demircf.runtime.guards import Guards, cheaper
from demircf.runtime.messages import Message
from generated.message_types import MsgType
from generated.task_fsm import MessageTaskEvent, TaskGuardHooks, TaskState, step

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
        return self.costs.get(robot, math.inf) if task == TASK else math.inf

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


def test_a_fellow_members_executing_is_a_teammates() -> None:
    """Teammate: an EXECUTING naming r's own leader as holder comes from a fellow member,
    though r does not know it as a partner (§4.7); a rival's is no teammate's."""
    view = View(me="R1", owners={TASK: "L"}, costs={"R1": 5.0, "R3": 1.0, "L": 2.0}, req=2)
    fellow = Message(MsgType.EXECUTING, "R3", "R1", TASK, arg=frozenset({"L"}))
    guards = Guards(view, TASK, "R3", fellow)
    assert guards.teammate() and not guards.rival_cheaper()
    result = step(TaskState.SELF_INEXEC, MessageTaskEvent.RECV_EXECUTING, guards)
    assert result.state is TaskState.SELF_INEXEC
    rival = Message(MsgType.EXECUTING, "R3", "R1", TASK, arg=frozenset({"R3"}))
    assert Guards(view, TASK, "R3", rival).rival_cheaper()


def test_a_joiner_is_compared_with_the_costliest_partner_for_this_task() -> None:
    """JoinerCheaper: the outsider beats Costliest(Partners(r), t), costs of task t."""
    view = View(
        me="R1",
        coal=frozenset({"R1", "R2", "R3"}),
        owners={TASK: "R1"},
        req=3,
        costs={"R1": 1.0, "R2": 4.0, "R3": 2.0, "J": 3.0},
    )
    assert Guards(view, TASK, "J", None).joiner_cheaper()
    view.costs["R2"] = 2.5
    assert not Guards(view, TASK, "J", None).joiner_cheaper()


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


# ---- every guard against TaskGuardHolds, on random bindings ----

ROBOTS = ("R1", "R2", "R3", "R4")


def cost(view: View, robot: str | None) -> tuple[float, str]:
    """Spec `Cost[robot][t]`, distinct as the spec assumes: ties broken by robot id."""
    assert robot is not None
    return (view.cost(robot, TASK), robot)


def spec_guards(view: View, s: str, m: Message | None) -> dict[str, bool]:
    """TaskGuardHolds(g, r, t, s, m) of spec/Demircf.tla, written out for every guard
    (a local event's m is NoMsg: no type, no arg)."""
    r, owner, coal = view.me, view.owner(TASK), frozenset(view.coal)
    arg = m.arg if m is not None else frozenset()
    holder = min(arg) if arg else None
    partners = coal - {r}
    multi = view.reqno(TASK) > 1
    can_bid = view.capable(TASK) and view.free()
    s_cheaper, r_cheaper = cost(view, s) < cost(view, r), cost(view, r) < cost(view, s)
    teammate = s in coal or (
        m is not None
        and m.type is MsgType.EXECUTING
        and holder is not None
        and owner is not None
        and holder == owner
    )
    holder_cheaper = (
        holder is not None and holder not in coal | {owner} and cost(view, holder) < cost(view, r)
    )
    should_join = multi and can_bid and holder is not None and cost(view, r) < cost(view, holder)
    joiner_cheaper = (
        owner == r
        and multi
        and s not in coal
        and bool(partners)
        and cost(view, s) < cost(view, max(partners, key=lambda x: cost(view, x)))
    )
    from_leader = s == owner and s != r
    from_member = owner == r and s in partners
    return {
        "can_bid": can_bid,
        "cannot_bid": not can_bid,
        "sender_cheaper": s_cheaper,
        "self_cheaper": r_cheaper,
        "self_keeps": multi or r_cheaper,
        "self_yields": not (multi or r_cheaper),
        "sender_keeps": multi or s_cheaper,
        "sender_yields": not (multi or s_cheaper),
        "teammate": teammate,
        "rival_cheaper": not teammate and s_cheaper,
        "rival_costlier": not teammate and r_cheaper,
        "holder_cheaper": holder_cheaper,
        "holder_costlier": not holder_cheaper,
        "free": view.free(),
        "busy": not view.free(),
        "single_robot": not multi,
        "multi_robot": multi,
        "sender_is_owner": s == owner,
        "sender_not_owner": s != owner,
        "from_leader": from_leader,
        "from_member": from_member,
        "from_outsider": not from_leader and not from_member,
        "should_join": should_join,
        "should_not_join": not should_join,
        "joiner_cheaper": joiner_cheaper,
        "joiner_not_cheaper": not joiner_cheaper,
    }


@st.composite
def bindings(draw: st.DrawFn) -> tuple[View, str, Message | None]:
    """A robot's beliefs, a sender and a message (or none, a local event)."""
    me = draw(st.sampled_from(ROBOTS))
    others = draw(st.sets(st.sampled_from(ROBOTS)))
    owner = draw(st.none() | st.sampled_from(ROBOTS))
    costs = {
        robot: draw(st.sampled_from((0.0, 1.0, 2.0, math.inf)))
        for robot in ROBOTS
        if draw(st.booleans()) or robot == me
    }
    view = View(
        me=me,
        coal=frozenset(others | {me}),
        owners={} if owner is None else {TASK: owner},
        costs=costs,
        req=draw(st.integers(1, 3)),
        is_free=draw(st.booleans()),
        caps=draw(st.booleans()),
    )
    sender = draw(st.sampled_from(ROBOTS))
    msg = None
    if draw(st.booleans()):
        kind = draw(st.sampled_from((MsgType.EXECUTING, MsgType.WARNING, MsgType.LEADER_INFO)))
        arg = draw(st.frozensets(st.sampled_from(ROBOTS), max_size=2))
        msg = Message(kind, sender, me, TASK, arg=arg)
    return view, sender, msg


@settings(max_examples=300, deadline=None, derandomize=True)
@given(bindings())
def test_every_guard_is_the_spec_guard(binding: tuple[View, str, Message | None]) -> None:
    """Each `Guards` method is its guard of TaskGuardHolds on any binding (r, t, s, m)."""
    view, sender, msg = binding
    guards = Guards(view, TASK, sender, msg)
    expected = spec_guards(view, sender, msg)
    assert {name: getattr(guards, name)() for name in expected} == expected


def test_the_spec_guards_name_every_guard_hook() -> None:
    """The reference above covers every method of the generated guard protocol."""
    hooks = {name for name in vars(TaskGuardHooks) if not name.startswith("_")}
    view = View(costs={"R1": 1.0, "R2": 2.0})
    assert set(spec_guards(view, "R2", None)) == hooks
