"""Completeness of Eq. 5.1's rough target sets (issue 29, item 5): every open target lies
in exactly one live robot's rough schedule, so the CC and FAC rules finish every run."""

from __future__ import annotations

import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from demircf.harness.team import run_team
from demircf.mission.model import BidRule, Mission, RelInfo, Robot, Task
from demircf.planning.costs import rough_target_set


def _mission(starts: list[tuple[float, float]], targets: list[tuple[float, float]]) -> Mission:
    team = [Robot(f"R{i + 1}", frozenset(), 1.0, start) for i, start in enumerate(starts)]
    tasks = [Task(i, "VISIT", relinfo=RelInfo(location=p)) for i, p in enumerate(targets)]
    return Mission(tasks, team, [])


@pytest.mark.parametrize("bid", [BidRule.CC, BidRule.FAC])
def test_a_target_nearest_two_robots_on_one_spot_is_visited(bid: BidRule) -> None:
    # R1 and R2 stand on one spot (a shared start; in a run, two robots that drove to one
    # target): target 0 is as near to each as to the other, farther from R3. Eq. 5.1's
    # strict "closer than every other active robot" put it in nobody's set, and no robot
    # ever selected it.
    mission = _mission([(0.0, 0.0), (0.0, 0.0), (30.0, 0.0)], [(3.0, 4.0), (31.0, 0.0)])
    summary = run_team(mission, seed=1, bid=bid, max_time=200.0)
    assert summary.achieved == {0, 1}


def test_a_tie_goes_to_the_first_robot_by_id_only() -> None:
    targets = [(3.0, 4.0), (-1.0, 0.0), (9.0, 0.0)]
    first = rough_target_set((0.0, 0.0), [(0.0, 0.0), (10.0, 0.0)], targets, precedes=[True, True])
    second = rough_target_set(
        (0.0, 0.0), [(0.0, 0.0), (10.0, 0.0)], targets, precedes=[False, True]
    )
    assert list(first) == [0, 1] and list(second) == []


@settings(max_examples=60, deadline=None)
@given(st.integers(min_value=0, max_value=10_000), st.integers(min_value=2, max_value=6))
def test_the_rough_sets_of_a_shared_view_partition_the_targets(seed: int, robots: int) -> None:
    # Robots often share a spot (drawn from a few points), targets often lie on a robot.
    rng = random.Random(seed)
    spots = [(float(rng.randint(0, 4)), float(rng.randint(0, 4))) for _ in range(3)]
    points = [rng.choice(spots) for _ in range(robots)]
    targets = [(float(rng.randint(0, 4)), float(rng.randint(0, 4))) for _ in range(8)]
    names = [f"R{i}" for i in range(robots)]
    owners = [0] * len(targets)
    for j, me in enumerate(names):
        others = [points[k] for k in range(robots) if k != j]
        precedes = [me < names[k] for k in range(robots) if k != j]
        for i in rough_target_set(points[j], others, targets, precedes=precedes):
            owners[i] += 1
    assert owners == [1] * len(targets)
