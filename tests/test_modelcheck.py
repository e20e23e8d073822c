"""The whole manifest under TLC, once, through scripts/check_models.py --json (slow)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.modelcheck


def test_every_job_of_the_manifest_passes_and_coverage_holds(tlc: Path, tmp_path: Path) -> None:
    """SANY, every model exhaustively with its pins, every reachability witness,
    mutant and liveness check, and the action/row coverage of spec/manifest.json."""
    out = tmp_path / "check.json"
    proc = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "check_models.py"), "--json", str(out)],
        capture_output=True,
        text=True,
        timeout=3600,
    )
    print(proc.stdout)
    assert proc.returncode == 0, proc.stdout[-6000:] + proc.stderr[-2000:]
    report = json.loads(out.read_text())
    manifest = json.loads((ROOT / "spec" / "manifest.json").read_text())
    ran = {(j["kind"], j["name"]) for j in report["jobs"]}
    expected = {("model", m["name"]) for m in manifest["models"]}
    expected |= {("mutant", m["name"]) for m in manifest.get("mutants", [])}
    expected |= {("live", m["name"]) for m in manifest.get("liveness", [])}
    expected |= {("reach", f"{r['model']}:{r['invariant']}") for r in manifest["reachability"]}
    expected |= {("sany", p.name) for p in (ROOT / "spec").glob("*.tla")}
    assert ran == expected
    assert all(j["ok"] for j in report["jobs"]) and report["failed"] == 0
    assert report["coverage"]["judged"] and report["coverage"]["problems"] == []
