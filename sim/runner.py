"""Run a scenario: unchanged agents over the radio, controllers in the Box2D world.

Time moves in agent ticks of `scenario.tick` seconds, each made of physics steps of
`scenario.dt`, over the run's state (`sim.run_state`). At a tick: the faults due are
applied (`sim.injector`), the radio delivers the copies due, a robot that achieved its
last scheduled task at the tick before crashes, and every live robot
handles its copies and ticks with what its controller came to since the last tick
(achieved, or unachievable when its goal cannot be reached). Its output goes on the air
as frames: copies that differ only by addressee are one broadcast frame. With `discover`
rules, what a robot senses becomes online tasks, which it spreads as `Discovery` frames
(`sim.sensing`); a hostile diver with a weapon range damages the robots that come within
it, each of which then needs a REPAIR task and leaves the coalition it works in, or the
search instance it executes (§6.4). A `search` task of reqno > 1 is split by its
coalition's leader into instances, and the robots spread what they searched as
`Searched` frames (`sim.search`); one of reqno 1 is never auctioned itself:
`sim.mcm.Survey` cuts its interest points into instance tasks as it cuts an MCM survey's
regions. With ``mcm: {variant: regions}`` the mission's VISIT tasks are waypoints, which
`sim.mcm` has each UUV cut into REGION tasks handed to its agent as online tasks (§6.2),
and the UUVs tell each other the waypoints they know visited as `VisitReport` frames;
with an ``mcm.local_search`` radius, crawlers no robot has told of a contact search a
small area by themselves, then the rings around it (`sim.mcm.LocalSearch`). Then each
robot executing a task (task state self_inexec) runs the controller of that task for the
tick's physics steps (`sim.dispatch`); a controller that fails for another reason than
an unreachable goal (stalled, trapped, its item carried off) makes its robot abandon the
task. The run ends when every task is achieved and every live robot believes so (or
believes it unachievable) and no online task, release or arrival is still to come, or at
the time limit; a run in which no task was achieved never completes.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from tqdm import tqdm

from demircf.mission.model import DepKind, Mission, MissionError, Robot, Task
from demircf.planning.regions import REGION_TYPE
from demircf.runtime.agent import Perception, RobotAgent
from demircf.runtime.messages import Message
from demircf.runtime.rough import RoughPlanner
from demircf.runtime.trace import Line, header
from generated.task_fsm import SETTLED_TASK_STATES, TaskState
from sim.controllers import ControlOutcome
from sim.dispatch import step_controllers
from sim.faults import Arrive, OnlineTask
from sim.injector import FaultInjector
from sim.mcm import VisitReport
from sim.run_state import Job, Record, RunState
from sim.scenario import Scenario
from sim.search import Searched
from sim.sensing import Discovery
from sim.summary import radio_records, summarize
from sim.task_costs import task_cost
from sim.world import World


@dataclass
class Result:
    """A finished run: the summary data, the spec trace (its header and lines, as
    `demircf.runtime.trace` writes them), the events (radio, faults, controllers) and what
    rendering needs."""

    summary: dict[str, Any]
    header: Line
    lines: list[Line]
    trace: list[Record]
    world: World
    scenario: Scenario
    marks: list[dict[str, Any]] = field(default_factory=list)
    frames: list[dict[str, tuple[float, float]]] = field(default_factory=list)


class Run(RunState):
    """One seeded run of a scenario; `run()` steps it to the end."""

    def __init__(self, scenario: Scenario, seed: int, frame_every: int = 0) -> None:
        super().__init__(scenario, seed, frame_every)
        self.injector = FaultInjector(self, self._join)
        self.observer: Callable[[Run], None] | None = None
        self.unknown: dict[str, set[str]] = {}
        self._view: Mapping[str, tuple[float, float]] = MappingProxyType({})
        late = scenario.late()
        for robot in scenario.mission.robots:
            if robot.id not in late:
                self._join(robot)

    # ---- building ----

    def _join(self, robot: Robot) -> None:
        """Bring `robot` into the run: its body, its agent and its radio."""
        mission, known = self._join_body(robot)
        agent, planner = build_agent(
            self.scenario,
            robot,
            mission,
            task_cost(self, robot.id),
            self._positions,
            self.seed,
            keeps_own=self.survey is not None,
        )
        if planner is not None:
            self.planners[robot.id] = planner
        agent.add_hook(self.recorder.hook(robot.id))
        self._enlist(robot, agent, known)

    def _join_body(self, robot: Robot) -> tuple[Mission, list[int]]:
        """Add `robot`'s body to the world; the mission its agent starts with (the tasks
        released so far but regions, the robots present) and those tasks' ids."""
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
        # A robot knows the mission's tasks and the discovered ones, not others' regions.
        known = sorted(t for t in self.released if self.specs[t].type != REGION_TYPE)
        tasks = [self.specs[t] for t in known]
        try:
            mission = team_mission(scenario, tasks, present)
        except MissionError:
            # Feasible only once the late robots arrive: the agent plans with the whole
            # team, as the scenario's mission does (`sim.lint`).
            mission = team_mission(scenario, tasks, scenario.mission.robots)
        self.unknown[robot.id] = {r.id for r in scenario.mission.robots} - {
            r.id for r in mission.robots
        }
        return mission, known

    def _enlist(self, robot: Robot, agent: Any, known: list[int]) -> None:
        """Count `robot`'s agent (or its stand-in) among the live ones, with its radio."""
        self.agents[robot.id] = agent
        self.alive.add(robot.id)
        self.positions_stale()
        self.radio.attach(robot.id)
        self.pending[robot.id] = []
        self.heard[robot.id] = set(known)
        if self.survey is not None:
            self.survey.join(robot.id, self.now)
        if self.local is not None:
            self.local.join(robot.id)

    def _positions(self) -> Mapping[str, tuple[float, float]]:
        """The latest position of every live robot (what their beacons tell).

        Robots move only when the controllers step the world, so the positions are read
        from Box2D once per tick and kept until the next (or until a robot joins or
        fails): every planner asks for all of them at every decision, which with 50
        robots was a quarter of a run's time (`bench/system_speed.py --profile`). The
        view is read-only and each tick reads into a new dict, so a planner that keeps
        one keeps that tick's positions, as a copy would, without copying 50 entries at
        every cost call."""
        where = self._where
        if where is None or len(where) != len(self.alive):
            self._where = {robot: self.world.position(robot) for robot in self.alive}
            self._view = MappingProxyType(self._where)
        return self._view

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
            self.injector.apply_due()
            self.injector.threats()
            self.radio.advance(self.now)
            self.positions_stale()
            self._agents()
            self.injector.crash_finished()
            if self.observer is not None:
                self.observer(self)
            if self._complete():
                completed = True
                break
            step_controllers(self, steps)
            if self.frame_every and index % self.frame_every == 0:
                self.frames.append({r: self.world.position(r) for r in self.world.robots})
            bar.update(1)
        bar.close()
        self.trace += radio_records(self.radio.trace)
        self.trace.sort(key=lambda record: record["t"])
        team = self.scenario.mission
        return Result(
            summarize(self, completed, time.perf_counter() - started),
            header(
                team.robots,
                [self.specs[t] for t in sorted(self.released)],
                team.capabilities,
                self.scenario.late(),
                self.unknown,
            ),
            self.recorder.lines,
            self.trace,
            self.world,
            scenario,
            self.marks,
            self.frames,
        )

    def _agents(self) -> None:
        self.injector.withdraw_damaged()
        for name in sorted(self.alive):
            agent = self.agents[name]
            out: list[Message] = []
            for envelope in self.radio.take_inbox(name):
                if isinstance(envelope.payload, Discovery):
                    self.tell(name, envelope.payload.task)
                elif isinstance(envelope.payload, Searched):
                    self.search.learn(name, envelope.payload)
                elif isinstance(envelope.payload, VisitReport):
                    if self.survey is not None:
                        self.survey.hear(name, envelope.payload)
                else:
                    out += agent.receive(self.now, envelope.payload)
            news = self._sense(name)
            out += self._regions(name, agent)
            job, done, lost, failed = self._job_outcome(name)
            if failed and job is not None:
                out += self._abandon(name, job)
                job = None
            seen = Perception(
                achieved=frozenset({job.task}) if done and job else frozenset(),
                unachievable=frozenset({job.task}) if lost and job else frozenset(),
                new_tasks=tuple(self.pending[name]),
            )
            self.pending[name] = []
            finishing = done and job is not None
            before = achieved_tasks(agent) if finishing else frozenset()
            out += agent.tick(self.now, seen)
            if name in self.planners:
                self.planners[name].think()  # the anytime plan's work between decisions
            if self.search.active:
                out += self.search.resplit(name, agent, self.now)
            self.send(name, out)
            self._announce(name, news)
            self._announce_searched(name)
            self._report(name)
            if (
                finishing
                and job is not None
                and job.task in agent.tasks
                and job.task in achieved_tasks(agent) - before
            ):
                self.injector.count_achieved(name)

    def _job_outcome(self, name: str) -> tuple[Job | None, bool, bool, bool]:
        """`name`'s job and what its controller came to since the last tick: achieved
        (done, and jointly for a coalition), unachievable (lost), or failed otherwise."""
        job = self.jobs.get(name)
        done = job is not None and job.outcome is ControlOutcome.DONE and self._jointly(job.task)
        lost = job is not None and job.reason == "unreachable"
        if lost and job is not None and job.task in self.truth:
            # The goal is met already (another robot achieved the task and may stand
            # on it): the robot finds it done, never unachievable; an untraversable
            # task is never achieved (spec `RobotFindUnachievable`, `RobotAchieveTask`).
            lost, done = False, True
        failed = job is not None and job.outcome is ControlOutcome.FAILED and not (lost or done)
        return job, done, lost, failed

    def _regions(self, name: str, agent: RobotAgent) -> list[Message]:
        """§6.2.1-6.2.2: the regions `name` cuts now become its online tasks; regions of
        an older definition it holds are given up, to be bid for after the current ones."""
        if self.survey is None:
            return []
        for task in self.survey.regions(name, agent, self.now):
            self.specs[task.id] = task
            self.tell(name, task)
            self.log({"ev": "region", "robot": name, "task": task.id, "why": self.survey.why})
        out: list[Message] = []
        for region in self.survey.outdated(name, agent):
            self.log({"ev": "abandon", "robot": name, "task": region, "reason": "redefined"})
            self.jobs.pop(name, None)
            out += agent.abandon_task(self.now, region, back_off=0.0)
        return out

    def _report(self, name: str) -> None:
        """A UUV tells the other UUVs what it knows visited (`sim.mcm.VisitReport`)."""
        if self.survey is None:
            return
        periodic = _due_every(self.now, self.scenario.timing.rebroadcast, self.scenario.tick)
        report = self.survey.report(name, periodic)
        if report is None:
            return
        others = [r for r in self.radio.robots if r != name and r in self.survey.uuvs]
        if others:
            self.messages[report.type] += 1
            self.transmit(name, str(report.type), [(dst, report) for dst in others])

    def _jointly(self, task: int) -> bool:
        """Spec `JointlyWorked`: a multi-robot task counts as achieved only while reqno
        live robots execute it; a leader whose controller finds the goal already met
        waits for its members' synchronization (found by trace validation)."""
        executing = [
            r
            for r in self.alive
            if (b := self.agents[r].tasks.get(task)) is not None
            and b.state is TaskState.SELF_INEXEC
        ]
        return len(executing) >= self.specs[task].reqno

    def _abandon(self, name: str, job: Job) -> list[Message]:
        """The robot cannot go on with its task (stalled, trapped, its item carried off):
        it gives the task up (spec `RobotAbandonTask`) so that another can take it over."""
        self.jobs.pop(name, None)
        self.log({"ev": "abandon", "robot": name, "task": job.task, "reason": job.reason})
        return self.agents[name].abandon_task(self.now, job.task)

    def _sense(self, name: str) -> list[Task]:
        """The online tasks `name` senses that are new to it (§6.2.2-6.2.3)."""
        if self.sensing is None:
            return []
        sensed = self.sensing.sense(name)
        if self.local is not None:
            self.local.sensed(name, sensed)
        news = [task for task in sensed if self.tell(name, task)]
        for task in news:
            found = {"robot": name, "task": task.id, "object": task.relinfo.object}
            self.log({"ev": "discover", **found})
        return news

    def _announce(self, name: str, news: list[Task]) -> None:
        """Broadcast new discoveries now and every unsettled one every `rebroadcast` s."""
        if self.sensing is None:
            return
        agent = self.agents[name]
        if _due_every(self.now, self.scenario.timing.rebroadcast, self.scenario.tick):
            discovered = {task.id for task in self.sensing.tasks.values()}
            news = [
                self.specs[t]
                for t in sorted(self.heard[name] & discovered)
                if t not in agent.tasks or agent.tasks[t].state not in SETTLED_TASK_STATES
            ]
        others = [robot for robot in self.radio.robots if robot != name]
        for task in news:
            self.messages["DISCOVERY"] += 1
            self.transmit(name, "DISCOVERY", [(dst, Discovery(task)) for dst in others])

    def _announce_searched(self, name: str) -> None:
        """Broadcast what `name` knows searched when it grew, and every `rebroadcast` s."""
        periodic = _due_every(self.now, self.scenario.timing.rebroadcast, self.scenario.tick)
        others = [robot for robot in self.radio.robots if robot != name]
        for frame in self.search.news(name, self.agents[name], periodic):
            self.messages[frame.type] += 1
            self.transmit(name, str(frame.type), [(dst, frame) for dst in others])

    def _complete(self) -> bool:
        """Every released task is achieved or unachievable and so believed by some live
        robot and by every live robot joined to it by the radio (spec `Settled`,
        `AgreeOnAchieved` on `Groups`: a robot out of range of every robot that knows is
        not told, and the outcome names it), at least one task was achieved, and no task,
        release or arrival is to come. A region no live UUV knows of (one a UUV cut and
        crashed before telling) is no task of the team's."""
        if not self.alive or not self.truth:
            return False
        coming = self.scenario.faults.of(OnlineTask) + self.scenario.faults.of(Arrive)
        if any(fault.at > self.now for fault in coming):
            return False
        groups: dict[str, int] | None = None
        for task in self.released:
            if self.survey is not None and self.specs[task].type == REGION_TYPE:
                uuvs = self.alive & set(self.survey.uuvs)
                if all(task not in self.agents[r].tasks for r in uuvs):
                    continue
            knows = {r for r in self.alive if self.believes_settled(r, task)}
            if knows != self.alive:
                groups = groups if groups is not None else self.radio_groups()
                told = {groups[r] for r in knows}
                if not knows or any(groups[r] in told for r in self.alive - knows):
                    return False
            if task not in self.truth and task not in self.unreachable and not self._blocked(task):
                return False
        return True

    def _blocked(self, task: int) -> bool:
        """Whether a hard predecessor of `task`, directly or not, is unreachable, so that
        `task` can never start (spec `RobotGiveUpDependent`)."""
        hard = self.specs[task].predecessors(DepKind.HARD)
        return any(h in self.unreachable or self._blocked(h) for h in hard)


def achieved_tasks(agent: Any) -> frozenset[int]:
    """The tasks `agent` believes achieved: from its `TaskIndex` when it has one (a
    `RobotAgent`), else by reading every task model (a stand-in)."""
    index = getattr(agent, "index", None)
    if index is not None:
        return frozenset(index.by_state[TaskState.ACHIEVED])
    return frozenset(t for t, b in agent.tasks.items() if b.state is TaskState.ACHIEVED)


def team_mission(scenario: Scenario, tasks: Sequence[Task], robots: Sequence[Robot]) -> Mission:
    """The mission an agent of `scenario` starts with: `tasks` and `robots`, with the
    scenario's capabilities and options; raises MissionError when infeasible."""
    mission = scenario.mission
    return Mission(
        list(tasks), robots, mission.capabilities, **{**mission.options(), "description": ""}
    )


def build_agent(
    scenario: Scenario,
    robot: Robot,
    mission: Mission,
    cost: Callable[[Task], float],
    positions: Callable[[], Mapping[str, tuple[float, float]]],
    seed: int,
    keeps_own: bool = False,
) -> tuple[RobotAgent, RoughPlanner | None]:
    """The agent of `robot` with `cost` (or, for a mission with a bid rule, the rough
    planner over the robots' `positions`, §5.2.1), and that planner.

    A survey by regions (Eq. 6.1/6.2, `keeps_own`) and a scenario whose robots discover
    tasks as they go (§4.2) keep the simulator's own costs unless the mission names a
    rule: the default rule is for missions known whole to visit targets (`Mission.rule`)."""
    rule = mission.bid if keeps_own or scenario.discover else mission.rule
    if rule is None:
        return RobotAgent(robot, mission, cost, scenario.timing, seed=seed), None
    planner = RoughPlanner(robot.id, rule, mission.objective, positions)
    agent = RobotAgent(
        robot,
        mission,
        planner.cost,
        scenario.timing,
        planner,
        seed=seed,
        responder=planner.cancels,
    )
    planner.bind(agent)
    return agent, planner


def _due_every(now: float, period: float, tick: float) -> bool:
    """Whether a period of `period` s started within the tick ending at `now`."""
    return now > 0 and math.floor(now / period) != math.floor((now - tick) / period)


def run_scenario(
    scenario: Scenario, seed: int, progress: bool = False, frame_every: int = 0
) -> Result:
    """Run `scenario` with `seed` to the end."""
    return Run(scenario, seed, frame_every).run(progress)
