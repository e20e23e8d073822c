"""Random Multiple Traveling Robot Problem instances and their exact optima (thesis §5.5.2).

An instance is R robots at start points and T targets on a 100 x 100 grid, drawn from a
seed. Robots drive open paths (no return); the objective is the total path length.

`optimum` solves the integer program of Lagoudakis et al. (2004/2005) with HiGHS: a
binary x_ij for every arc start -> target, target -> target and target -> end (a dummy
sink at distance 0); every target has one arc in and one out, every start at most one
out; subtours among targets are cut iteratively (for a set S found cycling in the
solution, sum x_ij over i, j in S <= |S| - 1) until the solution has none, so the value
is a proven optimum. `OptimumCache` keeps the optima in a JSON file.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import highspy
import numpy as np
from numpy.typing import NDArray

from demircf.mission.model import Mission, RelInfo, Robot, Task
from demircf.planning.costs import pairwise_distances

GRID = 100.0
"""Side of the square the robots and targets are drawn in (§5.5.2)."""


@dataclass(frozen=True)
class Instance:
    """One MTRP instance: robot starts and targets, rows of (x, y)."""

    robots: int
    targets: int
    index: int
    starts: NDArray[np.float64]
    points: NDArray[np.float64]
    family: str = ""

    @property
    def key(self) -> str:
        """A stable name: family, R, T and index, e.g. ``r5-t30-3``, ``sweep-r4-t10-0``."""
        prefix = f"{self.family}-" if self.family else ""
        return f"{prefix}r{self.robots}-t{self.targets}-{self.index}"

    def mission(self, speed: float = 5.0) -> Mission:
        """The instance as a DEMiR-CF mission: one VISIT task per target."""
        robots = [
            Robot(f"R{i + 1}", frozenset(), speed, (float(x), float(y)))
            for i, (x, y) in enumerate(self.starts)
        ]
        tasks = [
            Task(i, "VISIT", relinfo=RelInfo(location=(float(x), float(y))))
            for i, (x, y) in enumerate(self.points)
        ]
        return Mission(tasks, robots, [], name=self.key)


def generate(robots: int, targets: int, index: int, seed: int = 0) -> Instance:
    """Instance `index` of the (R, T) cell: uniform points on the grid, seeded by all four."""
    rng = np.random.default_rng([seed, robots, targets, index])
    starts = rng.uniform(0.0, GRID, size=(robots, 2))
    points = rng.uniform(0.0, GRID, size=(targets, 2))
    return Instance(robots, targets, index, starts, points)


def path_cost(instance: Instance, routes: list[list[int]]) -> float:
    """Total length of open routes, one list of target indices per robot."""
    total = 0.0
    for start, route in zip(instance.starts, routes, strict=True):
        here = start
        for target in route:
            total += math.dist(here, instance.points[target])
            here = instance.points[target]
    return total


def route_lengths(instance: Instance, routes: list[list[int]]) -> list[float]:
    """The length of each robot's open route."""
    return [
        path_cost(instance, [route if i == j else [] for j in range(instance.robots)])
        for i, route in enumerate(routes)
    ]


@dataclass(frozen=True)
class Optimum:
    """A proven optimum: its value, the routes and the solve time."""

    value: float
    routes: list[list[int]]
    seconds: float
    cuts: int


def optimum(instance: Instance, time_limit: float = 600.0) -> Optimum:
    """The exact minimum total path length, by HiGHS with iterative subtour cuts.

    Raises:
        RuntimeError: HiGHS did not prove an optimum within `time_limit` seconds.
    """
    started = time.perf_counter()
    r, t = instance.robots, instance.targets
    nodes = np.vstack([instance.starts, instance.points])
    apart = pairwise_distances(nodes)
    arcs: list[tuple[int, int]] = []  # node r + i is target i; -1 is the sink
    costs: list[float] = []
    for i in range(r + t):
        for j in range(r, r + t):
            if i != j:
                arcs.append((i, j))
                costs.append(float(apart[i, j]))
    for i in range(r, r + t):
        arcs.append((i, -1))
        costs.append(0.0)
    h = _quiet_highs()
    h.setOptionValue("random_seed", 0)
    n = len(arcs)
    inf = highspy.kHighsInf
    h.addVars(n, np.zeros(n), np.ones(n))
    h.changeColsCost(n, np.arange(n, dtype=np.int32), np.asarray(costs))
    h.changeColsIntegrality(
        n, np.arange(n, dtype=np.int32), np.full(n, highspy.HighsVarType.kInteger)
    )
    into: dict[int, list[int]] = {j: [] for j in range(r, r + t)}
    out: dict[int, list[int]] = {i: [] for i in range(r + t)}
    for k, (i, j) in enumerate(arcs):
        out[i].append(k)
        if j >= 0:
            into[j].append(k)
    for j in range(r, r + t):
        _row(h, into[j], 1.0, 1.0)
        _row(h, out[j], 1.0, 1.0)
    for i in range(r):
        _row(h, out[i], -inf, 1.0)
    cuts = 0
    while True:
        remaining = time_limit - (time.perf_counter() - started)
        if remaining <= 0:
            raise RuntimeError(f"{instance.key}: no proven optimum in {time_limit:g} s")
        h.setOptionValue("time_limit", remaining)
        h.run()
        if h.getModelStatus() != highspy.HighsModelStatus.kOptimal:
            raise RuntimeError(f"{instance.key}: HiGHS stopped with {h.getModelStatus()}")
        x = np.asarray(h.getSolution().col_value)
        succ = {arcs[k][0]: arcs[k][1] for k in range(n) if x[k] > 0.5}
        routes, seen = [], set()
        for i in range(r):
            route, here = [], succ.get(i, -1)
            while here >= 0:
                route.append(here - r)
                seen.add(here)
                here = succ.get(here, -1)
            routes.append(route)
        loose = [j for j in range(r, r + t) if j not in seen]
        if not loose:
            value = path_cost(instance, routes)
            return Optimum(value, routes, time.perf_counter() - started, cuts)
        while loose:
            cycle, here = [], loose[0]
            while here not in cycle:
                cycle.append(here)
                here = succ[here]
            members = set(cycle)
            inside = [k for k, (i, j) in enumerate(arcs) if i in members and j in members]
            _row(h, inside, -inf, len(members) - 1.0)
            cuts += 1
            loose = [j for j in loose if j not in members]


def _quiet_highs() -> highspy.Highs:
    """A HiGHS instance that prints nothing (its banner goes to the C stdout)."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as sink:
            os.dup2(sink.fileno(), 1)
            h = highspy.Highs()
    finally:
        os.dup2(saved, 1)
        os.close(saved)
    h.setOptionValue("output_flag", False)
    return h


def _row(h: highspy.Highs, columns: list[int], lower: float, upper: float) -> None:
    h.addRow(lower, upper, len(columns), np.asarray(columns, dtype=np.int32), np.ones(len(columns)))


class OptimumCache:
    """Optima by instance key in a JSON file, solved on a miss and saved at once."""

    def __init__(self, path: Path, seed: int) -> None:
        self.path = path
        self.seed = seed
        self.data: dict[str, dict[str, Any]] = {}
        if path.exists():
            stored = json.loads(path.read_text(encoding="utf-8"))
            if stored.get("seed") != seed:
                raise ValueError(f"{path}: cache of seed {stored.get('seed')}, not {seed}")
            self.data = stored["optima"]

    def value(self, key: str) -> float:
        """The cached optimum of the instance named `key`."""
        return float(self.data[key]["value"])

    def get(self, instance: Instance) -> Optimum:
        """The cached optimum of `instance`, solving and saving it first if missing."""
        found = self.data.get(instance.key)
        if found is None:
            solved = optimum(instance)
            found = {
                "value": solved.value,
                "routes": solved.routes,
                "seconds": solved.seconds,
                "cuts": solved.cuts,
            }
            self.data[instance.key] = found
            self.path.parent.mkdir(parents=True, exist_ok=True)
            record = {"seed": self.seed, "optima": self.data}
            self.path.write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")
        return Optimum(
            float(found["value"]), found["routes"], float(found["seconds"]), int(found["cuts"])
        )
