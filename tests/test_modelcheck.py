"""spec/manifest.json under TLC through scripts/check_models.py --json (slow).

`make test` runs the CI set: the jobs whose run time and result have been measured on
this machine (every one-task model with its pins, the liveness of model d, a mutant of
every property it can reach, the reachability witnesses of the small models).  The whole
manifest (`make check`, or DEMIRCF_FULL_CHECK=1 here) adds the larger models, which are
not yet pinned, and judges the row coverage; see spec/README.md, "What make check proves".
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.modelcheck


CI_JOBS = (
    "d_one_task_exhaustive",
    "d_loss",
    "d_crash",
    "d_dup",
    "d_untraversable",
    "d_abandon",
    "d_abandon:NeverAbandonRecovered",
    "d_untraversable:NeverUnachievableFound",
    "owner_out_of_type",
    "executor_never_yields",
    "select_without_capability",
    "achieved_announced_at_start",
    "achieved_reopened_by_stale_executing",
    "auction_while_busy",
    "leader_starts_without_sync",
    "d_liveness",
    "d_liveness_pairwise_fairness",
    "never_marks_silent_executor_uncertain",
    "no_achieved_rebroadcast",
    "no_sync_timeout",
    "parallel_execution_unresolved",
    "auction_won_never_closed",
)


def check(tmp_path: Path, *args: str) -> dict:
    """Run scripts/check_models.py with `args`; assert it passed; its JSON report."""
    out = tmp_path / "check.json"
    proc = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "check_models.py"), *args, "--json", str(out)],
        capture_output=True,
        text=True,
        timeout=3600,
    )
    print(proc.stdout)
    assert proc.returncode == 0, proc.stdout[-6000:] + proc.stderr[-2000:]
    report = json.loads(out.read_text())
    assert all(j["ok"] for j in report["jobs"]) and report["failed"] == 0
    return report


def test_the_ci_jobs_of_the_manifest_pass(tlc: Path, tmp_path: Path) -> None:
    """Each CI job runs and passes: models exhaustive with their pins, witnesses reached,
    mutants caught by the property they name, liveness held."""
    report = check(tmp_path, *(f"--job={name}" for name in CI_JOBS))
    assert sorted(j["name"] for j in report["jobs"]) == sorted(CI_JOBS)


@pytest.mark.skipif(
    not os.environ.get("DEMIRCF_FULL_CHECK"), reason="the whole manifest: DEMIRCF_FULL_CHECK=1"
)
def test_every_job_of_the_manifest_passes_and_coverage_holds(tlc: Path, tmp_path: Path) -> None:
    """SANY, every model exhaustively with its pins, every reachability witness,
    mutant and liveness check, and the action/row coverage of spec/manifest.json."""
    report = check(tmp_path)
    manifest = json.loads((ROOT / "spec" / "manifest.json").read_text())
    ran = {(j["kind"], j["name"]) for j in report["jobs"]}
    expected = {("model", m["name"]) for m in manifest["models"]}
    expected |= {("mutant", m["name"]) for m in manifest.get("mutants", [])}
    expected |= {("live", m["name"]) for m in manifest.get("liveness", [])}
    expected |= {("reach", f"{r['model']}:{r['invariant']}") for r in manifest["reachability"]}
    expected |= {("sany", p.name) for p in (ROOT / "spec").glob("*.tla")}
    assert ran == expected
    assert report["coverage"]["judged"] and report["coverage"]["problems"] == []
