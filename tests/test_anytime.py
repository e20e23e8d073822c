"""demircf.planning.anytime: every decision does bounded plan work and answers with a whole plan;
repeated decisions converge to the plan made in one go (issue 10's worst-case goal)."""

from __future__ import annotations

import random

from demircf.mission.model import Objective, Point
from demircf.planning.anytime import DECISION_OPS, AnytimePlan, replan
from demircf.planning.routing import STEP_OPS
from demircf.planning.teamplan import team_plan


def _targets(count: int, seed: int) -> dict[int, Point]:
    rng = random.Random(seed)
    return {t: (rng.uniform(0, 100), rng.uniform(0, 100)) for t in range(count)}


def _starts(count: int, seed: int) -> dict[str, Point]:
    rng = random.Random(seed)
    return {f"R{r + 1}": (rng.uniform(0, 100), rng.uniform(0, 100)) for r in range(count)}


def _bound(plan: AnytimePlan) -> int:
    """A decision's most operations: the budget, then one more step, the largest of which
    (relocation between routes) evaluates twice the nodes squared."""
    return DECISION_OPS + STEP_OPS + 2 * len(plan.apart) ** 2


def _covers(plan: AnytimePlan, targets: dict[int, Point]) -> bool:
    return sorted(t for route in plan.plan.values() for t in route) == sorted(targets)


def _made_anew(
    starts: dict[str, Point], targets: dict[int, Point], objective: Objective
) -> list[tuple[int, ...]]:
    return list(team_plan(tuple(sorted(starts.items())), tuple(sorted(targets.items())), objective))


def test_every_decision_at_100_targets_is_bounded_covers_every_target_and_converges() -> None:
    starts, targets = _starts(10, 1), _targets(100, 2)
    plan = replan(None, starts, targets, Objective.PATH)
    assert 0 < plan.ops <= _bound(plan)
    assert _covers(plan, targets) and not plan.done
    decisions = 1
    while not plan.done:
        before = plan.ops
        plan = replan(plan, starts, targets, Objective.PATH)
        assert plan.ops - before <= _bound(plan)
        assert _covers(plan, targets)
        decisions += 1
    assert decisions > 100  # the one-shot plan is far more than one decision's work
    assert list(plan.plan.values()) == _made_anew(starts, targets, Objective.PATH)


def test_changes_during_the_work_converge_to_the_plan_made_anew_for_the_last_beliefs() -> None:
    for objective in Objective:
        starts, targets = _starts(3, 3), _targets(25, 4)
        plan = replan(None, starts, targets, objective)
        for step in range(12):
            robot = sorted(starts)[step % 3]
            route = plan.plan[robot]
            if step % 3 == 0 and route:
                starts[robot] = targets.pop(route[0])  # the robot reached its first target
            elif step % 3 == 1:
                targets[100 + step] = (50.0 + step, 20.0)  # an online target
            plan = replan(plan, starts, targets, objective)
            assert _covers(plan, targets)
        while not plan.done:
            plan = replan(plan, starts, targets, objective)
        assert list(plan.plan.values()) == _made_anew(starts, targets, objective)


def test_the_same_decisions_give_the_same_plans_and_operations() -> None:
    def run() -> list[tuple[dict[str, tuple[int, ...]], int]]:
        starts, targets = _starts(4, 5), _targets(40, 6)
        plan = replan(None, starts, targets, Objective.TIME)
        trace = []
        for step in range(60):
            if step % 10 == 9:
                robot = sorted(starts)[step % 4]
                if plan.plan[robot]:
                    starts[robot] = targets.pop(plan.plan[robot][0])
            plan = replan(plan, starts, targets, Objective.TIME)
            trace.append((dict(plan.plan), plan.ops))
        return trace

    assert run() == run()


def test_a_changed_plan_is_made_anew_only_for_a_robot_without_a_route_in_a_stalled_team() -> None:
    starts, targets = _starts(3, 7), _targets(20, 8)
    plan = replan(None, starts, targets, Objective.PATH)
    while not plan.done:
        plan = replan(plan, starts, targets, Objective.PATH)
    busy = max(plan.plan, key=lambda r: len(plan.plan[r]))
    del targets[plan.plan[busy][len(plan.plan[busy]) // 2]]
    for me, stalled in ((None, False), (busy, True)):
        for _ in range(50):
            plan = replan(plan, starts, targets, Objective.PATH, me=me, stalled=stalled)
        assert plan.ready and not plan.canonical and plan.plan[busy]
        ops = plan.ops
        plan = replan(plan, starts, targets, Objective.PATH, me=me, stalled=stalled)
        assert plan.ops == ops  # no work owed: the plan stays as the change left it
    plan = replan(plan, starts, targets, Objective.PATH, stalled=True)
    while not plan.done:
        plan = replan(plan, starts, targets, Objective.PATH, stalled=True)
    assert plan.canonical
    assert list(plan.plan.values()) == _made_anew(starts, targets, Objective.PATH)
