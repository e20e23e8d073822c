"""The spec's safety invariants, checked on real agents (spec/DemircfProperties.tla).

`safety` checks one state: BelievedAchievedIsDone, OneExclusiveRole,
HardDepsBeforeExecution, ExecutorsCapable, JointAchievement and
SyncBeforeJointExecution. `Monitor` adds the action property AchievedIsAbsorbing,
comparing each state with the one before.
"""

from __future__ import annotations

from collections.abc import Mapping, Set

from demircf.harness.standin import StandIn
from demircf.mission.model import DepKind
from demircf.runtime.agent import RobotAgent
from generated.task_fsm import (
    EXCLUSIVE_TASK_STATES,
    EXECUTION_TASK_STATES,
    SELF_INEXEC_TASK_STATES,
    TaskState,
)


def safety(agents: Mapping[str, RobotAgent], world: StandIn) -> list[str]:
    """Every violated invariant of the current state, one line each."""
    found: list[str] = []
    for name, agent in sorted(agents.items()):
        exclusive = [t for t, b in agent.tasks.items() if b.state in EXCLUSIVE_TASK_STATES]
        if len(exclusive) > 1:
            found.append(f"OneExclusiveRole: {name} holds {sorted(exclusive)}")
        for task, belief in agent.tasks.items():
            state = belief.state
            if state is TaskState.ACHIEVED and task not in world.done:
                found.append(f"BelievedAchievedIsDone: {name} believes {task} achieved")
            hard = agent.specs[task].predecessors(DepKind.HARD)
            if state in SELF_INEXEC_TASK_STATES and not hard <= world.done:
                found.append(f"HardDepsBeforeExecution: {name} executes {task}")
            if state in EXECUTION_TASK_STATES and not agent.capable(task):
                found.append(f"ExecutorsCapable: {name} works on {task}")
            if state is TaskState.SELF_INEXEC and agent.reqno(task) > 1:
                if belief.owner == name:
                    unsynced = sorted(agent.partners() - agent.book.synced)
                else:
                    unsynced = [] if belief.owner in agent.coal else [str(belief.owner)]
                if unsynced:
                    found.append(
                        f"SyncBeforeJointExecution: {name} executes {task} unsynced {unsynced}"
                    )
    for task in sorted(world.done):
        if len(world.achievers.get(task, ())) < world.specs[task].reqno:
            found.append(f"JointAchievement: {task} achieved by {sorted(world.achievers[task])}")
    return found


def believed_achieved(agent: RobotAgent) -> frozenset[int]:
    """The tasks `agent` believes achieved."""
    return frozenset(t for t, b in agent.tasks.items() if b.state is TaskState.ACHIEVED)


class Monitor:
    """Checks the invariants after every step, and AchievedIsAbsorbing between steps."""

    def __init__(self, agents: Mapping[str, RobotAgent], world: StandIn) -> None:
        self.agents = agents
        self.world = world
        self._done: frozenset[int] = frozenset()
        self._believed: dict[str, frozenset[int]] = {}

    def check(self) -> list[str]:
        """The violations of the current state and of the step that led to it."""
        found = safety(self.agents, self.world)
        if not self._done <= self.world.done:
            found.append("AchievedIsAbsorbing: a done task is undone")
        for name, agent in sorted(self.agents.items()):
            now = believed_achieved(agent)
            lost = self._believed.get(name, frozenset()) - now
            if lost:
                found.append(f"AchievedIsAbsorbing: {name} forgot {sorted(lost)}")
            self._believed[name] = now
        self._done = frozenset(self.world.done)
        return found


def agree(agents: Mapping[str, RobotAgent], alive: Set[str]) -> bool:
    """Spec `AgreeOnAchieved` over the live robots."""
    return len({believed_achieved(agents[r]) for r in alive}) <= 1
