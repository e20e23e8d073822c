"""Unit tests of the agent runtime: auctions (§4.6), coalitions (§4.7), precautions
(Tables 4.4-4.6), direct execution (§6.4) and message validation."""

from __future__ import annotations

import math

from demircf.mission.model import Dependency, DepKind, Mission, Robot, Task
from demircf.planning.objectives import path_response
from demircf.runtime.agent import Perception, RobotAgent, Timing
from demircf.runtime.messages import Message, problem
from generated.message_types import MsgType
from generated.robot_fsm import RobotState
from generated.task_fsm import LocalTaskEvent, TaskState

S = TaskState
TIMING = Timing(auction_deadline=2.0, holder_timeout=10.0, silence=20.0, retry=100.0)


def team(costs: dict[str, dict[int, float]], reqno: dict[int, int]) -> dict[str, RobotAgent]:
    robots = [Robot(r, frozenset({"A"}), 1.0, (0.0, 0.0)) for r in costs]
    mission = Mission([Task(t, "T", frozenset({"A"}), (), n) for t, n in reqno.items()], robots)
    return {
        r.id: RobotAgent(r, mission, lambda task, row=costs[r.id]: row[task.id], TIMING)
        for r in robots
    }


def route(agents: dict[str, RobotAgent], out: list[Message], now: float, drop=()) -> None:
    """Deliver copies (and what they cause) until none is left."""
    queue = list(out)
    while queue:
        msg = queue.pop(0)
        if msg.dst in agents and msg.type not in drop:
            queue += agents[msg.dst].receive(now, msg)


def auction(agents: dict[str, RobotAgent], auctioneer: str, task: int, now: float = 0.0) -> None:
    agent = agents[auctioneer]
    agent.quiet_until = math.inf
    agent.now = now
    route(agents, select(agent, task), now)


def close(agents: dict[str, RobotAgent], name: str, now: float) -> None:
    for other in agents.values():
        other.quiet_until = math.inf
    route(agents, agents[name].tick(now), now)


def select(agent: RobotAgent, task: int) -> list[Message]:
    """DPTSS chose `task`: the Select event (spec `RobotSelectTask`)."""
    agent._local(task, LocalTaskEvent.SELECT)
    return agent._flush()


def test_auction_awards_the_cheapest_bidder_at_the_deadline() -> None:
    agents = team({"R1": {0: 5}, "R2": {0: 1}, "R3": {0: 3}}, {0: 1})
    auction(agents, "R1", 0)
    assert agents["R1"].book.bids == {"R1", "R2", "R3"}
    close(agents, "R1", 1.0)
    assert agents["R1"].state(0) is S.SELF_AUCTIONED
    close(agents, "R1", 2.0)
    assert agents["R2"].state(0) is S.AWARDED
    assert agents["R1"].state(0) is S.OTHERS_INEXEC  # CONFIRM from the leader
    assert agents["R3"].state(0) is S.OTHERS_AUCTIONED


def test_copies_for_an_open_auction_do_not_push_its_deadline_back() -> None:
    """Issue 10's livelock: an AUCTION or BID reaching the auctioneer while its auction is
    open is a self-loop of self_auctioned; it must not re-arm the deadline."""
    agents = team({"R1": {0: 1}, "R2": {0: 5}, "R3": {0: 3}}, {0: 1})
    auction(agents, "R1", 0)
    r1 = agents["R1"]
    deadline = r1.tasks[0].expires
    for now, sender in ((0.5, "R2"), (1.0, "R3"), (1.5, "R2"), (1.9, "R3")):
        r1.receive(now, agents[sender]._copy(MsgType.BID, "R1", 0))
        r1.receive(now, agents[sender]._copy(MsgType.AUCTION, "R1", 0))
        assert r1.state(0) is S.SELF_AUCTIONED
        assert r1.tasks[0].expires == deadline == 2.0
    close(agents, "R1", 2.0)
    assert r1.state(0) is S.SELF_INEXEC  # won at the first deadline, then started


def test_auction_cancelled_below_reqno() -> None:
    agents = team({"R1": {0: 1}, "R2": {0: 2}}, {0: 2})
    agents["R1"].quiet_until = math.inf
    out = select(agents["R1"], 0)
    route(agents, out, 0.0, drop={MsgType.BID})
    close(agents, "R1", 2.0)
    assert agents["R1"].state(0) is S.AVAILABLE
    assert agents["R2"].state(0) is S.AVAILABLE  # CANCEL_AUCTION from its owner


def test_several_auctions_at_once_bidders_bid_in_each() -> None:
    agents = team({"R1": {0: 1, 1: 9}, "R2": {0: 9, 1: 1}, "R3": {0: 5, 1: 5}}, {0: 1, 1: 1})
    auction(agents, "R1", 0)
    auction(agents, "R2", 1)
    assert agents["R3"].state(0) is S.OTHERS_AUCTIONED
    assert agents["R3"].state(1) is S.OTHERS_AUCTIONED
    assert "R3" in agents["R1"].book.bids and "R3" in agents["R2"].book.bids


def test_conflicting_auctions_for_one_task_lower_cost_wins() -> None:
    agents = team({"R1": {0: 4}, "R2": {0: 2}}, {0: 1})
    for name in agents:
        agents[name].quiet_until = math.inf
    out = select(agents["R1"], 0) + select(agents["R2"], 0)
    route(agents, out, 0.0)
    assert agents["R2"].state(0) is S.SELF_AUCTIONED
    assert agents["R1"].state(0) is S.OTHERS_AUCTIONED
    close(agents, "R2", 2.0)
    assert agents["R2"].state(0) in {S.AWARDED, S.SELF_INEXEC}


def coalition() -> dict[str, RobotAgent]:
    agents = team({"R1": {0: 3}, "R2": {0: 1}, "R3": {0: 6}}, {0: 2})
    auction(agents, "R3", 0)
    close(agents, "R3", 2.0)
    return agents


def test_coalition_leader_members_and_synchronization() -> None:
    agents = coalition()
    leader, member = agents["R2"], agents["R1"]
    assert leader.owner(0) == "R2" and leader.coal == {"R1", "R2"}
    assert member.owner(0) == "R2" and member.coal == {"R1", "R2"}
    assert agents["R3"].state(0) is S.OTHERS_INEXEC
    route(agents, member.tick(3.0), 3.0)  # StartExec: SYNCHRONIZATION to the leader
    assert member.state(0) is S.SELF_INEXEC_WAIT_SYNC
    route(agents, leader.tick(3.0), 3.0)  # StartExec: the leader waits for its member
    assert leader.state(0) is S.SELF_INEXEC_WAIT_SYNC and leader.book.synced == set()
    for now in (5.0, 5.5):  # QUERY_LEADER counts as the member's synchronization
        for agent in (member, leader):
            route(agents, agent.tick(now), now)
    assert leader.book.synced == {"R1"}
    assert leader.state(0) is S.SELF_INEXEC and member.state(0) is S.SELF_INEXEC


def test_cheaper_free_robot_joins_and_the_costliest_is_released() -> None:
    agents = team({"R1": {0: 3}, "R2": {0: 1}, "R3": {0: 6}, "R4": {0: 2}}, {0: 2})
    newcomer = agents.pop("R4")
    auction(agents, "R3", 0)
    close(agents, "R3", 2.0)
    for now in (3.0, 5.0, 5.5):
        for name in ("R1", "R2"):
            route(agents, agents[name].tick(now), now)
    agents["R4"] = newcomer
    leader_info = Message(
        MsgType.LEADER_INFO,
        "R2",
        "R4",
        0,
        frozenset({"R1"}),
        1.0,
        (("R1", 3.0),),
        5.5,
        frozenset({"A"}),
    )
    route(agents, newcomer.receive(5.5, leader_info), 5.5)
    assert agents["R2"].coal == {"R2", "R4"}
    assert agents["R1"].state(0) is S.OTHERS_INEXEC  # RELEASE
    assert newcomer.state(0) is S.AWARDED and newcomer.owner(0) == "R2"


def test_leader_cancels_a_coalition_understaffed_for_the_silence_period() -> None:
    """§4.7: below reqno for a period, the leader cancels (spec `MemberFailed`, raised by
    Table 4.5 row 1 when a partner has been silent for `silence`)."""
    agents = coalition()
    leader = agents["R2"]  # R1, its member, crashed: it never ticks again
    leader.tick(3.0)
    assert leader.state(0) is S.SELF_INEXEC_WAIT_SYNC
    leader.tick(TIMING.silence - 1.0)
    assert leader.state(0) is S.SELF_INEXEC_WAIT_SYNC and leader.coal == {"R1", "R2"}
    out = leader.tick(TIMING.silence + 1.0)
    assert leader.state(0) is S.UNCERTAIN and leader.coal == frozenset()
    assert leader.robots["R1"].state is RobotState.FAILED
    sent = {(m.type, m.dst) for m in out}
    assert (MsgType.TERMINATE_COAL, "R1") in sent
    assert {(MsgType.CANCEL_EXEC, "R1"), (MsgType.CANCEL_EXEC, "R3")} <= sent


def test_a_partner_silent_about_the_coalition_task_lets_the_coalition_go() -> None:
    """Spec `SyncTimeout` (§4.7): a member that talks, but never about its coalition's task,
    does not synchronize; the leader gives the coalition up without believing it failed."""
    agents = team({"R1": {0: 3, 1: 9}, "R2": {0: 1, 1: 9}, "R3": {0: 6, 1: 9}}, {0: 2, 1: 1})
    auction(agents, "R3", 0)
    close(agents, "R3", 2.0)
    leader = agents["R2"]
    leader.tick(3.0)
    sent: set[tuple[MsgType, str]] = set()
    for now in range(4, int(TIMING.sync_timeout) + 6):
        beacon = Message(MsgType.MY_LOCATION, "R1", "R2", 1, sent_at=now, caps=frozenset({"A"}))
        leader.receive(float(now), beacon)
        sent |= {(m.type, m.dst) for m in leader.tick(float(now))}
    assert leader.state(0) is S.AVAILABLE and leader.coal == frozenset()
    assert leader.robots["R1"].state is not RobotState.FAILED
    assert (MsgType.TERMINATE_COAL, "R1") in sent and (MsgType.CANCEL_EXEC, "R3") in sent


def test_a_member_whose_leader_stops_leading_leaves_the_coalition() -> None:
    """Spec `CoalitionTimeout` (§4.7): a member executing a coalition task that hears
    nothing more from its leader about it gives it up (CANCEL_EXEC), the leader alive."""
    agents = team({"R1": {0: 3, 1: 9}, "R2": {0: 1, 1: 9}, "R3": {0: 6, 1: 9}}, {0: 2, 1: 1})
    auction(agents, "R3", 0)
    close(agents, "R3", 2.0)
    member = next(a for a in agents.values() if a.state(0) is S.AWARDED and a.owner(0) != a.me)
    leader = member.owner(0)
    assert leader is not None
    member.tick(3.0)
    sync = Message(MsgType.SYNCHRONIZATION, leader, member.me, 0, sent_at=3.0)
    member.receive(3.0, sync)
    assert member.state(0) is S.SELF_INEXEC
    sent: set[MsgType] = set()
    for now in range(4, int(TIMING.coalition_timeout) + 6):
        beacon = Message(MsgType.MY_LOCATION, leader, member.me, 1, sent_at=now)
        member.receive(float(now), beacon)
        sent |= {m.type for m in member.tick(float(now))}
    assert member.state(0) is S.AVAILABLE and MsgType.CANCEL_EXEC in sent
    assert member.robots[leader].state is not RobotState.FAILED


def test_beacons_naming_the_coalition_task_do_not_keep_a_gone_leader_busy() -> None:
    """§4.7: a leader that left the coalition (its CANCEL_EXEC lost) still sends beacons,
    which name the first task it knows, here the coalition's own; they are no work on
    it, so the member's CoalitionTimeout fires all the same (found with the homeland
    security scenario under loss 0.3, where the member otherwise kept executing)."""
    agents = team({"R1": {0: 3, 1: 9}, "R2": {0: 1, 1: 9}, "R3": {0: 6, 1: 9}}, {0: 2, 1: 1})
    auction(agents, "R3", 0)
    close(agents, "R3", 2.0)
    member = next(a for a in agents.values() if a.state(0) is S.AWARDED and a.owner(0) != a.me)
    leader = member.owner(0)
    assert leader is not None
    member.tick(3.0)
    member.receive(3.0, Message(MsgType.SYNCHRONIZATION, leader, member.me, 0, sent_at=3.0))
    assert member.state(0) is S.SELF_INEXEC
    for now in range(4, int(TIMING.coalition_timeout) + 6):
        member.receive(float(now), Message(MsgType.MY_LOCATION, leader, member.me, 0, sent_at=now))
        member.tick(float(now))
    assert member.state(0) is S.AVAILABLE


def test_direct_execution_when_the_only_capable_robot_alive() -> None:
    agents = team({"R1": {0: 1}, "R2": {0: 2}}, {0: 1})
    agents["R1"].suspect("R2")
    out = agents["R1"].tick(0.0)
    assert agents["R1"].state(0) is S.SELF_INEXEC
    assert {m.type for m in out} == {MsgType.EXECUTING}


def test_a_task_whose_hard_predecessor_is_unachievable_is_given_up_down_the_chain() -> None:
    """Spec `RobotGiveUpDependent` (DepUnachievable): 1 hard-depends on 0, 2 on 1, and 3
    only softly on 0. When R1 finds 0 unachievable, both robots give up 1 and 2, the
    finder at once and the other on the UNACHIEVABLE copy; 3 stays open."""
    robots = [Robot(r, frozenset({"A"}), 1.0, (0.0, 0.0)) for r in ("R1", "R2")]
    tasks = [
        Task(0, "T", frozenset({"A"}), (), 1),
        Task(1, "T", frozenset({"A"}), (Dependency(0, DepKind.HARD),), 1),
        Task(2, "T", frozenset({"A"}), (Dependency(1, DepKind.HARD),), 1),
        Task(3, "T", frozenset({"A"}), (Dependency(0, DepKind.SOFT),), 1),
    ]
    mission = Mission(tasks, robots)
    costs = {"R1": {0: 1.0, 1: 1.0, 2: 1.0, 3: 9.0}, "R2": {0: 2.0, 1: 2.0, 2: 2.0, 3: 9.0}}
    agents = {
        r.id: RobotAgent(r, mission, lambda task, row=costs[r.id]: row[task.id], TIMING)
        for r in robots
    }
    agents["R1"].suspect("R2")
    agents["R1"].tick(0.0)
    assert agents["R1"].state(0) is S.SELF_INEXEC
    agents["R1"].quiet_until = math.inf
    out = agents["R1"].tick(1.0, Perception(unachievable=frozenset({0})))
    assert [agents["R1"].state(t) for t in range(4)][:3] == [S.UNACHIEVABLE] * 3
    assert agents["R1"].state(3) is not S.UNACHIEVABLE
    assert [m.type for m in out if m.task in (1, 2)] == []  # concluded, not told
    agents["R2"].quiet_until = math.inf
    route(agents, [m for m in out if m.dst == "R2"], 1.0)
    agents["R2"].tick(1.0)
    assert [agents["R2"].state(t) for t in range(3)] == [S.UNACHIEVABLE] * 3
    assert agents["R2"].state(3) is not S.UNACHIEVABLE


def test_precaution_warning_for_an_achieved_task() -> None:
    agents = team({"R1": {0: 1}, "R2": {0: 2}}, {0: 1})
    agents["R1"].suspect("R2")
    agents["R1"].tick(0.0)
    agents["R1"].tick(1.0, Perception(achieved=frozenset({0})))
    assert agents["R1"].state(0) is S.ACHIEVED
    auction(agents, "R2", 0, now=1.0)  # Table 4.4 row 3: WARNING, the auctioneer learns it
    assert agents["R2"].state(0) is S.ACHIEVED


def test_precaution_only_the_cheaper_executor_continues() -> None:
    agents = team({"R1": {0: 1}, "R2": {0: 2}}, {0: 1})
    agents["R1"].suspect("R2")
    agents["R2"].suspect("R1")
    out = agents["R1"].tick(0.0) + agents["R2"].tick(0.0)
    route(agents, out, 0.0)  # Table 4.4 row 4
    assert agents["R1"].state(0) is S.SELF_INEXEC
    assert agents["R2"].state(0) is S.OTHERS_INEXEC


def test_precaution_holder_timeout_and_silence() -> None:
    agents = team({"R1": {0: 1}, "R2": {0: 2}}, {0: 1})
    auction(agents, "R2", 0)
    r1 = agents["R1"]
    r1.quiet_until = math.inf
    r1.tick(9.0)
    assert r1.state(0) is S.OTHERS_AUCTIONED
    r1.tick(10.5)  # Table 4.5 row 3
    assert r1.state(0) is S.UNCERTAIN
    r1.tick(30.0)  # Table 4.5 row 1
    assert r1.robots["R2"].state is RobotState.FAILED


def test_unknown_robot_and_task_are_learnt() -> None:
    agents = team({"R1": {0: 1}}, {0: 1})
    r1 = agents["R1"]
    online = Task(7, "T", frozenset({"A"}))
    msg = Message(
        MsgType.EXECUTING, "R9", "R1", 7, cost=2.0, sent_at=0.0, caps=frozenset({"A"}), info=online
    )
    r1.receive(0.0, msg)  # Table 4.4 rows 1-2
    assert r1.robots["R9"].state is RobotState.EXECUTING
    assert r1.state(7) is S.OTHERS_INEXEC and r1.owner(7) == "R9"


def test_malformed_and_stale_messages_are_ignored() -> None:
    agents = team({"R1": {0: 1}, "R2": {0: 2}}, {0: 1})
    r1 = agents["R1"]
    bad = [
        "garbage",
        Message(MsgType.AUCTION, "R2", "R2", 0),
        Message(MsgType.AUCTION, "R2", "R1", 0, cost=math.nan),
        Message(MsgType.AWARD_COAL_MEMBER, "R2", "R1", 0),
        Message(MsgType.AUCTION, "R2", "R1", 0, sent_at=5.0),
    ]
    for msg in bad:
        assert r1.receive(1.0, msg) == []
    assert len(r1.counters.rejected) == len(bad)
    assert r1.state(0) is S.AVAILABLE
    assert problem(Message(MsgType.BID, "R2", "R1", 0, sent_at=0.0), 10.0, max_age=5.0)


def test_precaution_periodic_achieved_rebroadcast_and_executing_heartbeat() -> None:
    """§4.8.2: known-achieved tasks are re-broadcast, executed ones announced, each period."""
    agents = team({"R1": {0: 1, 1: 1}, "R2": {0: 2, 1: 2}}, {0: 1, 1: 1})
    r1 = agents["R1"]
    r1.suspect("R2")
    r1.tick(0.0)  # DirectExecute of task 0
    r1.tick(1.0, Perception(achieved=frozenset({0})))  # ... achieved; DirectExecute of task 1
    assert r1.state(0) is S.ACHIEVED and r1.state(1) is S.SELF_INEXEC
    assert r1.tick(TIMING.rebroadcast + 1.0) == []  # nothing periodic to a robot believed failed
    r1.receive(TIMING.rebroadcast + 1.0, Message(MsgType.MY_LOCATION, "R2", "R1", 0, sent_at=1.0))
    kinds = {(m.type, m.task) for m in r1.tick(2 * TIMING.rebroadcast + 2.0)}
    assert {(MsgType.ACHIEVED, 0), (MsgType.EXECUTING, 1)} <= kinds
    assert r1.tick(2 * TIMING.rebroadcast + 2.5) == []  # not due yet


def test_frugal_brigade_answers_once_and_stops_resending_to_robots_known_to_agree() -> None:
    """DemircfBrigade: an ACHIEVED names whom its sender knows to agree; a receiver that
    knows more answers with what it knows, and nobody re-sends to robots known to agree."""
    agents = team({"R1": {0: 1}, "R2": {0: 2}, "R3": {0: 3}}, {0: 1})
    r1, r2 = agents["R1"], agents["R2"]
    first = Message(MsgType.ACHIEVED, "R1", "R2", 0, arg=frozenset({"R1"}), sent_at=0.0)
    answer = r2.receive(0.0, first)
    assert r2.state(0) is S.ACHIEVED
    assert [(m.type, m.dst, m.arg) for m in answer] == [
        (MsgType.ACHIEVED, "R1", frozenset({"R1", "R2"}))
    ]
    # R2 re-sends only to R3, naming R1 and R2; R1 is known to agree.
    resent = [m for m in r2.tick(TIMING.rebroadcast + 1.0) if m.type is MsgType.ACHIEVED]
    assert [(m.dst, m.arg) for m in resent] == [("R3", frozenset({"R1", "R2"}))]
    # R3 answers R2 with all three; R2 then knows everyone agrees and goes quiet.
    r3_answer = agents["R3"].receive(TIMING.rebroadcast + 1.0, resent[0])
    assert [m.arg for m in r3_answer] == [frozenset({"R1", "R2", "R3"})]
    assert r2.receive(TIMING.rebroadcast + 1.0, r3_answer[0]) == []  # tells all R2 knows
    later = r2.tick(3 * TIMING.rebroadcast)
    assert not [m for m in later if m.type is MsgType.ACHIEVED]
    # R1 hears R2's answer: it now knows R2 agrees, and answers nothing back.
    assert r1.receive(0.1, answer[0]) == []


def test_online_tasks_are_learnt_from_perception_when_their_deps_are_known() -> None:
    agents = team({"R1": {0: 1}}, {0: 1})
    r1 = agents["R1"]
    orphan = Task(9, "T", frozenset({"A"}), (Dependency(8, DepKind.HARD),))
    online = Task(8, "T", frozenset({"A"}), (Dependency(0, DepKind.SOFT),))
    assert not r1.add_task(orphan)
    r1.quiet_until = math.inf
    r1.tick(0.0, Perception(new_tasks=(online, orphan)))
    assert 8 in r1.specs and 9 in r1.specs  # in order: 9's predecessor 8 came first
    assert not r1.add_task(online)  # already known


def test_periodic_leader_info_lets_a_cheaper_robot_join_once_it_is_free() -> None:
    """Spec `RobotBroadcastLeaderInfo` (§4.7): R4, cheaper than the costliest member, is
    busy when the Synced LEADER_INFO goes out; the periodic one, sent once it is free,
    makes it ask to join, and the leader swaps it in and waits for its synchronization."""
    costs = {
        "R1": {0: 3, 1: 9},
        "R2": {0: 1, 1: 9},
        "R3": {0: 6, 1: 9},
        "R4": {0: 2, 1: 1},
    }
    agents = team(costs, {0: 2, 1: 1})
    r4 = agents["R4"]
    r4.quiet_until = math.inf
    r4._local(1, LocalTaskEvent.DIRECT_EXECUTE)  # R4 is busy with task 1
    route(agents, r4._flush(), 0.0)
    auction(agents, "R3", 0)
    close(agents, "R3", 2.0)
    leader, member = agents["R2"], agents["R1"]
    assert leader.coal == {"R1", "R2"}
    for now in (3.0, 5.0, 5.5):
        for name in ("R1", "R2"):
            route(agents, agents[name].tick(now), now)
    assert leader.state(0) is S.SELF_INEXEC  # Synced: its LEADER_INFO found R4 busy
    assert r4.state(0) is S.OTHERS_INEXEC and r4.state(1) is S.SELF_INEXEC
    route(agents, r4.tick(6.0, Perception(achieved=frozenset({1}))), 6.0)
    assert r4.free() and r4.state(0) is S.OTHERS_INEXEC

    out = leader.tick(TIMING.heartbeat + 6.0)
    infos = [m for m in out if m.type is MsgType.LEADER_INFO]
    assert {m.dst for m in infos} == {"R3", "R4"}  # outside the coalition only
    assert all(m.arg == {"R1"} and m.costs == (("R1", 3.0),) for m in infos)
    now = TIMING.heartbeat + 6.0
    sent: list[Message] = []
    queue = list(out)
    while queue:  # route, recording what is sent
        msg = queue.pop(0)
        sent.append(msg)
        queue += agents[msg.dst].receive(now, msg)
    kinds = {(m.type, m.src, m.dst) for m in sent}
    assert (MsgType.JOIN_REQUEST, "R4", "R2") in kinds
    assert {(MsgType.JOIN_ACCEPT, "R2", "R4"), (MsgType.RELEASE, "R2", "R1")} <= kinds
    assert leader.coal == {"R2", "R4"} and member.state(0) is S.OTHERS_INEXEC
    assert leader.state(0) is S.SELF_INEXEC_WAIT_SYNC  # JoinerCheaper: re-synchronize
    assert r4.state(0) is S.AWARDED and r4.owner(0) == "R2"
    route(agents, leader.tick(now + 0.5), now + 0.5)
    assert leader.state(0) is S.SELF_INEXEC_WAIT_SYNC  # not before R4's SYNCHRONIZATION
    route(agents, r4.tick(now + 1.0), now + 1.0)  # StartExec: SYNCHRONIZATION
    assert leader.book.synced == {"R4"}
    route(agents, leader.tick(now + 1.5), now + 1.5)
    assert leader.state(0) is S.SELF_INEXEC and r4.state(0) is S.SELF_INEXEC


def test_no_periodic_leader_info_from_a_member_or_a_single_robot_task() -> None:
    agents = coalition()
    for now in (3.0, 5.0, 5.5):
        for name in ("R1", "R2"):
            route(agents, agents[name].tick(now), now)
    member_out = agents["R1"].tick(20.0)
    assert not [m for m in member_out if m.type is MsgType.LEADER_INFO]
    solo = team({"R1": {0: 1}, "R2": {0: 2}}, {0: 1})
    solo["R1"].suspect("R2")
    assert {m.type for m in solo["R1"].tick(0.0)} == {MsgType.EXECUTING}


def test_operator_update_of_reqno_reaches_every_agent_and_a_coalition_executes() -> None:
    """§4.2: reqno changes at run time. R1's operator makes task 0 need two robots; the
    copy to R3 is lost, but R2 relays it; the next auction forms a coalition."""
    agents = team({"R1": {0: 3}, "R2": {0: 1}, "R3": {0: 6}}, {0: 1})
    out = agents["R1"].update_task(0.0, 0, reqno=2)
    assert {(m.type, m.dst, m.revision) for m in out} == {
        (MsgType.MY_LOCATION, "R2", 1),
        (MsgType.MY_LOCATION, "R3", 1),
    }
    route(agents, [m for m in out if m.dst != "R3"], 0.0)
    for agent in agents.values():
        assert agent.reqno(0) == 2 and agent.revisions[0] == 1
        assert agent.mission.task(0).reqno == 2
        assert agent.state(0) is S.AVAILABLE  # no task event
    auction(agents, "R3", 0)
    close(agents, "R3", 2.0)
    leader, member = agents["R2"], agents["R1"]
    assert leader.coal == {"R1", "R2"} and leader.owner(0) == "R2"
    for now in (3.0, 5.0, 5.5):
        for agent in (member, leader):
            route(agents, agent.tick(now), now)
    assert leader.state(0) is S.SELF_INEXEC and member.state(0) is S.SELF_INEXEC


def test_a_stale_or_malformed_task_description_is_ignored() -> None:
    agents = team({"R1": {0: 1}, "R2": {0: 2}}, {0: 1})
    r1, r2 = agents["R1"], agents["R2"]
    route(agents, r1.update_task(0.0, 0, reqno=2), 0.0)
    route(agents, r1.update_task(0.0, 0, reqno=1), 0.0)
    assert r2.reqno(0) == 1 and r2.revisions[0] == 2
    stale = Message(  # a late copy of revision 1
        MsgType.MY_LOCATION,
        "R1",
        "R2",
        0,
        sent_at=0.0,
        info=Task(0, "T", frozenset({"A"}), (), 2),
        revision=1,
    )
    reply = r2.receive(1.0, stale)
    assert r2.reqno(0) == 1 and r2.revisions[0] == 2
    assert [(m.type, m.dst, m.revision, m.info) for m in reply] == [
        (MsgType.MY_LOCATION, "R1", 2, r2.specs[0])  # the sender is told the newer one
    ]
    bad = [
        # more than reqno, relinfo and precinfo changed
        Message(MsgType.AUCTION, "R1", "R2", 0, info=Task(0, "T", frozenset({"B"})), revision=3),
        # reqno beyond the robots with the capability
        Message(MsgType.BID, "R1", "R2", 0, info=Task(0, "T", frozenset({"A"}), (), 5), revision=3),
    ]
    for msg in bad:
        r2.receive(1.0, msg)
        assert r2.reqno(0) == 1 and r2.specs[0].reqcap == {"A"} and r2.revisions[0] == 2
    assert problem(Message(MsgType.BID, "R1", "R2", 0, revision=-1), 1.0)
    assert problem(Message(MsgType.BID, "R1", "R2", 0, revision=True), 1.0)  # type: ignore[arg-type]


def test_two_updates_of_one_revision_end_with_every_robot_on_the_same() -> None:
    agents = team({"R1": {0: 1}, "R2": {0: 2}, "R3": {0: 3}}, {0: 1})
    out = agents["R1"].update_task(0.0, 0, reqno=2) + agents["R3"].update_task(0.0, 0, reqno=3)
    route(agents, out, 0.0)
    assert len({agent.specs[0] for agent in agents.values()}) == 1
    assert {agent.revisions[0] for agent in agents.values()} == {1}


def _algorithm_5(agent: RobotAgent) -> None:
    """Give `agent` Algorithm 5's response over its own costs."""

    def cancels(msg: Message, own: int) -> bool:
        mine, offered = agent.cost(agent.me, own), agent.cost(agent.me, msg.task)
        return path_response(True, mine, offered, msg.cost).cancel

    agent.responder = cancels


def test_algorithm_5_cancels_an_execution_for_a_cheaper_announced_task_and_bids() -> None:
    agents = team({"R1": {0: 9, 1: 2}, "R2": {0: 9, 1: 3}}, {0: 1, 1: 1})
    r1, r2 = agents["R1"], agents["R2"]
    _algorithm_5(r1)
    auction(agents, "R1", 0)
    close(agents, "R1", 2.0)
    assert r1.state(0) is S.SELF_INEXEC
    auction(agents, "R2", 1, now=3.0)
    assert r1.state(0) is S.AVAILABLE  # Abandon: CANCEL_EXEC to all
    assert r2.state(0) is S.AVAILABLE
    assert "R1" in r2.book.bids
    close(agents, "R2", 5.0)
    assert r1.state(1) in (S.AWARDED, S.SELF_INEXEC)
    assert r1.cost("R1", 0) == 9  # no back-off penalty: the task is not out of its reach


def test_algorithm_5_cancels_an_open_auction_for_a_cheaper_announced_task() -> None:
    agents = team({"R1": {0: 9, 1: 2}, "R2": {0: 9, 1: 3}}, {0: 1, 1: 1})
    r1, r2 = agents["R1"], agents["R2"]
    _algorithm_5(r1)
    auction(agents, "R1", 0)
    auction(agents, "R2", 1, now=0.5)
    assert r1.state(0) is S.AVAILABLE  # Preempted: CANCEL_AUCTION to all
    assert r2.state(0) is S.AVAILABLE
    assert "R1" in r2.book.bids


def test_a_dearer_announced_task_leaves_the_execution_alone() -> None:
    agents = team({"R1": {0: 2, 1: 2}, "R2": {0: 9, 1: 3}}, {0: 1, 1: 1})
    r1, r2 = agents["R1"], agents["R2"]
    _algorithm_5(r1)
    auction(agents, "R1", 0)
    close(agents, "R1", 2.0)
    auction(agents, "R2", 1, now=3.0)
    assert r1.state(0) is S.SELF_INEXEC
    assert "R1" not in r2.book.bids


def test_without_a_responder_an_execution_is_never_cancelled_by_an_auction() -> None:
    agents = team({"R1": {0: 9, 1: 2}, "R2": {0: 9, 1: 3}}, {0: 1, 1: 1})
    auction(agents, "R1", 0)
    close(agents, "R1", 2.0)
    auction(agents, "R2", 1, now=3.0)
    assert agents["R1"].state(0) is S.SELF_INEXEC
