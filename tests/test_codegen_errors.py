"""Broken specs: each validation error names the file, line and definition, and exits 2.

Each folder of tests/fixtures/broken_specs replaces one module of the small valid
spec in ``_base`` with a copy carrying one defect; its ``expected.txt`` holds every
line ``demircf generate`` must print for it, in order.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from demircf.cli.main import main

FIXTURES = Path(__file__).resolve().parent / "fixtures" / "broken_specs"
CASES = sorted(p.name for p in FIXTURES.iterdir() if p.is_dir() and not p.name.startswith("_"))


def broken_spec(case: str, tmp_path: Path) -> Path:
    """The base spec with the case's modules laid over it, as ``tmp_path/spec``."""
    spec = tmp_path / "spec"
    shutil.copytree(FIXTURES / "_base", spec)
    for module in (FIXTURES / case).glob("*.tla"):
        shutil.copy(module, spec / module.name)
    return spec


def test_the_base_fixture_spec_is_valid(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    shutil.copytree(FIXTURES / "_base", tmp_path / "spec")
    monkeypatch.chdir(tmp_path)
    assert main(["generate", "--out", "out"]) == 0
    assert (tmp_path / "out" / "task_fsm.py").is_file()


@pytest.mark.parametrize("case", CASES)
def test_broken_spec_reports_file_line_definition_and_exits_2(
    case: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    broken_spec(case, tmp_path)
    monkeypatch.chdir(tmp_path)
    assert main(["generate", "--out", "out"]) == 2
    err = capsys.readouterr().err.splitlines()
    expected = (FIXTURES / case / "expected.txt").read_text(encoding="utf-8").splitlines()
    assert err[:-1] == expected
    assert err[-1].startswith("demircf generate: ") and err[-1].endswith("in the spec")
    assert not (tmp_path / "out").exists(), "nothing is written from a broken spec"


def test_check_mode_also_exits_2_on_a_broken_spec(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    broken_spec("undeclared_state", tmp_path)
    monkeypatch.chdir(tmp_path)
    assert main(["generate", "--check", "--out", "out"]) == 2


def test_the_command_line_exits_2_without_a_traceback(tmp_path: Path) -> None:
    broken_spec("duplicate_task_key", tmp_path)
    proc = subprocess.run(
        [sys.executable, "-m", "demircf", "generate", "--out", "out"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert proc.stderr.startswith("spec/DemircfTaskFSM.tla:27: TaskTransitions: row R(")


def test_a_missing_spec_folder_is_an_error_not_a_crash(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["generate", "--spec", str(tmp_path / "nowhere"), "--out", str(tmp_path)]) == 2
    assert "DemircfTaskFSM.tla:1: DemircfTaskFSM: module file not found" in capsys.readouterr().err
