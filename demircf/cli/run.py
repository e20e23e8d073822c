"""`demircf run SCENARIO.yaml`: one simulated run with its summary, trace and picture."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

FAULT_HELP = (
    "a fault to add, repeatable: crash:R3@40, crash:R3#1 (after its 1st task), "
    "trap:R2@30+20, loss:0.5@10-60, partition:R1,R2|R3@10-50, blackout:R1@10-20, "
    "arrive:R4@60, task:7@30 (mission task 7 withheld until 30 s), task:VISIT@30:2.5,1.0 "
    "(a new VISIT task at (2.5, 1.0) at 30 s)"
)


def add_scenario_options(parser: argparse.ArgumentParser, optional: bool = False) -> None:
    """The options `run` and `sweep` share; `optional`: the scenario may come from a file."""
    if optional:
        help_text = "scenario YAML file (default: the one --faults-file names)"
        parser.add_argument("scenario", type=Path, nargs="?", help=help_text)
    else:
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
        choices=["cc", "fac", "insertion", "dptss"],
        help=(
            "bid rule for missions whose tasks all have a location: cc/fac (Eq. 5.1 rough "
            "schedules, Algorithms 3-4), insertion (SSI team plan, the default of a "
            "target-visiting mission) or dptss (the simulator's own costs, DPTSS); the "
            "mission's by default"
        ),
    )
    parser.add_argument(
        "--task-switching",
        type=float,
        metavar="M",
        help=(
            "task switching (§4.4): a free robot takes over a task another executes when "
            "its cost is below the holder's by the fraction M in [0, 1); the mission's by default"
        ),
    )


MAX_TIME_LIMIT = 86_400.0
"""The longest `--time-limit`: one simulated day."""


def register(sub: Any) -> None:
    """Add the `run` sub-command."""
    parser = sub.add_parser(
        "run",
        help="run a scenario in the simulator",
        description=(
            "Run SCENARIO to completion or its time limit; write DIR/summary.json, "
            "DIR/trace.jsonl, DIR/events.jsonl and DIR/paths.png, and print how the run "
            "ended (the summary's outcome: completed, settled with unachievable tasks, or "
            "time limit with the beliefs still unsettled). Exit 0 when the mission "
            "completed (and, with --check-trace, its trace is a behaviour of the spec), 1 "
            "when it did not, 2 on bad input."
        ),
    )
    add_scenario_options(parser, optional=True)
    parser.add_argument(
        "--faults-file",
        type=Path,
        metavar="F",
        help=(
            "a run saved by `demircf campaign` (JSON: scenario, seed, loss, faults): run its "
            "scenario with its seed, base loss and faults; --seed, --loss and --fault "
            "given as well take precedence or add to them"
        ),
    )
    parser.add_argument("--seed", type=int, help="the run's seed (1, or the --faults-file seed)")
    parser.add_argument(
        "--out",
        type=Path,
        help="output folder (default: out/runs/SCENARIO/seed-N, by the file's name and the seed)",
    )
    parser.add_argument(
        "--json", action="store_true", help="print the summary as JSON instead of the lines"
    )
    parser.add_argument(
        "--record", choices=["gif", "mp4"], help="also write the animation DIR/run.gif or run.mp4"
    )
    parser.add_argument("--no-render", action="store_true", help="write no picture")
    parser.add_argument(
        "--check-trace",
        action="store_true",
        help="then validate DIR/trace.jsonl against the spec with TLC (demircf check-trace)",
    )
    parser.set_defaults(run=run)


def overrides(args: argparse.Namespace) -> Any:
    """The scenario overrides the shared options ask for."""
    from sim.outputs import Overrides

    return Overrides(
        args.robots,
        args.loss,
        tuple(args.fault),
        args.time_limit,
        args.objective,
        args.bid,
        args.task_switching,
    )


def load(args: argparse.Namespace, command: str) -> Any:
    """The scenario with the overrides, or None after printing why it is bad."""
    from sim.outputs import prepare

    problem = option_problem(args)
    if problem:
        print(f"demircf {command}: {problem}", file=sys.stderr)
        return None
    try:
        return prepare(args.scenario, overrides(args))
    except ValueError as error:
        print(error, file=sys.stderr)
        return None


def option_problem(args: argparse.Namespace) -> str | None:
    """What is wrong with the shared options, if anything."""
    from sim.scenario import MAX_ROBOTS

    if args.robots is not None and not 1 <= args.robots <= MAX_ROBOTS:
        return f"--robots must be in 1..{MAX_ROBOTS} (the simulator's bound on the team)"
    if args.loss is not None and not 0.0 <= args.loss <= 1.0:
        return "--loss must be in [0, 1]"
    switching = args.task_switching
    if switching is not None and not (math.isfinite(switching) and 0.0 <= switching < 1.0):
        return "--task-switching must be in [0, 1)"
    limit = args.time_limit
    if limit is not None and not (math.isfinite(limit) and 0 < limit <= MAX_TIME_LIMIT):
        return f"--time-limit must be a number of seconds in (0, {MAX_TIME_LIMIT:g}]"
    return None


def read_faults_file(args: argparse.Namespace) -> str | None:
    """Fill the scenario, seed, loss and faults from `--faults-file`; why not, or None."""
    path = args.faults_file
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as error:
        return f"{path}: cannot read: {error}"
    except json.JSONDecodeError as error:
        return f"{path}:{error.lineno}: not JSON: {error.msg}"
    if not isinstance(data, dict):
        return f"{path}: expected a JSON object with scenario, seed, loss and faults"
    checks = {
        "scenario": lambda v: isinstance(v, str) and v != "",
        "seed": lambda v: isinstance(v, int) and not isinstance(v, bool),
        "loss": lambda v: v is None or (isinstance(v, int | float) and 0.0 <= v <= 1.0),
        "faults": lambda v: isinstance(v, list) and all(isinstance(f, str) for f in v),
    }
    for key, valid in checks.items():
        if key not in data:
            return f"{path}: missing field {key!r}"
        if not valid(data[key]):
            return f"{path}: field {key!r} is invalid: {data[key]!r}"
    if args.scenario is None:
        args.scenario = Path(data["scenario"])
    if args.seed is None:
        args.seed = data["seed"]
    if args.loss is None:
        args.loss = data["loss"]
    args.fault = [*data["faults"], *args.fault]
    return None


def default_out(scenario: Path, seed: int) -> Path:
    """The output folder of a run given no ``--out``: one per scenario file and seed."""
    return Path("out") / "runs" / scenario.stem / f"seed-{seed}"


def run(args: argparse.Namespace) -> int:
    """Run once and say how it ended and where the outputs are."""
    from demircf.mission.model import Problem
    from sim.lint import lint
    from sim.outcome import outcome_line
    from sim.outputs import run_to, writable_problem

    if args.faults_file is not None:
        problem = read_faults_file(args)
        if problem:
            print(f"demircf run: {problem}", file=sys.stderr)
            return 2
    if args.scenario is None:
        print("demircf run: give a SCENARIO or a --faults-file", file=sys.stderr)
        return 2
    if args.seed is None:
        args.seed = 1
    if args.out is None:
        args.out = default_out(args.scenario, args.seed)
    problem = writable_problem(args.out)
    if problem:
        print(f"demircf run: --out {args.out}: {problem}", file=sys.stderr)
        return 2
    scenario = load(args, "run")
    if scenario is None:
        return 2
    for warning in lint(scenario):
        located = Problem(warning.path, f"warning: {warning.message}", warning.line)
        print(located.render(scenario.source), file=sys.stderr)
    result = run_to(
        scenario,
        args.seed,
        args.out,
        render=not args.no_render,
        recording=args.record,
        progress=sys.stderr.isatty(),
    )
    s = result.summary
    if args.json:
        print(json.dumps(s, indent=1))
    else:
        print(f"{s['scenario']} seed {s['seed']}: {outcome_line(s)}")
        print(
            f"path {s['total_path_m']:.2f} m, {s['copies']['sent']} copies sent, "
            f"wall {s['wall_time_s']:.2f} s"
        )
        print(f"summary: {args.out / 'summary.json'}")
        if not args.no_render:
            print(f"picture: {args.out / 'paths.png'}")
    if args.check_trace:
        from demircf.cli.check_trace import check

        verdict = check(args.out)
        if verdict != 0:
            return verdict
    return 0 if s["completed"] else 1
