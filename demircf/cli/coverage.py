"""`demircf coverage`: which spec actions and task-table rows real runs exercised."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from tqdm import tqdm


def register(sub: Any) -> None:
    """Add the `coverage` sub-command."""
    parser = sub.add_parser(
        "coverage",
        help="spec actions and TaskTransitions rows exercised by recorded runs",
        description=(
            "Count, over trace files (docs/trace-format.md), the actions of spec/Demircf.tla "
            "and the rows of its TaskTransitions table that real runs took; print the "
            "percentages and what was never exercised, the rows no real run can take "
            "(demircf.verify.trace_coverage.UNEXERCISABLE) apart, with the reason. --ci runs "
            "every CI scenario (seed 1) and the fuzz corpus first, --campaign N as many seeded "
            "random fault schedules, --guided N a coverage-guided campaign (its traces that "
            "took new rows are kept); their traces go to --out. --check also validates each "
            "trace with TLC. Exit 0, 1 when --check rejects a trace, 2 on bad input."
        ),
    )
    parser.add_argument("paths", nargs="*", type=Path, help="trace files or folders of them")
    parser.add_argument("--ci", action="store_true", help="run the CI scenarios and the corpus")
    parser.add_argument("--campaign", type=int, default=0, metavar="N", help="N random schedules")
    parser.add_argument(
        "--master-seed", type=int, default=1, help="the seed the schedules are drawn from (1)"
    )
    parser.add_argument("--steps", type=int, default=60, help="steps per schedule at most (60)")
    parser.add_argument(
        "--guided",
        type=int,
        default=0,
        metavar="N",
        help="N coverage-guided schedules (mutants of those that took new rows)",
    )
    parser.add_argument("--out", type=Path, default=Path("out/coverage"), help="trace folder")
    parser.add_argument("--check", action="store_true", help="validate every trace with TLC")
    parser.add_argument("--json", action="store_true", help="print the counts as JSON")
    parser.set_defaults(run=run)


def _record(args: argparse.Namespace) -> list[Path]:
    """Run what --ci and --campaign ask for; the trace files written."""
    from demircf.harness.random_schedules import random_schedule
    from demircf.harness.sandbox import Schedule
    from demircf.harness.sandbox import run as run_schedule

    written: list[Path] = []
    out: Path = args.out
    if args.ci:
        from sim.catalogue import SCENARIO_FOLDER, TRACE_SCENARIOS
        from sim.outputs import Overrides, prepare, run_to

        for name in tqdm(TRACE_SCENARIOS, desc="scenarios", unit="run", disable=args.json):
            folder = out / "scenarios" / name
            run_to(prepare(SCENARIO_FOLDER / f"{name}.yaml", Overrides()), 1, folder, render=False)
            written.append(folder / "trace.jsonl")
        corpus = Path(__file__).resolve().parents[2] / "tests" / "corpus"
        (out / "corpus").mkdir(parents=True, exist_ok=True)
        for path in sorted(corpus.glob("*.json")):
            trace = out / "corpus" / f"{path.stem}.jsonl"
            run_schedule(Schedule.load(path), trace=trace)
            written.append(trace)
    if args.campaign:
        (out / "campaign").mkdir(parents=True, exist_ok=True)
        for index in tqdm(range(args.campaign), desc="campaign", unit="run", disable=args.json):
            trace = out / "campaign" / f"{args.master_seed}-{args.steps}-{index}.jsonl"
            run_schedule(random_schedule(args.master_seed, index, args.steps), trace=trace)
            written.append(trace)
    if args.guided:
        written += _guided(args)
    return written


def _guided(args: argparse.Namespace) -> list[Path]:
    """The coverage-guided campaign; keeps the traces of schedules that took new rows."""
    from demircf.harness.random_schedules import guided_campaign
    from demircf.harness.sandbox import Schedule
    from demircf.harness.sandbox import run as run_schedule
    from demircf.runtime.trace import NO_ROW, read_trace

    folder: Path = args.out / "guided"
    folder.mkdir(parents=True, exist_ok=True)
    bar = tqdm(total=args.guided, desc="guided", unit="run", disable=args.json)

    def rows_of(schedule: Schedule, index: int) -> set[tuple[str, ...]]:
        trace = folder / f"{args.master_seed}-{index}.jsonl"
        run_schedule(schedule, trace=trace)
        bar.update()
        return {
            (s["from"], s["on"], s["guard"], s["to"])
            for line in read_trace(trace)[1]
            for s in line.get("steps", ())
            if s["guard"] != NO_ROW
        }

    kept = set(guided_campaign(args.master_seed, args.guided, rows_of))
    bar.close()
    traces = []
    for index in range(args.guided):
        trace = folder / f"{args.master_seed}-{index}.jsonl"
        if index in kept:
            traces.append(trace)
        else:
            trace.unlink()
    return traces


def _traces(paths: list[Path]) -> list[Path]:
    found: list[Path] = []
    for path in paths:
        if path.is_dir():
            found += sorted(p for p in path.rglob("*.jsonl") if p.name != "events.jsonl")
        else:
            found.append(path)
    return found


def run(args: argparse.Namespace) -> int:
    """Record what is asked, count and print."""
    from demircf.runtime.trace import TraceError, read_trace
    from demircf.verify.trace_coverage import (
        UNEXERCISABLE,
        measure,
        percent,
        row_keys,
        spec_actions,
    )
    from demircf.verify.tracecheck import SPEC_DIR

    if min(args.campaign, args.steps, args.guided) < 0:
        print(
            "demircf coverage: --campaign, --steps and --guided must be at least 0", file=sys.stderr
        )
        return 2
    paths = _traces(args.paths) + _record(args)
    if not paths:
        print("demircf coverage: no traces: give paths, --ci or --campaign N", file=sys.stderr)
        return 2
    try:
        traces = [read_trace(p)[1] for p in paths]
    except TraceError as error:
        print(f"demircf coverage: {error}", file=sys.stderr)
        return 2
    cover = measure(traces)
    actions = spec_actions(SPEC_DIR / "Demircf.tla")
    rows = row_keys()
    missed_actions = [a for a in actions if not cover.actions[a]]
    missed_rows = [r for r in rows if not cover.rows[r]]
    excused = {r: UNEXERCISABLE[r] for r in missed_rows if r in UNEXERCISABLE}
    rejected: list[str] = []
    if args.check:
        from demircf.verify.tracecheck import check_trace

        for path in tqdm(paths, desc="check-trace", unit="trace", disable=args.json):
            verdict = check_trace(path)
            if not verdict.ok:
                rejected.append(f"{path}: {verdict.describe()}")
    hit_a, hit_r = len(actions) - len(missed_actions), len(rows) - len(missed_rows)
    report: dict[str, Any] = {
        "traces": len(paths),
        "actions": {"hit": hit_a, "total": len(actions)},
        "rows": {"hit": hit_r, "total": len(rows)},
        "actions_never_hit": missed_actions,
        "rows_never_hit": [list(r) for r in missed_rows],
        "rows_unexercisable": [[*r, why] for r, why in excused.items()],
        "rejected": rejected if args.check else None,
    }
    if args.json:
        print(json.dumps(report, indent=1))
    else:
        print(f"{len(paths)} traces")
        print(f"spec actions: {hit_a}/{len(actions)} ({percent(hit_a, len(actions)):.1f} %)")
        print(f"TaskTransitions rows: {hit_r}/{len(rows)} ({percent(hit_r, len(rows)):.1f} %)")
        for action in missed_actions:
            print(f"  action never taken: {action}")
        for row in missed_rows:
            if row not in excused:
                print(f"  row never taken: {row[0]} --{row[1]} [{row[2]}]--> {row[3]}")
        for row, why in excused.items():
            print(f"  row no real run can take: {row[0]} --{row[1]} [{row[2]}]--> {row[3]}: {why}")
        if args.check:
            print(f"check-trace: {len(paths) - len(rejected)}/{len(paths)} traces validated")
            for line in rejected:
                print(f"  {line}")
    return 1 if rejected else 0
