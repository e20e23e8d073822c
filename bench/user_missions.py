"""Random user missions: completion by factor, tracebacks and every failure's outcome.

Draws RUNS random feasible missions (`sim.mission_draw`: 2-8 robots, 4-20 tasks with
dependencies, obstacles, half with a limited radio range, half without a `timing`
block, some with a crash or a withheld task), runs each once and judges it by the
campaign's oracles (`sim.fault_campaign.execute`), as `demircf campaign --missions
random` does. Writes the runs to OUT (missions, failures as scenario + replay file,
user_missions.json) and the report to docs/results/user_missions.md with its JSON beside
it; `--from JSON` writes the report again from a stored JSON without running anything.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from bench.options import positive_int
from sim.fault_campaign import execute
from sim.outputs import writable_problem
from sim.pool import run_all
from sim.user_campaign import report, run_user_missions

RESULTS = Path(__file__).resolve().parent.parent / "docs" / "results"


def build_parser() -> argparse.ArgumentParser:
    """The bench's arguments."""
    parser = argparse.ArgumentParser(
        prog="bench/user_missions.py",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--runs", type=positive_int, default=100, help="missions to draw (100)")
    parser.add_argument("--master-seed", type=int, default=1, help="the draws' master seed (1)")
    parser.add_argument("--jobs", type=positive_int, default=1, help="parallel workers (1)")
    parser.add_argument(
        "--time-limit", type=float, help="every mission's time limit, s (default: its own)"
    )
    parser.add_argument("--out", type=Path, default=Path("out/user_missions"), help="runs folder")
    parser.add_argument(
        "--md", type=Path, default=RESULTS / "user_missions.md", help="the report to write"
    )
    parser.add_argument(
        "--from",
        dest="stored",
        type=Path,
        help="write the report from this stored JSON (OUT/user_missions.json) and run nothing",
    )
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run (or read) the missions, write the report and its JSON, print the report."""
    args = build_parser().parse_args(argv)
    if args.time_limit is not None and not 0 < args.time_limit <= 86400:
        print("bench/user_missions.py: --time-limit must lie in (0, 86400]", file=sys.stderr)
        return 2
    if args.stored is not None:
        try:
            document = json.loads(args.stored.read_text(encoding="utf-8"))
            text = report(document)
        except (OSError, ValueError, KeyError, TypeError) as error:
            print(f"bench/user_missions.py: {args.stored}: {error}", file=sys.stderr)
            return 2
    else:
        problem = writable_problem(args.out)
        if problem:
            print(f"bench/user_missions.py: --out {args.out}: {problem}", file=sys.stderr)
            return 2
        command = (
            f"python -m bench.user_missions --runs {args.runs} --master-seed "
            f"{args.master_seed} --jobs {args.jobs}"
            + ("" if args.time_limit is None else f" --time-limit {args.time_limit:g}")
        )

        def pool(cases: Sequence[Any]) -> list[Any]:
            return run_all(execute, cases, "process", args.jobs, None, "runs", not args.no_progress)

        document = run_user_missions(
            args.runs, args.master_seed, args.out, pool, args.time_limit, 0, command
        )
        text = document["markdown"]
    problem = writable_problem(args.md.parent)
    if problem:
        print(f"bench/user_missions.py: --md {args.md}: {problem}", file=sys.stderr)
        return 2
    title = "# Random user missions: completion by factor\n\n"
    args.md.write_text(title + text + "\n", encoding="utf-8")
    stored = args.md.with_suffix(".json")
    if args.stored is None:
        shutil.copyfile(args.out / "user_missions.json", stored)
    elif args.stored.resolve() != stored.resolve():
        shutil.copyfile(args.stored, stored)
    print(title + text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
