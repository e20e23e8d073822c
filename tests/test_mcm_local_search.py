"""Crawlers cut off from the team search a small area by themselves, then the rings
around it (§6.3, Table 6.1 at loss rate 1; `sim.mcm.LocalSearch`), on the CI-sized naval
scenario."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from demircf.harness.windows import Blackout
from sim.faults import FaultSchedule
from sim.runner import Result, run_scenario
from sim.scenario import Scenario, Thing, load_scenario

SCENARIOS = Path(__file__).parent.parent / "scenarios"

HIDDEN = Thing("m9", (32.0, 30.0), "mine")
"""A mine in the crawlers' one cell (centre (20, 20)) that their cameras (20 ft) do not
see from where they start, (4, 4) and (7, 4), nor from m0 at (14, 12), which they
identify first."""


def _scenario(radius: float, loss: float | None = None) -> Scenario:
    scenario = load_scenario(SCENARIOS / "naval_mcm_ci.yaml")
    if loss is not None:
        scenario = scenario.with_loss(loss)
    return replace(scenario, mcm=replace(scenario.mcm, local_search=radius))


def _identified_by(result: Result, mine: str) -> list[str]:
    """Who executed the identification of `mine` to achievement (empty: nobody)."""
    tasks = {r["task"] for r in result.trace if r["ev"] == "discover" and r["object"] == mine}
    return [robot for t in sorted(tasks) for robot in result.summary["achievers"].get(str(t), [])]


def _events(result: Result) -> list[tuple[float, str, str]]:
    return [(r["t"], r["robot"], r["status"]) for r in result.trace if r["ev"] == "local_search"]


def test_a_crawler_with_no_radio_identifies_a_mine_its_local_search_finds() -> None:
    """Loss 1: nobody is heard, so after a silence timeout each crawler, idle, searches
    its small area and identifies the mine it finds there; with no local search it waits
    by m0 and never sees it (§6.3: local detection in a small area)."""
    base = _scenario(40.0, loss=1.0)
    scenario = replace(base, mines=(*base.mines, HIDDEN), time_limit=120.0)
    result = run_scenario(scenario, seed=1)
    assert result.summary["copies"]["delivered"] == 0
    assert _identified_by(result, "m9") and all(
        robot.startswith("CR") for robot in _identified_by(result, "m9")
    )
    started = {robot: t for t, robot, status in _events(result) if status == "start"}
    assert set(started) == {"CR1", "CR2"} and min(started.values()) >= scenario.timing.silence
    searched = result.summary["mcm"]["local_search"]
    assert all(s["searched"] >= 1 and s["informed_at"] is None for s in searched.values())
    found = result.summary["mcm"]["identification"]["identified"]
    waiting = run_scenario(replace(scenario, mcm=replace(scenario.mcm, local_search=0.0)), 1)
    assert not _identified_by(waiting, "m9")
    assert waiting.summary["mcm"]["identification"]["identified"] < found
    again = run_scenario(scenario, seed=1)
    assert again.summary["path_m"] == result.summary["path_m"]  # deterministic per seed
    assert _events(again) == _events(result)


def test_a_cut_off_crawler_that_searched_its_small_area_searches_the_next_rings() -> None:
    """Loss 1: its one cell searched, each crawler, still hearing no one and told of
    nothing, opens the ring of cells around it (within 40 + 40 ft of where it was
    deployed), then the next, and identifies m2, which lies in cell (20, 60) of ring 1
    and which it never saw while it held its place after its small area."""
    scenario = replace(_scenario(40.0, loss=1.0), time_limit=250.0)
    result = run_scenario(scenario, seed=1)
    for robot in ("CR1", "CR2"):
        records = [r for r in result.trace if r["ev"] == "local_search" and r["robot"] == robot]
        assert [r["status"] for r in records[:3]] == ["start", "ring", "ring"]
        rings = [r["ring"] for r in records if r["status"] == "ring"]
        assert rings == list(range(1, len(rings) + 1))  # outward, one ring at a time
        searched = result.summary["mcm"]["local_search"][robot]
        assert searched["ring"] == rings[-1] >= 2 and searched["cells"] >= 1 + 3 + 4
    assert set(_identified_by(result, "m2")) <= {"CR1", "CR2"} and _identified_by(result, "m2")


def test_crawlers_that_hear_the_team_never_search_and_the_run_is_unchanged() -> None:
    """Loss 0: the crawlers hear the UUVs' beacons and are told of contacts; they wait
    for them as without a local search, and the run is the same, line for line."""
    result = run_scenario(_scenario(40.0), seed=1)
    assert not [e for e in _events(result) if e[2] in ("start", "ring")]
    informed = result.summary["mcm"]["local_search"]
    assert all(
        s["searched"] == s["ring"] == 0 and s["informed_at"] is not None for s in informed.values()
    )
    plain = run_scenario(_scenario(0.0), seed=1)
    assert "local_search" not in plain.summary["mcm"]
    assert plain.lines == result.lines and plain.summary["path_m"] == result.summary["path_m"]


def test_a_crawler_told_of_a_contact_stops_its_local_search_for_good() -> None:
    """CR1 is in a blackout at first: it believes every robot failed and searches (an
    area of four cells here); once it hears the team again and is told of a contact it
    leaves the search unfinished to follow the contacts, and the mission completes."""
    blackout = FaultSchedule((Blackout(("CR1",), 0.0, 35.0),))
    result = run_scenario(_scenario(80.0).with_faults(blackout), seed=1)
    events = [(t, status) for t, robot, status in _events(result) if robot == "CR1"]
    assert [status for _, status in events] == ["start", "informed"]
    assert events[1][0] >= 35.0
    searched = result.summary["mcm"]["local_search"]["CR1"]
    assert searched["searched"] < searched["cells"] == 4 and searched["ring"] == 0
    assert result.summary["completed"]
    mcm = result.summary["mcm"]
    assert mcm["identification"]["identified"] == mcm["identification"]["objects"]
