"""The Naval MCM (§6.2-6.3), homeland security (§6.4) and pick-up/delivery scenarios,
CI-sized, and the box-mailing mission with its diagonal two-robot push."""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import replace
from pathlib import Path

from sim.runner import Result, run_scenario
from sim.scenario import load_scenario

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


def test_mcm_uuvs_cover_the_waypoints_and_crawlers_identify_the_contacts() -> None:
    result = _run("naval_mcm_ci")
    summary = result.summary
    mission = load_scenario(SCENARIOS / "naval_mcm_ci.yaml").mission
    found = _discoveries(result)
    assert summary["completed"] and summary["tasks_achieved"] == summary["tasks_total"]
    assert summary["tasks_total"] == len(mission.tasks) + len(result.world.markers)
    assert len(found) == len(result.world.markers)
    assert all(summary["achievers"][str(t)][0].startswith("CR") for t in found)
    relayed = [t for t in found if not any(robot.startswith("CR") for robot in found[t])]
    assert relayed  # crawlers identified contacts only UUVs sensed: told over the radio
    crash, arrive = summary["faults"]["applied"]
    assert crash["robot"] == "UUV3" and arrive["robot"] == "UUV4"
    if crash["executing"] is not None:  # struck while working: another robot redid it
        assert summary["achievers"][str(crash["executing"])] != ["UUV3"]
    assert _done_by(result)["UUV4"] > 0


def test_mcm_without_communication_every_uuv_covers_everything_and_the_mission_fails() -> None:
    """§6.3, loss rate 1: each UUV searches the full area; crawlers identify only what
    their own cameras see, so the identification mission and the mission stay open."""
    result = _run("naval_mcm_ci", loss=1.0, time_limit=250)
    summary = result.summary
    waypoints = len(load_scenario(SCENARIOS / "naval_mcm_ci.yaml").mission.tasks)
    done = _done_by(result)
    assert not summary["completed"]
    assert all(done[uuv] == waypoints for uuv in ("UUV1", "UUV2", "UUV4"))
    found = _discoveries(result)
    identified = [t for t in found if str(t) in summary["achievers"]]
    assert 0 < len(identified) < len(result.world.markers)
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


def test_homeland_security_intercepts_the_diver_and_repairs_the_damaged() -> None:
    result = _run("homeland_security")
    summary = result.summary
    specs = {r["task"]: r for r in result.trace if r["ev"] == "discover"}
    assert summary["completed"] and summary["tasks_achieved"] == summary["tasks_total"]
    (intercept,) = specs
    assert specs[intercept]["object"] == "diver1" and str(intercept) in summary["achievers"]
    assert result.world.divers["diver1"].speed == 0.0
    damaged = [m["robot"] for m in summary["faults"]["applied"] if m["kind"] == "damage"]
    assert damaged
    repairs = sorted(set(summary["achievers"]) - {str(t) for t in range(4)} - {str(intercept)})
    assert sorted(summary["achievers"][t][0] for t in repairs) == sorted(damaged)
    assert "3" in summary["achievers"]  # the spiral search ran to its deadline (§5.4)


def test_box_mailing_completes() -> None:
    summary = _run("box_mailing").summary
    assert summary["completed"]
    assert summary["tasks_achieved"] == summary["tasks_total"] == 5
