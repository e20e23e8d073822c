"""Cost functions of DEMiR-CF (Sariel 2007, §5.2.1, §6.2, Table 6.2, Table 7.1).

Every function here is pure: it takes robot and target positions as points or arrays of
points (rows of x, y) and returns numbers or numpy arrays. Distances are plain Euclidean
distances, as in the thesis. Lower cost means more attractive to the robot.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

FAC_ALPHA = 0.6
"""Weight of the robot-to-target distance in FAC; 0.6 gave the best results (§5.2.1.2)."""

MCM_ALPHA = 2.0 / 3.0
"""Weight of the robot-to-waypoint distance in the MCM region heuristic (§6.2.2, Eq. 6.2)."""

_TIE_RTOL = 1e-12
"""Relative tolerance under which two distances count as equal when breaking ties."""


def as_points(points: ArrayLike) -> NDArray[np.float64]:
    """Return `points` as a float array of shape (m, 2), raising ValueError on any other shape."""
    array = np.asarray(points, dtype=np.float64)
    if array.ndim == 1 and array.size == 0:
        return array.reshape(0, 2)
    if array.ndim != 2 or array.shape[1] != 2:
        raise ValueError(f"expected an array of 2-D points, got shape {array.shape}")
    return array


def as_point(point: ArrayLike) -> NDArray[np.float64]:
    """Return `point` as a float array of shape (2,), raising ValueError on any other shape."""
    array = np.asarray(point, dtype=np.float64)
    if array.shape != (2,):
        raise ValueError(f"expected one 2-D point, got shape {array.shape}")
    return array


def distances(origin: ArrayLike, points: ArrayLike) -> NDArray[np.float64]:
    """Euclidean distance from `origin` to every row of `points` (the thesis's `dist`)."""
    delta = as_points(points) - as_point(origin)
    return np.hypot(delta[:, 0], delta[:, 1])


def pairwise_distances(points: ArrayLike) -> NDArray[np.float64]:
    """Symmetric matrix of Euclidean distances between all rows of `points`."""
    array = as_points(points)
    x, y = array[:, 0], array[:, 1]
    return np.hypot(x[:, None] - x[None, :], y[:, None] - y[None, :])


def relative_distances(
    robot: ArrayLike, others: ArrayLike, targets: ArrayLike
) -> NDArray[np.float64]:
    """reldist(r_j, t_i) of Eq. 5.1 / Eq. 6.1 for every target.

    It is the robot's distance to the target minus the smallest distance from any other
    active robot (`others`, one row per robot) to it. With no other active robot it is
    the plain distance, as §6.2.1 states.
    """
    own = distances(robot, targets)
    other_robots = as_points(others)
    if len(other_robots) == 0:
        return own
    nearest_other: NDArray[np.float64] = _apart(other_robots, as_points(targets)).min(axis=0)
    return own - nearest_other


def _apart(robots: NDArray[np.float64], targets: NDArray[np.float64]) -> NDArray[np.float64]:
    """Distance from every robot (rows) to every target (columns), in one numpy pass."""
    return np.hypot(
        robots[:, None, 0] - targets[None, :, 0], robots[:, None, 1] - targets[None, :, 1]
    )


def rough_target_set(
    robot: ArrayLike,
    others: ArrayLike,
    targets: ArrayLike,
    precedes: ArrayLike | None = None,
) -> NDArray[np.intp]:
    """Indices of the targets in the robot's rough schedule T_Rj (Eq. 5.1).

    A target belongs to T_Rj when the robot is strictly closer to it than every other
    active robot (reldist < 0). A robot with no other active robot keeps every target.

    Eq. 5.1 as written leaves a target that lies as near to two robots as to each other
    (reldist = 0) out of both sets, and out of every set when they are its nearest: two
    robots on one spot (a shared start, or two that drove to one target) then leave
    every target nearest them unvisited for ever, since only an idle robot whose set is
    empty stays idle (Algorithm 3). With `precedes` (one flag per other robot: whether
    this robot comes before it, e.g. by id) a tie goes to the robot that precedes every
    other robot tied with it, so that robots sharing one view of the team's positions
    split the unvisited targets into sets that cover them all and never overlap. Ties
    are distances equal within a relative 1e-12.
    """
    target_points = as_points(targets)
    other_robots = as_points(others)
    if len(other_robots) == 0:
        return np.arange(len(target_points))
    own = distances(robot, target_points)
    apart = _apart(other_robots, target_points)
    nearest = apart.min(axis=0)
    tie = np.isclose(own, nearest, rtol=_TIE_RTOL, atol=1e-12)
    closer = (own < nearest) & ~tie
    if precedes is None:
        return np.flatnonzero(closer)
    first = np.asarray(precedes, dtype=bool).reshape(-1)
    if first.shape != (len(other_robots),):
        raise ValueError(f"precedes needs one flag per other robot, got {first.shape}")
    tied_with = np.isclose(apart, own[None, :], rtol=_TIE_RTOL, atol=1e-12)
    wins = np.all(first[:, None] | ~tied_with, axis=0)
    return np.flatnonzero(closer | (tie & wins))


def closest_cost(robot: ArrayLike, targets: ArrayLike) -> NDArray[np.float64]:
    """CC, the Closest Cost of Eq. 5.3: c_ji = dist(r_j, t_i) for every target."""
    return distances(robot, targets)


def boundary_targets(robot: ArrayLike, targets: ArrayLike) -> tuple[int, int]:
    """Indices (b1, b2), b1 <= b2, of the two targets farthest apart (Eq. 5.4, Eq. 6.2).

    When several pairs share the maximum distance, the pair with a member closest to the
    robot wins (§6.2.2). Pairs still tied after that go to the one with the larger
    indices, i.e. the last one met when scanning (b1, b2) in index order.
    """
    target_points = as_points(targets)
    if len(target_points) == 0:
        raise ValueError("boundary targets of an empty target set")
    if len(target_points) == 1:
        return 0, 0
    apart = pairwise_distances(target_points)
    diameter = apart.max()
    tied = np.isclose(apart, diameter, rtol=_TIE_RTOL, atol=0.0)
    first, second = np.nonzero(np.triu(tied, k=1))
    to_robot = distances(robot, target_points)
    nearest_member = np.minimum(to_robot[first], to_robot[second])
    closest = np.isclose(nearest_member, nearest_member.min(), rtol=_TIE_RTOL, atol=0.0)
    chosen = np.flatnonzero(closest)[-1]
    return int(first[chosen]), int(second[chosen])


def farthest_addition_cost(
    robot: ArrayLike, targets: ArrayLike, alpha: float = FAC_ALPHA
) -> NDArray[np.float64]:
    """FAC, the Farthest Addition Cost of Eq. 5.4 (and Eq. 6.2), for every target.

    c_ji = alpha * dist(r_j, t_i)
           + (1 - alpha) * [dist(t_b1, t_b2) - max(dist(t_i, t_b1), dist(t_i, t_b2))]

    where t_b1, t_b2 are the boundary targets of the given set (`boundary_targets`).
    The second term is a penalty that is zero for the boundary targets themselves and
    grows for targets near the middle, so the robot is drawn to one end of the set.
    """
    if not 0.0 <= alpha <= 1.0:
        raise ValueError(f"alpha must lie in [0, 1], got {alpha}")
    target_points = as_points(targets)
    if len(target_points) == 0:
        return np.zeros(0)
    b1, b2 = boundary_targets(robot, target_points)
    diameter = math.dist(target_points[b1], target_points[b2])
    to_boundary = np.maximum(
        distances(target_points[b1], target_points), distances(target_points[b2], target_points)
    )
    return alpha * distances(robot, target_points) + (1.0 - alpha) * (diameter - to_boundary)


def mcm_regions(
    robot: ArrayLike, others: ArrayLike, waypoints: ArrayLike
) -> list[NDArray[np.intp]]:
    """The robot's rough regions W_jk over the unvisited waypoints (§6.2.1, Eq. 6.1).

    There is one region per robot believed to run properly (this robot and `others`).
    Waypoints are sorted by reldist in descending order and the array is cut into
    contiguous parts of nearly equal size (the earlier parts take the spare waypoints).
    The regions are returned as index arrays, the region of highest interest first:
    the one holding the waypoints with the lowest reldist, which this robot is
    relatively closest to.
    """
    reldist = relative_distances(robot, others, waypoints)
    descending = np.argsort(-reldist, kind="stable")
    parts = np.array_split(descending, len(as_points(others)) + 1)
    return [np.sort(part) for part in reversed(parts)]


def region_visit_order(
    robot: ArrayLike, waypoints: ArrayLike, alpha: float = MCM_ALPHA
) -> NDArray[np.intp]:
    """Order in which a robot visits the waypoints of its region W_j (§6.2.2, Eq. 6.2).

    Waypoints are sorted from the smallest to the largest Eq. 6.2 cost, which is the FAC
    formula over the region with alpha = 2/3; equal costs keep index order.
    """
    return np.argsort(farthest_addition_cost(robot, waypoints, alpha), kind="stable")


def intercept_expected_time(
    robot: ArrayLike, target: ArrayLike, robot_speed: float, target_speed: float
) -> float:
    """Expected time to intercept a moving target (Table 6.2).

    t_E = E[dist(r_j, t_i)] / E[speed_diff(r_j, t_i)], with the expected positions given
    as `robot` and `target` and the speed difference taken as robot_speed - target_speed.
    A robot that is not faster than the target can never close the gap: the cost is
    infinite.
    """
    gap = math.dist(as_point(robot), as_point(target))
    closing_speed = robot_speed - target_speed
    if gap == 0.0:
        return 0.0
    if closing_speed <= 0.0:
        return math.inf
    return gap / closing_speed


def travel_time(start: ArrayLike, goal: ArrayLike, speed: float) -> float:
    """Estimated straight-line travel time from `start` to `goal` (Table 7.1).

    Locate/Pick-up: from the robot to the object's location. Deliver/Push: from the
    object's initial location to its final destination, at the carrying or pushing speed.
    """
    if speed <= 0.0:
        raise ValueError(f"speed must be positive, got {speed}")
    return math.dist(as_point(start), as_point(goal)) / speed


def coverage_time(area: float, coverage_width: float, speed: float) -> float:
    """Estimated time to cover (clean) an environment of `area` (Table 7.1, Clean).

    A robot sweeping a strip `coverage_width` wide at `speed` covers
    coverage_width * speed of area per unit time, so covering everything takes
    area / (coverage_width * speed).
    """
    if area < 0.0:
        raise ValueError(f"area must not be negative, got {area}")
    if coverage_width <= 0.0 or speed <= 0.0:
        raise ValueError(
            f"coverage width and speed must be positive, got {coverage_width} and {speed}"
        )
    return area / (coverage_width * speed)
