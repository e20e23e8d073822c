"""`demircf replay FILE`: re-run a saved fault schedule and report what it violates."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any


def register(sub: Any) -> None:
    """Add the `replay` sub-command."""
    parser = sub.add_parser(
        "replay",
        help="re-run a saved fuzzing schedule on real agents and report violations",
        description=(
            "Run the steps of a schedule (a JSON file written by the fuzzing tests) on real "
            "agents, checking the spec's safety invariants after every step, then heal with "
            "reliable delivery and check that every achievable task is achieved and that the "
            "live robots agree. Exit 0 when nothing is violated, 1 otherwise, 2 on a bad file."
        ),
    )
    parser.add_argument("file", type=Path, help="schedule JSON file")
    parser.add_argument("--rounds", type=int, default=300, help="healing rounds (300)")
    parser.add_argument("--json", action="store_true", help="print the outcome as JSON")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Replay the schedule; print the violations and the final beliefs."""
    from demircf.harness.sandbox import Schedule
    from demircf.harness.sandbox import run as run_schedule

    try:
        schedule = Schedule.load(args.file)
    except KeyError as error:
        print(f"demircf replay: {args.file}: missing field {error}", file=sys.stderr)
        return 2
    except (OSError, ValueError, TypeError) as error:
        print(f"demircf replay: {args.file}: {error}", file=sys.stderr)
        return 2
    outcome = run_schedule(schedule, heal_rounds=args.rounds)
    box = outcome.sandbox
    report = {
        "file": str(args.file),
        "steps": len(schedule.steps),
        "violations": outcome.violations,
        "after_step": outcome.step,
        "done": sorted(box.world.done),
        "alive": sorted(box.alive),
        "time": box.now,
        "delivered": box.delivered,
        "beliefs": {r: {str(t): s.value for t, s in v.items()} for r, v in box.states().items()},
    }
    if args.json:
        print(json.dumps(report, indent=1))
    else:
        where = "healing" if outcome.step is None else f"step {outcome.step}"
        for violation in outcome.violations:
            print(f"{where}: {violation}")
        print(
            f"{len(schedule.steps)} steps, {box.delivered} copies delivered, time {box.now}, "
            f"achieved {report['done']}, alive {report['alive']}"
        )
        if outcome.ok:
            print("no violation")
    return 0 if outcome.ok else 1
