"""What the first fault campaign found, fixed: a stalled robot abandons its task (spec
RobotAbandonTask) and another takes it over; a goal under a crashed body is
unreachable; missions feasible only once robots arrive run with a warning; a run is
not complete while a task, release or arrival is still to come."""

from __future__ import annotations

from pathlib import Path

from demircf.mission.model import Mission, Robot, Task
from demircf.runtime.agent import RobotAgent, Timing
from demircf.runtime.trace import TraceRecorder
from generated.message_types import MsgType
from generated.task_fsm import LocalTaskEvent, TaskState
from sim.controllers import ControlOutcome, GoTo
from sim.outputs import Overrides, prepare
from sim.runner import run_scenario
from sim.world import World

SCENARIOS = Path(__file__).parent.parent / "scenarios"


def _run(name: str, *faults: str, seed: int = 1) -> dict:
    scenario = prepare(SCENARIOS / f"{name}.yaml", Overrides(faults=faults))
    result = run_scenario(scenario, seed)
    return {**result.summary, "trace": result.trace}


def test_abandon_makes_the_task_available_tells_everyone_and_backs_off() -> None:
    robots = [Robot(r, frozenset(), 1.0, (0.0, 0.0)) for r in ("R1", "R2", "R3")]
    mission = Mission([Task(0, "VISIT"), Task(1, "VISIT")], robots)
    agent = RobotAgent(robots[0], mission, lambda task: 1.0, Timing(holder_timeout=12.0))
    agent._local(0, LocalTaskEvent.DIRECT_EXECUTE)
    assert agent.state(0) is TaskState.SELF_INEXEC
    agent._flush()
    out = agent.abandon_task(5.0, 0)
    assert agent.state(0) is TaskState.AVAILABLE and agent.owner(0) is None
    assert {(m.type, m.dst) for m in out} == {
        (MsgType.CANCEL_EXEC, "R2"),
        (MsgType.CANCEL_EXEC, "R3"),
    }
    assert agent.shunned[0] == 17.0
    assert 0 not in agent.candidates() and 1 in agent.candidates()
    agent.now = 17.0
    assert 0 in agent.candidates()
    assert agent.abandon_task(18.0, 1) == [] and 1 not in agent.shunned  # not worked on


def test_an_abandon_of_a_task_not_worked_on_is_no_action() -> None:
    """Spec `RobotAbandonTask` is enabled only in ExecutionTaskStates: a robot whose
    controller fails on a task a partner's TERMINATE_COAL already ended (heard earlier
    in the same tick) takes no action, so its trace has no abandon line the spec could
    not match."""
    robots = [Robot(r, frozenset(), 1.0, (0.0, 0.0)) for r in ("R1", "R2")]
    mission = Mission([Task(0, "VISIT")], robots)
    agent = RobotAgent(robots[0], mission, lambda task: 1.0)
    recorder = TraceRecorder()
    agent.add_hook(recorder.hook("R1"))
    assert agent.state(0) is TaskState.AVAILABLE
    assert agent.abandon_task(1.0, 0) == []
    assert recorder.lines == []


def test_a_robot_trapped_on_its_way_gives_the_task_up_and_another_does_it() -> None:
    summary = _run("realrobot_s1", "trap:R1@5+30")
    assert summary["completed"] and summary["tasks_achieved"] == 6
    abandons = [r for r in summary["trace"] if r["ev"] == "abandon"]
    first = abandons[0]
    assert {r["robot"] for r in abandons} == {"R1"} and first["reason"] == "stalled"
    task = first["task"]
    cancels = [
        r
        for r in summary["trace"]
        if r["ev"] == "send" and r["type"] == "CANCEL_EXEC" and r["src"] == "R1"
    ]
    assert {r["task"] for r in cancels} == {r["task"] for r in abandons}
    assert "R1" not in summary["achievers"][str(task)]  # another robot took it over


def test_a_goal_under_a_crashed_robot_is_unreachable_not_stalled() -> None:
    world = World(seed=0, size=(2.0, 2.0))
    for name, at in (("dead", (1.0, 1.0)), ("r", (0.3, 1.0))):
        world.add_robot(name, at, frozenset(), 0.035, 0.2, 0.5, mass=1.0)
    world.robot_crash("dead")
    go = GoTo("r", (1.0, 1.0))
    status = go.step(world)
    while status.outcome is ControlOutcome.RUNNING and world.time < 60.0:
        world.step()
        status = go.step(world)
    assert status.outcome is ControlOutcome.FAILED and status.reason == "unreachable"


def test_a_mission_feasible_once_a_robot_arrives_runs_with_a_warning() -> None:
    summary = _run("heavy_box", "arrive:R2@10")
    assert summary["completed"] and summary["sim_time_s"] > 10
    (warning,) = summary["warnings"]
    assert "task 0 needs 2 robot(s) with BUMPER; 1 present" in warning and "R2" in warning


def test_no_completion_before_a_release_or_an_online_task_is_due() -> None:
    released = _run("heavy_box", "task:0@10")
    assert released["completed"] and released["tasks_achieved"] == 1
    assert released["sim_time_s"] > 10
    online = _run("mtrp_3x10", "task:VISIT@200:2.5,2.5")
    assert online["completed"] and online["tasks_total"] == 11 and online["tasks_achieved"] == 11
    assert online["sim_time_s"] > 200


def test_completion_waits_for_a_late_arrival_too() -> None:
    summary = _run("realrobot_s1", "arrive:R3@120")
    assert summary["completed"] and summary["sim_time_s"] >= 120
