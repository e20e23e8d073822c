"""bench/mtrp.py and its parts: exact optima, baselines, the report of a quick run."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import pytest

from bench.mtrp import main
from bench.mtrp_baselines import prim, ssi
from bench.mtrp_instances import Instance, OptimumCache, generate, optimum, path_cost
from demircf.mission.model import Objective


def brute_force(instance: Instance) -> float:
    """The least total open path over every assignment and order (tiny instances only)."""
    best = math.inf
    for order in itertools.permutations(range(instance.targets)):
        for cuts in itertools.product(range(instance.robots), repeat=instance.targets):
            routes: list[list[int]] = [[] for _ in range(instance.robots)]
            for target, robot in zip(order, cuts, strict=True):
                routes[robot].append(target)
            best = min(best, path_cost(instance, routes))
    return best


@pytest.mark.parametrize(("robots", "targets", "index"), [(1, 5, 0), (2, 5, 1), (3, 4, 2)])
def test_the_integer_program_finds_the_brute_force_optimum(
    robots: int, targets: int, index: int
) -> None:
    instance = generate(robots, targets, index)
    found = optimum(instance)
    assert found.value == pytest.approx(brute_force(instance))
    assert sorted(t for route in found.routes for t in route) == list(range(targets))
    assert path_cost(instance, found.routes) == pytest.approx(found.value)


def test_instances_repeat_with_the_seed_and_differ_between_cells() -> None:
    a, b = generate(3, 20, 4, seed=7), generate(3, 20, 4, seed=7)
    assert (a.points == b.points).all() and (a.starts == b.starts).all()
    assert not (generate(3, 20, 5, seed=7).points == a.points).all()
    assert a.points.min() >= 0 and a.points.max() <= 100


@pytest.mark.parametrize("index", range(3))
def test_baselines_visit_every_target_once_and_are_never_below_the_optimum(index: int) -> None:
    instance = generate(3, 12, index)
    best = optimum(instance).value
    for routes in (prim(instance, False), prim(instance, True), ssi(instance, Objective.PATH)):
        assert sorted(t for route in routes for t in route) == list(range(12))
        assert path_cost(instance, routes) >= best - 1e-6


def test_the_cache_refuses_another_seed(tmp_path: Path) -> None:
    path = tmp_path / "optima.json"
    OptimumCache(path, seed=0).get(generate(1, 4, 0))
    assert "r1-t4-0" in json.loads(path.read_text())["optima"]
    with pytest.raises(ValueError, match="seed"):
        OptimumCache(path, seed=1)


def test_a_quick_run_writes_the_report_plots_and_json(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out, records = tmp_path / "results", tmp_path / "runs.json"
    argv = ["--quick", "--instances", "1", "--out", str(out), "--json", str(records)]
    argv += ["--methods", "PRIM-SD", "SSI", "DEMiR-CF CC", "DEMiR-CF insertion", "--no-progress"]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "Fig. 5.12" in text and "Fig. 5.15" in text
    assert (out / "mtrp.md").read_text() == text
    for figure in ("5_11", "5_12", "5_13", "5_14", "5_15"):
        assert (out / f"mtrp_fig{figure}.png").stat().st_size > 1000
    runs = json.loads(records.read_text())
    assert {r["method"] for r in runs} >= {"PRIM-SD", "SSI", "DEMiR-CF insertion"}
    for run in runs:
        assert run["ok"], run
        assert run["above_optimum"] >= -1e-6
    again = tmp_path / "again"
    replayed = ["--replay", str(records), "--out", str(again)]
    assert main([*argv[:3], *replayed, *argv[7:]]) == 0
    first = text.split("## Fig. 5.11")[0].split("## Summary")[1]
    assert first in capsys.readouterr().out


def test_an_unknown_method_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--quick", "--methods", "nope"]) == 2
    assert "unknown method" in capsys.readouterr().err


def test_render_to_needs_replay_and_a_bad_decisions_file_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["--quick", "--render-to", str(tmp_path)]) == 2
    assert "--render-to needs --replay" in capsys.readouterr().err
    bad = tmp_path / "decisions.json"
    bad.write_text('{"robots": 3}')
    runs = tmp_path / "runs.json"
    runs.write_text("[]")
    argv = ["--quick", "--replay", str(runs), "--decisions-json", str(bad)]
    assert main(argv) == 2
    assert "not a --decisions-json file of this bench" in capsys.readouterr().err
