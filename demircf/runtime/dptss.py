"""Dynamic Priority-based Task Selection Scheme, DPTSS (Sariel 2007, §4.4, §7.2.1).

One DPTSS decision of one robot is a pure function of what that robot believes, given as
`Beliefs`: the mission, its belief of each task's state (the task-FSM state names of
§4.8.1), its own cost of each task, its remaining consumable capacity and its current
task. `decide` runs Algorithm 2 / Algorithm 9 and returns a `Decision`: continue the
current task, join a coalition, auction a task (or begin it directly), or stay idle.
The steps are public too: `task_sets` (the sets of §4.4 and the critical task list of
Algorithm 9) and `rough_schedule` (Algorithms 1 / 8 over the priority list of
Algorithm 7).

Readings of the thesis made here, where its text leaves the choice open:

* A task *in execution* (T_ie) is one in ``self_inexec_wait_sync``, ``self_inexec`` or
  ``others_inexec``. A task another robot holds (``others_auctioned``,
  ``others_inexec``) is not eligible: the robot bids for it or joins its coalition
  instead of announcing it again. The robot's own tasks stay eligible, so that it can
  decide to continue them.
* A hard predecessor is satisfied when achieved, a soft one as soon as it is in
  execution (soft dependencies allow parallel execution, §4.2 item 4). A task that
  hard-depends, directly or not, on an unachievable task can never start and is not
  eligible (spec `DepsBelievedAchieved`, `RobotGiveUpDependent`); a soft predecessor
  that is unachievable, can never start, or that too few robots not believed failed
  can do, orders nothing (spec `RobotSelectTask` reads the hard ones only), so that its
  successors are not left open for ever.
* The number of suitable robots counts the team members not believed failed; a task is
  executable when that number reaches its reqno.
* Algorithm 8's achievability loop believes the mission unachievable, and drops the whole
  reservation, only when a critical task the robot is indispensable for (P_ct = 1: every
  suitable robot not believed failed is needed) does not fit. A critical task that other
  robots can do too (0.5 <= P_ct < 1) and that no longer fits is left to them: it is not
  reserved, and the robot takes it on only from the capacity left (`_reserve`). Read
  literally, the loop drops the reservation for any critical task that does not fit:
  then a false belief of failure (Table 4.5 timers fire on silence under loss) that
  makes a task two robots can do critical spends a robot's capacity on it and leaves a
  task only that robot can do undone (Fig. 7.4 at loss 0.5: the gripper robot pushed the
  box it believed orphaned and had no capacity left for the DELIVER).
* Algorithm 8's capacity test (`fits`: the capacity left after the critical tasks) holds
  for a task another robot auctions as for the robot's own choice: the agent raises its
  own cost of a task that does not fit by `RESERVE_PENALTY`, which its BIDs carry
  (`demircf.runtime.selection.Reservation`). The spec leaves both choices open:
  `RobotSelectTask` picks any candidate, and `Cost` is an abstract table of distinct
  values (`CostAssumption`) whose order a trace takes line by line, so this narrowing is
  one of its behaviours.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Final

from demircf.mission.model import TASK_STATES, DepKind, Mission, Robot, Task
from demircf.runtime.priority import DEFAULT_RULE, ActivityNetwork, rule_values
from generated.task_fsm import (
    HELD_BY_OTHERS_TASK_STATES,
    IN_EXEC_TASK_STATES,
    SETTLED_TASK_STATES,
)

CRITICAL_THRESHOLD: Final = 0.5
"""A task is critical when P_ct = reqno / #suitable robots reaches this (Algorithm 9)."""

RESERVE_PENALTY: Final = 1e6
"""Added to a robot's own cost of a task that does not fit its capacity after its
critical tasks are reserved (`fits`): its bids for that task lose to those of every
robot the task fits (`demircf.runtime.selection.Reservation`)."""


class Choice(StrEnum):
    """The four decisions of DPTSS (§4.4.2, §7.2.1.1)."""

    CONTINUE = "continue"
    """Continue to execute the current task."""
    JOIN = "join"
    """Join the coalition executing a task (send JOIN_REQUEST to its leader, §4.7)."""
    AUCTION = "auction"
    """Offer an auction for a task (form a new coalition), or begin it directly."""
    IDLE = "idle"
    """Stay idle."""


@dataclass(frozen=True)
class Beliefs:
    """What robot `robot` believes when it runs DPTSS (the input of Algorithms 2 and 9).

    Attributes:
        mission: the mission as the robot knows it, online tasks included.
        robot: the id of the deciding robot, a member of the mission's team.
        states: the robot's belief of each task's state (`TASK_STATES`); a task not
            listed is in the state of its precinfo.
        costs: the robot's own cost of each task it may execute; lower is better.
            A task without a cost comes after every task with one.
        durations: estimated processing time of tasks, for the priority rules; a task
            not listed takes its cost, or 0 when it has none.
        capacity: remaining consumable capacity curcs_j, or None when not limited.
        current: the task the robot is currently auctioning or executing, if any.
        failed: robots believed failed (Table 4.5); they are not counted as suitable.
        coalitions: the maximum member cost announced by the leader of each coalition
            in execution (LEADER_INFO, §4.7).
        emergency: tasks to begin without the standard auction steps (§6.4).
    """

    mission: Mission
    robot: str
    states: Mapping[int, str] = field(default_factory=dict)
    costs: Mapping[int, float] = field(default_factory=dict)
    durations: Mapping[int, float] = field(default_factory=dict)
    capacity: float | None = None
    current: int | None = None
    failed: frozenset[str] = frozenset()
    coalitions: Mapping[int, float] = field(default_factory=dict)
    emergency: frozenset[int] = frozenset()

    def __post_init__(self) -> None:
        self.mission.robot(self.robot)
        known = {task.id for task in self.mission.tasks}
        for name, ids in (
            ("states", self.states),
            ("costs", self.costs),
            ("durations", self.durations),
            ("coalitions", self.coalitions),
            ("emergency", self.emergency),
        ):
            unknown = sorted(set(ids) - known)
            if unknown:
                raise ValueError(f"{name} names tasks not in the mission: {unknown}")
        for task_id, state in self.states.items():
            if state not in TASK_STATES:
                raise ValueError(f"task {task_id}: unknown state {state!r}")
        if self.current is not None and self.current not in known:
            raise ValueError(f"current task {self.current} is not in the mission")
        if self.capacity is not None and not (math.isfinite(self.capacity) and self.capacity >= 0):
            raise ValueError(f"capacity must be a finite number >= 0, got {self.capacity!r}")

    def state(self, task: Task) -> str:
        """The robot's belief of the state of `task`."""
        return self.states.get(task.id, task.precinfo.state)


@dataclass(frozen=True)
class TaskSets:
    """The task sets of robot r_j (§4.4 definitions, Algorithm 9).

    Attributes:
        eligible: T_Ej, suitable and executable tasks neither finished nor held by others.
        active: T_Aj ⊆ T_Ej, eligible tasks whose predecessors are satisfied.
        inactive: T_Ij = T_Ej minus T_Aj.
        critical: L_Cj, eligible tasks with P_ct >= 0.5, highest P_ct first.
        criticality: P_ct = reqno / #suitable robots of every eligible task.
        in_execution: T_ie, every task believed in execution, by any robot.
    """

    eligible: frozenset[int]
    active: frozenset[int]
    inactive: frozenset[int]
    critical: tuple[int, ...]
    criticality: Mapping[int, float]
    in_execution: frozenset[int]


@dataclass(frozen=True)
class RoughSchedule:
    """The output of GenerateRoughSchedule (Algorithms 1 and 8).

    Attributes:
        order: S_Rj, the eligible tasks as a priority list in topological order.
        selected: t_s, the most suitable active task, or None.
        achievable: whether the capacity covers every critical task the robot is
            indispensable for (P_ct = 1; `_reserve`).
        reserve: the capacity R left after reserving the critical tasks (the whole
            capacity when the mission is believed unachievable); infinite when capacity
            is not limited.
        sets: the task sets the schedule was formed from.
        reserved: the critical tasks whose capacity is set aside (all of L_C when the
            mission is believed unachievable); a critical task left out is one other
            robots can do that no longer fits.
    """

    order: tuple[int, ...]
    selected: int | None
    achievable: bool
    reserve: float
    sets: TaskSets
    reserved: frozenset[int] = frozenset()


@dataclass(frozen=True)
class Decision:
    """The action DPTSS chooses (Algorithms 2 and 9).

    Attributes:
        choice: which of the four decisions.
        task: the task to continue, join or auction; None when idle.
        direct: for AUCTION, begin execution without auction steps (emergency tasks, §6.4).
        schedule: the rough schedule the decision was taken on.
    """

    choice: Choice
    task: int | None
    direct: bool
    schedule: RoughSchedule


@dataclass(frozen=True)
class _Analysis:
    """Everything DPTSS derives from the beliefs before ordering."""

    sets: TaskSets
    network: ActivityNetwork
    level: Mapping[int, int]


def _suitable(task: Task, team: list[Robot]) -> int:
    """The number of suitable robots of `task` in `team` (reqcap ⊆ cap, §4.4)."""
    return sum(1 for robot in team if robot.suits(task))


def _criticality(task: Task, suitable: int) -> float:
    """P_ct(t) = reqno / #suitable robots (Algorithm 9), 0 when no robot suits `task`:
    the one definition behind `TaskSets.criticality` and `criticality`."""
    return task.reqno / suitable if suitable else 0.0


def _doable(task: Task, team: list[Robot], suitable: dict[frozenset[str], int]) -> bool:
    """Enough of the robots not believed failed suit `task` to execute it; `suitable`
    keeps their number by reqcap, the only part of a task it depends on."""
    if task.reqcap not in suitable:
        suitable[task.reqcap] = _suitable(task, team)
    return suitable[task.reqcap] >= task.reqno


def _team(beliefs: Beliefs) -> list[Robot]:
    """The robots not believed failed, the deciding robot always among them."""
    me = beliefs.robot
    return [
        robot
        for robot in beliefs.mission.robots
        if robot.id == me or robot.id not in beliefs.failed
    ]


def _analyse(beliefs: Beliefs) -> _Analysis:
    mission = beliefs.mission
    me = mission.robot(beliefs.robot)
    team = _team(beliefs)
    suitable: dict[frozenset[str], int] = {}
    tasks = {task.id: task for task in mission.tasks}
    state = {task_id: beliefs.state(task) for task_id, task in tasks.items()}

    blocked: set[int] = set()
    unfinished: list[int] = []
    arcs: list[tuple[int, int, DepKind]] = []
    level: dict[int, int] = {}
    for task_id in mission.topological_order():
        task = tasks[task_id]
        deplist = task.deplist
        if deplist and any(
            dep.kind is DepKind.HARD and (state[dep.task] == "unachievable" or dep.task in blocked)
            for dep in deplist
        ):
            blocked.add(task_id)
            continue
        if state[task_id] in SETTLED_TASK_STATES:
            continue
        unfinished.append(task_id)
        depth = 0
        for dep in deplist:
            before = dep.task
            if before in level and (
                dep.kind is DepKind.HARD
                or (
                    state[before] not in IN_EXEC_TASK_STATES
                    and _doable(tasks[before], team, suitable)
                )
            ):
                arcs.append((before, task_id, dep.kind))
                depth = max(depth, level[before] + 1)
        level[task_id] = depth

    eligible: list[int] = []
    criticality: dict[int, float] = {}
    for task_id in unfinished:
        task = tasks[task_id]
        if state[task_id] in HELD_BY_OTHERS_TASK_STATES or not me.suits(task):
            continue
        reqcap = task.reqcap
        if reqcap not in suitable:
            suitable[reqcap] = _suitable(task, team)
        count = suitable[reqcap]
        if task.reqno > count:
            continue
        eligible.append(task_id)
        criticality[task_id] = _criticality(task, count)
    position = {task_id: index for index, task_id in enumerate(eligible)}
    critical = sorted(
        (task_id for task_id in eligible if criticality[task_id] >= CRITICAL_THRESHOLD),
        key=lambda task_id: (-criticality[task_id], position[task_id]),
    )
    active = frozenset(task_id for task_id in eligible if level[task_id] == 0)
    sets = TaskSets(
        eligible=frozenset(eligible),
        active=active,
        inactive=frozenset(eligible) - active,
        critical=tuple(critical),
        criticality=criticality,
        in_execution=frozenset(
            task_id for task_id in tasks if state[task_id] in IN_EXEC_TASK_STATES
        ),
    )
    network = ActivityNetwork(
        order=tuple(unfinished),
        duration={task_id: _duration(beliefs, task_id) for task_id in unfinished},
        reqno={task_id: tasks[task_id].reqno for task_id in unfinished},
        arcs=tuple(arcs),
    )
    return _Analysis(sets, network, level)


def _duration(beliefs: Beliefs, task_id: int) -> float:
    if task_id in beliefs.durations:
        return beliefs.durations[task_id]
    return beliefs.costs.get(task_id, 0.0)


def _capacity(beliefs: Beliefs) -> float:
    """curcs_j, infinite when the robot's capacity is not limited."""
    return math.inf if beliefs.capacity is None else beliefs.capacity


def _reqcs(task: Task) -> float:
    """reqcs(t_i), the consumable capacity a task needs (0 when not given)."""
    return task.relinfo.reqcs or 0.0


def _reserve(
    mission: Mission,
    critical: tuple[int, ...],
    capacity: float,
    criticality: Mapping[int, float],
) -> tuple[bool, float, frozenset[int]]:
    """Algorithm 8's achievability loop: reserve the critical tasks in turn (highest P_ct
    first). A task that does not fit and that other robots can do too (P_ct < 1) is left
    to them, unreserved; when one the robot is indispensable for (P_ct = 1) does not fit,
    the mission is believed unachievable, R is the whole capacity and every critical task
    counts as reserved (the thesis's reading: the robot may take on any active task).
    Returns achievable, R and the reserved tasks."""
    reserve = capacity
    reserved: list[int] = []
    for task_id in critical:
        need = _reqcs(mission.task(task_id))
        if reserve - need >= 0:
            reserve -= need
            reserved.append(task_id)
        elif criticality[task_id] >= 1.0:
            return False, capacity, frozenset(critical)
    return True, reserve, frozenset(reserved)


def task_sets(beliefs: Beliefs) -> TaskSets:
    """Determine T_Ej, T_Aj ⊆ T_Ej and L_Cj (first steps of Algorithms 2 and 9)."""
    return _analyse(beliefs).sets


def rough_schedule(beliefs: Beliefs, rule: str = DEFAULT_RULE) -> RoughSchedule:
    """GenerateRoughSchedule (Algorithms 1 and 8) over GeneratePriorityList (Algorithm 7).

    The priority list holds the eligible tasks sorted by precedence level (0 for active
    tasks, otherwise one more than the deepest unsatisfied predecessor), then by the
    priority `rule` (§4.5.1.2; ECT by default, as in Algorithm 7), then by cost and id.
    Every unsatisfied predecessor sits on a lower level, so the list is a topological
    order, and the active tasks come first.

    The capacity check follows Algorithm 1: the critical tasks are reserved in turn;
    when one the robot is indispensable for does not fit, the mission is believed
    unachievable and the reservation is dropped (`_reserve`). The top of the list is
    selected when it is active and either a reserved critical task or coverable by the
    capacity left. Two guards are added: a task needing more than the
    whole remaining capacity is never selected, and the current task is exempt from the
    check (its requirement was checked when it was selected).
    """
    analysis = _analyse(beliefs)
    sets = analysis.sets
    values = rule_values(analysis.network, rule)
    costs = beliefs.costs
    order = tuple(
        sorted(
            sets.eligible,
            key=lambda task_id: (
                analysis.level[task_id],
                values[task_id],
                costs.get(task_id, math.inf),
                task_id,
            ),
        )
    )

    mission = beliefs.mission
    capacity = _capacity(beliefs)
    achievable, reserve, reserved = _reserve(mission, sets.critical, capacity, sets.criticality)

    selected: int | None = None
    if order and order[0] in sets.active:
        top = order[0]
        need = _reqcs(mission.task(top))
        if top == beliefs.current or (
            need <= capacity and (top in reserved or reserve - need >= 0)
        ):
            selected = top
    return RoughSchedule(order, selected, achievable, reserve, sets, reserved)


def criticality(beliefs: Beliefs, task_id: int) -> float:
    """P_ct(t) = reqno / #suitable robots not believed failed (Algorithm 9), for any task
    of the mission, also one held by others (0 when no robot suits it)."""
    task = beliefs.mission.task(task_id)
    return _criticality(task, _suitable(task, _team(beliefs)))


def fits(beliefs: Beliefs, task_id: int) -> bool:
    """Whether the robot may take on `task_id` within its capacity (Algorithm 8's test):
    it is the current task, or it needs no more than the remaining capacity curcs_j and
    is a critical task (P_ct >= 0.5) that `_reserve` reserves, with the task in its place
    in L_C, or fits in R, the capacity left after the robot's other critical tasks are
    reserved (the whole capacity when the mission is believed unachievable, that is,
    when a task the robot is indispensable for does not fit).

    Selection applies this test to the top of the rough schedule (`rough_schedule`);
    the agent applies it to a task another robot auctions too, whose bid it makes, so
    that a robot keeps its capacity for its critical tasks against others' auctions as
    against its own choice (§7.2.1: the allocation follows the costs and the critical
    task list). Always true when capacity is not limited.
    """
    if beliefs.capacity is None or task_id == beliefs.current:
        return True
    mission = beliefs.mission
    need = _reqcs(mission.task(task_id))
    capacity = _capacity(beliefs)
    if need > capacity:
        return False
    sets = task_sets(beliefs)
    others = [t for t in sets.critical if t != task_id]
    own = criticality(beliefs, task_id)
    if own >= CRITICAL_THRESHOLD:
        # A task others hold is in no eligible set: place it in L_C as `_analyse` would.
        rank = {t: i for i, t in enumerate(mission.topological_order())}
        values = {**sets.criticality, task_id: own}
        listed = tuple(sorted([*others, task_id], key=lambda t: (-values[t], rank[t])))
        return task_id in _reserve(mission, listed, capacity, values)[2]
    _, reserve, _ = _reserve(mission, tuple(others), capacity, sets.criticality)
    return reserve - need >= 0


def decide(beliefs: Beliefs, rule: str = DEFAULT_RULE) -> Decision:
    """One DPTSS decision of the robot (Algorithms 2 and 9).

    With a selected task t_s: continue it when it is the current task, else auction it
    (``direct`` for an emergency task with reqno 1, §6.4). Without one, a robot free of
    any task joins the coalition in execution whose leader announced the largest
    maximum member cost above the robot's own cost (§4.7), when the capacity left after
    the critical tasks covers it (Algorithm 2's capacity test, read as
    R - reqcs(t_iek) >= 0); otherwise it stays idle.
    """
    schedule = rough_schedule(beliefs, rule)
    selected = schedule.selected
    if selected is not None:
        if selected == beliefs.current:
            return Decision(Choice.CONTINUE, selected, False, schedule)
        task = beliefs.mission.task(selected)
        direct = selected in beliefs.emergency and task.reqno == 1
        return Decision(Choice.AUCTION, selected, direct, schedule)
    joined = _coalition_to_join(beliefs, schedule) if beliefs.current is None else None
    if joined is not None:
        return Decision(Choice.JOIN, joined, False, schedule)
    return Decision(Choice.IDLE, None, False, schedule)


def _coalition_to_join(beliefs: Beliefs, schedule: RoughSchedule) -> int | None:
    """The coalition in execution most profitable to join, or None (§4.7)."""
    mission = beliefs.mission
    me = mission.robot(beliefs.robot)
    best: tuple[float, int] | None = None
    for task_id, max_cost in beliefs.coalitions.items():
        task = mission.task(task_id)
        own = beliefs.costs.get(task_id)
        if beliefs.state(task) != "others_inexec" or not me.suits(task) or own is None:
            continue
        if own >= max_cost:
            continue
        need = _reqcs(task)
        if need > _capacity(beliefs) or schedule.reserve - need < 0:
            continue
        candidate = (own - max_cost, task_id)
        if best is None or candidate < best:
            best = candidate
    return None if best is None else best[1]
