"""Runs: determinism, outputs of `demircf run`, command-line faults, trace replay."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from demircf.runtime.trace import read_trace, table_problems
from sim.outputs import Overrides, prepare, run_to

SCENARIOS = Path(__file__).parent.parent / "scenarios"


def test_same_scenario_and_seed_give_identical_traces(tmp_path: Path) -> None:
    scenario = prepare(SCENARIOS / "reference.yaml", Overrides(loss=0.2))
    run_to(scenario, 3, tmp_path / "a", render=False)
    run_to(scenario, 3, tmp_path / "b", render=False)
    for name in ("trace.jsonl", "events.jsonl"):
        first = (tmp_path / "a" / name).read_bytes()
        assert first == (tmp_path / "b" / name).read_bytes()
    assert b'"reason":"loss"' in first


def test_every_belief_change_is_a_row_of_the_generated_tables(tmp_path: Path) -> None:
    scenario = prepare(SCENARIOS / "reference.yaml", Overrides(loss=0.3))
    run_to(scenario, 2, tmp_path, render=False)
    head, lines = read_trace(tmp_path / "trace.jsonl")
    assert head["version"] == 1 and head["robots"] == ["R1", "R2", "R3"]
    actions = {line["action"] for line in lines}
    assert {"RobotReceive", "RobotSelectTask", "RobotCloseAuction", "RobotCrash"} <= actions
    assert any(line.get("lost") for line in lines)
    events = [json.loads(x) for x in (tmp_path / "events.jsonl").read_text().splitlines()]
    assert {"send", "deliver", "drop", "fault", "controller"} <= {e["ev"] for e in events}
    assert table_problems(lines) == []
    forged = [
        {**line, "steps": [{**s, "to": "achieved"} for s in line["steps"]]}
        if line.get("steps")
        else line
        for line in lines
    ]
    assert table_problems(forged)


def test_run_writes_summary_trace_and_picture(tmp_path: Path) -> None:
    out = tmp_path / "out"
    command = [sys.executable, "-m", "demircf", "run", str(SCENARIOS / "realrobot_s1.yaml")]
    faults = ["--fault", "crash:R2@5", "--fault", "loss:0.5@0-10", "--robots", "4"]
    done = subprocess.run(
        [*command, "--seed", "2", "--out", str(out), *faults], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    summary = json.loads((out / "summary.json").read_text())
    keys = {"scenario", "seed", "completed", "tasks_total", "tasks_achieved", "sim_time_s"}
    assert keys | {"wall_time_s", "total_path_m", "messages", "faults"} <= set(summary)
    assert summary["seed"] == 2 and len(summary["path_m"]) == 4
    assert [m["robot"] for m in summary["faults"]["applied"]] == ["R2"]
    assert (out / "paths.png").read_bytes()[:4] == b"\x89PNG"
    assert (out / "trace.jsonl").stat().st_size > 0


def test_recordings_are_gif_and_mp4(tmp_path: Path) -> None:
    scenario = prepare(SCENARIOS / "heavy_box.yaml", Overrides())
    run_to(scenario, 1, tmp_path / "g", render=False, recording="gif")
    run_to(scenario, 1, tmp_path / "m", render=False, recording="mp4")
    assert (tmp_path / "g" / "run.gif").read_bytes()[:3] == b"GIF"
    assert (tmp_path / "m" / "run.mp4").read_bytes()[4:8] == b"ftyp"


def test_late_robot_and_online_task(tmp_path: Path) -> None:
    faults = ("arrive:R3@10", "task:VISIT@15:1.8,1.8")
    scenario = prepare(SCENARIOS / "realrobot_s1.yaml", Overrides(faults=faults))
    summary = run_to(scenario, 1, None).summary
    assert summary["completed"] and summary["tasks_total"] == 7
    assert summary["path_m"]["R3"] > 0


def test_sweep_writes_one_row_per_run(tmp_path: Path) -> None:
    command = [sys.executable, "-m", "demircf", "sweep", str(SCENARIOS / "realrobot_s1.yaml")]
    done = subprocess.run(
        [*command, "--seeds", "1..3", "--jobs", "2", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    assert len((tmp_path / "sweep.csv").read_text().splitlines()) == 4
