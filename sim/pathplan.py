"""The grid path planner `GoTo` drives by (§5.5.3): free cells for a robot's clearance.

The world's static geometry (walls, obstacles, crashed robots' bodies), grown by the
clearance, blocks cells of a grid of at most `MAX_CELLS` along the longer side; A* over
the 8-connected free cells, without corner cutting, then line-of-sight shortcuts give
the waypoints. Free cells are labelled by connected part, so that a goal in another
part is known unreachable at once.
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Sequence

import numpy as np

from demircf.mission.model import Point
from sim.world import World, distance

MAX_CELLS = 160
"""Cells along the longer side of the planning grid, at most."""


class GridPlanner:
    """Free cells of the world for a robot of `clearance`, over the static geometry."""

    def __init__(
        self, world: World, clearance: float, extra: Sequence[Sequence[Point]] = ()
    ) -> None:
        width, height = world.size
        self.cell = max(clearance, max(width, height) / MAX_CELLS)
        self.nx, self.ny = math.ceil(width / self.cell), math.ceil(height / self.cell)
        xs = (np.arange(self.nx) + 0.5) * self.cell
        ys = (np.arange(self.ny) + 0.5) * self.cell
        gx, gy = np.meshgrid(xs, ys)
        margin = clearance + 0.5 * self.cell
        blocked = (gx < margin) | (gy < margin) | (gx > width - margin) | (gy > height - margin)
        for vertices in [*(obstacle.vertices for obstacle in world.obstacles), *extra]:
            blocked |= polygon_distance(gx, gy, vertices) < margin
        for (cx, cy), radius in world.static_discs():
            blocked |= np.hypot(gx - cx, gy - cy) < radius + margin
        self.free: list[bool] = (~blocked).ravel().tolist()
        self.adjacent = [
            self._neighbours(index) if free else [] for index, free in enumerate(self.free)
        ]
        self.component = self._components()

    def plan(self, start: Point, goal: Point) -> list[Point] | None:
        """Waypoints from `start` to `goal` (the last one `goal` itself), or None."""
        begin, end = self._nearest_free(start), self._nearest_free(goal)
        if begin is None or end is None or self.component[begin] != self.component[end]:
            return None
        if self.is_free(start) and self.is_free(goal) and self.visible(start, goal):
            return [goal]
        cells = self._astar(begin, end)
        points = [self.center(index) for index in cells]
        if self.is_free(start):
            points[0] = start
        if self.is_free(goal):
            points[-1] = goal
        waypoints = self._shortcut(points)
        if waypoints[-1] != goal:
            waypoints.append(goal)
        return waypoints[1:]

    def center(self, index: int) -> Point:
        row, col = divmod(index, self.nx)
        return ((col + 0.5) * self.cell, (row + 0.5) * self.cell)

    def visible(self, a: Point, b: Point) -> bool:
        """Whether the segment `a`-`b` stays in free cells."""
        samples = max(1, math.ceil(2.0 * distance(a, b) / self.cell))
        return all(
            self.is_free((a[0] + (b[0] - a[0]) * k / samples, a[1] + (b[1] - a[1]) * k / samples))
            for k in range(samples + 1)
        )

    def _index(self, point: Point) -> int | None:
        col, row = int(point[0] // self.cell), int(point[1] // self.cell)
        if 0 <= col < self.nx and 0 <= row < self.ny:
            return row * self.nx + col
        return None

    def is_free(self, point: Point) -> bool:
        """Whether `point` lies in a free cell."""
        index = self._index(point)
        return index is not None and self.free[index]

    def _nearest_free(self, point: Point, rings: int = 3) -> int | None:
        """The free cell under `point`, else the nearest within a few rings of cells."""
        index = self._index(point)
        if index is not None and self.free[index]:
            return index
        col, row = int(point[0] // self.cell), int(point[1] // self.cell)
        candidates = [
            (math.hypot(dc, dr), (row + dr) * self.nx + col + dc)
            for dr in range(-rings, rings + 1)
            for dc in range(-rings, rings + 1)
            if 0 <= col + dc < self.nx and 0 <= row + dr < self.ny
        ]
        free = [candidate for candidate in sorted(candidates) if self.free[candidate[1]]]
        return free[0][1] if free else None

    def _neighbours(self, index: int) -> list[tuple[int, float]]:
        row, col = divmod(index, self.nx)
        found = []
        for dr, dc, cost in _MOVES:
            r, c = row + dr, col + dc
            if 0 <= r < self.ny and 0 <= c < self.nx:
                other = r * self.nx + c
                # No corner cutting: both side cells must be free on a diagonal move.
                if self.free[other] and (
                    dr == 0
                    or dc == 0
                    or (self.free[row * self.nx + c] and self.free[r * self.nx + col])
                ):
                    found.append((other, cost))
        return found

    def _components(self) -> list[int]:
        """A label per cell; free cells that connect share it."""
        label = [-1] * len(self.free)
        for seed, free in enumerate(self.free):
            if not free or label[seed] >= 0:
                continue
            label[seed] = seed
            stack = [seed]
            while stack:
                for other, _ in self.adjacent[stack.pop()]:
                    if label[other] < 0:
                        label[other] = seed
                        stack.append(other)
        return label

    def _astar(self, begin: int, end: int) -> list[int]:
        """Cells of a shortest 8-connected path (octile-distance heuristic)."""
        nx = self.nx
        goal_row, goal_col = divmod(end, nx)
        diagonal = math.sqrt(2) - 1
        adjacent = self.adjacent
        cost = {begin: 0.0}
        parent = {begin: begin}
        frontier = [(0.0, begin)]
        done = set()
        while frontier:
            _, index = heapq.heappop(frontier)
            if index == end:
                break
            if index in done:
                continue
            done.add(index)
            here = cost[index]
            for other, step in adjacent[index]:
                new = here + step
                if new < cost.get(other, math.inf):
                    cost[other], parent[other] = new, index
                    row, col = divmod(other, nx)
                    dr, dc = abs(row - goal_row), abs(col - goal_col)
                    estimate = dr + dc + (diagonal - 1) * min(dr, dc)
                    heapq.heappush(frontier, (new + estimate, other))
        cells = [end]
        while cells[-1] != begin:
            cells.append(parent[cells[-1]])
        return cells[::-1]

    def _shortcut(self, points: list[Point]) -> list[Point]:
        """Keep only the points where the line of sight from the last kept one breaks."""
        kept = [points[0]]
        for previous, point in itertools.pairwise(points):
            if previous is not kept[-1] and not self.visible(kept[-1], point):
                kept.append(previous)
        kept.append(points[-1])
        return kept


_MOVES = [
    (dr, dc, math.hypot(dr, dc)) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if (dr, dc) != (0, 0)
]


def polygon_distance(x: np.ndarray, y: np.ndarray, vertices: Sequence[Point]) -> np.ndarray:
    """Distance from each point to a polygon (zero inside)."""
    best = np.full(x.shape, np.inf)
    inside = np.zeros(x.shape, dtype=bool)
    for (ax, ay), (bx, by) in zip(vertices, [*vertices[1:], vertices[0]], strict=True):
        ex, ey = bx - ax, by - ay
        t = np.clip(((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey), 0.0, 1.0)
        best = np.minimum(best, np.hypot(x - ax - t * ex, y - ay - t * ey))
        crosses = (ay > y) != (by > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            inside ^= crosses & (x < ax + (y - ay) * ex / np.where(ey == 0, 1, ey))
    return np.where(inside, 0.0, best)


def planner(world: World, clearance: float) -> GridPlanner:
    """The world's planner for `clearance`, built once per static geometry."""
    key = ("grid", round(clearance, 9))
    if key not in world.cache:
        world.cache[key] = GridPlanner(world, clearance)
    planned: GridPlanner = world.cache[key]
    return planned


def box_outlines(world: World) -> list[list[Point]]:
    """The corners of every box, where it lies now."""
    outlines = []
    for box in world.boxes.values():
        x, y, angle = world.pose(box.id)
        cos, sin = math.cos(angle), math.sin(angle)
        hx, hy = 0.5 * box.size[0], 0.5 * box.size[1]
        outlines.append(
            [
                (x + u * cos - v * sin, y + u * sin + v * cos)
                for u, v in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))
            ]
        )
    return outlines
