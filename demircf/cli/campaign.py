"""`demircf campaign`: randomized fault-injection runs with oracles, shrinking and a table."""

from __future__ import annotations

import argparse
import csv
import json
import statistics
import sys
import textwrap
from collections.abc import Sequence
from pathlib import Path
from typing import Any

MAX_RUNS = 100_000
"""The most runs one campaign accepts."""

LEGEND = (
    "feas: runs feasible by construction; done%: of those, completed; med s: median "
    "simulated time of the completed runs; infs: runs infeasible by construction; then "
    "failures by oracle: nondet (a repeated run gave another trace), exc (an exception), "
    "inc (a feasible run did not complete), false (an infeasible run claimed completion), "
    "safe (a spec invariant broke), replay (the trace is no behaviour of the FSM tables); "
    "loss<=X: the runs whose base loss is at most X"
)
"""What the columns of the campaign's table mean (docs/fault-campaigns.md)."""


def register(sub: Any) -> None:
    """Add the `campaign` sub-command."""
    from sim.fault_campaign import FAULT_CLASSES
    from sim.oracles import ORACLES
    from sim.pool import ENGINES

    parser = sub.add_parser(
        "campaign",
        help="randomized fault-injection runs checked by oracles, failures shrunk and saved",
        description=(
            "Draw exactly RUNS random fault schedules (round-robin over the scenarios and fault "
            "classes, from the master seed), mark each feasible or infeasible by "
            "construction, run them and check the oracles (" + ", ".join(ORACLES) + "). "
            "Every failing run is shrunk to a minimal failing fault list and saved as "
            "DIR/failures/*.json, which `demircf run --faults-file` replays. Writes "
            "DIR/campaign.csv (a row per run) and DIR/campaign.json (rows, the table "
            "scenario x fault class and the failures). Besides the RUNS runs, the first "
            "--repeat of them run once more (the nondeterminism oracle) and each failure is "
            "shrunk in at most --shrink-budget runs; the last line counts all three. With "
            "--missions random, the runs are RUNS random user missions instead (no scenario "
            "files, no --classes; see --missions). Exit 0 when no oracle failed, 1 "
            "otherwise, 2 on bad input."
        ),
    )
    parser.add_argument(
        "--missions",
        choices=("files", "random"),
        default="files",
        help=(
            "files (default): fault schedules drawn on the scenario files; random: RUNS "
            "random feasible user missions (sim.mission_draw: 2-8 robots, 4-20 tasks, "
            "obstacles, half with a limited radio range, half without a timing block, "
            "some with a crash or a withheld task), written to DIR/missions/*.yaml, run "
            "unshrunk; prints completion by factor and each failure's outcome, writes "
            "DIR/user_missions.json and DIR/user_missions.md, and saves failures as "
            "DIR/failures/N.yaml + N.json (`demircf run --faults-file DIR/failures/N.json`)"
        ),
    )
    parser.add_argument(
        "--time-limit",
        type=float,
        help="with --missions random: every mission's time limit in s (default: its own)",
    )
    parser.add_argument(
        "scenarios",
        nargs="*",
        type=Path,
        help="scenario files (default: the CI scenarios shipped with the package)",
    )
    parser.add_argument(
        "--runs", type=int, default=100, help="how many fault schedules to draw and run (100)"
    )
    parser.add_argument(
        "--master-seed",
        type=int,
        default=1,
        help="the seed the schedules and their run seeds are drawn from (1)",
    )
    parser.add_argument(
        "--classes",
        default=",".join(FAULT_CLASSES),
        help="comma list of fault classes (default all: " + ",".join(FAULT_CLASSES) + ")",
    )
    parser.add_argument("--jobs", type=int, default=1, help="parallel workers (1)")
    parser.add_argument(
        "--engine", choices=ENGINES, default="process", help="process (default) or ray"
    )
    parser.add_argument(
        "--address", help="with --engine ray: an existing cluster's address (e.g. auto)"
    )
    parser.add_argument(
        "--shrink-budget", type=int, default=40, help="runs at most to shrink one failure (40)"
    )
    parser.add_argument("--no-shrink", action="store_true", help="save failures unshrunk")
    parser.add_argument(
        "--repeat",
        type=int,
        default=5,
        help="run the first K runs once more and check their traces are equal (5)",
    )
    parser.add_argument("--out", type=Path, default=Path("out/campaign"), help="output folder")
    parser.add_argument(
        "--json", action="store_true", help="print DIR/campaign.json's table and failures"
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Draw, run, shrink, write and print; see the command's description."""
    from sim.fault_campaign import execute
    from sim.outputs import writable_problem
    from sim.pool import EngineError, run_all

    if args.missions == "random":
        return run_random(args)
    chosen = _arguments(args)
    if chosen is None:
        return 2
    scenarios, classes = chosen
    problem = writable_problem(args.out)
    if problem:
        print(f"demircf campaign: --out {args.out}: {problem}", file=sys.stderr)
        return 2
    cases = _draw(scenarios, args.runs, args.master_seed, classes, args.repeat)
    if cases is None:
        return 2
    progress = sys.stderr.isatty()
    try:
        outcomes = run_all(execute, cases, args.engine, args.jobs, args.address, "runs", progress)
        failing = [o for o in outcomes if o.failed]
        shrunk = []
        if failing and not args.no_shrink:
            jobs = [(o.case, o, args.shrink_budget) for o in failing]
            shrunk = run_all(
                _shrink_job, jobs, args.engine, args.jobs, args.address, "shrink", progress
            )
    except EngineError as error:
        print(f"demircf campaign: {error}", file=sys.stderr)
        return 2
    table = summary_table(outcomes)
    saved = _save_failures(args.out, failing, shrunk)
    _write(args.out, outcomes, table, saved, args)
    repeated = sum(1 for o in outcomes if o.case.repeat)
    shrinking = sum(small.runs for small in shrunk)
    if args.json:
        document = {"table": table, "failures": saved, "repeated": repeated}
        print(json.dumps({**document, "shrink_runs": shrinking}, indent=1))
        return 1 if failing else 0
    print(format_table(table))
    print(textwrap.fill(LEGEND, width=100))
    print(
        f"{len(failing)} failing run(s) of {len(outcomes)} "
        f"(and {repeated} repeated, {shrinking} to shrink); rows: {args.out / 'campaign.csv'}"
    )
    for path in saved:
        loss = "" if path["loss"] is None else f" (base loss {path['loss']})"
        print(f"failure: {path['file']}: {' '.join(path['faults']) or '(no fault)'}{loss}")
    return 1 if failing else 0


def _shrink_job(job: tuple[Any, Any, int]) -> Any:
    from sim.shrink import shrink

    case, outcome, budget = job
    return shrink(case, outcome, budget)


def _arguments(args: argparse.Namespace) -> tuple[list[str], list[str]] | None:
    from sim.catalogue import CAMPAIGN_SCENARIOS, SCENARIO_FOLDER
    from sim.fault_campaign import FAULT_CLASSES

    if not 1 <= args.runs <= MAX_RUNS:
        print(f"demircf campaign: --runs must be in 1..{MAX_RUNS}", file=sys.stderr)
        return None
    if args.jobs < 1 or args.shrink_budget < 0 or args.repeat < 0:
        message = "--jobs must be >= 1, --shrink-budget and --repeat >= 0"
        print(f"demircf campaign: {message}", file=sys.stderr)
        return None
    if args.address and args.engine != "ray":
        print("demircf campaign: --address needs --engine ray", file=sys.stderr)
        return None
    if args.time_limit is not None:
        print("demircf campaign: --time-limit applies to --missions random", file=sys.stderr)
        return None
    classes = [c.strip() for c in args.classes.split(",") if c.strip()]
    unknown = [c for c in classes if c not in FAULT_CLASSES]
    if unknown or not classes:
        known = ", ".join(FAULT_CLASSES)
        print(f"demircf campaign: --classes: unknown {unknown} (known: {known})", file=sys.stderr)
        return None
    paths = args.scenarios or [SCENARIO_FOLDER / f"{name}.yaml" for name in CAMPAIGN_SCENARIOS]
    missing = [str(p) for p in paths if not p.is_file()]
    if missing:
        print(f"demircf campaign: no such scenario file: {', '.join(missing)}", file=sys.stderr)
        return None
    return [str(p) for p in paths], classes


def _draw(scenarios: list[str], runs: int, seed: int, classes: list[str], repeat: int) -> Any:
    from sim.fault_campaign import draw_cases

    try:
        return draw_cases(scenarios, runs, seed, classes, repeat)
    except ValueError as error:
        print(error, file=sys.stderr)
        return None


def summary_table(outcomes: Sequence[Any]) -> dict[str, Any]:
    """Rows per (scenario, fault class) and a total: runs, feasible runs and how many
    completed, the median time of completed runs, infeasible runs, failures by oracle;
    and completion of the feasible runs by base loss band."""
    from sim.fault_campaign import loss_of
    from sim.oracles import ORACLES

    def row(group: Sequence[Any]) -> dict[str, Any]:
        feasible = [o for o in group if o.case.feasibility == "feasible"]
        done = [o for o in feasible if o.completed]
        times = [o.sim_time_s for o in group if o.completed]
        counts = {name: sum(1 for o in group if name in o.oracles()) for name in ORACLES}
        return {
            "runs": len(group),
            "feasible": len(feasible),
            "completed": len(done),
            "completed_pct": round(100.0 * len(done) / len(feasible), 1) if feasible else None,
            "median_time_s": round(statistics.median(times), 1) if times else None,
            "infeasible": sum(1 for o in group if o.case.feasibility == "infeasible"),
            "failures": counts,
        }

    keys = sorted({(Path(o.case.scenario).stem, o.case.fault_class) for o in outcomes})
    rows = []
    for scenario, kind in keys:
        group = [
            o
            for o in outcomes
            if Path(o.case.scenario).stem == scenario and o.case.fault_class == kind
        ]
        rows.append({"scenario": scenario, "fault_class": kind, **row(group)})
    bands = {}
    for limit in (0.5, 0.9):
        group = [o for o in outcomes if loss_of(o.case) <= limit]
        bands[f"loss<={limit}"] = row(group)
    return {"rows": rows, "total": row(list(outcomes)), "bands": bands}


def format_table(table: dict[str, Any]) -> str:
    """The table as text, one line per (scenario, fault class), then the total and bands."""
    from sim.oracles import ORACLES

    short = {
        "nondeterminism": "nondet",
        "exception": "exc",
        "incomplete": "inc",
        "false_completion": "false",
        "safety": "safe",
        "replay": "replay",
    }
    head = (
        f"{'scenario':<18} {'class':<11} {'runs':>5} {'feas':>5} {'done%':>6} {'med s':>7} "
        f"{'infs':>5} " + " ".join(f"{short[name]:>6}" for name in ORACLES)
    )
    lines = [head, "-" * len(head)]

    def line(name: str, kind: str, cell: dict[str, Any]) -> str:
        pct = "-" if cell["completed_pct"] is None else f"{cell['completed_pct']:.1f}"
        med = "-" if cell["median_time_s"] is None else f"{cell['median_time_s']:.1f}"
        fails = " ".join(f"{cell['failures'][o]:>6}" for o in ORACLES)
        return (
            f"{name:<18} {kind:<11} {cell['runs']:>5} {cell['feasible']:>5} {pct:>6} "
            f"{med:>7} {cell['infeasible']:>5} {fails}"
        )

    lines += [line(r["scenario"], r["fault_class"], r) for r in table["rows"]]
    lines.append("-" * len(head))
    lines.append(line("all", "", table["total"]))
    lines += [line("all", band, cell) for band, cell in table["bands"].items()]
    return "\n".join(lines)


def _save_failures(
    out: Path, failing: Sequence[Any], shrunk: Sequence[Any]
) -> list[dict[str, Any]]:
    folder = out / "failures"
    folder.mkdir(parents=True, exist_ok=True)
    saved = []
    for position, outcome in enumerate(failing):
        small = shrunk[position] if shrunk else None
        case = small.case if small else outcome.case
        final = small.outcome if small else outcome
        record = {
            **case.to_file(),
            "oracles": final.oracles(),
            "findings": [{"oracle": f.oracle, "detail": f.detail} for f in final.findings],
            "original_faults": list(outcome.case.faults),
            "original_loss": outcome.case.loss,
            "original_oracles": outcome.oracles(),
            "shrink_runs": small.runs if small else 0,
        }
        name = f"{outcome.case.index:05d}-{Path(case.scenario).stem}.json"
        (folder / name).write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")
        saved.append({"file": str(folder / name), "faults": record["faults"], "loss": case.loss})
    return saved


def _write(
    out: Path, outcomes: Sequence[Any], table: dict[str, Any], saved: Any, args: Any
) -> None:
    rows = [o.row() for o in outcomes]
    with open(out / "campaign.csv", "w", newline="", encoding="utf-8") as sheet:
        writer = csv.DictWriter(sheet, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    document = {
        "runs": args.runs,
        "master_seed": args.master_seed,
        "classes": args.classes.split(","),
        "engine": args.engine,
        "table": table,
        "failures": saved,
        "outcomes": [o.to_data() for o in outcomes],
    }
    (out / "campaign.json").write_text(json.dumps(document, indent=1) + "\n", encoding="utf-8")


def run_random(args: argparse.Namespace) -> int:
    """`--missions random`: draw, run and judge user missions, report by factor."""
    from sim.fault_campaign import FAULT_CLASSES, execute
    from sim.outputs import writable_problem
    from sim.pool import EngineError, run_all
    from sim.user_campaign import run_user_missions

    problem = None
    if args.scenarios:
        problem = "--missions random takes no scenario files"
    elif args.classes != ",".join(FAULT_CLASSES):
        problem = "--classes applies to --missions files only"
    elif not 1 <= args.runs <= MAX_RUNS:
        problem = f"--runs must be in 1..{MAX_RUNS}"
    elif args.jobs < 1 or args.repeat < 0:
        problem = "--jobs must be >= 1 and --repeat >= 0"
    elif args.address and args.engine != "ray":
        problem = "--address needs --engine ray"
    elif args.time_limit is not None and not 0 < args.time_limit <= 86400:
        problem = "--time-limit must lie in (0, 86400]"
    problem = problem or writable_problem(args.out)
    if problem:
        print(f"demircf campaign: {problem}", file=sys.stderr)
        return 2
    command = (
        f"demircf campaign --missions random --runs {args.runs} --master-seed "
        f"{args.master_seed} --jobs {args.jobs} --repeat {args.repeat}"
        + ("" if args.time_limit is None else f" --time-limit {args.time_limit:g}")
    )

    def pool(cases: Sequence[Any]) -> list[Any]:
        progress = sys.stderr.isatty() and not args.json
        return run_all(execute, cases, args.engine, args.jobs, args.address, "runs", progress)

    try:
        report = run_user_missions(
            args.runs, args.master_seed, args.out, pool, args.time_limit, args.repeat, command
        )
    except EngineError as error:
        print(f"demircf campaign: {error}", file=sys.stderr)
        return 2
    failing = report["failures"]
    if args.json:
        print(json.dumps({k: report[k] for k in ("table", "causes", "failures")}, indent=1))
        return 1 if failing else 0
    print(report["markdown"])
    print(f"{len(failing)} failing run(s) of {args.runs}; runs: {args.out / 'user_missions.json'}")
    for path in failing:
        print(f"failure: {path}")
    return 1 if failing else 0
