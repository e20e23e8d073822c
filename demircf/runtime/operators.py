"""The spec operators a robot's task-FSM step reads (spec `Demircf.tla`, "Derived notions").

Each function is one operator of `spec/Demircf.tla` (or `spec/DemircfBrigade.tla`) for
robot r, reading r's beliefs through `OperatorView`: the auction's live bids, team and
leader (§4.6.1), the recipients and args of the copies a row emits, the holder a row
leaves and the event a belief of failure raises (Table 4.5 row 1). Costs are read
lazily, only where an operator needs them, as a cost model may do work when asked.
"""

from __future__ import annotations

from collections.abc import Iterable, Set
from typing import Protocol

from demircf.runtime import auction
from demircf.runtime.guards import GuardView
from demircf.runtime.messages import Message
from generated.message_types import MsgType, Recipient
from generated.task_fsm import (
    EXECUTION_TASK_STATES,
    LocalTaskEvent,
    OwnerUpdate,
    TaskEvent,
    TaskState,
)

_CLOSING = frozenset(
    {
        LocalTaskEvent.AUCTION_WON,
        LocalTaskEvent.AUCTION_JOINED,
        LocalTaskEvent.AUCTION_DELEGATED,
    }
)


class OperatorView(GuardView, Protocol):
    """What the operators read of a robot's beliefs, besides what the guards read."""

    @property
    def bids(self) -> Set[str]:
        """Spec `bids[r]`: the bidders recorded in r's auction, itself included."""
        ...

    def others(self) -> Iterable[str]:
        """Spec `Others(r)`: the other robots r knows."""
        ...

    def failed(self) -> frozenset[str]:
        """The robots r believes failed (spec `rstate[r][q] = "failed"`)."""
        ...

    def state(self, task: int) -> TaskState:
        """Spec `tstate[r][t]`."""
        ...

    def agreed(self, task: int) -> frozenset[str]:
        """DemircfBrigade `agreed[r][t]`: robots known to believe the task achieved."""
        ...


def closing(event: TaskEvent) -> bool:
    """Spec `Closing(e)`: whether the "members" of event `e` are the team its auction chose."""
    return event in _CLOSING


def live_bids(r: OperatorView) -> frozenset[str]:
    """Spec `LiveBids(r)`: the recorded bids but those of robots believed failed."""
    failed = r.failed()
    return frozenset(x for x in r.bids if x == r.me or x not in failed)


def team(r: OperatorView, task: int) -> frozenset[str]:
    """Spec `Team(r, t)`: the reqno cheapest live bidders of r's auction."""
    return auction.team(live_bids(r), r.reqno(task), lambda x: r.cost(x, task))


def auction_leader(r: OperatorView, task: int) -> str | None:
    """Spec `AuctionLeader(r, t)`: the cheapest member of the team; None without bids."""
    return auction.leader(live_bids(r), r.reqno(task), lambda x: r.cost(x, task))


def auction_outcome(r: OperatorView, task: int) -> LocalTaskEvent:
    """Spec `AuctionOutcome(r, t)`: the local event the deadline of r's auction raises."""
    return auction.outcome(r.me, live_bids(r), r.reqno(task), lambda x: r.cost(x, task))


def new_owner(
    r: OperatorView, update: OwnerUpdate, task: int, sender: str, msg: Message | None
) -> str | None:
    """Spec `NewOwner(o, r, t, s, m)`: the holder a row leaves; None is `NoRobot`."""
    match update:
        case OwnerUpdate.KEEP:
            return r.owner(task)
        case OwnerUpdate.NONE:
            return None
        case OwnerUpdate.SELF:
            return r.me
        case OwnerUpdate.SENDER:
            return sender
        case OwnerUpdate.ARG:
            return None if msg is None else msg.holder()
        case OwnerUpdate.LEADER:
            return auction_leader(r, task)


def recipients_of(
    r: OperatorView, to: Recipient, event: TaskEvent, task: int, sender: str
) -> list[str]:
    """Spec `RecipientsOf(to, e, r, t, s)`, in robot id order."""
    me = r.me
    owner = r.owner(task)
    match to:
        case Recipient.ALL:
            found: Iterable[str] = r.others()
        case Recipient.SENDER:
            found = {sender}
        case Recipient.OWNER:
            found = set() if owner is None else {owner}
        case Recipient.LEADER:
            leader = auction_leader(r, task)
            found = set() if leader is None else {leader}
        case Recipient.MEMBERS:
            if closing(event):
                found = team(r, task) - {auction_leader(r, task)}
            elif owner == me:
                found = r.partners()
            else:
                found = set()
        case Recipient.COSTLIEST:
            partners = r.partners()
            found = {r.costliest(partners, task)} if partners else set()
    return sorted(set(found) - {me})


def arg_of(r: OperatorView, msg_type: MsgType, task: int, holder: str | None) -> frozenset[str]:
    """Spec `ArgOf(ty, r, t, o)` in a step that leaves `holder` the holder; an ACHIEVED
    names r's agreed set (DemircfBrigade)."""
    match msg_type:
        case MsgType.AWARD_COAL_LEADER:
            return team(r, task)
        case MsgType.AWARD_COAL_MEMBER:
            leader = auction_leader(r, task)
            return frozenset() if leader is None else frozenset({leader})
        case MsgType.WARNING:
            owner = r.owner(task)
            if r.state(task) is TaskState.ACHIEVED or owner is None:
                return frozenset()
            return frozenset({owner})
        case MsgType.LEADER_INFO:
            partners = r.partners()
            return frozenset({r.costliest(partners, task)}) if partners else frozenset()
        case MsgType.EXECUTING:
            return frozenset({holder or r.me})
        case MsgType.ACHIEVED:
            return r.agreed(task) | {r.me}
        case _:
            return frozenset()


def failure_event(r: OperatorView, other: str, task: int) -> LocalTaskEvent | None:
    """Spec `FailureEvent(r, q, t)`: the event r's belief that `other` failed raises for
    `task`; None for the spec's "None"."""
    owner = r.owner(task)
    if owner == other:
        return LocalTaskEvent.OWNER_FAILED
    if owner == r.me and other in r.partners() and r.state(task) in EXECUTION_TASK_STATES:
        return LocalTaskEvent.MEMBER_FAILED
    return None


def told(msg: Message) -> frozenset[str]:
    """DemircfBrigade `Told(m)`: whom an ACHIEVED, or a WARNING that the task is achieved,
    tells the receiver to believe the task achieved."""
    if msg.type is MsgType.ACHIEVED:
        return msg.arg | {msg.src}
    if msg.type is MsgType.WARNING and not msg.arg:
        return frozenset({msg.src})
    return frozenset()
