"""bench/mcm_loss.py (Table 6.1): a quick run writes its report, plot and JSON."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from bench.mcm_loss import QUICK_SCENARIO, main, random_layout
from sim.scenario import load_scenario


def test_a_quick_run_writes_the_report_the_plot_and_the_json(tmp_path: Path) -> None:
    path = tmp_path / "runs.json"
    assert (
        main(
            ["--quick", "--no-progress", "--jobs", "1", "--out", str(tmp_path), "--json", str(path)]
        )
        == 0
    )
    stored = json.loads(path.read_text(encoding="utf-8"))
    runs = {run["loss"]: run for run in stored["runs"]}
    assert set(runs) == {0.0, 1.0} and all(run["variant"] == "regions" for run in runs.values())
    assert runs[0.0]["mc_pct"] == runs[0.0]["mi_pct"] == 100.0 and runs[0.0]["visits"] <= 1.1
    assert runs[1.0]["mc_pct"] == 100.0 and runs[1.0]["visits"] >= 3.0  # each UUV alone
    # No radio: the crawlers search their small areas, then ring by ring the world.
    assert runs[1.0]["mi_pct"] == 100.0 and runs[1.0]["mi_time"] > runs[0.0]["mi_time"]
    assert runs[0.0]["kib"] == runs[0.0]["frames"] * 32 / 1024
    assert stored["table"]["scenario"]["mc_ratio"][0] == [1.0, 0.0]
    report = (tmp_path / "mcm_loss.md").read_text(encoding="utf-8")
    assert "| M_I comp. (%) | 100.0 ± 0.0 | 100.0 ± 0.0 |" in report
    assert "12.8 ± 4.1" in report and (tmp_path / "mcm_loss.png").stat().st_size > 0
    again = tmp_path / "again"
    assert main(["--quick", "--out", str(again), "--replay", str(path)]) == 0
    assert (again / "mcm_loss.md").read_text(encoding="utf-8").count("|") == report.count("|")
    assert main(["--quick", "--seeds", "2", "--out", str(again), "--replay", str(path)]) == 2


@pytest.mark.parametrize("bad", [["--losses", "0,2"], ["--jobs", "3"], ["--seeds", "0"]])
def test_bad_options_exit_2(bad: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as caught:
        main(["--quick", *bad])
    assert caught.value.code == 2 and "error" in capsys.readouterr().err


def test_a_bad_scenario_is_a_located_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("scenario: 1\nmission: {version: 1}\nmcm: {variant: grid}\n", encoding="utf-8")
    assert main(["--quick", "--scenario", str(bad), "--out", str(tmp_path)]) == 2
    assert f"{bad}:" in capsys.readouterr().err


def test_the_faster_radio_runs_at_38400_baud_with_8_kib_buffers(tmp_path: Path) -> None:
    """`--radio fast`: the naval files' radio before they took the thesis's."""
    path = tmp_path / "runs.json"
    argv = ["--quick", "--radio", "fast", "--losses", "1", "--no-progress", "--jobs", "1"]
    assert main([*argv, "--out", str(tmp_path), "--json", str(path)]) == 0
    runs = json.loads(path.read_text(encoding="utf-8"))["runs"]
    assert [run["radio"] for run in runs] == ["fast"] and runs[0]["mi_pct"] > 0.0
    report = (tmp_path / "mcm_loss.md").read_text(encoding="utf-8")
    assert "## With a faster radio (38 400 baud, 8 KiB buffers;" in report


def test_random_layouts_keep_the_objects_and_move_them_within_the_world() -> None:
    """`--layouts`: the same objects, placed anew by seed, deterministically."""
    scenario = load_scenario(QUICK_SCENARIO)
    first, again, other = (random_layout(scenario, k) for k in (1, 1, 2))
    assert first == again and first != other
    assert [(t.id, t.kind) for t in first] == [(t.id, t.kind) for t in scenario.mines]
    width, height = scenario.size
    assert all(0.0 <= x <= width and 0.0 <= y <= height for x, y in (t.at for t in first))
    assert [t.at for t in first] != [t.at for t in scenario.mines]


def test_render_to_needs_replay(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--quick", "--render-to", str(tmp_path)]) == 2
    assert "--render-to needs --replay" in capsys.readouterr().err
