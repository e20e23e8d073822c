"""Random user missions: seeded draws, every draw valid and feasible, the command and the
bench, a short smoke run, and bad arguments."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from bench.user_missions import main as bench_main
from demircf.cli.main import main as cli_main
from sim.mission_draw import ROBOTS, TASKS, draw_scenario, factors, problems, to_yaml
from sim.scenario import load_scenario
from sim.user_campaign import draw_user_cases

ROOT = Path(__file__).parent.parent


def test_the_same_seed_draws_the_same_yaml() -> None:
    assert to_yaml(draw_scenario(11)) == to_yaml(draw_scenario(11))
    assert to_yaml(draw_scenario(11)) != to_yaml(draw_scenario(12))


def test_the_same_master_seed_draws_the_same_cases(tmp_path: Path) -> None:
    first = draw_user_cases(3, 5, tmp_path / "a")
    again = draw_user_cases(3, 5, tmp_path / "b")
    assert [(c.seed, f) for c, f in first] == [(c.seed, f) for c, f in again]
    for (case, _), (other, _) in zip(first, again, strict=True):
        assert Path(case.scenario).read_text() == Path(other.scenario).read_text()


def test_every_drawn_mission_validates_and_is_feasible(tmp_path: Path) -> None:
    seen: dict[str, set[str]] = {"radio": set(), "timing": set(), "crash": set()}
    for seed in range(30):
        document = draw_scenario(seed)
        path = tmp_path / f"{seed}.yaml"
        path.write_text(to_yaml(document), encoding="utf-8")
        scenario = load_scenario(path)
        assert problems(scenario) == [], (seed, problems(scenario))
        assert ROBOTS[0] <= len(scenario.mission.robots) <= ROBOTS[1]
        assert TASKS[0] <= len(scenario.mission.tasks) <= TASKS[1]
        for name, values in seen.items():
            values.add(factors(document)[name])
    assert all(len(values) == 2 for values in seen.values()), seen
    assert cli_main(["validate", *map(str, sorted(tmp_path.glob("*.yaml")))]) == 0


@pytest.mark.parametrize(
    "command",
    [
        [sys.executable, "-m", "demircf", "campaign", "--help"],
        [sys.executable, "-m", "bench.user_missions", "--help"],
    ],
)
def test_help(command: list[str]) -> None:
    done = subprocess.run(command, capture_output=True, text=True, cwd=ROOT, check=False)
    assert done.returncode == 0
    assert "random" in done.stdout


def test_a_two_run_smoke_campaign(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    args = ["campaign", "--missions", "random", "--runs", "2", "--time-limit", "40"]
    code = cli_main([*args, "--repeat", "0", "--out", str(out)])
    assert code in (0, 1)
    document = json.loads((out / "user_missions.json").read_text(encoding="utf-8"))
    assert len(document["records"]) == 2
    assert {row["factor"] for row in document["table"]["rows"]} >= {"radio", "timing", "types"}
    for row in document["records"]:
        assert row["outcome"]["status"]
        assert "exception" not in row["oracles"]
    assert len(document["failures"]) == sum(1 for r in document["records"] if r["oracles"])
    for saved in document["failures"]:
        replay = json.loads(Path(saved).read_text(encoding="utf-8"))
        assert load_scenario(replay["scenario"]).time_limit == 40
    assert "| radio |" in capsys.readouterr().out
    md = tmp_path / "report.md"
    assert bench_main(["--from", str(out / "user_missions.json"), "--md", str(md)]) == 0
    assert "| **all** |" in md.read_text(encoding="utf-8")


@pytest.mark.parametrize(
    "args",
    [
        ["--runs", "0"],
        ["--jobs", "0"],
        ["--time-limit", "-1"],
        ["--classes", "crash"],
        [str(ROOT / "scenarios" / "heavy_box.yaml")],
    ],
)
def test_bad_arguments_exit_2(
    args: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = cli_main(["campaign", "--missions", "random", "--out", str(tmp_path), *args])
    assert code == 2
    error = capsys.readouterr().err
    assert error.startswith("demircf campaign: ") and "Traceback" not in error


def test_time_limit_needs_random_missions(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli_main(["campaign", "--time-limit", "10"]) == 2
    assert "--missions random" in capsys.readouterr().err


@pytest.mark.parametrize("args", [["--runs", "0"], ["--jobs", "x"], ["--time-limit", "0"]])
def test_bench_bad_arguments_exit_2(args: list[str]) -> None:
    command = [sys.executable, "-m", "bench.user_missions", *args]
    done = subprocess.run(command, capture_output=True, text=True, cwd=ROOT, check=False)
    assert done.returncode == 2
    assert "Traceback" not in done.stderr and "bench/user_missions.py" in done.stderr
