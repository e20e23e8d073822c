"""Bad input gets a located error (FILE:LINE: FIELD: problem) or a warning, never a
traceback or a hang: one test per class of malformed scenario or option."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from sim.lint import scenario_warnings
from sim.outputs import Overrides, prepare
from sim.runner import run_scenario
from sim.scenario import ScenarioError, load_scenario

SCENARIOS = Path(__file__).parent.parent / "scenarios"
S1 = (SCENARIOS / "realrobot_s1.yaml").read_text()
HEAVY = (SCENARIOS / "heavy_box.yaml").read_text()
FIRST_TASK = "{id: 0, type: VISIT, relinfo: {location: [0.6, 0.9]}}"


def _write(tmp_path: Path, text: str, name: str = "bad.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _error(tmp_path: Path, text: str) -> str:
    path = _write(tmp_path, text)
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    return str(caught.value)


def _edit(text: str, old: str, new: str) -> str:
    assert old in text
    return text.replace(old, new, 1)


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    command = [sys.executable, "-m", "demircf", *args]
    return subprocess.run(command, capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize(
    ("text", "where"),
    [
        (_edit(S1, "start: [0.2, 0.2]", "start: [.nan, 0.2]"), "mission.robots[0].start[0]"),
        (_edit(HEAVY, "size: [0.2, 0.2]", "size: [.inf, 0.2]"), "world.boxes[0].size[0]"),
        (_edit(HEAVY, "mass: 0.15", "mass: .nan"), "world.boxes[0].mass"),
        (_edit(S1, "silence: 10", "silence: .nan"), "timing.silence"),
        (_edit(S1, "radius: 0.035", "radius: -.inf"), "bodies.radius"),
        (S1 + "tick: .nan\n", "tick"),
        (_edit(S1, "time_limit: 400", "time_limit: .inf"), "time_limit"),
    ],
)
def test_nan_and_infinity_are_located_errors(tmp_path: Path, text: str, where: str) -> None:
    message = _error(tmp_path, text)
    assert f": {where}: must be a finite number" in message
    assert message.startswith(str(tmp_path / "bad.yaml") + ":")


def test_infinity_means_no_limit_where_it_can(tmp_path: Path) -> None:
    text = _edit(S1, "radio: {baud: 9600,", "radio: {range_m: .inf, baud: .inf,")
    assert load_scenario(_write(tmp_path, text)).radio.baud == float("inf")


def test_time_limit_option_must_be_finite_and_bounded(tmp_path: Path) -> None:
    for value in ("nan", "inf", "-5", "1e12"):
        done = _cli("run", str(SCENARIOS / "realrobot_s1.yaml"), "--time-limit", value)
        assert done.returncode == 2 and "--time-limit must be" in done.stderr, value
        assert "Traceback" not in done.stderr


def test_exponent_floats_are_numbers(tmp_path: Path) -> None:
    text = _edit(S1, "time_limit: 400", "time_limit: 4e2")
    text = _edit(text, "speed: 0.05, start: [0.2", "speed: 5e-2, start: [0.2")
    scenario = load_scenario(_write(tmp_path, text))
    assert scenario.time_limit == 400.0 and scenario.mission.robots[0].speed == 0.05


@pytest.mark.parametrize(
    ("obstacle", "problem"),
    [
        ("{polygon: [[1.2, 1.2], [1.6, 1.2], [1.4, 1.3], [1.6, 1.6], [1.2, 1.6]]}", "not convex"),
        ("{polygon: [[1.2, 1.2], [1.6, 1.6], [1.6, 1.2], [1.2, 1.6]]}", "not convex"),
        ("{polygon: [[1.2, 1.2], [1.4, 1.4], [1.6, 1.6]]}", "collinear"),
        ("{polygon: [[1.5, 1.0], [1.6, 1.4], [1.2, 1.1], [1.8, 1.1], [1.4, 1.4]]}", "not convex"),
        ("{rect: [1.5, 1.5, 1.2, 1.2]}", "x0 < x1"),
    ],
)
def test_obstacles_must_be_simple_convex_polygons(
    tmp_path: Path, obstacle: str, problem: str
) -> None:
    message = _error(tmp_path, S1 + f"world:\n  obstacles:\n    - {obstacle}\n")
    line = len(S1.splitlines()) + 3
    assert f"bad.yaml:{line}: world.obstacles[0]: " in message and problem in message


def test_duplicate_body_ids_are_located_errors(tmp_path: Path) -> None:
    box = "    - {id: box1, at: [1.0, 1.5], size: [0.2, 0.2], mass: 0.15, mu: 0.5}"
    twice = _edit(HEAVY, box, box + "\n    - {id: box1, at: [2.0, 1.0], size: [0.2, 0.2], mass: 1}")
    assert "world: duplicate body id 'box1' (in world.boxes and world.boxes)" in _error(
        tmp_path, twice
    )
    robot_named = _edit(HEAVY, "{id: box1, at", "{id: R1, at").replace("object: box1", "object: R1")
    assert "duplicate body id 'R1' (in robots and world.boxes)" in _error(tmp_path, robot_named)


def test_a_robot_too_big_for_the_world_or_inside_an_obstacle(tmp_path: Path) -> None:
    big = _error(tmp_path, _edit(S1, "radius: 0.035", "radius: 5"))
    assert "mission.robots[0].start: robot R1 (radius 5)" in big and "does not fit" in big
    filled = _error(tmp_path, S1 + "world:\n  obstacles:\n    - {rect: [0, 0, 2, 2]}\n")
    assert "robot R1 starts inside world.obstacles[0]" in filled


@pytest.mark.parametrize(
    ("task", "problem"),
    [
        ("{id: 0, type: DELIVER, relinfo: {object: p, destination: [1, 1]}}", "no world item"),
        ("{id: 0, type: INTERCEPT, relinfo: {object: d1}}", "which is no diver"),
        ("{id: 0, type: COVER}", "needs an area"),
        ("{id: 0, type: SEARCH}", "needs a location"),
        ("{id: 0, type: MOVE, relinfo: {object: crate, destination: [1, 1]}}", "no world box"),
    ],
)
def test_controllers_without_what_they_work_on(tmp_path: Path, task: str, problem: str) -> None:
    message = _error(tmp_path, _edit(S1, FIRST_TASK, task))
    assert problem in message and "bad.yaml:" in message


HOMELAND = (SCENARIOS / "homeland_security.yaml").read_text()
HOMELAND_AREA = "relinfo: {area: [[0, 10], [100, 10], [100, 90], [0, 90]]}"


@pytest.mark.parametrize(
    ("old", "new", "problem"),
    [
        (HOMELAND_AREA, "relinfo: {location: [50, 50]}", "task 0 (SEARCH) needs an area"),
        (
            HOMELAND_AREA,
            "relinfo: {area: [[0, 10], [8, 10], [8, 18]]}",
            "relinfo.area: task 0 (SEARCH): the area holds no interest point of the 20 grid",
        ),
        ("shots: 1", "shots: 0", "world.divers[0].shots: 0 is less than the minimum of 1"),
        ("{SEARCH: search}", "{SEARCH: sweep}", "controllers.SEARCH: 'sweep' is not one of"),
    ],
)
def test_a_split_search_without_a_searchable_area_is_refused(
    tmp_path: Path, old: str, new: str, problem: str
) -> None:
    message = _error(tmp_path, _edit(HOMELAND, old, new))
    assert problem in message and "bad.yaml:" in message


HOMELAND_SEARCH = "    - {id: 0, type: SEARCH, reqcap: [SIDE_SCAN_SONAR], reqno: 1,"


@pytest.mark.parametrize(
    ("extra", "field", "problem"),
    [
        (
            HOMELAND_SEARCH.replace("id: 0", "id: 7") + " relinfo: {area: [[0, 10], [50, 10], "
            "[50, 50], [0, 50]]}}\n",
            "mission.tasks[1].reqno",
            "task 7 (SEARCH): a mission splits one search task of reqno 1 into instances, "
            "and task 0 is already one",
        ),
        (
            "",
            "mission.tasks[0].reqno",
            "task 0 (SEARCH): a search task of reqno 1 is split into instances like the "
            "survey's regions",
        ),
    ],
)
def test_instance_searches_one_per_mission_and_not_beside_regions(
    tmp_path: Path, extra: str, field: str, problem: str
) -> None:
    """§6.4: a Search task of reqno 1 is cut into instance tasks by the survey's
    machinery, so a mission has one, and none beside the MCM regions variant."""
    text = _edit(HOMELAND, HOMELAND_AREA + "}\n", HOMELAND_AREA + "}\n" + extra)
    if not extra:
        text += "mcm: {variant: regions}\n"
    message = _error(tmp_path, text)
    assert f"{field}: {problem}" in message and "bad.yaml:" in message


def test_a_bad_homeland_scenario_exits_2_without_a_traceback(tmp_path: Path) -> None:
    text = _edit(HOMELAND, HOMELAND_AREA, "relinfo: {location: [50, 50]}")
    line = next(k for k, row in enumerate(text.splitlines(), 1) if "location: [50, 50]" in row)
    done = _cli("run", str(_write(tmp_path, text)), "--no-render", "--out", str(tmp_path / "o"))
    assert done.returncode == 2 and "Traceback" not in done.stderr
    where = f"bad.yaml:{line}: mission.tasks[0].relinfo: task 0 (SEARCH) needs an area"
    assert where in done.stderr


def test_visit_without_location_and_task_inside_an_obstacle_are_warned(tmp_path: Path) -> None:
    text = _edit(S1, FIRST_TASK, "{id: 0, type: VISIT}")
    text += "world:\n  obstacles:\n    - {rect: [1.4, 1.3, 1.6, 1.5]}\n"
    warnings = scenario_warnings(load_scenario(_write(tmp_path, text)))
    assert any("task 0 (VISIT) has no relinfo.location" in w for w in warnings)
    assert any(
        "task 3 (VISIT): its location" in w and "inside world.obstacles[0]" in w for w in warnings
    )
    done = _cli("run", str(tmp_path / "bad.yaml"), "--no-render", "--out", str(tmp_path / "o"))
    assert "warning: task 0 (VISIT) has no relinfo.location" in done.stderr


def test_online_tasks_must_lie_in_the_world_and_need_only_a_point() -> None:
    path = SCENARIOS / "realrobot_s1.yaml"
    with pytest.raises(ScenarioError, match=r"faults\[0\]: the online task's location"):
        prepare(path, Overrides(faults=("task:VISIT@10:99,99",)))
    with pytest.raises(ScenarioError, match="an online DELIVER task needs more than a location"):
        prepare(path, Overrides(faults=("task:DELIVER@10:1,1",)))


def test_robots_option_that_drops_a_faulted_robot_or_a_capability() -> None:
    path = SCENARIOS / "naval_mcm_ci.yaml"
    with pytest.raises(
        ScenarioError, match=r"faults\[1\]\.robot: with --robots 2: no robot 'UUV4'"
    ):
        prepare(path, Overrides(robots=2))
    with pytest.raises(ScenarioError, match="with --robots 1: reqno 2 exceeds the 1 robot"):
        prepare(SCENARIOS / "heavy_box.yaml", Overrides(robots=1))
    with pytest.raises(
        ScenarioError, match=r"discover\[0\]\.reqcap: with --robots 4: no robot has CAMERA"
    ):
        prepare(path, Overrides(robots=4))


def test_an_unwritable_out_folder_is_refused_before_the_run() -> None:
    done = _cli("run", str(SCENARIOS / "realrobot_s1.yaml"), "--out", f"{__file__}/out")
    assert done.returncode == 2 and "cannot write there" in done.stderr
    assert "completed=" not in done.stdout


def test_sweep_seeds_are_bounded() -> None:
    done = _cli("sweep", str(SCENARIOS / "realrobot_s1.yaml"), "--seeds", "1..100000000000")
    assert done.returncode == 2 and "a sweep runs 1 to 10000" in done.stderr


def test_alias_bombs_and_deep_nesting_are_refused(tmp_path: Path) -> None:
    rows = ["a: &a [x, x, x, x, x, x, x, x, x]"]
    for prev, name in zip("abcdefgh", "bcdefghi", strict=True):
        rows.append(f"{name}: &{name} [{', '.join([f'*{prev}'] * 9)}]")
    bomb = _error(tmp_path, "\n".join(rows) + "\n")
    assert "the document expands to more than 1000000 values" in bomb
    deep = _error(tmp_path, "scenario: 1\nmission: " + "[" * 100 + "]" * 100 + "\n")
    assert "nests deeper than 64 levels" in deep


def _many(tasks: int, robots: int, deps: int) -> str:
    lines = ["scenario: 1", "mission:", "  version: 1", "  world: {width: 50, height: 50}"]
    lines.append("  robots:")
    lines += [
        f"    - {{id: R{r}, speed: 0.5, start: [{1 + r % 40}, {1 + r // 40}]}}"
        for r in range(robots)
    ]
    lines.append("  tasks:")
    for t in range(tasks):
        deplist = ", ".join(f"H{d}" for d in range(max(0, t - deps), t))
        where = f"[{1 + t % 45}, {1 + (t // 45) % 45}]"
        lines.append(
            f"    - {{id: {t}, type: VISIT, deplist: [{deplist}], relinfo: {{location: {where}}}}}"
        )
    return "\n".join([*lines, "time_limit: 20"]) + "\n"


@pytest.mark.timeout(120)
def test_two_thousand_tasks_with_dependencies_load_and_too_many_are_refused(
    tmp_path: Path,
) -> None:
    scenario = load_scenario(_write(tmp_path, _many(2000, 3, 10)))
    assert len(scenario.mission.tasks) == 2000
    assert scenario.mission.hard_predecessors(1999) == frozenset(range(1989, 1999))
    message = _error(tmp_path, _many(2000, 3, 40))
    assert "mission.tasks: 79180 dependencies in all, more than 50,000" in message


def test_teams_too_large_to_simulate_are_refused_with_a_reason(tmp_path: Path) -> None:
    message = _error(tmp_path, _many(2000, 200, 0))
    assert "mission.robots: 200 robots, more than the 50 the simulator runs" in message
    message = _error(tmp_path, _many(2000, 30, 0))
    assert "30 robots x 2000 tasks = 60,000 pairs" in message
    done = _cli("run", str(SCENARIOS / "realrobot_s1.yaml"), "--robots", "1000")
    assert done.returncode == 2 and "--robots must be in 1..50" in done.stderr


def test_tiny_ticks_and_steps_are_refused(tmp_path: Path) -> None:
    assert "dt: dt 0.05 exceeds the tick 1e-07" in _error(tmp_path, S1 + "tick: 1.0e-7\n")
    message = _error(tmp_path, S1 + "dt: 1.0e-7\n")
    assert "time_limit / dt = 4e+09 physics steps, more than 2,000,000" in message
    with pytest.raises(ScenarioError, match="physics steps"):
        prepare(SCENARIOS / "realrobot_s1.yaml", Overrides(time_limit=86_400 * 2))


def test_a_run_with_no_task_achieved_never_completes(tmp_path: Path) -> None:
    walled = (SCENARIOS / "walled_target.yaml").read_text()
    only = _edit(walled, "    - {id: 0, type: VISIT, relinfo: {location: [1.0, 4.0]}}\n", "")
    only = _edit(only, "    - {id: 1, type: VISIT, relinfo: {location: [4.0, 4.0]}}\n", "")
    only = _edit(only, "{id: 2, type: VISIT", "{id: 0, type: VISIT")
    summary = run_scenario(load_scenario(_write(tmp_path, only)), 1).summary
    assert summary["tasks_unachievable"] == [0]
    assert not summary["completed"] and summary["tasks_achieved"] == 0


def test_mcm_variant_must_be_known_and_regions_need_waypoints(tmp_path: Path) -> None:
    message = _error(tmp_path, S1 + "mcm: {variant: region}\n")
    assert message.startswith(str(tmp_path / "bad.yaml") + ":")
    assert ": mcm.variant: 'region' is not one of ['regions', 'waypoints']" in message
    message = _error(tmp_path, HEAVY + "mcm: {variant: regions}\n")
    assert ": mcm.variant: the regions variant needs VISIT tasks" in message
    assert ": mcm.dwell: " in _error(tmp_path, S1 + "mcm: {dwell: -1}\n")
    assert ": mcm.local_search: " in _error(tmp_path, S1 + "mcm: {local_search: -5}\n")
