"""spec/manifest.json under TLC through scripts/check_models.py --json (slow).

`make test` runs what `make check` runs: SANY on every module and every job of the
manifest but those marked `deep` — every model exhaustively with its pins, every
reachability witness, mutant and liveness check — and judges the action and row
coverage.  The deep jobs (`make check-deep`) are left out; see spec/README.md,
"What make check proves".
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.modelcheck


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


def expected_jobs(manifest: dict) -> set[tuple[str, str]]:
    """The (kind, name) of every job of `manifest` that is not deep, and SANY's."""
    kinds = {"model": "models", "reach": "reachability", "mutant": "mutants", "live": "liveness"}
    shallow = [
        (kind, entry)
        for kind, key in kinds.items()
        for entry in manifest.get(key, [])
        if not entry.get("deep")
    ]
    names = {
        (kind, f"{e['model']}:{e['invariant']}" if kind == "reach" else e["name"])
        for kind, e in shallow
    }
    return names | {("sany", p.name) for p in (ROOT / "spec").glob("*.tla")}


def test_every_job_of_the_manifest_passes_and_coverage_holds(tlc: Path, tmp_path: Path) -> None:
    """SANY, every model exhaustively with its pins, every reachability witness, mutant
    and liveness check but the deep ones, and the action/row coverage of the manifest."""
    report = check(tmp_path)
    manifest = json.loads((ROOT / "spec" / "manifest.json").read_text())
    assert {(j["kind"], j["name"]) for j in report["jobs"]} == expected_jobs(manifest)
    assert report["coverage"]["judged"] and report["coverage"]["problems"] == []
