"""Fault schedules: a small team run step by step under an adversary's choices.

A `Schedule` is a scenario (robots, tasks, a cost table, untraversable tasks) and a list
of steps. Each step delivers, drops or duplicates one in-flight copy, crashes a robot,
ticks one robot, advances the clock, makes a timer fire early (an early timeout, a
false suspicion), or stalls a robot so that it gives its task up.

The copies in flight form one lossy FIFO link per ordered pair of robots (spec
`Demircf`'s network): ``deliver i`` and ``dup i`` take the i-th link head (modulo their
number; heads in the order they were sent), ``drop i`` the i-th copy of all in flight,
and a crash empties the links into and out of the crashed robot (no copy is carried to
a crashed robot afterwards, spec `Carried`). A link's head is its oldest copy: the spec
lets the copies one step sends on one link arrive in any order among themselves, but
such copies are few, and a tick's copies may come from several spec steps the sandbox
cannot tell apart, so taking them in send order is one of the spec's orders whatever
the steps were.

`Sandbox` runs the steps on real `RobotAgent`s and checks the spec's safety invariants
after every one; `heal` then runs with reliable delivery and timers and checks the
liveness claims (spec `AchievableTasksAchieved`, `LiveRobotsAgree`, and
`ParallelExecutionTransient` within a bound). Schedules are JSON, so that a failing one
can be saved and replayed (`demircf replay FILE`).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from demircf.harness.invariants import Monitor, agree, believed_achieved
from demircf.harness.standin import StandIn
from demircf.mission.model import Dependency, DepKind, Mission, Robot, Task
from demircf.runtime.agent import RobotAgent, Timing
from demircf.runtime.messages import Message
from demircf.runtime.trace import TraceRecorder, header, write_trace
from generated.task_fsm import EXECUTION_TASK_STATES, TaskState

FUZZ_TIMING = Timing(
    auction_deadline=4.0,
    holder_timeout=12.0,
    silence=20.0,
    heartbeat=2.0,
    rebroadcast=4.0,
    query=2.0,
    retry=6.0,
    beacon=None,
)
"""Timer lengths for schedules: short, so that healing settles in few rounds; no beacons
(a schedule's ticks and deliveries are the signs of life, and the saved corpus was found
without them)."""

PARALLEL_BOUND = 4
"""Healing rounds two robots may execute one single-robot task before it is a violation."""

OPS = (
    "deliver",
    "drop",
    "dup",
    "crash",
    "tick",
    "advance",
    "suspect",
    "fire",
    "select",
    "abandon",
)
"""The step operations; each step is ``[op, *ints]``. ``select`` (a tick whose task
selection picks a given task) replays counterexamples (`demircf.verify.cex`)."""

Step = list[Any]


@dataclass(frozen=True)
class TaskDef:
    """A scenario task: id, required capabilities, reqno and hard predecessors."""

    id: int
    reqcap: tuple[str, ...] = ()
    reqno: int = 1
    hard: tuple[int, ...] = ()


@dataclass(frozen=True)
class SandboxSetup:
    """Robots (id → capabilities), tasks, costs[robot][task], untraversable tasks, work,
    and the mission's task-switching margin (None: no switching)."""

    robots: Mapping[str, tuple[str, ...]]
    tasks: tuple[TaskDef, ...]
    costs: Mapping[str, Mapping[int, int]]
    untraversable: frozenset[int] = frozenset()
    work: int = 3
    task_switching: float | None = None

    def mission(self) -> Mission:
        """The scenario as a mission."""
        robots = [Robot(r, frozenset(caps), 1.0, (0.0, 0.0)) for r, caps in self.robots.items()]
        tasks = [
            Task(
                t.id,
                "TASK",
                frozenset(t.reqcap),
                tuple(Dependency(h, DepKind.HARD) for h in t.hard),
                t.reqno,
            )
            for t in self.tasks
        ]
        return Mission(tasks, robots, task_switching=self.task_switching)


@dataclass
class Schedule:
    """A scenario and the steps an adversary takes on it; `note` says, for people, what
    the schedule makes happen (the fuzz corpus's schedules have one)."""

    scenario: SandboxSetup
    steps: list[Step] = field(default_factory=list)
    note: str = ""

    def to_json(self) -> dict[str, Any]:
        """The schedule as a JSON document."""
        sc = self.scenario
        return {
            **({"note": self.note} if self.note else {}),
            "robots": {r: list(caps) for r, caps in sc.robots.items()},
            "tasks": [
                {"id": t.id, "reqcap": list(t.reqcap), "reqno": t.reqno, "hard": list(t.hard)}
                for t in sc.tasks
            ],
            "costs": {r: {str(t): c for t, c in row.items()} for r, row in sc.costs.items()},
            "untraversable": sorted(sc.untraversable),
            "work": sc.work,
            **({} if sc.task_switching is None else {"task_switching": sc.task_switching}),
            "steps": [list(s) for s in self.steps],
        }

    @classmethod
    def from_json(cls, doc: Mapping[str, Any]) -> Schedule:
        """Read a schedule written by `to_json`."""
        scenario = SandboxSetup(
            robots={r: tuple(caps) for r, caps in doc["robots"].items()},
            tasks=tuple(
                TaskDef(t["id"], tuple(t["reqcap"]), t["reqno"], tuple(t["hard"]))
                for t in doc["tasks"]
            ),
            costs={r: {int(t): c for t, c in row.items()} for r, row in doc["costs"].items()},
            untraversable=frozenset(doc.get("untraversable", ())),
            work=doc.get("work", 3),
            task_switching=doc.get("task_switching"),
        )
        steps = [list(s) for s in doc["steps"]]
        for each in steps:
            if not each or each[0] not in OPS:
                raise ValueError(f"unknown step {each!r}")
        return cls(scenario, steps, doc.get("note", ""))

    def save(self, path: Path) -> None:
        """Write the schedule to `path` as JSON."""
        path.write_text(json.dumps(self.to_json(), indent=1) + "\n")

    @classmethod
    def load(cls, path: Path) -> Schedule:
        """Read a schedule from a JSON file."""
        return cls.from_json(json.loads(path.read_text()))


AgentFactory = Callable[..., RobotAgent]
"""Builds an agent like `RobotAgent(robot, mission, cost, timing, seed=...)`."""


class Sandbox:
    """Real agents, a pool of in-flight copies and the stand-in world, under a schedule."""

    def __init__(
        self,
        scenario: SandboxSetup,
        timing: Timing = FUZZ_TIMING,
        agent: AgentFactory = RobotAgent,
        recorder: TraceRecorder | None = None,
    ) -> None:
        self.scenario = scenario
        self.recorder = recorder
        mission = scenario.mission()
        self.agents: dict[str, RobotAgent] = {}
        for robot in mission.robots:
            row = scenario.costs[robot.id]
            self.agents[robot.id] = agent(
                robot, mission, lambda task, row=row: float(row[task.id]), timing, seed=0
            )
            if recorder is not None:
                self.agents[robot.id].add_hook(recorder.hook(robot.id))
        self.names = sorted(self.agents)
        self.alive = set(self.names)
        self.inflight: list[Message] = []
        self.world = StandIn(
            {t.id: t for t in mission.tasks}, lambda r, t: scenario.work, scenario.untraversable
        )
        self.monitor = Monitor(self.agents, self.world)
        self.now = 0.0
        self.delivered = 0

    # ---- steps ----

    def apply(self, step: Sequence[Any]) -> list[str]:
        """Take one step and return the invariant violations after it."""
        op, args = step[0], [int(a) for a in step[1:]]
        getattr(self, f"_op_{op}")(*args)
        return self.check()

    def check(self) -> list[str]:
        """The spec's safety invariants that the agents violate now."""
        return self.monitor.check()

    def _send(self, out: list[Message]) -> None:
        self.inflight.extend(msg for msg in out if msg.dst in self.alive)

    def _robot(self, index: int) -> str:
        return self.names[index % len(self.names)]

    def heads(self) -> list[int]:
        """The positions in `inflight` of every link's first copy, in send order (spec:
        the copies a receive or a duplication may take)."""
        seen: set[tuple[str, str]] = set()
        found = []
        for position, msg in enumerate(self.inflight):
            if (msg.src, msg.dst) not in seen:
                seen.add((msg.src, msg.dst))
                found.append(position)
        return found

    def _pick(self, index: int) -> int | None:
        return index % len(self.inflight) if self.inflight else None

    def _pick_head(self, index: int) -> int | None:
        heads = self.heads()
        return heads[index % len(heads)] if heads else None

    def _deliver(self, msg: Message) -> None:
        self.delivered += 1
        self._send(self.agents[msg.dst].receive(self.now, msg))

    def _op_deliver(self, index: int = 0) -> None:
        pick = self._pick_head(index)
        if pick is not None:
            self._deliver(self.inflight.pop(pick))

    def _op_drop(self, index: int = 0) -> None:
        pick = self._pick(index)
        if pick is not None:
            self.inflight.pop(pick)

    def _op_dup(self, index: int = 0) -> None:
        pick = self._pick_head(index)
        if pick is not None:
            self._deliver(self.inflight[pick])

    def _op_crash(self, robot: int = 0) -> None:
        name = self._robot(robot)
        if len(self.alive) > 1 and name in self.alive:
            self.alive.discard(name)
            self.inflight = [m for m in self.inflight if name not in (m.src, m.dst)]
            if self.recorder is not None:
                self.recorder.crash(name, self.now)

    def _op_tick(self, robot: int = 0) -> None:
        name = self._robot(robot)
        if name in self.alive:
            seen = self.world.perceive(name, self.agents, self.alive)
            self._send(self.agents[name].tick(self.now, seen))

    def _op_select(self, robot: int = 0, task: int = 0) -> None:
        name = self._robot(robot)
        agent = self.agents[name]
        if name not in self.alive:
            return
        chosen = agent.selector
        agent.selector = lambda view: task
        try:
            self._op_tick(robot)
        finally:
            agent.selector = chosen

    def _op_advance(self, units: int = 1) -> None:
        self.now += max(0, units)

    def _op_suspect(self, robot: int = 0, other: int = 1) -> None:
        name, suspected = self._robot(robot), self._robot(other)
        agent = self.agents[name]
        if name in self.alive and suspected != name:
            agent.suspect(suspected)
            self._send(agent.tick(self.now))

    def _op_fire(self, robot: int = 0, task: int = 0) -> None:
        name = self._robot(robot)
        agent = self.agents[name]
        armed = sorted(t for t, b in agent.tasks.items() if b.timer is not None)
        if name in self.alive and armed:
            agent.fire_timer(armed[task % len(armed)])
            self._send(agent.tick(self.now))

    def _op_abandon(self, robot: int = 0) -> None:
        """The robot's motion stalls (§5.5.3): it gives up the task it works on, if it
        works on one (spec `RobotAbandonTask`)."""
        name = self._robot(robot)
        agent = self.agents[name]
        task = agent.current()
        if name in self.alive and task is not None and agent.state(task) in EXECUTION_TASK_STATES:
            self._send(agent.abandon_task(self.now, task))

    # ---- healing ----

    def achievable(self) -> frozenset[int]:
        """Spec `Achievable`: tasks that live robots can still achieve, with their preds."""
        specs = self.world.specs

        def doable(task: int) -> bool:
            capable = [
                r for r in self.alive if specs[task].reqcap <= self.agents[r].robot.capabilities
            ]
            return task not in self.world.untraversable and len(capable) >= specs[task].reqno

        def achievable(task: int) -> bool:
            hard = specs[task].predecessors(DepKind.HARD)
            return (task in self.world.done or doable(task)) and all(achievable(h) for h in hard)

        return frozenset(t for t in specs if achievable(t))

    def settled(self) -> bool:
        """Every achievable task is done, and every live robot believes so."""
        goal = self.achievable()
        return (
            goal <= self.world.done
            and all(goal <= believed_achieved(self.agents[r]) for r in self.alive)
            and agree(self.agents, self.alive)
        )

    def heal(self, rounds: int = 300) -> list[str]:
        """Reliable delivery and timers until settled; the violations found on the way."""
        parallel: dict[int, int] = {}
        for _ in range(rounds):
            for _ in range(10_000):
                if not self.inflight:
                    break
                self._deliver(self.inflight.pop(0))
            for name in sorted(self.alive):
                self._op_tick(self.names.index(name))
            found = self.check()
            found += self._parallel(parallel)
            if found:
                return found
            if self.settled() and not self.inflight:
                return []
            self.now += 1.0
        goal = self.achievable()
        missing = sorted(goal - self.world.done)
        views = {r: sorted(believed_achieved(self.agents[r])) for r in sorted(self.alive)}
        return [f"liveness: after {rounds} rounds, not achieved {missing}, beliefs {views}"]

    def _parallel(self, rounds: dict[int, int]) -> list[str]:
        """Spec `ParallelExecutionTransient`, bounded by `PARALLEL_BOUND` healing rounds."""
        found = []
        for task, spec in self.world.specs.items():
            executing = self.world.executors(task, self.agents, self.alive)
            if spec.reqno == 1 and len(executing) > 1:
                rounds[task] = rounds.get(task, 0) + 1
                if rounds[task] > PARALLEL_BOUND:
                    found.append(f"ParallelExecutionTransient: {sorted(executing)} execute {task}")
            else:
                rounds[task] = 0
        return found

    def states(self) -> dict[str, dict[int, TaskState]]:
        """Every robot's belief of every task's state, for reports."""
        return {r: {t: b.state for t, b in a.tasks.items()} for r, a in self.agents.items()}


@dataclass
class ScheduleOutcome:
    """What a run of a schedule found: the first violations and the step they followed."""

    violations: list[str]
    step: int | None
    sandbox: Sandbox

    @property
    def ok(self) -> bool:
        """Whether nothing was violated."""
        return not self.violations


def run(
    schedule: Schedule,
    agent: AgentFactory = RobotAgent,
    heal_rounds: int = 300,
    trace: Path | None = None,
) -> ScheduleOutcome:
    """Run the steps, checking safety after each, then heal and check liveness; with
    `trace`, write the run's trace.jsonl there (demircf.runtime.trace)."""
    recorder = TraceRecorder() if trace is not None else None
    box = Sandbox(schedule.scenario, agent=agent, recorder=recorder)
    outcome = _run_box(box, schedule, heal_rounds)
    if trace is not None and recorder is not None:
        mission = schedule.scenario.mission()
        write_trace(
            trace, header(mission.robots, mission.tasks, mission.capabilities), recorder.lines
        )
    return outcome


def _run_box(box: Sandbox, schedule: Schedule, heal_rounds: int) -> ScheduleOutcome:
    for index, each in enumerate(schedule.steps):
        found = box.apply(each)
        if found:
            return ScheduleOutcome(found, index, box)
    return ScheduleOutcome(box.heal(heal_rounds), None, box)
