"""Trace validation of a random fault campaign: draw RUNS cases as `demircf campaign`
does (round-robin over `sim.catalogue.CAMPAIGN_SCENARIOS` and the fault classes, from
the master seed), run each in the simulator and check its trace against
spec/TraceDemircf.tla with TLC.

Prints one row per run (scenario, fault class, trace lines, TLC distinct states,
seconds, verdict), then the count validated, and writes the rows as JSON. Exit 1 when
TLC rejects a trace. Needs TLC (TLA2TOOLS_JAR, Java 11+).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from bench.trace_validation import check_run
from sim.catalogue import CAMPAIGN_SCENARIOS, SCENARIO_FOLDER
from sim.fault_campaign import FAULT_CLASSES, FaultCase, draw_cases
from sim.outputs import prepare
from sim.pool import run_all


def validate_case(case: FaultCase) -> dict[str, object]:
    """Run `case`, check its trace; one row of the table."""
    return {
        "index": case.index,
        "scenario": Path(case.scenario).stem,
        "fault_class": case.fault_class,
        "faults": list(case.faults),
        "loss": case.loss,
        "seed": case.seed,
        **check_run(prepare(Path(case.scenario), case.overrides()), case.seed),
    }


def main() -> int:
    """Draw, run and check the campaign; print the table."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--runs", type=int, default=100, help="how many cases (100)")
    parser.add_argument("--master-seed", type=int, default=1, help="the cases' seed (1)")
    parser.add_argument("--jobs", type=int, default=2, help="parallel workers (2)")
    parser.add_argument("--json", type=Path, help="also write the rows to this file")
    args = parser.parse_args()
    if args.runs < 1 or args.jobs < 1:
        print("campaign_traces: --runs and --jobs must be at least 1", file=sys.stderr)
        return 2
    scenarios = [str(SCENARIO_FOLDER / f"{name}.yaml") for name in CAMPAIGN_SCENARIOS]
    cases = draw_cases(scenarios, args.runs, args.master_seed, FAULT_CLASSES)
    rows = run_all(validate_case, cases, jobs=args.jobs, desc="campaign traces")
    head = f"{'#':>3} {'scenario':<16} {'class':<10} {'lines':>6} {'states':>7} {'check s':>7}"
    print(f"{head}  verdict")
    for row in rows:
        verdict = "ok" if row["ok"] else "REJECTED"
        print(
            f"{row['index']:>3} {row['scenario']:<16} {row['fault_class']:<10} {row['lines']:>6} "
            f"{row['distinct_states']:>7} {row['check_s']:>7}  {verdict}"
        )
        if not row["ok"]:
            print(f"    {row['first_unmatched']}")
    rejected = sum(not row["ok"] for row in rows)
    print(f"{len(rows) - rejected}/{len(rows)} campaign traces validated")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1) + "\n", encoding="utf-8")
    return 1 if rejected else 0


if __name__ == "__main__":
    sys.exit(main())
