"""How a run ended: the summary's ``outcome`` and the one line `demircf run` prints.

A run ends ``completed`` (every released task achieved and so believed by some live
robot and every live robot the radio joins to it; ``out_of_range`` lists the beliefs of
robots out of range of every robot that knows, which no copy can reach),
``settled with unachievable tasks`` (the same, some tasks found unachievable,
each with why), or at its ``time limit``: then the outcome lists, for every task the
live robots do not all believe settled, each robot that does not, its belief (the
task-model state of Table 4.3, the holder, the armed timer) and what it still waits
for, and why the run could not complete otherwise (nothing achieved, no live robot, a
fault still to come).
"""

from __future__ import annotations

from typing import Any

from demircf.planning.regions import REGION_TYPE
from generated.task_fsm import TaskState
from sim.faults import Arrive, OnlineTask
from sim.run_state import RunState

COMPLETED = "completed"
SETTLED = "settled with unachievable tasks"
TIME_LIMIT = "time limit"

SHOWN = 3
"""How many disagreements the one-line outcome names before "and N more"."""


def outcome(state: RunState, completed: bool) -> dict[str, Any]:
    """The outcome of the run `state` ended; `completed` as the runner found it."""
    given_up = sorted(
        t for t in state.released if t not in state.truth and _believed_unachievable(state, t)
    )
    given_up = sorted(set(given_up) | (state.unreachable - state.truth))
    if completed:
        ended: dict[str, Any] = {"status": COMPLETED if not given_up else SETTLED, "at": state.now}
        if given_up:
            ended["unachievable"] = [
                {"task": t, "type": state.specs[t].type, "why": _why(state, t)} for t in given_up
            ]
        untold = [
            {"robot": row["robot"], "task": row["task"], "state": row["state"]}
            for row in _unsettled(state)
        ]
        if untold:
            ended["out_of_range"] = untold
        return ended
    found: dict[str, Any] = {"status": TIME_LIMIT, "at": state.now}
    reasons = _blockers(state)
    if reasons:
        found["because"] = reasons
    found["unsettled"] = _unsettled(state)
    if given_up:
        found["unachievable"] = [{"task": t, "why": _why(state, t)} for t in given_up]
    return found


def outcome_line(summary: dict[str, Any]) -> str:
    """The outcome as one line: what ended the run, and why when it did not complete."""
    done = summary["outcome"]
    tasks = f"{summary['tasks_achieved']}/{summary['tasks_total']} tasks achieved"
    head = f"{done['status']} at {done['at']:.1f} s, {tasks}"
    if done["status"] in (COMPLETED, SETTLED):
        if done["status"] == SETTLED:
            named = "; ".join(f"task {u['task']}: {u['why']}" for u in done["unachievable"])
            head = f"{head}; unachievable: {named}"
        untold = done.get("out_of_range", [])
        if untold:
            robots = sorted({row["robot"] for row in untold})
            head += (
                f"; not told, out of range of every robot that knows: {', '.join(robots)}"
                f" ({len(untold)} belief(s) in summary.json)"
            )
        return head
    parts = list(done.get("because", []))
    rows = done["unsettled"]
    for row in rows[:SHOWN]:
        parts.append(
            f"{row['robot']} holds task {row['task']} {row['state']}, waiting for "
            f"{row['waits_for']}"
        )
    if len(rows) > SHOWN:
        parts.append(f"and {len(rows) - SHOWN} more unsettled belief(s) in summary.json")
    return f"{head}; " + "; ".join(parts) if parts else head


def _believed_unachievable(state: RunState, task: int) -> bool:
    beliefs = [state.agents[r].tasks.get(task) for r in state.alive]
    return any(b is not None and b.state is TaskState.UNACHIEVABLE for b in beliefs)


def _why(state: RunState, task: int) -> str:
    """Why `task` was given up: who found its goal unreachable, or the predecessor."""
    for record in state.trace:
        failed = record.get("ev") == "controller" and record.get("reason") == "unreachable"
        if failed and record.get("task") == task:
            return f"{record['robot']} found its goal unreachable at {record['t']:.1f} s"
    for dep in state.specs[task].deplist:
        if dep.task in state.unreachable or _believed_unachievable(state, dep.task):
            return f"it depends on task {dep.task}, which is unachievable"
    believers = [
        r
        for r in sorted(state.alive)
        if (b := state.agents[r].tasks.get(task)) is not None and b.state is TaskState.UNACHIEVABLE
    ]
    return f"believed unachievable by {', '.join(believers) or 'no live robot'}"


def _blockers(state: RunState) -> list[str]:
    """What kept the run from completing whatever the robots believe."""
    found = []
    if not state.alive:
        found.append("no robot is alive")
    if not state.truth:
        found.append("no task was achieved")
    faults = state.scenario.faults
    coming = [f for f in faults.of(OnlineTask) + faults.of(Arrive) if f.at > state.now]
    if coming:
        found.append(f"{len(coming)} online task(s) or arrival(s) were still to come")
    return found


def _unsettled(state: RunState) -> list[dict[str, Any]]:
    """Each live robot's belief about each task it does not believe settled."""
    rows = []
    alive = sorted(state.alive)
    for task in sorted(state.released):
        if state.survey is not None and state.specs[task].type == REGION_TYPE:
            uuvs = state.alive & set(state.survey.uuvs)
            if all(task not in state.agents[r].tasks for r in uuvs):
                continue  # a region no live UUV knows is no task of the team's
        settled = [r for r in alive if state.believes_settled(r, task)]
        for robot in alive:
            if robot in settled:
                continue
            row = _belief(state, robot, task)
            row["settled_by"] = settled
            doubters = [r for r in settled if robot in state.agents[r].failed()]
            if doubters:
                row["believed_failed_by"] = doubters
            rows.append(row)
    return rows


def _belief(state: RunState, robot: str, task: int) -> dict[str, Any]:
    """`robot`'s belief about `task` and what it waits for."""
    agent = state.agents[robot]
    belief = agent.tasks.get(task)
    if belief is None:
        return {"robot": robot, "task": task, "state": "unknown", "waits_for": "news of it"}
    row: dict[str, Any] = {"robot": robot, "task": task, "state": str(belief.state)}
    if belief.owner is not None:
        row["owner"] = belief.owner
    if belief.timer is not None:
        row["timer"] = str(belief.timer)
        row["timer_due"] = belief.expires
    row["waits_for"] = _waits_for(state, robot, task)
    return row


def _waits_for(state: RunState, robot: str, task: int) -> str:
    """What would move `robot`'s belief about `task` on (Table 4.3's transitions)."""
    agent = state.agents[robot]
    belief = agent.tasks[task]
    owner = belief.owner
    failed = agent.failed()
    if belief.state is TaskState.SELF_INEXEC:
        job = state.jobs.get(robot)
        doing = f"{job.outcome.value}" if job is not None and job.task == task else "no job"
        return f"its controller to achieve it ({doing})"
    if belief.state in (TaskState.OTHERS_INEXEC, TaskState.OTHERS_AUCTIONED) and owner:
        suspected = " (believed failed)" if owner in failed else ""
        return f"news from {owner}{suspected}, the holder"
    if belief.timer is not None:
        return f"its {belief.timer} (due at {belief.expires:.1f} s)"
    if not agent.capable(task):
        capable = [r for r, b in agent.robots.items() if agent.specs[task].reqcap <= b.caps]
        alive = [r for r in capable if r not in failed]
        return f"an ACHIEVED from a capable robot ({', '.join(alive) or 'none believed alive'})"
    if not agent.deps_believed_achieved(task):
        return "its hard predecessors to be believed achieved"
    current = agent.current()
    if current is not None and current != task:
        return f"the end of its own task {current}"
    if agent.reqno(task) > 1:
        return f"{agent.reqno(task) - 1} partner(s) for a coalition"
    left = agent.capacity_left()
    need = agent.specs[task].relinfo.reqcs or 0.0
    if left is not None and need > left:
        return f"capacity it no longer has (reqcs {need:g}, {left:g} left; Algorithm 8)"
    return "its turn to auction it"
