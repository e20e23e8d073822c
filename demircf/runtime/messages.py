"""The runtime message record of DEMiR-CF (Table 4.3; spec `Messages`, `MsgArgMeaning`).

A copy is the spec's record ``[type, src, dst, task, arg]`` plus the payload the runtime
needs where the spec abstracts: the sender's cost for the task (the spec's fixed `Cost`
table), the costs of the robots named in `arg`, the send time, the sender's capabilities
(to model a robot first heard of, Table 4.4 row 1) and the task description with its
revision (to learn a task first heard of, Table 4.4 row 2, and the run-time changes of
a known one, §4.2). `problem` says why a copy is malformed; agents ignore such copies,
as they would a lost one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from demircf.mission.model import Task
from generated.message_types import GEOMETRY_MSG_TYPES, MsgType
from generated.task_fsm import MSG_TASK_EVENT, MessageTaskEvent

_ONE_ROBOT_ARG = frozenset({MsgType.AWARD_COAL_MEMBER})
"""Types whose arg names exactly one robot (MsgArgMeaning: "leader")."""

_AT_MOST_ONE_ROBOT_ARG = frozenset({MsgType.WARNING, MsgType.LEADER_INFO, MsgType.EXECUTING})
"""Types whose arg names at most one robot (holder, costliest member, executed-for holder)."""


@dataclass(frozen=True, slots=True)
class Message:
    """One copy in flight: a broadcast is one copy per receiver (spec `Msg`).

    Attributes:
        type: the message type of Table 4.3.
        src: the sender's robot id.
        dst: the receiver's robot id.
        task: the task the message is about.
        arg: robots, meaning as in `MsgArgMeaning` (coalition, leader, holder, costliest).
        cost: the sender's cost for the task when it sent the copy (lower is better).
        costs: ``(robot, cost)`` for each robot of `arg`, as the sender knows them.
        sent_at: the sender's clock when it sent the copy.
        caps: the sender's capabilities.
        info: the task's septuple, so that a receiver may learn an unknown task.
        revision: how many run-time updates of the task's reqno, relinfo or precinfo
            (§4.2) `info` includes; a receiver adopts a description newer than its own.
    """

    type: MsgType
    src: str
    dst: str
    task: int
    arg: frozenset[str] = frozenset()
    cost: float = math.inf
    costs: tuple[tuple[str, float], ...] = ()
    sent_at: float = 0.0
    caps: frozenset[str] = frozenset()
    info: Task | None = None
    revision: int = 0

    def event(self) -> MessageTaskEvent | None:
        """The task event the copy raises (spec `MsgEvent`); None for geometry types."""
        if self.type is MsgType.WARNING:
            if self.arg:
                return MessageTaskEvent.RECV_WARNING_HELD
            return MessageTaskEvent.RECV_WARNING_ACHIEVED
        return MSG_TASK_EVENT.get(self.type)

    def holder(self) -> str | None:
        """The one robot of `arg` (spec `Holder`), or None when arg is empty."""
        return min(self.arg) if self.arg else None

    def arg_cost(self, robot: str) -> float:
        """The cost the sender gave for `robot` of arg; infinite when it gave none."""
        return dict(self.costs).get(robot, math.inf)


def _is_cost(value: object) -> bool:
    return isinstance(value, int | float) and not math.isnan(value) and value >= 0


def problem(msg: object, now: float, max_age: float = math.inf) -> str | None:
    """Why `msg` cannot be handled by the receiver at `now`, or None when it can.

    Malformed copies (wrong field types, a type whose arg has the wrong size, negative or
    NaN costs, a copy to oneself, a send time in the future) and stale copies (sent more
    than `max_age` ago) are treated as lost.
    """
    if not isinstance(msg, Message):
        return f"not a message: {type(msg).__name__}"
    if not isinstance(msg.type, MsgType):
        return f"unknown type {msg.type!r}"
    if not (isinstance(msg.src, str) and isinstance(msg.dst, str)) or msg.src == msg.dst:
        return "src and dst must be two different robot ids"
    if not isinstance(msg.task, int) or isinstance(msg.task, bool):
        return f"task must be an int id, got {msg.task!r}"
    if not isinstance(msg.arg, frozenset) or not all(isinstance(r, str) for r in msg.arg):
        return "arg must be a set of robot ids"
    if msg.type in _ONE_ROBOT_ARG and len(msg.arg) != 1:
        return f"{msg.type} names exactly one robot"
    if msg.type in _AT_MOST_ONE_ROBOT_ARG and len(msg.arg) > 1:
        return f"{msg.type} names at most one robot"
    if msg.type is MsgType.AWARD_COAL_LEADER and msg.dst not in msg.arg:
        return "AWARD_COAL_LEADER must name a coalition holding its receiver"
    if not _is_cost(msg.cost) or not all(_is_cost(c) for _, c in msg.costs):
        return "costs must be numbers >= 0"
    if not isinstance(msg.sent_at, int | float) or math.isnan(msg.sent_at):
        return "sent_at must be a number"
    if msg.sent_at > now:
        return f"sent at {msg.sent_at}, after the receiver's clock {now}"
    if now - msg.sent_at > max_age:
        return f"stale: sent at {msg.sent_at}, older than {max_age}"
    if msg.info is not None and (not isinstance(msg.info, Task) or msg.info.id != msg.task):
        return "info must describe the message's task"
    if not isinstance(msg.revision, int) or isinstance(msg.revision, bool) or msg.revision < 0:
        return f"revision must be an int >= 0, got {msg.revision!r}"
    return None


def is_geometry(msg: Message) -> bool:
    """Whether the copy only carries geometry (OBS_LOCATE, OBS_CLEAR, MY_LOCATION)."""
    return msg.type in GEOMETRY_MSG_TYPES
