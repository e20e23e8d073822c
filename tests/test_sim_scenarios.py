"""Every shipped scenario loads and completes (CI-sized); bad scenarios give file:line errors."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from sim.runner import run_scenario
from sim.scenario import ScenarioError, load_scenario

SCENARIOS = Path(__file__).parent.parent / "scenarios"
COMPLETING = [
    "reference",
    "mtrp_3x10",
    "walled_target",
    "heavy_box",
    *(f"realrobot_s{k}" for k in range(1, 6)),
]


@pytest.mark.parametrize("name", COMPLETING)
def test_scenario_completes(name: str) -> None:
    summary = run_scenario(load_scenario(SCENARIOS / f"{name}.yaml"), seed=1).summary
    assert summary["completed"]
    unachievable = summary["tasks_unachievable"]
    assert summary["tasks_achieved"] + len(unachievable) == summary["tasks_total"]
    assert (unachievable == [2]) == (name == "walled_target")


@pytest.mark.parametrize("name", ["reference", "realrobot_s3", "realrobot_s5"])
def test_a_crashed_robot_s_task_is_re_done_by_another(name: str) -> None:
    summary = run_scenario(load_scenario(SCENARIOS / f"{name}.yaml"), seed=1).summary
    (crash,) = [m for m in summary["faults"]["applied"] if m["kind"] == "crash"]
    assert crash["executing"] is not None
    assert crash["robot"] not in summary["achievers"][str(crash["executing"])]


@pytest.mark.parametrize("name", ["realrobot_s2", "realrobot_s4"])
def test_a_robot_fails_right_after_its_first_task(name: str) -> None:
    summary = run_scenario(load_scenario(SCENARIOS / f"{name}.yaml"), seed=1).summary
    (crash,) = [m for m in summary["faults"]["applied"] if m["kind"] == "crash"]
    done = [t for t, team in summary["achievers"].items() if crash["robot"] in team]
    assert crash["why"] == "after task 1" and len(done) == 1


def test_every_scenario_file_loads() -> None:
    for path in sorted(SCENARIOS.glob("*.yaml")):
        assert load_scenario(path).mission.tasks, path


def _bad(tmp_path: Path, text: str) -> str:
    path = tmp_path / "bad.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    return str(caught.value)


MISSION = """mission:
  version: 1
  robots: [{id: R1, speed: 0.1, start: [0.5, 0.5]}]
  tasks: [{id: 0, type: VISIT, relinfo: {location: [1, 1]}}]
"""


def test_errors_name_file_line_and_field(tmp_path: Path) -> None:
    message = _bad(tmp_path, "scenario: 1\n" + MISSION + "radio: {loss: 2}\n")
    assert message.startswith(f"{tmp_path / 'bad.yaml'}:6: radio.loss: ")
    message = _bad(
        tmp_path, "scenario: 1\n" + MISSION + "faults:\n  - {kind: crash, robot: R9, at: 1}\n"
    )
    assert ":7: faults[0].robot: no robot 'R9'" in message
    message = _bad(tmp_path, "scenario: 1\nmission:\n  version: 1\n  robots: []\n  tasks: 3\n")
    assert ":5: mission.tasks" in message


def test_the_command_exits_2_without_a_traceback(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text("scenario: 1\n" + MISSION + "time_limit: -1\n", encoding="utf-8")
    done = subprocess.run(
        [sys.executable, "-m", "demircf", "run", str(path), "--no-render"],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 2
    assert ":6: time_limit:" in done.stderr and "Traceback" not in done.stderr
    bad_fault = [sys.executable, "-m", "demircf", "run", str(SCENARIOS / "reference.yaml")]
    done = subprocess.run([*bad_fault, "--fault", "crash:R1"], capture_output=True, text=True)
    assert done.returncode == 2 and "Traceback" not in done.stderr
