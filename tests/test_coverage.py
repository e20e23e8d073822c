"""`demircf coverage`: spec actions and task-table rows counted over recorded runs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from demircf.cli.main import main
from demircf.harness.sandbox import Schedule, run
from demircf.runtime.trace import read_trace
from demircf.verify.trace_coverage import UNEXERCISABLE, measure, row_keys, spec_actions

SPEC = Path(__file__).parent.parent / "spec" / "Demircf.tla"
CORPUS = Path(__file__).parent / "corpus"


def test_the_spec_actions_are_read_off_the_action_comments() -> None:
    actions = spec_actions(SPEC)
    assert len(actions) == len(set(actions)) >= 18
    assert {"RobotReceive", "RobotCloseAuction", "NetworkDropMessage", "RobotCrash"} <= set(actions)


def test_a_trace_counts_its_actions_and_the_rows_it_took(tmp_path: Path) -> None:
    trace = tmp_path / "trace.jsonl"
    run(Schedule.load(CORPUS / "join_swap_unsynced.json"), trace=trace)
    cover = measure([read_trace(trace)[1]])
    assert cover.actions["RobotSelectTask"] >= 1 and cover.actions["RobotReceive"] > 1
    swap = ("self_inexec", "RecvJoinRequest", "JoinerCheaper", "self_inexec_wait_sync")
    assert swap in row_keys() and cover.rows[swap] >= 1
    assert set(cover.rows) <= set(row_keys())


def test_coverage_command(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "cov"
    assert main(["coverage", "--campaign", "4", "--guided", "4", "--out", str(out), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["rows"]["total"] == len(row_keys())
    assert 0 < report["rows"]["hit"] < report["rows"]["total"]
    assert len(report["rows_never_hit"]) == report["rows"]["total"] - report["rows"]["hit"]
    assert main(["coverage", str(out / "campaign"), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["traces"] == 4
    assert main(["coverage"]) == 2
    assert main(["coverage", "--campaign", "-1"]) == 2


def test_the_unexercisable_rows_are_rows_of_the_table_with_a_reason() -> None:
    assert set(UNEXERCISABLE) <= set(row_keys())
    assert all(len(why) > 40 for why in UNEXERCISABLE.values())


def test_unexercisable_rows_are_listed_apart(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = tmp_path / "trace.jsonl"
    run(Schedule.load(CORPUS / "join_swap_unsynced.json"), trace=trace)
    assert main(["coverage", str(trace), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    apart = {tuple(r[:4]) for r in report["rows_unexercisable"]}
    assert apart == set(UNEXERCISABLE)
    assert apart <= {tuple(r) for r in report["rows_never_hit"]}
    assert main(["coverage", str(trace)]) == 0
    out = capsys.readouterr().out
    assert "row no real run can take: unachievable --RecvAchieved [Always]--> achieved" in out
    assert "row never taken: unachievable --RecvAchieved" not in out
