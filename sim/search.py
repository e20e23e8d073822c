"""One Search task executed by a coalition as instances, one per member (§6.4, Fig. 6.6).

The task's `relinfo.area` holds interest points on a grid two sensor ranges apart (the
default body's). The coalition's leader splits the points it does not know searched
into one instance per member: each point goes to the member relatively closest to it
(Eq. 6.1), every instance holding about as many points, each in the visiting order of
Eq. 6.2. It publishes the split as a revision of the task (`RelInfo.instances`), which
the agents spread with their copies, and splits again whenever its coalition changes
(a member left or failed and the coalition formed anew, or a cheaper robot swapped in).
A robot searches its own instance, then any point it does not know searched, nearest
first; it marks a point searched on coming within half a sensor range of it and
spreads what it knows as `Searched` frames (at once, and every `timing.rebroadcast`
seconds), so that the leader perceives the task achieved once it knows every point
searched. A member that does not know its instance yet holds its place.

A Search task of reqno 1 is executed otherwise (`SearchTeam.by_instances`): its interest
points become the waypoints of `sim.mcm.Survey`, which cuts them into instance tasks,
one per robot searching, auctioned like the survey's regions (§6.4, Fig. 6.6-6.7).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from demircf.mission.model import Point, Task
from demircf.planning.costs import region_visit_order, relative_distances
from demircf.runtime.agent import RobotAgent
from demircf.runtime.messages import Message
from generated.task_fsm import EXECUTION_TASK_STATES, SETTLED_TASK_STATES
from sim.controllers import DONE, FAILED, RUNNING, ControlOutcome, GoTo, Status
from sim.scenario import Scenario
from sim.search_grid import interest_points
from sim.world import World, distance

Instances = tuple[tuple[str, tuple[Point, ...]], ...]


@dataclass(frozen=True)
class SearchArea:
    """A Search task executed as instance tasks (§6.4, Fig. 6.6): the interest points of
    its area are the survey's waypoints, each searched on coming within `reach`."""

    task: Task
    points: tuple[Point, ...]
    reach: float


@dataclass(frozen=True)
class Searched:
    """A radio frame: the interest points of `task` the sender knows searched."""

    task: int
    points: frozenset[Point]

    @property
    def type(self) -> str:
        """The frame's name in traces and message counts."""
        return "SEARCHED"


def split(points: Sequence[Point], members: Mapping[str, Point]) -> Instances:
    """The leader's split of `points` among `members` (robot -> position), §6.2.1/§6.4.

    Every (point, member) pair is ranked by the member's relative distance to the point
    (Eq. 6.1: its distance less the nearest other member's) and the points are dealt out
    in that order, a member taking at most its share (the point count over the member
    count, rounded up). Each instance is ordered by Eq. 6.2 from its member's position.
    """
    names = sorted(members)
    targets = np.array(points, dtype=float).reshape(-1, 2)
    share = math.ceil(len(points) / len(names))
    ranked = []
    for name in names:
        others = [members[other] for other in names if other != name]
        reldist = relative_distances(members[name], others, targets)
        ranked += [(float(value), name, index) for index, value in enumerate(reldist)]
    owner: dict[int, str] = {}
    taken = dict.fromkeys(names, 0)
    for _, name, index in sorted(ranked):
        if index not in owner and taken[name] < share:
            owner[index] = name
            taken[name] += 1
    instances = []
    for name in names:
        mine = [index for index in range(len(points)) if owner.get(index) == name]
        if mine:
            order = region_visit_order(members[name], targets[mine])
            instances.append((name, tuple(points[mine[k]] for k in order)))
        else:
            instances.append((name, ()))
    return tuple(instances)


def instance_of(instances: Instances, robot: str) -> tuple[Point, ...] | None:
    """The interest points `robot` searches in `instances`, None when it has none."""
    return next((points for name, points in instances if name == robot), None)


class SearchInstance:
    """Search `robot`'s instance of an area task, then whatever it does not know searched
    (§6.4); done when it knows every interest point searched or out of its reach."""

    def __init__(
        self,
        robot: str,
        points: tuple[Point, ...],
        plan: Callable[[], tuple[Point, ...] | None],
        known: set[Point],
        reach: float,
    ) -> None:
        self.robot = robot
        self.points = points
        self.plan = plan
        self.known = known
        self.reach = reach
        self.skipped: set[Point] = set()
        self._go: GoTo | None = None

    def step(self, world: World) -> Status:
        if world.robots[self.robot].crashed:
            return FAILED("crashed")
        here = world.position(self.robot)
        self.known.update(p for p in self.points if distance(here, p) <= self.reach)
        left = [p for p in self.points if p not in self.known and p not in self.skipped]
        if not left:
            return DONE
        own = self.plan()
        if own is None:
            world.drive(self.robot, (0.0, 0.0))
            return RUNNING
        target = next((p for p in own if p in left), None)
        if target is None:
            target = min(left, key=lambda p: (distance(here, p), p))
        if self._go is None or self._go.point != target:
            self._go = GoTo(self.robot, target, tolerance=self.reach)
        status = self._go.step(world)
        if status.reason == "crashed":
            return status
        if status.outcome is ControlOutcome.FAILED:
            self.skipped.add(target)
            self._go = None
        return RUNNING


@dataclass
class SearchTeam:
    """What every robot knows of the search tasks of a run, and the leaders' splits."""

    scenario: Scenario
    world: World
    known: dict[str, dict[int, set[Point]]] = field(default_factory=dict)
    told: dict[str, dict[int, frozenset[Point]]] = field(default_factory=dict)
    splits: dict[tuple[str, int], frozenset[str]] = field(default_factory=dict)
    grids: dict[tuple[Point, ...], tuple[Point, ...]] = field(default_factory=dict)

    @functools.cached_property
    def active(self) -> bool:
        """Whether the mission has a task executed as a split search."""
        return any(self.handles(task) for task in self.scenario.mission.tasks)

    def by_instances(self) -> SearchArea | None:
        """The Search task of reqno 1 whose instances are auctioned as tasks of their own,
        one per robot able to search (§6.4, Fig. 6.6), with its interest points; None
        when the mission has none (a coalition's leader splits any other)."""
        tasks = [t for t in self.scenario.mission.tasks if self.handles(t) and t.reqno == 1]
        if not tasks:
            return None
        reach = 0.5 * self.scenario.body("").sensor_range
        return SearchArea(tasks[0], self.points(tasks[0]), reach)

    def handles(self, task: Task) -> bool:
        """Whether `task` is executed as a split search."""
        return self.scenario.controller(task.type) == "search"

    def points(self, task: Task) -> tuple[Point, ...]:
        """The interest points of `task`'s area."""
        area = task.relinfo.area
        if area not in self.grids:
            self.grids[area] = interest_points(area, self.scenario.search_spacing())
        return self.grids[area]

    def knowledge(self, robot: str, task: int) -> set[Point]:
        """The interest points of `task` that `robot` knows searched."""
        return self.known.setdefault(robot, {}).setdefault(task, set())

    def learn(self, robot: str, frame: Searched) -> None:
        """`robot` receives a `Searched` frame."""
        self.knowledge(robot, frame.task).update(frame.points)

    def cost(self, robot: str, task: Task) -> float:
        """Table 6.2: the robot's distance to the nearest interest point it does not
        know searched (zero when it knows them all)."""
        known = self.knowledge(robot, task.id)
        here = self.world.position(robot)
        return min((distance(here, p) for p in self.points(task) if p not in known), default=0.0)

    def controller(self, robot: str, agent: RobotAgent, task: Task) -> SearchInstance:
        """The controller of `robot`'s instance of `task`."""

        def plan() -> tuple[Point, ...] | None:
            if agent.reqno(task.id) == 1:
                return ()
            return instance_of(agent.specs[task.id].relinfo.instances, robot)

        reach = 0.5 * self.scenario.body(robot).sensor_range
        return SearchInstance(robot, self.points(task), plan, self.knowledge(robot, task.id), reach)

    def resplit(self, robot: str, agent: RobotAgent, now: float) -> list[Message]:
        """A leader of a coalition it has not split the task for (newly formed, or changed
        by a swap) splits anew what it does not know searched, and publishes the split
        as a revision of the task."""
        out: list[Message] = []
        for task, belief in sorted(agent.tasks.items()):
            spec = agent.specs[task]
            if not self.handles(spec) or spec.reqno == 1:
                continue
            team = agent.coal
            if belief.owner != robot or belief.state not in EXECUTION_TASK_STATES or not team:
                self.splits.pop((robot, task), None)
                continue
            if self.splits.get((robot, task)) == team:
                continue
            self.splits[robot, task] = team
            known = self.knowledge(robot, task)
            left = [p for p in self.points(spec) if p not in known]
            members = {member: self.world.position(member) for member in sorted(team)}
            instances = split(left, members)
            out += agent.update_task(now, task, relinfo=replace(spec.relinfo, instances=instances))
        return out

    def news(self, robot: str, agent: RobotAgent, periodic: bool) -> Iterable[Searched]:
        """The frames `robot` sends: what it knows searched of each unsettled search task,
        when that grew since it last told, or at every `periodic` rebroadcast."""
        for task, known in sorted(self.known.get(robot, {}).items()):
            belief = agent.tasks.get(task)
            if not known or belief is None or belief.state in SETTLED_TASK_STATES:
                continue
            told = self.told.setdefault(robot, {})
            if periodic or told.get(task) != known:
                told[task] = frozenset(known)
                yield Searched(task, frozenset(known))
