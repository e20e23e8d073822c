"""The spec operators of a robot's step, on hand-made beliefs (spec/Demircf.tla, "Derived
notions"; spec/DemircfBrigade.tla `Told`): auctions (§4.6.1), coalitions (§4.7), the
recipients and args of emitted copies, the holder a row leaves."""

from __future__ import annotations

import math
from collections.abc import Iterable, Set
from dataclasses import dataclass, field

import pytest

from demircf.runtime import auction, operators
from demircf.runtime.coalition import Bookkeeping, costliest
from demircf.runtime.messages import Message
from generated.message_types import MsgType, Recipient
from generated.task_fsm import LocalTaskEvent, OwnerUpdate, TaskEffect, TaskState

TASK = 3


@dataclass
class Beliefs:
    """An `OperatorView` whose beliefs the test sets; costs by robot for TASK only."""

    me: str = "R1"
    coal: Set[str] = field(default_factory=lambda: frozenset({"R1"}))
    bids: Set[str] = frozenset()
    costs: dict[str, float] = field(default_factory=dict)
    owners: dict[int, str] = field(default_factory=dict)
    down: frozenset[str] = frozenset()
    tstate: TaskState = TaskState.AVAILABLE
    req: int = 1
    known: tuple[str, ...] = ("R1", "R2", "R3", "R4")

    def capable(self, task: int) -> bool:
        return True

    def free(self) -> bool:
        return True

    def reqno(self, task: int) -> int:
        return self.req

    def owner(self, task: int) -> str | None:
        return self.owners.get(task)

    def cost(self, robot: str, task: int) -> float:
        return self.costs.get(robot, math.inf) if task == TASK else math.inf

    def partners(self) -> frozenset[str]:
        return frozenset(self.coal) - {self.me}

    def costliest(self, robots: Set[str], task: int) -> str:
        return costliest(robots, lambda robot: self.cost(robot, task))

    def others(self) -> Iterable[str]:
        return [robot for robot in self.known if robot != self.me]

    def failed(self) -> frozenset[str]:
        return self.down

    def state(self, task: int) -> TaskState:
        return self.tstate

    def agreed(self, task: int) -> frozenset[str]:
        return frozenset()


# Costs against the order of the ids, so that no tie-break by id passes for a cost.
COSTS = {"R1": 4.0, "R2": 3.0, "R3": 2.0, "R4": 1.0}


def test_the_costliest_robot_is_by_cost_then_by_id() -> None:
    assert costliest({"R1", "R2", "R4"}, COSTS.__getitem__) == "R1"
    assert costliest({"R2", "R3", "R4"}, COSTS.__getitem__) == "R2"
    assert costliest({"R2", "R3"}, {"R2": 1.0, "R3": 1.0}.__getitem__) == "R3"


def test_an_auction_ranks_by_cost_then_id_and_has_no_leader_without_bids() -> None:
    cost = COSTS.__getitem__
    assert auction.ranked({"R1", "R2", "R3"}, cost) == ["R3", "R2", "R1"]
    assert auction.team({"R1", "R2", "R3"}, 2, cost) == {"R2", "R3"}
    assert auction.leader({"R1", "R2", "R3"}, 2, cost) == "R3"
    assert auction.leader(frozenset(), 2, cost) is None
    assert auction.outcome("R1", {"R1"}, 2, cost) is LocalTaskEvent.AUCTION_FAILED
    assert auction.outcome("R3", {"R1", "R3"}, 2, cost) is LocalTaskEvent.AUCTION_WON
    assert auction.outcome("R1", {"R1", "R3"}, 2, cost) is LocalTaskEvent.AUCTION_JOINED
    assert auction.outcome("R1", {"R1", "R3"}, 1, cost) is LocalTaskEvent.AUCTION_DELEGATED


def test_live_bids_leave_out_robots_believed_failed_but_never_the_auctioneer() -> None:
    beliefs = Beliefs(bids=frozenset({"R1", "R2", "R3"}), down=frozenset({"R1", "R3"}))
    assert operators.live_bids(beliefs) == {"R1", "R2"}
    beliefs.costs = COSTS
    assert operators.auction_leader(beliefs, TASK) == "R2"


def test_a_swap_replaces_the_costliest_partner_even_when_the_leader_costs_more() -> None:
    """Spec NewCoal/NewSynced for SwapMember: Costliest(Partners(r)), r left out."""
    book = Bookkeeping(coal=frozenset({"R1", "R2", "R3"}), synced=frozenset({"R2", "R3"}))
    after = book.after(
        {TaskEffect.SWAP_MEMBER}, "R1", "R4", frozenset(), frozenset, COSTS.__getitem__
    )
    assert after.coal == {"R1", "R3", "R4"}
    assert after.synced == {"R3"}


def test_the_holder_a_row_leaves() -> None:
    beliefs = Beliefs(owners={TASK: "R2"}, bids=frozenset({"R1", "R3"}), costs=COSTS)
    warning = Message(MsgType.WARNING, "R4", "R1", TASK, arg=frozenset({"R3"}))
    new_owner = operators.new_owner
    assert new_owner(beliefs, OwnerUpdate.KEEP, TASK, "R4", None) == "R2"
    assert new_owner(beliefs, OwnerUpdate.NONE, TASK, "R4", None) is None
    assert new_owner(beliefs, OwnerUpdate.SELF, TASK, "R4", None) == "R1"
    assert new_owner(beliefs, OwnerUpdate.SENDER, TASK, "R4", None) == "R4"
    assert new_owner(beliefs, OwnerUpdate.ARG, TASK, "R4", warning) == "R3"
    assert new_owner(beliefs, OwnerUpdate.ARG, TASK, "R4", None) is None
    assert new_owner(beliefs, OwnerUpdate.LEADER, TASK, "R4", None) == "R3"


def test_recipients_name_no_missing_robot() -> None:
    """RecipientsOf: no owner, no leader, no partner each give no recipient."""
    alone = Beliefs(costs=COSTS)
    for to in (Recipient.OWNER, Recipient.LEADER, Recipient.COSTLIEST, Recipient.MEMBERS):
        assert operators.recipients_of(alone, to, LocalTaskEvent.SELECT, TASK, "R2") == []
    assert operators.recipients_of(alone, Recipient.ALL, LocalTaskEvent.SELECT, TASK, "R1") == [
        "R2",
        "R3",
        "R4",
    ]
    assert operators.recipients_of(alone, Recipient.SENDER, LocalTaskEvent.SELECT, TASK, "R1") == []


def test_recipients_of_a_leader() -> None:
    leader = Beliefs(
        coal=frozenset({"R1", "R2", "R3", "R4"}),
        owners={TASK: "R1"},
        bids=frozenset({"R1", "R2", "R3"}),
        costs=COSTS,
        req=2,
    )
    select = LocalTaskEvent.SELECT
    recipients = operators.recipients_of
    assert recipients(leader, Recipient.COSTLIEST, select, TASK, "R2") == ["R2"]
    assert recipients(leader, Recipient.MEMBERS, select, TASK, "R2") == ["R2", "R3", "R4"]
    won = LocalTaskEvent.AUCTION_WON
    assert recipients(leader, Recipient.MEMBERS, won, TASK, "R2") == ["R2"]  # team R2, R3
    assert recipients(leader, Recipient.LEADER, won, TASK, "R2") == ["R3"]
    assert recipients(leader, Recipient.OWNER, won, TASK, "R2") == []  # r itself


def test_the_args_of_emitted_copies() -> None:
    """ArgOf(ty, r, t, o): the team, its leader, the holder warned of, the costliest
    partner, the holder executed for, the robots agreeing on ACHIEVED."""
    arg_of = operators.arg_of
    empty = Beliefs(costs=COSTS)
    assert arg_of(empty, MsgType.AWARD_COAL_MEMBER, TASK, None) == frozenset()
    assert arg_of(empty, MsgType.LEADER_INFO, TASK, None) == frozenset()
    assert arg_of(empty, MsgType.EXECUTING, TASK, None) == {"R1"}
    assert arg_of(empty, MsgType.EXECUTING, TASK, "R3") == {"R3"}
    assert arg_of(empty, MsgType.ACHIEVED, TASK, None) == {"R1"}
    assert arg_of(empty, MsgType.BID, TASK, "R3") == frozenset()
    assert arg_of(empty, MsgType.WARNING, TASK, None) == frozenset()
    held = Beliefs(owners={TASK: "R2"}, costs=COSTS, tstate=TaskState.OTHERS_INEXEC)
    assert arg_of(held, MsgType.WARNING, TASK, None) == {"R2"}
    held.tstate = TaskState.ACHIEVED
    assert arg_of(held, MsgType.WARNING, TASK, None) == frozenset()
    leader = Beliefs(
        coal=frozenset({"R1", "R2", "R3"}), bids=frozenset({"R2", "R3"}), costs=COSTS, req=2
    )
    assert arg_of(leader, MsgType.LEADER_INFO, TASK, None) == {"R2"}
    assert arg_of(leader, MsgType.AWARD_COAL_LEADER, TASK, None) == {"R2", "R3"}
    assert arg_of(leader, MsgType.AWARD_COAL_MEMBER, TASK, None) == {"R3"}


@pytest.mark.parametrize(
    ("kind", "arg", "told"),
    [
        (MsgType.ACHIEVED, {"R3"}, {"R2", "R3"}),
        (MsgType.WARNING, set(), {"R2"}),
        (MsgType.WARNING, {"R3"}, set()),
        (MsgType.AUCTION, set(), set()),
        (MsgType.EXECUTING, {"R3"}, set()),
    ],
)
def test_whom_a_copy_tells_the_receiver_to_believe_agree(
    kind: MsgType, arg: set[str], told: set[str]
) -> None:
    """DemircfBrigade `Told(m)`: an ACHIEVED, or a WARNING that names no holder."""
    msg = Message(kind, "R2", "R1", TASK, arg=frozenset(arg))
    assert operators.told(msg) == told
