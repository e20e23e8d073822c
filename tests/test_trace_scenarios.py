"""Every CI scenario (seed 1), a few fault-injected runs and the fuzz corpus (in
test_trace_check.py) are behaviours of the spec: check-trace validates their traces."""

from __future__ import annotations

from pathlib import Path

import pytest

from demircf.verify.tracecheck import CheckResult, check_trace
from sim.catalogue import SCENARIO_FOLDER, TRACE_SCENARIOS
from sim.outputs import Overrides, prepare, run_to

pytestmark = pytest.mark.usefixtures("tlc")  # conftest.py: skips, or fails under CI=true

FAULTED = [
    ("reference", 2, Overrides(loss=0.3)),
    ("realrobot_s1", 2, Overrides(faults=("crash:R2@5", "loss:0.5@0-10"), robots=4)),
    ("mtrp_3x10", 3, Overrides(faults=("partition:R1|R2,R3@5-25",))),
    ("heavy_box", 1, Overrides(faults=("blackout:R1@3-9",))),
]
"""Runs with losses, a crash on top of losses, a partition and a blackout."""


def assert_one_behaviour(result: CheckResult) -> None:
    """TLC's search did not branch: each line is one matched state and at most one
    state of dropped copies (TraceDemircf's MatchLine, DropLost), so that validation
    time grows with the trace, not with its interleavings of what no robot logs."""
    assert result.distinct <= 2 * result.lines + 1, (
        f"{result.distinct} distinct states for {result.lines} lines: the search branches"
    )


@pytest.mark.parametrize("name", TRACE_SCENARIOS)
def test_ci_scenario_trace_is_a_behaviour_of_the_spec(name: str, tmp_path: Path) -> None:
    run_to(prepare(SCENARIO_FOLDER / f"{name}.yaml", Overrides()), 1, tmp_path, render=False)
    result = check_trace(tmp_path / "trace.jsonl")
    assert result.ok, result.describe()
    assert_one_behaviour(result)


@pytest.mark.parametrize(
    ("name", "seed", "overrides"), FAULTED, ids=[f"{n}-{s}" for n, s, _ in FAULTED]
)
def test_fault_injected_trace_is_a_behaviour_of_the_spec(
    name: str, seed: int, overrides: Overrides, tmp_path: Path
) -> None:
    run_to(prepare(SCENARIO_FOLDER / f"{name}.yaml", overrides), seed, tmp_path, render=False)
    result = check_trace(tmp_path / "trace.jsonl")
    assert result.ok, result.describe()
    assert_one_behaviour(result)


@pytest.mark.parametrize("name", ["reference", "pickup_delivery"])
def test_a_run_with_task_switching_is_a_behaviour_of_the_spec(name: str, tmp_path: Path) -> None:
    """Task switching (§4.4) in the simulator: at seed 1 a robot takes a task over on
    each of these, and the holder yields to it, as `RobotTakeOverTask` says. Under DPTSS
    over the simulator's costs (`bid: dptss`; the reference's default insertion plan
    leaves no robot a cheaper way to a target another drives to, so none switches)."""
    overrides = Overrides(task_switching=0.2, bid="dptss")
    scenario = prepare(SCENARIO_FOLDER / f"{name}.yaml", overrides)
    result = run_to(scenario, 1, tmp_path, render=False)
    assert result.summary["completed"]
    assert any(line["action"] == "RobotTakeOverTask" for line in result.lines)
    checked = check_trace(tmp_path / "trace.jsonl")
    assert checked.ok, checked.describe()
    assert_one_behaviour(checked)
