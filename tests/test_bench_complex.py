"""bench/complex.py (Fig. 7.1/7.2): the mission it builds and its OR-Tools baseline."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from bench.complex import (
    CENTRE,
    SOURCE,
    SPEED,
    allocation_basis,
    main,
    ortools_makespan,
    pickups,
    run_figure,
    scenario,
)
from sim.scenario import load_scenario


def test_every_parcel_goes_to_the_centre_from_fixed_places() -> None:
    base = load_scenario(SOURCE)
    first, other = scenario(4, 0, base), scenario(4, 1, base)
    delivers = [t for t in first.mission.tasks if t.type == "DELIVER"]
    assert len(first.mission.tasks) == 20 and len(delivers) == 10
    assert all(t.relinfo.destination == CENTRE for t in delivers)
    assert pickups(first) == pickups(other) == pickups(base)
    starts = [r.start for r in first.mission.robots]
    assert len(starts) == 4 and starts != [r.start for r in other.mission.robots]
    assert starts == [r.start for r in scenario(4, 0, base).mission.robots]


def test_the_baseline_is_no_faster_than_one_robot_s_lone_parcel() -> None:
    # One robot, one parcel: start -> parcel -> centre exactly.
    start, item = (0.5, 0.5), (4.5, 0.5)
    alone = ortools_makespan([start], [item], 0.5)
    expected = (math.dist(start, item) + math.dist(item, CENTRE)) / SPEED
    assert alone == pytest.approx(expected, rel=1e-3)
    # Two robots, two parcels far apart: each takes the nearer.
    pair = ortools_makespan([(0.5, 0.5), (4.5, 4.5)], [(0.5, 1.0), (4.5, 4.0)], 0.5)
    assert pair < 2 * alone


def test_a_bad_time_limit_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--ortools-seconds", "0"]) == 2
    assert "--ortools-seconds" in capsys.readouterr().err


def test_fig7_3_scenario_2_pushes_the_heavy_box_with_a_coalition() -> None:
    row = run_figure("fig7_3_s2", 0.0, 1, check=False)
    assert row.completed and row.tasks_achieved == row.tasks_total == 6
    assert sorted(row.achievers["4"]) == ["B1", "B2"]
    assert {r for team in row.achievers.values() for r in team} <= {"G1", "G2", "B1", "B2"}


def test_fig7_4_the_allocation_follows_the_costs_and_the_critical_task_list() -> None:
    # R1 is nearest the box, but its capacity is reserved for the PICKUP and DELIVER only
    # it can do (Algorithm 9): R2, nearer than R3 and with a unit to spare, pushes.
    row = run_figure("fig7_4", 0.0, 1, check=False)
    assert row.completed
    assert row.achievers == {"0": ["R2"], "1": ["R1"], "2": ["R1"], "3": ["R2"]}


def test_fig7_4_at_loss_0_5_the_gripper_keeps_its_capacity_for_the_deliver() -> None:
    # Seed 11: R1 hears R2 push the box, then nothing for 10 s, believes it failed and
    # finds the push critical (P_ct = 1/2, R1 and R3 left). Dropping the whole
    # reservation for it (Algorithm 8 read literally) had R1 push the box, pick up the
    # cylinder and stall with no unit left for the DELIVER only it can do.
    row = run_figure("fig7_4", 0.5, 11, check=False)
    assert row.completed
    assert row.achievers["1"] == row.achievers["2"] == ["R1"]
    assert "R1" not in row.achievers["0"]


def test_fig7_4_s_why_table_names_each_robot_s_critical_list_and_reservation() -> None:
    basis = {b.robot: b for b in allocation_basis("fig7_4")}
    r1, r2, r3 = basis["R1"], basis["R2"], basis["R3"]
    assert r1.critical == [(1, 1.0), (2, 1.0)] and r1.reserve == 0.0 and r1.reserved_out == [0]
    assert r2.critical == [(3, 1.0)] and r2.reserve == 1.0 and r2.reserved_out == []
    assert r3.critical == [] and r3.reserved_out == []
    # R1 is the nearest to the box; R2 the nearest of those it fits.
    assert r1.costs["0"] < r2.costs["0"] < r3.costs["0"]


def test_render_to_needs_replay_and_a_replay_needs_its_runs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["--skip-sizes", "--render-to", str(tmp_path)]) == 2
    assert "--render-to needs --replay" in capsys.readouterr().err
    stored = tmp_path / "runs.json"
    stored.write_text('{"runs": [], "ortools_makespan_s": {}, "scenarios": []}', encoding="utf-8")
    args = ["--skip-sizes", "--figure-seeds", "1", "--replay", str(stored)]
    assert main([*args, "--render-to", str(tmp_path)]) == 2
    assert "no stored run for ('fig7_3_s1', 0.0, 1)" in capsys.readouterr().err
