"""The world of a multi-process run (§7.3): `sim.runner.Run` with its agents elsewhere.

`WorldRun` is the simulator's run with every agent replaced by an `AgentMirror`, the
world's copy of what the agent last reported. Each tick, in the runner's order
(`sim.runner`): the faults due are applied (a crash asks for the agent's process to be
killed, an arrival for one to be started), then the world publishes the clock through
its `WorldLink`: the simulated time, the bodies' positions and each robot's perception
(the task its controller achieved or found unachievable, the one it must abandon, the
online tasks it learnt of). Every live agent handles its copies, ticks and reports: its
beliefs (the mirror), the task it executes (the command "execute task T / stop" of the
agent↔body seam), the copies it sent and their fates at its fault layer. The world
waits for every report (a barrier a tick: the clock never runs ahead of an agent), then
runs the controllers for the tick's physics steps (`sim.dispatch`).

Hosted are the scenarios whose controllers and sensing need nothing of an agent but its
command: `hosting_problem` names what keeps the others out (online sensing,
MCM surveys, split searches and divers hand tasks to agents from the middle of their
ticks in `sim.runner`).
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from demircf.mission.model import DepKind, Mission, Point, Robot, Task
from demircf.runtime.agent import RobotBelief, TaskBelief
from demircf.runtime.messages import Message
from demircf.transport.lamport import LamportClock
from demircf.transport.wire import task_record
from generated.message_types import MsgType
from generated.robot_fsm import RobotState
from generated.task_fsm import EXCLUSIVE_TASK_STATES, TaskState, TaskTimer
from sim.radio import Radio, RadioConfig, RadioEvent
from sim.runner import Run
from sim.scenario import Scenario


def hosting_problem(scenario: Scenario) -> str | None:
    """Why the world process cannot host `scenario` (None: it can)."""
    if scenario.discover:
        return "online sensing (discover rules) hands tasks to agents mid-tick"
    if scenario.mcm.regions:
        return "an MCM survey by regions cuts tasks from the agents' beliefs"
    if scenario.divers:
        return "divers and their weapons act on the agents' coalitions"
    if any(scenario.controller(t.type) == "search" for t in scenario.mission.tasks):
        return "a split search is re-split from the agents' beliefs"
    return None


class WorldLink(Protocol):
    """The world's side of the agent↔body seam (README, "Running as processes")."""

    def start(self, missions: dict[str, dict[str, Any]], now: float) -> None:
        """Have each robot's agent started with its mission (robot -> mission); return
        once they are all ready."""
        ...

    def tick(self, clock: dict[str, Any]) -> dict[str, dict[str, Any]]:
        """Publish `clock` and return the report of every robot it names alive."""
        ...

    def kill(self, robot: str) -> None:
        """Have `robot`'s process killed (a crash); return once it is dead."""
        ...


@dataclass
class AgentMirror:
    """What the world knows of an agent: its last report (the views `sim.dispatch` and
    `sim.outcome` read of a `RobotAgent`)."""

    robot: Robot
    specs: Mapping[int, Task]
    tasks: dict[int, TaskBelief] = field(default_factory=dict)
    robots: dict[str, RobotBelief] = field(default_factory=dict)
    coal: frozenset[str] = frozenset()
    rendezvous: int | None = None
    """Where the agent goes to meet its partners (`RobotAgent.rendezvous`)."""

    def update(self, report: Mapping[str, Any]) -> None:
        """Take the beliefs of `report`."""
        self.tasks = {
            int(t): TaskBelief(
                TaskState(s), owner, None if timer is None else TaskTimer(timer), expires
            )
            for t, (s, owner, timer, expires) in report["tasks"].items()
        }
        self.robots = {
            r: RobotBelief(RobotState(state), frozenset(caps))
            for r, (state, caps) in report["robots"].items()
        }
        self.coal = frozenset(report["coal"])
        self.rendezvous = report.get("rendezvous")

    def reqno(self, task: int) -> int:
        """The task's reqno."""
        return self.specs[task].reqno

    def state(self, task: int) -> TaskState:
        """The agent's task state of `task`."""
        return self.tasks[task].state

    def capable(self, task: int) -> bool:
        """Spec `Capable(r, t)`."""
        return self.specs[task].reqcap <= self.robot.capabilities

    def failed(self) -> frozenset[str]:
        """Robots the agent believes failed."""
        return frozenset(r for r, b in self.robots.items() if b.state is RobotState.FAILED)

    def deps_believed_achieved(self, task: int) -> bool:
        """Spec `DepsBelievedAchieved(r, t)`."""
        hard = self.specs[task].predecessors(DepKind.HARD)
        return all(h in self.tasks and self.tasks[h].state is TaskState.ACHIEVED for h in hard)

    def current(self) -> int | None:
        """The task in an exclusive state, if any."""
        return next((t for t, b in self.tasks.items() if b.state in EXCLUSIVE_TASK_STATES), None)


class RemoteRadio(Radio[Any]):
    """The radio of a launched run: the agents' fault layers carry the copies; this
    keeps their reported fates (`trace`) and has a crashed robot's process killed."""

    def __init__(
        self,
        config: RadioConfig,
        position: Callable[[str], Point],
        link: WorldLink,
        robots: Sequence[str],
    ) -> None:
        super().__init__(config, position, random.Random(0))
        self.link = link
        self.last_due: dict[str, float] = {}
        for robot in robots:
            self.attach(robot)

    def detach(self, robot: str) -> None:
        """`robot` crashes: its process is killed (SIGKILL from the launcher)."""
        super().detach(robot)
        self.link.kill(robot)

    def in_flight_until(self, robot: str) -> float | None:
        """When the last copy `robot` sent is due at its receiver, as it reported."""
        return self.last_due.get(robot)


def mission_record(mission: Mission, unknown: Sequence[str]) -> dict[str, Any]:
    """What an agent starts with: the tasks it knows and the robots present."""
    return {
        "tasks": [task_record(t) for t in mission.tasks],
        "robots": [r.id for r in mission.robots],
        "unknown": sorted(unknown),
    }


class WorldRun(Run):
    """A seeded run of `scenario` whose agents are processes behind `link`."""

    def __init__(self, scenario: Scenario, seed: int, link: WorldLink) -> None:
        self.link = link
        self.lamport = LamportClock()
        self.stamps: list[int] = []
        self._starting: list[tuple[str, dict[str, Any]]] = []
        self._ready = False
        self.frames_by: dict[str, int] = {}
        self.reports: dict[str, dict[str, Any]] = {}
        super().__init__(scenario, seed)
        self.radio = RemoteRadio(scenario.radio, self.world.position, link, self.radio.robots)
        link.start(dict(self._starting), 0.0)
        self._ready = True

    def _join(self, robot: Robot) -> None:
        """`robot`'s body joins the world and its agent the run."""
        mission, known = self._join_body(robot)
        self._enlist(robot, AgentMirror(robot, self.specs), known)
        record = mission_record(mission, sorted(self.unknown[robot.id]))
        if self._ready:
            self.link.start({robot.id: record}, self.now)
        else:
            self._starting.append((robot.id, record))

    def _agents(self) -> None:
        """One tick of every live agent, in their processes (module docstring)."""
        self._stamp_lines()
        percepts: dict[str, dict[str, Any]] = {}
        jobs: dict[str, tuple[int | None, bool]] = {}
        for name in sorted(self.alive):
            job, done, lost, failed = self._job_outcome(name)
            abandon = None
            if failed and job is not None:
                self.jobs.pop(name, None)
                self.log({"ev": "abandon", "robot": name, "task": job.task, "reason": job.reason})
                abandon, job = job.task, None
            percepts[name] = {
                "achieved": [job.task] if done and job else [],
                "unachievable": [job.task] if lost and job else [],
                "abandon": abandon,
                "new_tasks": [task_record(t) for t in self.pending[name]],
            }
            self.pending[name] = []
            jobs[name] = (job.task if job else None, done)
        world = self.world
        bodies = {r: list(world.position(r)) for r in sorted(world.robots)}
        bodies.update({i: list(world.position(i)) for i in sorted(world.items)})
        clock = {
            "tick": round(self.now / self.scenario.tick),
            "now": self.now,
            "alive": sorted(self.alive),
            "bodies": bodies,
            "percepts": percepts,
            "frames": dict(sorted(self.frames_by.items())),
            "lamport": self.lamport.tick(),
        }
        reports = self.link.tick(clock)
        for name in sorted(self.alive):
            self._apply(name, reports[name], *jobs[name])

    def _apply(self, name: str, report: Mapping[str, Any], task: int | None, done: bool) -> None:
        """Take `name`'s report of this tick."""
        self.lamport.observe(int(report["lamport"]))
        mirror = self.agents[name]
        assert isinstance(mirror, AgentMirror)
        mirror.update(report)
        self.reports[name] = dict(report)
        self.frames_by[name] = int(report["frames_sent"])
        for kind, count in report["messages"].items():
            self.messages[kind] += int(count)
        for kind, count in report["on_air"].items():
            self.on_air[kind] += int(count)
        for src, dst, kind, about in report["sends"]:
            self.log({"ev": "send", "src": src, "dst": dst, "type": kind, "task": about})
        assert isinstance(self.radio, RemoteRadio)
        for t, ev, src, dst, kind, about, reason in report["events"]:
            payload = Message(MsgType(kind), src, dst, int(about))
            self.radio.trace.append(RadioEvent(float(t), ev, src, dst, payload, reason))
        if report.get("last_due") is not None:
            self.radio.last_due[name] = float(report["last_due"])
        if done and task is not None and task in report["newly_achieved"]:
            self.injector.count_achieved(name)

    def _stamp_lines(self) -> None:
        """Give the world's own trace lines (the crashes) their Lamport stamps."""
        while len(self.stamps) < len(self.recorder.lines):
            self.stamps.append(self.lamport.tick())


def link_config_of(scenario: Scenario) -> dict[str, float]:
    """The fault layer's `LinkConfig` fields for `scenario`'s radio."""
    radio = scenario.radio
    air = 0.0 if math.isinf(radio.baud) else radio.air_time
    return {
        "range_m": radio.range_m,
        "loss": radio.loss,
        "latency": radio.latency,
        "air_time": air,
        "buffer_frames": max(1, radio.buffer_bytes // radio.frame_bytes),
    }
