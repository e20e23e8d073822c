"""Run a scenario: unchanged agents over the radio, controllers in the Box2D world.

Time moves in agent ticks of `scenario.tick` seconds, each made of physics steps of
`scenario.dt`. At a tick: the faults due are applied, the radio delivers the copies due,
and every live robot handles its copies and ticks with what its controller came to since
the last tick (achieved, or unachievable when its goal cannot be reached). Its output
goes on the air as frames: copies that differ only by addressee are one broadcast
frame. With `discover` rules, what a robot senses becomes online tasks, which it spreads
as `Discovery` frames (`sim.sensing`); a hostile diver with a weapon range damages the
robots that come within it, each of which then needs a REPAIR task and leaves the
coalition it works in, or the search instance it executes (§6.4). A `search` task of
reqno > 1 is split by its coalition's leader into instances, and the robots spread what
they searched as `Searched` frames (`sim.search`); one of reqno 1 is never auctioned
itself: `sim.mcm.Survey` cuts its interest points into instance tasks as it cuts an MCM
survey's regions. With ``mcm: {variant: regions}`` the mission's VISIT tasks are
waypoints, which `sim.mcm` has each UUV cut into REGION tasks handed to its agent as
online tasks (§6.2), and the UUVs tell each other the waypoints they know visited as
`VisitReport` frames; with an ``mcm.local_search`` radius, crawlers no robot has told of
a contact search a small area by themselves, then the rings around it
(`sim.mcm.LocalSearch`). Then each
robot executing a task (task state self_inexec) runs the controller of that task for
the tick's physics steps; a controller that fails for another reason than an
unreachable goal (stalled, trapped, its item carried off) makes its robot abandon the
task. The run ends when every task is achieved and every live robot believes so (or
believes it unachievable) and no online task, release or arrival is still to come, or
at the time limit; a run in which no task was achieved never completes.
"""

from __future__ import annotations

import math
import random
import time
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

from tqdm import tqdm

from demircf.agent import Perception, RobotAgent
from demircf.costs import closest_cost, intercept_expected_time
from demircf.messages import Message
from demircf.mission import Mission, MissionError, RelInfo, Robot, Task
from demircf.network import Partition
from demircf.regions import REGION_TYPE
from demircf.rough import RoughPlanner
from demircf.trace import Line, TraceRecorder, header
from generated.task_fsm import EXECUTION_TASK_STATES, TaskState
from sim.controllers import Controller, Outcome
from sim.faults import Arrive, Blackout, Crash, Loss, OnlineTask, Split, Trap
from sim.mcm import WAYPOINT_TYPE, Coverage, LocalSearch, Survey, VisitReport
from sim.radio import Blackout as RadioBlackout
from sim.radio import LossWindow, Radio
from sim.scenario import Scenario, scenario_warnings
from sim.search import Searched, SearchTeam
from sim.sensing import Discovery, Sensing
from sim.tasks import controller_for
from sim.world import World

_SETTLED = frozenset({TaskState.ACHIEVED, TaskState.UNACHIEVABLE})
_REPAIR_PENALTY = 1e6
"""Added to the cost of a REPAIR task for any robot but the damaged one, and to a
damaged robot's cost of any other task until it is repaired (§6.4)."""

Payload = Message | Discovery | Searched | VisitReport
Record = dict[str, Any]


@dataclass
class Job:
    """What a robot's controller is doing for a task, and how it came out."""

    task: int
    controller: Controller
    outcome: Outcome = Outcome.RUNNING
    reason: str = ""


@dataclass
class Result:
    """A finished run: the summary data, the spec trace (its header and lines, as
    `demircf.trace` writes them), the events (radio, faults, controllers) and what
    rendering needs."""

    summary: dict[str, Any]
    header: Line
    lines: list[Line]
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
        self.recorder = TraceRecorder()
        self.world = self._build_world()
        faults = scenario.faults
        self.radio: Radio[Payload] = Radio(
            scenario.radio,
            self.world.position,
            random.Random(f"{seed}:radio"),
            [Partition(f.groups, f.start, f.end) for f in faults.of(Split)],
            [RadioBlackout(f.start, f.end, frozenset(f.robots)) for f in faults.of(Blackout)],
            [LossWindow(f.start, f.end, f.loss) for f in faults.of(Loss)],
        )
        self.agents: dict[str, RobotAgent] = {}
        self.alive: set[str] = set()
        self.jobs: dict[str, Job] = {}
        self.truth: set[int] = set()
        self.unreachable: set[int] = set()
        self.achieved_by: Counter[str] = Counter()
        self.achievers: dict[int, list[str]] = {}
        self.messages: Counter[str] = Counter()
        self.on_air: Counter[str] = Counter()
        self.marks: list[dict[str, Any]] = []
        self.frames: list[dict[str, tuple[float, float]]] = []
        self.search = SearchTeam(scenario, self.world)
        area = self.search.by_instances()
        self.coverage = Coverage(
            frozenset(range(len(area.points)))
            if area is not None
            else frozenset(t.id for t in scenario.mission.tasks if t.type == WAYPOINT_TYPE)
        )
        self.survey = (
            Survey(scenario, self.world, self.coverage, area)
            if scenario.mcm.regions or area is not None
            else None
        )
        waypoints = self.survey.waypoint_ids() if self.survey else frozenset()
        self.released = {t.id for t in scenario.mission.tasks} - scenario.withheld() - waypoints
        self.specs: dict[int, Task] = {t.id: t for t in scenario.mission.tasks}
        self.achieved_at: dict[int, float] = {}
        self.pending: dict[str, list[Task]] = {}
        self.planners: dict[str, RoughPlanner] = {}
        self.heard: dict[str, set[int]] = {}
        self.damaged: set[str] = set()
        self.repairing: set[str] = set()
        self.shots: Counter[str] = Counter()
        self.sensing = Sensing(scenario, self.world, self._new_id) if scenario.discover else None
        self.local = (
            LocalSearch(scenario, self.world, self._log)
            if self.sensing is not None and scenario.mcm.local_search > 0
            else None
        )
        self.now = 0.0
        self.observer: Callable[[Run], None] | None = None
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
        # A robot knows the mission's tasks and the discovered ones, not others' regions.
        known = sorted(t for t in self.released if self.specs[t].type != REGION_TYPE)
        tasks = [self.specs[t] for t in known]
        try:
            mission = self._mission(tasks, present)
        except MissionError:
            # Feasible only once the late robots arrive: the agent plans with the whole
            # team, as the scenario's mission does (`sim.scenario.scenario_warnings`).
            mission = self._mission(tasks, scenario.mission.robots)
        if mission.bid is None:
            agent = RobotAgent(
                robot, mission, self._cost(robot.id), scenario.timing, seed=self.seed
            )
        else:
            planner = RoughPlanner(robot.id, mission.bid, mission.objective, self._positions)
            agent = RobotAgent(
                robot,
                mission,
                planner.cost,
                scenario.timing,
                planner,
                seed=self.seed,
                responder=planner.cancels,
            )
            planner.bind(agent)
            self.planners[robot.id] = planner
        agent.add_hook(self.recorder.hook(robot.id))
        self.agents[robot.id] = agent
        self.alive.add(robot.id)
        self.radio.attach(robot.id)
        self.pending[robot.id] = []
        self.heard[robot.id] = set(known)
        if self.survey is not None:
            self.survey.join(robot.id, self.now)
        if self.local is not None:
            self.local.join(robot.id)

    def _mission(self, tasks: list[Task], robots: Sequence[Robot]) -> Mission:
        mission = self.scenario.mission
        return Mission(
            tasks, robots, mission.capabilities, **{**mission.options(), "description": ""}
        )

    def _positions(self) -> dict[str, tuple[float, float]]:
        """The latest position of every live robot (what their beacons tell)."""
        return {robot: self.world.position(robot) for robot in self.alive}

    def _cost(self, robot: str) -> Callable[[Task], float]:
        """Closest Cost (Eq. 5.3) from where the robot is now; pushing adds the box's way;
        a split search costs the way to its nearest unsearched point (`sim.search`)."""

        def cost(task: Task) -> float:
            if task.type == REGION_TYPE and self.survey is not None:
                penalty = _REPAIR_PENALTY if robot in self.repairing else 0.0
                return self.survey.cost(robot, task, self.now) + penalty
            if task.type == "REPAIR":
                return plain(task) if task.relinfo.object == robot else _REPAIR_PENALTY
            return plain(task) + (_REPAIR_PENALTY if robot in self.repairing else 0.0)

        def plain(task: Task) -> float:
            here = self.world.position(robot)
            info = task.relinfo
            if self.search.handles(task):
                return self.search.cost(robot, task)
            if info.object in self.world.divers:
                return self._intercept_time(robot, info.object)
            points = [p for p in (info.location, info.destination) if p is not None]
            if info.object in self.world.items:
                points = [self.world.position(info.object), *points[-1:]]
            if info.area:
                points = [info.area[0]]
            if not points:
                return 1.0
            way = float(closest_cost(here, [points[0]])[0])
            return way + (math.dist(points[0], points[1]) if len(points) == 2 else 0.0)

        return cost

    def _intercept_time(self, robot: str, diver: str) -> float:
        """Table 6.2: expected distance over expected closing speed; large if never."""
        speed = self.world.divers[diver].speed
        here, there = self.world.position(robot), self.world.position(diver)
        time = intercept_expected_time(here, there, self.world.robots[robot].max_speed, speed)
        return min(time, _REPAIR_PENALTY)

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
            self._threats()
            self.radio.advance(self.now)
            self._agents()
            if self.observer is not None:
                self.observer(self)
            if self._complete():
                completed = True
                break
            self._controllers(steps)
            if self.frame_every and index % self.frame_every == 0:
                self.frames.append({r: self.world.position(r) for r in self.world.robots})
            bar.update(1)
        bar.close()
        self._radio_trace()
        team = self.scenario.mission
        return Result(
            self._summary(completed, time.perf_counter() - started),
            header(
                team.robots,
                [self.specs[t] for t in sorted(self.released)],
                team.capabilities,
                self.scenario.late(),
            ),
            self.recorder.lines,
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
            task = Task(self._new_id(), fault.type, relinfo=RelInfo(location=fault.location))
            self.specs[task.id] = task
        self.released.add(task.id)
        for robot in self.alive:
            self._tell(robot, task)
        self._log({"ev": "fault", "kind": "task", "task": task.id, "type": task.type})

    def _new_id(self) -> int:
        """A task id no mission, operator or discovered task has (region ids lie above),
        nor one sensed this tick and not yet told (two objects sensed at once)."""
        ids = [t for t, task in self.specs.items() if task.type != REGION_TYPE]
        if self.sensing is not None:
            ids += [task.id for task in self.sensing.tasks.values()]
        return max(ids) + 1

    def _tell(self, robot: str, task: Task) -> bool:
        """Hand `task` to `robot`'s next tick as an online task, once; True if new to it."""
        self.specs.setdefault(task.id, task)
        self.released.add(task.id)
        if task.id in self.heard[robot]:
            return False
        self.heard[robot].add(task.id)
        self.pending[robot].append(task)
        return True

    def _threats(self) -> None:
        """A diver's weapon damages the robots within its range; each needs repair at the
        ship and, until repaired, keeps no coalition commitment (§6.4): it gives up a
        multi-robot task it works on, and its cost of any task but its repair is large."""
        gone = self.sensing.gone if self.sensing else set()
        for diver in self.scenario.divers:
            if diver.weapon_range is None or diver.id in gone:
                continue
            there = self.world.position(diver.id)
            for robot in sorted(self.alive - self.damaged):
                spent = self.shots[diver.id] == diver.shots
                if not spent and math.dist(self.world.position(robot), there) <= diver.weapon_range:
                    self.shots[diver.id] += 1
                    self.damaged.add(robot)
                    home = self.scenario.mission.robot(robot).start
                    info = RelInfo(location=home, object=robot)
                    self._tell(robot, Task(self._new_id(), "REPAIR", relinfo=info))
                    self._mark("damage", robot, by=diver.id)
                    self.repairing.add(robot)

    def _withdraw(self, robot: str) -> None:
        """A damaged `robot` leaves the coalition of the multi-robot task it works on
        (spec `RobotAbandonTask`), at once and whenever an auction it bid in puts it in
        one before its repair; the others form it anew and split the rest (§6.4)."""
        agent = self.agents[robot]
        task = agent.current()
        working = task is not None and agent.state(task) in EXECUTION_TASK_STATES
        instance = agent.specs[task].type == REGION_TYPE if task is not None else False
        if task is None or not working or (agent.reqno(task) == 1 and not instance):
            return
        self.jobs.pop(robot, None)
        self._log({"ev": "abandon", "robot": robot, "task": task, "reason": "damaged"})
        self._send(robot, agent.abandon_task(self.now, task))

    def _crash(self, robot: str, why: str) -> None:
        self.world.robot_crash(robot)
        self.radio.detach(robot)
        self.alive.discard(robot)
        self.recorder.crash(robot, self.now)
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
        for name in sorted(self.alive & self.repairing):
            self._withdraw(name)
        for name in sorted(self.alive):
            agent = self.agents[name]
            out: list[Message] = []
            for envelope in self.radio.take_inbox(name):
                if isinstance(envelope.payload, Discovery):
                    self._tell(name, envelope.payload.task)
                elif isinstance(envelope.payload, Searched):
                    self.search.learn(name, envelope.payload)
                elif isinstance(envelope.payload, VisitReport):
                    if self.survey is not None:
                        self.survey.hear(name, envelope.payload)
                else:
                    out += agent.receive(self.now, envelope.payload)
            news = self._sense(name)
            out += self._regions(name, agent)
            job = self.jobs.get(name)
            done = job is not None and job.outcome is Outcome.DONE and self._jointly(job.task)
            lost = job is not None and job.reason == "unreachable"
            if job is not None and job.outcome is Outcome.FAILED and not lost:
                out += self._abandon(name, job)
                job = None
            seen = Perception(
                achieved=frozenset({job.task}) if done and job else frozenset(),
                unachievable=frozenset({job.task}) if lost and job else frozenset(),
                new_tasks=tuple(self.pending[name]),
            )
            self.pending[name] = []
            before = {t for t, b in agent.tasks.items() if b.state is TaskState.ACHIEVED}
            out += agent.tick(self.now, seen)
            if name in self.planners:
                self.planners[name].think()  # the anytime plan's work between decisions
            if self.search.active:
                out += self.search.resplit(name, agent, self.now)
            self._send(name, out)
            self._announce(name, news)
            self._announce_searched(name)
            self._report(name)
            if done and job and job.task in agent.tasks:
                newly = {t for t, b in agent.tasks.items() if b.state is TaskState.ACHIEVED}
                if job.task in newly - before:
                    self._count_achieved(name, job.task)

    def _regions(self, name: str, agent: RobotAgent) -> list[Message]:
        """§6.2.1-6.2.2: the regions `name` cuts now become its online tasks; regions of
        an older definition it holds are given up, to be bid for after the current ones."""
        if self.survey is None:
            return []
        for task in self.survey.regions(name, agent, self.now):
            self.specs[task.id] = task
            self._tell(name, task)
            self._log({"ev": "region", "robot": name, "task": task.id, "why": self.survey.why})
        out: list[Message] = []
        for region in self.survey.outdated(name, agent):
            self._log({"ev": "abandon", "robot": name, "task": region, "reason": "redefined"})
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
            self._transmit(name, str(report.type), [(dst, report) for dst in others])

    def _transmit(self, src: str, kind: str, copies: Sequence[tuple[str, Payload]]) -> None:
        """One frame of type `kind` on the air."""
        self.on_air[kind] += 1
        self.radio.transmit(src, copies)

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
        self._log({"ev": "abandon", "robot": name, "task": job.task, "reason": job.reason})
        return self.agents[name].abandon_task(self.now, job.task)

    def _sense(self, name: str) -> list[Task]:
        """The online tasks `name` senses that are new to it (§6.2.2-6.2.3)."""
        if self.sensing is None:
            return []
        sensed = self.sensing.sense(name)
        if self.local is not None:
            self.local.sensed(name, sensed)
        news = [task for task in sensed if self._tell(name, task)]
        for task in news:
            found = {"robot": name, "task": task.id, "object": task.relinfo.object}
            self._log({"ev": "discover", **found})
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
                if t not in agent.tasks or agent.tasks[t].state not in _SETTLED
            ]
        others = [robot for robot in self.radio.robots if robot != name]
        for task in news:
            self.messages["DISCOVERY"] += 1
            self._transmit(name, "DISCOVERY", [(dst, Discovery(task)) for dst in others])

    def _announce_searched(self, name: str) -> None:
        """Broadcast what `name` knows searched when it grew, and every `rebroadcast` s."""
        periodic = _due_every(self.now, self.scenario.timing.rebroadcast, self.scenario.tick)
        others = [robot for robot in self.radio.robots if robot != name]
        for frame in self.search.news(name, self.agents[name], periodic):
            self.messages[frame.type] += 1
            self._transmit(name, str(frame.type), [(dst, frame) for dst in others])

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
        for frame, copies in frames.items():
            self._transmit(src, str(frame.type), copies)

    def _controllers(self, steps: int) -> None:
        for name in sorted(self.alive):
            self._assign(name)
        local, searching = self.local, self._searching()
        for _ in range(steps):
            for name, job in sorted(self.jobs.items()):
                if job.outcome is not Outcome.RUNNING:
                    continue
                status = job.controller.step(self.world)
                if status.outcome is not Outcome.RUNNING:
                    job.outcome, job.reason = status.outcome, status.reason
                    self._settle(name, job)
            if local is not None:
                for name in searching:
                    local.step(name)
            self.world.step()

    def _searching(self) -> list[str]:
        """The crawlers that search their small area or its rings this tick
        (`sim.mcm.LocalSearch`)."""
        if self.local is None:
            return []
        return [
            name
            for name in sorted(self.alive)
            if self.local.searching(name, self.agents[name], name in self.jobs, self.now)
        ]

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
        self._hand_over(name, spec)
        if self.search.handles(spec):
            controller: Controller = self.search.controller(name, agent, spec)
        elif spec.type == REGION_TYPE and self.survey is not None:
            controller = self.survey.controller(name, agent, spec)
        else:
            controller = controller_for(self.scenario, self.world, name, spec, rank, len(team))
        self.jobs[name] = Job(task, controller)
        self._log({"ev": "controller", "robot": name, "task": task, "status": "start"})

    def _hand_over(self, name: str, task: Task) -> None:
        """Whoever holds the item `task` is about and is not carrying it somewhere now puts
        it down where it is, for `name` to pick up (a PICKUP by one robot, its DELIVER by
        another)."""
        item = self.world.items.get(task.relinfo.object or "")
        if item is None or item.carrier in (None, name):
            return
        job = self.jobs.get(item.carrier)
        carrying = job is not None and job.outcome is Outcome.RUNNING
        if not (carrying and job and self.specs[job.task].relinfo.object == item.id):
            self.world.detach(item.carrier)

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
        spec = self.specs[job.task]
        if job.outcome is Outcome.DONE and spec.type == "REPAIR" and spec.relinfo.object == name:
            self.repairing.discard(name)  # back at the ship, repaired
        if job.outcome is Outcome.DONE and spec.type == WAYPOINT_TYPE:
            self.coverage.visit(name, job.task, self.now)
        if job.outcome is Outcome.DONE and job.task not in self.truth:
            self.truth.add(job.task)
            self.achieved_at[job.task] = self.now
            team = self.agents[name].coal | {name}
            self.achievers[job.task] = sorted(team & set(self.jobs))
            caught = self.specs[job.task].relinfo.object
            if self.sensing is not None and caught in self.world.divers:
                self.sensing.neutralize(caught)
                self.world.divers[caught].speed = 0.0
        if job.reason == "unreachable":
            self.unreachable.add(job.task)

    def _complete(self) -> bool:
        """Every released task is achieved or unachievable and every live robot believes
        so, at least one task was achieved, and no task, release or arrival is to come.
        A region no live UUV knows of (one a UUV cut and crashed before telling) is no
        task of the team's."""
        if not self.alive or not self.truth:
            return False
        coming = self.scenario.faults.of(OnlineTask) + self.scenario.faults.of(Arrive)
        if any(fault.at > self.now for fault in coming):
            return False
        for task in self.released:
            beliefs = [self.agents[r].tasks.get(task) for r in self.alive]
            if self.survey is not None and self.specs[task].type == REGION_TYPE:
                uuvs = self.alive & set(self.survey.uuvs)
                if all(task not in self.agents[r].tasks for r in uuvs):
                    continue
            if any(b is None or b.state not in _SETTLED for b in beliefs):
                return False
            if task not in self.truth and task not in self.unreachable:
                return False
        return True

    # ---- outputs ----

    def _radio_trace(self) -> None:
        for event in self.radio.trace:
            payload = event.payload
            assert isinstance(payload, Message | Discovery | Searched | VisitReport)
            if isinstance(payload, VisitReport):
                task = None
            else:
                task = payload.task.id if isinstance(payload, Discovery) else payload.task
            record: Record = {
                "t": round(event.time, 6),
                "ev": event.kind,
                "src": event.src,
                "dst": event.dst,
                "type": str(payload.type),
                "task": task,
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
            "frames_sent": sum(self.on_air.values()),
            "bytes_sent": sum(self.on_air.values()) * self.scenario.radio.frame_bytes,
            "copies": {
                "sent": sum(self.messages.values()),
                "delivered": sum(1 for e in self.radio.trace if e.kind == "deliver"),
                "dropped": dict(sorted(drops.items())),
            },
            "frames": dict(sorted(self.on_air.items())),
            "faults": {"scheduled": self.scenario.faults.describe(), "applied": self.marks},
            "warnings": scenario_warnings(self.scenario),
            **self._mcm_summary(),
        }

    def _mcm_summary(self) -> dict[str, Any]:
        """Table 6.1's figures when the mission has waypoints: M_C (coverage) and M_I
        (identification of the world's mine-like objects, by the discovered tasks)."""
        if not self.coverage.waypoints:
            return {}
        if self.survey is not None and self.survey.search is not None:
            return {"search": self._search_summary(self.survey.search.task.id)}
        made = {rule.type for rule in self.scenario.discover}
        identified = [
            t
            for t in self.truth
            if self.specs[t].type in made and self.specs[t].relinfo.object in self.world.markers
        ]
        objects = len(self.world.markers)
        times = [self.achieved_at[t] for t in identified]
        mcm: dict[str, Any] = {
            "variant": self.scenario.mcm.variant,
            "coverage": self.coverage.summary(),
            "identification": {
                "objects": objects,
                "identified": len(identified),
                "done_at": max(times) if times and len(identified) == objects else None,
            },
        }
        if self.survey is not None:
            mcm.update(self.survey.summary())
        if self.local is not None:
            mcm["local_search"] = self.local.summary()
        return {"mcm": mcm}

    def _search_summary(self, task: int) -> dict[str, Any]:
        """A split search's figures (§6.4): when each interest point was first searched,
        by whom, and how many times the instances were cut."""
        assert self.survey is not None
        return {"task": task, "coverage": self.coverage.summary(), **self.survey.summary()}


def _at(fault: object) -> float | None:
    return getattr(fault, "at", None)


def _due_every(now: float, period: float, tick: float) -> bool:
    """Whether a period of `period` s started within the tick ending at `now`."""
    return now > 0 and math.floor(now / period) != math.floor((now - tick) / period)


def _due(fault: object, now: float, tick: float) -> bool:
    at = _at(fault)
    return at is not None and now - tick < at <= now


def run_scenario(
    scenario: Scenario, seed: int, progress: bool = False, frame_every: int = 0
) -> Result:
    """Run `scenario` with `seed` to the end."""
    return Run(scenario, seed, frame_every).run(progress)
