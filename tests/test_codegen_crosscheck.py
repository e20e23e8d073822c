"""The generated tables equal the tables as the model checker reads the spec.

Codegen reads the TLA+ with tree-sitter and its own evaluator; here TLC evaluates the
same modules. A small module EXTENDS them and, in ASSUMEs, prints one value per
(state, event) pair holding that pair's rows (``PrintT`` of ``ToString``, one line per
value), and the test parses the printed TLA+ values, so the two readings are
independent. Needs TLC (``TLA2TOOLS_JAR``; see the ``tlc`` fixture).
"""

from __future__ import annotations

import shutil
import subprocess
from itertools import product
from pathlib import Path
from typing import Any

from demircf.verify.tlc import check_java, class_path
from generated import message_types, robot_fsm, roles, task_fsm

ROOT = Path(__file__).resolve().parents[1]
MODULES = ("DemircfTaskFSM", "DemircfRobotFSM", "DemircfMessages", "DemircfRoles")
MARK = "XCHECK "

# Each module prints values as `"XCHECK <value>"`; Init/Next only make it a spec TLC runs.
FOOTER = """VARIABLE v
Init == v = 0
Next == UNCHANGED v
====
"""

TASK_MODULE = (
    """---- MODULE XTaskTable ----
EXTENDS DemircfTaskFSM, TLC, Sequences
ASSUME \\A k \\in TaskStates \\X TaskEvents :
    PrintT("XCHECK " \\o ToString(<<k, {x \\in TaskTransitions : x.from = k[1] /\\ x.on = k[2]},
                                    TaskDefault>>))
"""
    + FOOTER
)

ROBOT_MODULE = (
    """---- MODULE XRobotTable ----
EXTENDS DemircfRobotFSM, TLC, Sequences
ASSUME \\A k \\in RobotStates \\X RobotEvents :
    PrintT("XCHECK " \\o ToString(<<k, {x \\in RobotTransitions : x.from = k[1] /\\ x.on = k[2]},
                                    RobotDefault>>))
"""
    + FOOTER
)

VOCABULARY_MODULE = (
    """---- MODULE XVocabulary ----
EXTENDS DemircfTaskFSM, DemircfRobotFSM, DemircfMessages, DemircfRoles, TLC, Sequences
ASSUME PrintT("XCHECK " \\o ToString(
    [taskStates |-> TaskStates, initialTask |-> InitialTaskState,
     exclusive |-> ExclusiveTaskStates, execution |-> ExecutionTaskStates,
     open |-> OpenTaskStates, heldByOthers |-> HeldByOthersTaskStates,
     selfInexec |-> SelfInexecTaskStates, inExec |-> InExecTaskStates,
     settled |-> SettledTaskStates,
     local |-> LocalTaskEvents, message |-> MessageTaskEvents,
     msgTask |-> MsgTaskEvent, groups |-> TaskGuardGroups, owners |-> OwnerUpdates,
     effects |-> TaskEffects, timers |-> TaskTimers,
     robotStates |-> RobotStates, initialRobot |-> InitialRobotState,
     robotEvents |-> RobotEvents, msgRobot |-> MsgRobotEvent,
     msgTypes |-> MsgTypes, geometry |-> GeometryMsgTypes,
     modelled |-> ModelledMsgTypes, argMeaning |-> MsgArgMeaning,
     recipients |-> Recipients, roles |-> Roles, exclusiveRoles |-> ExclusiveRoles,
     roleOfState |-> RoleOfState]))
"""
    + FOOTER
)


class Record(tuple):
    """A TLA+ record, as its sorted (field, value) pairs."""


def parse_value(text: str) -> Any:
    """Parse one TLA+ value as TLC prints it: strings, numbers, booleans,
    sets (frozenset), tuples (tuple) and records (Record)."""
    value, rest = _value(text.strip())
    assert not rest.strip(), rest
    return value


def _value(text: str) -> tuple[Any, str]:
    text = text.lstrip()
    if text.startswith('"'):
        out, index = [], 1
        while text[index] != '"':
            if text[index] == "\\":
                index += 1
            out.append(text[index])
            index += 1
        return "".join(out), text[index + 1 :]
    if text.startswith("<<"):
        items, rest = _items(text[2:], ">>")
        return tuple(items), rest
    if text.startswith("{"):
        items, rest = _items(text[1:], "}")
        return frozenset(items), rest
    if text.startswith("["):
        fields, rest = _items(text[1:], "]", field=True)
        return Record(sorted(fields)), rest
    word = ""
    while text and (text[0].isalnum() or text[0] == "_"):
        word, text = word + text[0], text[1:]
    assert word, f"cannot read a TLA+ value at {text[:30]!r}"
    return {"TRUE": True, "FALSE": False}.get(word, int(word) if word.isdigit() else word), text


def _items(text: str, close: str, field: bool = False) -> tuple[list[Any], str]:
    items: list[Any] = []
    text = text.lstrip()
    while not text.startswith(close):
        if field:
            name, text = _value(text)
            text = text.lstrip().removeprefix("|->")
            item, text = _value(text)
            items.append((name, item))
        else:
            item, text = _value(text)
            items.append(item)
        text = text.lstrip().removeprefix(",").lstrip()
    return items, text[len(close) :]


def tlc_values(jar: Path, tmp_path: Path, name: str, text: str) -> list[Any]:
    """Run TLC over a module extending copies of the FSM modules; the values it printed."""
    for module in MODULES:
        shutil.copy(ROOT / "spec" / f"{module}.tla", tmp_path / f"{module}.tla")
    (tmp_path / f"{name}.tla").write_text(text)
    (tmp_path / f"{name}.cfg").write_text("INIT Init\nNEXT Next\n")
    cmd = [check_java(), "-cp", class_path(jar), "tlc2.TLC", "-workers", "1"]
    cmd += ["-metadir", str(tmp_path / "states"), "-config", f"{name}.cfg", f"{name}.tla"]
    proc = subprocess.run(
        cmd,
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr
    printed = [parse_value(line) for line in proc.stdout.splitlines() if line.startswith('"XCHECK')]
    return [parse_value(p.removeprefix(MARK)) for p in printed]


def names(members: Any) -> frozenset[str]:
    return frozenset(str(m) for m in members)


def row_record(row: task_fsm.TaskTransition) -> Record:
    fields = {
        "from": str(row.from_),
        "on": str(row.on),
        "guard": str(row.guard),
        "to": str(row.to),
        "owner": str(row.owner),
        "emit": frozenset((str(e.msg_type), str(e.to)) for e in row.emit),
        "do": names(row.do),
    }
    return Record(sorted(fields.items()))


def test_task_table_matches_the_checker_on_every_state_event_pair(
    tlc: Path, tmp_path: Path
) -> None:
    states = [
        {"key": k, "rows": r, "dflt": d}
        for k, r, d in tlc_values(tlc, tmp_path, "XTaskTable", TASK_MODULE)
    ]
    events = {str(e): e for e in [*task_fsm.LocalTaskEvent, *task_fsm.MessageTaskEvent]}
    keys = {(str(s), str(e)) for s, e in product(task_fsm.TaskState, events.values())}
    assert {state["key"] for state in states} == keys
    rows_seen = 0
    for state in states:
        source, event = task_fsm.TaskState(state["key"][0]), events[state["key"][1]]
        generated = task_fsm.TASK_TABLE.get((source, event), ())
        assert {row_record(row) for row in generated} == state["rows"], state["key"]
        assert len(generated) == len(state["rows"]), "a row written twice"
        rows_seen += len(generated)
        assert state["dflt"] == task_fsm.TASK_DEFAULT
        if not generated:
            assert task_fsm.step(source, event, object()).ignored
    assert rows_seen == len(task_fsm.TASK_TRANSITIONS)


def test_robot_table_matches_the_checker_on_every_state_event_pair(
    tlc: Path, tmp_path: Path
) -> None:
    states = [
        {"key": k, "rows": r, "dflt": d}
        for k, r, d in tlc_values(tlc, tmp_path, "XRobotTable", ROBOT_MODULE)
    ]
    keys = {(str(s), str(e)) for s, e in product(robot_fsm.RobotState, robot_fsm.RobotEvent)}
    assert {state["key"] for state in states} == keys
    for state in states:
        source, event = robot_fsm.RobotState(state["key"][0]), robot_fsm.RobotEvent(state["key"][1])
        row = robot_fsm.ROBOT_TABLE.get((source, event))
        expected = frozenset(
            Record(sorted({"from": str(r.from_), "on": str(r.on), "to": str(r.to)}.items()))
            for r in ([row] if row else [])
        )
        assert expected == state["rows"], state["key"]
        assert state["dflt"] == robot_fsm.ROBOT_DEFAULT == "keep"
        next_state = dict(next(iter(state["rows"])))["to"] if state["rows"] else str(source)
        assert str(robot_fsm.step(source, event).state) == next_state


def test_vocabulary_matches_the_checker(tlc: Path, tmp_path: Path) -> None:
    (value,) = tlc_values(tlc, tmp_path, "XVocabulary", VOCABULARY_MODULE)
    v = dict(value)
    assert v["taskStates"] == names(task_fsm.TaskState)
    assert v["initialTask"] == task_fsm.INITIAL_TASK_STATE
    assert v["exclusive"] == names(task_fsm.EXCLUSIVE_TASK_STATES)
    assert v["execution"] == names(task_fsm.EXECUTION_TASK_STATES)
    assert v["open"] == names(task_fsm.OPEN_TASK_STATES)
    assert v["heldByOthers"] == names(task_fsm.HELD_BY_OTHERS_TASK_STATES)
    assert v["selfInexec"] == names(task_fsm.SELF_INEXEC_TASK_STATES)
    assert v["inExec"] == names(task_fsm.IN_EXEC_TASK_STATES)
    assert v["settled"] == names(task_fsm.SETTLED_TASK_STATES)
    assert v["local"] == names(task_fsm.LocalTaskEvent)
    assert v["message"] == names(task_fsm.MessageTaskEvent)
    assert dict(v["msgTask"]) == {str(k): str(e) for k, e in task_fsm.MSG_TASK_EVENT.items()}
    assert v["groups"] == frozenset(names(g) for g in task_fsm.TASK_GUARD_GROUPS)
    assert v["owners"] == names(task_fsm.OwnerUpdate)
    assert v["effects"] == names(task_fsm.TaskEffect)
    timers = {
        Record(sorted({"state": str(s), "timer": str(t)}.items()))
        for s, ts in task_fsm.TASK_TIMERS.items()
        for t in ts
    }
    assert v["timers"] == timers
    assert v["robotStates"] == names(robot_fsm.RobotState)
    assert v["initialRobot"] == robot_fsm.INITIAL_ROBOT_STATE
    assert v["robotEvents"] == names(robot_fsm.RobotEvent)
    assert dict(v["msgRobot"]) == {str(k): str(e) for k, e in robot_fsm.MSG_ROBOT_EVENT.items()}
    assert v["msgTypes"] == names(message_types.MsgType)
    assert v["geometry"] == names(message_types.GEOMETRY_MSG_TYPES)
    assert v["modelled"] == names(message_types.MODELLED_MSG_TYPES)
    assert dict(v["argMeaning"]) == {str(k): m for k, m in message_types.MSG_ARG_MEANING.items()}
    assert v["recipients"] == names(message_types.Recipient)
    assert v["roles"] == names(roles.Role)
    assert v["exclusiveRoles"] == names(roles.EXCLUSIVE_ROLES)
    assert dict(v["roleOfState"]) == {str(s): str(r) for s, r in roles.ROLE_OF_STATE.items()}
