"""One agent of a multi-process run, whatever carries its copies and its clock (§7.3).

`RemoteAgent` holds a `RobotAgent` and its fault layer (`demircf.transport.links`). It
starts from the mission the world hands it (`start`) and then steps once a clock
(`step`): it moves its fault layer to the clock's time and the bodies' positions, drops
what a crashed robot still had in flight to it, handles the copies due, ticks with the
perception the clock brings and sends its output, copies that differ only by
addressee as one frame (as `sim.run_state.RunState.send` does). Its costs are the
simulator's (`sim.task_costs`), read from the bodies the clock publishes. Every trace
line it writes gets a Lamport stamp: past the clock's and past the stamp of the copy
it handles, and every frame it sends a stamp past its lines.
"""

from __future__ import annotations

import random
import time
from collections import Counter
from collections.abc import Mapping
from dataclasses import replace
from typing import Any, cast

from demircf.harness.windows import Blackout, LossWindow, Partition
from demircf.mission.model import Task
from demircf.runtime.agent import Perception, RobotAgent
from demircf.runtime.messages import Message
from demircf.runtime.rough import RoughPlanner
from demircf.runtime.trace import Line, TraceRecorder
from demircf.transport.lamport import LamportClock
from demircf.transport.links import FaultLayer, LinkConfig, TimedTransport, Windows
from demircf.transport.wire import task_from_record
from generated.task_fsm import TaskState
from sim.run_state import RunState
from sim.runner import build_agent, team_mission
from sim.scenario import Scenario
from sim.task_costs import task_cost
from sim.world_run import link_config_of


class _Bodies:
    """The world as the clock tells it: positions of the robots and the items."""

    def __init__(self, items: set[str]) -> None:
        self.at: dict[str, tuple[float, float]] = {}
        self.items = items
        self.divers: dict[str, Any] = {}

    def position(self, name: str) -> tuple[float, float]:
        return self.at[name]


class _NoSearch:
    def handles(self, task: Task) -> bool:
        return False


class _CostView:
    """The parts of a run `sim.task_costs.task_cost` reads, from the published bodies."""

    def __init__(self, items: set[str]) -> None:
        self.world = _Bodies(items)
        self.search = _NoSearch()
        self.survey = None
        self.repairing: set[str] = set()
        self.now = 0.0


class RemoteAgent:
    """Robot `robot`'s agent of `scenario` over `inner` (module docstring)."""

    def __init__(
        self, scenario: Scenario, robot: str, seed: int, inner: TimedTransport[Message]
    ) -> None:
        self.scenario = scenario
        self.robot = scenario.mission.robot(robot)
        self.seed = seed
        self.lamport = LamportClock()
        faults = scenario.faults
        windows = Windows(faults.of(Partition), faults.of(Blackout), faults.of(LossWindow))
        self.layer: FaultLayer[Message] = FaultLayer(
            inner,
            robot,
            LinkConfig(**link_config_of(scenario)),
            random.Random(f"{seed}:link:{robot}"),
            windows,
            self.lamport.tick,
        )
        self.view = _CostView({item.id for item in scenario.items})
        self.recorder = TraceRecorder(self.layer.reaches if self.layer.cuts else None)
        self.agent: RobotAgent | None = None
        self.planner: RoughPlanner | None = None
        self.stamped: list[tuple[int, Line]] = []
        self.tick_index = -1
        self.decisions: list[float] = []
        """Wall seconds each tick's handling took (copies, tick, sends)."""

    def start(self, mission: Mapping[str, Any]) -> None:
        """Build the agent from the world's `mission` record (`sim.world_run.mission_record`)."""
        tasks = [task_from_record(t) for t in mission["tasks"]]
        team = self.scenario.mission
        robots = [team.robot(r) for r in mission["robots"]]
        built = team_mission(self.scenario, tasks, robots)
        cost = task_cost(cast(RunState, self.view), self.robot.id)
        self.agent, self.planner = build_agent(
            self.scenario, self.robot, built, cost, self._positions, self.seed
        )
        self.agent.add_hook(self.recorder.hook(self.robot.id))

    def _positions(self) -> dict[str, tuple[float, float]]:
        alive = set(self.layer.peers) | {self.robot.id}
        return {r: p for r, p in self.view.world.at.items() if r in alive}

    def _stamp(self) -> None:
        lines = self.recorder.lines
        for line in lines:
            self.stamped.append((self.lamport.tick(), line))
        lines.clear()

    def step(self, clock: Mapping[str, Any]) -> dict[str, Any]:
        """One tick at `clock` (a `sim.world_run.WorldRun` clock); the report for the world."""
        agent = self.agent
        if agent is None:
            raise RuntimeError("step before start")
        started = time.perf_counter()
        self.lamport.observe(int(clock["lamport"]))
        self.tick_index = int(clock["tick"])
        now = float(clock["now"])
        self.view.now = now
        self.view.world.at = {n: (float(p[0]), float(p[1])) for n, p in clock["bodies"].items()}
        alive = set(clock["alive"])
        for robot in sorted(set(self.layer.peers) - alive):
            self.layer.detach(robot)
        self.layer.advance(now, self.view.world.at, alive)
        out: list[Message] = []
        for envelope, stamp in self.layer.receive_stamped():
            self.lamport.observe(stamp)
            out += agent.receive(now, envelope.payload)
            self._stamp()
        percept = clock["percepts"][self.robot.id]
        if percept["abandon"] is not None:
            out += agent.abandon_task(now, int(percept["abandon"]))
        seen = Perception(
            achieved=frozenset(int(t) for t in percept["achieved"]),
            unachievable=frozenset(int(t) for t in percept["unachievable"]),
            new_tasks=tuple(task_from_record(t) for t in percept["new_tasks"]),
        )
        before = {t for t, b in agent.tasks.items() if b.state is TaskState.ACHIEVED}
        out += agent.tick(now, seen)
        if self.planner is not None:
            self.planner.think()
        self._stamp()
        report = self._send(out)
        self.decisions.append(time.perf_counter() - started)
        newly = {t for t, b in agent.tasks.items() if b.state is TaskState.ACHIEVED} - before
        report.update(self.beliefs(), newly_achieved=sorted(newly), tick=self.tick_index)
        report["events"] = [
            [e.time, e.kind, e.src, e.dst, str(e.payload.type), e.payload.task, e.reason]
            for e in self.layer.take_events()
            if isinstance(e.payload, Message)
        ]
        report["last_due"] = self.layer.in_flight_until()
        report["lamport"] = self.lamport.tick()
        return report

    def _send(self, out: list[Message]) -> dict[str, Any]:
        messages: Counter[str] = Counter()
        on_air: Counter[str] = Counter()
        sends = []
        frames: dict[Message, list[tuple[str, Message]]] = {}
        for msg in out:
            messages[str(msg.type)] += 1
            frames.setdefault(replace(msg, dst=""), []).append((msg.dst, msg))
            sends.append([msg.src, msg.dst, str(msg.type), msg.task])
        for frame, copies in frames.items():
            on_air[str(frame.type)] += 1
            self.layer.transmit(copies)
        return {
            "messages": dict(messages),
            "on_air": dict(on_air),
            "sends": sends,
            "frames_sent": self.layer.frames_sent,
        }

    def beliefs(self) -> dict[str, Any]:
        """The agent's beliefs for the world's `sim.world_run.AgentMirror`."""
        agent = self.agent
        assert agent is not None
        return {
            "tasks": {
                str(t): [
                    str(b.state),
                    b.owner,
                    None if b.timer is None else str(b.timer),
                    b.expires,
                ]
                for t, b in sorted(agent.tasks.items())
            },
            "robots": {r: [str(b.state), sorted(b.caps)] for r, b in sorted(agent.robots.items())},
            "coal": sorted(agent.coal),
            "rendezvous": agent.rendezvous,
        }


class LocalLink:
    """A `sim.world_run.WorldLink` whose agents are `RemoteAgent`s of this process over a
    lossless loopback hub: the launched run's protocol without processes (tests, the
    in-process column of `bench.deploy`)."""

    def __init__(self, scenario: Scenario, seed: int) -> None:
        from demircf.transport.loopback import LoopbackHub

        self.scenario = scenario
        self.seed = seed
        self.hub: LoopbackHub[Message] = LoopbackHub()
        self.agents: dict[str, RemoteAgent] = {}
        self.killed: list[RemoteAgent] = []

    def start(self, missions: dict[str, dict[str, Any]], now: float) -> None:
        """Start each robot's agent at once."""
        for robot, mission in missions.items():
            agent = RemoteAgent(self.scenario, robot, self.seed, self.hub.endpoint(robot))
            agent.start(mission)
            self.agents[robot] = agent

    def tick(self, clock: dict[str, Any]) -> dict[str, dict[str, Any]]:
        """Step every live agent, in id order."""
        return {name: self.agents[name].step(clock) for name in clock["alive"]}

    def kill(self, robot: str) -> None:
        """Forget `robot`'s agent, as a killed process is gone."""
        agent = self.agents.pop(robot, None)
        if agent is not None:
            self.killed.append(agent)
