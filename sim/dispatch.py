"""Controller dispatch: each robot executing a task drives its controller in the world.

Each tick, every live robot whose agent executes a task (task state self_inexec) gets
the controller of that task (`sim.tasks`, a survey region's or a split search's), which
then runs for the tick's physics steps; a controller's outcome settles the robot's job,
and a task is achieved in the ground truth when a controller meets its goal.
"""

from __future__ import annotations

import contextlib

from demircf.mission.model import Task
from demircf.planning.regions import REGION_TYPE
from generated.task_fsm import TaskState
from sim.controllers import Controller, ControlOutcome, GoTo
from sim.mcm import WAYPOINT_TYPE
from sim.run_state import Job, RunState
from sim.tasks import controller_for


def step_controllers(state: RunState, steps: int) -> None:
    """Give each live robot its controller, then run the controllers, the crawlers' local
    searches and the world for `steps` physics steps."""
    for name in sorted(state.alive):
        _assign(state, name)
    local, searching = state.local, _searching(state)
    for name in sorted(state.alive):
        _meet(state, name, searching)
    for _ in range(steps):
        for name, job in sorted(state.jobs.items()):
            if job.outcome is not ControlOutcome.RUNNING:
                continue
            status = job.controller.step(state.world)
            if status.outcome is not ControlOutcome.RUNNING:
                job.outcome, job.reason = status.outcome, status.reason
                _settle(state, name, job)
        for job in state.meetings.values():
            if job.outcome is ControlOutcome.RUNNING:
                status = job.controller.step(state.world)
                job.outcome, job.reason = status.outcome, status.reason
        if local is not None:
            for name in searching:
                local.step(name)
        state.world.step()


def _meet(state: RunState, name: str, searching: list[str]) -> None:
    """Drive a robot with no task to execute to the location of the multi-robot task it
    goes to meet its partners at (`RobotAgent.rendezvous`, spec `NearAfter`: coalitions
    that meet, beyond the thesis); it stays there once arrived."""
    task = state.agents[name].rendezvous
    if task is None or name in state.jobs or name in searching:
        if state.meetings.pop(name, None) is not None:
            state.log({"ev": "meet", "robot": name, "status": "stop"})
        return
    held = state.meetings.get(name)
    if held is not None and held.task == task:
        return
    point = _meeting_point(state, task)
    if point is None:
        state.meetings.pop(name, None)
        return
    radius = state.world.robots[name].radius
    tolerance = 4.0 * radius
    info = state.specs[task].relinfo
    if info.object in state.world.boxes:
        tolerance += state.world.boxes[info.object].half_diagonal
    state.meetings[name] = Job(task, GoTo(name, point, tolerance=tolerance))
    state.log({"ev": "meet", "robot": name, "task": task, "status": "start"})


def _meeting_point(state: RunState, task: int) -> tuple[float, float] | None:
    """Where the partners of `task` will be: its object (box, item, diver) where it is
    now, else the task's location."""
    info = state.specs[task].relinfo
    if info.object is not None:
        with contextlib.suppress(KeyError):
            return state.world.position(info.object)
    return info.location


def _searching(state: RunState) -> list[str]:
    """The crawlers that search their small area or its rings this tick
    (`sim.mcm.LocalSearch`)."""
    if state.local is None:
        return []
    return [
        name
        for name in sorted(state.alive)
        if state.local.searching(name, state.agents[name], name in state.jobs, state.now)
    ]


def _assign(state: RunState, name: str) -> None:
    """Start, keep or drop the controller of the task the agent executes."""
    agent = state.agents[name]
    index = getattr(agent, "index", None)  # a RobotAgent's TaskIndex; a mirror has none
    if index is not None:
        executing = sorted(index.by_state[TaskState.SELF_INEXEC])
    else:
        executing = [t for t, b in sorted(agent.tasks.items()) if b.state is TaskState.SELF_INEXEC]
    job = state.jobs.get(name)
    if job is not None and job.task in executing:
        return
    state.jobs.pop(name, None)
    if not executing:
        return
    task = executing[0]
    team = sorted(agent.coal | {name}) if agent.reqno(task) > 1 else [name]
    rank = team.index(name)
    spec = agent.specs[task]
    _hand_over(state, name, spec)
    if state.search.handles(spec):
        controller: Controller = state.search.controller(name, agent, spec)
    elif spec.type == REGION_TYPE and state.survey is not None:
        controller = state.survey.controller(name, agent, spec)
    else:
        controller = controller_for(state.scenario, state.world, name, spec, rank, len(team))
    state.jobs[name] = Job(task, controller)
    state.log({"ev": "controller", "robot": name, "task": task, "status": "start"})


def _hand_over(state: RunState, name: str, task: Task) -> None:
    """Whoever holds the item `task` is about and is not carrying it somewhere now puts
    it down where it is, for `name` to pick up (a PICKUP by one robot, its DELIVER by
    another)."""
    item = state.world.items.get(task.relinfo.object or "")
    if item is None or item.carrier in (None, name):
        return
    job = state.jobs.get(item.carrier)
    carrying = job is not None and job.outcome is ControlOutcome.RUNNING
    if not (carrying and job and state.specs[job.task].relinfo.object == item.id):
        state.world.detach(item.carrier)


def _settle(state: RunState, name: str, job: Job) -> None:
    """Record how `name`'s controller came out; a met goal achieves the task (the ground
    truth), a reached ship repairs a damaged robot, a caught diver stops."""
    state.log(
        {
            "ev": "controller",
            "robot": name,
            "task": job.task,
            "status": str(job.outcome.value),
            "reason": job.reason,
        }
    )
    spec = state.specs[job.task]
    done = job.outcome is ControlOutcome.DONE
    if done and spec.type == "REPAIR" and spec.relinfo.object == name:
        state.repairing.discard(name)  # back at the ship, repaired
    if done and spec.type == WAYPOINT_TYPE:
        state.coverage.visit(name, job.task, state.now)
    if done and job.task not in state.truth:
        state.truth.add(job.task)
        state.achieved_at[job.task] = state.now
        # Who achieved it is who was working on it (spec `RobotAchieveTask`: the live
        # robots executing it), not the coalition as the finishing robot knows it: a
        # member of a coalition of three may know only its leader.
        working = {robot for robot, other in state.jobs.items() if other.task == job.task}
        state.achievers[job.task] = sorted(working | {name})
        caught = state.specs[job.task].relinfo.object
        if state.sensing is not None and caught in state.world.divers:
            state.sensing.neutralize(caught)
            state.world.divers[caught].speed = 0.0
    if job.reason == "unreachable":
        state.unreachable.add(job.task)
