"""The public transition hook of `RobotAgent`: what an agent does, as it does it.

A hook is a callable that `RobotAgent.add_hook` registers; the agent calls it with one
`Transition` at a time. Every step of the agent is bracketed by `ActionBegun` and
`ActionEnded`, named for the action of `spec/Demircf.tla` it implements (`RobotReceive`,
`RobotSelectTask`, `RobotCloseAuction`, ...); within the bracket come the FSM steps
(`TaskStepped`, one per task-model step, ignored ones included; `RobotStepped`), the
timer that fired (`TimerFired`), the costs read without a step (`CostsRead`) and the
copies sent (`CopySent`). A robot-model step
or a copy outside any bracket (a beacon, a task update) belongs to no spec action.
Brackets nest: `RobotYieldAuction` happens inside the `RobotReceive` of the AUCTION
that preempts it. `demircf.runtime.trace` turns these into the lines of ``trace.jsonl``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

from demircf.runtime.messages import Message
from generated.robot_fsm import RobotEvent, RobotState
from generated.task_fsm import TaskEvent, TaskState, TaskTimer


@dataclass(frozen=True, slots=True)
class ActionBegun:
    """The agent starts the spec action `name`, about `task`, `other` robot or `msg`."""

    name: str
    robot: str
    now: float
    task: int | None = None
    other: str | None = None
    msg: Message | None = None


@dataclass(frozen=True, slots=True)
class ActionEnded:
    """The innermost open action ended; the agent's own sets after it (spec `bids`,
    `coal`, `synced`)."""

    name: str
    bids: frozenset[str]
    coal: frozenset[str]
    synced: frozenset[str]


@dataclass(frozen=True, slots=True)
class TaskStepped:
    """One step of the task model of `task` (spec `TaskStep`); `guard` is None when no
    row applied (TaskDefault "ignore"). `costs` are the costs the guards read, as the
    robot knew them at the step (spec `Cost[q][t]`, infinite when unknown)."""

    task: int
    event: TaskEvent
    before: TaskState
    after: TaskState
    guard: str | None
    owner: str | None
    costs: Mapping[str, float]


@dataclass(frozen=True, slots=True)
class RobotStepped:
    """One step of the robot model of `about` (spec `RobotStep`)."""

    about: str
    event: RobotEvent
    before: RobotState
    after: RobotState


@dataclass(frozen=True, slots=True)
class TimerFired:
    """The armed timer of `task` expired (Table 4.5, the auction deadline of §4.6.1)."""

    task: int
    timer: TaskTimer


@dataclass(frozen=True, slots=True)
class CostsRead:
    """The costs of `task` an action read outside any task-model step, as the robot knew
    them (the costliest member a LEADER_INFO names, §4.7; spec `Cost[q][t]`)."""

    task: int
    costs: Mapping[str, float]


@dataclass(frozen=True, slots=True)
class CopySent:
    """The agent put `msg` on its output."""

    msg: Message


Transition = (
    ActionBegun | ActionEnded | TaskStepped | RobotStepped | TimerFired | CostsRead | CopySent
)
Hook = Callable[[Transition], None]
