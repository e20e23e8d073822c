"""The robot's own route repair (`demircf.planning.ils`, issue 29 item 6): valid open
routes, never longer, deterministic by seed, within 0.5 % of Table 5.1's optima."""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from demircf.planning import ils
from demircf.planning.routing import construct_route, improve, route_length
from demircf.planning.tsplib import load_tsplib

OPTIMA = {"att48": 31470.4, "eil51": 413.51, "berlin52": 7305.38, "eil101": 629.38}
"""Table 5.1's open-loop optima."""


@settings(max_examples=40, deadline=None)
@given(st.integers(min_value=0, max_value=10_000), st.integers(min_value=2, max_value=40))
def test_a_repaired_route_is_a_route_from_the_same_start_and_never_longer(
    seed: int, n: int
) -> None:
    points = np.random.default_rng(seed).uniform(0, 100, size=(n, 2))
    route = construct_route(points, "cc")
    better = ils.improve(points, route, kicks=60, seed=seed)
    assert sorted(better) == sorted(route) and better[0] == route[0]
    assert route_length(points, better) <= route_length(points, route) + 1e-9
    assert route_length(points, better) <= route_length(points, improve(points, route)) + 1e-6


def test_the_same_seed_gives_the_same_route() -> None:
    points = np.random.default_rng(3).uniform(0, 100, size=(60, 2))
    route = construct_route(points, "fac", 0.6)
    first = ils.improve(points, route, kicks=200, seed=5)
    assert ils.improve(points, route, kicks=200, seed=5) == first


@pytest.mark.parametrize("name", sorted(OPTIMA))
def test_table_5_1_instances_within_half_a_percent(tsplib_dir: Path, name: str) -> None:
    points = load_tsplib(tsplib_dir / f"{name}.tsp").points
    route = construct_route(points, "fac", 0.6)
    started = time.perf_counter()
    repaired = ils.improve(points, route, kicks=800, seed=0)
    elapsed = time.perf_counter() - started
    assert route_length(points, repaired) <= OPTIMA[name] * 1.005
    assert elapsed < 15.0  # about 2 s on a loaded 2-core machine; a bound, not the figure


def test_the_clock_ends_a_long_search_and_says_so() -> None:
    points = np.random.default_rng(8).uniform(0, 1000, size=(150, 2))
    route = construct_route(points, "fac", 0.6)
    started = time.perf_counter()
    done = ils.repair(points, route, kicks=10**9, seed=1, seconds=0.3)
    elapsed = time.perf_counter() - started
    assert done.out_of_time and 0 < done.kicks < 10**9
    assert elapsed < 0.3 + 2.0  # the clock is read before every kick
    assert route_length(points, done.route) <= route_length(points, route)


def test_the_kick_count_ends_a_short_search_and_the_clock_then_changes_nothing() -> None:
    points = np.random.default_rng(9).uniform(0, 1000, size=(90, 2))
    route = construct_route(points, "cc")
    done = ils.repair(points, route, kicks=150, seed=4, seconds=600.0)
    assert not done.out_of_time and done.kicks == 150
    assert done.route == ils.improve(points, route, kicks=150, seed=4)


def test_kicks_shorten_the_route_beyond_one_local_optimum() -> None:
    points = np.random.default_rng(10).uniform(0, 1000, size=(120, 2))
    route = construct_route(points, "fac", 0.6)
    local = ils.improve(points, route, kicks=0)
    kicked = ils.improve(points, route, kicks=600, seed=0)
    assert route_length(points, kicked) < route_length(points, local) - 1e-6


def test_the_tsp_command_reports_the_repair_and_refuses_a_bad_budget(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from demircf.cli.main import main

    rows = "\n".join(
        f"{k + 1} {x:.2f} {y:.2f}"
        for k, (x, y) in enumerate(np.random.default_rng(2).uniform(0, 100, size=(30, 2)))
    )
    path = tmp_path / "thirty.tsp"
    path.write_text(f"NAME : thirty\nDIMENSION : 30\nNODE_COORD_SECTION\n{rows}\nEOF\n")
    args = ["tsp", str(path), "--improve", "--kicks", "50", "--seconds", "60", "--json"]
    assert main(args) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["repair"]["kicks"] == 50 and record["repair"]["out_of_time"] is False
    assert main(args) == 0
    assert json.loads(capsys.readouterr().out)["route"] == record["route"]
    with pytest.raises(SystemExit) as stop:
        main(["tsp", str(path), "--improve", "--seconds", "-1"])
    assert stop.value.code == 2
    assert "--seconds" in capsys.readouterr().err
