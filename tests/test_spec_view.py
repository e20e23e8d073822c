"""What makes `VIEW ModelView` (spec/MCDemircf.tla) a bisimulation that keeps every
predicate the checks read (spec/README.md, "Liveness on the quotient"): the spec reads a
robot's model of another robot only as failed-or-not, and the robot-model FSM moves
between those two classes the same way from every state of a class."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from generated import robot_fsm

SPEC = Path(__file__).resolve().parents[1] / "spec"
FAILED = robot_fsm.RobotState("failed")

# A read of rstate that sees only failed-or-not, or an update through RobotStep.
INDEX = r"\[(?:[^\[\]]|\[[^\]]*\])+\]"  # [x], also [P[x]]
QUOTIENT_READ = re.compile(rf'rstate{INDEX}{INDEX} (?:=|#) "failed"')
UPDATE = re.compile(rf"rstate' = \[rstate EXCEPT !{INDEX}{INDEX} = RobotStep\(@, ")


def uses_of_rstate(text: str) -> list[tuple[int, str]]:
    """Each line that mentions rstate outside a comment, with its number."""
    found = []
    for number, line in enumerate(text.splitlines(), 1):
        code = line.split("\\*", 1)[0]
        if "rstate" in code:
            found.append((number, code))
    return found


def reads_only_failed_or_not(code: str) -> bool:
    """The line reads rstate only as failed-or-not, or as a whole (declarations,
    UNCHANGED, the type invariant, Init, the update through RobotStep)."""
    rest = UPDATE.sub("", QUOTIENT_READ.sub("", code))
    return not re.search(r"rstate'?\s*\[", rest)


@pytest.mark.parametrize("module", ["Demircf.tla", "MCDemircf.tla"])
def test_the_protocol_reads_a_robot_model_only_as_failed_or_not(module: str) -> None:
    bad = [
        f"spec/{module}:{n}: {code.strip()}"
        for n, code in uses_of_rstate((SPEC / module).read_text())
        if not reads_only_failed_or_not(code)
    ]
    assert not bad, "reads of rstate beyond failed-or-not:\n" + "\n".join(bad)


def test_a_read_of_an_idle_or_executing_belief_would_be_seen() -> None:
    assert not reads_only_failed_or_not('    /\\ rstate[r][q] = "executing"')
    assert not reads_only_failed_or_not("    /\\ rstate'[r][q] # rstate[r][q]")
    assert reads_only_failed_or_not('    /\\ rstate[r][q] # "failed" /\\ alive[q]')


def test_the_robot_fsm_moves_between_failed_and_not_failed_alike_from_every_state() -> None:
    for event in robot_fsm.RobotEvent:
        for failed in (True, False):
            sources = [s for s in robot_fsm.RobotState if (s == FAILED) == failed]
            targets = {robot_fsm.step(s, event).state == FAILED for s in sources}
            assert len(targets) == 1, (event, failed, targets)
