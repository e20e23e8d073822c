"""The MCM survey by regions in the simulator (thesis §6.2.1-6.2.3, §6.3 scenarios 1-3).

With ``mcm: {variant: regions}`` the mission's VISIT tasks are not handed to the robots
as tasks: they are the survey's known waypoints. Each UUV (a robot with the waypoints'
capabilities) keeps what it knows visited and, when it has reason to, cuts the
waypoints it believes unvisited into REGION tasks (`demircf.planning.regions.define`, Eq. 6.1),
one per UUV it believes active, and hands them to its agent as online tasks, which the
agents auction like any other. Reasons to cut anew (§6.2.2, §6.3): the first time, once
a beacon period has passed; a change in the UUVs it believes active (one suspected
crashed, one heard again or for the first time, such as a late arrival) that has lasted
a silence timeout; and news of many visited waypoints at once (scenario 3's late UUV4
once it hears them). A region of an older definition is bid for only after every
current one, and a UUV executing one gives it up when a newer definition reaches it.

A UUV executing a region visits its waypoints in Eq. 6.2 order, skipping those it
knows visited, and tells the other UUVs what it knows visited in a `VisitReport` frame
after each visit (on `REPEAT` ticks running) and every `rebroadcast` period
(bucket-brigade style, §6.2.2). With a `dwell`, a robot identifying a contact surveys
its location for that long (§6.2.3).
`SurveyCoverage` measures both variants alike for Table 6.1.
The same machinery executes a split Search task of reqno 1 (§6.4, `SearchArea`): its
interest points are the waypoints, its instances the regions, cut among the robots able
to search less those believed busy with another task (an intercept, a repair), and cut
anew as soon as that set changes. With a `local_search` radius, a
crawler no robot has told of a contact searches a small area by itself, then the rings
around it while it still hears no one (`LocalSearch`, §6.3 at loss rate 1), in either
variant.
"""

from __future__ import annotations

import math
import statistics
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from demircf.mission.model import Point, Task
from demircf.planning.regions import (
    RegionNames,
    define,
    local_rings,
    members,
    next_waypoint,
    region_cost,
    region_task,
)
from demircf.runtime.agent import RobotAgent
from generated.task_fsm import EXECUTION_TASK_STATES, OPEN_TASK_STATES, TaskState
from sim.controllers import DONE, RUNNING, ControlOutcome, GoTo, Status
from sim.perception import DEFAULT_SENSORS
from sim.scenario import Scenario
from sim.world import World, distance

if TYPE_CHECKING:
    from sim.search import SearchArea


WAYPOINT_TYPE = "VISIT"
"""The mission's task type whose tasks are the survey's waypoints."""

SUPERSEDED = 1e6
"""Added to a robot's bid for a region of an older definition than the newest it knows."""

STEADY = 1.0
"""A change in the UUVs a UUV believes active makes it cut anew once the change has
lasted this share of the silence timeout: a robot falsely suspected under loss and soon
heard again (Table 4.5's timers fire on silence) leaves the regions alone."""

REPEAT = 3
"""A UUV sends its report on this many ticks running after a visit: each copy is lost
on its own, so news of a visit outruns a lossy radio (at loss 0.75 it cut redundant
visits by about half, for some 4 % more frames)."""

NEWS = 0.1
"""A report naming at least this share of the waypoints as visited news to a UUV makes it
cut its regions anew (§6.3 scenario 3)."""

_WORKING = EXECUTION_TASK_STATES | {TaskState.OTHERS_INEXEC}
_HELD = EXECUTION_TASK_STATES


@dataclass(frozen=True)
class VisitReport:
    """A radio frame naming the waypoints its sender knows visited (a bitmap on the air)."""

    visited: frozenset[int]

    @property
    def type(self) -> str:
        """The frame's name in traces and message counts."""
        return "VISITED"


@dataclass
class SurveyCoverage:
    """Truth of the survey for Table 6.1: first visits and visits of every waypoint."""

    waypoints: frozenset[int]
    first: dict[int, float] = field(default_factory=dict)
    visits: Counter[int] = field(default_factory=Counter)
    by_robot: Counter[str] = field(default_factory=Counter)

    def visit(self, robot: str, waypoint: int, now: float) -> None:
        """`robot` reached `waypoint`, which it set out to visit, at `now`."""
        self.first.setdefault(waypoint, now)
        self.visits[waypoint] += 1
        self.by_robot[robot] += 1

    def summary(self) -> dict[str, Any]:
        """M_C figures: completion, its time, mean first visit, visits per waypoint."""
        counts = [self.visits[w] for w in sorted(self.waypoints)]
        complete = self.waypoints <= set(self.first)
        return {
            "waypoints": len(self.waypoints),
            "visited": len(set(self.first) & self.waypoints),
            "done_at": max(self.first.values()) if complete and self.first else None,
            "first_visit_mean": statistics.fmean(self.first.values()) if self.first else None,
            "visits_mean": statistics.fmean(counts) if counts else 0.0,
            "visits_std": statistics.pstdev(counts) if counts else 0.0,
            "visits_by_robot": dict(sorted(self.by_robot.items())),
        }


@dataclass
class _Knowledge:
    """What one UUV knows of the survey and when it last cut regions."""

    visited: set[int] = field(default_factory=set)
    team: tuple[str, ...] = ()
    seen: tuple[str, ...] = ()
    since: float = 0.0
    second: int = -1
    due: str = "start"
    """Why it is to cut regions anew ("start", "team", "news"), empty for no reason."""
    report: int = 0
    joined: float = 0.0
    newest: int = -1


class Survey:
    """The region variant of one run: every UUV's knowledge, regions and controllers."""

    def __init__(
        self,
        scenario: Scenario,
        world: World,
        coverage: SurveyCoverage,
        search: SearchArea | None = None,
    ) -> None:
        mission = scenario.mission
        if search is None:
            tasks = [t for t in mission.tasks if t.type == WAYPOINT_TYPE]
            self.points: dict[int, Point] = {
                t.id: t.relinfo.location for t in tasks if t.relinfo.location is not None
            }
            self.reqcap = frozenset().union(*(t.reqcap for t in tasks))
            self.reach = scenario.reach.get(WAYPOINT_TYPE, scenario.body("").radius)
        else:
            self.points = dict(enumerate(search.points))
            self.reqcap = search.task.reqcap
            self.reach = search.reach
        self.search = search
        self.uuvs = tuple(r.id for r in mission.robots if self.reqcap <= r.capabilities)
        self.names = RegionNames(len(self.points), max(1, len(self.uuvs)))
        self.settle = scenario.timing.beacon or scenario.timing.heartbeat
        # Over a split search a robot acts on another leaving or coming back to the
        # search at once: failures are the silence timeout's already (Table 4.5).
        self.steady = STEADY * scenario.timing.silence if search is None else 0.0
        self.world = world
        self.coverage = coverage
        self.known: dict[str, _Knowledge] = {}
        self.defined = 0
        self.why = ""
        """Why the latest regions were cut (for the trace)."""
        self._costs: dict[tuple[str, int], tuple[float, float]] = {}

    def waypoint_ids(self) -> frozenset[int]:
        """The mission tasks that are waypoints, not tasks, in this variant (over a split
        search: the Search task itself, which its instance tasks stand for)."""
        if self.search is not None:
            return frozenset({self.search.task.id})
        return frozenset(self.points)

    def join(self, robot: str, now: float) -> None:
        """`robot` starts (or arrives) knowing no waypoint visited."""
        if robot in self.uuvs:
            self.known[robot] = _Knowledge(joined=now)

    # ---- cutting regions (§6.2.1, Eq. 6.1) ----

    def regions(self, robot: str, agent: RobotAgent, now: float) -> list[Task]:
        """The REGION tasks `robot` defines now, if it has reason to (module docstring)."""
        me = self.known.get(robot)
        if me is None:
            return []
        me.newest = max(
            (self.names.epoch(t) for t in agent.specs if self.names.is_region(t)), default=-1
        )
        team = self._team(robot, agent)
        if team != me.seen:
            me.seen, me.since = team, now
        if me.team and team != me.team and now - me.since >= self.steady:
            me.due = me.due or "team"
        second = math.floor(now)
        if not me.due or now < me.joined + self.settle or second <= me.second:
            return []
        if robot not in team:
            return []  # busy with another task: it leaves the cutting to the searchers
        if me.due == "team" and team == me.team:
            me.due = ""  # the team changed and changed back: nothing to cut anew
            return []
        self.why, me.due, me.team, me.second = me.due, "", team, second
        unvisited = {w: p for w, p in self.points.items() if w not in me.visited}
        if not unvisited:
            return []
        positions = {r: self.world.position(r) for r in team}
        cut = define(team, positions, unvisited)
        self.defined += 1
        return [
            region_task(
                self.names.id(second, len(me.visited), self.uuvs.index(owner)),
                waypoints,
                self.points,
                self.reqcap,
            )
            for owner, waypoints in cut.items()
        ]

    def _team(self, robot: str, agent: RobotAgent) -> tuple[str, ...]:
        """The UUVs `robot` believes active: itself and those heard and not believed failed;
        over a split search, less those it believes busy with another task (§6.4)."""
        failed, busy = agent.failed(), self._busy(agent)
        # A split search has no task on the air before its first cut: its robots, all
        # deployed at once, count on each other until the silence timeout says otherwise.
        deployed = self.search is not None
        return tuple(
            r
            for r in self.uuvs
            if r not in busy
            and (
                r == robot
                or (
                    r in agent.robots
                    and (deployed or agent.robots[r].heard > 0)
                    and r not in failed
                )
            )
        )

    def _busy(self, agent: RobotAgent) -> frozenset[str]:
        """Over a split search, the robots `agent` believes work on a task that is no
        search instance (an intercept, a repair): they search no instance (§6.4)."""
        if self.search is None:
            return frozenset()
        return frozenset(
            belief.owner
            for task, belief in agent.tasks.items()
            if not self.names.is_region(task)
            and belief.owner is not None
            and belief.state in _WORKING
        )

    def outdated(self, robot: str, agent: RobotAgent) -> list[int]:
        """Regions of an older definition that `robot` holds while a region of the newest
        one is open to bids: to give up for it (§6.2.2). With none open, an old region
        is the clean-up of what the newer ones left, and the robot keeps it."""
        me = self.known.get(robot)
        if me is None:
            return []
        regions = [
            (t, belief.state)
            for t, belief in sorted(agent.tasks.items())
            if self.names.is_region(t)
        ]
        if not any(self.names.epoch(t) == me.newest and s in OPEN_TASK_STATES for t, s in regions):
            return []
        return [t for t, s in regions if s in _HELD and self.names.epoch(t) < me.newest]

    # ---- bids and execution (§6.2.2, Eq. 6.2, Table 6.2) ----

    def cost(self, robot: str, task: Task, now: float) -> float:
        """The robot's bid for a region: distance to its interest point, after every
        current region when the region is of an older definition."""
        if robot not in self.known:
            return math.inf  # not a UUV: it cannot survey
        key = (robot, task.id)
        cached = self._costs.get(key)
        if cached is not None and cached[0] == now:
            return cached[1]
        me = self.known[robot]
        left = [self.points[w] for w in members(task) if w not in me.visited]
        value = region_cost(self.world.position(robot), left)
        if self.names.epoch(task.id) < me.newest:
            value += SUPERSEDED
        self._costs[key] = (now, value)
        return value

    def controller(self, robot: str, agent: RobotAgent, task: Task) -> SurveyRegion:
        """The controller that makes `robot` visit the waypoints of region `task`."""
        return SurveyRegion(self, robot, agent, task.id, members(task))

    def claimed(self, robot: str, agent: RobotAgent, task: int) -> set[int]:
        """Waypoints of the regions `robot` believes others execute that outrank its own
        region `task` (a newer definition, or the same one and a smaller id): it leaves
        them to those robots, so that overlapping regions are not surveyed twice."""
        mine = self.names.epoch(task)
        found: set[int] = set()
        for other, belief in agent.tasks.items():
            owner = belief.owner
            if (
                belief.state is not TaskState.OTHERS_INEXEC
                or owner is None
                or other == task
                or not self.names.is_region(other)
            ):
                continue
            theirs = self.names.epoch(other)
            if theirs > mine or (theirs == mine and owner < robot):
                found.update(members(agent.specs[other]))
        return found

    def visit(self, robot: str, waypoint: int, now: float) -> None:
        """`robot` reached `waypoint`: it knows it visited, and tells the others on the
        next `REPEAT` ticks."""
        self.coverage.visit(robot, waypoint, now)
        me = self.known[robot]
        me.visited.add(waypoint)
        me.report = REPEAT

    # ---- visit reports (§6.2.2, bucket brigade) ----

    def report(self, robot: str, periodic: bool) -> VisitReport | None:
        """The report `robot` sends now: just after a visit, or every period when it
        knows any waypoint visited."""
        me = self.known.get(robot)
        if me is None or not me.visited or not (me.report or periodic):
            return None
        me.report = max(0, me.report - 1)
        return VisitReport(frozenset(me.visited))

    def hear(self, robot: str, report: VisitReport) -> None:
        """`robot` learns the visited waypoints of `report`; much news makes it cut anew."""
        me = self.known.get(robot)
        if me is None:
            return
        news = report.visited - me.visited
        me.visited |= news
        if len(news) >= max(1, math.ceil(NEWS * len(self.points))):
            me.due = me.due or "news"

    def summary(self) -> dict[str, Any]:
        """How many times regions were cut, and the regions-specific figures."""
        return {"definitions": self.defined}


class SurveyRegion:
    """Visit the waypoints of one region in Eq. 6.2 order, skipping those known visited
    and those of outranking regions others execute (`Survey.claimed`); done when none is
    left (§6.2.2)."""

    def __init__(
        self,
        survey: Survey,
        robot: str,
        agent: RobotAgent,
        task: int,
        waypoints: tuple[int, ...],
    ) -> None:
        self.survey = survey
        self.robot = robot
        self.agent = agent
        self.task = task
        self.waypoints = list(waypoints)
        self.target: int | None = None
        self.leg: GoTo | None = None

    def step(self, world: World) -> Status:
        known = self.survey.known[self.robot].visited
        if self.target is not None and self.target in known:
            self.target = self.leg = None
        if self.target is None:
            skip = known | self.survey.claimed(self.robot, self.agent, self.task)
            left = [w for w in self.waypoints if w not in skip]
            if not left:
                return DONE
            points = [self.survey.points[w] for w in left]
            self.target = left[next_waypoint(world.position(self.robot), points)]
            self.leg = GoTo(self.robot, self.survey.points[self.target], self.survey.reach)
        assert self.leg is not None
        status = self.leg.step(world)
        if status.outcome is ControlOutcome.DONE:
            self.survey.visit(self.robot, self.target, world.time)
            self.target = self.leg = None
            return RUNNING
        return status


@dataclass
class _Crawler:
    """One crawler's small area and the rings around it, and how far it got
    (`LocalSearch`)."""

    rings: tuple[tuple[Point, ...], ...]
    ring: int = 0
    """The outermost ring it has opened (0: its small area)."""
    searched: set[Point] = field(default_factory=set)
    skipped: set[Point] = field(default_factory=set)
    sensed: set[int] = field(default_factory=set)
    informed_at: float | None = None
    started: bool = False
    done: bool = False
    leg: GoTo | None = None

    @property
    def cells(self) -> tuple[Point, ...]:
        """The cells of its small area and of the rings it has opened, inside out."""
        return tuple(c for ring in self.rings[: self.ring + 1] for c in ring)


class LocalSearch:
    """Crawlers cut off from the team search a small area by themselves (§6.3, loss 1).

    A crawler is a robot that can execute the tasks of the `discover` rules and surveys
    no waypoint. Its small area is the cells two camera ranges wide whose centres lie
    within `mcm.local_search` of where it was deployed; around it lie rings one cell
    wide, outward to the world's farthest cell (`demircf.planning.regions.local_rings`). While it
    believes every other robot failed (none heard for a silence timeout, Table 4.5) and
    none has told it of a contact (a discovered task it did not sense itself), and it
    executes, auctions or is awarded nothing, it drives through the centres of the cells
    it has not searched, in Eq. 6.2 order; its small area searched, it opens the next
    ring, and so on until the world is searched, when it holds its place. What its camera
    finds becomes its own task, identified and announced like any other (§6.2.3). A
    crawler that hears the team waits for the contacts the UUVs detect, as before (it
    opens no ring while it hears anyone), and once told of one it follows the contacts
    for good.
    """

    def __init__(
        self, scenario: Scenario, world: World, log: Callable[[dict[str, Any]], None]
    ) -> None:
        rules = scenario.discover
        self.types = frozenset(rule.type for rule in rules)
        reqcap = frozenset().union(*(rule.reqcap for rule in rules))
        survey = [t.reqcap for t in scenario.mission.tasks if t.type == WAYPOINT_TYPE]
        sonar = frozenset().union(*survey) if survey else None
        self.crawlers = frozenset(
            r.id
            for r in scenario.mission.robots
            if reqcap <= r.capabilities and not (sonar is not None and sonar <= r.capabilities)
        )
        self.radius = scenario.mcm.local_search
        self.spacing = 2.0 * camera_range(scenario, reqcap)
        self.reach = min((scenario.reach.get(t, math.inf) for t in self.types), default=math.inf)
        if not math.isfinite(self.reach):
            self.reach = scenario.body("").radius
        self.size = scenario.size
        self.world = world
        self.log = log
        self.known: dict[str, _Crawler] = {}

    def join(self, robot: str) -> None:
        """`robot` is deployed (or arrives) where it is now: its small area lies around."""
        if robot in self.crawlers:
            here = self.world.position(robot)
            self.known[robot] = _Crawler(local_rings(here, self.radius, self.spacing, self.size))

    def sensed(self, robot: str, tasks: list[Task]) -> None:
        """`robot`'s own sensors found `tasks`: they tell it of nothing."""
        me = self.known.get(robot)
        if me is not None:
            me.sensed.update(task.id for task in tasks)

    def searching(self, robot: str, agent: RobotAgent, busy: bool, now: float) -> bool:
        """Whether `robot` searches its small area or the rings around it this tick: a
        crawler cut off from the team and told of no contact, with no task to execute
        (`busy`) and no auction or award of its own."""
        me = self.known.get(robot)
        if me is None or me.informed_at is not None:
            return False
        if self._told(me, agent):
            me.informed_at = now
            self.log({"ev": "local_search", "robot": robot, "status": "informed"})
            return False
        alone = set(agent.robots) <= agent.failed()
        idle = alone and not busy and agent.current() is None and not me.done
        if idle and not me.started:
            me.started = True
            self.log({"ev": "local_search", "robot": robot, "status": "start"})
        if not idle:
            me.leg = None  # re-planned from wherever it is when it resumes
        return idle

    def _told(self, me: _Crawler, agent: RobotAgent) -> bool:
        """Whether the agent knows a discovered task its own sensors did not find."""
        return any(t not in me.sensed for t, spec in agent.specs.items() if spec.type in self.types)

    def step(self, robot: str) -> None:
        """One physics step of `robot`'s search: on to the next cell centre, the next
        ring once its cells are searched, or done after the last."""
        me = self.known[robot]
        if me.done:
            return
        here = self.world.position(robot)
        me.searched.update(c for c in me.cells if distance(here, c) <= self.reach)
        if me.leg is None:
            left = self._left(me)
            while not left and me.ring + 1 < len(me.rings):
                me.ring += 1
                self.log({"ev": "local_search", "robot": robot, "status": "ring", "ring": me.ring})
                left = self._left(me)
            if not left:
                me.done = True
                self.log({"ev": "local_search", "robot": robot, "status": "done"})
                return
            target = left[next_waypoint(here, left)]
            me.leg = GoTo(robot, target, tolerance=self.reach)
        status = me.leg.step(self.world)
        if status.outcome is ControlOutcome.DONE:
            me.searched.add(me.leg.point)
            me.leg = None
        elif status.outcome is ControlOutcome.FAILED:
            me.skipped.add(me.leg.point)
            me.leg = None

    @staticmethod
    def _left(me: _Crawler) -> list[Point]:
        """The cells opened to `me` that it has neither searched nor skipped."""
        return [c for c in me.cells if c not in me.searched and c not in me.skipped]

    def summary(self) -> dict[str, Any]:
        """Per crawler: the cells of its small area and the rings it opened, the last
        ring it opened (0: none beyond its small area), how many cells it searched, and
        when it was first told of a contact (None: never)."""
        return {
            robot: {
                "cells": len(me.cells),
                "ring": me.ring,
                "searched": len(me.searched),
                "informed_at": me.informed_at,
            }
            for robot, me in sorted(self.known.items())
        }


def camera_range(scenario: Scenario, reqcap: frozenset[str]) -> float:
    """The longest range of the sensors among `reqcap` (the crawlers' cameras, §6.3), or
    the default body's sensor range when none of them is a sensor."""
    ranges = [
        scenario.sensors.get(cap, DEFAULT_SENSORS[cap].range)
        for cap in sorted(reqcap)
        if cap in DEFAULT_SENSORS
    ]
    return max(ranges, default=scenario.body("").sensor_range)
