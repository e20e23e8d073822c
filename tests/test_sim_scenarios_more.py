"""The Naval MCM (§6.2-6.3), homeland security (§6.4) and pick-up/delivery scenarios,
CI-sized, and the box-mailing mission with its diagonal two-robot push."""

from __future__ import annotations

import functools
import math
from collections import Counter
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from demircf.harness.windows import Blackout
from demircf.mission.model import Point
from demircf.planning.regions import REGION_BASE, members
from sim.faults import FaultSchedule
from sim.runner import Result, Run, run_scenario
from sim.scenario import load_scenario
from sim.search_grid import interest_points

SCENARIOS = Path(__file__).parent.parent / "scenarios"


def _run(name: str, loss: float | None = None, time_limit: float | None = None) -> Result:
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    if loss is not None:
        scenario = scenario.with_loss(loss)
    if time_limit is not None:
        scenario = replace(scenario, time_limit=time_limit)
    return run_scenario(scenario, seed=1)


def _done_by(result: Result) -> Counter[str]:
    return Counter(
        r["robot"] for r in result.trace if r["ev"] == "controller" and r["status"] == "done"
    )


def _discoveries(result: Result) -> dict[int, list[str]]:
    """Who sensed each discovered task before hearing of it, in order."""
    found: dict[int, list[str]] = {}
    for record in result.trace:
        if record["ev"] == "discover":
            found.setdefault(record["task"], []).append(record["robot"])
    return found


def _region_cuts(run: Run, result: Result) -> list[tuple[float, str, set[int], set[int]]]:
    """Each cut of regions: when, by whom, the UUV slots it made regions for, and the
    waypoints they hold."""
    assert run.survey is not None
    cuts: dict[tuple[float, str], tuple[set[int], set[int]]] = {}
    for record in result.trace:
        if record["ev"] == "region":
            slots, waypoints = cuts.setdefault((record["t"], record["robot"]), (set(), set()))
            slots.add((record["task"] - REGION_BASE) % run.survey.names.slots)
            waypoints.update(members(run.specs[record["task"]]))
    return [(t, robot, *cut) for (t, robot), cut in cuts.items()]


def test_mcm_regions_are_cut_anew_after_the_crash_and_the_arrival() -> None:
    """§6.3 scenario 3 by regions: UUV3 fails, the others cut the unvisited waypoints
    among themselves; UUV4 arrives, they cut them again with it, and UUV4 cuts its own
    regions once it has heard which waypoints are visited. Every waypoint is visited,
    about once, and the crawlers identify every contact, surveying each for the dwell."""
    scenario = load_scenario(SCENARIOS / "naval_mcm_ci.yaml")
    run = Run(scenario, seed=1)
    result = run.run()
    summary = result.summary
    assert run.survey is not None
    uuv3, uuv4 = (run.survey.uuvs.index(u) for u in ("UUV3", "UUV4"))
    assert summary["completed"] and summary["tasks_achieved"] >= 3
    mcm = summary["mcm"]
    assert mcm["coverage"]["visited"] == mcm["coverage"]["waypoints"] == 25
    assert mcm["coverage"]["visits_mean"] <= 1.1
    assert mcm["identification"]["identified"] == mcm["identification"]["objects"] == 7
    crash, arrive = summary["faults"]["applied"]
    assert crash["robot"] == "UUV3" and arrive["robot"] == "UUV4"
    cuts = _region_cuts(run, result)
    first = [cut for cut in cuts if cut[0] < crash["t"]]
    assert first and all(slots == {0, 1, 2} for _, _, slots, _ in first)
    after_crash = [c for c in cuts if crash["t"] < c[0] < arrive["t"] and c[1] != "UUV3"]
    assert after_crash and all(uuv3 not in slots for _, _, slots, _ in after_crash)
    with_uuv4 = [c for c in cuts if c[0] >= arrive["t"] and uuv4 in c[2] and c[1] != "UUV4"]
    assert with_uuv4  # the others heard UUV4 arrive and made it a region
    own = [c for c in cuts if c[1] == "UUV4"]
    visited_before = {w for w, t in run.coverage.first.items() if t < arrive["t"]}
    assert own and all(
        len(waypoints & visited_before) < len(visited_before) for *_, waypoints in own
    )
    assert mcm["coverage"]["visits_by_robot"]["UUV4"] > 0
    found = _discoveries(result)
    relayed = [t for t in found if not any(robot.startswith("CR") for robot in found[t])]
    assert relayed  # crawlers identified contacts only UUVs sensed: told over the radio
    started = {
        (r["robot"], r["task"]): r["t"]
        for r in result.trace
        if r["ev"] == "controller" and r["status"] == "start"
    }
    for record in result.trace:
        if record["ev"] == "controller" and record["status"] == "done" and record["task"] in found:
            assert record["t"] - started[record["robot"], record["task"]] >= scenario.mcm.dwell


def test_mcm_late_uuv_cuts_its_regions_anew_once_it_hears_the_visited_waypoints() -> None:
    """§6.3 scenario 3: UUV4, out of touch when it arrives, cuts regions knowing no
    waypoint visited; when it hears the others' visit reports it cuts them anew."""
    scenario = load_scenario(SCENARIOS / "naval_mcm_ci.yaml")
    scenario = scenario.with_faults(FaultSchedule((Blackout(("UUV4",), 60.0, 75.0),)))
    run = Run(scenario, seed=1)
    result = run.run()
    assert run.survey is not None
    names = run.survey.names
    own = [
        (r["t"], r["why"], names.visited(r["task"]))
        for r in result.trace
        if r["ev"] == "region" and r["robot"] == "UUV4"
    ]
    assert own[0][:2] == (62.0, "start") and own[0][2] == 0
    news = [cut for cut in own if cut[1] == "news"]
    assert news and news[0][0] >= 75.0 and news[0][2] > 0
    assert result.summary["completed"]
    assert result.summary["mcm"]["coverage"]["visited"] == 25


def test_mcm_waypoint_variant_makes_each_waypoint_a_task() -> None:
    """The per-waypoint variant, kept for comparison: one VISIT task per waypoint."""
    scenario = load_scenario(SCENARIOS / "naval_mcm_ci.yaml")
    scenario = replace(scenario, mcm=replace(scenario.mcm, variant="waypoints"))
    result = run_scenario(scenario, seed=1)
    summary = result.summary
    found = _discoveries(result)
    assert summary["completed"] and summary["tasks_achieved"] == summary["tasks_total"]
    assert summary["tasks_total"] == len(scenario.mission.tasks) + len(result.world.markers)
    assert all(summary["achievers"][str(t)][0].startswith("CR") for t in found)
    assert summary["mcm"]["coverage"]["visited"] == 25
    assert not any(record["ev"] == "region" for record in result.trace)


def test_mcm_without_communication_every_uuv_covers_everything_and_the_mission_fails() -> None:
    """§6.3, loss rate 1: each UUV cuts one region of every waypoint and searches the
    full area; crawlers identify only what their own cameras find in their small areas,
    so the identification mission and the mission stay open."""
    result = _run("naval_mcm_ci", loss=1.0, time_limit=250)
    summary = result.summary
    coverage = summary["mcm"]["coverage"]
    assert not summary["completed"]
    assert all(coverage["visits_by_robot"][uuv] == 25 for uuv in ("UUV1", "UUV2", "UUV4"))
    found = _discoveries(result)
    identified = [t for t in found if str(t) in summary["achievers"]]
    assert 0 < len(identified) < len(result.world.markers)
    assert summary["mcm"]["identification"]["identified"] == len(identified)
    assert all(any(robot.startswith("CR") for robot in found[t]) for t in identified)  # §6.2.3
    assert summary["copies"]["delivered"] == 0


def test_pickup_delivery_brings_every_parcel_to_its_destination() -> None:
    result = _run("pickup_delivery")
    summary = result.summary
    assert summary["completed"] and summary["tasks_achieved"] == summary["tasks_total"] == 20
    for task in result.scenario.mission.tasks:
        if task.type == "DELIVER":
            assert task.relinfo.object is not None and task.relinfo.destination is not None
            here = result.world.position(task.relinfo.object)
            assert math.dist(here, task.relinfo.destination) < 0.1
            assert result.world.items[task.relinfo.object].carrier is None


@dataclass
class _Watched:
    """A run of homeland_security.yaml (seed 1), with the robots' positions tick by tick."""

    run: Run
    result: Result
    track: dict[str, list[tuple[float, Point]]]

    def reached(self, robot: str, point: Point, until: float = math.inf) -> bool:
        """Whether `robot` came within reach of `point` before `until` (a search mark)."""
        reach = 0.5 * self.result.scenario.body(robot).sensor_range
        return any(t < until and math.dist(p, point) <= reach for t, p in self.track[robot])

    def cuts(self) -> list[tuple[float, str, list[set[Point]]]]:
        """Every cut of the search's instances: when, by whom, each instance's points."""
        found: dict[tuple[float, str], list[set[Point]]] = {}
        assert self.run.survey is not None
        points = self.run.survey.points
        for record in self.result.trace:
            if record["ev"] == "region":
                part = {points[w] for w in members(self.run.specs[record["task"]])}
                found.setdefault((record["t"], record["robot"]), []).append(part)
        return [(t, robot, parts) for (t, robot), parts in sorted(found.items())]


@functools.cache
def _homeland() -> _Watched:
    run = Run(load_scenario(SCENARIOS / "homeland_security.yaml"), seed=1)
    track: dict[str, list[tuple[float, Point]]] = {}

    def watch(run: Run) -> None:
        for robot in sorted(run.agents):
            track.setdefault(robot, []).append((run.now, run.world.position(robot)))

    run.observer = watch
    return _Watched(run, run.run(), track)


def _controller(result: Result, robot: str, status: str) -> list[tuple[float, int]]:
    return [
        (r["t"], r["task"])
        for r in result.trace
        if r["ev"] == "controller" and r["robot"] == robot and r["status"] == status
    ]


def _damage(result: Result) -> dict[str, Any]:
    (damage,) = [m for m in result.summary["faults"]["applied"] if m["kind"] == "damage"]
    return damage


def test_homeland_security_search_is_cut_into_one_instance_task_per_auv() -> None:
    """§6.4, Fig. 6.5-6.6: three AUVs, one SEARCH task of reqno 1, which no robot takes
    alone: its interest points are cut into three instance tasks, one per AUV, which
    the auctions hand out one to each AUV."""
    watched = _homeland()
    result, scenario = watched.result, watched.result.scenario
    assert [robot.id for robot in scenario.mission.robots] == ["R1", "R2", "R3"]
    (search,) = scenario.mission.tasks
    assert search.type == "SEARCH" and search.reqno == 1
    assert (scenario.radio.baud, scenario.radio.buffer_bytes) == (9600, 1024)  # the thesis's
    points = set(interest_points(search.relinfo.area, scenario.search_spacing()))
    started = [task for r in ("R1", "R2", "R3") for _, task in _controller(result, r, "start")]
    assert search.id not in started and search.id not in result.summary["achievers"]
    first_at, _, parts = watched.cuts()[0]
    assert len(parts) == 3 and all(parts)
    assert sum(map(len, parts)) == len(points) and set().union(*parts) == points
    firsts = {r: _controller(result, r, "start")[0] for r in ("R1", "R2", "R3")}
    assert all(t > first_at and task >= REGION_BASE for t, task in firsts.values())
    assert len({task for _, task in firsts.values()}) == 3  # one instance each


def test_homeland_security_instances_are_cut_anew_when_r2_leaves_the_search() -> None:
    """§6.4, Fig. 6.7: once R2 is shot, what is still unsearched is cut anew into
    instances among the robots still searching, none of them R2's."""
    watched = _homeland()
    result = watched.result
    damage = _damage(result)
    assert damage["robot"] == "R2"
    hit = float(damage["t"])
    assert watched.run.survey is not None
    points = set(watched.run.survey.points.values())
    at, cutter, parts = next(cut for cut in watched.cuts() if cut[0] > hit)
    assert cutter != "R2" and len(parts) == 2 and all(parts)
    left = set().union(*parts)
    assert left < points
    searched = {p for p in points if any(watched.reached(r, p, at) for r in watched.track)}
    assert left | searched == points
    later = [task for t, task in _controller(result, "R2", "start") if hit < t]
    repair = next(t for t, task in watched.run.specs.items() if task.type == "REPAIR")
    assert later and later[0] == repair  # R2 goes home first


def test_homeland_security_r1_intercepts_the_diver_seen_online() -> None:
    """§6.4, Table 6.2: the first robot whose camera sees the diver creates the INTERCEPT
    task; R1 executes it and catches the diver, and leaves the search meanwhile."""
    watched = _homeland()
    result = watched.result
    seen = [r for r in result.trace if r["ev"] == "discover"]
    (intercept,) = {r["task"] for r in seen}
    assert seen[0]["object"] == "diver1" and seen[0]["t"] > 0
    assert watched.run.specs[intercept].type == "INTERCEPT"
    assert intercept not in {task.id for task in result.scenario.mission.tasks}
    assert result.summary["achievers"][str(intercept)] == ["R1"]
    (started,) = [t for t, task in _controller(result, "R1", "start") if task == intercept]
    assert started > seen[0]["t"]
    assert result.world.divers["diver1"].speed == 0.0  # caught
    alone = [parts for t, robot, parts in watched.cuts() if t > started and robot == "R3"]
    assert alone and len(alone[0]) == 1  # R3 searches on while R1 chases


def test_homeland_security_damaged_robot_leaves_the_search_and_returns_to_the_ship() -> None:
    """§6.4, Fig. 6.7-6.8: the diver's shot damages a searcher, which gives its search
    instance up at once and goes back to the ship to be repaired."""
    watched = _homeland()
    result = watched.result
    damage = _damage(result)
    robot, hit = str(damage["robot"]), float(damage["t"])
    (left,) = [r for r in result.trace if r["ev"] == "abandon" and r["robot"] == robot]
    assert (left["t"], left["reason"]) == (hit, "damaged") and left["task"] >= REGION_BASE
    (repair,) = [t for t, task in watched.run.specs.items() if task.type == "REPAIR"]
    assert result.summary["achievers"][str(repair)] == [robot]
    (home_at,) = [t for t, task in _controller(result, robot, "done") if task == repair]
    ship = result.scenario.mission.robot(robot).start
    there = [p for t, p in watched.track[robot] if home_at <= t <= home_at + 1.0]
    assert there and min(math.dist(p, ship) for p in there) <= result.scenario.reach["REPAIR"]
    between = [t for t, task in _controller(result, robot, "start") if hit < t < home_at]
    assert between == [t for t, task in _controller(result, robot, "start") if task == repair]


def test_homeland_security_searches_the_whole_area_and_completes_alike_per_seed() -> None:
    """§6.4, Fig. 6.8: every interest point is searched, by the three AUVs, and the
    mission completes; a second run of the same seed is the same run."""
    result = _homeland().result
    summary = result.summary
    assert summary["completed"] and not summary["tasks_unachievable"]
    coverage = summary["search"]["coverage"]
    assert coverage["visited"] == coverage["waypoints"] == 20 and coverage["done_at"]
    assert set(coverage["visits_by_robot"]) == {"R1", "R2", "R3"}
    again = run_scenario(load_scenario(SCENARIOS / "homeland_security.yaml"), seed=1).summary
    assert {**again, "wall_time_s": 0} == {**summary, "wall_time_s": 0}


def test_box_mailing_completes() -> None:
    summary = _run("box_mailing").summary
    assert summary["completed"]
    assert summary["tasks_achieved"] == summary["tasks_total"] == 5


def test_a_search_of_reqno_3_is_still_split_by_its_coalition(tmp_path: Path) -> None:
    """§6.4 with a coalition: the Search task of reqno 3 (and a spare AUV) is still split
    by its leader into instances (`relinfo.instances`), not cut into instance tasks."""
    text = (SCENARIOS / "homeland_security.yaml").read_text()
    spare = "    - {id: R4, capabilities: [SIDE_SCAN_SONAR, CAMERA], speed: 3.0, start: [61, 5]}\n"
    text = text.replace("  tasks:\n", spare + "  tasks:\n", 1).replace("reqno: 1,", "reqno: 3,")
    path = tmp_path / "coalition.yaml"
    path.write_text(text, encoding="utf-8")
    run = Run(load_scenario(path), seed=1)
    summary = run.run().summary
    assert summary["completed"] and len(summary["achievers"]["0"]) == 3
    assert run.survey is None and "search" not in summary
    assert any(agent.specs[0].relinfo.instances for agent in run.agents.values())
