"""The headless team runner (demircf.harness.team): missions end, and runs are deterministic."""

from __future__ import annotations

from pathlib import Path

import pytest

from demircf.harness.network import LinkModel
from demircf.harness.standin import StandIn
from demircf.harness.team import run_team
from demircf.mission.files import load_mission
from demircf.mission.model import BidRule, Mission, RelInfo, Robot, Task
from demircf.runtime.agent import RobotAgent
from demircf.runtime.priority import RULES, Rule
from generated.task_fsm import TaskState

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


def _line_mission(robots: list[tuple[float, float]], xs: list[float]) -> Mission:
    team = [Robot(f"R{i + 1}", frozenset(), 1.0, start) for i, start in enumerate(robots)]
    tasks = [Task(i, "VISIT", relinfo=RelInfo(location=(x, 0.0))) for i, x in enumerate(xs)]
    return Mission(tasks, team, [])


@pytest.mark.parametrize("bid", list(BidRule))
def test_a_lone_robot_is_costed_from_where_it_stands_not_from_its_start(bid: BidRule) -> None:
    # From its start at 0 the targets lie at 1, 2, ..., 6 and -0.5; costed from the
    # start it would fetch -0.5 only at the end (path 6 + 6.5); from where it stands it
    # takes -0.5 first (cc) or sweeps the line once (fac, insertion).
    mission = _line_mission([(0.0, 0.0)], [3.0, 1.0, 6.0, -0.5, 2.0, 5.0, 4.0])
    summary = run_team(mission, seed=0, bid=bid)
    assert summary.achieved == frozenset(range(7))
    assert sorted(summary.visits) == list(range(7))
    assert summary.total_path == pytest.approx(0.5 + 6.5)
    assert summary.makespan <= summary.time


def test_two_robots_split_a_line_and_the_stand_in_counts_their_paths() -> None:
    mission = _line_mission([(0.0, 0.0), (10.0, 0.0)], [1.0, 2.0, 3.0, 7.0, 8.0, 9.0])
    summary = run_team(mission, seed=0, bid=BidRule.INSERTION)
    assert summary.paths == pytest.approx({"R1": 3.0, "R2": 3.0})
    assert {summary.visits[t] for t in (0, 1, 2)} == {"R1"}


def test_progress_belongs_to_the_robot_a_handed_over_task_starts_again() -> None:
    mission = _line_mission([(0.0, 0.0), (10.0, 0.0)], [4.0])
    task = mission.task(0)
    ticks: list[tuple[str, int]] = []

    def work(robot: str, spec: Task) -> int:
        ticks.append((robot, spec.id))
        return 4

    world = StandIn({0: task}, work, frozenset(), {"R1": (0.0, 0.0), "R2": (10.0, 0.0)})
    agents = {r.id: RobotAgent(r, mission, lambda t: 1.0) for r in mission.robots}
    agents["R1"].tasks[0].state = TaskState.SELF_INEXEC
    for _ in range(2):
        world.perceive("R1", agents, {"R1", "R2"})
    assert world.position("R1") == pytest.approx((2.0, 0.0))
    assert world.driven("R1") == pytest.approx(2.0)
    agents["R1"].tasks[0].state = TaskState.AVAILABLE
    agents["R2"].tasks[0].state = TaskState.SELF_INEXEC
    for _ in range(3):
        assert not world.perceive("R2", agents, {"R1", "R2"}).achieved
    assert world.perceive("R2", agents, {"R1", "R2"}).achieved == {0}
    assert ticks == [("R1", 0), ("R2", 0)]
    world.settle()
    assert world.paths == pytest.approx({"R1": 2.0, "R2": 6.0})
    assert world.driven("R2") == pytest.approx(6.0)
    assert world.visits == {0: "R2"}
