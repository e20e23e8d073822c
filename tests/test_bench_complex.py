"""bench/complex.py (Fig. 7.1/7.2): the mission it builds and its OR-Tools baseline."""

from __future__ import annotations

import math

import pytest

from bench.complex import (
    CENTRE,
    SOURCE,
    SPEED,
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
