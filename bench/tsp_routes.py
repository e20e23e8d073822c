"""One robot's own route against proven optima, up to 150 targets (issue 29 item 6).

Every instance of `bench.tsp_instances` (the TSPLIB files of the given folders with at
most 150 nodes, and seeded uniform and clustered ones) is solved as Table 5.1 poses it
(§5.5.1, App. B: open path from node 1, no return, plain Euclidean distances). Per
instance: the proven optimum (HiGHS with subtour cuts, cached), the FAC route (Eq. 5.4),
`demircf tsp --improve`'s repair of it (`demircf.planning.ils.repair` under its default
kick count and wall-clock budget) with its wall and CPU time, and OR-Tools' routing with
guided local search under a 2 s budget for comparison (`bench.mtrp_baselines`). Exit 1
when a repaired route is more than 0.5 % above its optimum.

    python bench/tsp_routes.py [--data DIR]... [--json FILE] [--md FILE]
    python bench/tsp_routes.py --replay FILE --render-to DIR   (the page from stored rows)
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from tqdm import tqdm

from bench.mtrp import measured_here
from bench.mtrp_baselines import ortools
from bench.mtrp_instances import Instance, path_cost
from bench.tsp_instances import (
    OptimaCache,
    RouteInstance,
    open_length,
    random_instances,
    tsplib_instances,
)
from demircf.mission.model import Objective
from demircf.planning import ils
from demircf.planning.costs import FAC_ALPHA
from demircf.planning.routing import construct_route

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_DATA = ROOT.parent / "shared" / "data" / "tsplib"
DEFAULT_OPTIMA = Path("bench/data/tsp_optima.json")
TARGET = 0.5
"""The largest accepted deviation of a repaired route from its optimum, in percent."""
BOUND = 2.0
"""The issue's time bound per instance, in seconds."""


def percent_above(value: float, reference: float) -> float:
    """How far `value` lies above `reference`, in percent of `reference`."""
    return 100.0 * (value - reference) / reference


def gls_length(instance: RouteInstance, seconds: float) -> float:
    """OR-Tools' guided local search for `seconds`, open path from node 0."""
    points = instance.points
    mtrp = Instance(1, instance.n - 1, 0, points[:1], points[1:], family=instance.name)
    return path_cost(mtrp, ortools(mtrp, Objective.PATH, seconds))


def measure_one(
    instance: RouteInstance,
    optimum: float,
    kicks: int,
    seconds: float,
    seed: int,
    ortools_seconds: float,
) -> dict[str, Any]:
    """One row: FAC, its repair (lengths, kicks, wall and CPU seconds), OR-Tools."""
    points = instance.points
    fac = construct_route(points, "fac", FAC_ALPHA)
    wall, cpu = time.perf_counter(), time.process_time()
    done = ils.repair(points, fac, kicks, seed, seconds)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    ours = open_length(points, done.route)
    gls = gls_length(instance, ortools_seconds) if ortools_seconds > 0 else None
    return {
        "instance": instance.name,
        "family": instance.family,
        "n": instance.n,
        "optimum": optimum,
        "fac": open_length(points, fac),
        "ours": ours,
        "ours_pct": percent_above(ours, optimum),
        "kicks": done.kicks,
        "out_of_time": done.out_of_time,
        "wall": wall,
        "cpu": cpu,
        "ortools": gls,
        "ortools_pct": None if gls is None else percent_above(gls, optimum),
    }


def _pct(value: float | None) -> str:
    return "—" if value is None else f"{round(value, 2) + 0.0:+.2f} %"


def render(result: dict[str, Any]) -> str:
    """The results page, from the stored result alone."""
    rows = result["rows"]
    settings = result["settings"]
    measured = result["measured"]
    worst = max(rows, key=lambda row: row["ours_pct"])
    slowest = max(rows, key=lambda row: row["wall"])
    mean = sum(row["ours_pct"] for row in rows) / len(rows)
    gls = [row["ortools_pct"] for row in rows if row["ortools_pct"] is not None]
    lines = [
        "# One robot's own route against proven optima, up to 150 targets",
        "",
        f"Reproduce with `{result['command']}`",
        "",
        "The problem as Table 5.1 poses it (§5.5.1, App. B): one robot starts on node 1, "
        "visits every other node once and does not return; distances are plain Euclidean "
        "between the coordinates. Optima are proven by HiGHS with subtour cuts "
        "(`bench/tsp_instances.py`, cached in `bench/data/tsp_optima.json`, gap 0). "
        "*ours* is `demircf tsp --improve` on the FAC route (Eq. 5.4, alpha 0.6): "
        f"`demircf.planning.ils.repair`, at most {settings['kicks']} kicks within "
        f"{settings['seconds']:g} s of wall clock, seed {settings['seed']}. OR-Tools: "
        f"routing with guided local search for {settings['ortools_seconds']:g} s "
        "(parallel cheapest insertion first).",
        "",
        f"Measured at commit {measured['commit']} on {measured['machine']}, "
        f"load average {measured['load']} at the start (other work shared the cores: "
        "the CPU column is the search's own time).",
        "",
        f"**{len(rows)} instances: ours {mean:+.2f} % above the optimum on average, "
        f"{worst['ours_pct']:+.2f} % at worst ({worst['instance']}); longest repair "
        f"{slowest['wall']:.2f} s of wall clock ({slowest['instance']}).**"
        + (f" OR-Tools GLS: {sum(gls) / len(gls):+.2f} % on average." if gls else ""),
        "",
        "| instance | family | n | optimum | FAC | ours | kicks | wall s | CPU s | OR-Tools GLS |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for row in rows:
        clock = f"{row['wall']:.2f}" + (" (budget)" if row["out_of_time"] else "")
        lines.append(
            f"| {row['instance']} | {row['family']} | {row['n']} | {row['optimum']:.2f} "
            f"| {_pct(percent_above(row['fac'], row['optimum']))} | {_pct(row['ours_pct'])} "
            f"| {row['kicks']} | {clock} | {row['cpu']:.2f} | {_pct(row['ortools_pct'])} |"
        )
    lines += [
        "",
        "Percentages are above the proven optimum. *(budget)*: the wall-clock budget, not "
        "the kick count, ended the search (only then does the route depend on the "
        "machine's speed). The TSPLIB files (Reinelt 1991) are not shipped with the "
        "project beyond Table 5.1's four: put them in a folder and name it with `--data`; "
        "a file whose coordinates differ from the cached optimum's is solved again.",
    ]
    return "\n".join(lines) + "\n"


def build_parser() -> argparse.ArgumentParser:
    """Command-line options."""
    parser = argparse.ArgumentParser(
        description=(
            "One robot's open-loop route (FAC, then demircf tsp --improve's repair) "
            "against proven optima on TSPLIB and random instances up to 150 targets."
        ),
        epilog=f"Exit status 1 if a repaired route is more than {TARGET} % above its "
        "optimum, 2 on bad input.",
    )
    parser.add_argument(
        "--data",
        type=Path,
        action="append",
        metavar="DIR",
        help="a folder of TSPLIB .tsp files (repeatable; default: ../shared/data/tsplib)",
    )
    parser.add_argument(
        "--random-seed", type=int, default=1, help="seed of the random instances (default 1)"
    )
    parser.add_argument("--no-random", action="store_true", help="leave the random instances out")
    parser.add_argument(
        "--optima",
        type=Path,
        default=DEFAULT_OPTIMA,
        metavar="FILE",
        help=f"the cache of proven optima (default {DEFAULT_OPTIMA}); misses are solved",
    )
    parser.add_argument(
        "--only-cached",
        action="store_true",
        help="leave out the instances without a cached optimum rather than solve them",
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of the repair (default 0)")
    parser.add_argument(
        "--kicks", type=int, default=ils.KICKS, help=f"most kicks (default {ils.KICKS})"
    )
    parser.add_argument(
        "--seconds",
        type=float,
        default=ils.SECONDS,
        help=f"wall-clock budget of the repair (default {ils.SECONDS})",
    )
    parser.add_argument(
        "--ortools-seconds",
        type=float,
        default=BOUND,
        help=f"OR-Tools guided local search budget, 0 to leave it out (default {BOUND})",
    )
    parser.add_argument("--json", type=Path, metavar="FILE", help="write the result as JSON")
    parser.add_argument("--md", type=Path, metavar="FILE", help="write the results page")
    parser.add_argument("--replay", type=Path, metavar="FILE", help="render a stored --json")
    parser.add_argument(
        "--render-to", type=Path, metavar="DIR", help="with --replay: write DIR/tsp_routes.md"
    )
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    return parser


def _command(argv: Sequence[str]) -> str:
    """The command that reproduces the run (replay options left out)."""
    kept: list[str] = []
    skip = False
    for arg in argv:
        if skip:
            skip = False
        elif arg in ("--replay", "--render-to"):
            skip = True
        elif arg != "--no-progress":
            kept.append(arg)
    return " ".join(["python bench/tsp_routes.py", *kept])


def main(argv: Sequence[str] | None = None) -> int:
    """Measure (or replay), print the page, write the requested files."""
    args = build_parser().parse_args(argv)
    arguments = list(sys.argv[1:] if argv is None else argv)
    if args.replay is not None:
        try:
            result = json.loads(args.replay.read_text(encoding="utf-8"))
            text = render(result)
        except (OSError, ValueError, KeyError, TypeError) as err:
            print(
                f"bench/tsp_routes.py: {args.replay}: not a stored result ({err})", file=sys.stderr
            )
            return 2
        if args.render_to is not None:
            args.render_to.mkdir(parents=True, exist_ok=True)
            (args.render_to / "tsp_routes.md").write_text(text, encoding="utf-8")
        else:
            print(text, end="")
        return 0
    if args.kicks < 0 or not args.seconds > 0 or args.ortools_seconds < 0:
        print(
            "bench/tsp_routes.py: --kicks >= 0, --seconds > 0, --ortools-seconds >= 0",
            file=sys.stderr,
        )
        return 2
    try:
        cache = OptimaCache(args.optima)
        instances = tsplib_instances(args.data or [DEFAULT_DATA])
    except ValueError as err:
        print(f"bench/tsp_routes.py: {err}", file=sys.stderr)
        return 2
    if not args.no_random:
        instances += random_instances(args.random_seed)
    if args.only_cached:
        instances = [instance for instance in instances if cache.has(instance)]
    if not instances:
        print("bench/tsp_routes.py: no instance to measure", file=sys.stderr)
        return 2
    load = f"{os.getloadavg()[0]:.1f}" if hasattr(os, "getloadavg") else "unknown"
    rows = []
    for instance in tqdm(instances, disable=args.no_progress, desc="routes", unit="instance"):
        optimum = float(cache.get(instance)["value"])
        row = measure_one(
            instance, optimum, args.kicks, args.seconds, args.seed, args.ortools_seconds
        )
        rows.append(row)
    result = {
        "command": _command(arguments),
        "settings": {
            "kicks": args.kicks,
            "seconds": args.seconds,
            "seed": args.seed,
            "ortools_seconds": args.ortools_seconds,
        },
        "measured": {**measured_here(), "load": load},
        "rows": rows,
    }
    text = render(result)
    print(text, end="")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(result, indent=1) + "\n", encoding="utf-8")
    if args.md:
        args.md.parent.mkdir(parents=True, exist_ok=True)
        args.md.write_text(text, encoding="utf-8")
    far = [row["instance"] for row in rows if row["ours_pct"] > TARGET]
    if far:
        print(f"more than {TARGET} % above the optimum: {', '.join(far)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
