"""The robot brain of DEMiR-CF: one robot's beliefs, stepped only by the generated FSMs.

`RobotAgent` holds what one robot believes (a task model per task, a robot model per
other robot; thesis §4.8.1) and its own auction and coalition bookkeeping (§4.6, §4.7).
It advances only on `tick(now, perception)` and `receive(now, msg)`, each returning the
copies to send, so a run is a pure function of the mission, the seed and the schedule.

Every belief change is one `generated.task_fsm.step()` or `generated.robot_fsm.step()`.
The runtime implements what the spec leaves to it, exactly as `spec/Demircf.tla`
defines it: the guards (`demircf.runtime.guards`), the recipients (`RecipientsOf`), the
args (`ArgOf`), the owner updates (`NewOwner`) and the auction outcome (`AuctionOutcome`)
(`demircf.runtime.operators`), the bookkeeping (`NewBids`, `NewCoal`, `NewSynced`;
`demircf.runtime.coalition`), direct execution (`SoleCandidate`),
the timers of Table 4.5 and the periodic messages of §4.8.2 and §4.7
(`RobotBroadcastExecuting`, `RobotRebroadcastAchieved`, `RobotQueryLeader`,
`RobotBroadcastLeaderInfo`). Emitted copies are computed from the beliefs before the
step, as the spec's `Emitted` reads unprimed variables, but for the holder an EXECUTING
names: the one the step leaves (`ArgOf`).
"""

from __future__ import annotations

import contextlib
import math
import random
from collections.abc import Callable, Iterable, Sequence, Set
from dataclasses import dataclass, field

from demircf.mission.model import (
    DepKind,
    Mission,
    MissionError,
    PrecInfo,
    Problem,
    RelInfo,
    Robot,
    Task,
)
from demircf.runtime import operators
from demircf.runtime.coalition import Bookkeeping, costliest
from demircf.runtime.guards import Guards
from demircf.runtime.hooks import (
    ActionBegun,
    ActionEnded,
    CopySent,
    CostsRead,
    Hook,
    RobotStepped,
    TaskStepped,
    TimerFired,
    Transition,
)
from demircf.runtime.messages import Message, is_geometry, problem
from demircf.runtime.selection import DptssSelector, Reservation, Selector
from generated import robot_fsm
from generated.message_types import MsgType
from generated.robot_fsm import MSG_ROBOT_EVENT, RobotEvent, RobotState
from generated.task_fsm import (
    EXCLUSIVE_TASK_STATES,
    EXECUTION_TASK_STATES,
    INITIAL_TASK_STATE,
    OPEN_TASK_STATES,
    SELF_INEXEC_TASK_STATES,
    LocalTaskEvent,
    TaskEffect,
    TaskEvent,
    TaskState,
    TaskStep,
    TaskTimer,
    step,
)

CostModel = Callable[[Task], float]
"""A robot's own cost for a task, e.g. from `demircf.planning.costs`; lower is better."""

Responder = Callable[[Message, int], bool]
"""Algorithm 5/6 (§5.2.1.3): whether an AUCTION of another single-robot task makes the
robot cancel its own auction or execution of its task, e.g.
`demircf.runtime.rough.RoughPlanner.cancels`."""

ABANDON_PENALTY = 1e6
"""Added to the robot's own cost of a task it abandoned, during the back-off: its bids
lose to any other robot's, so that another takes the task over (`abandon_task`)."""


class _Bracket:
    """The end of one spec action for the hooks (`RobotAgent._action`): `ActionEnded`
    with the robot's sets as the action leaves them; none when the action raised, as
    the generator it replaces did not."""

    __slots__ = ("_agent", "_name")

    def __init__(self, agent: RobotAgent, name: str) -> None:
        self._agent, self._name = agent, name

    def __enter__(self) -> None:
        return None

    def __exit__(self, kind: object, error: object, traceback: object) -> None:
        if kind is None:
            book = self._agent.book
            self._agent._notify(ActionEnded(self._name, book.bids, book.coal, book.synced))


_UNWATCHED = contextlib.nullcontext()
"""The bracket of an action when no hook listens."""


@dataclass(frozen=True)
class Timing:
    """Timer lengths and periods, in the units of `now` (Table 4.5, §4.6.1, §4.8.2).

    Attributes:
        auction_deadline: how long an auction stays open for bids (CNP deadline).
        holder_timeout: silence about a task held by another robot (others_auctioned,
            others_inexec) after which it becomes uncertain (Table 4.5 rows 2-3).
        sync_timeout: how long a coalition robot waits for synchronization before it
            gives the coalition up (§4.7; spec `SyncTimeout`).
        coalition_timeout: silence of a coalition partner about the task (the leader,
            for a member) after which a robot executing it gives it up (§4.7; spec
            `CoalitionTimeout`).
        silence: silence of a robot after which it is believed failed (Table 4.5 row 1).
        heartbeat: period of EXECUTING messages for the tasks the robot executes.
        rebroadcast: period of ACHIEVED re-broadcasts of known-achieved tasks.
        query: period of QUERY_LEADER while a coalition member waits for synchronization.
        beacon: period of MY_LOCATION beacons, None for none (any message is a sign of
            life). On by default, a third of `silence`, so that idle robots are not
            believed failed (spec/README.md, "Defaults that complete").
        retry: a failed auction pauses selection for a time drawn uniformly from
            [0, retry), so that robots whose auctions keep colliding drift apart.
        max_age: copies older than this are stale and ignored.
    """

    auction_deadline: float = 3.0
    holder_timeout: float = 20.0
    sync_timeout: float = 20.0
    coalition_timeout: float = 20.0
    silence: float = 30.0
    heartbeat: float = 2.0
    rebroadcast: float = 5.0
    query: float = 2.0
    beacon: float | None = 10.0
    retry: float = 8.0
    max_age: float = math.inf


@dataclass(frozen=True)
class Perception:
    """What the robot senses at a tick (the simulator or a stand-in fills it in).

    Attributes:
        achieved: tasks it sees achieved by the work it does (spec `RobotAchieveTask`).
        unachievable: tasks it finds untraversable while executing them (§5.5.3).
        new_tasks: online tasks it discovers (§4.2).
    """

    achieved: frozenset[int] = frozenset()
    unachievable: frozenset[int] = frozenset()
    new_tasks: tuple[Task, ...] = ()


class TaskIndex:
    """The tasks of one agent by task-model state and by armed timer, kept as the
    beliefs change, so that a tick reads the few tasks a rule can apply to instead of
    scanning every task (bench/system_speed.py: with 250 targets the scans of every
    task at every tick were a third of an agent's time). Read in the order the agent
    learnt the tasks, the order of `RobotAgent.tasks`, so that the rules step tasks in
    the order a scan would."""

    def __init__(self) -> None:
        self.by_state: dict[TaskState, set[int]] = {state: set() for state in TaskState}
        self.timed: set[int] = set()
        self.rank: dict[int, int] = {}

    def add(self, task: int, belief: TaskBelief) -> None:
        """Index `belief`, the model of `task`, from now on."""
        self.rank.setdefault(task, len(self.rank))
        belief._index, belief._task = self, task
        self.by_state[belief.state].add(task)
        if belief.timer is not None:
            self.timed.add(task)

    def ordered(self, tasks: Set[int]) -> list[int]:
        """`tasks` in the order the agent learnt them."""
        if len(tasks) < 2:
            return list(tasks)
        return sorted(tasks, key=self.rank.__getitem__)

    def where(self, states: Set[TaskState]) -> list[int]:
        """The tasks in any of `states`, in the order the agent learnt them."""
        found: set[int] = set()
        for state in states:
            found |= self.by_state[state]
        return self.ordered(found)

    def any_in(self, states: Set[TaskState]) -> bool:
        """Whether some task is in one of `states`."""
        by_state = self.by_state
        return any(by_state[state] for state in states)


class TaskBelief:
    """The robot's task model of one task: FSM state, believed holder, armed timer.

    Setting `state` or `timer` keeps the agent's `TaskIndex` up to date."""

    __slots__ = ("_index", "_state", "_task", "_timer", "agreed", "expires", "owner")

    def __init__(
        self,
        state: TaskState = INITIAL_TASK_STATE,
        owner: str | None = None,
        timer: TaskTimer | None = None,
        expires: float = math.inf,
        agreed: frozenset[str] = frozenset(),
    ) -> None:
        self._index: TaskIndex | None = None
        self._task = -1
        self._state = state
        self.owner = owner
        self._timer = timer
        self.expires = expires
        self.agreed = agreed
        """Robots known to believe the task achieved, itself included (DemircfBrigade)."""

    @property
    def state(self) -> TaskState:
        """The task-model state (spec `tstate[r][t]`)."""
        return self._state

    @state.setter
    def state(self, value: TaskState) -> None:
        index = self._index
        if index is not None and value is not self._state:
            index.by_state[self._state].discard(self._task)
            index.by_state[value].add(self._task)
        self._state = value

    @property
    def timer(self) -> TaskTimer | None:
        """The armed timer, None for none (spec `TaskTimers`)."""
        return self._timer

    @timer.setter
    def timer(self, value: TaskTimer | None) -> None:
        index = self._index
        if index is not None:
            if value is None:
                index.timed.discard(self._task)
            else:
                index.timed.add(self._task)
        self._timer = value

    def _fields(self) -> tuple[object, ...]:
        return (self._state, self.owner, self._timer, self.expires, self.agreed)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, TaskBelief):
            return NotImplemented
        return self._fields() == other._fields()

    __hash__ = None  # type: ignore[assignment]  # mutable, as the dataclass it was

    def __repr__(self) -> str:
        return (
            f"TaskBelief(state={self._state!r}, owner={self.owner!r}, timer={self._timer!r}, "
            f"expires={self.expires!r}, agreed={self.agreed!r})"
        )


@dataclass
class RobotBelief:
    """The robot's model of another robot: FSM state, capabilities, last time heard."""

    state: RobotState = robot_fsm.INITIAL_ROBOT_STATE
    caps: frozenset[str] = frozenset()
    heard: float = 0.0


@dataclass
class _Periodic:
    """When each periodic message is next due."""

    heartbeat: float = 0.0
    rebroadcast: float = 0.0
    query: float = 0.0
    beacon: float = 0.0


@dataclass
class Counters:
    """What the agent did, for summaries and tests."""

    sent: int = 0
    received: int = 0
    rejected: list[str] = field(default_factory=list)


class RobotAgent:
    """One robot of the team (§4.3), driven by the generated task and robot FSMs.

    Args:
        robot: the robot itself (id and capabilities).
        mission: the mission as the robot first knows it; the agent keeps its own copy
            of the tasks and learns online tasks later.
        cost: the robot's cost for a task (lower is better), e.g. from `demircf.planning.costs`.
        timing: timer lengths and periods.
        selector: the task selection rule; DPTSS with the ECT rule by default.
        seed: seeds the jitter of auction retries.
        responder: the Algorithm 5/6 response to an AUCTION while the robot auctions or
            executes a single-robot task; none by default (only §7.2.3's yield).
    """

    def __init__(
        self,
        robot: Robot,
        mission: Mission,
        cost: CostModel,
        timing: Timing | None = None,
        selector: Selector | None = None,
        seed: int = 0,
        responder: Responder | None = None,
    ) -> None:
        self.robot = robot
        self.responder = responder
        self.timing = timing or Timing()
        self.selector: Selector = selector or DptssSelector()
        self._own_cost = cost
        self._reservation = Reservation()
        self._rng = random.Random(f"{seed}:{robot.id}")
        self.mission = Mission(
            mission.tasks, mission.robots, mission.capabilities, **mission.options()
        )
        self.specs: dict[int, Task] = {}
        self.revisions: dict[int, int] = {}
        self.tasks: dict[int, TaskBelief] = {}
        self.index = TaskIndex()
        self._hard: dict[int, Set[int]] = {}
        self._failed: frozenset[str] | None = None
        self._hard_dependents: list[int] = []
        """The tasks with a hard predecessor, by id (`_give_up_dependents`)."""
        for task_id in mission.topological_order():
            self._learn(mission.task(task_id))
        self.robots: dict[str, RobotBelief] = {
            other.id: RobotBelief(caps=other.capabilities)
            for other in mission.robots
            if other.id != robot.id
        }
        self.book = Bookkeeping()
        self.known_costs: dict[int, dict[str, float]] = {}
        """Per task, the cost last heard of each other robot (spec `Cost`, as known)."""
        self._unheard: dict[str, float] = {}
        self._robot_order: list[str] = []
        """The robots known, by id (`_check_silence`)."""
        """Every robot known, at an infinite cost, in `robots` order (`_costs`)."""
        self.leader_costs: dict[int, float] = {}
        self.consumed = 0.0
        self.heard_about: dict[tuple[str, int], float] = {}
        self.now = 0.0
        self.quiet_until = -math.inf
        self.shunned: dict[int, float] = {}
        self._taken_over: set[int] = set()
        self._due = _Periodic()
        self.counters = Counters()
        self._out: list[Message] = []
        self._last_sent: dict[str, float] = {}
        self._hooks: list[Hook] = []
        self._auction_opened: dict[int, float] = {}
        self.announced: dict[int, float] = {}
        """The cost the robot announced its latest auction of a task with (its AUCTION)."""
        self.meeting: int | None = None
        """The multi-robot task whose location the robot goes to, to meet partners out of
        its radio's range (spec `near`, `NearAfter`)."""

    # ---- the views of demircf.runtime.guards, .operators, .selection and .rough ----

    @property
    def me(self) -> str:
        """The robot's id."""
        return self.robot.id

    @property
    def coal(self) -> frozenset[str]:
        """Spec `coal[r]`."""
        return self.book.coal

    @property
    def bids(self) -> frozenset[str]:
        """Spec `bids[r]`."""
        return self.book.bids

    def others(self) -> Set[str]:
        """Spec `Others(r)`: the other robots this robot knows."""
        return self.robots.keys()

    def partners(self) -> frozenset[str]:
        """Spec `Partners(r)`."""
        return self.book.partners(self.me)

    def capable(self, task: int) -> bool:
        """Spec `Capable(r, t)`."""
        return self.specs[task].reqcap <= self.robot.capabilities

    def free(self) -> bool:
        """Spec `Free(r)`: no task in an exclusive state."""
        return not self.index.any_in(EXCLUSIVE_TASK_STATES)

    def reqno(self, task: int) -> int:
        """The task's reqno."""
        return self.specs[task].reqno

    def owner(self, task: int) -> str | None:
        """Spec `owner[r][t]`."""
        return self.tasks[task].owner

    def state(self, task: int) -> TaskState:
        """Spec `tstate[r][t]`."""
        return self.tasks[task].state

    def agreed(self, task: int) -> frozenset[str]:
        """DemircfBrigade `agreed[r][t]`."""
        return self.tasks[task].agreed

    def cost(self, robot: str, task: int) -> float:
        """Spec `Cost[robot][t]` as this robot knows it: its own, or the last one heard.
        Its own is raised while it shuns the task (`abandon_task`) and while the task does
        not fit its capacity after its critical tasks (`Reservation`, Algorithm 8)."""
        if robot == self.me:
            penalty = ABANDON_PENALTY if self.shunned.get(task, -math.inf) > self.now else 0.0
            if self.robot.capacity is not None:
                penalty += self._reservation.penalty(self, task)
            return self._own_cost(self.specs[task]) + penalty
        heard = self.known_costs.get(task)
        return math.inf if heard is None else heard.get(robot, math.inf)

    def costliest(self, robots: Set[str], task: int) -> str:
        """Spec `Costliest(S, t)`."""
        return costliest(robots, lambda robot: self.cost(robot, task))

    def deps_believed_achieved(self, task: int) -> bool:
        """Spec `DepsBelievedAchieved(r, t)`."""
        hard = self._hard.get(task)
        if hard is None:  # the deplist of a task never changes (`_revise`, `update_task`)
            hard = self._hard[task] = self.specs[task].predecessors(DepKind.HARD)
        tasks = self.tasks
        return all(tasks[h].state is TaskState.ACHIEVED for h in hard)

    def sole_candidate(self, task: int) -> bool:
        """Spec `SoleCandidate(r, t)`: every other capable robot is believed failed (§6.4)."""
        reqcap = self.specs[task].reqcap
        return all(
            belief.state is RobotState.FAILED
            for belief in self.robots.values()
            if reqcap <= belief.caps
        )

    def candidates(self) -> Sequence[int]:
        """Tasks this free robot may announce now (spec `RobotSelectTask`).

        A robot waiting for the outcome of an auction it may have bid in (a task it is
        capable of in others_auctioned) announces nothing, so that an award does not
        find it busy with an auction of its own; nor does it during the pause after a
        failed auction of its own, or after one preempted by an auction of a task with a
        greater reqno (§7.2.3), which lasts at least until that auction closes. A task
        it abandoned is no candidate until its back-off has passed (`abandon_task`).
        """
        if not self.free() or self.now < self.quiet_until:
            return ()
        if any(self.capable(t) for t in self.index.by_state[TaskState.OTHERS_AUCTIONED]):
            return ()
        return [
            task
            for task in self.index.where(OPEN_TASK_STATES)
            if self.capable(task)
            and self.deps_believed_achieved(task)
            and self.shunned.get(task, -math.inf) <= self.now
        ]

    def peers(self) -> dict[str, frozenset[str]]:
        """The other robots this robot knows, with their capabilities (Table 4.4 row 1)."""
        return {other: belief.caps for other, belief in self.robots.items()}

    def failed(self) -> frozenset[str]:
        """Robots believed failed (robot-model state `failed`, Table 4.5 row 1); kept
        until a robot model steps to another state (`_robot_step`) or a robot is met."""
        failed = self._failed
        if failed is None:
            failed = self._failed = frozenset(
                r for r, b in self.robots.items() if b.state is RobotState.FAILED
            )
        return failed

    def current(self) -> int | None:
        """The task in an exclusive state (at most one, spec `OneExclusiveRole`), if any."""
        return next(iter(self.index.where(EXCLUSIVE_TASK_STATES)), None)

    def capacity_left(self) -> float | None:
        """curcs_j of Algorithm 1: the robot's capacity less the reqcs of the tasks it
        executed to achievement; None when its capacity is not limited."""
        if self.robot.capacity is None:
            return None
        return max(0.0, self.robot.capacity - self.consumed)

    # ---- inputs ----

    def add_task(self, task: Task) -> bool:
        """Add an online task (§4.2); False when its hard or soft predecessors are unknown."""
        if task.id in self.specs:
            return False
        if any(dep.task not in self.specs for dep in task.deplist):
            return False
        with contextlib.suppress(KeyError, MissionError):
            self.mission.add_task(task)  # else learnt all the same, checked less on update
        self._learn(task)
        return True

    def update_task(
        self,
        now: float,
        task_id: int,
        *,
        reqno: int | None = None,
        relinfo: RelInfo | None = None,
        precinfo: PrecInfo | None = None,
    ) -> list[Message]:
        """An operator's run-time change of a task's reqno, relinfo or precinfo (§4.2).

        The agent adopts it as the next revision of the task and returns a MY_LOCATION
        copy to every robot it knows carrying the new description: a geometry type, so
        it raises no task event (spec `GeometryMsgTypes`). From then on every copy it
        sends about the task carries the new description, and each robot that adopts it
        relays it once the same way.

        Raises:
            KeyError: the task is unknown.
            MissionError: the new values make the mission invalid (e.g. reqno beyond
                the robots with the capability); nothing changes then.
        """
        self.now = max(self.now, now)
        old = self.specs[task_id]
        new = Task(
            old.id,
            old.type,
            old.reqcap,
            old.deplist,
            old.reqno if reqno is None else reqno,
            old.relinfo if relinfo is None else relinfo,
            old.precinfo if precinfo is None else precinfo,
        )
        self._adopt(new, self.revisions.get(task_id, 0) + 1)
        self._broadcast(MsgType.MY_LOCATION, task_id)
        return self._flush()

    def receive(self, now: float, msg: object) -> list[Message]:
        """Handle one copy (Tables 4.4, 4.6) and return the copies to send."""
        self.now = max(self.now, now)
        why = problem(msg, self.now, self.timing.max_age)
        if why is None and isinstance(msg, Message) and msg.dst != self.me:
            why = f"addressed to {msg.dst}"
        if why is None and isinstance(msg, Message) and self._stale_bid(msg):
            why = f"a BID from {msg.src} of an earlier auction of task {msg.task}"
        if why is not None or not isinstance(msg, Message):
            self.counters.rejected.append(why or "not a message")
            return []
        self.counters.received += 1
        with self._action("RobotReceive", msg.task, msg=msg):
            self._handle(msg)
        self._answer_achieved(msg)
        return self._flush()

    def _stale_bid(self, msg: Message) -> bool:
        """A BID sent before the robot opened its current auction of the task answers an
        earlier one (late, or duplicated): the spec closes an auction only once no BID to
        it is in flight (`AuctionDeadlinePassed`), so such a BID is lost, never counted
        in a later auction (found by trace validation of fuzz schedules)."""
        opened = self._auction_opened.get(msg.task)
        return msg.type is MsgType.BID and opened is not None and msg.sent_at < opened

    def _handle(self, msg: Message) -> None:
        self._hear(msg)
        if msg.info is not None and msg.task in self.specs:
            self._revise(msg, msg.info)
        event = msg.event()
        if event is None or is_geometry(msg):
            return
        if msg.task not in self.specs:
            if msg.info is None or not self.add_task(msg.info):
                self.counters.rejected.append(f"unknown task {msg.task}")
                return
            self.revisions[msg.task] = msg.revision
        if msg.type is MsgType.AUCTION:
            self._yield_auction(msg)
        self._step(msg.task, event, msg.src, msg)
        belief = self.tasks[msg.task]
        if belief.state is TaskState.ACHIEVED:
            belief.agreed |= operators.told(msg) | {self.me}
        if (
            msg.type is MsgType.EXECUTING
            and belief.state is TaskState.OTHERS_INEXEC
            and msg.src == belief.owner
        ):
            # §4.8.2: the holder's EXECUTING heartbeats show the task is still in execution.
            belief.expires = self.now + self.timing.holder_timeout

    def tick(self, now: float, perception: Perception | None = None) -> list[Message]:
        """Advance to `now`: perception, timers, decisions, periodic messages."""
        self.now = max(self.now, now)
        seen = perception or Perception()
        for task in seen.new_tasks:
            self.add_task(task)
        self._perceive(seen)
        self._check_silence()
        self._fire_timers()
        self._advance_tasks()
        self._give_up_dependents()
        self._select()
        self._take_over()
        self._periodic()
        return self._flush()

    def abandon_task(self, now: float, task: int, back_off: float | None = None) -> list[Message]:
        """Spec `RobotAbandonTask(r, t)`: give up `task`, which the robot works on
        (awarded, self_inexec_wait_sync or self_inexec), when it cannot go on with it (a
        stalled motion, a trap, an object another robot carried away; §5.5.3 and Table
        4.4's "a robot cannot complete its task").

        The `Abandon` rows make the task available with no owner, send CANCEL_EXEC to
        all and TERMINATE_COAL to the members and clear the coalition, so that another
        robot can take the task over. For `back_off` seconds (default:
        `timing.holder_timeout`) the robot does not select the task again and bids for it
        at its cost plus `ABANDON_PENALTY`, so that it wins the task back only if no other
        robot bids. Returns the copies to send; none, and no action taken, when the
        robot does not work on the task (the spec's guard: `tstate` in
        ExecutionTaskStates), as when a partner's TERMINATE_COAL heard in the same tick
        already ended it.
        """
        self.now = max(self.now, now)
        if task not in self.tasks or self.state(task) not in EXECUTION_TASK_STATES:
            return []
        self._abandon(task, self.timing.holder_timeout if back_off is None else back_off)
        return self._flush()

    def _abandon(self, task: int, back_off: float) -> None:
        """Spec `RobotAbandonTask(r, t)`, shunning the task for `back_off` if given up."""
        with self._action("RobotAbandonTask", task):
            given_up = not self._local(task, LocalTaskEvent.ABANDON).ignored
        if given_up:
            self.shunned[task] = self.now + back_off

    # ---- run-time task changes (§4.2) ----

    def _revise(self, msg: Message, info: Task) -> None:
        """Adopt the description `msg` carries when it is newer than the agent's own;
        tell a sender with an older one the agent's (MY_LOCATION, no task event).

        Revisions order the descriptions; two different descriptions of one revision
        (operator updates given to two robots at once) are ordered by their text, so
        that every robot ends up with the same one. A description that changes more
        than reqno, relinfo and precinfo, or makes the mission invalid, is ignored.
        """
        task = msg.task
        mine, known = self.specs[task], self.revisions.get(task, 0)
        if info == mine:
            if msg.revision > known:
                self.revisions[task] = msg.revision
            elif msg.revision < known:
                self._emit(self._copy(MsgType.MY_LOCATION, msg.src, task))
            return
        if msg.revision < known or (msg.revision == known and repr(info) > repr(mine)):
            self._emit(self._copy(MsgType.MY_LOCATION, msg.src, task))
            return
        if (info.type, info.reqcap, info.deplist) != (mine.type, mine.reqcap, mine.deplist):
            self.counters.rejected.append(f"task {task}: only reqno, relinfo, precinfo change")
            return
        try:
            self._adopt(info, msg.revision)
        except (MissionError, TypeError, ValueError, AttributeError) as error:
            self.counters.rejected.append(f"task {task}: {error}")  # malformed: as if lost
            return
        self._send_each(MsgType.MY_LOCATION, sorted(set(self.robots) - {msg.src}), task)

    def _adopt(self, task: Task, revision: int) -> None:
        """Make `task` the agent's description of its id, checked on its mission copy."""
        try:
            self.mission.task(task.id)
        except KeyError:
            if isinstance(task.reqno, bool) or not isinstance(task.reqno, int) or task.reqno < 1:
                raise MissionError([Problem(("reqno",), "must be an int >= 1")]) from None
        else:
            self.mission.update_task(
                task.id, reqno=task.reqno, relinfo=task.relinfo, precinfo=task.precinfo
            )
        self.specs[task.id] = task
        self.revisions[task.id] = revision

    # ---- local events ----

    def _perceive(self, seen: Perception) -> None:
        for task, event in [
            *((t, LocalTaskEvent.ACHIEVE) for t in sorted(seen.achieved)),
            *((t, LocalTaskEvent.FIND_UNACHIEVABLE) for t in sorted(seen.unachievable)),
        ]:
            belief = self.tasks.get(task)
            if belief is None or belief.state is not TaskState.SELF_INEXEC:
                continue
            if self.reqno(task) == 1 or belief.owner == self.me:
                name = (
                    "RobotAchieveTask"
                    if event is LocalTaskEvent.ACHIEVE
                    else "RobotFindUnachievable"
                )
                with self._action(name, task):
                    self._local(task, event)

    def _check_silence(self) -> None:
        """Table 4.5 row 1 (spec `RobotSuspectRobot`, `FailureEvent`): a robot silent
        past the threshold is believed failed.  A partner that is alive but no longer
        works on the coalition's task is §4.7's business, the CoalitionTimeout's; so is a
        silent partner until that timer's length has passed too: the failure belief does
        not cut a joint execution shorter than the coalition's own lost-partner timer
        (under a loss of 0.5 a 10 s silence of a partner heard every 2 s came in most
        long pushes of Fig. 7.3's scenario 2 and broke the coalition; spec
        `RobotSuspectRobot` may fire at any time, so a later one is a behaviour too)."""
        robots = self.robots
        if len(self._robot_order) != len(robots):  # robots are only ever added
            self._robot_order = sorted(robots)
        partners = self.partners()
        silence = self.timing.silence
        for other in self._robot_order:
            belief = robots[other]
            if belief.state is RobotState.FAILED:
                continue
            limit = silence
            if other in partners:
                limit = max(limit, self.timing.coalition_timeout)
            if self.now - belief.heard > limit:
                self.suspect(other)

    def suspect(self, other: str) -> None:
        """Believe `other` failed now; the tasks it held become uncertain. A robot
        already believed failed is not suspected again (spec `RobotSuspectRobot` needs
        rstate # "failed"; found by trace validation of fuzz schedules)."""
        if self.robots[other].state is RobotState.FAILED:
            return
        with self._action("RobotSuspectRobot", other=other):
            events = {task: operators.failure_event(self, other, task) for task in self.tasks}
            for task, event in events.items():
                if event is not None:
                    self._step(task, event, other, None)
            self._robot_step(other, RobotEvent.SILENCE)

    def _fire_timers(self) -> None:
        for task in self.index.ordered(self.index.timed):
            belief = self.tasks[task]
            if belief.timer is None or self.now < self._timer_due(task, belief):
                continue
            self.fire_timer(task)

    def fire_timer(self, task: int) -> None:
        """The armed timer of `task` expires now, whatever its deadline (Table 4.5)."""
        belief = self.tasks[task]
        if belief.timer is TaskTimer.AUCTION_DEADLINE:
            with self._action("RobotCloseAuction", task):
                self._notify(TimerFired(task, belief.timer))
                event = operators.auction_outcome(self, task)
                self._local(task, event)
            if event is LocalTaskEvent.AUCTION_FAILED:
                self.quiet_until = self._back_off(self.now)
        elif belief.timer is not None:
            with self._action("RobotTimeoutTask", task):
                self._notify(TimerFired(task, belief.timer))
                self._local(task, LocalTaskEvent.TIMEOUT)

    def _yield_auction(self, msg: Message) -> None:
        """Spec `RobotYieldAuction` (§7.2.3, GRR for conflicting auctions of different
        tasks): an auctioneer that receives an AUCTION for another task it is capable of,
        with a greater reqno than its own task's, withdraws its own auction first.

        The `Preempted` row sends CANCEL_AUCTION to all and closes the auction (spec
        `CloseAuction`: its bids are cleared); the task is available again. The AUCTION is
        then handled as the spec's `RobotReceive` of the copy still in flight: the robot is
        free, so `CanBid` holds and it bids. Its selection pauses as after a failed
        auction, from the end of the other auction on, so that it does not announce the
        preempted task again while that auction is open.

        Between single-robot tasks, the `responder` (Algorithm 5/6) may cancel the
        robot's own auction (`RobotYieldAuction`) or execution (`RobotAbandonTask`, no
        back-off: the task is not out of reach) of its task, so that it bids; while it
        bids, it announces nothing (`candidates`).
        """
        other = msg.task
        if not self.capable(other):
            return
        for task in self.index.where(EXCLUSIVE_TASK_STATES):
            belief = self.tasks[task]
            if task == other:
                continue
            single = self.reqno(other) == 1 and self.reqno(task) == 1
            if belief.state is TaskState.SELF_AUCTIONED and self.reqno(other) > self.reqno(task):
                with self._action("RobotYieldAuction", task, msg=msg):
                    self._local(task, LocalTaskEvent.PREEMPTED)
                until = self._back_off(max(self.now, msg.sent_at + self.timing.auction_deadline))
                self.quiet_until = max(self.quiet_until, until)
            elif (
                single
                and belief.state in EXCLUSIVE_TASK_STATES
                and self.responder is not None
                and self.responder(msg, task)
            ):
                if belief.state is TaskState.SELF_AUCTIONED:
                    with self._action("RobotYieldAuction", task, msg=msg):
                        self._local(task, LocalTaskEvent.PREEMPTED)
                else:
                    self._abandon(task, 0.0)

    def _back_off(self, start: float) -> float:
        """The end of a selection pause from `start`: a jitter drawn from [0, retry), so
        that robots whose auctions keep colliding drift apart."""
        return start + self._rng.uniform(0.0, self.timing.retry)

    def _advance_tasks(self) -> None:
        waiting = {TaskState.AWARDED, TaskState.SELF_INEXEC_WAIT_SYNC}
        for task in self.index.where(waiting):
            belief = self.tasks[task]
            if belief.state is TaskState.AWARDED and self.deps_believed_achieved(task):
                with self._action("RobotStartTask", task):
                    self._local(task, LocalTaskEvent.START_EXEC)
            elif (
                belief.state is TaskState.SELF_INEXEC_WAIT_SYNC
                and belief.owner == self.me
                and self.partners() <= self.book.synced
            ):
                with self._action("RobotSynchronizeCoalition", task):
                    self._local(task, LocalTaskEvent.SYNCED)

    def _give_up_dependents(self) -> None:
        """Spec `RobotGiveUpDependent` (DepUnachievable, beyond the thesis): an available
        task one of whose hard predecessors the robot believes unachievable can never
        start, so the robot believes it unachievable too, down the chain of dependencies."""
        if not self.index.by_state[TaskState.UNACHIEVABLE]:
            return  # nothing is believed unachievable: no rule can apply
        changed = True
        while changed:
            changed = False
            for task in self._hard_dependents:
                belief = self.tasks[task]
                hard = self.specs[task].predecessors(DepKind.HARD)
                if belief.state is TaskState.AVAILABLE and any(
                    h in self.tasks and self.tasks[h].state is TaskState.UNACHIEVABLE for h in hard
                ):
                    with self._action("RobotGiveUpDependent", task):
                        step = self._local(task, LocalTaskEvent.DEP_UNACHIEVABLE)
                    changed = changed or not step.ignored

    def _select(self) -> None:
        """The selector's decision "auction" (spec `RobotSelectTask`, `RobotDirectExecute`)."""
        choice = self.selector(self)
        if choice is None or choice not in self.candidates():
            return
        if self.reqno(choice) == 1 and self.sole_candidate(choice):
            with self._action("RobotDirectExecute", choice):
                self._local(choice, LocalTaskEvent.DIRECT_EXECUTE)
        else:
            with self._action("RobotSelectTask", choice):
                self._local(choice, LocalTaskEvent.SELECT)

    def _take_over(self) -> None:
        """Spec `RobotTakeOverTask` (task switching, §4.4): a free robot takes over the
        single-robot task whose believed holder it undercuts most, when its own cost is
        below the holder's last heard cost by the mission's `task_switching` margin.

        The holder's cost is the one its last copy carried; it shrinks as the holder
        drives on, and the margin keeps a stale cost from causing a switch the holder
        then refuses (RivalCostlier: a WARNING that hands the task back). A robot takes
        each task over at most once, as the spec bounds switches by `MaxTakeovers`.
        """
        margin = self.mission.task_switching
        if margin is None or not self.free() or self.now < self.quiet_until:
            return
        best, saving = None, 0.0
        for task in self.index.where({TaskState.OTHERS_INEXEC}):
            belief = self.tasks[task]
            holder = belief.owner
            if (
                belief.state is not TaskState.OTHERS_INEXEC
                or holder is None
                or holder == self.me
                or task in self._taken_over
                or self.reqno(task) != 1
                or not self.capable(task)
                or not self.deps_believed_achieved(task)
            ):
                continue
            theirs, mine = self.cost(holder, task), self.cost(self.me, task)
            if math.isfinite(theirs) and mine < (1.0 - margin) * theirs and theirs - mine > saving:
                best, saving = task, theirs - mine
        if best is not None:
            self._taken_over.add(best)
            with self._action("RobotTakeOverTask", best):
                self._local(best, LocalTaskEvent.TAKE_OVER)

    def _periodic(self) -> None:
        """§4.8.2 periodic messages: EXECUTING, ACHIEVED, QUERY_LEADER and beacons, and
        §4.7's LEADER_INFO of a coalition leader, sent with the EXECUTING heartbeat."""
        timing = self.timing
        if self.now >= self._due.heartbeat:
            self._due.heartbeat = self.now + timing.heartbeat
            for task in self.index.where(SELF_INEXEC_TASK_STATES):
                belief = self.tasks[task]
                if belief.state in SELF_INEXEC_TASK_STATES:
                    with self._action("RobotBroadcastExecuting", task):
                        self._broadcast(MsgType.EXECUTING, task, skip=self.failed())
                if self._leads_joint_execution(task):
                    with self._action("RobotBroadcastLeaderInfo", task):
                        self._broadcast_leader_info(task)
        if self.now >= self._due.rebroadcast:
            self._due.rebroadcast = self.now + timing.rebroadcast
            failed = self.failed()
            for task in self.index.where({TaskState.ACHIEVED}):
                belief = self.tasks[task]
                known = belief.agreed | failed
                if set(self.robots) - known:
                    with self._action("RobotRebroadcastAchieved", task):
                        self._broadcast(MsgType.ACHIEVED, task, skip=known)
        if self.now >= self._due.query:
            self._due.query = self.now + timing.query
            for task in self.index.where({TaskState.SELF_INEXEC_WAIT_SYNC}):
                belief = self.tasks[task]
                if belief.state is TaskState.SELF_INEXEC_WAIT_SYNC and belief.owner not in (
                    self.me,
                    None,
                ):
                    with self._action("RobotQueryLeader", task):
                        self._emit(self._copy(MsgType.QUERY_LEADER, belief.owner, task))
        if timing.beacon is not None and self.now >= self._due.beacon:
            self._due.beacon = self.now + timing.beacon
            about = next(iter(self.specs), None)
            if about is not None:
                self._beacon(about, timing.beacon)

    def _beacon(self, about: int, period: float) -> None:
        """A MY_LOCATION beacon to each robot sent nothing for a beacon period (any copy
        is a sign of life, Table 4.6 row 1); to a robot believed failed only once per
        silence threshold, so that a robot wrongly believed failed, or one beyond a
        healed partition, still hears of this one without the radio feeding the dead."""
        failed = self.failed()
        due = []
        for dst in sorted(self.robots):
            wait = max(period, self.timing.silence) if dst in failed else period
            if self.now - self._last_sent.get(dst, -math.inf) >= wait - 1e-9:
                due.append(dst)
        self._send_each(MsgType.MY_LOCATION, due, about)

    def _answer_achieved(self, msg: Message) -> None:
        """DemircfBrigade `Reply`: an ACHIEVED that told less than the robot now knows
        is answered with what it knows, so that its sender stops re-sending it. In the
        trace it is a `RobotRebroadcastAchieved` step of its own, after the receipt."""
        belief = self.tasks.get(msg.task)
        if msg.type is not MsgType.ACHIEVED or belief is None:
            return
        if belief.state is TaskState.ACHIEVED and belief.agreed != msg.arg:
            with self._action("RobotRebroadcastAchieved", msg.task):
                self._emit(self._copy(MsgType.ACHIEVED, msg.src, msg.task, belief.agreed))

    def _leads_joint_execution(self, task: int) -> bool:
        """Spec `RobotBroadcastLeaderInfo`'s condition on the leader: it executes a
        multi-robot task it owns, with partners."""
        belief = self.tasks[task]
        return (
            belief.state is TaskState.SELF_INEXEC
            and belief.owner == self.me
            and self.reqno(task) > 1
            and bool(self.partners())
        )

    def _broadcast_leader_info(self, task: int) -> None:
        """Spec `RobotBroadcastLeaderInfo`: LEADER_INFO naming the costliest member (as
        `ArgOf` does) to every robot outside the coalition. The spec sends it only to
        those whose belief it would change, which is a state-space abstraction
        (spec/README.md, "Periodic messages"); the receivers' FSMs ignore the rest.
        The hooks get the costs the costliest member is chosen by (`CostsRead`)."""
        if self._hooks:
            self._notify(CostsRead(task, self._costs(task)))
        arg = operators.arg_of(self, MsgType.LEADER_INFO, task, self.me)
        self._send_each(MsgType.LEADER_INFO, sorted(set(self.robots) - self.book.coal), task, arg)

    # ---- the transition hook (demircf.runtime.hooks) ----

    def add_hook(self, hook: Hook) -> None:
        """Call `hook` with every transition from now on: the spec action each step
        implements, its FSM steps, the timer that fired and the copies sent."""
        self._hooks.append(hook)

    def _notify(self, transition: Transition) -> None:
        for hook in self._hooks:
            hook(transition)

    def _action(
        self,
        name: str,
        task: int | None = None,
        other: str | None = None,
        msg: Message | None = None,
    ) -> contextlib.AbstractContextManager[None]:
        """Bracket one spec action (`ActionBegun` ... `ActionEnded`) for the hooks."""
        if not self._hooks:
            return _UNWATCHED
        self._notify(ActionBegun(name, self.me, self.now, task, other, msg))
        return _Bracket(self, name)

    def _notify_step(
        self, task: int, event: TaskEvent, belief: TaskBelief, result: TaskStep, owner: str | None
    ) -> None:
        if not self._hooks:
            return
        guard = None if result.row is None else str(result.row.guard)
        costs = self._costs(task)
        self._notify(TaskStepped(task, event, belief.state, result.state, guard, owner, costs))

    def _costs(self, task: int) -> dict[str, float]:
        """`cost(robot, task)` of this robot and every robot it knows, for the hooks: its
        own cost once, the others' as last heard (one dict lookup each, not a call)."""
        robots = self.robots
        if len(self._unheard) != len(robots):  # robots are only ever added
            self._unheard = dict.fromkeys(robots, math.inf)
        own = self.cost(self.me, task)
        costs = {self.me: own}
        costs.update(self._unheard)
        heard = self.known_costs.get(task)
        if heard:
            costs.update(heard)
            costs[self.me] = own
            if len(costs) != len(robots) + 1:  # costs heard of robots not met yet
                costs = {robot: costs[robot] for robot in (self.me, *robots)}
        return costs

    def _robot_step(self, other: str, event: RobotEvent) -> None:
        """One step of the robot model of `other` (spec `RobotStep`)."""
        belief = self.robots[other]
        before = belief.state
        belief.state = robot_fsm.step(before, event).state
        if belief.state is not before:
            self._failed = None
        if self._hooks:
            self._notify(RobotStepped(other, event, before, belief.state))

    def _emit(self, msg: Message) -> None:
        self._out.append(msg)
        self._last_sent[msg.dst] = self.now
        if self._hooks:
            self._notify(CopySent(msg))

    # ---- stepping the FSMs ----

    def _local(self, task: int, event: LocalTaskEvent) -> TaskStep:
        return self._step(task, event, self.me, None)

    def _step(self, task: int, event: TaskEvent, sender: str, msg: Message | None) -> TaskStep:
        """One step of the task model of `task`, with its emits, owner and effects."""
        belief = self.tasks[task]
        result = step(belief.state, event, self.guards(task, sender, msg))
        if result.ignored:
            self._notify_step(task, event, belief, result, belief.owner)
            return result
        new_owner = operators.new_owner(self, result.owner, task, sender, msg)
        for emit in result.emit:
            arg = operators.arg_of(self, emit.msg_type, task, new_owner)
            dsts = operators.recipients_of(self, emit.to, event, task, sender)
            self._send_each(emit.msg_type, dsts, task, arg)
        if TaskEffect.OPEN_AUCTION in result.do:
            self._auction_opened[task] = self.now
            self.announced[task] = self.cost(self.me, task)
        arg = msg.arg if msg is not None else frozenset()
        before = self.book.coal
        self.book = self.book.after(
            result.do,
            self.me,
            sender,
            arg,
            lambda: operators.team(self, task),
            lambda robot: self.cost(robot, task),
        )
        self._meet_after(task, event, result.state)
        if belief.state is TaskState.SELF_INEXEC and result.state is TaskState.ACHIEVED:
            self.consumed += self.specs[task].relinfo.reqcs or 0.0
        if result.state is TaskState.ACHIEVED:
            belief.agreed |= {self.me}
        moved = (belief.state, belief.owner, before) != (result.state, new_owner, self.book.coal)
        self._notify_step(task, event, belief, result, new_owner)
        belief.state = result.state
        belief.owner = new_owner
        if moved:
            # A row that keeps state, holder and coalition (a self-loop: a BID, a second
            # AUCTION of the same holder) leaves the running timer alone, so that an
            # auction's deadline is armed once, when it opens.
            self._arm(task, belief, result.timers)
        return result

    def _meet_after(self, task: int, event: TaskEvent, after: TaskState) -> None:
        """Spec `NearAfter` (coalitions that meet, a Plan B precaution beyond the thesis,
        issue 27): after a failed auction of a multi-robot task the robot goes to the
        task's location, where its partners will be, and auctions again from there; it
        leaves once it works on another task."""
        if event is LocalTaskEvent.AUCTION_FAILED and self.reqno(task) > 1:
            self.meeting = task
        elif after in EXECUTION_TASK_STATES and self.meeting != task:
            self.meeting = None

    @property
    def rendezvous(self) -> int | None:
        """The task whose location the robot should move to while it has nothing to
        execute: its meeting place, while the task is still open to it (available or
        uncertain) and the robot is free."""
        task = self.meeting
        if task is None or not self.free():
            return None
        if self.tasks[task].state not in (TaskState.AVAILABLE, TaskState.UNCERTAIN):
            return None
        return task

    def guards(self, task: int, sender: str, msg: Message | None) -> Guards:
        """The guard binding for (this robot, `task`, `sender`, `msg`)."""
        return Guards(self, task, sender, msg)

    def _arm(self, task: int, belief: TaskBelief, timers: tuple[TaskTimer, ...]) -> None:
        """Arm the timer of the state just entered (spec `TaskTimers`); a
        CoalitionTimeout only for a multi-robot task (spec `TimerArmed`)."""
        timer = timers[0] if timers else None
        if timer is TaskTimer.COALITION_TIMEOUT and self.reqno(task) == 1:
            timer = None
        lengths = {
            TaskTimer.AUCTION_DEADLINE: self.timing.auction_deadline,
            TaskTimer.HOLDER_TIMEOUT: self.timing.holder_timeout,
            TaskTimer.SYNC_TIMEOUT: self.timing.sync_timeout,
            TaskTimer.COALITION_TIMEOUT: self.timing.coalition_timeout,
        }
        belief.timer = timer
        belief.expires = math.inf if timer is None else self.now + lengths[timer]

    def _timer_due(self, task: int, belief: TaskBelief) -> float:
        """When the armed timer of `task` fires: its deadline, and for a CoalitionTimeout
        (§4.7) a coalition_timeout past the partner heard from last about the task."""
        if belief.timer is not TaskTimer.COALITION_TIMEOUT:
            return belief.expires
        watched = self.partners() if belief.owner == self.me else {belief.owner}
        heard = [self.heard_about.get((p, task), -math.inf) for p in watched if p is not None]
        quiet_since = min(heard, default=-math.inf)
        return max(belief.expires, quiet_since + self.timing.coalition_timeout)

    def _hear(self, msg: Message) -> None:
        """Table 4.4 row 1 and Table 4.6 row 1: model the sender, note the time and costs."""
        belief = self.robots.get(msg.src)
        if belief is None:
            belief = self.robots[msg.src] = RobotBelief(caps=msg.caps)
            self._failed = None
        belief.heard = self.now
        if not is_geometry(msg):
            # A beacon or a task revision names a task but says nothing of work on it:
            # it must not keep a coalition partner that left looking busy (§4.7).
            self.heard_about[msg.src, msg.task] = self.now
        self._robot_step(msg.src, MSG_ROBOT_EVENT.get(msg.type, RobotEvent.HEARD_OTHER))
        heard = self.known_costs.get(msg.task)
        if heard is None:
            heard = self.known_costs[msg.task] = {}
        heard[msg.src] = msg.cost
        for robot, value in msg.costs:
            if robot != self.me:
                heard[robot] = value
        if msg.type is MsgType.LEADER_INFO:
            # §4.7: the leader announces its coalition's maximum member cost.
            holder = msg.holder()
            if holder is None:
                self.leader_costs.pop(msg.task, None)
            else:
                self.leader_costs[msg.task] = msg.arg_cost(holder)

    # ---- output ----

    def _send_each(
        self,
        msg_type: MsgType,
        dsts: Iterable[str],
        task: int,
        arg: frozenset[str] = frozenset(),
    ) -> None:
        """One copy to each of `dsts`, in order, each made by `_copy`: a cost may do
        work (the insertion rule's planner advances its plan at each call), so each
        copy reads its costs itself."""
        for dst in dsts:
            self._emit(self._copy(msg_type, dst, task, arg))

    def _copy(
        self, msg_type: MsgType, dst: str, task: int, arg: frozenset[str] = frozenset()
    ) -> Message:
        return Message(
            type=msg_type,
            src=self.me,
            dst=dst,
            task=task,
            arg=arg,
            cost=self.cost(self.me, task),
            costs=()
            if msg_type is MsgType.ACHIEVED
            else tuple((robot, self.cost(robot, task)) for robot in sorted(arg)),
            sent_at=self.now,
            caps=self.robot.capabilities,
            info=self.specs[task],
            revision=self.revisions.get(task, 0),
        )

    def _broadcast(self, msg_type: MsgType, task: int, skip: Set[str] = frozenset()) -> None:
        """One copy to every robot known but those in `skip`."""
        arg = operators.arg_of(self, msg_type, task, self.tasks[task].owner)
        self._send_each(msg_type, sorted(set(self.robots) - set(skip)), task, arg)

    def _flush(self) -> list[Message]:
        out, self._out = self._out, []
        self.counters.sent += len(out)
        return out

    def _learn(self, task: Task) -> None:
        self.specs[task.id] = task
        belief = self.tasks[task.id] = TaskBelief()
        self.index.add(task.id, belief)
        if task.predecessors(DepKind.HARD):
            self._hard_dependents = sorted({*self._hard_dependents, task.id})
