"""The mission model of DEMiR-CF (Sariel 2007, §4.2).

A mission is a directed acyclic graph of tasks. Each task is the septuple
⟨id, type, reqcap, deplist, reqno, relinfo, precinfo⟩ of §4.2 / Table 4.2, and the
team is a list of robots with capability sets (Table 4.1). `relinfo`, `precinfo` and
`reqno` may change while the mission runs, and online tasks may be added (§4.2, §1.2);
every change is validated against the whole mission, and every problem is reported as
a `MissionError` that names the offending field.

Example:
    >>> bumper = Robot("R1", frozenset({"BUMPER"}), speed=0.1, start=(0.5, 0.5))
    >>> push = Task(0, "MOVE", frozenset({"BUMPER"}))
    >>> mission = Mission([push], [bumper])
    >>> mission.graph().order
    ('S', 0, 'T')
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Iterable, Iterator, Mapping, Sequence, Set
from dataclasses import dataclass, field, replace
from enum import StrEnum
from typing import Any, Final

Point = tuple[float, float]
"""A position ``(x, y)`` in metres."""

FieldPath = tuple[str | int, ...]
"""Where a value sits in the mission document: keys and list indices, e.g.
``("tasks", 3, "deplist", 1)``."""

Node = int | str
"""A node of the mission graph: a task id, `START` or `TERMINAL`."""

START: Final = "S"
"""The dummy initial task added to the mission graph (§4.2, Fig. 4.2)."""

TERMINAL: Final = "T"
"""The dummy termination task added to the mission graph (§4.2, Fig. 4.2)."""

TASK_STATES: Final = (
    "available",
    "uncertain",
    "self_auctioned",
    "others_auctioned",
    "awarded",
    "self_inexec_wait_sync",
    "self_inexec",
    "others_inexec",
    "achieved",
    "unachievable",
)
"""The task states of the task FSMs (§4.8.1, Fig. 4.7-4.8); tasks start `available`."""


def format_path(path: FieldPath) -> str:
    """Render a field path the way users write it, e.g. ``tasks[3].deplist[1]``."""
    text = ""
    for segment in path:
        if isinstance(segment, int):
            text += f"[{segment}]"
        else:
            text += f".{segment}" if text else segment
    return text


class Objective(StrEnum):
    """The two objectives of §5.2.1.3."""

    PATH = "path"
    """Minimize the total path length of all robots (Algorithm 5)."""
    TIME = "time"
    """Minimize the time until every task is done (Algorithm 6)."""


class BidRule(StrEnum):
    """How a robot forms its rough schedule and bids (§5.2.1; `demircf.runtime.rough`)."""

    CC = "cc"
    """Eq. 5.1 region, CC costs (Eq. 5.3)."""
    FAC = "fac"
    """Eq. 5.1 region, FAC costs (Eq. 5.4)."""
    INSERTION = "insertion"
    """Own route of an SSI team allocation; insertion bids."""


OWN_COSTS = "dptss"
"""The `bid` value that keeps the runner's own costs and DPTSS selection (§4.5) for a
target-visiting mission, as every mission without a `bid` had them before the default
became `DEFAULT_BID`."""

DEFAULT_BID = BidRule.INSERTION
"""The bid rule of a target-visiting mission without a `bid` field (`Mission.rule`): the
best measured, chosen over the thesis's CC for quality (README, "Defaults")."""


@dataclass(frozen=True)
class Problem:
    """One thing wrong with a mission: where it is and what is wrong."""

    path: FieldPath
    message: str
    line: int | None = None

    def render(self, source: str | None = None) -> str:
        """Format as ``source:line: path: message``, leaving out the parts not known."""
        where = [source] if source else []
        if self.line is not None:
            where.append(str(self.line))
        parts = (":".join(where), format_path(self.path), self.message)
        return ": ".join(part for part in parts if part)


class MissionError(ValueError):
    """An invalid mission; `problems` lists every problem found, `source` names the file."""

    def __init__(self, problems: Sequence[Problem], source: str | None = None) -> None:
        self.problems: tuple[Problem, ...] = tuple(problems)
        self.source = source
        super().__init__("\n".join(problem.render(source) for problem in self.problems))


class DepKind(StrEnum):
    """The two kinds of precedence relation in a deplist (§4.2, item 4).

    A hard dependency means sequential execution: the task cannot start before the
    task it depends on is achieved. A soft dependency allows parallel execution.
    """

    HARD = "hard"
    SOFT = "soft"

    @property
    def letter(self) -> str:
        """The thesis's one-letter tag: ``H`` or ``S``."""
        return "H" if self is DepKind.HARD else "S"


@dataclass(frozen=True)
class Dependency:
    """One deplist entry: the id of the task depended on and the kind of dependency."""

    task: int
    kind: DepKind = DepKind.HARD

    def __str__(self) -> str:
        return f"{self.kind.letter}{self.task}"

    @classmethod
    def parse(cls, text: str) -> Dependency:
        """Read the thesis shorthand of Table 4.2: ``H`` or ``S`` and a task id, e.g. ``H0``."""
        kinds = {kind.letter: kind for kind in DepKind}
        digits = text[1:]
        if text[:1] not in kinds or not digits.isascii() or not digits.isdigit():
            raise ValueError(f"{text!r} is not a dependency like 'H0' or 'S1'")
        return cls(int(digits), kinds[text[0]])


@dataclass(frozen=True)
class RelInfo:
    """Task-related information (§4.2, item 6): where the task's object is and goes.

    Attributes:
        location: the latest known location of the task's object or target.
        destination: the target location the object is to be brought to.
        area: a polygon (three or more corners) for area tasks such as cleaning or search.
        object: a name for the physical object the task is about, e.g. ``box1``.
        reqcs: the consumable capacity (e.g. fuel) the task needs, ``reqcs(t_i)`` of
            Algorithm 1 (§4.4.1).
        instances: how the coalition executing an area task splits it (§6.4): one
            ``(robot, interest points in visiting order)`` pair per member, decided by
            its leader at run time and spread as a revision of the task (never read
            from a mission file).
    """

    location: Point | None = None
    destination: Point | None = None
    area: tuple[Point, ...] = ()
    object: str | None = None
    reqcs: float | None = None
    instances: tuple[tuple[str, tuple[Point, ...]], ...] = ()


@dataclass(frozen=True)
class PrecInfo:
    """Precaution information (§4.2, item 7): task state, estimated achievement time, cost.

    Attributes:
        state: one of `TASK_STATES`; ``available`` before the mission starts.
        estimated_achievement_time: mission time in seconds by which the executing robot
            expects to achieve the task (the deadline checked by the precautions, Table 4.4).
        execution_cost: the current execution cost announced by the executing robot.
    """

    state: str = "available"
    estimated_achievement_time: float | None = None
    execution_cost: float | None = None


@dataclass(frozen=True)
class Task:
    """A mission task, the septuple ⟨id, type, reqcap, deplist, reqno, relinfo, precinfo⟩.

    Attributes:
        id: unique task number common to all robots (§4.2, item 1).
        type: the task type naming its actions, e.g. ``MOVE`` (item 2).
        reqcap: capabilities a robot must have to execute the task (item 3).
        deplist: hard and soft dependencies on other tasks (item 4).
        reqno: minimum number of robots that must execute the task together (item 5).
        relinfo: task-related information (item 6).
        precinfo: precaution information (item 7).
    """

    id: int
    type: str
    reqcap: frozenset[str] = frozenset()
    deplist: tuple[Dependency, ...] = ()
    reqno: int = 1
    relinfo: RelInfo = field(default_factory=RelInfo)
    precinfo: PrecInfo = field(default_factory=PrecInfo)

    def __post_init__(self) -> None:
        object.__setattr__(self, "reqcap", frozenset(self.reqcap))
        object.__setattr__(self, "deplist", tuple(self.deplist))

    def predecessors(self, kind: DepKind) -> frozenset[int]:
        """Ids of the tasks this task depends on with the given kind of dependency."""
        return frozenset(dep.task for dep in self.deplist if dep.kind is kind)


@dataclass(frozen=True)
class Robot:
    """A team member (§4.3, Table 4.1).

    Attributes:
        id: unique robot name, e.g. ``R1``.
        capabilities: the capabilities the robot has, e.g. ``{"BUMPER", "GRIPPER"}``.
        speed: nominal speed in metres per second.
        start: start position in metres.
        capacity: consumable capacity (e.g. fuel), ``curcs_j`` of Algorithm 1, or None
            when the robot's resources are not limited.
    """

    id: str
    capabilities: frozenset[str]
    speed: float
    start: Point
    capacity: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "capabilities", frozenset(self.capabilities))

    def suits(self, task: Task) -> bool:
        """Whether the robot is a suitable robot for `task`: reqcap ⊆ cap (§4.4)."""
        return task.reqcap <= self.capabilities


@dataclass(frozen=True)
class WorldBounds:
    """The rectangle ``[0, width] x [0, height]`` (metres) all positions must lie in."""

    width: float
    height: float

    def contains(self, point: Point) -> bool:
        """Whether `point` lies in the world rectangle, borders included."""
        return 0.0 <= point[0] <= self.width and 0.0 <= point[1] <= self.height


class MissionGraph:
    """The mission DAG with its dummy start and terminal nodes (§4.2, Fig. 4.2).

    An arc ``u → v`` means `u` precedes `v`. `START` precedes every task without
    dependencies and every task nothing depends on precedes `TERMINAL`, so the graph is
    connected even when the tasks are not. Arcs to and from the dummy nodes have no kind.
    """

    def __init__(self, tasks: Sequence[Task], order: Sequence[int]) -> None:
        """Build the view of valid `tasks` whose topological order is `order`."""
        self.order: tuple[Node, ...] = (START, *order, TERMINAL)
        position = {node: index for index, node in enumerate(self.order)}
        self._kinds: dict[tuple[Node, Node], DepKind | None] = {}
        for task in tasks:
            for dep in task.deplist:
                self._kinds[(dep.task, task.id)] = dep.kind
        self._succ: dict[Node, list[Node]] = {node: [] for node in self.order}
        self._pred: dict[Node, list[Node]] = {node: [] for node in self.order}
        for before, after in self._kinds:
            self._succ[before].append(after)
            self._pred[after].append(before)
        for task_id in order:
            if not self._pred[task_id]:
                self._link(START, task_id)
            if not self._succ[task_id]:
                self._link(task_id, TERMINAL)
        if not order:
            self._link(START, TERMINAL)
        for lists in (self._succ, self._pred):
            for nodes in lists.values():
                nodes.sort(key=position.__getitem__)

    def _link(self, before: Node, after: Node) -> None:
        self._kinds[(before, after)] = None
        self._succ[before].append(after)
        self._pred[after].append(before)

    @property
    def edges(self) -> tuple[tuple[Node, Node], ...]:
        """Every arc ``(before, after)``, dummy arcs included."""
        return tuple(self._kinds)

    def kind(self, before: Node, after: Node) -> DepKind | None:
        """The dependency kind of arc ``before → after``: None for dummy arcs, KeyError for
        a pair that is not an arc."""
        return self._kinds[(before, after)]

    def successors(self, node: Node) -> tuple[Node, ...]:
        """Nodes with an arc from `node`, in topological order."""
        return tuple(self._succ[node])

    def predecessors(self, node: Node) -> tuple[Node, ...]:
        """Nodes with an arc to `node`, in topological order."""
        return tuple(self._pred[node])


class Mission:
    """A DEMiR-CF mission: tasks, robots and the capability vocabulary (§4.2-4.3).

    The constructor validates the whole mission and raises `MissionError` listing every
    problem. Tasks are immutable; `add_task` and `update_task` replace them after
    validating the changed mission, so a `Mission` is always valid.

    Args:
        tasks: the tasks, in document order.
        robots: the team.
        capabilities: the capability vocabulary; when None, every capability a robot has
            or a task requires, sorted.
        name: a short name for the mission.
        description: free text.
        world: the rectangle positions must lie in, or None for no bound.
        objective: what the team optimizes (§5.2.1.3): total path or time.
        bid: the bid rule of target-visiting missions (`demircf.runtime.rough`), or None for
            the default (`rule`: insertion for a target-visiting mission, else the
            runner's own costs).
        task_switching: task switching (§4.4, spec `RobotTakeOverTask`): a free robot
            takes over a single-robot task another robot executes when its own cost is
            below the holder's by this fraction; None (the default) for no switching.
    """

    def __init__(
        self,
        tasks: Iterable[Task],
        robots: Iterable[Robot],
        capabilities: Iterable[str] | None = None,
        *,
        name: str = "",
        description: str = "",
        world: WorldBounds | None = None,
        objective: Objective = Objective.PATH,
        bid: BidRule | str | None = None,
        task_switching: float | None = None,
    ) -> None:
        task_list = tuple(tasks)
        robot_list = tuple(robots)
        if capabilities is None:
            mentioned = {cap for robot in robot_list for cap in robot.capabilities}
            mentioned.update(cap for task in task_list for cap in task.reqcap)
            capabilities = sorted(mentioned)
        self._capabilities = tuple(capabilities)
        self._name = name
        self._description = description
        self._world = world
        self._objective = Objective(objective)
        self._own_costs = bid == OWN_COSTS
        self._bid = None if bid is None or self._own_costs else BidRule(bid)
        if task_switching is not None and not 0.0 <= task_switching < 1.0:
            message = f"the margin must be in [0, 1), got {task_switching}"
            raise MissionError([Problem(("task_switching",), message)])
        self._task_switching = task_switching
        _raise_problems(self._capabilities, robot_list, task_list, world)
        self._robots = {robot.id: robot for robot in robot_list}
        self._tasks = {task.id: task for task in task_list}

    @property
    def capabilities(self) -> tuple[str, ...]:
        """The capability vocabulary; capability codes are positions from 1 (Table 4.2)."""
        return self._capabilities

    @property
    def name(self) -> str:
        """A short name for the mission."""
        return self._name

    @property
    def description(self) -> str:
        """Free text describing the mission."""
        return self._description

    @property
    def world(self) -> WorldBounds | None:
        """The rectangle all positions lie in, or None when positions are not bounded."""
        return self._world

    @property
    def objective(self) -> Objective:
        """What the team optimizes: total path (Algorithm 5) or time (Algorithm 6)."""
        return self._objective

    @property
    def bid(self) -> BidRule | None:
        """The bid rule the mission names (its `bid` field), None when it names none or
        names `OWN_COSTS`."""
        return self._bid

    @property
    def bid_field(self) -> str | None:
        """The mission's `bid` field as written: a rule's name, `OWN_COSTS` or None."""
        if self._own_costs:
            return OWN_COSTS
        return None if self._bid is None else self._bid.value

    @property
    def visiting(self) -> bool:
        """Whether this is a target-visiting mission (the MTRP of §5.5): every task has a
        location, needs one robot and depends on no other task, and every robot can do
        every task (the rules' team plans give any target to any robot: with a task
        only some robots can do, a plan that gives it to another leaves it to none)."""
        return bool(self._tasks) and all(
            task.relinfo.location is not None
            and task.reqno == 1
            and not task.deplist
            and all(robot.suits(task) for robot in self._robots.values())
            for task in self._tasks.values()
        )

    @property
    def rule(self) -> BidRule | None:
        """The bid rule robots plan by: the mission's `bid`, else `DEFAULT_BID` for a
        target-visiting mission (`visiting`), else None (the runner's own costs).

        The default is the best rule measured, not the thesis's: the insertion rule is
        0.6-0.8 % above the proven MTRP optimum where the thesis's CC (Eq. 5.1/5.3) is
        near 10 % (`docs/results/grid300/`, `docs/results/switching/`); ``bid: cc`` or
        ``bid: fac`` brings back §5.2's rules."""
        if self._bid is not None or self._own_costs:
            return self._bid
        return DEFAULT_BID if self.visiting else None

    @property
    def task_switching(self) -> float | None:
        """The margin of task switching (§4.4), None when robots do not switch."""
        return self._task_switching

    def options(self) -> dict[str, Any]:
        """The keyword arguments that rebuild this mission's name, description, world,
        objective, bid rule and task switching, for a copy with other tasks or robots."""
        return {
            "name": self._name,
            "description": self._description,
            "world": self._world,
            "objective": self._objective,
            "bid": self.bid_field,
            "task_switching": self._task_switching,
        }

    def with_strategy(
        self,
        objective: Objective | None = None,
        bid: BidRule | str | None = None,
        task_switching: float | None = None,
    ) -> Mission:
        """The same mission with another objective, bid rule and/or task-switching
        margin (None keeps them)."""
        options = self.options()
        if objective is not None:
            options["objective"] = objective
        if bid is not None:
            options["bid"] = bid
        if task_switching is not None:
            options["task_switching"] = task_switching
        return Mission(self.tasks, self.robots, self.capabilities, **options)

    @property
    def tasks(self) -> tuple[Task, ...]:
        """The tasks in document order (online tasks last)."""
        return tuple(self._tasks.values())

    @property
    def robots(self) -> tuple[Robot, ...]:
        """The team in document order."""
        return tuple(self._robots.values())

    def task(self, task_id: int) -> Task:
        """The task with id `task_id`; KeyError if there is none."""
        try:
            return self._tasks[task_id]
        except KeyError:
            raise KeyError(f"no task with id {task_id}") from None

    def robot(self, robot_id: str) -> Robot:
        """The robot with id `robot_id`; KeyError if there is none."""
        try:
            return self._robots[robot_id]
        except KeyError:
            raise KeyError(f"no robot with id {robot_id!r}") from None

    def hard_predecessors(self, task_id: int) -> frozenset[int]:
        """Ids of the tasks `task_id` hard-depends on (must be achieved before it starts)."""
        return self.task(task_id).predecessors(DepKind.HARD)

    def soft_predecessors(self, task_id: int) -> frozenset[int]:
        """Ids of the tasks `task_id` soft-depends on (may be executed in parallel)."""
        return self.task(task_id).predecessors(DepKind.SOFT)

    def suitable_robots(self, task_id: int) -> tuple[Robot, ...]:
        """The robots having every capability in the task's reqcap (§4.4), in team order."""
        task = self.task(task_id)
        return tuple(robot for robot in self._robots.values() if robot.suits(task))

    def topological_order(self) -> tuple[int, ...]:
        """Task ids ordered so that every task comes after the tasks it depends on.

        Ties are broken by the smaller id, so the order is deterministic.
        """
        return _topological_order(self._tasks.values())

    def graph(self) -> MissionGraph:
        """The DAG view of the mission with the dummy `START` and `TERMINAL` nodes."""
        return MissionGraph(self.tasks, self.topological_order())

    def add_task(self, task: Task, successors: Mapping[int, DepKind] | None = None) -> None:
        """Add an online task discovered or announced at run time (§4.2, §4.8.2).

        Args:
            task: the new task; its deplist may name only tasks already in the mission.
            successors: existing tasks that from now on depend on the new task, with the
                kind of that dependency.

        Raises:
            KeyError: a successor is not in the mission.
            MissionError: the changed mission is invalid (duplicate id, unknown
                dependency, cycle, unsatisfiable reqcap or reqno, ...).
        """
        successors = successors or {}
        for task_id in successors:
            self.task(task_id)
        changed = [
            replace(old, deplist=(*old.deplist, Dependency(task.id, successors[old.id])))
            if old.id in successors
            else old
            for old in self._tasks.values()
        ]
        changed.append(task)
        _raise_problems(self.capabilities, self.robots, changed, self.world)
        self._tasks = {each.id: each for each in changed}

    def update_task(
        self,
        task_id: int,
        *,
        reqno: int | None = None,
        relinfo: RelInfo | None = None,
        precinfo: PrecInfo | None = None,
    ) -> Task:
        """Change the run-time fields of a task (§4.2: relinfo, precinfo and reqno).

        Returns the updated task. Raises KeyError for an unknown task and `MissionError`
        when the new values are invalid; the mission is then left unchanged.
        """
        old = self.task(task_id)
        new = replace(
            old,
            reqno=old.reqno if reqno is None else reqno,
            relinfo=old.relinfo if relinfo is None else relinfo,
            precinfo=old.precinfo if precinfo is None else precinfo,
        )
        changed = [new if each.id == task_id else each for each in self._tasks.values()]
        _raise_problems(self.capabilities, self.robots, changed, self.world)
        self._tasks[task_id] = new
        return new

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Mission):
            return NotImplemented
        return self._key() == other._key()

    __hash__ = None  # type: ignore[assignment]  # missions change at run time

    def _key(self) -> tuple[object, ...]:
        return (
            self.name,
            self.description,
            self.world,
            self.capabilities,
            self.robots,
            self.tasks,
        )

    def __repr__(self) -> str:
        return f"Mission(name={self.name!r}, tasks={len(self._tasks)}, robots={len(self._robots)})"


def _topological_order(tasks: Iterable[Task]) -> tuple[int, ...]:
    """Kahn's algorithm over the dependency arcs, smallest ready id first."""
    waiting: dict[int, int] = {}
    dependents: dict[int, list[int]] = {}
    for task in tasks:
        prerequisites = {dep.task for dep in task.deplist}
        waiting[task.id] = len(prerequisites)
        for prerequisite in prerequisites:
            dependents.setdefault(prerequisite, []).append(task.id)
    ready = [task_id for task_id, count in waiting.items() if count == 0]
    heapq.heapify(ready)
    order: list[int] = []
    while ready:
        task_id = heapq.heappop(ready)
        order.append(task_id)
        for dependent in dependents.get(task_id, ()):
            waiting[dependent] -= 1
            if waiting[dependent] == 0:
                heapq.heappush(ready, dependent)
    return tuple(order)


def _raise_problems(
    capabilities: Sequence[str],
    robots: Sequence[Robot],
    tasks: Sequence[Task],
    world: WorldBounds | None,
) -> None:
    """Raise `MissionError` when `mission_problems` finds anything."""
    problems = mission_problems(capabilities, robots, tasks, world)
    if problems:
        raise MissionError(problems)


def mission_problems(
    capabilities: Sequence[str],
    robots: Sequence[Robot],
    tasks: Sequence[Task],
    world: WorldBounds | None = None,
) -> list[Problem]:
    """Every consistency problem of a mission, with paths into the mission document.

    Checks the conditions a mission must meet before execution (§2.4, Condition-1): known
    and available capabilities, enough suitable robots for each reqno, known and acyclic
    dependencies, unique ids, finite positions inside the world and valid precinfo.
    """
    problems: list[Problem] = []

    def report(path: FieldPath, message: str) -> None:
        problems.append(Problem(path, message))

    vocabulary = set(capabilities)
    for index, cap in enumerate(capabilities):
        if cap in capabilities[:index]:
            report(("capabilities", index), f"duplicate capability {cap!r}")
    if world is not None:
        for name in ("width", "height"):
            size = getattr(world, name)
            if not (math.isfinite(size) and size > 0):
                report(("world", name), f"must be a finite number > 0, got {size!r}")

    seen_robots: dict[str, int] = {}
    for index, robot in enumerate(robots):
        path: FieldPath = ("robots", index)
        if robot.id in seen_robots:
            report(
                (*path, "id"),
                f"duplicate robot id {robot.id!r} (also robots[{seen_robots[robot.id]}])",
            )
        seen_robots.setdefault(robot.id, index)
        for cap in sorted(robot.capabilities - vocabulary):
            report((*path, "capabilities"), _unknown_capability(cap, capabilities))
        if not (math.isfinite(robot.speed) and robot.speed > 0):
            report((*path, "speed"), f"must be a finite number > 0, got {robot.speed!r}")
        if robot.capacity is not None and not _non_negative(robot.capacity):
            report((*path, "capacity"), f"must be a finite number >= 0, got {robot.capacity!r}")
        problems.extend(_point_problems((*path, "start"), robot.start, world))

    available = {cap for robot in robots for cap in robot.capabilities}
    known = {task.id for task in tasks}
    seen_tasks: dict[int, int] = {}
    for index, task in enumerate(tasks):
        problems.extend(_task_problems(index, task, known, robots, capabilities, available, world))
        if task.id in seen_tasks:
            report(
                ("tasks", index, "id"),
                f"duplicate task id {task.id} (also tasks[{seen_tasks[task.id]}])",
            )
        seen_tasks.setdefault(task.id, index)
    problems.extend(_cycle_problems(tasks))
    return problems


def _task_problems(
    index: int,
    task: Task,
    known: Set[int],
    robots: Sequence[Robot],
    capabilities: Sequence[str],
    available: set[str],
    world: WorldBounds | None,
) -> Iterator[Problem]:
    """Problems of one task's fields (everything but duplicate ids and cycles)."""
    path: FieldPath = ("tasks", index)
    if task.id < 0:
        yield Problem((*path, "id"), f"task ids are numbers >= 0, got {task.id}")
    missing = False
    for cap in sorted(task.reqcap):
        if cap not in capabilities:
            missing = True
            yield Problem((*path, "reqcap"), _unknown_capability(cap, capabilities))
        elif cap not in available:
            missing = True
            yield Problem((*path, "reqcap"), f"no robot has capability {cap!r}")
    suitable = [robot.id for robot in robots if robot.suits(task)]
    if task.reqno < 1:
        yield Problem((*path, "reqno"), f"reqno must be at least 1, got {task.reqno}")
    elif task.reqno > len(suitable) and not missing:
        needs = ", ".join(sorted(task.reqcap)) or "no capabilities"
        team = f" ({', '.join(suitable)})" if suitable else ""
        yield Problem(
            (*path, "reqno"),
            f"reqno {task.reqno} exceeds the {len(suitable)} robot(s){team} that have {needs}",
        )

    listed: set[int] = set()
    for position, dep in enumerate(task.deplist):
        dep_path = (*path, "deplist", position)
        if dep.task == task.id:
            yield Problem(dep_path, f"task {task.id} depends on itself")
        elif dep.task not in known:
            yield Problem(dep_path, f"unknown task id {dep.task} (known ids: {_ids(known)})")
        if dep.task in listed:
            yield Problem(dep_path, f"task {dep.task} is listed twice in the deplist")
        listed.add(dep.task)

    relinfo_path = (*path, "relinfo")
    for name in ("location", "destination"):
        point = getattr(task.relinfo, name)
        if point is not None:
            yield from _point_problems((*relinfo_path, name), point, world)
    if task.relinfo.area:
        if len(task.relinfo.area) < 3:
            yield Problem(
                (*relinfo_path, "area"),
                f"an area needs at least 3 corners, got {len(task.relinfo.area)}",
            )
        for corner, point in enumerate(task.relinfo.area):
            yield from _point_problems((*relinfo_path, "area", corner), point, world)
    if task.relinfo.reqcs is not None and not _non_negative(task.relinfo.reqcs):
        yield Problem(
            (*relinfo_path, "reqcs"), f"must be a finite number >= 0, got {task.relinfo.reqcs!r}"
        )

    precinfo = task.precinfo
    precinfo_path = (*path, "precinfo")
    if precinfo.state not in TASK_STATES:
        yield Problem(
            (*precinfo_path, "state"),
            f"unknown task state {precinfo.state!r} (one of: {', '.join(TASK_STATES)})",
        )
    eta = precinfo.estimated_achievement_time
    if eta is not None and not _non_negative(eta):
        yield Problem(
            (*precinfo_path, "estimated_achievement_time"),
            f"must be a finite number >= 0, got {eta!r}",
        )
    cost = precinfo.execution_cost
    if cost is not None and not math.isfinite(cost):
        yield Problem((*precinfo_path, "execution_cost"), f"must be finite, got {cost!r}")


def _cycle_problems(tasks: Sequence[Task]) -> list[Problem]:
    """The first dependency cycle found by depth-first search, named task by task."""
    index: dict[int, int] = {}
    for position, task in enumerate(tasks):
        index.setdefault(task.id, position)
    finished: set[int] = set()
    for root in index:
        if root in finished:
            continue
        stack: list[tuple[int, Iterator[tuple[int, Dependency]]]] = [
            (root, enumerate(tasks[index[root]].deplist))
        ]
        on_stack = [root]
        while stack:
            task_id, deps = stack[-1]
            step = next(deps, None)
            if step is None:
                stack.pop()
                on_stack.pop()
                finished.add(task_id)
                continue
            position, dep = step
            if dep.task not in index or dep.task in finished or dep.task == task_id:
                continue
            if dep.task in on_stack:
                cycle = [*on_stack[on_stack.index(dep.task) :], dep.task]
                path = ("tasks", index[task_id], "deplist", position)
                names = " -> ".join(str(each) for each in cycle)
                return [Problem(path, f"dependency cycle {names} (each task depends on the next)")]
            stack.append((dep.task, enumerate(tasks[index[dep.task]].deplist)))
            on_stack.append(dep.task)
    return []


def _point_problems(path: FieldPath, point: Point, world: WorldBounds | None) -> Iterator[Problem]:
    """Problems of a position: it must be 2 finite numbers inside the world."""
    if len(point) != 2 or not all(math.isfinite(value) for value in point):
        yield Problem(path, f"a position is 2 finite numbers [x, y], got {list(point)}")
    elif world is not None and not world.contains(point):
        yield Problem(
            path,
            f"position {list(point)} lies outside the world [0, {world.width:g}] x "
            f"[0, {world.height:g}]",
        )


def _ids(known: Set[int], most: int = 20) -> str:
    """The known ids for a message, the first `most` of them."""
    ids = sorted(known)
    shown = ", ".join(str(each) for each in ids[:most])
    return shown + (f", ... ({len(ids)} in all)" if len(ids) > most else "")


def _non_negative(value: float) -> bool:
    return math.isfinite(value) and value >= 0


def _unknown_capability(cap: str, capabilities: Sequence[str]) -> str:
    vocabulary = ", ".join(capabilities) or "empty"
    return f"unknown capability {cap!r} (vocabulary: {vocabulary})"
