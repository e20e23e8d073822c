"""Task selection: the DPTSS decision of a free robot (thesis §4.4, Algorithms 2 and 9).

The agent asks its `Selector` for a task to announce whenever it may select one (spec
`RobotSelectTask`). `DptssSelector` builds `demircf.runtime.dptss.Beliefs` from the agent's
beliefs and maps the decision of `demircf.runtime.dptss.decide` onto the spec's local events:

* AUCTION t → the agent raises ``Select`` for t, or ``DirectExecute`` when the spec's
  `SoleCandidate` holds for a single-robot t. DPTSS's emergency tasks are exactly those
  (§6.4), so its ``direct`` flag agrees with the spec's choice between the two events.
* CONTINUE → no event: the robot already holds its current task.
* JOIN t → no event. The spec has no local join: a robot sends JOIN_REQUEST only when a
  LEADER_INFO arrives and the spec's guard `ShouldJoin` holds (§4.7), which the agent
  evaluates at that moment. A JOIN decision therefore only keeps the robot from
  announcing another task.
* IDLE → no event. But when the robot believes some robots failed, DPTSS is asked again
  as if none had: a belief of failure may be false (Table 4.5 timers fire on silence),
  and an announcement is how the robot hears from them again. Without this a robot that
  suspects its only partner of a reqno-2 task idles forever, and so does the partner
  (the fuzzer finds it). An auction nobody can win fails at its deadline and is retried
  after the agent's jitter.

A selector announces only among `View.candidates()`, and the agent offers none during
its selection pause: after a failed auction of its own, and after it withdrew an auction
for an AUCTION of a task with a greater reqno (§7.2.3, spec `RobotYieldAuction`) until
that auction has closed, plus the same jitter. DPTSS therefore does not announce the
preempted task again while the greater-reqno auction is open.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Protocol

from demircf.mission.model import Mission, Robot, Task
from demircf.runtime.dptss import RESERVE_PENALTY, Beliefs, Choice, Decision, decide, fits
from demircf.runtime.priority import DEFAULT_RULE, Rule


class View(Protocol):
    """What a selector reads of a robot's beliefs (`demircf.runtime.agent.RobotAgent`)."""

    @property
    def robot(self) -> Robot:
        """The robot itself."""
        ...

    @property
    def specs(self) -> Mapping[int, Task]:
        """Every task the robot knows, online tasks included, in topological order."""
        ...

    @property
    def leader_costs(self) -> Mapping[int, float]:
        """The max member cost of the latest LEADER_INFO heard for each task (§4.7)."""
        ...

    def candidates(self) -> Sequence[int]:
        """Tasks the robot may announce now (spec `RobotSelectTask`)."""
        ...

    def state(self, task: int) -> str:
        """Spec `tstate[r][t]`, as a task-FSM state name."""
        ...

    def cost(self, robot: str, task: int) -> float:
        """A robot's cost for a task."""
        ...

    def capable(self, task: int) -> bool:
        """Spec `Capable(r, t)`."""
        ...

    def sole_candidate(self, task: int) -> bool:
        """Spec `SoleCandidate(r, t)`."""
        ...

    def peers(self) -> Mapping[str, frozenset[str]]:
        """The other robots the robot knows, with their capabilities."""
        ...

    def failed(self) -> frozenset[str]:
        """Robots believed failed (Table 4.5 row 1)."""
        ...

    def current(self) -> int | None:
        """The task the robot auctions or executes (an exclusive state), if any."""
        ...

    def capacity_left(self) -> float | None:
        """Remaining consumable capacity curcs_j, None when not limited."""
        ...


class Selector(Protocol):
    """Chooses the task a free robot announces, or None to announce nothing."""

    def __call__(self, agent: View) -> int | None:
        """The task to announce, among `agent.candidates()`, or None."""
        ...


@dataclass
class DptssSelector:
    """DPTSS (Algorithms 2, 9) over the agent's beliefs, with a priority rule (§4.5.1.2).

    Attributes:
        rule: the priority rule ordering the rough schedule; ECT as in Algorithm 7.
    """

    rule: Rule = DEFAULT_RULE
    _known: tuple[object, Mission] | None = field(default=None, init=False, repr=False)

    def __call__(self, agent: View) -> int | None:
        """The task of an AUCTION decision; None for CONTINUE, JOIN and IDLE."""
        if not agent.candidates():
            return None
        decision = self.decide(agent)
        return decision.task if decision.choice is Choice.AUCTION else None

    def decide(self, agent: View) -> Decision:
        """The DPTSS decision of the agent now; an IDLE one is retaken as if no robot had
        failed, so that a false belief of failure cannot keep the robot idle for good."""
        beliefs = self.beliefs(agent)
        decision = decide(beliefs, self.rule)
        if decision.choice is Choice.IDLE and beliefs.failed:
            decision = decide(replace(beliefs, failed=frozenset()), self.rule)
        return decision

    def beliefs(self, agent: View) -> Beliefs:
        """The DPTSS input from the agent's task models, robot models and costs."""
        mission = self.mission(agent)
        me = agent.robot.id
        known = {task.id for task in mission.tasks}
        capable = [t for t in known if agent.capable(t)]
        current = agent.current()
        return Beliefs(
            mission=mission,
            robot=me,
            states={t: agent.state(t) for t in known},
            costs={t: agent.cost(me, t) for t in capable},
            capacity=agent.capacity_left(),
            current=current if current in known else None,
            failed=agent.failed(),
            coalitions={t: c for t, c in agent.leader_costs.items() if t in known},
            emergency=frozenset(
                t for t in capable if mission.task(t).reqno == 1 and agent.sole_candidate(t)
            ),
        )

    def mission(self, agent: View) -> Mission:
        """The mission as the agent knows it, rebuilt only when its tasks or robots change.

        A robot known only from its messages gets the agent's own speed and start: DPTSS
        reads capabilities only. A task needing more robots than the agent knows of (and
        every task depending on it) is left out until it learns of enough of them.
        """
        peers = agent.peers()
        key = (agent.robot, tuple(agent.specs.values()), tuple(sorted(peers.items())))
        if self._known is None or self._known[0] != key:
            me = agent.robot
            others = (Robot(r, caps, me.speed, me.start) for r, caps in sorted(peers.items()))
            robots = [me, *others]
            kept: dict[int, Task] = {}
            for task in agent.specs.values():
                enough = sum(1 for robot in robots if robot.suits(task)) >= task.reqno
                if enough and all(dep.task in kept for dep in task.deplist):
                    kept[task.id] = task
            self._known = (key, Mission(kept.values(), robots))
        return self._known[1]


@dataclass
class Reservation:
    """The capacity a robot keeps for its critical tasks, applied to its own cost
    (Algorithms 8 and 9, §7.2.1; `demircf.runtime.dptss.fits`).

    DPTSS reserves a robot's consumable capacity for its critical tasks when it selects a
    task of its own (`rough_schedule`); an auction announced by another robot must meet
    the same reservation, or a robot near a task it cannot afford wins it on cost and
    lacks the capacity for a task only it can do. The robot's own cost of a task that
    does not fit its capacity after that reservation is therefore raised by
    `RESERVE_PENALTY`: its BID for it loses to every robot the task fits, and it neither
    joins a coalition for it nor takes it over. The spec allows this narrowing: its
    `Cost` is an abstract table of distinct values (`CostAssumption`) whose order the
    trace takes line by line (TraceDemircf `LineCost`), and `RobotSelectTask` chooses
    among the candidates nondeterministically; the BID itself is still sent whenever
    `CanBid` holds.
    """

    _missions: DptssSelector = field(default_factory=DptssSelector, repr=False)
    _memo: tuple[Mission, object, dict[int, bool]] | None = field(
        default=None, init=False, repr=False
    )

    def penalty(self, agent: View, task: int) -> float:
        """`RESERVE_PENALTY` when `task` does not fit the agent's capacity, else 0."""
        return 0.0 if self.fits(agent, task) else RESERVE_PENALTY

    def fits(self, agent: View, task: int) -> bool:
        """`dptss.fits` over the agent's beliefs; True when its capacity is not limited
        or when it does not yet know enough robots for `task`."""
        capacity = agent.capacity_left()
        if capacity is None:
            return True
        mission = self._missions.mission(agent)
        known = [t.id for t in mission.tasks]
        if task not in known:
            return True
        current = agent.current()
        states = tuple(str(agent.state(t)) for t in known)
        key = (states, capacity, current, agent.failed())
        if self._memo is None or self._memo[0] is not mission or self._memo[1] != key:
            self._memo = (mission, key, {})
        answers = self._memo[2]
        if task not in answers:
            beliefs = Beliefs(
                mission=mission,
                robot=agent.robot.id,
                states=dict(zip(known, states, strict=True)),
                capacity=capacity,
                current=current if current in known else None,
                failed=agent.failed(),
            )
            answers[task] = fits(beliefs, task)
        return answers[task]
