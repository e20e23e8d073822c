"""The capacity a robot keeps for its critical tasks, on its own choice and on others'
auctions (Algorithms 8 and 9, §7.2.1; `dptss.fits`, `selection.Reservation`)."""

from __future__ import annotations

import dataclasses

import pytest

from demircf.mission.model import Dependency, Mission, RelInfo, Robot, Task
from demircf.runtime.agent import RobotAgent, Timing
from demircf.runtime.dptss import (
    RESERVE_PENALTY,
    Beliefs,
    Choice,
    criticality,
    decide,
    fits,
    rough_schedule,
    task_sets,
)
from demircf.runtime.messages import Message
from demircf.runtime.selection import DptssSelector, Reservation
from generated.message_types import MsgType
from generated.task_fsm import TaskState


def robot(robot_id: str, *caps: str, capacity: float | None = None) -> Robot:
    return Robot(robot_id, frozenset(caps), 1.0, (0.0, 0.0), capacity)


def task(task_id: int, cap: str, *deps: str, reqcs: float = 1.0) -> Task:
    deplist = tuple(Dependency.parse(dep) for dep in deps)
    return Task(task_id, "VISIT", frozenset({cap}), deplist, 1, RelInfo(reqcs=reqcs))


@pytest.fixture
def fig7_4() -> Mission:
    """Fig. 7.5's chain: push (any robot) -> pick up -> deliver (gripper) -> inspect
    (camera); each task takes one unit. G is the only gripper, C the only camera."""
    team = [
        robot("G", "BUMPER", "GRIPPER", capacity=2.0),
        robot("C", "BUMPER", "CAMERA", capacity=2.0),
        robot("B", "BUMPER", capacity=2.0),
    ]
    tasks = [
        task(0, "BUMPER"),
        task(1, "GRIPPER", "H0"),
        task(2, "GRIPPER", "H1"),
        task(3, "CAMERA", "H2"),
    ]
    return Mission(tasks, team)


def test_a_task_only_one_robot_can_do_is_critical_even_while_others_hold_it(
    fig7_4: Mission,
) -> None:
    held = Beliefs(fig7_4, "G", states={0: "others_auctioned", 1: "others_auctioned"})
    assert criticality(held, 1) == 1.0
    assert criticality(held, 0) == pytest.approx(1 / 3)
    lost_two = dataclasses.replace(held, failed=frozenset({"C", "B"}))
    assert criticality(lost_two, 0) == 1.0


def test_the_reservation_keeps_the_gripper_off_the_push(fig7_4: Mission) -> None:
    gripper = Beliefs(fig7_4, "G", capacity=2.0)
    # L_C = [1, 2] takes both units: the push (P_ct = 1/3) no longer fits ...
    assert not fits(gripper, 0)
    # ... also when another robot auctions it (others_auctioned is no eligible state).
    assert not fits(dataclasses.replace(gripper, states={0: "others_auctioned"}), 0)
    # Its critical tasks fit, and so does the push with a unit to spare.
    assert fits(gripper, 1) and fits(gripper, 2)
    assert fits(dataclasses.replace(gripper, capacity=3.0), 0)
    # The camera robot reserves one unit for its inspection and can push with the other.
    assert fits(Beliefs(fig7_4, "C", capacity=2.0), 0)
    assert not fits(Beliefs(fig7_4, "C", capacity=1.0), 0)


def test_an_unachievable_mission_frees_the_capacity_and_more_is_never_taken(
    fig7_4: Mission,
) -> None:
    # One unit cannot cover both critical tasks: the mission is believed unachievable
    # and R is the whole capacity (Algorithm 8), so the push fits ...
    assert fits(Beliefs(fig7_4, "G", capacity=1.0), 0)
    # ... but not a task needing more than the robot has left, critical or not.
    assert not fits(Beliefs(fig7_4, "G", capacity=0.5), 1)
    assert not fits(Beliefs(fig7_4, "G", capacity=0.5), 0)


def test_the_current_task_and_unlimited_capacity_always_fit(fig7_4: Mission) -> None:
    assert fits(Beliefs(fig7_4, "G"), 0)
    busy = Beliefs(fig7_4, "G", states={0: "self_inexec"}, capacity=0.0, current=0)
    assert fits(busy, 0)


TIMING = Timing(auction_deadline=2.0, holder_timeout=10.0, silence=20.0, retry=100.0)


def agents(mission: Mission, costs: dict[str, dict[int, float]]) -> dict[str, RobotAgent]:
    return {
        r.id: RobotAgent(r, mission, lambda t, row=costs[r.id]: row[t.id], TIMING)
        for r in mission.robots
    }


COSTS = {
    "G": {0: 1.0, 1: 1.0, 2: 1.0, 3: 9.0},
    "C": {0: 2.0, 1: 9.0, 2: 9.0, 3: 1.0},
    "B": {0: 3.0, 1: 9.0, 2: 9.0, 3: 9.0},
}


def test_a_bid_for_a_task_the_reservation_leaves_out_loses_to_every_other(
    fig7_4: Mission,
) -> None:
    team = agents(fig7_4, COSTS)
    gripper = team["G"]
    # G is cheapest for the push, but its own choice leaves it idle ...
    assert DptssSelector().decide(gripper).task is None
    announce = Message(MsgType.AUCTION, "B", "G", 0, cost=3.0, caps=frozenset({"BUMPER"}))
    out = gripper.receive(0.0, announce)
    # ... and the BID it still sends (spec CanBid) carries the reservation penalty.
    (bid,) = [m for m in out if m.type is MsgType.BID]
    assert bid.cost == COSTS["G"][0] + RESERVE_PENALTY
    assert gripper.state(0) is TaskState.OTHERS_AUCTIONED
    # Its critical tasks keep their plain costs.
    assert gripper.cost("G", 1) == COSTS["G"][1]


def test_the_push_goes_to_the_cheapest_robot_it_fits(fig7_4: Mission) -> None:
    team = agents(fig7_4, COSTS)
    camera = team["C"]
    out = camera.tick(0.0)
    assert camera.state(0) is TaskState.SELF_AUCTIONED
    for copy in out:
        if copy.type is MsgType.AUCTION:
            for reply in team[copy.dst].receive(0.1, copy):
                if reply.type is MsgType.BID:
                    camera.receive(0.2, reply)
    camera.tick(TIMING.auction_deadline + 0.5)
    # G's bid (1 + penalty) and B's (3) both lose to C's own cost of 2.
    assert camera.state(0) in {TaskState.SELF_INEXEC, TaskState.AWARDED}
    assert camera.owner(0) == "C"


def test_the_reservation_is_not_asked_for_a_robot_without_capacity(fig7_4: Mission) -> None:
    free = robot("G", "BUMPER", "GRIPPER")
    mission = Mission(fig7_4.tasks, [free, *fig7_4.robots[1:]])
    agent = agents(mission, COSTS)["G"]
    assert agent.cost("G", 0) == COSTS["G"][0]
    assert Reservation().fits(agent, 0)


def test_a_task_no_live_robot_suits_is_not_critical(fig7_4: Mission) -> None:
    """P_ct (Algorithm 9) of a task whose every suitable robot is believed failed is 0,
    not a division by zero: it goes in nobody's critical task list."""
    lost_gripper = Beliefs(fig7_4, "C", failed=frozenset({"G"}))
    assert criticality(lost_gripper, 1) == 0.0
    assert criticality(lost_gripper, 3) == 1.0


def test_a_task_at_the_critical_threshold_is_critical(fig7_4: Mission) -> None:
    """P_ct >= 0.5 puts a task in L_C (Algorithm 9): with one of the three robots
    believed failed, the push (reqno 1) has P_ct = 1/2 and is critical for the gripper
    robot, after the PICKUP and DELIVER only it can do."""
    two_left = Beliefs(fig7_4, "G", failed=frozenset({"B"}), capacity=2.0)
    assert criticality(two_left, 0) == 0.5
    assert task_sets(two_left).critical == (1, 2, 0)


def test_a_shared_critical_task_that_no_longer_fits_is_left_to_the_other_robot(
    fig7_4: Mission,
) -> None:
    """Fig. 7.4 at loss 0.5: the gripper robot believes the pusher failed (a silence,
    not a crash), so the push it could leave to the bumper-only robot turns critical
    (P_ct = 1/2). Its PICKUP and DELIVER, which only it can do, take both its units: the
    mission stays achievable, the push is not reserved and the robot neither auctions
    it nor bids for it without the penalty; it would have had no unit for the DELIVER."""
    two_left = Beliefs(fig7_4, "G", failed=frozenset({"C"}), capacity=2.0)
    schedule = rough_schedule(two_left)
    assert schedule.achievable and schedule.reserve == 0.0
    assert schedule.reserved == {1, 2}
    assert schedule.order[0] == 0 and schedule.selected is None
    assert decide(two_left).choice is Choice.IDLE
    assert not fits(two_left, 0)
    # As for a push another robot auctions (in no eligible set, placed in L_C by P_ct).
    assert not fits(dataclasses.replace(two_left, states={0: "others_auctioned"}), 0)
    # With a unit to spare after the DELIVER the push is reserved too.
    spare = dataclasses.replace(two_left, capacity=3.0)
    assert rough_schedule(spare).reserved == {0, 1, 2} and rough_schedule(spare).selected == 0
    assert fits(dataclasses.replace(spare, states={0: "others_auctioned"}), 0)


def test_a_task_only_the_robot_can_do_that_does_not_fit_makes_the_mission_unachievable(
    fig7_4: Mission,
) -> None:
    """Algorithm 8: with both other robots believed failed the push is as indispensable
    (P_ct = 1) as the PICKUP and DELIVER; the three do not fit in two units, the mission
    is believed unachievable, the reservation is dropped and the robot pushes."""
    alone = Beliefs(fig7_4, "G", failed=frozenset({"B", "C"}), capacity=2.0)
    schedule = rough_schedule(alone)
    assert not schedule.achievable and schedule.reserve == 2.0
    assert schedule.reserved == {0, 1, 2}
    assert (decide(alone).choice, decide(alone).task) == (Choice.AUCTION, 0)
    assert fits(alone, 0)


def test_a_task_at_the_threshold_takes_its_place_in_the_critical_list() -> None:
    """`fits` places a task of P_ct exactly 0.5 in L_C, in its order (Algorithm 9: P_ct
    >= 0.5 is critical): of two such pushes and one unit, the first in L_C is reserved
    and fits, the second is left to the other robot. Taken as not critical, the first
    would have to fit beside the second's reservation, and would not."""
    team = [robot("P", "BUMPER", capacity=1.0), robot("Q", "BUMPER", capacity=1.0)]
    pushes = Mission([task(0, "BUMPER"), task(1, "BUMPER")], team)
    beliefs = Beliefs(pushes, "P", capacity=1.0)
    assert criticality(beliefs, 0) == criticality(beliefs, 1) == 0.5
    assert task_sets(beliefs).critical == (0, 1)
    assert fits(beliefs, 0) and not fits(beliefs, 1)
