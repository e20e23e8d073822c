"""MCM survey regions as ordinary tasks (thesis §6.2.1-6.2.2, Eq. 6.1 and 6.2).

Instead of one task per waypoint, each UUV cuts the waypoints it believes unvisited into
one region per UUV it believes active and offers the regions for auction like any task.
This module holds the pure part: how regions are cut (`define`), named (`RegionNames`),
described (`region_task`, `members`) and priced and walked (`region_cost`,
`next_waypoint`), and the small area a crawler told of no contact searches by itself
and the rings around it (`local_cells`, `local_rings`, §6.3). Deciding when to cut, and
what is known visited, is the caller's.

A region's task id says when it was defined and how many visited waypoints its definer
knew of, so that robots that cut at the same second with the same knowledge name the
same regions alike (the protocol resolves their auctions as for any task), and a newer,
better-informed definition ranks above an older one.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from demircf.mission.model import Point, RelInfo, Task
from demircf.planning.costs import (
    MCM_ALPHA,
    as_points,
    distances,
    farthest_addition_cost,
    mcm_regions,
)

REGION_TYPE = "REGION"
"""The task type of a survey region (§6.2.1's interest points W_k)."""

REGION_BASE = 1_000_000
"""Region task ids start here, above any mission or discovered task id."""

_PREFIX = "waypoints:"


@dataclass(frozen=True)
class RegionNames:
    """Task ids of regions: ``base + ((second * (waypoints + 1) + visited) * slots + slot)``.

    Attributes:
        waypoints: how many waypoints the survey has.
        slots: how many UUVs the team has at most (one region slot each).
        base: the first region id.
    """

    waypoints: int
    slots: int
    base: int = REGION_BASE

    def id(self, second: int, visited: int, slot: int) -> int:
        """The id of region `slot` cut at `second` with `visited` waypoints known visited."""
        return self.base + (second * (self.waypoints + 1) + visited) * self.slots + slot

    def is_region(self, task: int) -> bool:
        """Whether `task` is a region id."""
        return task >= self.base

    def epoch(self, task: int) -> int:
        """The definition a region belongs to; a greater epoch is newer or better informed."""
        return (task - self.base) // self.slots

    def visited(self, task: int) -> int:
        """How many visited waypoints the definer of region `task` knew of."""
        return self.epoch(task) % (self.waypoints + 1)


def define(
    team: Sequence[str], positions: Mapping[str, Point], unvisited: Mapping[int, Point]
) -> dict[str, tuple[int, ...]]:
    """Cut the unvisited waypoints into one region per UUV of `team` (§6.2.1, Eq. 6.1).

    In team order (the smaller id first, §6.2.2's tie rule), each UUV takes its region of
    highest interest: the share of the waypoints left with the lowest reldist from it to
    the UUVs still without a region (`demircf.planning.costs.mcm_regions`). The regions partition
    the waypoints, and anyone who knows the same positions and visits cuts the same ones.
    Returns each UUV's region as sorted waypoint ids; UUVs left with none are omitted.
    """
    left = sorted(unvisited)
    regions: dict[str, tuple[int, ...]] = {}
    for index, robot in enumerate(team):
        if not left:
            break
        others = [positions[other] for other in team[index + 1 :]]
        points = [unvisited[w] for w in left]
        first = mcm_regions(positions[robot], np.reshape(others, (-1, 2)), points)[0]
        if len(first) == 0:
            continue  # fewer waypoints than UUVs: the later ones take them
        regions[robot] = tuple(left[i] for i in first)
        taken = set(regions[robot])
        left = [w for w in left if w not in taken]
    return regions


def region_task(
    task_id: int, waypoints: Sequence[int], points: Mapping[int, Point], reqcap: frozenset[str]
) -> Task:
    """The REGION task over `waypoints`: its location is their centroid (the region's
    interest point, §6.2.2), its object names them (`members` reads them back)."""
    xs = [points[w][0] for w in waypoints]
    ys = [points[w][1] for w in waypoints]
    centre = (round(sum(xs) / len(xs), 6), round(sum(ys) / len(ys), 6))
    info = RelInfo(location=centre, object=_PREFIX + ",".join(str(w) for w in waypoints))
    return Task(task_id, REGION_TYPE, reqcap=reqcap, relinfo=info)


def members(task: Task) -> tuple[int, ...]:
    """The waypoint ids of a REGION task; empty for any other task."""
    name = task.relinfo.object or ""
    if task.type != REGION_TYPE or not name.startswith(_PREFIX):
        return ()
    return tuple(int(w) for w in name[len(_PREFIX) :].split(",") if w)


def next_waypoint(robot: Point, points: Sequence[Point], alpha: float = MCM_ALPHA) -> int:
    """Index of the waypoint to visit next: the smallest Eq. 6.2 cost from where the
    robot is, over the waypoints of its region still to visit (§6.2.2)."""
    return int(np.argmin(farthest_addition_cost(robot, as_points(points), alpha)))


def region_cost(robot: Point, points: Sequence[Point]) -> float:
    """A robot's bid for a region (Table 6.2): its distance to the region's interest
    point, the waypoint it would visit first (Eq. 6.2); 0 when nothing is left to visit."""
    if not points:
        return 0.0
    first = next_waypoint(robot, points)
    return float(distances(robot, [points[first]])[0])


def local_cells(anchor: Point, radius: float, spacing: float, size: Point) -> tuple[Point, ...]:
    """A crawler's small area (§6.3, loss rate 1): the centres of the `spacing`-wide
    cells that tile the `size` area from its origin (the last of a row or column may be
    narrower) and lie within `radius` of `anchor`, row by row from the bottom. A camera
    of range `spacing / 2` driven through a cell's centre sees the whole cell's width."""
    if radius <= 0.0 or spacing <= 0.0:
        return ()
    cols, rows = (_centres(extent, spacing) for extent in size)
    return tuple(
        (round(x, 6), round(y, 6))
        for y in rows
        for x in cols
        if math.dist((x, y), anchor) <= radius
    )


def local_rings(
    anchor: Point, radius: float, spacing: float, size: Point
) -> tuple[tuple[Point, ...], ...]:
    """A crawler's small area, then the rings around it, outward (§6.3, loss rate 1).

    Ring 0 is `local_cells` within `radius` of `anchor`; ring k the cells whose centres
    lie within `radius + k * spacing` and not within the ring before, each in
    `local_cells` order. Empty rings are left out, and the last ring reaches the cell
    farthest from `anchor`: the rings partition the world's cells."""
    if radius <= 0.0 or spacing <= 0.0:
        return ()
    cells = local_cells(anchor, math.inf, spacing, size)
    farthest = max((math.dist(c, anchor) for c in cells), default=-1.0)
    rings: list[tuple[Point, ...]] = []
    inner, outer = -1.0, radius
    while inner < farthest:
        ring = tuple(c for c in cells if inner < math.dist(c, anchor) <= outer)
        if ring:
            rings.append(ring)
        inner, outer = outer, outer + spacing
    return tuple(rings)


def _centres(extent: float, spacing: float) -> list[float]:
    """Centres of the `spacing`-wide cells of [0, extent]; the last one may be narrower."""
    count = math.ceil(extent / spacing)
    return [(i * spacing + min((i + 1) * spacing, extent)) / 2.0 for i in range(count)]
