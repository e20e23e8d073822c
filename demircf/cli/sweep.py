"""`demircf sweep SCENARIO.yaml --seeds 1..N`: a Monte Carlo batch in parallel processes."""

from __future__ import annotations

import argparse
import csv
import json
import os
import statistics
import sys
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from demircf.cli.run import add_scenario_options, load

COLUMNS = (
    "seed",
    "loss",
    "completed",
    "tasks_total",
    "tasks_achieved",
    "sim_time_s",
    "total_path_m",
    "messages",
    "wall_time_s",
)


def register(sub: Any) -> None:
    """Add the `sweep` sub-command."""
    parser = sub.add_parser(
        "sweep",
        help="run a scenario over many seeds (and loss rates) in parallel",
        description="One CSV row per run in DIR/sweep.csv, then a summary table per loss rate.",
    )
    add_scenario_options(parser)
    parser.add_argument("--seeds", required=True, help="seeds as A..B or a comma list")
    parser.add_argument(
        "--losses", help="comma list of loss rates, one batch each (default: --loss)"
    )
    parser.add_argument(
        "--jobs", type=int, help="parallel processes (default: one per CPU, at most one per run)"
    )
    parser.add_argument("--out", type=Path, default=Path("out/sweep"), help="output folder")
    parser.add_argument(
        "--json", action="store_true", help="print the rows and the table as JSON instead"
    )
    parser.set_defaults(run=run)


MAX_SEEDS = 10_000
"""The most seeds one sweep runs."""


def seeds(text: str) -> list[int]:
    """``1..5`` or ``1,4,9``; ValueError when unreadable, empty or more than `MAX_SEEDS`."""
    if ".." in text:
        first, _, last = text.partition("..")
        low, high = int(first), int(last)
        count = high - low + 1
        chosen: Sequence[int] = range(low, high + 1) if 0 < count <= MAX_SEEDS else ()
    else:
        chosen = [int(part) for part in text.split(",")]
        count = len(chosen)
    if not 0 < count <= MAX_SEEDS:
        raise ValueError(f"{count} seeds; a sweep runs 1 to {MAX_SEEDS}")
    return list(chosen)


def _one(job: tuple[Any, int]) -> dict[str, Any]:
    from sim.runner import run_scenario

    scenario, seed = job
    summary = run_scenario(scenario, seed).summary
    row = {column: summary.get(column) for column in COLUMNS}
    row["loss"] = scenario.radio.loss
    row["messages"] = summary["copies"]["sent"]
    return row


def run(args: argparse.Namespace) -> int:
    """Run the batch, write the CSV and print the table."""
    from sim.outputs import writable_problem

    try:
        chosen = seeds(args.seeds)
    except ValueError as error:
        print(f"demircf sweep: --seeds reads A..B or A,B,C: {error}", file=sys.stderr)
        return 2
    try:
        losses = [float(p) for p in args.losses.split(",")] if args.losses else [args.loss]
    except ValueError:
        print("demircf sweep: --losses reads a comma list of numbers", file=sys.stderr)
        return 2
    if args.jobs is not None and args.jobs < 1:
        print("demircf sweep: --jobs must be at least 1", file=sys.stderr)
        return 2
    problem = writable_problem(args.out)
    if problem:
        print(f"demircf sweep: --out {args.out}: {problem}", file=sys.stderr)
        return 2
    batches = []
    for loss in losses:
        args.loss = loss
        scenario = load(args, "sweep")
        if scenario is None:
            return 2
        batches += [(scenario, seed) for seed in chosen]
    jobs = args.jobs or min(os.cpu_count() or 1, len(batches))
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        rows = list(pool.map(_one, batches))
    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "sweep.csv", "w", newline="", encoding="utf-8") as sheet:
        writer = csv.DictWriter(sheet, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(rows)
    table = [
        _cell(loss, [r for r in rows if r["loss"] == loss])
        for loss in sorted({r["loss"] for r in rows})
    ]
    if args.json:
        print(json.dumps({"rows": rows, "table": table}, indent=1))
        return 0
    print(f"{'loss':>6} {'runs':>5} {'done':>5} {'time mean':>10} {'path mean':>10} {'msgs':>8}")
    for cell in table:
        print(
            f"{cell['loss']:>6.2f} {cell['runs']:>5} {cell['completed']:>5} "
            f"{cell['sim_time_mean_s']:>10.1f} {cell['path_mean_m']:>10.2f} "
            f"{cell['copies_mean']:>8.0f}"
        )
    print(
        "done: runs completed; time, path: means over the runs (simulated s, m); "
        "msgs: mean copies sent"
    )
    print(f"rows: {args.out / 'sweep.csv'}")
    return 0


def _cell(loss: float, group: list[dict[str, Any]]) -> dict[str, Any]:
    """One loss rate's line of the table."""
    return {
        "loss": loss,
        "runs": len(group),
        "completed": sum(bool(r["completed"]) for r in group),
        "sim_time_mean_s": statistics.mean(r["sim_time_s"] for r in group),
        "path_mean_m": statistics.mean(r["total_path_m"] for r in group),
        "copies_mean": statistics.mean(r["messages"] for r in group),
    }
