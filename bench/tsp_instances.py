"""Single-robot route instances up to 150 targets and their proven optima (thesis §5.5.1).

The problem is Table 5.1's (App. B): one robot starts on the first node, visits every
other node once and does not return; distances are plain Euclidean between the
coordinates. Two families:

* **TSPLIB** files (Reinelt 1991) of at most `MAX_TARGETS` nodes, read from one or more
  folders (`tsplib_instances`).
* **random** instances drawn from a seed (`random_instance`): uniform points on a
  1000 x 1000 square, or clustered ones (Gaussian clusters around uniform centres, the
  DIMACS challenge's clustered generator in spirit).

`OptimaCache` keeps each instance's proven optimum in a JSON file, solved once by the
MTRP integer program of `bench.mtrp_instances.optimum` with one robot (HiGHS, subtour
cuts added until none is violated: the gap is 0) and bound to the instance by a hash
of its coordinates, so that a changed file is solved again rather than misjudged.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from bench.mtrp_instances import Instance, optimum, path_cost
from demircf.planning.tsplib import load_tsplib

MAX_TARGETS = 150
"""The largest instance the single-robot table covers (issue 29 item 6)."""
SIDE = 1000.0
"""Side of the square random instances are drawn in."""
KINDS = ("uniform", "clustered")
"""The random families."""


@dataclass(frozen=True, eq=False)
class RouteInstance:
    """One instance: a name, its family (`tsplib`, `uniform`, `clustered`) and its nodes;
    row 0 is where the robot starts."""

    name: str
    family: str
    points: NDArray[np.float64]

    @property
    def n(self) -> int:
        """Number of nodes, the start included."""
        return len(self.points)

    @property
    def fingerprint(self) -> str:
        """A hash of the coordinates (binds a cached optimum to these very nodes)."""
        data = np.ascontiguousarray(self.points, dtype="<f8").tobytes()
        return hashlib.sha256(data).hexdigest()[:16]


def tsplib_instances(
    folders: Iterable[Path], max_targets: int = MAX_TARGETS
) -> list[RouteInstance]:
    """Every `*.tsp` file of `folders` with at most `max_targets` nodes, by name; the
    first folder wins for a name found twice. A file that cannot be read raises
    `TsplibError` (a ValueError naming the file and line)."""
    found: dict[str, RouteInstance] = {}
    for folder in folders:
        if not Path(folder).is_dir():
            raise ValueError(f"{folder}: not a folder of TSPLIB files")
        for path in sorted(Path(folder).glob("*.tsp")):
            if path.stem in found:
                continue
            instance = load_tsplib(path)
            if instance.n <= max_targets:
                found[path.stem] = RouteInstance(path.stem, "tsplib", instance.points)
    return sorted(found.values(), key=lambda item: (item.n, item.name))


def random_instance(kind: str, n: int, seed: int) -> RouteInstance:
    """Instance `kind-n-seed`: `n` nodes drawn from a generator seeded by (kind, n, seed).

    `clustered` draws n // 10 centres uniformly and each node around a random centre with
    a standard deviation of SIDE / 20, clipped to the square."""
    if kind not in KINDS:
        raise ValueError(f"unknown random family {kind!r}; choose one of {KINDS}")
    rng = np.random.default_rng([KINDS.index(kind), n, seed])
    if kind == "uniform":
        points = rng.uniform(0.0, SIDE, size=(n, 2))
    else:
        centres = rng.uniform(0.0, SIDE, size=(max(2, n // 10), 2))
        around = centres[rng.integers(0, len(centres), size=n)]
        points = np.clip(around + rng.normal(0.0, SIDE / 20, size=(n, 2)), 0.0, SIDE)
    return RouteInstance(f"{kind}{n}-s{seed}", kind, points)


RANDOM_SIZES = (70, 100, 130, 150)
"""Sizes of the random instances of the table, one uniform and one clustered each."""


def random_instances(seed: int, sizes: Sequence[int] = RANDOM_SIZES) -> list[RouteInstance]:
    """One uniform and one clustered instance of every size, drawn from `seed`."""
    return [random_instance(kind, n, seed) for kind in KINDS for n in sizes]


def open_length(points: NDArray[np.float64], route: Sequence[int]) -> float:
    """Length of the open path through `points` in `route` order."""
    steps = np.diff(points[list(route)], axis=0)
    return float(np.hypot(steps[:, 0], steps[:, 1]).sum())


def solve(instance: RouteInstance, time_limit: float = 3600.0) -> dict[str, Any]:
    """The proven optimum of `instance` as a cache record: the single-robot MTRP program
    of `bench.mtrp_instances.optimum` (the robot stands on node 0, the others are its
    targets). Raises RuntimeError when HiGHS proves nothing within `time_limit`."""
    points = instance.points
    mtrp = Instance(1, instance.n - 1, 0, points[:1], points[1:], family=instance.name)
    found = optimum(mtrp, time_limit=time_limit)
    route = [0, *(target + 1 for target in found.routes[0])]
    value = path_cost(mtrp, found.routes)
    return {
        "n": instance.n,
        "family": instance.family,
        "fingerprint": instance.fingerprint,
        "value": value,
        "gap": 0.0,
        "route": route,
        "seconds": round(found.seconds, 2),
        "cuts": found.cuts,
    }


class OptimaCache:
    """Proven optima by instance name in a JSON file; a miss (or a changed fingerprint)
    is solved and saved at once."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.data: dict[str, dict[str, Any]] = {}
        if path.exists():
            try:
                self.data = json.loads(path.read_text(encoding="utf-8"))["optima"]
            except (json.JSONDecodeError, KeyError, TypeError) as err:
                raise ValueError(f"{path}: not an optima cache ({err})") from err

    def has(self, instance: RouteInstance) -> bool:
        """Whether the cache holds this instance's optimum (same coordinates)."""
        found = self.data.get(instance.name)
        return found is not None and found.get("fingerprint") == instance.fingerprint

    def get(self, instance: RouteInstance) -> dict[str, Any]:
        """The optimum record of `instance`, solved and saved first if missing."""
        if not self.has(instance):
            self.data[instance.name] = solve(instance)
            self.save()
        return self.data[instance.name]

    def save(self) -> None:
        """Write the cache, names sorted."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        rows = ",\n".join(
            f"  {json.dumps(name)}: {json.dumps(self.data[name])}" for name in sorted(self.data)
        )
        head = {
            "problem": "open path from node 1, no return, plain Euclidean distances",
            "solver": "HiGHS MIP with iterative subtour cuts (bench.mtrp_instances.optimum)",
        }
        text = json.dumps(head, indent=1)[:-2] + ',\n "optima": {\n' + rows + "\n }\n}\n"
        self.path.write_text(text, encoding="utf-8")
