"""``trace.jsonl``: a run as the spec actions its agents took (docs/trace-format.md).

`TraceRecorder` listens to the transition hook of every agent (`demircf.runtime.hooks`) and
keeps one line per spec action: the action and its robot, the copy it handled, its
task-model and robot-model steps, the copies it sent, the order of the robots' costs
it read, and the robot's own sets after it, and the pairs the radio could not reach
when it sent them (``unreachable``). The harness adds the crashes. `write_trace` puts a
header first (the team, the mission and the constants `spec/TraceDemircf.tla`
instantiates `Demircf` with) and annotates the copies: which ones were never
delivered (``lost``) and which deliveries leave a copy in flight for a second one
(``dup``), so that the trace spec need not search for them; and where the radio cut a
pair, it gives the link going down and coming up again as lines of their own
(``NetworkChangeLink``, `link_changes`). Everything is keyed with the spec's names: a
task ``7`` is ``"t7"``, no robot is ``"none"``.
"""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from demircf.mission.model import DepKind, Robot, Task
from demircf.runtime.hooks import (
    ActionBegun,
    ActionEnded,
    CopySent,
    CostsRead,
    Hook,
    RobotStepped,
    TaskStepped,
    Transition,
)
from demircf.runtime.messages import Message, is_geometry
from generated.robot_fsm import INITIAL_ROBOT_STATE, ROBOT_TABLE, RobotEvent, RobotState
from generated.task_fsm import INITIAL_TASK_STATE, TASK_TRANSITIONS

FORMAT_VERSION = 1
NO_ROBOT = "none"
NO_ROW = "ignore"
"""The guard of a step no row applied to (spec `TaskDefault`)."""

Line = dict[str, Any]

Reach = Callable[[str, str], bool]
"""Whether a copy from the first robot can reach the second now, but for chance: no
range, partition or blackout cuts the pair (`sim.radio.Radio.reaches`)."""

LINK_ACTION = "NetworkChangeLink"


def task_name(task: int) -> str:
    """The spec's name of runtime task `task`."""
    return f"t{task}"


def copy_record(msg: Message) -> dict[str, Any]:
    """The spec's record of a copy (`Msg`): [type, src, dst, task, arg]."""
    return {
        "type": str(msg.type),
        "src": msg.src,
        "dst": msg.dst,
        "task": task_name(msg.task),
        "arg": sorted(msg.arg),
    }


def _key(copy: Mapping[str, Any]) -> str:
    return json.dumps(copy, sort_keys=True)


def cost_order(costs: Mapping[str, float]) -> dict[str, int]:
    """Ranks 1, 2, ... of the robots by (cost, id): distinct naturals that decide every
    comparison the guards make as the runtime does (`demircf.runtime.guards.cheaper`)."""
    ranked = sorted(zip(costs.values(), costs, strict=True))  # by (cost, id), in C
    return {robot: rank for rank, (_, robot) in enumerate(ranked, 1)}


@dataclass
class _Open:
    """A line being built: the action is still running."""

    line: Line
    costs: dict[str, Mapping[str, float]] = field(default_factory=dict)
    """The costs each task's latest step or read saw, ranked (`cost_order`) only when
    the line is kept: most receives are no-ops that `_finish` drops."""


class TraceRecorder:
    """Collects the lines of one run from the hooks of its agents.

    Args:
        reach: asked of every copy sent, when the network can cut a pair (`Reach`); the
            pairs it cuts are a line's ``unreachable``. None: the network cuts none.
    """

    def __init__(self, reach: Reach | None = None) -> None:
        self.lines: list[Line] = []
        self._open: dict[str, list[_Open]] = {}
        self._reach = reach

    def hook(self, robot: str) -> Hook:
        """The hook to give `RobotAgent.add_hook` for the agent of `robot`."""
        stack = self._open.setdefault(robot, [])

        def on(transition: Transition) -> None:
            self._on(robot, stack, transition)

        return on

    def crash(self, robot: str, now: float) -> None:
        """`robot` crashed at `now` (spec `RobotCrash`)."""
        self.lines.append(
            {
                "t": round(now, 6),
                "robot": robot,
                "action": "RobotCrash",
                "steps": [],
                "sent": [],
                "costs": {},
            }
        )

    def _on(self, robot: str, stack: list[_Open], transition: Transition) -> None:
        # By type, most frequent first: this runs for every copy every agent sends.
        if isinstance(transition, CopySent):
            msg = transition.msg
            if stack and not is_geometry(msg):
                line = stack[-1].line
                line["sent"].append(copy_record(msg))
                if self._reach is not None and not self._reach(msg.src, msg.dst):
                    line.setdefault("unreachable", []).append([msg.src, msg.dst])
        elif isinstance(transition, TaskStepped):
            if stack:
                top = stack[-1]
                name = task_name(transition.task)
                top.line["steps"].append(
                    {
                        "task": name,
                        "on": str(transition.event),
                        "from": str(transition.before),
                        "guard": transition.guard or NO_ROW,
                        "to": str(transition.after),
                        "owner": transition.owner or NO_ROBOT,
                    }
                )
                top.costs[name] = transition.costs
        elif isinstance(transition, ActionBegun):
            line: Line = {"t": round(transition.now, 6), "robot": robot, "action": transition.name}
            if transition.task is not None:
                line["task"] = task_name(transition.task)
            if transition.other is not None:
                line["other"] = transition.other
            if transition.msg is not None:
                line["msg"] = copy_record(transition.msg)
            line.update(steps=[], heard=[], sent=[])
            stack.append(_Open(line))
        elif isinstance(transition, ActionEnded):
            done = stack.pop()
            for kept in _finish(done.line):
                # Ranked and sorted only for a line kept: most receives are no-ops.
                kept["costs"] = {t: cost_order(c) for t, c in done.costs.items()}
                kept["own"] = {
                    "bids": sorted(transition.bids),
                    "coal": sorted(transition.coal),
                    "synced": sorted(transition.synced),
                }
                self.lines.append(kept)
        elif isinstance(transition, RobotStepped):
            if stack:
                stack[-1].line["heard"].append(
                    {
                        "about": transition.about,
                        "on": str(transition.event),
                        "from": str(transition.before),
                        "to": str(transition.after),
                    }
                )
        elif isinstance(transition, CostsRead) and stack:
            stack[-1].costs[task_name(transition.task)] = transition.costs


_KEYED = frozenset((str(r.from_), str(r.on)) for r in TASK_TRANSITIONS)
"""The (state, event) pairs the task table has rows for."""


def _no_op(line: Line) -> bool:
    """A receive that did nothing whatever the guards: its (state, event) pair has no
    row at all, the sender's robot model did not change and nothing was sent."""
    return (
        all((s["from"], s["on"]) not in _KEYED for s in line["steps"])
        and all(h["from"] == h["to"] for h in line["heard"])
        and not line["sent"]
    )


def _finish(line: Line) -> list[Line]:
    """The trace lines of a finished action.

    A receive that stepped no task model (a geometry copy, a copy of a task it cannot
    learn) only refreshed the robot model of its sender: a `Hear` line, kept only when
    that model changed. A receive that is a no-op whatever the guards (`_no_op`, most
    of them re-broadcasts of achieved tasks) is not written: its copy counts as lost.
    """
    if line["action"] == "RobotReceive":
        if _no_op(line):
            return []
        if not line["steps"]:
            line["action"] = "Hear"
    return [line]


def header(
    robots: Iterable[Robot],
    tasks: Iterable[Task],
    capabilities: Iterable[str],
    late: Iterable[str] = (),
    unknown: Mapping[str, Iterable[str]] | None = None,
) -> Line:
    """The constants of the run: the team, the tasks and what `Demircf` needs of them;
    `late` robots join after the start; `unknown` gives, per robot, the robots its agent
    did not know when it started (it learns of them when it hears them; none if not
    given)."""
    team = sorted(robots, key=lambda r: r.id)
    work = sorted(tasks, key=lambda t: t.id)
    return {
        "format": "demircf-trace",
        "version": FORMAT_VERSION,
        "robots": [r.id for r in team],
        "tasks": [task_name(t.id) for t in work],
        "capabilities": sorted(set(capabilities)),
        "robot_caps": {r.id: sorted(r.capabilities) for r in team},
        "reqcap": {task_name(t.id): sorted(t.reqcap) for t in work},
        "reqno": {task_name(t.id): t.reqno for t in work},
        "hard": {task_name(t.id): _names(t.predecessors(DepKind.HARD)) for t in work},
        "soft": {task_name(t.id): _names(t.predecessors(DepKind.SOFT)) for t in work},
        "late": sorted(late),
        "unknown": {r.id: sorted((unknown or {}).get(r.id, ())) for r in team},
    }


def _names(tasks: Iterable[int]) -> list[str]:
    return sorted(task_name(t) for t in tasks)


@dataclass
class _Link:
    """One link (sender, receiver): the copies sent on it and not yet delivered or lost,
    in send order, as (line index, key); the send the last delivery took, and that
    delivery's line."""

    waiting: list[tuple[int, str]] = field(default_factory=list)
    last: tuple[int, str] | None = None
    last_delivery: int | None = None

    def deliver(self, index: int, key: str, lost: list[tuple[int, str]], dup: set[int]) -> None:
        """The delivery at line `index` of a copy `key`: the oldest such copy waiting, the
        copies of earlier lines ahead of it lost; or a second delivery of the last one."""
        match = next((i for i, (_, k) in enumerate(self.waiting) if k == key), None)
        again = self.last is not None and self.last[1] == key
        if match is None or (match > 0 and again):
            if again and self.last_delivery is not None:
                dup.add(self.last_delivery)
                self.last_delivery = index
            return
        sent_at = self.waiting[match][0]
        ahead = self.waiting[:match]
        lost.extend(w for w in ahead if w[0] < sent_at)
        self.waiting = [w for w in ahead if w[0] == sent_at] + self.waiting[match + 1 :]
        self.last, self.last_delivery = (sent_at, key), index


def annotate(lines: list[Line]) -> list[Line]:
    """Mark, on each line that sends copies, those never delivered (``lost``), and on each
    delivery whether the copy stayed in flight for a second one (``dup``).

    The spec's links are FIFO (spec/README.md, "FIFO links"), so a delivery takes the
    oldest copy of its kind still waiting on its link. The copies a line sends on one
    link form one bundle, delivered in any order; a copy waiting behind a delivered one
    of a later line was lost, and so is one the radio could not reach
    (``unreachable``). A copy delivered again while none of its kind waits is a
    duplicate of the last delivery.
    """
    links: dict[tuple[str, str], _Link] = {}
    gone: list[tuple[int, str]] = []
    dup: set[int] = set()
    for index, line in enumerate(lines):
        if line["action"] == "RobotReceive":
            msg = line["msg"]
            links.setdefault((msg["src"], msg["dst"]), _Link()).deliver(index, _key(msg), gone, dup)
        cut = {(src, dst) for src, dst in line.get("unreachable", ())}
        for copy in line.get("sent", ()):
            sent = (index, _key(copy))
            if (copy["src"], copy["dst"]) in cut:
                gone.append(sent)
            else:
                links.setdefault((copy["src"], copy["dst"]), _Link()).waiting.append(sent)
    gone.extend(w for link in links.values() for w in link.waiting)
    lost: dict[int, list[Any]] = {}
    for i, k in gone:
        lost.setdefault(i, []).append(json.loads(k))
    out = []
    for index, line in enumerate(lines):
        copy = dict(line)
        if "sent" in copy:
            copy["lost"] = sorted(lost.get(index, []), key=_key)
        if copy["action"] == "RobotReceive":
            copy["dup"] = index in dup
        out.append(copy)
    return out


Pair = tuple[str, str]


def _pair(a: str, b: str) -> Pair:
    return (a, b) if a < b else (b, a)


def _link_line(before: Line, pair: Pair, up: bool) -> Line:
    return {
        "t": before["t"],
        "robot": pair[0],
        "other": pair[1],
        "action": LINK_ACTION,
        "up": up,
        "steps": [],
        "sent": [],
        "lost": [],
        "costs": {},
    }


def with_links(lines: list[Line]) -> list[Line]:
    """The annotated `lines` (`annotate`) with a `NetworkChangeLink` line wherever the
    spec's link between two robots goes down or comes up (spec `NetworkChangeLink`).

    Every link starts up (`Demircf`'s `InRange`). A link goes down before a line that
    sent a copy the radio could not reach (``unreachable``) and delivered none on the
    pair, when the spec has no copy in flight between the two either way: the step then
    loses nothing the runtime delivers. It comes up again before the next line that
    sends a copy on the pair that is delivered. The spec's copies in flight are followed
    as TraceDemircf moves them: a line's copies but its ``lost`` ones join their link, a
    delivery not ``dup`` takes one. (A crash, which empties the robot's links, leaves
    nothing to follow: no copy into or out of a crashed robot is delivered after it, so
    each is ``lost`` on the line that sent it.)
    """
    down: set[Pair] = set()
    flight: Counter[tuple[str, str, str]] = Counter()
    out: list[Line] = []
    for line in lines:
        lost = {_key(c) for c in line.get("lost", ())}
        carried = {_key(c): c for c in line.get("sent", ()) if _key(c) not in lost}
        reached = {_pair(c["src"], c["dst"]) for c in carried.values()}
        for pair in sorted(reached & down):
            out.append(_link_line(line, pair, True))
            down.discard(pair)
        for pair in sorted({_pair(*cut) for cut in line.get("unreachable", ())} - reached - down):
            if not any(n > 0 and _pair(s, d) == pair for (s, d, _), n in flight.items()):
                out.append(_link_line(line, pair, False))
                down.add(pair)
        out.append(line)
        if line["action"] == "RobotReceive" and not line.get("dup"):
            msg = line["msg"]
            key = (msg["src"], msg["dst"], _key(msg))
            if flight[key] > 0:
                flight[key] -= 1
        for name, copy in carried.items():
            flight[(copy["src"], copy["dst"], name)] += 1
    return out


def write_trace(path: Path, head: Line, lines: list[Line]) -> None:
    """Write the header and the annotated lines with their link changes (`with_links`),
    one JSON object a line, keys sorted. The header's ``untraversable`` are the tasks
    some robot found unachievable, ``link_changes`` the number of link lines."""
    found = {line["task"] for line in lines if line["action"] == "RobotFindUnachievable"}
    body = with_links(annotate(lines))
    changes = sum(1 for line in body if line["action"] == LINK_ACTION)
    head = {**head, "untraversable": sorted(found), "link_changes": changes}
    with open(path, "w", encoding="utf-8") as out:
        for record in [head, *body]:
            out.write(json.dumps(record, sort_keys=True, separators=(",", ":")) + "\n")


class TraceError(ValueError):
    """A trace file that is not a trace of this format."""


def read_trace(path: Path) -> tuple[Line, list[Line]]:
    """The header and the lines of a trace file, or a TraceError naming what is wrong."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise TraceError(f"{path}: cannot read: {error.strerror}") from None
    records: list[Line] = []
    for number, raw in enumerate(text.splitlines(), 1):
        try:
            record = json.loads(raw)
        except json.JSONDecodeError as error:
            raise TraceError(f"{path}:{number}: not JSON: {error.msg}") from None
        if not isinstance(record, dict):
            raise TraceError(f"{path}:{number}: not a JSON object")
        records.append(record)
    if not records or records[0].get("format") != "demircf-trace":
        raise TraceError(f"{path}:1: no demircf-trace header (written by an older version?)")
    if records[0].get("version") != FORMAT_VERSION:
        raise TraceError(
            f"{path}:1: trace format version {records[0].get('version')!r}, "
            f"this version reads {FORMAT_VERSION}"
        )
    for number, record in enumerate(records[1:], 2):
        for name in ("robot", "action"):
            if not isinstance(record.get(name), str):
                raise TraceError(f"{path}:{number}: field {name!r} missing or not a string")
    return records[0], records[1:]


def table_problems(lines: Iterable[Line]) -> list[str]:
    """Why the FSM steps of trace lines are not runs of the generated tables (empty:
    they are): each taken step a row, each ignored step no row's guard, and each
    belief's steps chained from its initial state."""
    rows = {(str(r.from_), str(r.on), str(r.guard), str(r.to)) for r in TASK_TRANSITIONS}
    task_state: dict[tuple[str, str], str] = {}
    robot_state: dict[tuple[str, str], str] = {}
    problems: list[str] = []
    for number, line in enumerate(lines, 2):
        for s in line.get("steps", ()):
            key = (line["robot"], s["task"])
            if s["guard"] != NO_ROW and (s["from"], s["on"], s["guard"], s["to"]) not in rows:
                problems.append(f"line {number}: {s['from']} -{s['on']}-> {s['to']} is no row")
            if s["guard"] == NO_ROW and s["from"] != s["to"]:
                problems.append(f"line {number}: an ignored {s['on']} changed {s['from']}")
            previous = task_state.get(key, str(INITIAL_TASK_STATE))
            if s["from"] != previous:
                problems.append(f"line {number}: {key} was {previous}, not {s['from']}")
            task_state[key] = s["to"]
        for h in line.get("heard", ()):
            pair = (line["robot"], h["about"])
            row = ROBOT_TABLE.get((RobotState(h["from"]), RobotEvent(h["on"])))
            expected = h["from"] if row is None else str(row.to)
            if h["to"] != expected:
                problems.append(
                    f"line {number}: {h['from']} -{h['on']}-> {h['to']} is no robot row"
                )
            previous = robot_state.get(pair, str(INITIAL_ROBOT_STATE))
            if h["from"] != previous:
                problems.append(f"line {number}: {pair} was {previous}, not {h['from']}")
            robot_state[pair] = h["to"]
    return problems
