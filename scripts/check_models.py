#!/usr/bin/env python3
"""Model-check the DEMiR-CF spec with TLC: every job of spec/manifest.json.

SANY parses every module of spec/ first.  Then each job runs TLC on a scratch copy of
spec/*.tla and its model's cfg, with the job's edits, invariants, constraint and
properties applied to the copy, and is judged:

  model    exhaustive (0 states left on the queue) within its time limit, no violation,
           and distinct states and depth equal to the manifest's pins (if pinned);
  reach    its Never* invariant is violated (the goal state is reachable);
  mutant   the mutated spec violates exactly the property the manifest names;
  live     SPECIFICATION LivenessSpec with the job's PROPERTIES, on the quotient VIEW
           ModelView unless the job is `unreduced` (no other VIEW), is exhaustive and
           holds (a liveness mutant: violates its one property).

Model jobs also collect TLC's action coverage and the rows of TaskTransitions they
take (demircf/verify/spec_coverage.py); a full run fails when an action or a row is never
reached in any model but the deep ones unless the manifest's `coverage` lists it with a
reason.

The manifest's `equivalent_mutants` are not run: each is a spec mutant no model can catch,
argued, and held by an invariant (`held_by`) that every model of Demircf checks and a
mutant of its own violates, which tests/test_spec_manifest.py checks (spec/README.md,
"Equivalent mutants").  A model may steer its search with a guide, a state constraint in
its cfg that only prunes (spec/README.md, "A guided model"); its jobs keep the guide.

Jobs the manifest marks `deep` (models and liveness checks too large for make check on a
2-core machine, and models `subsumed_by` a larger-budget model that make check runs,
which demircf.verify.subsumption.check_subsumed verifies) run only with --deep (make
check-deep) or when named with --job.

This script is the command line; the runner is demircf.verify.check_run (reading the
manifest: demircf.verify.manifest; running and judging the jobs: demircf.verify.jobs,
demircf.verify.verdicts).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from demircf.verify.check_run import (
    CheckOptions,
    CheckSetupError,
    describe_tools,
    run_check,
)
from demircf.verify.tlc import TlcSetupError
from demircf.verify.tlc_job import KINDS
from demircf.verify.tracecheck import SPEC_DIR


def build_parser() -> argparse.ArgumentParser:
    """The command line of the runner."""
    parser = argparse.ArgumentParser(
        description=(__doc__ or "").split("\n\n")[0],
        epilog="Kinds: "
        + ", ".join(KINDS)
        + ".  The manifest's equivalent_mutants are argued, not run (spec/README.md,"
        + ' "Equivalent mutants").  TLC is found through TLA2TOOLS_JAR.',
    )
    parser.add_argument(
        "--manifest", type=Path, default=SPEC_DIR / "manifest.json", help="the job manifest"
    )
    parser.add_argument(
        "--only", action="append", choices=KINDS, help="run only this kind (repeatable)"
    )
    parser.add_argument(
        "--name", action="append", help="run only jobs whose name contains this text (repeatable)"
    )
    parser.add_argument(
        "--job", action="append", help="run only the job of exactly this name (repeatable)"
    )
    parser.add_argument(
        "--deep",
        action="store_true",
        help="also run the jobs the manifest marks deep (too slow for make check)",
    )
    parser.add_argument("--jobs", type=int, default=2, help="TLC runs at once (default 2)")
    parser.add_argument(
        "--workers", default="1", help="TLC -workers of each run (default 1; 'auto': all cores)"
    )
    parser.add_argument(
        "--timeout-scale",
        type=float,
        default=1.0,
        help="multiply every job's time limit (e.g. 2 on a machine shared with other runs)",
    )
    parser.add_argument("--json", type=Path, help="also write the results to this JSON file")
    parser.add_argument(
        "--update-pins",
        action="store_true",
        help="rewrite the manifest's distinct_states/depth pins from this run",
    )
    parser.add_argument("--no-coverage", action="store_true", help="skip action and row coverage")
    parser.add_argument(
        "--traces", type=Path, help="write TLC's whole report of each failed job into this folder"
    )
    parser.add_argument(
        "--tools", action="store_true", help="only check that TLC and Java are here"
    )
    return parser


def options_of(args: argparse.Namespace) -> CheckOptions:
    """The run the parsed command line asks for."""
    return CheckOptions(
        manifest=args.manifest,
        kinds=frozenset(args.only or KINDS),
        names=tuple(args.name or ()),
        exact=tuple(args.job or ()),
        deep=args.deep,
        jobs=args.jobs,
        workers=args.workers,
        timeout_scale=args.timeout_scale,
        coverage=not args.no_coverage,
        traces=args.traces,
        update_pins=args.update_pins,
    )


def check_tools() -> int:
    """--tools: print where TLC and Java are; 1 if either is missing."""
    try:
        print(describe_tools())
    except TlcSetupError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    return 0


def main(argv: list[str] | None = None) -> int:
    """Run SANY and the manifest's jobs, print one line per job, exit 1 on a failure."""
    args = build_parser().parse_args(argv)
    if args.tools:
        return check_tools()
    try:
        report = run_check(options_of(args))
    except CheckSetupError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    if args.json:
        args.json.write_text(json.dumps(report.as_json(), indent=2) + "\n")
    print(f"{report.passed} passed, {report.failed} failed")
    return 0 if report.failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
