"""A fault-free schedule achieves every task of a small mission (demircf.harness.sandbox)."""

from demircf.harness.sandbox import SandboxSetup, Schedule, TaskDef, run

SCENARIO = SandboxSetup(
    robots={"R1": ("A",), "R2": ("A",), "R3": ("A",)},
    tasks=(TaskDef(0, ("A",), 1), TaskDef(1, ("A",), 2, (0,)), TaskDef(2, ("A",), 1)),
    costs={"R1": {0: 3, 1: 5, 2: 7}, "R2": {0: 4, 1: 2, 2: 1}, "R3": {0: 1, 1: 9, 2: 6}},
)


def test_fault_free_run_achieves_everything() -> None:
    outcome = run(Schedule(SCENARIO, []))
    assert outcome.ok, outcome.violations
    assert outcome.sandbox.world.done == {0, 1, 2}


def test_json_round_trip() -> None:
    schedule = Schedule(SCENARIO, [["tick", 0], ["deliver", 2], ["suspect", 0, 1]])
    assert Schedule.from_json(schedule.to_json()) == schedule
