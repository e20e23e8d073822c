"""The single-robot route bench (bench/tsp_routes.py, bench/tsp_instances.py, issue 29
item 6): proven optima that brute force confirms, the cache bound to the coordinates,
the rows and the page rendered again from the stored result, bad input."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import numpy as np
import pytest

from bench import tsp_routes
from bench.tsp_instances import (
    OptimaCache,
    RouteInstance,
    open_length,
    random_instance,
    solve,
    tsplib_instances,
)


def brute_force(points: np.ndarray) -> float:
    """The shortest open path from node 0 over every order of the others."""
    rest = range(1, len(points))
    return min(open_length(points, [0, *order]) for order in itertools.permutations(rest))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_proven_optimum_is_the_brute_force_one(seed: int) -> None:
    points = np.random.default_rng(seed).uniform(0, 100, size=(8, 2))
    found = solve(RouteInstance("x", "uniform", points))
    assert found["value"] == pytest.approx(brute_force(points), rel=1e-9)
    assert found["route"][0] == 0 and sorted(found["route"]) == list(range(8))
    assert open_length(points, found["route"]) == pytest.approx(found["value"])


def test_random_instances_are_seeded_and_their_families_differ() -> None:
    uniform = random_instance("uniform", 70, 3)
    assert np.array_equal(uniform.points, random_instance("uniform", 70, 3).points)
    assert not np.array_equal(uniform.points, random_instance("uniform", 70, 4).points)
    clustered = random_instance("clustered", 70, 3)
    assert clustered.n == 70 and clustered.fingerprint != uniform.fingerprint
    with pytest.raises(ValueError, match="unknown random family"):
        random_instance("ring", 70, 3)


def test_the_cache_solves_a_changed_instance_again(tmp_path: Path) -> None:
    path = tmp_path / "optima.json"
    points = np.random.default_rng(5).uniform(0, 100, size=(7, 2))
    first = OptimaCache(path).get(RouteInstance("seven", "uniform", points))
    again = OptimaCache(path)
    assert again.has(RouteInstance("seven", "uniform", points))
    moved = points.copy()
    moved[3] += 1.0
    assert not again.has(RouteInstance("seven", "uniform", moved))
    assert again.get(RouteInstance("seven", "uniform", moved))["value"] != first["value"]


def write_tsp(path: Path, points: np.ndarray) -> None:
    """A TSPLIB file of `points`."""
    rows = [f"{k + 1} {x:.3f} {y:.3f}" for k, (x, y) in enumerate(points)]
    header = (
        f"NAME : {path.stem}\nTYPE : TSP\nDIMENSION : {len(points)}\nEDGE_WEIGHT_TYPE : EUC_2D\n"
    )
    path.write_text(header + "NODE_COORD_SECTION\n" + "\n".join(rows) + "\nEOF\n")


def test_the_bench_measures_writes_and_renders_its_page_again(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    data = tmp_path / "tsp"
    data.mkdir()
    rng = np.random.default_rng(11)
    write_tsp(data / "nine.tsp", np.round(rng.uniform(0, 100, size=(9, 2)), 3))
    write_tsp(data / "ten.tsp", np.round(rng.uniform(0, 100, size=(10, 2)), 3))
    stored, page = tmp_path / "r.json", tmp_path / "tsp_routes.md"
    args = ["--data", str(data), "--no-random", "--optima", str(tmp_path / "o.json")]
    args += ["--ortools-seconds", "0.2", "--json", str(stored), "--md", str(page)]
    assert tsp_routes.main([*args, "--no-progress"]) == 0
    result = json.loads(stored.read_text())
    assert [row["instance"] for row in result["rows"]] == ["nine", "ten"]
    for row in result["rows"]:
        assert row["optimum"] <= row["ours"] + 1e-9 and row["ours"] <= row["fac"] + 1e-9
        assert row["ours_pct"] <= tsp_routes.TARGET
        assert row["optimum"] <= row["ortools"] + 1e-6
    assert result["command"].startswith("python bench/tsp_routes.py --data")
    again = tmp_path / "again"
    assert tsp_routes.main([*args, "--replay", str(stored), "--render-to", str(again)]) == 0
    assert (again / "tsp_routes.md").read_text() == page.read_text()
    capsys.readouterr()


def test_bad_input_exits_2_with_the_file_named(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "bad.tsp").write_text("NAME : bad\nDIMENSION : two\nNODE_COORD_SECTION\nEOF\n")
    assert tsp_routes.main(["--data", str(tmp_path), "--no-random", "--no-progress"]) == 2
    assert "bad.tsp:2" in capsys.readouterr().err
    assert tsp_routes.main(["--data", str(tmp_path / "none"), "--no-progress"]) == 2
    assert "none: not a folder" in capsys.readouterr().err
    assert tsp_routes.main(["--replay", str(tmp_path / "bad.tsp")]) == 2
    assert "not a stored result" in capsys.readouterr().err


def test_only_small_tsplib_files_are_taken(tmp_path: Path) -> None:
    write_tsp(tmp_path / "small.tsp", np.arange(20.0).reshape(10, 2))
    write_tsp(tmp_path / "large.tsp", np.arange(302.0).reshape(151, 2))
    assert [item.name for item in tsplib_instances([tmp_path])] == ["small"]
