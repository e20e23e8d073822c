"""Campaigns: drawing, feasibility by construction, each oracle failing when it should,
shrinking, replay files, the command, and the Ray engine."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

from generated.task_fsm import TaskState
from sim.fault_campaign import FaultCase, draw_cases, execute, feasibility, with_faults
from sim.oracles import Watch, judge
from sim.outputs import Overrides, prepare
from sim.pool import run_all
from sim.runner import Run
from sim.shrink import ddmin, shrink

SCENARIOS = Path(__file__).parent.parent / "scenarios"
S1 = str(SCENARIOS / "realrobot_s1.yaml")
HEAVY = str(SCENARIOS / "heavy_box.yaml")


def _feasibility(path: str, *faults: str) -> str:
    return feasibility(prepare(path, Overrides(faults=faults)))


def test_the_same_master_seed_draws_the_same_cases() -> None:
    first = draw_cases([S1, HEAVY], 20, 7, ["crash", "combo", "release"])
    assert first == draw_cases([S1, HEAVY], 20, 7, ["crash", "combo", "release"])
    assert first != draw_cases([S1, HEAVY], 20, 8, ["crash", "combo", "release"])
    assert {c.fault_class for c in first} == {"crash", "combo", "release"}
    assert {Path(c.scenario).stem for c in first} == {"realrobot_s1", "heavy_box"}


def test_feasibility_by_construction() -> None:
    assert _feasibility(S1, "crash:R1@10", "crash:R2#1") == "feasible"
    assert _feasibility(S1, "crash:R1@0", "crash:R2@0", "crash:R3@0") == "infeasible"
    assert _feasibility(HEAVY, "crash:R1@0") == "infeasible"
    # R1 may push the box before it fails: neither sure to succeed nor sure to fail.
    assert _feasibility(HEAVY, "crash:R1@20") == "unknown"
    assert _feasibility(HEAVY, "arrive:R2@10") == "feasible"


def test_crash_draws_leave_the_mission_covered_or_break_it_at_t0() -> None:
    for case in draw_cases([S1, HEAVY], 40, 3, ["crash"]):
        assert case.feasibility in {"feasible", "infeasible"}, case
        if case.feasibility == "infeasible":
            assert all(f.endswith("@0") for f in case.faults if f.startswith("crash:"))


def test_incomplete_and_false_completion_oracles() -> None:
    run = Run(prepare(S1, Overrides()), 1)
    watch = Watch(run)
    done = {"completed": True, "tasks_achieved": 6, "tasks_total": 6, "sim_time_s": 40.0}
    open_ = {**done, "completed": False, "tasks_achieved": 5}
    assert judge("feasible", done, [], watch) == []
    assert [f.oracle for f in judge("feasible", open_, [], watch)] == ["incomplete"]
    assert judge("infeasible", open_, [], watch) == []
    assert [f.oracle for f in judge("infeasible", done, [], watch)] == ["false_completion"]
    empty = {**done, "tasks_achieved": 0}
    assert [f.oracle for f in judge("unknown", empty, [], watch)] == ["false_completion"]


def test_the_safety_oracle_sees_a_belief_that_is_not_the_truth() -> None:
    run = Run(prepare(S1, Overrides()), 1)
    watch = Watch(run)
    watch(run)
    assert watch.violations == []
    run.agents["R1"].tasks[0].state = TaskState.ACHIEVED
    watch(run)
    assert any("BelievedAchievedIsDone: R1 believes 0 achieved" in v for v in watch.violations)
    summary = {"completed": True, "tasks_achieved": 6, "tasks_total": 6, "sim_time_s": 1.0}
    assert {f.oracle for f in judge("feasible", summary, [], watch)} == {"safety"}


def test_the_replay_oracle_sees_a_forged_transition() -> None:
    outcome = execute(FaultCase(0, S1, "trap", 1, ("trap:R1@5+30",)))
    assert outcome.completed and not outcome.findings
    result = Run(prepare(S1, Overrides(faults=("trap:R1@5+30",))), 1).run()
    forged = [
        {**line, "steps": [dict(st, to="achieved") for st in line["steps"]]}
        if line.get("steps")
        else line
        for line in result.lines
    ]
    watch = Watch(Run(prepare(S1, Overrides()), 1))
    assert "replay" in {f.oracle for f in judge("feasible", result.summary, forged, watch)}


def test_the_exception_oracle_catches_an_error_of_the_run(monkeypatch) -> None:
    def broken(self, progress=False):
        raise ZeroDivisionError("boom")

    monkeypatch.setattr(Run, "run", broken)
    outcome = execute(FaultCase(0, S1, "crash", 1))
    assert outcome.oracles() == ["exception"]
    assert "ZeroDivisionError: boom" in outcome.findings[0].detail


def test_the_nondeterminism_oracle_compares_the_traces_of_a_repeated_run(monkeypatch) -> None:
    case = FaultCase(0, S1, "crash", 1, ("crash:R2@5",), repeat=True)
    assert execute(case).findings == []
    digests = iter(["one", "two"])
    monkeypatch.setattr("sim.fault_campaign.digest", lambda trace: next(digests))
    assert execute(case).oracles() == ["nondeterminism"]
    assert [c.repeat for c in draw_cases([S1], 4, 1, ["trap"], repeat=2)] == [1, 1, 0, 0]


def test_ddmin_finds_a_one_minimal_failing_subset() -> None:
    calls = []

    def fails(items: list[str]) -> bool:
        calls.append(items)
        return {"b", "e"} <= set(items)

    assert ddmin(list("abcdefgh"), fails, 100) == ["b", "e"]
    assert ddmin(list("abcdefgh"), fails, 3) != ["b", "e"]  # the budget stops it early
    assert ddmin([], fails, 10) == []


def _short(tmp_path: Path, limit: float) -> str:
    """realrobot_s1 with a time limit a little over what it needs without faults."""
    text = (
        (SCENARIOS / "realrobot_s1.yaml")
        .read_text()
        .replace("time_limit: 400", f"time_limit: {limit}")
    )
    path = tmp_path / "short.yaml"
    path.write_text(text)
    return str(path)


def test_shrink_keeps_only_the_fault_that_makes_the_run_fail(tmp_path: Path) -> None:
    path = _short(tmp_path, 45)
    faults = ("partition:R1|R2,R3@100-110", "trap:R1@5+30", "loss:0.2@300-310")
    case = with_faults(FaultCase(0, path, "combo", 1), faults, None)
    failed = execute(case)
    assert failed.oracles() == ["incomplete"]
    small = shrink(case, failed, budget=30)
    assert small.case.faults == ("trap:R1@5+30",)
    assert small.outcome.oracles() == ["incomplete"] and 0 < small.runs <= 30


def test_campaign_command_writes_rows_table_and_replayable_failures(tmp_path: Path) -> None:
    path = _short(tmp_path, 45)
    out = tmp_path / "out"
    command = [
        sys.executable,
        "-m",
        "demircf",
        "campaign",
        path,
        "--runs",
        "4",
        "--master-seed",
        "5",
    ]
    done = subprocess.run(
        [*command, "--classes", "trap", "--out", str(out), "--shrink-budget", "8"],
        capture_output=True,
        text=True,
    )
    assert done.returncode in (0, 1), done.stderr
    rows = (out / "campaign.csv").read_text().splitlines()
    assert len(rows) == 5 and rows[0].startswith("index,scenario,fault_class")
    document = json.loads((out / "campaign.json").read_text())
    assert document["table"]["total"]["runs"] == 4
    assert "short" in done.stdout and "trap" in done.stdout
    failures = sorted((out / "failures").glob("*.json"))
    assert (done.returncode == 1) == bool(failures)
    for saved in failures:
        record = json.loads(saved.read_text())
        assert set(record["faults"]) <= set(record["original_faults"])
        again = ["run", "--faults-file", str(saved), "--no-render", "--out", str(tmp_path / "r")]
        replay = subprocess.run(
            [sys.executable, "-m", "demircf", *again],
            capture_output=True,
            text=True,
        )
        assert replay.returncode == 1, replay.stderr  # incomplete again
        summary = json.loads((tmp_path / "r" / "summary.json").read_text())
        assert summary["seed"] == record["seed"]


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--classes", "crash,meteor"], "unknown ['meteor']"),
        (["--runs", "0"], "--runs must be in 1..100000"),
        (["--address", "auto"], "--address needs --engine ray"),
        (["--out", f"{__file__}/out"], "cannot write there"),
    ],
)
def test_campaign_command_refuses_bad_options(extra: list[str], message: str) -> None:
    command = [sys.executable, "-m", "demircf", "campaign", S1, "--runs", "2", *extra]
    done = subprocess.run(command, capture_output=True, text=True)
    assert done.returncode == 2 and message in done.stderr
    assert "Traceback" not in done.stderr


def test_faults_file_errors_name_the_file_and_field(tmp_path: Path) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"scenario": S1, "seed": "x", "loss": None, "faults": []}))
    command = [sys.executable, "-m", "demircf", "run", "--faults-file", str(bad)]
    done = subprocess.run(command, capture_output=True, text=True)
    assert done.returncode == 2 and f"{bad}: field 'seed' is invalid" in done.stderr


@pytest.mark.skipif(importlib.util.find_spec("ray") is None, reason="ray is not installed")
def test_a_small_campaign_on_a_local_ray_gives_what_the_process_pool_gives() -> None:
    cases = draw_cases([S1, HEAVY], 4, 11, ["trap", "crash"])
    local = run_all(execute, cases, "process", jobs=2, progress=False)
    on_ray = run_all(execute, cases, "ray", jobs=2, progress=False)
    assert [o.row() | {"wall_time_s": 0} for o in on_ray] == [
        o.row() | {"wall_time_s": 0} for o in local
    ]
