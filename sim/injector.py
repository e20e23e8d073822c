"""Fault injection into a run: the scheduled faults (§4.8) and the divers' weapons (§6.4).

At each tick the faults of `sim.faults` that fall due are applied to the run's state: a
robot crashes (fail-stop), is trapped, or arrives late, and the operator adds or releases
a task. A robot may also crash right after its k-th achieved task: at the next tick,
once the radio has delivered the copies due by then (the ACHIEVED of that task among
them), since a crash drops the copies still in flight from the robot. The schedule's fault
windows need no applying: the radio holds them (`sim.radio`). A hostile diver with a
weapon range damages the robots that come within it; each then needs a REPAIR task and
leaves the coalition it works in.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable
from typing import Any

from demircf.mission.model import RelInfo, Robot, Task
from demircf.planning.regions import REGION_TYPE
from generated.task_fsm import EXECUTION_TASK_STATES
from sim.controllers import ControlOutcome
from sim.faults import Arrive, Crash, OnlineTask, Trap
from sim.run_state import RunState


class FaultInjector:
    """Applies the fault schedule of `state`'s scenario and its divers' weapons to `state`;
    `join` brings a late robot into the run."""

    def __init__(self, state: RunState, join: Callable[[Robot], None]) -> None:
        self.state = state
        self._join = join
        self.achieved_by: Counter[str] = Counter()
        self._finishing: dict[str, float | None] = {}
        """Robots due to crash after their last task: when their copies will have arrived."""
        self.damaged: set[str] = set()
        self.shots: Counter[str] = Counter()

    def apply_due(self) -> None:
        """Apply the scheduled faults due within the tick ending now."""
        state = self.state
        now, tick = state.now, state.scenario.tick
        due = [f for f in state.scenario.faults.faults if _at(f) is not None and _due(f, now, tick)]
        for fault in due:
            if isinstance(fault, Crash) and fault.robot in state.alive:
                self.crash(fault.robot, "time")
            elif isinstance(fault, Trap) and fault.robot in state.alive:
                state.world.trap(fault.robot, fault.at + fault.duration)
                self.mark("trap", fault.robot, until=fault.at + fault.duration)
            elif isinstance(fault, Arrive) and fault.robot not in state.agents:
                self._join(state.scenario.mission.robot(fault.robot))
                self.mark("arrive", fault.robot)
            elif isinstance(fault, OnlineTask):
                self.release(fault)

    def release(self, fault: OnlineTask) -> None:
        """The operator adds a task (§4.2): a withheld one of the mission, or a new one."""
        state = self.state
        if fault.task is not None:
            task = state.specs[fault.task]
        else:
            task = Task(state.new_id(), fault.type, relinfo=RelInfo(location=fault.location))
            state.specs[task.id] = task
        state.released.add(task.id)
        for robot in state.alive:
            state.tell(robot, task)
        mark = {"kind": "task", "t": state.now, "task": task.id, "type": task.type}
        state.marks.append(mark)
        state.log({"ev": "fault", **mark})

    def threats(self) -> None:
        """A diver's weapon damages the robots within its range; each needs repair at the
        ship and, until repaired, keeps no coalition commitment (§6.4): it gives up a
        multi-robot task it works on, and its cost of any task but its repair is large."""
        state = self.state
        gone = state.sensing.gone if state.sensing else set()
        for diver in state.scenario.divers:
            if diver.weapon_range is None or diver.id in gone:
                continue
            there = state.world.position(diver.id)
            for robot in sorted(state.alive - self.damaged):
                spent = self.shots[diver.id] == diver.shots
                near = math.dist(state.world.position(robot), there) <= diver.weapon_range
                if not spent and near:
                    self.shots[diver.id] += 1
                    self.damaged.add(robot)
                    home = state.scenario.mission.robot(robot).start
                    info = RelInfo(location=home, object=robot)
                    state.tell(robot, Task(state.new_id(), "REPAIR", relinfo=info))
                    self.mark("damage", robot, by=diver.id)
                    state.repairing.add(robot)

    def withdraw_damaged(self) -> None:
        """Every live robot awaiting repair withdraws from its coalition (`withdraw`)."""
        for name in sorted(self.state.alive & self.state.repairing):
            self.withdraw(name)

    def withdraw(self, robot: str) -> None:
        """A damaged `robot` leaves the coalition of the multi-robot task it works on
        (spec `RobotAbandonTask`), at once and whenever an auction it bid in puts it in
        one before its repair; the others form it anew and split the rest (§6.4)."""
        state = self.state
        agent = state.agents[robot]
        task = agent.current()
        working = task is not None and agent.state(task) in EXECUTION_TASK_STATES
        instance = agent.specs[task].type == REGION_TYPE if task is not None else False
        if task is None or not working or (agent.reqno(task) == 1 and not instance):
            return
        state.jobs.pop(robot, None)
        state.log({"ev": "abandon", "robot": robot, "task": task, "reason": "damaged"})
        state.send(robot, agent.abandon_task(state.now, task))

    def count_achieved(self, robot: str) -> None:
        """`robot` achieved one more task: it crashes once its copies have arrived if the
        schedule says so after it (`crash_finished`)."""
        self.achieved_by[robot] += 1
        for fault in self.state.scenario.faults.of(Crash):
            if fault.robot == robot and fault.after_tasks == self.achieved_by[robot]:
                self._finishing[robot] = None

    def crash_finished(self) -> None:
        """Crash the robots whose scheduled last task is achieved, once the copies they had
        sent by then have arrived and been handled (spec `RobotCrash` empties the links of
        a crashed robot, so an ACHIEVED still in flight would be lost). Called at the end
        of a tick, after the agents handled what the radio delivered."""
        state = self.state
        for robot, until in list(self._finishing.items()):
            if until is None:
                until = self._finishing[robot] = state.radio.in_flight_until(robot) or state.now
            if state.now >= until:
                del self._finishing[robot]
                if robot in state.alive:
                    self.crash(robot, f"after task {self.achieved_by[robot]}")

    def crash(self, robot: str, why: str) -> None:
        """`robot` fails (fail-stop): its body stops, its radio is off, its job is gone."""
        state = self.state
        state.world.robot_crash(robot)
        state.radio.detach(robot)
        state.alive.discard(robot)
        state.positions_stale()
        state.recorder.crash(robot, state.now)
        job = state.jobs.pop(robot, None)
        executing = job.task if job and job.outcome is ControlOutcome.RUNNING else None
        self.mark("crash", robot, why=why, executing=executing)

    def mark(self, kind: str, robot: str, **extra: Any) -> None:
        """Record an applied fault where `robot` is now, for the summary and the picture."""
        state = self.state
        x, y = state.world.position(robot)
        mark = {"kind": kind, "robot": robot, "t": state.now, "at": [round(x, 4), round(y, 4)]}
        state.marks.append({**mark, **extra})
        state.log({"ev": "fault", **mark, **extra})


def _at(fault: object) -> float | None:
    return getattr(fault, "at", None)


def _due(fault: object, now: float, tick: float) -> bool:
    at = _at(fault)
    return at is not None and now - tick < at <= now
