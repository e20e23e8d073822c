"""Model checking of spec/ through scripts/check_models.py (slow: runs tla-checker)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TLA = os.environ.get("TLA_BIN") or shutil.which("tla")

pytestmark = [
    pytest.mark.modelcheck,
    pytest.mark.skipif(TLA is None, reason="tla-checker not installed; run `make setup`"),
]


def run_checker(tmp_path: Path, kind: str) -> list[dict]:
    """Run the manifest jobs of one kind and return their JSON results."""
    out = tmp_path / f"{kind}.json"
    proc = subprocess.run(
        [
            sys.executable,
            str(ROOT / "scripts" / "check_models.py"),
            "--tla",
            str(TLA),
            "--only",
            kind,
            "--json",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=1500,
    )
    print(proc.stdout)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return json.loads(out.read_text())


def test_every_model_holds_all_safety_properties_within_its_bound(tmp_path: Path) -> None:
    results = run_checker(tmp_path, "model")
    assert {r["name"] for r in results} == {
        "a_two_robots_loss",
        "b_coalition_crash",
        "c_heterogeneous",
        "b_guided_join",
        "d_one_task_exhaustive",
    }
    assert all(r["ok"] and r["violated"] is None and r["states"] > 1000 for r in results)
    exhausted = {r["name"] for r in results if r["status"] not in ("max_states_exceeded",)}
    assert exhausted == {"d_one_task_exhaustive"}


def test_every_mutant_is_caught_by_the_property_it_breaks(tmp_path: Path) -> None:
    results = run_checker(tmp_path, "mutant")
    manifest = json.loads((ROOT / "spec" / "manifest.json").read_text())
    expected = {m["name"]: m["violates"] for m in manifest["mutants"]}
    assert {r["name"]: r["violated"] for r in results} == expected


def test_reachability_witnesses_show_the_interesting_states_are_reached(tmp_path: Path) -> None:
    results = run_checker(tmp_path, "reach")
    assert results and all(r["ok"] and r["violated"] == r["name"].split(":")[1] for r in results)
