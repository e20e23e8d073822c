"""`demircf run SCENARIO.yaml`: one simulated run with its summary, trace and picture."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

FAULT_HELP = (
    "a fault to add, repeatable: crash:R3@40, crash:R3#1 (after its 1st task), "
    "trap:R2@30+20, loss:0.5@10-60, partition:R1,R2|R3@10-50, blackout:R1@10-20, "
    "arrive:R4@60, task:VISIT@30:2.5,1.0, release:7@30"
)


def add_scenario_options(parser: argparse.ArgumentParser) -> None:
    """The options `run` and `sweep` share."""
    parser.add_argument("scenario", type=Path, help="scenario YAML file")
    parser.add_argument("--robots", type=int, help="use K robots (copies when K is larger)")
    parser.add_argument("--loss", type=float, help="the radio's per-copy loss probability")
    parser.add_argument("--fault", action="append", default=[], metavar="SPEC", help=FAULT_HELP)
    parser.add_argument("--time-limit", type=float, help="simulated seconds at most")
    parser.add_argument(
        "--objective",
        choices=["path", "time"],
        help="what the team optimizes (the mission's objective by default; §5.2.1.3)",
    )
    parser.add_argument(
        "--bid",
        choices=["cc", "fac", "insertion"],
        help=(
            "bid rule for missions whose tasks all have a location: cc/fac (Eq. 5.1 rough "
            "schedules, Algorithms 3-4) or insertion (SSI team plan); the mission's by default"
        ),
    )


def register(sub: Any) -> None:
    """Add the `run` sub-command."""
    parser = sub.add_parser(
        "run",
        help="run a scenario in the simulator",
        description=(
            "Run SCENARIO to completion or its time limit; write DIR/summary.json, "
            "DIR/trace.jsonl and DIR/paths.png. Exit 0 when the mission completed, 1 when "
            "it did not, 2 on bad input."
        ),
    )
    add_scenario_options(parser)
    parser.add_argument("--seed", type=int, default=1, help="the run's seed (1)")
    parser.add_argument("--out", type=Path, default=Path("out/run"), help="output folder")
    parser.add_argument(
        "--record", choices=["gif", "mp4"], help="also write the animation DIR/run.gif or run.mp4"
    )
    parser.add_argument("--no-render", action="store_true", help="write no picture")
    parser.set_defaults(run=run)


def overrides(args: argparse.Namespace) -> Any:
    """The scenario overrides the shared options ask for."""
    from sim.outputs import Overrides

    return Overrides(
        args.robots, args.loss, tuple(args.fault), args.time_limit, args.objective, args.bid
    )


def load(args: argparse.Namespace, command: str) -> Any:
    """The scenario with the overrides, or None after printing why it is bad."""
    from sim.outputs import prepare

    if args.robots is not None and args.robots < 1:
        print(f"demircf {command}: --robots must be at least 1", file=sys.stderr)
        return None
    if args.loss is not None and not 0.0 <= args.loss <= 1.0:
        print(f"demircf {command}: --loss must be in [0, 1]", file=sys.stderr)
        return None
    try:
        return prepare(args.scenario, overrides(args))
    except ValueError as error:
        print(error, file=sys.stderr)
        return None


def run(args: argparse.Namespace) -> int:
    """Run once and say where the outputs are."""
    from sim.outputs import run_to

    scenario = load(args, "run")
    if scenario is None:
        return 2
    result = run_to(
        scenario,
        args.seed,
        args.out,
        render=not args.no_render,
        recording=args.record,
        progress=sys.stderr.isatty(),
    )
    s = result.summary
    print(
        f"{s['scenario']} seed {s['seed']}: completed={s['completed']} "
        f"tasks {s['tasks_achieved']}/{s['tasks_total']} sim {s['sim_time_s']:.1f} s "
        f"path {s['total_path_m']:.2f} m wall {s['wall_time_s']:.2f} s"
    )
    print(f"summary: {args.out / 'summary.json'}")
    if not args.no_render:
        print(f"picture: {args.out / 'paths.png'}")
    return 0 if s["completed"] else 1
