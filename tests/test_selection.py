"""DPTSS plugged into the agent (demircf.runtime.selection): the beliefs it is given and the
mapping of its decisions onto the spec's local events (§4.4, §4.7, §6.4)."""

from __future__ import annotations

import math

from demircf.mission.model import Dependency, DepKind, Mission, RelInfo, Robot, Task
from demircf.runtime.agent import RobotAgent, Timing
from demircf.runtime.dptss import Choice
from demircf.runtime.messages import Message
from demircf.runtime.selection import DptssSelector
from generated.message_types import MsgType
from generated.task_fsm import LocalTaskEvent, TaskState

S = TaskState
TIMING = Timing(auction_deadline=2.0, holder_timeout=10.0, silence=20.0, retry=100.0)


def make(
    costs: dict[str, dict[int, float]],
    tasks: list[Task],
    capacity: float | None = None,
    selector: DptssSelector | None = None,
) -> dict[str, RobotAgent]:
    robots = [Robot(r, frozenset({"A"}), 1.0, (0.0, 0.0), capacity) for r in costs]
    mission = Mission(tasks, robots)
    return {
        r.id: RobotAgent(r, mission, lambda t, row=costs[r.id]: row[t.id], TIMING, selector)
        for r in robots
    }


def task(task_id: int, reqno: int = 1, deps: tuple[int, ...] = (), reqcs: float = 0.0) -> Task:
    deplist = tuple(Dependency(d, DepKind.HARD) for d in deps)
    return Task(task_id, "T", frozenset({"A"}), deplist, reqno, RelInfo(reqcs=reqcs))


def test_dptss_is_the_default_selector_with_ect() -> None:
    agent = make({"R1": {0: 1}}, [task(0)])["R1"]
    assert isinstance(agent.selector, DptssSelector) and agent.selector.rule == "ECT"


def test_beliefs_come_from_the_agents_models() -> None:
    agents = make({"R1": {0: 4, 1: 2}, "R2": {0: 1, 1: 1}}, [task(0), task(1, 2)], capacity=9.0)
    agent = agents["R1"]
    agent.suspect("R2")
    beliefs = DptssSelector().beliefs(agent)
    assert beliefs.robot == "R1" and beliefs.failed == {"R2"}
    assert beliefs.states == {0: "available", 1: "available"}
    assert beliefs.costs == {0: 4, 1: 2} and beliefs.capacity == 9.0
    assert beliefs.current is None and beliefs.emergency == {0}
    assert {r.id for r in beliefs.mission.robots} == {"R1", "R2"}


def test_auction_decision_raises_select_for_the_ect_first_task() -> None:
    agents = make({"R1": {0: 5, 1: 2}, "R2": {0: 6, 1: 3}}, [task(0), task(1)])
    out = agents["R1"].tick(0.0)
    assert agents["R1"].state(1) is S.SELF_AUCTIONED and agents["R1"].state(0) is S.AVAILABLE
    assert {m.type for m in out} == {MsgType.AUCTION}


def test_the_priority_rule_is_configurable() -> None:
    costs = {"R1": {0: 5, 1: 2}, "R2": {0: 6, 1: 3}}
    agent = make(costs, [task(0), task(1)], selector=DptssSelector("LPT"))["R1"]
    agent.tick(0.0)
    assert agent.state(0) is S.SELF_AUCTIONED


def test_direct_flag_matches_the_spec_sole_candidate() -> None:
    agent = make({"R1": {0: 1}, "R2": {0: 2}}, [task(0)])["R1"]
    agent.suspect("R2")
    decision = DptssSelector().decide(agent)
    assert decision.choice is Choice.AUCTION and decision.direct
    agent.tick(0.0)
    assert agent.state(0) is S.SELF_INEXEC  # DirectExecute


def test_capacity_left_bounds_the_selection() -> None:
    agents = make({"R1": {0: 1}, "R2": {0: 2}}, [task(0, reqcs=5.0)], capacity=3.0)
    assert DptssSelector().decide(agents["R1"]).choice is Choice.IDLE
    # nothing announced (a beacon says only that R1 is alive)
    assert [m for m in agents["R1"].tick(0.0) if m.type is not MsgType.MY_LOCATION] == []


def test_consumed_capacity_is_subtracted_after_achievement() -> None:
    agent = make({"R1": {0: 1}, "R2": {0: 2}}, [task(0, reqcs=2.0)], capacity=3.0)["R1"]
    agent.suspect("R2")
    agent.tick(0.0)
    agent._local(0, LocalTaskEvent.ACHIEVE)
    assert agent.capacity_left() == 1.0


def test_current_task_is_continued_and_nothing_is_announced() -> None:
    agents = make({"R1": {0: 1, 1: 1}, "R2": {0: 2, 1: 2}}, [task(0), task(1)])
    agent = agents["R1"]
    agent.tick(0.0)
    held = agent.current()
    assert held is not None and DptssSelector().beliefs(agent).current == held
    assert agent.selector(agent) is None


def leader_info(task_id: int, costliest: str, cost: float) -> Message:
    return Message(
        MsgType.LEADER_INFO,
        "R2",
        "R4",
        task_id,
        frozenset({costliest}),
        1.0,
        ((costliest, cost),),
        0.0,
        frozenset({"A"}),
    )


def test_leader_info_feeds_a_join_decision_without_a_local_event() -> None:
    costs = {"R1": {0: 3, 1: 9}, "R2": {0: 1, 1: 9}, "R4": {0: 2, 1: 9}}
    agents = make(costs, [task(0, 2), task(1, deps=(0,))])
    joiner = agents["R4"]
    joiner.quiet_until = math.inf  # busy elsewhere when LEADER_INFO arrives: no JOIN_REQUEST
    joiner.tasks[1].state = S.SELF_AUCTIONED
    assert joiner.receive(0.0, leader_info(0, "R1", 3.0)) == []
    assert joiner.leader_costs == {0: 3.0} and joiner.state(0) is S.OTHERS_INEXEC
    joiner.tasks[1].state = S.AVAILABLE
    decision = DptssSelector().decide(joiner)
    assert decision.choice is Choice.JOIN and decision.task == 0
    joiner.quiet_until = -math.inf
    assert joiner.selector(joiner) is None  # the spec has no local join event


def test_leader_info_without_members_forgets_the_coalition_cost() -> None:
    agents = make({"R2": {0: 1}, "R4": {0: 2}}, [task(0, 2)])
    agent = agents["R4"]
    agent.receive(0.0, leader_info(0, "R1", 3.0))
    empty = Message(MsgType.LEADER_INFO, "R2", "R4", 0, caps=frozenset({"A"}))
    agent.receive(0.0, empty)
    assert agent.leader_costs == {}


def test_idle_under_false_suspicion_is_retaken_as_if_nobody_failed() -> None:
    agents = make({"R1": {0: 1}, "R2": {0: 2}}, [task(0, 2)])
    agent = agents["R1"]
    agent.suspect("R2")
    agent.tick(0.0)
    assert agent.state(0) is S.SELF_AUCTIONED  # the AUCTION lets R2 be heard again


def test_robots_learnt_from_messages_count_as_suitable() -> None:
    agents = make({"R1": {0: 1}}, [task(0)])
    agent = agents["R1"]
    info = task(1, 2)
    hello = Message(MsgType.EXECUTING, "R9", "R1", 0, caps=frozenset({"A"}))
    agent.receive(0.0, hello)
    agent.add_task(info)
    mission = DptssSelector().mission(agent)
    assert {r.id for r in mission.robots} == {"R1", "R9"} and {t.id for t in mission.tasks} == {
        0,
        1,
    }


def test_a_task_needing_unknown_robots_is_left_out() -> None:
    agent = make({"R1": {0: 1}}, [task(0)])["R1"]
    agent.add_task(task(1, 2))
    agent.add_task(task(2, deps=(1,)))
    assert {t.id for t in DptssSelector().mission(agent).tasks} == {0}
