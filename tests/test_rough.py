"""demircf.runtime.rough and demircf.planning.anytime: the team plan a robot keeps between decisions
(insertion bid rule), and the responses of Algorithms 5 and 6."""

from __future__ import annotations

import random

from demircf.mission.model import BidRule, Mission, Objective, Point, RelInfo, Robot, Task
from demircf.planning.anytime import AnytimePlan, replan
from demircf.planning.teamplan import team_plan
from demircf.runtime.agent import RobotAgent
from demircf.runtime.messages import Message
from demircf.runtime.rough import RoughPlanner
from generated.message_types import MsgType
from generated.task_fsm import TaskState


def _targets(count: int, seed: int = 1) -> dict[int, Point]:
    rng = random.Random(seed)
    return {t: (rng.uniform(0, 100), rng.uniform(0, 100)) for t in range(count)}


STARTS: dict[str, Point] = {"R1": (0.0, 0.0), "R2": (100.0, 100.0), "R3": (0.0, 100.0)}


def _visited_once(plan: dict[str, tuple[int, ...]], targets: dict[int, Point]) -> bool:
    return sorted(t for route in plan.values() for t in route) == sorted(targets)


def _converged(
    starts: dict[str, Point],
    targets: dict[int, Point],
    objective: Objective,
    leads: dict[str, float] | None = None,
) -> AnytimePlan:
    """The plan of repeated decisions on unchanged beliefs, once it owes no work."""
    kept = replan(None, starts, targets, objective, leads)
    while not kept.done:
        kept = replan(kept, starts, targets, objective, leads)
    return kept


def test_a_first_plan_converges_to_the_team_plan_made_anew() -> None:
    targets = _targets(12)
    kept = _converged(STARTS, targets, Objective.PATH)
    fresh = team_plan(tuple(sorted(STARTS.items())), tuple(sorted(targets.items())), Objective.PATH)
    assert list(kept.plan.values()) == list(fresh)
    assert _visited_once(dict(kept.plan), targets)


def test_unchanged_beliefs_keep_the_plan() -> None:
    targets = _targets(12)
    kept = _converged(STARTS, targets, Objective.PATH)
    plan, ops = dict(kept.plan), kept.ops
    again = replan(kept, dict(STARTS), dict(targets), Objective.PATH)
    assert again is kept and dict(again.plan) == plan and again.ops == ops


def test_a_robot_on_its_first_target_keeps_the_rest_of_its_route_and_the_others_theirs() -> None:
    targets = _targets(15)
    kept = _converged(STARTS, targets, Objective.PATH)
    before = dict(kept.plan)
    robot = next(r for r, route in before.items() if len(route) >= 2)
    first = before[robot][0]
    starts = {**STARTS, robot: targets[first]}
    left = {t: p for t, p in targets.items() if t != first}
    after = replan(kept, starts, left, Objective.PATH)
    assert after.plan[robot] == before[robot][1:]
    assert all(after.plan[r] == before[r] for r in STARTS if r != robot)


def test_a_new_target_is_inserted_into_one_route() -> None:
    targets = _targets(12)
    kept = _converged(STARTS, targets, Objective.PATH)
    more = {**targets, 99: (50.0, 50.0)}
    after = replan(kept, STARTS, more, Objective.PATH)
    assert _visited_once(dict(after.plan), more)
    assert sum(99 in route for route in after.plan.values()) == 1


def test_a_target_taken_out_of_the_middle_of_a_route_leaves_only_that_route() -> None:
    targets = _targets(15)
    for objective in Objective:
        kept = _converged(STARTS, targets, objective)
        robot = max(kept.plan, key=lambda r: len(kept.plan[r]))
        middle = kept.plan[robot][len(kept.plan[robot]) // 2]
        left = {t: p for t, p in targets.items() if t != middle}
        after = replan(kept, STARTS, left, objective)
        assert _visited_once(dict(after.plan), left)


def test_a_robot_gone_makes_the_plan_anew_over_the_others() -> None:
    targets = _targets(12)
    kept = _converged(STARTS, targets, Objective.TIME)
    two = {r: p for r, p in STARTS.items() if r != "R3"}
    after = replan(kept, two, targets, Objective.TIME)
    assert set(after.plan) == set(two)
    assert _visited_once(dict(after.plan), targets)


def test_the_same_changes_give_the_same_plan() -> None:
    def run() -> list[dict[str, tuple[int, ...]]]:
        targets = _targets(20, seed=3)
        kept = replan(None, STARTS, targets, Objective.PATH)
        starts = dict(STARTS)
        plans = []
        for step in range(40):
            robot = sorted(starts)[step % 3]
            route = kept.plan[robot]
            if route and step % 4 == 0:
                starts[robot] = targets.pop(route[-1])
            kept = replan(kept, starts, targets, Objective.PATH)
            plans.append(dict(kept.plan))
        return plans

    assert run() == run()


def test_a_long_lead_keeps_targets_off_that_robot_under_the_time_objective() -> None:
    targets = _targets(12)
    even = _converged(STARTS, targets, Objective.TIME)
    assert even.plan["R1"]
    far = _converged(STARTS, targets, Objective.TIME, {"R1": 1000.0})
    assert far.plan["R1"] == ()
    assert _visited_once(dict(far.plan), targets)


def test_a_lead_changes_nothing_under_the_path_objective() -> None:
    targets = _targets(12)
    even = _converged(STARTS, targets, Objective.PATH)
    far = _converged(STARTS, targets, Objective.PATH, {"R1": 1000.0})
    assert far.plan == even.plan


def _r1(objective: Objective) -> tuple[RobotAgent, RoughPlanner]:
    """R1 of two robots on a line, R1 at 0 and R2 at 10, with its CC planner; task 0 at
    9, task 1 at 11."""
    robots = [Robot("R1", frozenset(), 1.0, (0.0, 0.0)), Robot("R2", frozenset(), 1.0, (10.0, 0.0))]
    tasks = [Task(t, "VISIT", relinfo=RelInfo(location=(x, 0.0))) for t, x in ((0, 9.0), (1, 11.0))]
    positions = {r.id: r.start for r in robots}
    planner = RoughPlanner("R1", BidRule.CC, objective, lambda: positions)
    agent = RobotAgent(robots[0], Mission(tasks, robots), planner.cost, selector=planner)
    planner.bind(agent)
    return agent, planner


def test_algorithm_5_a_robot_driving_far_cancels_for_a_cheaper_announced_target() -> None:
    agent, planner = _r1(Objective.PATH)
    agent.tasks[0].state = TaskState.SELF_INEXEC  # 9 to go
    assert planner.cancels(Message(MsgType.AUCTION, "R2", "R1", 1, cost=1.0), 0)
    assert not planner.cancels(Message(MsgType.AUCTION, "R2", "R1", 1, cost=20.0), 0)


def test_algorithm_6_keeps_an_execution_for_an_unrelated_cheaper_auction() -> None:
    agent, planner = _r1(Objective.TIME)
    agent.tasks[0].state = TaskState.SELF_INEXEC
    # Both targets are nearer R2 than R1 (Eq. 5.1): R1's rough schedule is empty, so
    # neither task 1 nor R2 is near it; and task 1 costs R1 more than task 0 (11 > 9).
    assert not planner.cancels(Message(MsgType.AUCTION, "R2", "R1", 1, cost=1.0), 0)
