"""A headless team run: N agents over the in-memory network, with the kinematic stand-in.

`run_team` gives every robot of a mission a `RobotAgent`, connects them through a seeded
`demircf.harness.network.Network` and steps time in ticks: copies due by then are
delivered (a robot that crashed since the last tick crashes on the network at its time,
which drops its links' copies), then every live robot ticks with what the stand-in lets
it perceive. A robot needs, for a task it starts, the distance from where it stands then
to the task over its speed, in ticks (at least one); the stand-in moves it there and
counts its path. Each robot's costs, rough schedule and selection come from a
`demircf.runtime.rough.RoughPlanner` under the bid rule and objective of the run,
reading robots' latest positions (and, for the time objective, the lengths they have
driven) from the stand-in; after its tick a robot's planner works on its plan for a
bounded slice (`RoughPlanner.think`). Same mission, seed and faults → same run. The
Box2D simulator replaces the stand-in later.
"""

from __future__ import annotations

import math
import random
from collections.abc import Iterable, Set
from dataclasses import dataclass, field

from demircf.harness.invariants import agree, believed_achieved
from demircf.harness.network import Fault, LinkModel, Network
from demircf.harness.standin import StandIn
from demircf.mission.model import OWN_COSTS, BidRule, Mission, Objective, Point, Robot, Task
from demircf.runtime.agent import RobotAgent, Timing
from demircf.runtime.messages import Message
from demircf.runtime.priority import DEFAULT_RULE, Rule
from demircf.runtime.rough import RoughPlanner
from demircf.runtime.selection import DptssSelector


def work_ticks(robot: Robot, here: Point, task: Task, tick: float) -> int:
    """Ticks `robot`, standing at `here`, needs to reach `task`: distance over speed."""
    location = task.relinfo.location
    distance = 1.0 if location is None else math.dist(here, location)
    return max(1, math.ceil(distance / robot.speed / tick))


@dataclass(frozen=True)
class Summary:
    """What a team run achieved.

    Attributes:
        achieved: tasks really achieved.
        agreed: whether the live robots agree on the achieved tasks at the end.
        time: the mission time at the end.
        messages: copies the agents sent.
        delivered: copies delivered.
        paths: the length each robot drove.
        visits: the robot that achieved each achieved task.
        finished: the time each achieved task was achieved.
    """

    achieved: frozenset[int]
    agreed: bool
    time: float
    messages: int
    delivered: int
    paths: dict[str, float] = field(default_factory=dict)
    visits: dict[int, str] = field(default_factory=dict)
    finished: dict[int, float] = field(default_factory=dict)

    @property
    def total_path(self) -> float:
        """The team's total path length (the objective of Algorithm 5)."""
        return sum(self.paths.values())

    @property
    def makespan(self) -> float:
        """When the last achieved task was achieved (the objective of Algorithm 6)."""
        return max(self.finished.values(), default=0.0)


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
    bid: BidRule | None = None,
    objective: Objective | None = None,
    until_agreed: bool = True,
) -> Summary:
    """Run the mission to the end (every task achieved and agreed on) or to `max_time`.

    `crashes` maps a robot to the time it fails (fail-stop); `bid` and `objective` (by
    default the mission's, `Mission.rule`: insertion for a target-visiting mission; CC
    for the costs of any other) set every robot's rough schedule and costs
    (`demircf.runtime.rough`). Tasks with a location are
    selected by Algorithm 4 over the rough schedule; a mission with a task without one
    is selected by DPTSS with the priority `rule` (§4.5.1.2), costs by `bid` all the same.
    Without `until_agreed` the run ends as soon as every task is really achieved.
    """
    timing = timing or Timing(beacon=5.0)
    bid = bid or mission.rule or BidRule.CC
    objective = objective or mission.objective
    robots = {robot.id: robot for robot in mission.robots}
    world = StandIn(
        {task.id: task for task in mission.tasks},
        lambda name, task: work_ticks(robots[name], world.position(name), task, tick),
        untraversable,
        {name: robot.start for name, robot in robots.items()},
    )

    def positions() -> dict[str, Point]:
        return {name: world.position(name) for name in robots}

    def driven() -> dict[str, float]:
        return {name: world.driven(name) for name in robots}

    visiting = all(task.relinfo.location is not None for task in mission.tasks) and (
        mission.bid_field != OWN_COSTS
    )
    agents: dict[str, RobotAgent] = {}
    planners: dict[str, RoughPlanner] = {}
    for name, robot in robots.items():
        planner = planners[name] = RoughPlanner(name, bid, objective, positions, driven)
        selector = planner if visiting else DptssSelector(rule)
        responder = planner.cancels if visiting else None
        agents[name] = RobotAgent(
            robot, mission, planner.cost, timing, selector, seed, responder=responder
        )
        planner.bind(agents[name])
    network: Network[Message] = Network(robots, random.Random(seed), link, faults)
    finished: dict[int, float] = {}
    crashes = crashes or {}
    alive = set(robots)
    now = 0.0
    while now <= max_time:
        for name in sorted(alive, key=lambda r: (crashes.get(r, math.inf), r)):
            if crashes.get(name, math.inf) <= now:
                network.advance(max(crashes[name], network.now))
                network.crash(name)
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
            if visiting:
                planners[name].think()
            for msg in out:
                network.post(name, msg.dst, msg)
        for task in world.done - finished.keys():
            finished[task] = now
        goal = frozenset(world.specs) - world.untraversable
        if goal <= world.done and (
            not until_agreed or all(goal <= believed_achieved(agents[r]) for r in alive)
        ):
            break
        now += tick
    world.settle()
    return Summary(
        achieved=frozenset(world.done),
        agreed=agree(agents, alive),
        time=now,
        messages=sum(agent.counters.sent for agent in agents.values()),
        delivered=sum(agent.counters.received for agent in agents.values()),
        paths=dict(world.paths),
        visits=dict(world.visits),
        finished=finished,
    )
