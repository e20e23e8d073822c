"""Optimization objectives over rough schedules and the auction responses they imply.

§5.2.1.3 names two objectives for robots visiting targets: the total path length of the
team (energy) and the time to finish every target (search and rescue, a makespan). A
robot's rough schedule is a route through its targets; `schedule_path_length` and
`schedule_time` are the cost of that route under each objective, `team_cost` the team's
(a sum of paths, the longest time). When an auction for another task reaches a robot
that is itself auctioning or executing, Algorithm 5 (path) and Algorithm 6 (time)
decide whether it cancels its own task and whether it bids.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from demircf.mission.model import Objective
from demircf.planning.costs import as_point, as_points, distances, travel_time


def schedule_path_length(start: ArrayLike, route: ArrayLike) -> float:
    """Length of the open path from `start` through the `route` points in order."""
    points = np.vstack([as_point(start), as_points(route)])
    steps = np.diff(points, axis=0)
    return float(np.hypot(steps[:, 0], steps[:, 1]).sum())


def schedule_time(
    start: ArrayLike, route: ArrayLike, speed: float, work: Sequence[float] = ()
) -> float:
    """Time to drive from `start` through `route` at `speed`, plus the work at each stop.

    Travel legs are straight-line `travel_time`s (Table 7.1); `work` gives the time spent
    at each point of the route (empty for pure visits, as in the MTRP).
    """
    points = as_points(route)
    if work and len(work) != len(points):
        raise ValueError(f"{len(work)} work times for a route of {len(points)} points")
    total = 0.0
    here = as_point(start)
    for point in points:
        total += travel_time(here, point, speed)
        here = point
    return total + float(sum(work))


def team_cost(objective: Objective, robot_costs: Iterable[float]) -> float:
    """The team's cost from each robot's: the sum for PATH, the maximum for TIME."""
    costs = list(robot_costs)
    if objective is Objective.PATH:
        return float(sum(costs))
    return max(costs, default=0.0)


@dataclass(frozen=True)
class Response:
    """What robot r_j does when robot r_l's auction for task t_k reaches it.

    Attributes:
        cancel: cancel r_j's own auction or execution of its task t_i.
        bid: send r_j's cost for t_k as a bid.
    """

    cancel: bool
    bid: bool


def path_response(
    in_progress: bool, own_task: float, own_offered: float, offered: float
) -> Response:
    """Algorithm 5, response for path optimization.

    Args:
        in_progress: r_j is auctioning or executing its own task t_i.
        own_task: c_ji, r_j's cost for t_i.
        own_offered: c_jk, r_j's cost for the offered task t_k.
        offered: c_lk, the auctioneer r_l's cost for t_k.

    One auction ends at a time: r_j cancels its own when r_l's offer is cheaper than it
    (c_ji > c_lk), and bids when it would do t_k more cheaply than r_l (c_jk < c_lk).
    """
    return Response(cancel=in_progress and own_task > offered, bid=own_offered < offered)


def time_response(
    in_progress: bool, own_task: float, own_offered: float, offered: float, related: bool
) -> Response:
    """Algorithm 6, response for time optimization.

    Arguments as for `path_response`, plus `related`: t_k or r_l is close to r_j's rough
    schedule (see `near_rough_schedule`). r_j cancels its own task when t_k is cheaper
    for it (c_ji > c_jk), or when r_l's offer is cheaper and related to r_j's targets;
    unrelated parallel auctions go on. It bids when c_jk < c_lk.
    """
    cancel = in_progress and (own_task > own_offered or (own_task > offered and related))
    return Response(cancel=cancel, bid=own_offered < offered)


def respond(
    objective: Objective,
    in_progress: bool,
    own_task: float,
    own_offered: float,
    offered: float,
    related: bool = False,
) -> Response:
    """Algorithm 5 for `Objective.PATH`, Algorithm 6 for `Objective.TIME`."""
    if objective is Objective.PATH:
        return path_response(in_progress, own_task, own_offered, offered)
    return time_response(in_progress, own_task, own_offered, offered, related)


def near_rough_schedule(point: ArrayLike, robot: ArrayLike, rough_targets: ArrayLike) -> bool:
    """Whether `point` (t_k or r_l) is close to the robot's rough target set T_Rj.

    Close means nearer than the robot itself to at least one target of T_Rj: the test of
    Eq. 5.1 (a negative relative distance) applied to the point instead of another robot.
    """
    targets = as_points(rough_targets)
    if len(targets) == 0:
        return False
    return bool(np.any(distances(point, targets) < distances(robot, targets)))
