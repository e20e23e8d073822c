"""Time-stamped traces of a run: every copy and every FSM transition, and their replay.

`TracedAgent` is the unchanged `RobotAgent` with a recorder around the two places its
beliefs change: one task-FSM step (`_step`) and one robot-FSM step (`_hear`,
`suspect`). `replay_problems` reads a trace back and checks that every belief change is
a row of the generated tables and that each belief's changes chain from its initial
state.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from typing import Any

from demircf.agent import RobotAgent
from demircf.messages import Message
from generated import robot_fsm
from generated.robot_fsm import MSG_ROBOT_EVENT, ROBOT_TABLE, RobotEvent, RobotState
from generated.task_fsm import INITIAL_TASK_STATE, TASK_TRANSITIONS, TaskEvent, TaskStep

Record = dict[str, Any]


class TracedAgent(RobotAgent):
    """A `RobotAgent` that appends each of its FSM transitions to `log`."""

    log: list[Record]

    def attach_log(self, log: list[Record]) -> None:
        """Record transitions into `log` from now on."""
        self.log = log

    def _step(self, task: int, event: TaskEvent, sender: str, msg: Message | None) -> TaskStep:
        before = self.tasks[task].state
        result = super()._step(task, event, sender, msg)
        if result.row is not None:
            self.log.append(
                {
                    "t": round(self.now, 6),
                    "ev": "task",
                    "robot": self.me,
                    "task": task,
                    "from": str(before),
                    "on": str(event),
                    "guard": str(result.row.guard),
                    "to": str(result.state),
                }
            )
        return result

    def _hear(self, msg: Message) -> None:
        known = self.robots.get(msg.src)
        before = known.state if known else robot_fsm.INITIAL_ROBOT_STATE
        super()._hear(msg)
        self._robot_change(msg.src, before, MSG_ROBOT_EVENT.get(msg.type, RobotEvent.HEARD_OTHER))

    def suspect(self, other: str) -> None:
        before = self.robots[other].state
        super().suspect(other)
        self._robot_change(other, before, RobotEvent.SILENCE)

    def _robot_change(self, other: str, before: RobotState, event: RobotEvent) -> None:
        after = self.robots[other].state
        if after is not before:
            self.log.append(
                {
                    "t": round(self.now, 6),
                    "ev": "robot",
                    "robot": self.me,
                    "about": other,
                    "from": str(before),
                    "on": str(event),
                    "to": str(after),
                }
            )


def write_jsonl(path: Any, records: Iterable[Record]) -> None:
    """Write one JSON object a line, keys sorted, so equal runs give equal files."""
    with open(path, "w", encoding="utf-8") as out:
        for record in records:
            out.write(json.dumps(record, sort_keys=True, separators=(",", ":")) + "\n")


def replay_problems(records: Iterable[Record]) -> list[str]:
    """Why the transitions of a trace are not runs of the generated tables (empty: they are)."""
    rows = {(str(r.from_), str(r.on), str(r.guard), str(r.to)) for r in TASK_TRANSITIONS}
    task_state: dict[tuple[str, int], str] = {}
    robot_state: dict[tuple[str, str], str] = {}
    problems: list[str] = []
    for line, record in enumerate(records, 1):
        if record["ev"] == "task":
            key = (record["robot"], record["task"])
            step = (record["from"], record["on"], record["guard"], record["to"])
            if step not in rows:
                problems.append(f"line {line}: {step} is no row of the task table")
            previous = task_state.get(key, str(INITIAL_TASK_STATE))
            if record["from"] != previous:
                problems.append(f"line {line}: {key} was {previous}, not {record['from']}")
            task_state[key] = record["to"]
        elif record["ev"] == "robot":
            pair = (record["robot"], record["about"])
            row = ROBOT_TABLE.get((RobotState(record["from"]), RobotEvent(record["on"])))
            if row is None or str(row.to) != record["to"]:
                problems.append(f"line {line}: {record['from']}->{record['to']} is no robot row")
            previous = robot_state.get(pair, str(robot_fsm.INITIAL_ROBOT_STATE))
            if record["from"] != previous:
                problems.append(f"line {line}: {pair} was {previous}, not {record['from']}")
            robot_state[pair] = record["to"]
    return problems
