"""Regression schedules of tests/corpus/ (JSON, as `demircf replay` reads them).

Each must pass on the real agents with the known spec defects waived; the join-swap
schedule must also still show the spec defect it documents (KNOWN_SPEC_DEFECTS), so this
test flips when the spec is fixed.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from demircf.cli import main
from demircf.schedule import Schedule, run

CORPUS = sorted((Path(__file__).parent / "corpus").glob("*.json"))


@pytest.mark.parametrize("path", CORPUS, ids=[p.stem for p in CORPUS])
def test_corpus_schedule_passes(path: Path) -> None:
    outcome = run(Schedule.load(path), waive_known=True)
    assert outcome.ok, outcome.violations


def test_join_swap_shows_the_spec_defect() -> None:
    outcome = run(Schedule.load(Path(__file__).parent / "corpus" / "join_swap_unsynced.json"))
    assert outcome.violations == ["SyncBeforeJointExecution: R1 executes 2 unsynced ['R2']"]


def test_replay_command(capsys: pytest.CaptureFixture[str]) -> None:
    path = str(Path(__file__).parent / "corpus" / "join_swap_unsynced.json")
    assert main(["replay", path]) == 1
    assert "SyncBeforeJointExecution" in capsys.readouterr().out
    assert main(["replay", "--waive-known", path]) == 0
