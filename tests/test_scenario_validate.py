"""`demircf validate` on scenario files: the shipped ones pass, each rule beyond the
schema rejects or warns about a bad file at its line, and a good file is accepted."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import pytest

from demircf.runtime.agent import Timing
from sim.catalogue import SCENARIO_FOLDER
from sim.faults import FaultSchedule, parse_fault
from sim.lint import lint
from sim.scenario import ScenarioError, load_scenario, scenario_schema

GOOD = """\
scenario: 1
mission:
  version: 1
  world: {width: 3.0, height: 3.0}
  capabilities: [BUMPER]
  robots:
    - {id: R1, capabilities: [BUMPER], speed: 0.1, start: [0.4, 1.2]}
    - {id: R2, capabilities: [BUMPER], speed: 0.1, start: [0.4, 1.8]}
    - {id: R3, capabilities: [BUMPER], speed: 0.1, start: [0.4, 2.4]}
  tasks:
    - {id: 0, type: MOVE, reqcap: [BUMPER], reqno: 2,
       relinfo: {object: box1, location: [1.0, 1.5], destination: [2.2, 1.5]}}
    - {id: 1, type: VISIT, relinfo: {location: [2.5, 0.5]}}
    - {id: 2, type: DELIVER, relinfo: {object: parcel, destination: [2.5, 2.5]}}
world:
  obstacles:
    - {rect: [1.4, 0.2, 1.6, 0.6]}
  boxes:
    - {id: box1, at: [1.0, 1.5], size: [0.2, 0.2], mass: 0.15, mu: 0.5}
  items:
    - {id: parcel, at: [2.0, 0.5], radius: 0.04, mass: 0.2}
faults:
  - {kind: crash, robot: R3, at: 30}
  - {kind: task, task: 1, at: 20}
time_limit: 300
"""


def _file(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "scenario.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def _edit(old: str, new: str) -> str:
    assert old in GOOD
    return GOOD.replace(old, new, 1)


def _line(text: str, fragment: str) -> int:
    return next(k for k, row in enumerate(text.splitlines(), 1) if fragment in row)


def _validate(*args: str) -> subprocess.CompletedProcess[str]:
    command = [sys.executable, "-m", "demircf", "validate", *args]
    return subprocess.run(command, capture_output=True, text=True, timeout=120)


def test_every_shipped_scenario_validates_without_warnings() -> None:
    files = sorted(str(path) for path in SCENARIO_FOLDER.glob("*.yaml"))
    done = _validate(*files)
    assert done.returncode == 0, done.stderr
    assert done.stdout.count(": ok (scenario: ") == len(files) == 18
    assert done.stderr == ""


def test_a_good_scenario_is_accepted_without_warnings(tmp_path: Path) -> None:
    scenario = load_scenario(_file(tmp_path, GOOD))
    assert lint(scenario) == []
    assert scenario.items[0].radius == 0.04 and scenario.items[0].mass == 0.2
    done = _validate(str(tmp_path / "scenario.yaml"), "--json")
    (report,) = json.loads(done.stdout)
    assert done.returncode == 0 and report["ok"] and report["kind"] == "scenario"
    assert report["tasks"] == 3 and report["warnings"] == []


@pytest.mark.parametrize(
    ("old", "new", "fragment", "field", "problem"),
    [
        (
            "at: [1.0, 1.5], size",
            "at: [2.95, 1.5], size",
            "box1, at",
            "world.boxes[0].at",
            "box box1 (0.2 x 0.2) at [2.95, 1.5] does not lie inside the 3 x 3 world",
        ),
        (
            "destination: [2.2, 1.5]",
            "destination: [1.5, 0.4]",
            "destination: [1.5, 0.4]",
            "mission.tasks[0].relinfo.destination",
            "task 0 pushes its box to [1.5, 0.4], inside world.obstacles[0]: it can never "
            "get there",
        ),
        (
            "{id: parcel, at: [2.0, 0.5]",
            "{id: parcel, at: [4.0, 0.5]",
            "id: parcel",
            "world.items[0].at",
            "parcel at [4.0, 0.5] lies outside the 3 x 3 world",
        ),
    ],
)
def test_files_that_cannot_work_are_located_errors(
    tmp_path: Path, old: str, new: str, fragment: str, field: str, problem: str
) -> None:
    text = _edit(old, new)
    path = _file(tmp_path, text)
    with pytest.raises(ScenarioError):
        load_scenario(path)
    done = _validate(str(path))
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert f"{path}:{_line(text, fragment)}: {field}: {problem}" in done.stderr


@pytest.mark.parametrize(
    ("old", "new", "fragment", "field", "warning"),
    [
        (
            "{kind: task, task: 1, at: 20}",
            "{kind: task, task: 1, at: 400}",
            "at: 400",
            "faults[1].at",
            "after the time limit of 300 s: it is still to come when the run stops",
        ),
        (
            "{kind: crash, robot: R3, at: 30}",
            "{kind: crash, robot: R3, at: 30}\n  - {kind: crash, robot: R2, after_tasks: 1}",
            "{id: 0, type: MOVE",
            "mission.tasks[0].reqno",
            "the crashes of R2 (after 1 task(s)), R3 (at 30 s) leave 1",
        ),
        (
            "start: [0.4, 1.8]",
            "start: [0.4, 1.23]",
            "start: [0.4, 1.23]",
            "mission.robots[1].start",
            "robot R2 starts 0.03 m from R1, on its body",
        ),
        (
            "start: [0.4, 2.4]",
            "start: [1.05, 1.5]",
            "start: [1.05, 1.5]",
            "mission.robots[2].start",
            "robot R3 starts on box box1",
        ),
        (
            "location: [2.5, 0.5]",
            "location: [1.5, 0.3]",
            "location: [1.5, 0.3]",
            "mission.tasks[1].relinfo.location",
            "lies inside world.obstacles[0]: no robot can reach it, so the first that tries "
            "finds the task unachievable",
        ),
        (
            "location: [2.5, 0.5]",
            "location: [3.0, 0.5]",
            "location: [3.0, 0.5]",
            "mission.tasks[1].relinfo.location",
            "outside the 3 x 3 world or on its wall",
        ),
        (
            "mass: 0.15, mu: 0.5",
            "mass: 0.05, mu: 0.5",
            "{id: 0, type: MOVE",
            "mission.tasks[0].reqno",
            "it needs no coalition of 2",
        ),
        (
            "mass: 0.15, mu: 0.5",
            "mass: 0.5, mu: 0.5",
            "{id: 0, type: MOVE",
            "mission.tasks[0].reqno",
            "they cannot move it",
        ),
    ],
)
def test_files_that_misbehave_are_located_warnings(
    tmp_path: Path, old: str, new: str, fragment: str, field: str, warning: str
) -> None:
    text = _edit(old, new)
    path = _file(tmp_path, text)
    load_scenario(path)  # it loads and runs
    done = _validate(str(path))
    assert done.returncode == 0 and "1 warning)" in done.stdout, done.stderr
    expected = f"{path}:{_line(text, fragment)}: {field}: warning: "
    assert expected in done.stderr and warning in done.stderr, done.stderr


def test_a_mission_file_still_validates_and_a_bad_one_exits_2(tmp_path: Path) -> None:
    missions = sorted(str(p) for p in (SCENARIO_FOLDER.parent / "examples/missions").glob("*"))
    done = _validate(*missions)
    assert done.returncode == 0 and done.stdout.count(": ok (") == len(missions)
    bad = tmp_path / "m.yaml"
    bad.write_text("version: 1\nrobots: []\n", encoding="utf-8")
    done = _validate(str(bad))
    assert done.returncode == 2 and "Traceback" not in done.stderr and str(bad) in done.stderr


def test_a_bad_scenario_exits_2_without_a_traceback(tmp_path: Path) -> None:
    path = _file(tmp_path, _edit("time_limit: 300", "time_limit: -3"))
    done = _validate(str(path), "--json")
    (report,) = json.loads(done.stdout)
    assert done.returncode == 2 and not report["ok"] and "Traceback" not in done.stderr
    assert report["errors"][0]["field"] == "time_limit"
    assert report["errors"][0]["line"] == _line(GOOD, "time_limit")


def test_online_tasks_have_one_name_in_files_on_the_command_line_and_in_summaries(
    tmp_path: Path,
) -> None:
    new = "{kind: task, type: VISIT, at: 20, location: [2.0, 2.0]}"
    scenario = load_scenario(_file(tmp_path, _edit("{kind: task, task: 1, at: 20}", new)))
    given = FaultSchedule((parse_fault("task:1@20"), parse_fault("task:VISIT@20:2.0,2.0")))
    assert scenario.faults.faults[1] == given.faults[1]
    assert given.describe() == [
        {"kind": "task", "at": 20.0, "task": 1},
        {"kind": "task", "at": 20.0, "type": "VISIT", "location": (2.0, 2.0)},
    ]
    with pytest.raises(ValueError, match="unknown fault kind 'release'"):
        parse_fault("release:1@20")
    both = _edit("{kind: task, task: 1, at: 20}", "{kind: task, task: 1, type: VISIT, at: 20}")
    with pytest.raises(ScenarioError, match=r"faults\[1\]"):
        load_scenario(_file(tmp_path, both))


def test_every_timing_field_the_docs_point_to_is_in_the_schema() -> None:
    fields = {f.name for f in dataclasses.fields(Timing)}
    assert set(scenario_schema()["properties"]["timing"]["properties"]) == fields
