"""The default bid rule (issue 29, item 5): insertion for a target-visiting mission without
a `bid` field; cc, fac and dptss one field away; the runners plan by it."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from demircf.harness.team import run_team
from demircf.mission.files import mission_to_data, parse_mission
from demircf.mission.model import (
    DEFAULT_BID,
    OWN_COSTS,
    BidRule,
    Dependency,
    DepKind,
    Mission,
    RelInfo,
    Robot,
    Task,
)
from demircf.runtime.rough import RoughPlanner

TEXT = """version: 1
robots: [{id: R1, speed: 1, start: [0, 0]}, {id: R2, speed: 1, start: [9, 0]}]
tasks:
  - {id: 0, type: VISIT, relinfo: {location: [1, 1]}}
  - {id: 1, type: VISIT, relinfo: {location: [8, 1]}}
"""


def _visiting(**options: object) -> Mission:
    team = [Robot("R1", frozenset(), 1.0, (0.0, 0.0)), Robot("R2", frozenset(), 1.0, (9.0, 0.0))]
    tasks = [Task(0, "VISIT", relinfo=RelInfo(location=(1.0, 1.0)))]
    tasks.append(Task(1, "VISIT", relinfo=RelInfo(location=(8.0, 1.0))))
    return Mission(tasks, team, [], **options)  # type: ignore[arg-type]


def test_a_target_visiting_mission_without_bid_plans_by_insertion() -> None:
    mission = parse_mission(TEXT, "yaml")
    assert mission.bid is None and mission.visiting
    assert mission.rule is DEFAULT_BID is BidRule.INSERTION
    assert "bid" not in mission_to_data(mission)


@pytest.mark.parametrize("value", ["cc", "fac", "insertion", OWN_COSTS])
def test_every_rule_is_one_field_away_and_round_trips(value: str) -> None:
    mission = parse_mission(TEXT + f"bid: {value}\n", "yaml")
    assert mission_to_data(mission)["bid"] == value
    assert mission.rule == (None if value == OWN_COSTS else BidRule(value))
    again = mission.with_strategy(objective=None)
    assert again.bid_field == value


def test_dependencies_or_coalitions_keep_the_runner_s_own_costs() -> None:
    base = _visiting()
    chained = Task(
        2, "VISIT", deplist=(Dependency(0, DepKind.HARD),), relinfo=RelInfo(location=(2.0, 2.0))
    )
    assert Mission([*base.tasks, chained], base.robots, []).rule is None
    heavy = Task(2, "VISIT", reqno=2, relinfo=RelInfo(location=(2.0, 2.0)))
    assert Mission([*base.tasks, heavy], base.robots, []).rule is None


def test_an_unknown_bid_is_a_located_error(tmp_path: Path) -> None:
    from demircf.mission.model import MissionError

    with pytest.raises((MissionError, ValueError)) as caught:
        parse_mission(TEXT + "bid: best\n", "yaml", source="m.yaml")
    assert "bid" in str(caught.value)


def test_the_headless_runner_plans_by_the_default(monkeypatch: pytest.MonkeyPatch) -> None:
    rules: list[BidRule] = []
    original = RoughPlanner.__init__

    def spy(self: RoughPlanner, me: str, rule: BidRule, *args: object, **kw: object) -> None:
        rules.append(BidRule(rule))
        original(self, me, rule, *args, **kw)  # type: ignore[arg-type]

    monkeypatch.setattr(RoughPlanner, "__init__", spy)
    summary = run_team(_visiting(), seed=1, max_time=100.0)
    assert summary.achieved == {0, 1}
    assert rules == [BidRule.INSERTION, BidRule.INSERTION]
    rules.clear()
    run_team(_visiting(bid=BidRule.CC), seed=1, max_time=100.0)
    assert rules == [BidRule.CC, BidRule.CC]


def test_a_mission_with_tasks_only_some_robots_can_do_keeps_its_own_costs() -> None:
    """The rules' team plans may give a target to any robot; with a SCANNER task and
    robots without a SCANNER the plan left it to none (a random user mission stalled)."""
    robots = (
        Robot("R1", frozenset({"BUMPER"}), speed=1.0, start=(0.0, 0.0)),
        Robot("R2", frozenset({"SCANNER"}), speed=1.0, start=(1.0, 0.0)),
    )
    scan = Task(0, "SEARCH", frozenset({"SCANNER"}), (), 1, RelInfo(location=(2.0, 2.0)))
    visit = Task(1, "VISIT", frozenset({"BUMPER"}), (), 1, RelInfo(location=(3.0, 1.0)))
    mixed = Mission((scan, visit), robots)
    assert not mixed.visiting and mixed.rule is None
    same = Mission((visit,), (robots[0], replace(robots[1], capabilities=frozenset({"BUMPER"}))))
    assert same.visiting and same.rule is not None
