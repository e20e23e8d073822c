"""What a run of a scenario holds, and the bookkeeping every part of the run shares.

`RunState` is built from a scenario and a seed: the Box2D world, the radio with the
schedule's fault windows, the team's survey and search, the ground truth of achieved
tasks and the records of the run. `sim.runner.Run` steps it; `sim.injector`,
`sim.dispatch` and `sim.summary` act on it or read it.
"""

from __future__ import annotations

import random
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from demircf.harness.windows import Blackout, LossWindow, Partition
from demircf.mission.model import Task
from demircf.planning.regions import REGION_TYPE
from demircf.runtime.agent import RobotAgent
from demircf.runtime.messages import Message
from demircf.runtime.rough import RoughPlanner
from demircf.runtime.trace import TraceRecorder
from generated.task_fsm import SETTLED_TASK_STATES
from sim.controllers import Controller, ControlOutcome
from sim.mcm import WAYPOINT_TYPE, LocalSearch, Survey, SurveyCoverage, VisitReport
from sim.radio import Radio
from sim.scenario import Scenario
from sim.search import Searched, SearchTeam
from sim.sensing import Discovery, Sensing
from sim.world import World

Payload = Message | Discovery | Searched | VisitReport
Record = dict[str, Any]


@dataclass
class Job:
    """What a robot's controller is doing for a task, and how it came out."""

    task: int
    controller: Controller
    outcome: ControlOutcome = ControlOutcome.RUNNING
    reason: str = ""


class RunState:
    """One seeded run's world, radio, team bookkeeping and records."""

    def __init__(self, scenario: Scenario, seed: int, frame_every: int = 0) -> None:
        self.scenario = scenario
        self.seed = seed
        self.frame_every = frame_every
        self.trace: list[Record] = []
        self.world = build_world(scenario, seed)
        faults = scenario.faults
        self.radio: Radio[Payload] = Radio(
            scenario.radio,
            self.world.position,
            random.Random(f"{seed}:radio"),
            faults.of(Partition),
            faults.of(Blackout),
            faults.of(LossWindow),
        )
        self.recorder = TraceRecorder(self.radio.reaches if self.radio.cuts else None)
        self.agents: dict[str, RobotAgent] = {}
        self.alive: set[str] = set()
        self._where: dict[str, tuple[float, float]] | None = None
        """The live robots' positions read this tick; None once a robot moved, joined or
        crashed (`positions_stale`)."""
        self.jobs: dict[str, Job] = {}
        self.meetings: dict[str, Job] = {}
        self.truth: set[int] = set()
        self.unreachable: set[int] = set()
        self.achievers: dict[int, list[str]] = {}
        self.messages: Counter[str] = Counter()
        self.on_air: Counter[str] = Counter()
        self.marks: list[dict[str, Any]] = []
        self.frames: list[dict[str, tuple[float, float]]] = []
        self.search = SearchTeam(scenario, self.world)
        area = self.search.by_instances()
        self.coverage = SurveyCoverage(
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
        self.repairing: set[str] = set()
        self.sensing = Sensing(scenario, self.world, self.new_id) if scenario.discover else None
        self.local = (
            LocalSearch(scenario, self.world, self.log)
            if self.sensing is not None and scenario.mcm.local_search > 0
            else None
        )
        self.now = 0.0

    def new_id(self) -> int:
        """A task id no mission, operator or discovered task has (region ids lie above),
        nor one sensed this tick and not yet told (two objects sensed at once)."""
        ids = [t for t, task in self.specs.items() if task.type != REGION_TYPE]
        if self.sensing is not None:
            ids += [task.id for task in self.sensing.tasks.values()]
        return max(ids) + 1

    def tell(self, robot: str, task: Task) -> bool:
        """Hand `task` to `robot`'s next tick as an online task, once; True if new to it."""
        self.specs.setdefault(task.id, task)
        self.released.add(task.id)
        if task.id in self.heard[robot]:
            return False
        self.heard[robot].add(task.id)
        self.pending[robot].append(task)
        return True

    def believes_settled(self, robot: str, task: int) -> bool:
        """`robot` believes `task` settled (achieved or unachievable)."""
        belief = self.agents[robot].tasks.get(task)
        return belief is not None and belief.state in SETTLED_TASK_STATES

    def radio_groups(self) -> dict[str, int]:
        """The live robots joined by a path of live robots that hear each other now
        (spec `Joined`, `Groups`): each robot's group, numbered from 0."""
        group: dict[str, int] = {}
        for start in sorted(self.alive):
            if start in group:
                continue
            index, frontier = len(set(group.values())), [start]
            group[start] = index
            while frontier:
                robot = frontier.pop()
                for other in sorted(self.alive - group.keys()):
                    if self.radio.hears(robot, other):
                        group[other] = index
                        frontier.append(other)
        return group

    def positions_stale(self) -> None:
        """Forget the positions read this tick: the robots moved, or one joined or crashed."""
        self._where = None

    def log(self, record: Record) -> None:
        """Add `record` to the run's events, stamped with the time."""
        self.trace.append({"t": self.now, **record})

    def send(self, src: str, out: list[Message]) -> None:
        """Put `src`'s messages on the air: copies that differ only by addressee are one
        frame."""
        frames: dict[tuple[object, ...], list[tuple[str, Message]]] = {}
        for msg in out:
            self.messages[str(msg.type)] += 1
            frames.setdefault(_frame_key(msg), []).append((msg.dst, msg))
            self.log(
                {"ev": "send", "src": src, "dst": msg.dst, "type": str(msg.type), "task": msg.task}
            )
        for copies in frames.values():
            self.transmit(src, str(copies[0][1].type), copies)

    def transmit(self, src: str, kind: str, copies: Sequence[tuple[str, Payload]]) -> None:
        """One frame of type `kind` on the air."""
        self.on_air[kind] += 1
        self.radio.transmit(src, copies)


def _frame_key(msg: Message) -> tuple[object, ...]:
    """What makes copies one frame: every field of the copy but its addressee (the
    fields of `replace(msg, dst="")`, compared alike, without building that copy)."""
    return (
        msg.type,
        msg.src,
        msg.task,
        msg.arg,
        msg.cost,
        msg.costs,
        msg.sent_at,
        msg.caps,
        msg.info,
        msg.revision,
    )


def build_world(scenario: Scenario, seed: int) -> World:
    """The Box2D world of `scenario`: its obstacles, boxes, items, mines and divers."""
    world = World(seed, scenario.size, scenario.dt)
    for vertices in scenario.obstacles:
        world.add_obstacle(vertices)
    for box in scenario.boxes:
        world.add_box(box.id, box.at, box.size, box.mass, box.mu)
    for item in scenario.items:
        world.add_item(item.id, item.at, item.radius, item.mass)
    for mine in scenario.mines:
        world.add_mine(mine.id, mine.at, mine.kind)
    for diver in scenario.divers:
        world.add_diver(diver.id, diver.path, diver.speed)
    return world
