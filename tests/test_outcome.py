"""Every run says how it ended (`sim.outcome`): completed, settled with unachievable
tasks and why, or the time limit with each unsettled belief and what it waits for; the
summary holds only the blocks that apply and the picture's title says the outcome."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
from matplotlib.figure import Figure

from sim.outcome import COMPLETED, SETTLED, TIME_LIMIT, outcome_line
from sim.outputs import Overrides, prepare, run_to
from sim.pictures import render_paths
from sim.runner import run_scenario
from sim.scenario import load_scenario

SCENARIOS = Path(__file__).parent.parent / "scenarios"


def _summary(name: str, **overrides: object) -> dict[str, object]:
    scenario = prepare(SCENARIOS / f"{name}.yaml", Overrides(**overrides))  # type: ignore[arg-type]
    return run_scenario(scenario, 1).summary


def test_a_completed_run_says_so_and_has_no_survey_block() -> None:
    summary = _summary("realrobot_s1")
    assert summary["completed"] and summary["outcome"]["status"] == COMPLETED
    assert outcome_line(summary).startswith("completed at ")
    assert "mcm" not in summary  # VISIT tasks, but no survey


def test_unachievable_tasks_are_listed_with_why() -> None:
    summary = _summary("walled_target")
    done = summary["outcome"]
    assert summary["completed"] and done["status"] == SETTLED
    (given_up,) = done["unachievable"]
    assert given_up["task"] == 2 and "found its goal unreachable at" in given_up["why"]
    assert "unachievable: task 2: R" in outcome_line(summary)


def test_a_run_stopped_by_its_limit_names_every_unsettled_belief() -> None:
    summary = _summary("heavy_box", time_limit=20.0)
    done = summary["outcome"]
    assert not summary["completed"] and done["status"] == TIME_LIMIT
    assert "no task was achieved" in done["because"]
    assert {row["robot"] for row in done["unsettled"]} == {"R1", "R2"}
    for row in done["unsettled"]:
        assert row["task"] == 0 and row["state"] and row["waits_for"]
    line = outcome_line(summary)
    assert line.startswith("time limit at 20.0 s, 0/1 tasks achieved") and "R1 holds task 0" in line


def test_an_online_task_is_reported_once_under_one_name() -> None:
    summary = _summary("heavy_box", faults=("task:0@10",))
    faults = summary["faults"]
    assert faults["scheduled"] == [{"kind": "task", "at": 10.0, "task": 0}]
    (applied,) = faults["applied"]
    assert applied["kind"] == "task" and applied["task"] == 0 and applied["t"] == 10.0


def test_run_prints_the_outcome_and_writes_per_scenario_and_seed(tmp_path: Path) -> None:
    scenario = str(SCENARIOS / "heavy_box.yaml")
    command = [sys.executable, "-m", "demircf", "run", scenario, "--time-limit", "20"]
    done = subprocess.run(
        [*command, "--no-render", "--seed", "3"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
    )
    assert done.returncode == 1
    assert "heavy-box seed 3: time limit at 20.0 s" in done.stdout
    written = tmp_path / "out" / "runs" / "heavy_box" / "seed-3" / "summary.json"
    assert json.loads(written.read_text())["outcome"]["status"] == TIME_LIMIT
    again = subprocess.run(
        [*command, "--no-render", "--json", "--out", str(tmp_path / "j")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert json.loads(again.stdout)["outcome"]["status"] == TIME_LIMIT


def test_the_picture_title_says_the_outcome(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    titles: list[str] = []
    monkeypatch.setattr(
        Figure, "savefig", lambda fig, *a, **k: titles.append(fig.axes[0].get_title())
    )
    scenario = prepare(SCENARIOS / "heavy_box.yaml", Overrides(time_limit=20.0))
    result = run_to(scenario, 1, None)
    render_paths(result, tmp_path / "paths.png")
    assert titles and titles[0].startswith("heavy-box seed 1: time limit at 20.0 s")


STRANDED = """\
scenario: 1
name: stranded
mission:
  version: 1
  name: stranded
  world: {width: 30.0, height: 4.0}
  capabilities: [BUMPER, CAMERA]
  robots:
    - {id: R1, capabilities: [BUMPER], speed: 0.3, start: [1.0, 2.0]}
    - {id: R2, capabilities: [CAMERA], speed: 0.3, start: [28.0, 2.0]}
  tasks:
    - {id: 0, type: VISIT, reqcap: [BUMPER], reqno: 1, relinfo: {location: [3.0, 2.0]}}
radio: {range_m: 3.0}
time_limit: 300
"""


def test_a_robot_out_of_range_of_all_that_know_is_named_not_waited_for(tmp_path: Path) -> None:
    """Spec `Settled` on `Groups`: R2, 27 m from R1 with a 3 m range and able to do no
    task, is never told that task 0 is achieved; the run completes and names it."""
    path = tmp_path / "stranded.yaml"
    path.write_text(STRANDED)
    summary = run_scenario(load_scenario(path), 1).summary
    assert summary["completed"] and summary["outcome"]["status"] == COMPLETED
    assert summary["outcome"]["out_of_range"] == [{"robot": "R2", "task": 0, "state": "available"}]
    assert "not told, out of range of every robot that knows: R2" in outcome_line(summary)
    near = load_scenario(path)
    near = replace(near, radio=replace(near.radio, range_m=math.inf))
    told = run_scenario(near, 1).summary
    assert told["completed"] and "out_of_range" not in told["outcome"]


def test_a_robot_out_of_capacity_says_so_rather_than_waiting_for_its_turn(
    tmp_path: Path,
) -> None:
    """Fig. 7.4 with the only gripper robot's capacity cut to one unit: its critical
    PICKUP and DELIVER do not fit, the mission is believed unachievable (Algorithm 8),
    it spends the unit on the push and then waits for a PICKUP it cannot afford."""
    text = (SCENARIOS / "fig7_4.yaml").read_text(encoding="utf-8")
    cut = text.replace("start: [1.2, 2.0], capacity: 2}", "start: [1.2, 2.0], capacity: 1}")
    assert cut != text
    path = tmp_path / "fig7_4_cut.yaml"
    path.write_text(cut, encoding="utf-8")
    summary = run_scenario(prepare(path, Overrides(time_limit=150.0)), 1).summary
    assert summary["outcome"]["status"] == TIME_LIMIT
    (row,) = [r for r in summary["outcome"]["unsettled"] if r["robot"] == "R1" and r["task"] == 1]
    assert row["waits_for"] == "capacity it no longer has (reqcs 1, 0 left; Algorithm 8)"
