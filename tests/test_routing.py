"""Single-robot open-loop routing, its repair, Table 5.1 and the `demircf tsp` command."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from demircf.cli.main import main
from demircf.planning.routing import HEURISTICS, Heuristic, construct_route, improve, route_length
from demircf.planning.tsplib import load_tsplib

# Start above (1, 0); targets on the x axis at 0, 1 and 4 (see tests/test_costs.py).
START_ABOVE_LINE = [(1.0, 1.0), (0.0, 0.0), (1.0, 0.0), (4.0, 0.0)]

GOOD_TSP = """NAME : tiny
TYPE : TSP
DIMENSION : 4
EDGE_WEIGHT_TYPE : EUC_2D
NODE_COORD_SECTION
1 0 0
2 3 0
3 1 0
4 2 0
EOF
"""


def random_points(seed: int, n: int = 25) -> np.ndarray:
    """n points drawn uniformly in a 100 x 100 square."""
    return np.random.default_rng(seed).uniform(0.0, 100.0, size=(n, 2))


def two_opt_neighbours(route: list[int]) -> list[list[int]]:
    """Every open-path 2-opt neighbour of `route` with its first node kept first."""
    return [
        route[:i] + route[i : j + 1][::-1] + route[j + 1 :]
        for i in range(1, len(route) - 1)
        for j in range(i + 1, len(route))
    ]


def move_neighbours(route: list[int]) -> list[list[int]]:
    """Every route obtained by moving one node (not the first) to another position."""
    neighbours = []
    for i in range(1, len(route)):
        rest = route[:i] + route[i + 1 :]
        neighbours += [[*rest[:k], route[i], *rest[k:]] for k in range(1, len(rest) + 1)]
    return neighbours


@pytest.mark.parametrize("heuristic", HEURISTICS)
@pytest.mark.parametrize("seed", range(5))
def test_a_constructed_route_starts_at_node_one_and_visits_every_node_once(
    heuristic: Heuristic, seed: int
) -> None:
    route = construct_route(random_points(seed), heuristic)
    assert route[0] == 0
    assert sorted(route) == list(range(25))


def test_cc_always_goes_to_the_nearest_unvisited_target() -> None:
    points = [(0.0, 0.0), (1.0, 0.0), (-1.5, 0.0), (3.0, 0.0)]
    assert construct_route(points, "cc") == [0, 1, 3, 2]


def test_fac_heads_for_a_boundary_target_and_beats_cc_here() -> None:
    fac = construct_route(START_ABOVE_LINE, "fac")
    cc = construct_route(START_ABOVE_LINE, "cc")
    assert fac == [0, 1, 2, 3]
    assert cc == [0, 2, 1, 3]
    assert route_length(START_ABOVE_LINE, fac) == pytest.approx(math.sqrt(2) + 1 + 3)
    assert route_length(START_ABOVE_LINE, cc) == pytest.approx(1 + 1 + 4)


def test_fac_with_alpha_one_builds_the_cc_route() -> None:
    points = random_points(7)
    assert construct_route(points, "fac", alpha=1.0) == construct_route(points, "cc")


def test_a_route_can_start_at_another_node() -> None:
    route = construct_route(random_points(3, n=10), "fac", start=4)
    assert route[0] == 4 and sorted(route) == list(range(10))


def test_a_single_node_route_has_length_zero() -> None:
    assert construct_route([(5.0, 5.0)], "fac") == [0]
    assert route_length([(5.0, 5.0)], [0]) == 0.0


def test_an_unknown_heuristic_or_start_is_rejected() -> None:
    with pytest.raises(ValueError, match="unknown heuristic"):
        construct_route(START_ABOVE_LINE, "nn")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="start"):
        construct_route(START_ABOVE_LINE, "cc", start=4)


def test_route_length_is_open_loop_with_no_return_edge() -> None:
    points = [(0.0, 0.0), (3.0, 4.0), (3.0, 0.0)]
    assert route_length(points, [0, 1, 2]) == pytest.approx(5 + 4)
    assert route_length(points, [0, 2, 1]) == pytest.approx(3 + 4)


def test_improve_untangles_a_zigzag_on_a_line() -> None:
    points = [(0.0, 0.0), (3.0, 0.0), (1.0, 0.0), (2.0, 0.0)]
    assert improve(points, [0, 1, 2, 3]) == [0, 2, 3, 1]


@pytest.mark.parametrize("seed", range(8))
def test_improve_never_lengthens_a_route_and_keeps_its_start(seed: int) -> None:
    points = random_points(seed)
    shuffled = [0, *np.random.default_rng(seed).permutation(np.arange(1, 25)).tolist()]
    for route in (construct_route(points, "fac"), construct_route(points, "cc"), shuffled):
        better = improve(points, route)
        assert better[0] == route[0]
        assert sorted(better) == list(range(25))
        assert route_length(points, better) <= route_length(points, route) + 1e-9


@pytest.mark.parametrize("seed", range(4))
def test_an_improved_route_has_no_shorter_2_opt_or_node_move_neighbour(seed: int) -> None:
    points = random_points(seed, n=15)
    better = improve(points, construct_route(points, "cc"))
    length = route_length(points, better)
    for neighbour in two_opt_neighbours(better) + move_neighbours(better):
        assert route_length(points, neighbour) >= length - 1e-9


@pytest.mark.parametrize(
    ("name", "thesis_fac"),
    [("att48", 33537.83), ("eil51", 444.01), ("berlin52", 8104.99), ("eil101", 725.31)],
)
def test_fac_reproduces_the_thesis_table_5_1_length_within_half_a_percent(
    tsplib_dir: Path, name: str, thesis_fac: float
) -> None:
    points = load_tsplib(tsplib_dir / f"{name}.tsp").points
    length = route_length(points, construct_route(points, "fac"))
    assert length == pytest.approx(thesis_fac, rel=0.005)


def test_the_tsp_command_prints_the_json_record(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "tiny.tsp"
    path.write_text(GOOD_TSP, encoding="utf-8")
    assert main(["tsp", str(path), "--heuristic", "cc", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert list(record) == ["instance", "n", "heuristic", "alpha", "length", "route", "repair"]
    assert record == {
        "instance": "tiny",
        "n": 4,
        "heuristic": "cc",
        "alpha": None,
        "length": pytest.approx(3.0),
        "route": [1, 3, 4, 2],
        "repair": None,
    }


def test_the_tsp_command_reports_alpha_and_the_improved_route(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "tiny.tsp"
    path.write_text(GOOD_TSP, encoding="utf-8")
    assert main(["tsp", str(path), "--alpha", "0.5", "--improve", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert (record["heuristic"], record["alpha"]) == ("fac", 0.5)
    assert record["route"][0] == 1 and sorted(record["route"]) == [1, 2, 3, 4]
    assert record["length"] == pytest.approx(3.0)


def test_the_tsp_command_prints_the_length_as_text(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "tiny.tsp"
    path.write_text(GOOD_TSP, encoding="utf-8")
    assert main(["tsp", str(path)]) == 0
    assert "open-loop length 3.00" in capsys.readouterr().out


def test_the_tsp_command_exits_2_naming_the_file_and_line_of_a_malformed_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "bad.tsp"
    path.write_text(GOOD_TSP.replace("3 1 0", "3 one 0"), encoding="utf-8")
    assert main(["tsp", str(path), "--json"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert f"{path}:8:" in captured.err


def test_the_tsp_command_rejects_alpha_with_cc(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "tiny.tsp"
    path.write_text(GOOD_TSP, encoding="utf-8")
    assert main(["tsp", str(path), "--heuristic", "cc", "--alpha", "0.5"]) == 2
    assert "--alpha applies only to --heuristic fac" in capsys.readouterr().err


def test_the_tsp_command_rejects_an_alpha_outside_zero_to_one(tmp_path: Path) -> None:
    with pytest.raises(SystemExit) as caught:
        main(["tsp", str(tmp_path / "any.tsp"), "--alpha", "1.5"])
    assert caught.value.code == 2


def test_a_malformed_file_gives_no_traceback_from_the_installed_command(tmp_path: Path) -> None:
    path = tmp_path / "bad.tsp"
    path.write_text(GOOD_TSP.replace("DIMENSION : 4", "DIMENSION : 5"), encoding="utf-8")
    done = subprocess.run(
        [sys.executable, "-m", "demircf", "tsp", str(path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    assert "has 4 nodes but DIMENSION is 5" in done.stderr


@pytest.mark.parametrize("seed", range(3))
def test_kicks_never_lose_to_the_plain_repair_and_repeat_with_the_seed(seed: int) -> None:
    points = random_points(seed, n=30)
    route = construct_route(points, "fac")
    plain = route_length(points, improve(points, route))
    kicked = improve(points, route, kicks=40, seed=seed)
    assert kicked[0] == route[0] and sorted(kicked) == list(range(30))
    assert route_length(points, kicked) <= plain + 1e-9
    assert improve(points, route, kicks=40, seed=seed) == kicked


def test_kicks_find_a_shorter_route_than_one_local_optimum() -> None:
    points = random_points(7, n=60)
    route = construct_route(points, "cc")
    plain = route_length(points, improve(points, route))
    assert route_length(points, improve(points, route, kicks=200, seed=1)) < plain - 1e-6
