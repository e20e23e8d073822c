"""`demircf replay-cex FILE`: a TLC counterexample replayed on real agents."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any


def register(sub: Any) -> None:
    """Add the `replay-cex` sub-command."""
    parser = sub.add_parser(
        "replay-cex",
        help="replay a TLC counterexample (-dumpTrace json) on real agents",
        description=(
            "Map each step of a TLC counterexample (FILE, written by -dumpTrace json, with "
            "the model's constants in FILE's .constants.json beside it) to a fault-schedule "
            "step and run the schedule on real agents, checking the spec's safety invariants "
            "after each step. --mutant NAME first model-checks that mutant of "
            "spec/manifest.json with TLC, for the property it violates alone (an invariant, "
            "or an action property, as its model's cfg lists it), and writes FILE. Prints "
            "the violations, the steps the agents could not take and the crashes as "
            "simulator faults; --save writes the schedule for `demircf replay` and "
            "tests/corpus. Exit 0 when the real agents violate nothing, 1 when they "
            "reproduce a violation, 2 on a bad file or a mutant that cannot be model-checked "
            "(one whose property its model checks in neither section, say)."
        ),
    )
    parser.add_argument("file", type=Path, help="counterexample JSON file")
    parser.add_argument("--mutant", help="write FILE from this mutant of spec/manifest.json")
    parser.add_argument("--save", type=Path, help="write the schedule JSON here")
    parser.add_argument("--json", action="store_true", help="print the outcome as JSON")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Replay and report."""
    from demircf.verify.cex import CexError, model_counterexample, replay
    from demircf.verify.tlc import TlcSetupError

    try:
        if args.mutant:
            model_counterexample(args.mutant, args.file)
        outcome = replay(args.file)
    except (CexError, TlcSetupError) as error:
        print(f"demircf replay-cex: {error}", file=sys.stderr)
        return 2
    if args.save:
        outcome.schedule.save(args.save)
    report = {
        "file": str(args.file),
        "steps": len(outcome.schedule.steps),
        "violations": outcome.violations,
        "after_counterexample_step": outcome.at_step,
        "unmatched": outcome.unmatched,
        "simulator_faults": outcome.faults,
    }
    if args.json:
        print(json.dumps(report, indent=1))
    else:
        for line in outcome.unmatched:
            print(f"not taken by the real agents: {line}")
        for violation in outcome.violations:
            print(f"after counterexample step {outcome.at_step}: {violation}")
        if outcome.faults:
            print("simulator faults: " + " ".join(f"--fault {f}" for f in outcome.faults))
        print(
            f"{report['steps']} schedule steps; "
            + ("violated" if outcome.violations else "no violation")
        )
    return 1 if outcome.violations else 0
