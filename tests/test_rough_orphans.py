"""Orphaned targets (issue 29, item 5): when the robots' views of the team differ, Eq. 5.1's
rough sets (and the insertion rule's team plans) can leave an open target in no robot's
schedule; a robot takes the open targets once its team has been quiet for
`RoughPlanner.orphan_after` seconds, so that every bid rule finishes every run
(`demircf.runtime.rough`, "Orphaned targets")."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from unittest.mock import patch

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from demircf.harness.team import run_team
from demircf.mission.model import BidRule, Mission, Objective, Point, RelInfo, Robot, Task
from demircf.runtime.rough import RoughPlanner

View = Callable[[str, str, Point], Point]
"""(viewer, robot, true position) -> where the viewer believes the robot is."""


def _mission(starts: list[Point], targets: list[Point]) -> Mission:
    team = [Robot(f"R{i + 1}", frozenset(), 1.0, start) for i, start in enumerate(starts)]
    tasks = [Task(i, "VISIT", relinfo=RelInfo(location=p)) for i, p in enumerate(targets)]
    return Mission(tasks, team, [])


@contextmanager
def _views(view: View, orphan_after: float | None = None) -> Iterator[None]:
    """Give every planner of `run_team` its own view of the others' positions (its own
    position stays the truth, as a robot knows where it is); `orphan_after` as given."""

    def planner(
        me: str,
        rule: BidRule,
        objective: Objective,
        positions: Callable[[], Mapping[str, Point]],
        driven: Callable[[], Mapping[str, float]] | None = None,
    ) -> RoughPlanner:
        def seen() -> dict[str, Point]:
            return {r: p if r == me else view(me, r, p) for r, p in positions().items()}

        extra = {} if orphan_after is None else {"orphan_after": orphan_after}
        return RoughPlanner(me, rule, objective, seen, driven, **extra)

    with patch("demircf.harness.team.RoughPlanner", planner):
        yield


def _toward(point: Point, goal: Point, step: float) -> Point:
    gap = math.dist(point, goal)
    if gap <= step:
        return goal
    return (
        point[0] + (goal[0] - point[0]) * step / gap,
        point[1] + (goal[1] - point[1]) * step / gap,
    )


@pytest.mark.parametrize("bid", [BidRule.CC, BidRule.FAC, BidRule.INSERTION])
def test_a_target_each_robot_believes_nearer_the_other_is_visited(bid: BidRule) -> None:
    # R1 at (0, 0), R2 at (10, 0), target 0 half-way. Each robot's beacons place the other
    # 3 units nearer the target than it is (lagging or leading copies): R1 believes R2 is
    # nearer, R2 believes R1 is, and Eq. 5.1 put the target in neither set; nobody ever
    # selected it (so with the thesis's rule alone: orphan_after = inf).
    mission = _mission([(0.0, 0.0), (10.0, 0.0)], [(5.0, 0.0)])

    def view(viewer: str, robot: str, where: Point) -> Point:
        return _toward(where, (5.0, 0.0), 3.0)

    with _views(view):
        summary = run_team(mission, seed=1, bid=bid, max_time=300.0)
    assert summary.achieved == {0} and summary.agreed
    with _views(view, orphan_after=math.inf):
        stalled = run_team(mission, seed=1, bid=bid, max_time=300.0)
    assert stalled.achieved == frozenset()


def test_with_one_view_the_thesis_rule_is_unchanged() -> None:
    # Robots sharing the truth: the orphan rule never acts, the runs are the thesis's.
    mission = _mission([(0.0, 0.0), (10.0, 0.0), (4.0, 9.0)], [(1.0, 1.0), (8.0, 2.0), (5.0, 7.0)])
    for bid in (BidRule.CC, BidRule.FAC):
        with _views(lambda viewer, robot, where: where, orphan_after=math.inf):
            thesis = run_team(mission, seed=3, bid=bid, max_time=300.0)
        extended = run_team(mission, seed=3, bid=bid, max_time=300.0)
        assert extended.visits == thesis.visits and extended.time == thesis.time


def test_orphan_after_must_be_positive() -> None:
    with pytest.raises(ValueError, match="orphan_after"):
        RoughPlanner("R1", BidRule.CC, Objective.PATH, dict, orphan_after=0.0)


_GRID = st.tuples(st.integers(0, 6), st.integers(0, 6)).map(lambda p: (float(p[0]), float(p[1])))


@settings(max_examples=25, deadline=None)
@given(
    starts=st.lists(_GRID, min_size=2, max_size=4),
    targets=st.lists(_GRID, min_size=1, max_size=4),
    pulls=st.lists(st.integers(0, 4), min_size=16, max_size=16),
    bid=st.sampled_from([BidRule.CC, BidRule.FAC, BidRule.INSERTION]),
)
def test_whatever_the_views_every_target_is_visited(
    starts: list[Point], targets: list[Point], pulls: list[int], bid: BidRule
) -> None:
    # Integer grids (ties are common), robots on one spot or on targets, and each robot's
    # view of each other robot pulled toward the target nearest that robot by its own
    # number of units (0: the truth): every open target is selected by some robot
    # eventually, with every rule.
    names = [f"R{i + 1}" for i in range(len(starts))]

    def view(viewer: str, robot: str, where: Point) -> Point:
        goal = min(targets, key=lambda t: (math.dist(where, t), t))
        return _toward(where, goal, pulls[4 * names.index(viewer) + names.index(robot)])

    mission = _mission(starts, targets)
    with _views(view):
        summary = run_team(mission, seed=0, bid=bid, max_time=600.0)
    assert summary.achieved == frozenset(range(len(targets))) and summary.agreed
