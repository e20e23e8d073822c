"""Centralized MTRP baselines of §5.5.2 and what a user would pick instead.

Each takes an `Instance` and returns one route (target indices) per robot:

* `prim` — Prim allocation (Lagoudakis et al. 2004): a minimum spanning forest grown
  from all robot starts at once (Prim's rule: the cheapest edge from a tree to an
  unreached target), each robot taking its tree, walked depth first. PRIM-ORG walks the
  children in the order they joined the tree; PRIM-SD walks the smallest subtree first
  (shortest subtree selection), so that the largest one, left last, is never walked back.
* `ssi` — sequential single-item auctions with insertion bids (Lagoudakis et al. 2005),
  without repair: `demircf.planning.teamplan.insert_sequentially`.
* `ortools` — OR-Tools routing, open routes (each robot ends at a dummy node at distance
  0), guided local search under a time limit; for the time objective the longest route
  is minimized (a global span cost) with the total as a small secondary cost.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bench.mtrp_instances import Instance
from demircf.mission.model import Objective
from demircf.planning.costs import pairwise_distances
from demircf.planning.teamplan import insert_sequentially

Routes = list[list[int]]


def _apart(instance: Instance) -> np.ndarray:
    return pairwise_distances(np.vstack([instance.starts, instance.points]))


def prim(instance: Instance, smallest_first: bool) -> Routes:
    """PRIM-ORG (`smallest_first` False) or PRIM-SD (True)."""
    r, t = instance.robots, instance.targets
    apart = _apart(instance)
    children: dict[int, list[int]] = {i: [] for i in range(r + t)}
    reached = np.zeros(r + t, dtype=bool)
    reached[:r] = True
    best = apart[:r].min(axis=0)
    parent = apart[:r].argmin(axis=0)
    best[:r] = np.inf
    for _ in range(t):
        node = int(np.argmin(np.where(reached, np.inf, best)))
        reached[node] = True
        children[int(parent[node])].append(node)
        closer = ~reached & (apart[node] < best)
        best[closer] = apart[node][closer]
        parent[closer] = node
    weight: dict[int, float] = {}

    def subtree(node: int) -> float:
        total = sum(apart[node, c] + subtree(c) for c in children[node])
        weight[node] = total
        return total

    routes = []
    for robot in range(r):
        subtree(robot)
        route: list[int] = []
        stack = [robot]
        while stack:
            node = stack.pop()
            if node >= r:
                route.append(node - r)
            kids = children[node]
            if smallest_first:
                kids = sorted(kids, key=lambda c: (apart[node, c] + weight[c], c))
            stack.extend(reversed(kids))
        routes.append(route)
    return routes


def ssi(instance: Instance, objective: Objective) -> Routes:
    """SSI with insertion bids (MiniMax bids for the time objective), no repair."""
    routes = insert_sequentially(_apart(instance), instance.robots, objective)
    return [[node - instance.robots for node in route[1:]] for route in routes]


SCALE = 1000.0
"""OR-Tools takes integer arc costs: distances in thousandths."""


def guided_local_search(seconds: float) -> Any:
    """OR-Tools routing parameters: parallel cheapest insertion first, then guided local
    search for `seconds`."""
    from ortools.constraint_solver import pywrapcp, routing_enums_pb2

    params = pywrapcp.DefaultRoutingSearchParameters()
    params.first_solution_strategy = (
        routing_enums_pb2.FirstSolutionStrategy.PARALLEL_CHEAPEST_INSERTION
    )
    params.local_search_metaheuristic = (
        routing_enums_pb2.LocalSearchMetaheuristic.GUIDED_LOCAL_SEARCH
    )
    params.time_limit.FromMilliseconds(int(seconds * 1000))
    return params


def ortools(instance: Instance, objective: Objective, seconds: float) -> Routes:
    """OR-Tools routing with guided local search for `seconds` (see the module doc)."""
    from ortools.constraint_solver import pywrapcp

    r, t = instance.robots, instance.targets
    apart = _apart(instance)
    sink = r + t
    size = r + t + 1
    scaled = np.zeros((size, size), dtype=np.int64)
    scaled[: r + t, : r + t] = np.rint(apart * SCALE).astype(np.int64)
    scaled[:, :r] = 10**9  # no arc back into a start
    scaled[:, sink] = 0
    manager = pywrapcp.RoutingIndexManager(size, r, list(range(r)), [sink] * r)
    model = pywrapcp.RoutingModel(manager)

    def arc(i: int, j: int) -> int:
        return int(scaled[manager.IndexToNode(i), manager.IndexToNode(j)])

    callback = model.RegisterTransitCallback(arc)
    model.SetArcCostEvaluatorOfAllVehicles(callback)
    if objective is Objective.TIME:
        model.AddDimension(callback, 0, 10**9, True, "length")
        model.GetDimensionOrDie("length").SetGlobalSpanCostCoefficient(100)
    params = guided_local_search(seconds)
    solution = model.SolveWithParameters(params)
    if solution is None:
        raise RuntimeError(f"{instance.key}: OR-Tools found no solution")
    routes = []
    for vehicle in range(r):
        route, index = [], solution.Value(model.NextVar(model.Start(vehicle)))
        while not model.IsEnd(index):
            route.append(manager.IndexToNode(index) - r)
            index = solution.Value(model.NextVar(index))
        routes.append(route)
    return routes
