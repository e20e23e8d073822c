"""Cost functions of thesis §5.2 and §6.2 and Tables 6.2 and 7.1 on hand-computed cases."""

from __future__ import annotations

import math

import numpy as np
import pytest

from demircf.planning.costs import (
    FAC_ALPHA,
    MCM_ALPHA,
    boundary_targets,
    closest_cost,
    coverage_time,
    distances,
    farthest_addition_cost,
    intercept_expected_time,
    mcm_regions,
    pairwise_distances,
    region_visit_order,
    relative_distances,
    rough_target_set,
    travel_time,
)

# Three targets on the x axis and a robot above the middle one: the closest target (1, 0)
# is not the one FAC prefers, as in the thesis's Figure 5.6.
ROBOT = (1.0, 1.0)
LINE = [(0.0, 0.0), (1.0, 0.0), (4.0, 0.0)]


def test_distances_are_euclidean() -> None:
    assert distances((0, 0), [(3, 4), (0, -2)]) == pytest.approx([5.0, 2.0])


def test_pairwise_distances_are_symmetric_with_a_zero_diagonal() -> None:
    matrix = pairwise_distances([(0, 0), (3, 4), (6, 0)])
    assert matrix == pytest.approx(np.array([[0, 5, 6], [5, 0, 5], [6, 5, 0]]))


def test_a_malformed_point_array_is_rejected() -> None:
    with pytest.raises(ValueError, match="2-D points"):
        distances((0, 0), [(1, 2, 3)])


def test_relative_distance_subtracts_the_nearest_other_robot_eq_5_1() -> None:
    others = [(10.0, 0.0), (20.0, 0.0)]
    targets = [(2.0, 0.0), (6.0, 0.0), (5.0, 0.0)]
    assert relative_distances((0, 0), others, targets) == pytest.approx([2 - 8, 6 - 4, 5 - 5])


def test_relative_distance_without_other_robots_is_the_plain_distance_eq_6_1() -> None:
    assert relative_distances((0, 0), [], [(3, 4)]) == pytest.approx([5.0])


def test_rough_target_set_keeps_targets_strictly_closer_to_this_robot_eq_5_1() -> None:
    targets = [(2.0, 0.0), (6.0, 0.0), (5.0, 0.0), (-3.0, 0.0)]
    assert rough_target_set((0, 0), [(10, 0)], targets).tolist() == [0, 3]


def test_a_lone_robot_keeps_every_target_in_its_rough_schedule() -> None:
    assert rough_target_set((0, 0), [], LINE).tolist() == [0, 1, 2]


def test_closest_cost_is_the_distance_to_the_robot_eq_5_3() -> None:
    assert closest_cost(ROBOT, LINE) == pytest.approx([math.sqrt(2), 1.0, math.sqrt(10)])


def test_boundary_targets_are_the_two_farthest_apart() -> None:
    assert boundary_targets(ROBOT, LINE) == (0, 2)


def test_tied_boundary_pairs_go_to_the_pair_with_a_member_nearest_the_robot() -> None:
    square = [(0, 0), (1, 0), (1, 1), (0, 1)]
    assert boundary_targets((1.2, -0.5), square) == (1, 3)
    assert boundary_targets((-0.5, -0.2), square) == (0, 2)


def test_boundary_pairs_still_tied_go_to_the_larger_indices() -> None:
    shared_member = [(0, 0), (3, 4), (4, 3)]
    assert boundary_targets((-1, 0), shared_member) == (0, 2)


def test_fac_matches_the_hand_computed_values_eq_5_4() -> None:
    # Boundary pair (0, 0)-(4, 0), diameter 4; penalties 4 - 4, 4 - 3, 4 - 4.
    expected = [0.6 * math.sqrt(2), 0.6 * 1 + 0.4 * (4 - 3), 0.6 * math.sqrt(10)]
    assert farthest_addition_cost(ROBOT, LINE) == pytest.approx(expected)


def test_fac_prefers_a_boundary_target_over_the_closest_target() -> None:
    assert int(np.argmin(closest_cost(ROBOT, LINE))) == 1
    assert int(np.argmin(farthest_addition_cost(ROBOT, LINE))) == 0


def test_fac_default_alpha_is_the_thesis_value() -> None:
    assert FAC_ALPHA == 0.6


def test_fac_with_alpha_one_is_the_closest_cost() -> None:
    assert farthest_addition_cost(ROBOT, LINE, alpha=1.0) == pytest.approx(
        closest_cost(ROBOT, LINE)
    )


def test_fac_of_a_single_target_is_the_weighted_distance() -> None:
    assert farthest_addition_cost((0, 0), [(3, 4)]) == pytest.approx([0.6 * 5])


def test_fac_of_no_targets_is_empty() -> None:
    assert farthest_addition_cost((0, 0), []).shape == (0,)


@pytest.mark.parametrize("alpha", [-0.1, 1.5])
def test_fac_rejects_an_alpha_outside_zero_to_one(alpha: float) -> None:
    with pytest.raises(ValueError, match="alpha"):
        farthest_addition_cost(ROBOT, LINE, alpha)


def test_mcm_regions_split_by_relative_distance_highest_interest_first_eq_6_1() -> None:
    # reldist of x = 1..8 against a robot at x = 10 is 2x - 10: -8, -6, ..., 6.
    waypoints = [(float(x), 0.0) for x in range(1, 9)]
    regions = mcm_regions((0, 0), [(10, 0)], waypoints)
    assert [region.tolist() for region in regions] == [[0, 1, 2, 3], [4, 5, 6, 7]]


def test_mcm_regions_of_uneven_size_give_the_spare_waypoint_to_the_farther_region() -> None:
    waypoints = [(float(x), 0.0) for x in range(1, 8)]
    regions = mcm_regions((0, 0), [(10, 0)], waypoints)
    assert [region.tolist() for region in regions] == [[0, 1, 2], [3, 4, 5, 6]]


def test_a_lone_robot_has_one_region_with_every_waypoint() -> None:
    regions = mcm_regions((0, 0), [], LINE)
    assert [region.tolist() for region in regions] == [[0, 1, 2]]


def test_region_visit_order_sorts_by_the_eq_6_2_cost_with_alpha_two_thirds() -> None:
    # Costs: (2/3)sqrt(2) = 0.94, 2/3 + 1/3 = 1.0, (2/3)sqrt(10) = 2.11.
    assert pytest.approx(2 / 3) == MCM_ALPHA
    assert region_visit_order(ROBOT, LINE).tolist() == [0, 1, 2]
    assert region_visit_order((4.5, 1), LINE).tolist() == [2, 1, 0]


def test_intercept_time_is_distance_over_speed_difference_table_6_2() -> None:
    assert intercept_expected_time((0, 0), (30, 40), robot_speed=3.0, target_speed=1.0) == 25.0


def test_a_robot_no_faster_than_the_target_never_intercepts_it() -> None:
    assert intercept_expected_time((0, 0), (3, 4), robot_speed=1.0, target_speed=1.0) == math.inf


def test_a_robot_on_the_target_intercepts_it_at_once() -> None:
    assert intercept_expected_time((1, 1), (1, 1), robot_speed=1.0, target_speed=2.0) == 0.0


def test_travel_time_is_distance_over_speed_table_7_1() -> None:
    assert travel_time((0, 0), (3, 4), speed=2.0) == 2.5


def test_travel_time_needs_a_positive_speed() -> None:
    with pytest.raises(ValueError, match="speed"):
        travel_time((0, 0), (3, 4), speed=0.0)


def test_coverage_time_is_area_over_swept_rate_table_7_1() -> None:
    assert coverage_time(area=20.0, coverage_width=0.5, speed=2.0) == 20.0


def test_coverage_time_needs_a_positive_width_and_speed() -> None:
    with pytest.raises(ValueError, match="positive"):
        coverage_time(area=20.0, coverage_width=0.0, speed=2.0)
