"""Run a scenario: unchanged agents over the radio, controllers in the Box2D world.

Time moves in agent ticks of `scenario.tick` seconds, each made of physics steps of
`scenario.dt`. At a tick: the faults due are applied, the radio delivers the copies due,
and every live robot handles its copies and ticks with what its controller came to since
the last tick (achieved, or unachievable when its goal cannot be reached). Its output
goes on the air as frames: copies that differ only by addressee are one broadcast
frame. Then each robot executing a task (task state self_inexec) runs the controller of
that task for the tick's physics steps. The run ends when every task is achieved and
every live robot believes so (or believes it unachievable), or at the time limit.
"""

from __future__ import annotations

import math
import random
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

from tqdm import tqdm

from demircf.agent import Perception
from demircf.costs import closest_cost
from demircf.messages import Message
from demircf.mission import Mission, Robot, Task
from demircf.network import Partition
from generated.task_fsm import TaskState
from sim.controllers import Controller, Outcome
from sim.faults import Arrive, Blackout, Crash, Loss, OnlineTask, Split, Trap
from sim.radio import Blackout as RadioBlackout
from sim.radio import LossWindow, Radio
from sim.scenario import Scenario
from sim.tasks import controller_for
from sim.tracing import Record, TracedAgent
from sim.world import World

_SETTLED = frozenset({TaskState.ACHIEVED, TaskState.UNACHIEVABLE})


@dataclass
class Job:
    """What a robot's controller is doing for a task, and how it came out."""

    task: int
    controller: Controller
    outcome: Outcome = Outcome.RUNNING
    reason: str = ""


@dataclass
class Result:
    """A finished run: the summary data, the trace and what rendering needs."""

    summary: dict[str, Any]
    trace: list[Record]
    world: World
    scenario: Scenario
    marks: list[dict[str, Any]] = field(default_factory=list)
    frames: list[dict[str, tuple[float, float]]] = field(default_factory=list)


class Run:
    """One seeded run of a scenario; `run()` steps it to the end."""

    def __init__(self, scenario: Scenario, seed: int, frame_every: int = 0) -> None:
        self.scenario = scenario
        self.seed = seed
        self.frame_every = frame_every
        self.trace: list[Record] = []
        self.world = self._build_world()
        faults = scenario.faults
        self.radio: Radio[Message] = Radio(
            scenario.radio,
            self.world.position,
            random.Random(f"{seed}:radio"),
            [Partition(f.groups, f.start, f.end) for f in faults.of(Split)],
            [RadioBlackout(f.start, f.end, frozenset(f.robots)) for f in faults.of(Blackout)],
            [LossWindow(f.start, f.end, f.loss) for f in faults.of(Loss)],
        )
        self.agents: dict[str, TracedAgent] = {}
        self.alive: set[str] = set()
        self.jobs: dict[str, Job] = {}
        self.truth: set[int] = set()
        self.unreachable: set[int] = set()
        self.achieved_by: Counter[str] = Counter()
        self.achievers: dict[int, list[str]] = {}
        self.messages: Counter[str] = Counter()
        self.marks: list[dict[str, Any]] = []
        self.frames: list[dict[str, tuple[float, float]]] = []
        self.released = {t.id for t in scenario.mission.tasks} - scenario.withheld()
        self.specs: dict[int, Task] = {t.id: t for t in scenario.mission.tasks}
        self.pending: dict[str, list[Task]] = {}
        self.now = 0.0
        late = scenario.late()
        for robot in scenario.mission.robots:
            if robot.id not in late:
                self._join(robot)

    # ---- building ----

    def _build_world(self) -> World:
        scenario = self.scenario
        world = World(self.seed, scenario.size, scenario.dt)
        for vertices in scenario.obstacles:
            world.add_obstacle(vertices)
        for box in scenario.boxes:
            world.add_box(box.id, box.at, box.size, box.mass, box.mu)
        for item in scenario.items:
            world.add_item(item.id, item.at)
        for mine in scenario.mines:
            world.add_mine(mine.id, mine.at, mine.kind)
        for diver in scenario.divers:
            world.add_diver(diver.id, diver.path, diver.speed)
        return world

    def _join(self, robot: Robot) -> None:
        scenario = self.scenario
        body = scenario.body(robot.id)
        self.world.add_robot(
            robot.id,
            robot.start,
            robot.capabilities,
            body.radius,
            robot.speed,
            body.max_force,
            body.mass,
        )
        late = scenario.late() - self.alive - {robot.id}
        present = [r for r in scenario.mission.robots if r.id not in late]
        mission = Mission(
            [self.specs[t] for t in sorted(self.released)],
            present,
            scenario.mission.capabilities,
            name=scenario.mission.name,
            world=scenario.mission.world,
        )
        agent = TracedAgent(robot, mission, self._cost(robot.id), scenario.timing, seed=self.seed)
        agent.attach_log(self.trace)
        self.agents[robot.id] = agent
        self.alive.add(robot.id)
        self.radio.attach(robot.id)
        self.pending[robot.id] = []

    def _cost(self, robot: str) -> Callable[[Task], float]:
        """Closest Cost (Eq. 5.3) from where the robot is now; pushing adds the box's way."""

        def cost(task: Task) -> float:
            here = self.world.position(robot)
            info = task.relinfo
            points = [p for p in (info.location, info.destination) if p is not None]
            if info.area:
                points = [info.area[0]]
            if not points:
                return 1.0
            way = float(closest_cost(here, [points[0]])[0])
            return way + (math.dist(points[0], points[1]) if len(points) == 2 else 0.0)

        return cost

    # ---- stepping ----

    def run(self, progress: bool = False) -> Result:
        """Step to completion or the time limit."""
        scenario = self.scenario
        ticks = math.ceil(scenario.time_limit / scenario.tick)
        steps = max(1, round(scenario.tick / scenario.dt))
        started = time.perf_counter()
        bar = tqdm(total=ticks, disable=not progress, unit="tick", desc=scenario.name)
        completed = False
        for index in range(ticks + 1):
            self.now = round(index * scenario.tick, 9)
            self._faults()
            self.radio.advance(self.now)
            self._agents()
            if self._complete():
                completed = True
                break
            self._controllers(steps)
            if self.frame_every and index % self.frame_every == 0:
                self.frames.append({r: self.world.position(r) for r in self.world.robots})
            bar.update(1)
        bar.close()
        self._radio_trace()
        return Result(
            self._summary(completed, time.perf_counter() - started),
            self.trace,
            self.world,
            scenario,
            self.marks,
            self.frames,
        )

    def _faults(self) -> None:
        now, tick = self.now, self.scenario.tick
        due = [f for f in self.scenario.faults.faults if _at(f) is not None and _due(f, now, tick)]
        for fault in due:
            if isinstance(fault, Crash) and fault.robot in self.alive:
                self._crash(fault.robot, "time")
            elif isinstance(fault, Trap) and fault.robot in self.alive:
                self.world.trap(fault.robot, fault.at + fault.duration)
                self._mark("trap", fault.robot, until=fault.at + fault.duration)
            elif isinstance(fault, Arrive) and fault.robot not in self.agents:
                self._join(self.scenario.mission.robot(fault.robot))
                self._mark("arrive", fault.robot)
            elif isinstance(fault, OnlineTask):
                self._release(fault)

    def _release(self, fault: OnlineTask) -> None:
        if fault.task is not None:
            task = self.specs[fault.task]
        else:
            task = Task(max(self.specs) + 1, fault.type)
            task = replace(task, relinfo=replace(task.relinfo, location=fault.location))
            self.specs[task.id] = task
        self.released.add(task.id)
        for robot in self.alive:
            self.pending[robot].append(task)
        self._log({"ev": "fault", "kind": "task", "task": task.id, "type": task.type})

    def _crash(self, robot: str, why: str) -> None:
        self.world.robot_crash(robot)
        self.radio.detach(robot)
        self.alive.discard(robot)
        job = self.jobs.pop(robot, None)
        executing = job.task if job and job.outcome is Outcome.RUNNING else None
        self._mark("crash", robot, why=why, executing=executing)

    def _mark(self, kind: str, robot: str, **extra: Any) -> None:
        x, y = self.world.position(robot)
        mark = {"kind": kind, "robot": robot, "t": self.now, "at": [round(x, 4), round(y, 4)]}
        self.marks.append({**mark, **extra})
        self._log({"ev": "fault", **mark, **extra})

    def _log(self, record: Record) -> None:
        self.trace.append({"t": self.now, **record})

    def _agents(self) -> None:
        for name in sorted(self.alive):
            agent = self.agents[name]
            out: list[Message] = []
            for envelope in self.radio.take_inbox(name):
                out += agent.receive(self.now, envelope.payload)
            job = self.jobs.get(name)
            done = job is not None and job.outcome is Outcome.DONE
            lost = job is not None and job.reason == "unreachable"
            seen = Perception(
                achieved=frozenset({job.task}) if done and job else frozenset(),
                unachievable=frozenset({job.task}) if lost and job else frozenset(),
                new_tasks=tuple(self.pending[name]),
            )
            self.pending[name] = []
            before = {t for t, b in agent.tasks.items() if b.state is TaskState.ACHIEVED}
            out += agent.tick(self.now, seen)
            self._send(name, out)
            if done and job and job.task in agent.tasks:
                newly = {t for t, b in agent.tasks.items() if b.state is TaskState.ACHIEVED}
                if job.task in newly - before:
                    self._count_achieved(name, job.task)

    def _count_achieved(self, robot: str, task: int) -> None:
        self.achieved_by[robot] += 1
        for fault in self.scenario.faults.of(Crash):
            if fault.robot == robot and fault.after_tasks == self.achieved_by[robot]:
                self._crash(robot, f"after task {self.achieved_by[robot]}")

    def _send(self, src: str, out: list[Message]) -> None:
        frames: dict[Message, list[tuple[str, Message]]] = {}
        for msg in out:
            self.messages[str(msg.type)] += 1
            frames.setdefault(replace(msg, dst=""), []).append((msg.dst, msg))
            self._log(
                {"ev": "send", "src": src, "dst": msg.dst, "type": str(msg.type), "task": msg.task}
            )
        for copies in frames.values():
            self.radio.transmit(src, copies)

    def _controllers(self, steps: int) -> None:
        for name in sorted(self.alive):
            self._assign(name)
        for _ in range(steps):
            for name, job in sorted(self.jobs.items()):
                if job.outcome is not Outcome.RUNNING:
                    continue
                status = job.controller.step(self.world)
                if status.outcome is not Outcome.RUNNING:
                    job.outcome, job.reason = status.outcome, status.reason
                    self._settle(name, job)
            self.world.step()

    def _assign(self, name: str) -> None:
        """Start, keep or drop the controller of the task the agent executes."""
        agent = self.agents[name]
        executing = [t for t, b in sorted(agent.tasks.items()) if b.state is TaskState.SELF_INEXEC]
        job = self.jobs.get(name)
        if job is not None and job.task in executing:
            return
        self.jobs.pop(name, None)
        if not executing:
            return
        task = executing[0]
        team = sorted(agent.coal | {name}) if agent.reqno(task) > 1 else [name]
        rank = team.index(name)
        spec = agent.specs[task]
        controller = controller_for(self.scenario, self.world, name, spec, rank, len(team))
        self.jobs[name] = Job(task, controller)
        self._log({"ev": "controller", "robot": name, "task": task, "status": "start"})

    def _settle(self, name: str, job: Job) -> None:
        self._log(
            {
                "ev": "controller",
                "robot": name,
                "task": job.task,
                "status": str(job.outcome.value),
                "reason": job.reason,
            }
        )
        if job.outcome is Outcome.DONE and job.task not in self.truth:
            self.truth.add(job.task)
            team = self.agents[name].coal | {name}
            self.achievers[job.task] = sorted(team & set(self.jobs))
        if job.reason == "unreachable":
            self.unreachable.add(job.task)

    def _complete(self) -> bool:
        for task in self.released:
            beliefs = [self.agents[r].tasks.get(task) for r in self.alive]
            if any(b is None or b.state not in _SETTLED for b in beliefs):
                return False
            if task not in self.truth and task not in self.unreachable:
                return False
        return bool(self.alive)

    # ---- outputs ----

    def _radio_trace(self) -> None:
        for event in self.radio.trace:
            payload = event.payload
            assert isinstance(payload, Message)
            record: Record = {
                "t": round(event.time, 6),
                "ev": event.kind,
                "src": event.src,
                "dst": event.dst,
                "type": str(payload.type),
                "task": payload.task,
            }
            if event.reason:
                record["reason"] = event.reason
            self.trace.append(record)
        self.trace.sort(key=lambda record: record["t"])

    def _summary(self, completed: bool, wall: float) -> dict[str, Any]:
        drops = Counter(e.reason for e in self.radio.trace if e.kind == "drop")
        world = self.world
        return {
            "scenario": self.scenario.name,
            "seed": self.seed,
            "completed": completed,
            "tasks_total": len(self.released),
            "tasks_achieved": len(self.truth),
            "tasks_unachievable": sorted(self.unreachable - self.truth),
            "sim_time_s": round(self.now, 6),
            "wall_time_s": round(wall, 3),
            "total_path_m": round(sum(world.path_length(r) for r in world.robots), 4),
            "path_m": {r: round(world.path_length(r), 4) for r in sorted(world.robots)},
            "achievers": {str(t): self.achievers[t] for t in sorted(self.achievers)},
            "messages": dict(sorted(self.messages.items())),
            "copies": {
                "sent": sum(self.messages.values()),
                "delivered": sum(1 for e in self.radio.trace if e.kind == "deliver"),
                "dropped": dict(sorted(drops.items())),
            },
            "faults": {"scheduled": self.scenario.faults.describe(), "applied": self.marks},
        }


def _at(fault: object) -> float | None:
    return getattr(fault, "at", None)


def _due(fault: object, now: float, tick: float) -> bool:
    at = _at(fault)
    return at is not None and now - tick < at <= now


def run_scenario(
    scenario: Scenario, seed: int, progress: bool = False, frame_every: int = 0
) -> Result:
    """Run `scenario` with `seed` to the end."""
    return Run(scenario, seed, frame_every).run(progress)
