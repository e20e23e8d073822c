"""The guards of the task-model FSM for one binding (spec `TaskGuardHolds`).

`Guards` implements the generated `TaskGuardHooks` for robot r, task t, sender s and
message m, reading r's beliefs through the small `GuardView` protocol. Costs are compared
by `(cost, robot id)`, so that two robots never tie (the spec's `Cost` is distinct).
"""

from __future__ import annotations

from collections.abc import Set
from typing import Protocol

from demircf.runtime.messages import Message
from generated.message_types import MsgType


class GuardView(Protocol):
    """What the guards read of a robot's beliefs."""

    @property
    def me(self) -> str:
        """The robot's own id (r)."""
        ...

    @property
    def coal(self) -> Set[str]:
        """The robot's coalition, itself included (spec `coal[r]`)."""
        ...

    def capable(self, task: int) -> bool:
        """Spec `Capable(r, t)`."""
        ...

    def free(self) -> bool:
        """Spec `Free(r)`: no task in an exclusive state."""
        ...

    def reqno(self, task: int) -> int:
        """The task's reqno."""
        ...

    def owner(self, task: int) -> str | None:
        """Spec `owner[r][t]`; None is `NoRobot`."""
        ...

    def cost(self, robot: str, task: int) -> float:
        """Spec `Cost[robot][t]`, as r knows it (infinite when unknown)."""
        ...

    def partners(self) -> frozenset[str]:
        """Spec `Partners(r)`: the coalition without r."""
        ...

    def costliest(self, robots: Set[str], task: int) -> str:
        """Spec `Costliest(S, t)`."""
        ...


def cheaper(view: GuardView, a: str, b: str, task: int) -> bool:
    """Whether robot `a` is cheaper than robot `b` for `task` (ties broken by id)."""
    return (view.cost(a, task), a) < (view.cost(b, task), b)


class Guards:
    """`TaskGuardHooks` for robot `view.me`, task `task`, sender `sender`, message `msg`.

    For a local event the sender is the robot itself (or, for `OwnerFailed` and
    `MemberFailed`, the robot believed failed) and `msg` is None (spec `NoMsg`).
    """

    def __init__(self, view: GuardView, task: int, sender: str, msg: Message | None) -> None:
        self.view = view
        self.task = task
        self.sender = sender
        self.msg = msg

    def _sender_cheaper(self) -> bool:
        return cheaper(self.view, self.sender, self.view.me, self.task)

    def _self_cheaper(self) -> bool:
        return cheaper(self.view, self.view.me, self.sender, self.task)

    def _multi(self) -> bool:
        return self.view.reqno(self.task) > 1

    def _holder(self) -> str | None:
        return None if self.msg is None else self.msg.holder()

    def can_bid(self) -> bool:
        """CanBid: Capable(r, t) /\\ Free(r)."""
        return self.view.capable(self.task) and self.view.free()

    def cannot_bid(self) -> bool:
        """CannotBid: ~CanBid."""
        return not self.can_bid()

    def sender_cheaper(self) -> bool:
        """SenderCheaper: Cost[s][t] < Cost[r][t]."""
        return self._sender_cheaper()

    def self_cheaper(self) -> bool:
        """SelfCheaper: Cost[r][t] < Cost[s][t]."""
        return self._self_cheaper()

    def self_keeps(self) -> bool:
        """SelfKeeps: ReqNo[t] > 1 \\/ Cost[r][t] < Cost[s][t]."""
        return self._multi() or self._self_cheaper()

    def self_yields(self) -> bool:
        """SelfYields: ~SelfKeeps."""
        return not self.self_keeps()

    def sender_keeps(self) -> bool:
        """SenderKeeps: ReqNo[t] > 1 \\/ Cost[s][t] < Cost[r][t]."""
        return self._multi() or self._sender_cheaper()

    def sender_yields(self) -> bool:
        """SenderYields: ~SenderKeeps."""
        return not self.sender_keeps()

    def teammate(self) -> bool:
        """Teammate: spec `Teammate`, s in coal[r], or an EXECUTING whose holder is r's
        own leader (a fellow member)."""
        if self.sender in self.view.coal:
            return True
        owner = self.view.owner(self.task)
        return (
            self.msg is not None
            and self.msg.type is MsgType.EXECUTING
            and owner is not None
            and self._holder() == owner
        )

    def rival_cheaper(self) -> bool:
        """RivalCheaper: ~Teammate /\\ Cost[s][t] < Cost[r][t]."""
        return not self.teammate() and self._sender_cheaper()

    def rival_costlier(self) -> bool:
        """RivalCostlier: ~Teammate /\\ Cost[r][t] < Cost[s][t]."""
        return not self.teammate() and self._self_cheaper()

    def holder_cheaper(self) -> bool:
        """HolderCheaper: spec `HolderRival` /\\ Cost[Holder(m)][t] < Cost[r][t]."""
        holder = self._holder()
        return (
            holder is not None
            and holder not in self.view.coal
            and holder != self.view.owner(self.task)
            and cheaper(self.view, holder, self.view.me, self.task)
        )

    def holder_costlier(self) -> bool:
        """HolderCostlier: ~HolderCheaper."""
        return not self.holder_cheaper()

    def free(self) -> bool:
        """Free: Free(r)."""
        return self.view.free()

    def busy(self) -> bool:
        """Busy: ~Free(r)."""
        return not self.view.free()

    def single_robot(self) -> bool:
        """SingleRobot: ReqNo[t] = 1."""
        return not self._multi()

    def multi_robot(self) -> bool:
        """MultiRobot: ReqNo[t] > 1."""
        return self._multi()

    def sender_is_owner(self) -> bool:
        """SenderIsOwner: s = owner[r][t]."""
        return self.sender == self.view.owner(self.task)

    def sender_not_owner(self) -> bool:
        """SenderNotOwner: s # owner[r][t]."""
        return not self.sender_is_owner()

    def from_leader(self) -> bool:
        """FromLeader: s = owner[r][t] /\\ s # r."""
        return self.sender_is_owner() and self.sender != self.view.me

    def from_member(self) -> bool:
        """FromMember: owner[r][t] = r /\\ s \\in Partners(r)."""
        return self.view.owner(self.task) == self.view.me and self.sender in self.view.partners()

    def from_outsider(self) -> bool:
        """FromOutsider: neither FromLeader nor FromMember."""
        return not (self.from_leader() or self.from_member())

    def should_join(self) -> bool:
        """ShouldJoin: a free capable robot cheaper than the costliest member named by m."""
        holder = self._holder()
        return (
            self._multi()
            and self.view.capable(self.task)
            and self.view.free()
            and holder is not None
            and cheaper(self.view, self.view.me, holder, self.task)
        )

    def should_not_join(self) -> bool:
        """ShouldNotJoin: ~ShouldJoin."""
        return not self.should_join()

    def joiner_cheaper(self) -> bool:
        """JoinerCheaper: I lead t and the outsider s is cheaper than my costliest partner."""
        view = self.view
        partners = view.partners()
        return (
            view.owner(self.task) == view.me
            and self._multi()
            and self.sender not in view.coal
            and bool(partners)
            and cheaper(view, self.sender, view.costliest(partners, self.task), self.task)
        )

    def joiner_not_cheaper(self) -> bool:
        """JoinerNotCheaper: ~JoinerCheaper."""
        return not self.joiner_cheaper()
