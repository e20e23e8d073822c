"""The split of a search area into instances (§6.4, Eq. 6.1, 6.2): the grid of interest
points, and the leader's split among its coalition."""

from __future__ import annotations

import math

from sim.search import instance_of, split
from sim.search_grid import interest_points

SQUARE = ((0.0, 0.0), (60.0, 0.0), (60.0, 40.0), (0.0, 40.0))


def test_interest_points_are_the_cell_centres_inside_the_area() -> None:
    assert interest_points(SQUARE, 20.0) == (
        (10.0, 10.0),
        (30.0, 10.0),
        (50.0, 10.0),
        (10.0, 30.0),
        (30.0, 30.0),
        (50.0, 30.0),
    )
    triangle = ((0.0, 0.0), (60.0, 0.0), (0.0, 40.0))
    assert set(interest_points(triangle, 20.0)) == {(10.0, 10.0), (30.0, 10.0), (10.0, 30.0)}
    assert interest_points(((0.0, 0.0), (5.0, 0.0), (5.0, 5.0)), 20.0) == ()


def test_each_member_gets_its_share_of_the_points_relatively_closest_to_it() -> None:
    points = interest_points(SQUARE, 20.0)
    members = {"R2": (60.0, 0.0), "R1": (0.0, 0.0), "R3": (30.0, 40.0)}
    instances = split(points, members)
    assert [name for name, _ in instances] == ["R1", "R2", "R3"]
    parts = {name: set(part) for name, part in instances}
    assert sorted(map(len, parts.values())) == [2, 2, 2]
    assert set().union(*parts.values()) == set(points)
    # (30, 10): R1 is 31.6 from it, R3 30.0, so its reldist is 1.6 for R1; (10, 30): 9.2.
    assert parts["R1"] == {(10.0, 10.0), (30.0, 10.0)}
    assert parts["R2"] == {(50.0, 10.0), (50.0, 30.0)}
    assert parts["R3"] == {(10.0, 30.0), (30.0, 30.0)}
    first = instance_of(instances, "R1")
    assert first is not None and first[0] == (10.0, 10.0)  # Eq. 6.2: the nearer boundary point
    assert instance_of(instances, "R4") is None


def test_a_split_is_deterministic_and_keeps_shares_when_points_run_short() -> None:
    points = interest_points(SQUARE, 20.0)[:2]
    members = {"R1": (0.0, 0.0), "R2": (0.0, 0.0), "R3": (60.0, 40.0)}
    once = split(points, members)
    assert once == split(points, dict(reversed(members.items())))
    assert sorted(len(part) for _, part in once) == [0, 1, 1]
    assert all(math.isfinite(x) for _, part in once for point in part for x in point)
