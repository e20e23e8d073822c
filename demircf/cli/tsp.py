"""`demircf tsp`: one robot's open-loop route over a TSPLIB instance (thesis §5.5.1)."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from demircf.planning import ils
from demircf.planning.costs import FAC_ALPHA
from demircf.planning.routing import HEURISTICS, construct_route, improve, route_length
from demircf.planning.tsplib import load_tsplib

DEFAULT_KICKS = ils.KICKS
"""Most kicks of `demircf tsp --improve` (`demircf.planning.ils`)."""
DEFAULT_SECONDS = ils.SECONDS
"""Wall-clock budget of `demircf tsp --improve`, in seconds."""


def _alpha(text: str) -> float:
    """argparse type for --alpha: a number in [0, 1]."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"must lie in [0, 1], got {text}")
    return value


def _count(text: str) -> int:
    """argparse type for --kicks and --seed: a non-negative integer."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must not be negative, got {text}")
    return value


def _seconds(text: str) -> float:
    """argparse type for --seconds: a positive number of seconds."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not value > 0.0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a positive number of seconds, got {text}")
    return value


def register(sub: Any) -> None:
    """Add the `tsp` sub-command."""
    parser = sub.add_parser(
        "tsp",
        help="route one robot over a TSPLIB instance with the CC or FAC heuristic",
        description=(
            "Build the open-loop route a single DEMiR-CF robot drives over a TSPLIB "
            "instance: start at node 1 (the first node of the file), repeatedly go to the "
            "unvisited node of lowest cost, never return. Distances are plain Euclidean "
            "distances between the coordinates, whatever EDGE_WEIGHT_TYPE says."
        ),
    )
    parser.add_argument("file", metavar="FILE.tsp", help="TSPLIB file with a NODE_COORD_SECTION")
    parser.add_argument(
        "--heuristic",
        choices=HEURISTICS,
        default="fac",
        help="cost function: cc (Eq. 5.3) or fac (Eq. 5.4); default fac",
    )
    parser.add_argument(
        "--alpha",
        type=_alpha,
        default=None,
        help=f"FAC weight of the robot-to-target distance, in [0, 1]; default {FAC_ALPHA}",
    )
    parser.add_argument(
        "--improve",
        action="store_true",
        help=(
            "then shorten the route by an iterated local search (2-opt and Or-opt over "
            "nearest neighbours, from segment-local double-bridge kicks)"
        ),
    )
    parser.add_argument(
        "--kicks",
        type=_count,
        default=DEFAULT_KICKS,
        help=(
            "with --improve: most double-bridge kicks of the iterated search, 0 for "
            f"plain 2-opt/Or-opt to a local optimum; default {DEFAULT_KICKS}"
        ),
    )
    parser.add_argument(
        "--seconds",
        type=_seconds,
        default=DEFAULT_SECONDS,
        help=(
            "with --improve: wall-clock budget of the iterated search, which stops at "
            "the kick count or the budget, whichever comes first (the route depends on "
            f"the machine's speed only when the budget ends it); default {DEFAULT_SECONDS}"
        ),
    )
    parser.add_argument(
        "--seed", type=_count, default=0, help="seed of the kicks (same seed, same route)"
    )
    parser.add_argument(
        "--json",
        action="store_true",
        help=(
            "print {instance, n, heuristic, alpha, length, route, repair} as JSON (route: "
            "node ids; repair: kicks made, seconds, out_of_time, or null without --improve)"
        ),
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Route the instance and print its length (or the JSON record); 2 on bad input."""
    if args.heuristic == "cc" and args.alpha is not None:
        print("demircf tsp: --alpha applies only to --heuristic fac", file=sys.stderr)
        return 2
    try:
        instance = load_tsplib(args.file)
    except ValueError as err:
        print(f"demircf tsp: {err}", file=sys.stderr)
        return 2
    alpha = FAC_ALPHA if args.alpha is None else args.alpha
    route = construct_route(instance.points, args.heuristic, alpha)
    account: dict[str, Any] | None = None
    if args.improve:
        if args.kicks:
            done = ils.repair(instance.points, route, args.kicks, args.seed, args.seconds)
            route = done.route
            account = {
                "kicks": done.kicks,
                "seconds": round(done.seconds, 3),
                "out_of_time": done.out_of_time,
            }
        else:
            route = improve(instance.points, route)
    length = route_length(instance.points, route)
    if args.json:
        record = {
            "instance": instance.name,
            "n": instance.n,
            "heuristic": args.heuristic,
            "alpha": alpha if args.heuristic == "fac" else None,
            "length": length,
            "route": [index + 1 for index in route],
            "repair": account,
        }
        print(json.dumps(record))
    else:
        method = "CC" if args.heuristic == "cc" else f"FAC (alpha = {alpha:g})"
        repair = ""
        if args.improve:
            kicks = ""
            if account is not None:
                stop = ", out of time" if account["out_of_time"] else ""
                kicks = f" with {account['kicks']} kicks in {account['seconds']:.2f} s{stop}"
            repair = f", improved by 2-opt/Or-opt{kicks}"
        print(
            f"{instance.name}: {instance.n} nodes, {method}{repair}: open-loop length {length:.2f}"
        )
    return 0
