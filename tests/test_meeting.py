"""Coalitions that meet (spec `NearAfter`, issue 27): robots whose auctions of a
multi-robot task fail for lack of partners out of radio range go to the task's
location and form the coalition there."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from demircf.runtime.agent import RobotAgent
from generated.task_fsm import TaskState
from sim.catalogue import SCENARIO_FOLDER
from sim.runner import run_scenario
from sim.scenario import load_scenario

MEETING = SCENARIO_FOLDER / "meeting_box.yaml"


@pytest.mark.parametrize("seed", [1, 2])
def test_partners_out_of_range_meet_at_the_box_and_push_it(seed: int) -> None:
    """The robots start 6.1-6.5 m apart with a 4.5 m range: no AUCTION reaches a
    partner from the start, so the box is pushed only because they meet."""
    result = run_scenario(load_scenario(MEETING), seed)
    assert result.summary["completed"], result.summary.get("outcome")
    meets = [r for r in result.trace if r.get("ev") == "meet" and r.get("status") == "start"]
    assert len({r["robot"] for r in meets}) >= 2
    drops = [r for r in result.trace if r.get("ev") == "drop" and r.get("reason") == "range"]
    assert drops, "the fixture must start its robots out of range of each other"


def test_without_the_range_limit_no_robot_needs_to_meet() -> None:
    scenario = load_scenario(MEETING)
    unlimited = replace(scenario, radio=replace(scenario.radio, range_m=math.inf))
    result = run_scenario(unlimited, 1)
    assert result.summary["completed"]
    assert not [r for r in result.trace if r.get("ev") == "drop" and r.get("reason") == "range"]


def test_a_failed_auction_of_a_coalition_task_sets_the_meeting_place() -> None:
    """`NearAfter`: AuctionFailed of a reqno > 1 task sets `meeting`, and `rendezvous`
    names the place only while the task is still open to the robot."""
    mission = load_scenario(MEETING).mission
    agent = RobotAgent(mission.robots[0], mission, lambda task: 1.0)
    agent.tick(0.0)
    assert agent.state(0) is TaskState.SELF_AUCTIONED and agent.rendezvous is None
    agent.fire_timer(0)  # no partner heard the AUCTION
    assert agent.state(0) is TaskState.AVAILABLE
    assert agent.meeting == 0 and agent.rendezvous == 0
    agent.tasks[0].state = TaskState.ACHIEVED
    assert agent.rendezvous is None
