"""A coalition partner's silence is the coalition's business first (§4.7): the failure
belief of Table 4.5 does not cut a joint execution shorter than the lost-partner timer
(Fig. 7.3's scenario 2 under a loss of 0.5, where a 10 s silence broke long pushes)."""

from __future__ import annotations

import math

from demircf.mission.model import Mission, Robot, Task
from demircf.runtime.agent import RobotAgent, Timing
from demircf.runtime.messages import Message
from generated.message_types import MsgType
from generated.robot_fsm import RobotState
from generated.task_fsm import LocalTaskEvent, TaskState

TIMING = Timing(
    auction_deadline=2.0,
    holder_timeout=30.0,
    silence=10.0,
    coalition_timeout=20.0,
    beacon=None,
    retry=100.0,
)


def coalition() -> tuple[dict[str, RobotAgent], RobotAgent, str, str]:
    """R3 auctions the two-robot task 0 and forms a coalition; the member is synced.
    Returns the agents, the member, its leader and the robot outside the coalition."""
    costs = {"R1": {0: 3.0}, "R2": {0: 1.0}, "R3": {0: 6.0}}
    robots = [Robot(r, frozenset({"A"}), 1.0, (0.0, 0.0)) for r in costs]
    mission = Mission([Task(0, "T", frozenset({"A"}), (), 2)], robots)
    agents = {
        r.id: RobotAgent(r, mission, lambda task, row=costs[r.id]: row[task.id], TIMING)
        for r in robots
    }
    queue: list[Message] = []
    auctioneer = agents["R3"]
    auctioneer._local(0, LocalTaskEvent.SELECT)
    queue += auctioneer._flush()
    for now, name in ((0.0, None), (2.5, "R3")):
        if name is not None:
            for agent in agents.values():
                agent.quiet_until = math.inf
            queue += agents[name].tick(now)
        while queue:
            msg = queue.pop(0)
            queue += agents[msg.dst].receive(now, msg)
    member = next(
        a for a in agents.values() if a.state(0) is TaskState.AWARDED and a.owner(0) != a.me
    )
    leader = member.owner(0)
    assert leader is not None
    member.tick(3.0)
    member.receive(3.0, Message(MsgType.SYNCHRONIZATION, leader, member.me, 0, sent_at=3.0))
    outsider = next(r for r in agents if r not in {leader, member.me})
    return agents, member, leader, outsider


def test_a_silent_partner_is_not_believed_failed_before_the_coalition_timeout() -> None:
    _, member, leader, outsider = coalition()
    assert member.state(0) is TaskState.SELF_INEXEC and leader in member.partners()
    heard = member.robots[leader].heard
    member.tick(heard + TIMING.silence + 2.0)
    # The robot outside the coalition is believed failed after `silence` ...
    assert member.robots[outsider].state is RobotState.FAILED
    # ... the partner, as silent, is not: the member keeps executing with it.
    assert member.robots[leader].state is not RobotState.FAILED
    assert member.state(0) is TaskState.SELF_INEXEC


def test_a_partner_silent_past_the_coalition_timeout_is_given_up() -> None:
    _, member, leader, _ = coalition()
    heard = member.robots[leader].heard
    for now in range(4, int(heard + TIMING.coalition_timeout + TIMING.silence) + 3):
        member.tick(float(now))
    assert member.state(0) is not TaskState.SELF_INEXEC
    assert member.robots[leader].state is RobotState.FAILED
