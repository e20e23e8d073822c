"""Reading TLC's and SANY's reports (demircf/verify/tlc.py), on outputs TLC printed.

The fixtures in fixtures/tlc/ are real TLC 1.8.0 outputs (from "Starting..." on): a toy
spec whose invariant, action property and temporal property fail or hold; model c
stopped by its time limit; model d with ``-coverage``.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from demircf.verify.jobs import prepare
from demircf.verify.manifest import load_jobs
from demircf.verify.spec_coverage import list_actions
from demircf.verify.tlc import parse_coverage, parse_output, run_sany, run_tlc
from demircf.verify.tracecheck import copy_spec
from generated import task_fsm

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = Path(__file__).parent / "fixtures" / "tlc"


def report(name: str, timed_out: bool = False):
    return parse_output((FIXTURES / name).read_text(), 1.0, timed_out)


def test_a_complete_run_is_exhaustive() -> None:
    res = report("toy_ok.txt")
    assert (res.status, res.violated, res.exhaustive) == ("ok", None, True)
    assert (res.generated, res.distinct, res.left, res.depth) == (6, 5, 0, 5)


def test_a_run_stopped_by_its_time_limit_is_not_exhaustive() -> None:
    """TLC prints "No error has been found" then too; the queue tells the difference."""
    text = (FIXTURES / "c_stopped_by_time_limit.txt").read_text()
    assert "No error has been found" in text
    res = parse_output(text, 9.0, False)
    assert res.status == "timeout" and not res.exhaustive
    assert (res.distinct, res.left, res.depth) == (13365, 4616, 15)


def test_a_killed_run_is_a_timeout() -> None:
    assert report("toy_ok.txt", timed_out=True).status == "timeout"


@pytest.mark.parametrize(
    ("fixture", "name"),
    [("toy_inv.txt", "Small"), ("toy_act.txt", "Monotone"), ("toy_temp.txt", "ReachesFour")],
)
def test_violations_are_named(fixture: str, name: str) -> None:
    res = report(fixture)
    assert (res.status, res.violated, res.exhaustive) == ("violation", name, False)


def test_an_unnamed_temporal_violation_and_a_deadlock() -> None:
    tail = "4 states generated, 4 distinct states found, 0 states left on queue.\n"
    unnamed = parse_output("Error: Temporal properties were violated.\n" + tail, 1.0, False)
    assert (unnamed.status, unnamed.violated) == ("violation", "temporal")
    dead = parse_output("Error: Deadlock reached.\n" + tail, 1.0, False)
    assert (dead.status, dead.violated) == ("violation", "deadlock")


def test_a_run_without_a_report_is_an_error() -> None:
    res = parse_output("Error: Parsing or semantic analysis failed.\n", 1.0, False)
    assert res.status == "error"
    assert res.error_lines(1) == ["Error: Parsing or semantic analysis failed."]


def test_coverage_lists_the_actions_only() -> None:
    """Variables, Init and the invariants are not actions."""
    cov = parse_coverage((FIXTURES / "d_coverage.txt").read_text())
    assert cov["RobotSelectTask"] == 344 and cov["RobotDirectExecute"] == 0
    assert not {"Init", "TypeOK", "tstate", "BelievedAchievedIsDone"} & cov.keys()
    # Disjuncts of Next that TLC names by their place, without the source at hand.
    assert {"Next@539:8", "Next@542:8"} <= cov.keys()
    assert len(cov) == 18


def test_coverage_names_a_disjunct_by_the_operator_it_applies(tmp_path: Path) -> None:
    lines = [""] * 545
    lines[538] = "    \\/ \\E r \\in Robots : \\E m \\in Heads(r) : RobotReceive(r, m)"
    lines[541] = "    \\/ \\E x, d \\in Robots : \\E i \\in DOMAIN net[x][d] :"
    lines[542] = "         \\E m \\in net[x][d][i] : NetworkDropMessage(m, i)"
    (tmp_path / "Demircf.tla").write_text("\n".join(lines))
    cov = parse_coverage((FIXTURES / "d_coverage.txt").read_text(), tmp_path)
    assert cov["RobotReceive"] == 19543 and cov["NetworkDropMessage"] == 0


def test_coverage_marks_are_read() -> None:
    text = '"DEMIRCF_ROW available/Select/Always"\n"DEMIRCF_ACTION RobotCrash"\n'
    text += '"DEMIRCF_TABLE_ROW available/Select/Always"\n"DEMIRCF_TABLE_ROW x/y/z"\n'
    res = parse_output(text, 1.0, False)
    assert res.rows == {"available/Select/Always"} and res.actions == {"RobotCrash"}
    assert res.table == {"available/Select/Always", "x/y/z"}


@pytest.mark.parametrize("module", sorted(p.name for p in (ROOT / "spec").glob("*.tla")))
def test_sany_parses_every_module_of_the_spec(tlc: Path, module: str, tmp_path: Path) -> None:
    copy_spec(tmp_path, ROOT / "spec")
    assert run_sany(tmp_path / module) == []


TOY = """---- MODULE Toy ----
EXTENDS Naturals
VARIABLE x
Init == x = 0
Next == x < 2 /\\ x' = x + 1
====
"""


def test_tlc_and_sany_leave_no_scratch_in_the_system_temp_folder(
    tlc: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # The JVM's temp folder stands in for the system's: TLC and SANY unpack the standard
    # modules into a folder there (Naturals) and, unless told otherwise, leave it behind.
    system_temp = tmp_path / "system-temp"
    system_temp.mkdir()
    monkeypatch.setenv("JAVA_TOOL_OPTIONS", f"-Djava.io.tmpdir={system_temp}")
    spec = tmp_path / "spec"
    spec.mkdir()
    (spec / "Toy.tla").write_text(TOY)
    (spec / "Toy.cfg").write_text("INIT Init\nNEXT Next\nCHECK_DEADLOCK FALSE\n")
    assert run_tlc(spec / "Toy.tla", spec / "Toy.cfg", workers="1", timeout=60).exhaustive
    assert run_sany(spec / "Toy.tla") == []
    assert list(system_temp.iterdir()) == []


@pytest.mark.parametrize(
    ("broken", "shift", "says"),
    [
        ("BrokenRole == UndefinedOperator(1)", 1, "Unknown operator"),
        ("(* a comment that never closes", 1, "open comment"),
        ("BrokenRole == (1 +", 2, "Encountered"),
        # a bullet one column left of its list's: SANY reads it as an infix /\\
        ("BrokenRole == /\\ TRUE\n             /\\ FALSE \\/ TRUE", 2, "Precedence conflict"),
    ],
)
def test_sany_errors_name_the_file_and_line(
    tlc: Path, tmp_path: Path, broken: str, shift: int, says: str
) -> None:
    """A semantic, a lexical and two parse errors in a module Demircf.tla extends."""
    for f in (ROOT / "spec").glob("*.tla"):
        shutil.copy(f, tmp_path / f.name)
    roles = tmp_path / "DemircfRoles.tla"
    lines = roles.read_text().splitlines()
    at = max(i for i, x in enumerate(lines) if x.startswith("===="))
    lines.insert(at, broken)
    roles.write_text("\n".join(lines) + "\n")
    errors = run_sany(tmp_path / "Demircf.tla")
    assert len(errors) == 1, errors
    assert errors[0].startswith(f"DemircfRoles.tla:{at + shift}: ") and says in errors[0]


@pytest.mark.modelcheck
def test_the_coverage_marks_agree_with_tlc_coverage_on_the_smallest_model(
    tlc: Path, tmp_path: Path
) -> None:
    """The actions the instrumented copy records as taken are exactly those TLC's own
    ``-coverage`` counts as enabled, and every recorded row is a row of the table."""
    manifest = json.loads((ROOT / "spec" / "manifest.json").read_text())
    pinned = [m for m in manifest["models"] if "distinct_states" in m]
    model = min(pinned, key=lambda m: m["distinct_states"])
    job = next(j for j in load_jobs(manifest) if j.kind == "model" and j.name == model["name"])
    actions = list_actions(ROOT / "spec", job.root, (ROOT / "spec" / job.cfg).read_text())
    assert {"RobotReceive", "RobotSelectTask", "RobotCrash"} <= actions
    marked_dir, plain_dir = tmp_path / "marked", tmp_path / "plain"
    marked_dir.mkdir()
    plain_dir.mkdir()
    marked = run_tlc(marked_dir / job.root, prepare(job, marked_dir, actions=actions))
    plain = run_tlc(plain_dir / job.root, prepare(job, plain_dir), coverage=True)
    assert marked.exhaustive and plain.exhaustive and marked.distinct == plain.distinct
    assert set(plain.coverage) == actions
    assert marked.actions == {a for a, n in plain.coverage.items() if n > 0}
    assert marked.rows and marked.rows <= marked.table
    assert len(marked.table) == len(task_fsm.TASK_TRANSITIONS)
