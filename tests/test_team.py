"""The headless team runner (demircf.team): missions end, and runs are deterministic."""

from __future__ import annotations

from pathlib import Path

import pytest

from demircf.mission_io import load_mission
from demircf.network import LinkModel
from demircf.priority import RULES, Rule
from demircf.team import run_team

MISSIONS = Path(__file__).parent.parent / "examples" / "missions"
LOSSY = LinkModel(loss=0.3, duplication=0.1, delay=0.2, jitter=1.0)


def test_box_mailing_is_achieved_and_agreed() -> None:
    mission = load_mission(MISSIONS / "box_mailing.yaml")
    summary = run_team(mission, seed=1)
    assert summary.achieved == {task.id for task in mission.tasks}
    assert summary.agreed


def test_same_seed_same_run_under_loss() -> None:
    mission = load_mission(MISSIONS / "mtrp_3x10.yaml")
    first = run_team(mission, seed=3, link=LOSSY)
    assert first == run_team(mission, seed=3, link=LOSSY)
    assert first.achieved == {task.id for task in mission.tasks}
    assert first.delivered < first.messages


def test_a_crashed_robot_s_tasks_are_taken_over() -> None:
    mission = load_mission(MISSIONS / "mtrp_3x10.yaml")
    victim = mission.robots[0].id
    summary = run_team(mission, seed=2, crashes={victim: 10.0})
    assert summary.achieved == {task.id for task in mission.tasks}
    assert summary.agreed


@pytest.mark.parametrize("rule", RULES)
def test_every_priority_rule_achieves_the_box_mission(rule: Rule) -> None:
    mission = load_mission(MISSIONS / "box_mailing.yaml")
    summary = run_team(mission, seed=1, rule=rule)
    assert summary.achieved == {task.id for task in mission.tasks} and summary.agreed
