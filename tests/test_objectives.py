"""Objectives over rough schedules and the auction responses of Algorithms 5 and 6."""

from __future__ import annotations

import pytest

from demircf.planning.objectives import (
    Objective,
    Response,
    near_rough_schedule,
    path_response,
    respond,
    schedule_path_length,
    schedule_time,
    team_cost,
    time_response,
)


def test_schedule_path_length_is_the_open_path_from_the_robot() -> None:
    assert schedule_path_length((0, 0), [(3, 4), (3, 0)]) == pytest.approx(9.0)
    assert schedule_path_length((1, 1), []) == 0.0


def test_schedule_time_adds_travel_at_speed_and_work() -> None:
    assert schedule_time((0, 0), [(3, 4), (3, 0)], speed=0.5) == pytest.approx(18.0)
    assert schedule_time((0, 0), [(3, 4)], speed=1.0, work=[2.5]) == pytest.approx(7.5)


def test_schedule_time_needs_one_work_time_per_stop() -> None:
    with pytest.raises(ValueError, match="2 work times for a route of 1 points"):
        schedule_time((0, 0), [(1, 0)], speed=1.0, work=[1.0, 2.0])


def test_team_cost_sums_paths_and_takes_the_longest_time() -> None:
    assert team_cost(Objective.PATH, [3.0, 4.0]) == 7.0
    assert team_cost(Objective.TIME, [3.0, 4.0]) == 4.0
    assert team_cost(Objective.TIME, []) == 0.0


# Algorithm 5: cancel when in progress and c_ji > c_lk; bid when c_jk < c_lk.
@pytest.mark.parametrize(
    ("in_progress", "c_ji", "c_jk", "c_lk", "expected"),
    [
        (True, 5.0, 1.0, 3.0, Response(cancel=True, bid=True)),
        (True, 2.0, 4.0, 3.0, Response(cancel=False, bid=False)),
        (False, 5.0, 1.0, 3.0, Response(cancel=False, bid=True)),
        (True, 5.0, 3.0, 3.0, Response(cancel=True, bid=False)),
    ],
)
def test_algorithm_5(
    in_progress: bool, c_ji: float, c_jk: float, c_lk: float, expected: Response
) -> None:
    assert path_response(in_progress, c_ji, c_jk, c_lk) == expected
    assert respond(Objective.PATH, in_progress, c_ji, c_jk, c_lk) == expected


# Algorithm 6: cancel when in progress and (c_ji > c_jk, or c_ji > c_lk for a related offer).
@pytest.mark.parametrize(
    ("c_ji", "c_jk", "c_lk", "related", "cancel"),
    [
        (5.0, 6.0, 3.0, False, False),  # cheaper offer elsewhere: both go on in parallel
        (5.0, 6.0, 3.0, True, True),  # cheaper offer near my targets: cancel
        (5.0, 4.0, 9.0, False, True),  # the offered task is cheaper for me than mine
        (2.0, 4.0, 3.0, True, False),
    ],
)
def test_algorithm_6(c_ji: float, c_jk: float, c_lk: float, related: bool, cancel: bool) -> None:
    response = time_response(True, c_ji, c_jk, c_lk, related)
    assert response == Response(cancel=cancel, bid=c_jk < c_lk)
    assert respond(Objective.TIME, True, c_ji, c_jk, c_lk, related) == response
    assert not time_response(False, c_ji, c_jk, c_lk, related).cancel


def test_path_and_time_objectives_differ_on_an_unrelated_cheaper_auction() -> None:
    assert respond(Objective.PATH, True, 5.0, 6.0, 3.0).cancel
    assert not respond(Objective.TIME, True, 5.0, 6.0, 3.0, related=False).cancel


def test_a_point_is_near_the_rough_schedule_when_nearer_than_the_robot_to_a_target() -> None:
    robot, targets = (0.0, 0.0), [(10.0, 0.0), (0.0, 10.0)]
    assert near_rough_schedule((9.0, 1.0), robot, targets)
    assert not near_rough_schedule((-5.0, -5.0), robot, targets)
    assert not near_rough_schedule((9.0, 1.0), robot, [])
