"""A headless team run: N agents over the in-memory network, with the kinematic stand-in.

`run_team` gives every robot of a mission a `RobotAgent`, connects them through a seeded
`demircf.network.Network` and steps time in ticks: copies due by then are delivered, then
every live robot ticks with what the stand-in lets it perceive. A task completes after
its cost in ticks (the Closest Cost of Eq. 5.3 over the robot's speed, at least one)
while reqno robots execute it. Same mission, seed and faults → same run. The Box2D
simulator replaces the stand-in later.
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Iterable, Set
from dataclasses import dataclass

from demircf.agent import RobotAgent, Timing
from demircf.costs import closest_cost
from demircf.invariants import agree, believed_achieved
from demircf.messages import Message
from demircf.mission import Mission, Robot, Task
from demircf.network import Fault, LinkModel, Network
from demircf.priority import DEFAULT_RULE, Rule
from demircf.selection import DptssSelector
from demircf.standin import StandIn


def travel_cost(robot: Robot, task: Task) -> float:
    """CC (Eq. 5.3) from the robot's start to the task's location; 1 without a location."""
    location = task.relinfo.location
    if location is None:
        return 1.0
    return float(closest_cost(robot.start, [location])[0])


def work_ticks(robot: Robot, task: Task, tick: float) -> int:
    """Ticks the stand-in needs for `robot` to achieve `task`: its cost over its speed."""
    return max(1, math.ceil(travel_cost(robot, task) / robot.speed / tick))


def _own_cost(robot: Robot) -> Callable[[Task], float]:
    def cost(task: Task) -> float:
        return travel_cost(robot, task)

    return cost


@dataclass(frozen=True)
class Summary:
    """What a team run achieved.

    Attributes:
        achieved: tasks really achieved.
        agreed: whether the live robots agree on the achieved tasks at the end.
        time: the mission time at the end.
        messages: copies the agents sent.
        delivered: copies delivered.
    """

    achieved: frozenset[int]
    agreed: bool
    time: float
    messages: int
    delivered: int


def run_team(
    mission: Mission,
    seed: int = 0,
    link: LinkModel | None = None,
    faults: Iterable[Fault] = (),
    crashes: dict[str, float] | None = None,
    timing: Timing | None = None,
    tick: float = 1.0,
    max_time: float = 1000.0,
    untraversable: Set[int] = frozenset(),
    rule: Rule = DEFAULT_RULE,
) -> Summary:
    """Run the mission to the end (every task achieved and agreed on) or to `max_time`.

    `crashes` maps a robot to the time it fails (fail-stop); `rule` is the DPTSS priority
    rule of every robot (§4.5.1.2).
    """
    timing = timing or Timing(beacon=5.0)
    robots = {robot.id: robot for robot in mission.robots}
    agents = {
        name: RobotAgent(robot, mission, _own_cost(robot), timing, DptssSelector(rule), seed)
        for name, robot in robots.items()
    }
    network: Network[Message] = Network(robots, random.Random(seed), link, faults)
    world = StandIn(
        {task.id: task for task in mission.tasks},
        lambda name, task: work_ticks(robots[name], task, tick),
        untraversable,
    )
    crashes = crashes or {}
    alive = set(robots)
    now = 0.0
    while now <= max_time:
        network.advance(now)
        alive = {name for name in robots if crashes.get(name, math.inf) > now}
        for name in sorted(alive):
            agent = agents[name]
            out = [
                m
                for env in network.endpoint(name).receive()
                for m in agent.receive(now, env.payload)
            ]
            out += agent.tick(now, world.perceive(name, agents, alive))
            for msg in out:
                network.post(name, msg.dst, msg)
        goal = frozenset(world.specs) - world.untraversable
        if goal <= world.done and all(goal <= believed_achieved(agents[r]) for r in alive):
            break
        now += tick
    return Summary(
        achieved=frozenset(world.done),
        agreed=agree(agents, alive),
        time=now,
        messages=sum(agent.counters.sent for agent in agents.values()),
        delivered=sum(agent.counters.received for agent in agents.values()),
    )
