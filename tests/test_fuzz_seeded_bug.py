"""The fuzzer can fail: a seeded guard bug must be found and shrunk to a small schedule.

The bug ignores the cost when two robots execute the same task: a robot executing a
task keeps it against a rival's EXECUTING or a WARNING naming a cheaper holder
(RivalCheaper, HolderCheaper never hold). Parallel executions then never end
(spec `ParallelExecutionTransient`), which the healing phase reports.
"""

from __future__ import annotations

import json

from hypothesis import HealthCheck, find, settings
from hypothesis import strategies as st
from test_fuzz_protocol import schedules

from demircf.harness.sandbox import SandboxSetup, Schedule, TaskDef, run
from demircf.runtime.agent import RobotAgent
from demircf.runtime.guards import Guards
from demircf.runtime.messages import Message


class CostBlindGuards(Guards):
    """Guards that ignore the rival's cost while executing (the seeded bug)."""

    def rival_cheaper(self) -> bool:
        return False

    def rival_costlier(self) -> bool:
        return not self.teammate()

    def holder_cheaper(self) -> bool:
        return False

    def holder_costlier(self) -> bool:
        return True


class CostBlindAgent(RobotAgent):
    """A robot whose guards carry the seeded bug."""

    def guards(self, task: int, sender: str, msg: Message | None) -> Guards:
        return CostBlindGuards(self, task, sender, msg)


PAIR = SandboxSetup(
    robots={"R1": ("A",), "R2": ("A",)},
    tasks=(TaskDef(0, ("A",), 1),),
    costs={"R1": {0: 1}, "R2": {0: 2}},
    work=12,
)
"""Two robots able to do one long task: where parallel execution can show."""


def fails_with_bug(schedule: Schedule) -> bool:
    """The bug shows: the schedule fails with the bug and passes without it."""
    buggy = run(schedule, agent=CostBlindAgent)
    return not buggy.ok and run(schedule).ok


def test_fuzzer_finds_the_seeded_bug(tmp_path) -> None:  # type: ignore[no-untyped-def]
    found = find(
        schedules(st.just(PAIR)),
        fails_with_bug,
        settings=settings(
            max_examples=2000, deadline=None, suppress_health_check=list(HealthCheck)
        ),
    )
    outcome = run(found, agent=CostBlindAgent)
    assert any("ParallelExecutionTransient" in v for v in outcome.violations), outcome.violations
    assert run(found).ok, "the schedule must pass without the bug"
    saved = tmp_path / "bug.json"
    found.save(saved)
    assert Schedule.load(saved) == found
    assert len(json.loads(saved.read_text())["steps"]) <= 4
