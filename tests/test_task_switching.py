"""Task switching (thesis §4.4; spec `RobotTakeOverTask`): a free robot takes over a
single-robot task that a costlier robot executes, and the holder yields to its EXECUTING
(Table 4.4, RivalCheaper).

The runs are real agents in the fuzzing sandbox (`demircf.harness.sandbox`); the one where the
cheaper robot's bid is lost, so that the costlier one wins and executes, is checked
against the spec by TLC, and so is a mutant that takes tasks over from cheaper holders.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from demircf.harness.sandbox import Sandbox, SandboxSetup, TaskDef
from demircf.mission.model import MissionError
from demircf.runtime.agent import RobotAgent
from demircf.runtime.trace import TraceRecorder, header, write_trace
from demircf.verify.tracecheck import check_trace
from generated.message_types import MsgType
from generated.task_fsm import LocalTaskEvent, TaskState

S = TaskState
needs_tlc = pytest.mark.usefixtures("tlc")  # conftest.py: skips, or fails under CI=true


def scenario(switching: float | None, r2_cost: int = 1) -> SandboxSetup:
    """Model d of the spec: two robots, one task, R2 the cheaper unless told."""
    return SandboxSetup(
        robots={"R1": ("A",), "R2": ("A",)},
        tasks=(TaskDef(0, ("A",)),),
        costs={"R1": {0: 4}, "R2": {0: r2_cost}},
        work=50,
        task_switching=switching,
    )


def costlier_executes(box: Sandbox) -> None:
    """R1 announces the task, R2's bid is lost, R1 wins alone and starts; R2 hears its
    EXECUTING (spec model d_takeover's way to a takeover)."""
    box.apply(["select", 0, 0])
    (auction,) = box.inflight
    box.apply(["deliver", 0])
    assert auction.dst == "R2" and [m.type for m in box.inflight] == [MsgType.BID]
    box.apply(["drop", 0])
    for _ in range(40):
        box.apply(["advance", 1])
        box.apply(["tick", 0])
        if box.agents["R1"].state(0) is S.SELF_INEXEC:
            break
    assert box.agents["R1"].state(0) is S.SELF_INEXEC
    while box.inflight:
        box.apply(["deliver", 0])
    assert box.agents["R2"].state(0) is S.OTHERS_INEXEC and box.agents["R2"].owner(0) == "R1"


def test_the_cheaper_robot_takes_the_task_over_and_the_holder_yields() -> None:
    box = Sandbox(scenario(0.2))
    costlier_executes(box)
    box.apply(["tick", 1])
    r1, r2 = box.agents["R1"], box.agents["R2"]
    assert r2.state(0) is S.SELF_INEXEC and r2.owner(0) == "R2"
    assert {(m.type, m.dst, m.arg) for m in box.inflight if m.type is MsgType.EXECUTING} == {
        (MsgType.EXECUTING, "R1", frozenset({"R2"}))
    }
    while box.inflight:
        box.apply(["deliver", 0])
    assert r1.state(0) is S.OTHERS_INEXEC and r1.owner(0) == "R2"
    assert r2.state(0) is S.SELF_INEXEC
    for _ in range(60):
        box.apply(["advance", 1])
        for robot in (0, 1):
            box.apply(["tick", robot])
        while box.inflight:
            assert box.apply(["deliver", 0]) == []
    assert box.world.done == {0} and box.world.achievers[0] == {"R2"}
    # Once is enough: R2 never takes the task over a second time.
    assert r2._taken_over == {0}


@pytest.mark.parametrize(
    ("switching", "r2_cost"),
    [(None, 1), (0.2, 4 * 0.8 + 0.1), (0.0, 5)],
    ids=["switching off", "inside the margin", "costlier"],
)
def test_no_takeover_without_switching_or_a_cheap_enough_cost(
    switching: float | None, r2_cost: float
) -> None:
    box = Sandbox(scenario(switching, r2_cost))  # type: ignore[arg-type]
    costlier_executes(box)
    box.apply(["tick", 1])
    assert box.agents["R2"].state(0) is S.OTHERS_INEXEC
    assert not any(m.type is MsgType.EXECUTING for m in box.inflight)


def test_a_margin_outside_zero_to_one_is_refused() -> None:
    with pytest.raises(MissionError, match="task_switching"):
        scenario(1.0).mission()


class TakesFromCheaper(RobotAgent):
    """Takes a task over from any holder, cheaper or not."""

    def _take_over(self) -> None:
        for task, belief in self.tasks.items():
            if belief.state is S.OTHERS_INEXEC and self.free() and task not in self._taken_over:
                self._taken_over.add(task)
                with self._action("RobotTakeOverTask", task):
                    self._local(task, LocalTaskEvent.TAKE_OVER)


def takeover_trace(agent: type[RobotAgent], r2_cost: int, path: Path) -> None:
    sc = scenario(0.0, r2_cost)
    recorder = TraceRecorder()
    box = Sandbox(sc, agent=agent, recorder=recorder)
    costlier_executes(box)
    box.apply(["tick", 1])
    while box.inflight:
        box.apply(["deliver", 0])
    mission = sc.mission()
    write_trace(path, header(mission.robots, mission.tasks, mission.capabilities), recorder.lines)


@needs_tlc
def test_a_takeover_run_is_a_behaviour_of_the_spec(tmp_path: Path) -> None:
    path = tmp_path / "trace.jsonl"
    takeover_trace(RobotAgent, 1, path)
    result = check_trace(path)
    assert result.ok, result.describe()


@needs_tlc
def test_taking_over_from_a_cheaper_holder_is_rejected(tmp_path: Path) -> None:
    path = tmp_path / "trace.jsonl"
    takeover_trace(TakesFromCheaper, 5, path)
    result = check_trace(path)
    assert not result.ok and result.error is None, result.describe()
    assert result.record is not None and result.record["action"] == "RobotTakeOverTask"
