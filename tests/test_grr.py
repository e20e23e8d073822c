"""GRR for conflicting auctions of different tasks (thesis §7.2.3; spec `RobotYieldAuction`).

An auctioneer that receives an AUCTION for another task it is capable of, with a greater
reqno than its own task's, withdraws its own auction (local event `Preempted`: CANCEL_AUCTION
to all, `CloseAuction`) and then handles the AUCTION as a free robot, so it bids.
"""

from __future__ import annotations

import math

from demircf.mission.model import Mission, Robot, Task
from demircf.runtime.agent import RobotAgent, Timing
from demircf.runtime.messages import Message
from generated.message_types import MsgType
from generated.task_fsm import LocalTaskEvent, TaskState

S = TaskState
TIMING = Timing(auction_deadline=2.0, holder_timeout=10.0, silence=20.0, retry=100.0)


def team(
    caps: dict[str, str],
    costs: dict[str, dict[int, float]],
    tasks: dict[int, tuple[str, int]],
) -> dict[str, RobotAgent]:
    """Robots with capabilities (one letter each), tasks as id -> (reqcap, reqno)."""
    robots = [Robot(r, frozenset(c), 1.0, (0.0, 0.0)) for r, c in caps.items()]
    mission = Mission(
        [Task(t, "T", frozenset({cap}), (), n) for t, (cap, n) in tasks.items()], robots
    )
    return {
        r.id: RobotAgent(r, mission, lambda task, row=costs[r.id]: row[task.id], TIMING)
        for r in robots
    }


def route(agents: dict[str, RobotAgent], out: list[Message], now: float) -> None:
    """Deliver copies (and what they cause) until none is left."""
    queue = list(out)
    while queue:
        msg = queue.pop(0)
        if msg.dst in agents:
            queue += agents[msg.dst].receive(now, msg)


def announce(agent: RobotAgent, task: int) -> list[Message]:
    """DPTSS chose `task`: the Select event (spec `RobotSelectTask`)."""
    agent._local(task, LocalTaskEvent.SELECT)
    return agent._flush()


def to(out: list[Message], dst: str) -> Message:
    (msg,) = [m for m in out if m.dst == dst]
    return msg


def kinds(out: list[Message]) -> set[tuple[MsgType, int, str]]:
    return {(m.type, m.task, m.dst) for m in out}


def test_greater_reqno_auction_preempts_and_the_auctioneer_joins_its_coalition() -> None:
    agents = team(
        {"R1": "A", "R2": "A", "R3": "A"},
        {"R1": {0: 1, 1: 2}, "R2": {0: 5, 1: 1}, "R3": {0: 3, 1: 9}},
        {0: ("A", 1), 1: ("A", 2)},
    )
    r1, r2 = agents["R1"], agents["R2"]
    r2.quiet_until = math.inf
    mine, theirs = announce(r1, 0), announce(r2, 1)  # two auctions at once
    assert r1.state(0) is S.SELF_AUCTIONED and r2.state(1) is S.SELF_AUCTIONED

    # R2 (reqno 2) receives R1's AUCTION (reqno 1): no preemption, and it cannot bid.
    assert r2.receive(0.5, to(mine, "R2")) == []
    assert r2.state(1) is S.SELF_AUCTIONED and r2.state(0) is S.OTHERS_AUCTIONED

    # R1 receives R2's AUCTION of the reqno-2 task: it withdraws, then bids.
    out = r1.receive(0.5, to(theirs, "R1"))
    assert kinds(out) == {
        (MsgType.CANCEL_AUCTION, 0, "R2"),
        (MsgType.CANCEL_AUCTION, 0, "R3"),
        (MsgType.BID, 1, "R2"),
    }
    assert [m.type for m in out][-1] is MsgType.BID  # withdrawn first
    assert r1.state(0) is S.AVAILABLE and r1.owner(0) is None
    assert r1.book.bids == frozenset()  # spec CloseAuction
    assert r1.tasks[0].timer is None  # no auction deadline left
    assert r1.state(1) is S.OTHERS_AUCTIONED and r1.owner(1) == "R2"

    # The selector does not announce the preempted task while R2's auction is open.
    assert r1.quiet_until >= 2.0
    assert r1.candidates() == ()
    assert r1.selector(r1) is None
    assert not [m for m in r1.tick(1.5) if m.type is MsgType.AUCTION]

    route(agents, [m for m in mine if m.dst != "R2"], 0.5)  # sent before the withdrawal
    route(agents, out, 0.5)
    route(agents, [m for m in theirs if m.dst != "R1"], 0.5)
    assert agents["R3"].state(0) is S.AVAILABLE  # CANCEL_AUCTION from R1
    assert r2.book.bids == {"R1", "R2", "R3"}

    for agent in agents.values():
        agent.quiet_until = math.inf
    route(agents, r2.tick(3.0), 3.0)  # R2's deadline: team {R2, R1}, R2 leads
    assert r2.coal == {"R1", "R2"} and r2.owner(1) == "R2"
    assert r1.coal == {"R1", "R2"} and r1.owner(1) == "R2"
    assert r1.state(1) is S.AWARDED
    assert agents["R3"].state(1) is S.OTHERS_INEXEC


def test_equal_reqno_does_not_preempt() -> None:
    agents = team(
        {"R1": "A", "R2": "A", "R3": "A"},
        {"R1": {0: 1, 1: 2}, "R2": {0: 5, 1: 1}, "R3": {0: 3, 1: 9}},
        {0: ("A", 2), 1: ("A", 2)},
    )
    r1, r2 = agents["R1"], agents["R2"]
    announce(r1, 0)
    theirs = announce(r2, 1)
    out = r1.receive(0.5, to(theirs, "R1"))
    assert out == []  # busy with its own auction: no BID, no CANCEL_AUCTION
    assert r1.state(0) is S.SELF_AUCTIONED and r1.book.bids == {"R1"}
    assert r1.state(1) is S.OTHERS_AUCTIONED


def test_no_preemption_for_a_task_the_auctioneer_cannot_do() -> None:
    agents = team(
        {"R1": "A", "R2": "B", "R3": "B"},
        {"R1": {0: 1, 1: 2}, "R2": {0: 5, 1: 1}, "R3": {0: 3, 1: 9}},
        {0: ("A", 1), 1: ("B", 2)},
    )
    r1, r2 = agents["R1"], agents["R2"]
    announce(r1, 0)
    theirs = announce(r2, 1)
    out = r1.receive(0.5, to(theirs, "R1"))
    assert out == []
    assert r1.state(0) is S.SELF_AUCTIONED and r1.book.bids == {"R1"}
    assert r1.state(1) is S.OTHERS_AUCTIONED
