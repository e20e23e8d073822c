"""Warnings about a scenario that loads and runs but deserves a word (`demircf validate`,
`demircf run`, the summary's ``warnings``).

Each warning is a `Problem` at the field it is about, so that it reads
``FILE:LINE: FIELD.PATH: warning`` like the loader's errors (`sim.scenario`), and each
says what the run will do with the file as written.
"""

from __future__ import annotations

import math

from demircf.mission.located import line_of
from demircf.mission.model import FieldPath, Point, Problem, Task
from sim.bodies import GRAVITY, inside_convex
from sim.faults import Arrive, Crash, OnlineTask
from sim.scenario import Scenario


def lint(scenario: Scenario) -> list[Problem]:
    """Every warning about `scenario`, each at its line when the file gave one."""
    found = [
        *_idle(scenario),
        *_goals(scenario),
        *_late(scenario),
        *_after_the_limit(scenario),
        *_crashes(scenario),
        *_overlaps(scenario),
        *_push_forces(scenario),
    ]
    located = [Problem(p.path, p.message, line_of(p.path, scenario.lines)) for p in found]
    return sorted(located, key=lambda problem: problem.line or 0)


def scenario_warnings(scenario: Scenario) -> list[str]:
    """The warnings as ``FIELD.PATH: warning`` lines (the summary's ``warnings``)."""
    return [Problem(p.path, p.message).render() for p in lint(scenario)]


def _task_path(scenario: Scenario, task: Task, *rest: str) -> FieldPath:
    index = next(k for k, t in enumerate(scenario.mission.tasks) if t.id == task.id)
    return ("mission", "tasks", index, *rest)


def _idle(scenario: Scenario) -> list[Problem]:
    """A goto task with nothing to reach is achieved where its robot stands."""
    boxes = {box.id for box in scenario.boxes}
    return [
        Problem(
            _task_path(scenario, task, "relinfo"),
            f"task {task.id} ({task.type}) has no relinfo.location: the robot that "
            "executes it achieves it where it stands",
        )
        for task in scenario.mission.tasks
        if scenario.controller(task.type) == "goto"
        and task.relinfo.location is None
        and task.relinfo.object not in boxes
    ]


def _goals(scenario: Scenario) -> list[Problem]:
    """Goals no robot can reach: inside an obstacle, or nearer the world's walls than a
    robot's radius. The robot that tries finds the goal unreachable and the task
    becomes unachievable (§5.5.3). A push there is refused by the loader instead."""
    found = []
    radius = scenario.body("").radius
    width, height = scenario.size
    for task in scenario.mission.tasks:
        kind = scenario.controller(task.type)
        if kind == "push":
            continue
        info = task.relinfo
        goals = [("location", info.location)]
        if kind == "carry":
            goals.append(("destination", info.destination))
        for name, goal in goals:
            if goal is None:
                continue
            where = _blocked(scenario, goal, radius, width, height)
            if where:
                message = (
                    f"task {task.id} ({task.type}): its {name} {list(goal)} lies {where}: no "
                    "robot can reach it, so the first that tries finds the task unachievable"
                )
                found.append(Problem(_task_path(scenario, task, "relinfo", name), message))
    return found


def _blocked(scenario: Scenario, goal: Point, radius: float, width: float, height: float) -> str:
    """Where `goal` lies if no robot of `radius` can reach it, else ''."""
    for k, outline in enumerate(scenario.obstacles):
        if inside_convex(goal, outline):
            return f"inside world.obstacles[{k}]"
    x, y = goal
    if not (radius <= x <= width - radius and radius <= y <= height - radius):
        return f"outside the {width:g} x {height:g} world or on its wall"
    return ""


def _late(scenario: Scenario) -> list[Problem]:
    """Tasks the robots present at the start cannot do until late robots arrive
    (accepted: the mission becomes feasible then)."""
    late = scenario.late()
    if not late:
        return []
    arrivals = {f.robot: f.at for f in scenario.faults.of(Arrive)}
    start = [r for r in scenario.mission.robots if r.id not in late]
    found = []
    for task in scenario.mission.tasks:
        present = [r.id for r in start if r.suits(task)]
        if len(present) >= task.reqno:
            continue
        coming = sorted(
            (arrivals[r.id], r.id)
            for r in scenario.mission.robots
            if r.id in late and r.suits(task)
        )
        when = coming[task.reqno - len(present) - 1][0]
        message = (
            f"task {task.id} needs {task.reqno} robot(s) with "
            f"{', '.join(sorted(task.reqcap)) or 'no capabilities'}; {len(present)} present "
            f"at the start, so it can be done only from t = {when:g} s, when "
            f"{', '.join(r for _, r in coming)} arrive(s)"
        )
        found.append(Problem(_task_path(scenario, task, "reqno"), message))
    return found


def _after_the_limit(scenario: Scenario) -> list[Problem]:
    """Faults timed after the time limit: a task or an arrival still to come keeps the
    run from completing; any other never happens."""
    found = []
    limit = scenario.time_limit
    for index, fault in enumerate(scenario.faults.faults):
        at = getattr(fault, "at", None)
        if at is None or at <= limit:
            continue
        if isinstance(fault, OnlineTask | Arrive):
            what = "is still to come when the run stops, so it can never complete"
        else:
            what = "never happens"
        message = f"at {at:g} s, after the time limit of {limit:g} s: it {what}"
        found.append(Problem(("faults", index, "at"), message))
    return found


def _crashes(scenario: Scenario) -> list[Problem]:
    """Tasks that the scheduled crashes leave with fewer capable robots than they need:
    they can be done only before the crash, and the run cannot complete otherwise."""
    crashes: dict[str, str] = {}
    for fault in scenario.faults.of(Crash):
        when = (
            f"at {fault.at:g} s" if fault.at is not None else f"after {fault.after_tasks} task(s)"
        )
        crashes.setdefault(fault.robot, when)
    if not crashes:
        return []
    found = []
    for task in scenario.mission.tasks:
        capable = [r.id for r in scenario.mission.robots if r.suits(task)]
        left = [r for r in capable if r not in crashes]
        failing = [r for r in capable if r in crashes]
        if len(capable) < task.reqno or len(left) >= task.reqno or not failing:
            continue
        message = (
            f"task {task.id} needs {task.reqno} robot(s) with "
            f"{', '.join(sorted(task.reqcap)) or 'no capabilities'}, and the crashes of "
            f"{', '.join(f'{r} ({crashes[r]})' for r in failing)} leave {len(left)}: "
            "unless it is done before them the run cannot complete"
        )
        found.append(Problem(_task_path(scenario, task, "reqno"), message))
    return found


def _overlaps(scenario: Scenario) -> list[Problem]:
    """Robots that start on each other or on a box: the physics shoves them apart at
    the first step, the box too."""
    found = []
    robots = scenario.mission.robots
    for index, robot in enumerate(robots):
        path: FieldPath = ("mission", "robots", index, "start")
        mine = scenario.body(robot.id).radius
        for other in robots[:index]:
            apart = math.dist(robot.start, other.start)
            if apart < mine + scenario.body(other.id).radius:
                message = (
                    f"robot {robot.id} starts {apart:.3g} m from {other.id}, on its body: "
                    "the physics pushes them apart at the first step"
                )
                found.append(Problem(path, message))
        for box in scenario.boxes:
            (x, y), (w, h) = box.at, box.size
            dx = max(abs(robot.start[0] - x) - w / 2, 0.0)
            dy = max(abs(robot.start[1] - y) - h / 2, 0.0)
            if math.hypot(dx, dy) < mine:
                message = (
                    f"robot {robot.id} starts on box {box.id}: the physics shoves the "
                    "box away at the first step"
                )
                found.append(Problem(path, message))
    return found


def _push_forces(scenario: Scenario) -> list[Problem]:
    """A push whose box `reqno` robots cannot move (its ground friction `mu m g` is
    at least their motors' force together), or one robot fewer can (§7.3: a heavy box
    needs a coalition)."""
    found = []
    boxes = {box.id: box for box in scenario.boxes}
    for task in scenario.mission.tasks:
        box = boxes.get(task.relinfo.object or "")
        if scenario.controller(task.type) != "push" or box is None:
            continue
        forces = sorted(
            scenario.body(r.id).max_force for r in scenario.mission.robots if r.suits(task)
        )
        friction = box.mu * box.mass * GRAVITY
        weakest = sum(forces[: task.reqno])
        strongest = sum(forces[len(forces) - task.reqno + 1 :]) if task.reqno > 1 else 0.0
        if len(forces) >= task.reqno and friction >= weakest:
            message = (
                f"task {task.id}: box {box.id} is held by {friction:.3g} N of friction, and "
                f"{task.reqno} robot(s) push at most {weakest:.3g} N: they cannot move it"
            )
            found.append(Problem(_task_path(scenario, task, "reqno"), message))
        elif task.reqno > 1 and friction < strongest:
            message = (
                f"task {task.id}: box {box.id} is held by {friction:.3g} N of friction, "
                f"which {task.reqno - 1} robot(s) overcome ({strongest:.3g} N): it needs "
                f"no coalition of {task.reqno}"
            )
            found.append(Problem(_task_path(scenario, task, "reqno"), message))
    return found
