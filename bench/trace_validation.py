"""Trace validation time per scenario: run each of `sim.catalogue.TRACE_SCENARIOS` and
check its trace with TLC.

Prints one row per scenario (trace lines, TLC distinct states, seconds, verdict) and
writes the rows as JSON. `--quick` takes the three smallest scenarios. Needs TLC
(TLA2TOOLS_JAR, Java 11+).
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

from tqdm import tqdm

from demircf.verify.tracecheck import check_trace
from sim.catalogue import SCENARIO_FOLDER, TRACE_SCENARIOS
from sim.outputs import Overrides, prepare, run_to
from sim.scenario import Scenario

QUICK = ("reference", "walled_target", "realrobot_s1")
"""The three smallest of `TRACE_SCENARIOS`, for `--quick`."""


def check_run(scenario: Scenario, seed: int) -> dict[str, object]:
    """Run `scenario` with `seed` and check its trace: the run's and the check's columns."""
    with tempfile.TemporaryDirectory() as out:
        started = time.perf_counter()
        result = run_to(scenario, seed, Path(out), render=False)
        run_s = time.perf_counter() - started
        verdict = check_trace(Path(out) / "trace.jsonl")
    return {
        "completed": result.summary["completed"],
        "lines": verdict.lines,
        "distinct_states": verdict.distinct,
        "run_s": round(run_s, 2),
        "check_s": round(verdict.seconds, 2),
        "ok": verdict.ok,
        "first_unmatched": None if verdict.ok else verdict.describe(),
    }


def validate(name: str, seed: int, faults: tuple[str, ...] = ()) -> dict[str, object]:
    """Run `name` with `seed` (and `faults`), check its trace; one row of the table."""
    scenario = prepare(SCENARIO_FOLDER / f"{name}.yaml", Overrides(faults=faults))
    return {"scenario": name, "faults": list(faults), **check_run(scenario, seed)}


def main() -> None:
    """Validate every CI scenario and print the table."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="three small scenarios only")
    parser.add_argument("--seed", type=int, default=1, help="the runs' seed (1)")
    parser.add_argument("--json", type=Path, help="also write the rows to this file")
    args = parser.parse_args()
    names = QUICK if args.quick else TRACE_SCENARIOS
    rows = [validate(name, args.seed) for name in tqdm(names, unit="scenario")]
    print(f"{'scenario':<20} {'lines':>6} {'states':>7} {'run s':>6} {'check s':>7}  verdict")
    for row in rows:
        verdict = "ok" if row["ok"] else "REJECTED"
        print(
            f"{row['scenario']:<20} {row['lines']:>6} {row['distinct_states']:>7} "
            f"{row['run_s']:>6} {row['check_s']:>7}  {verdict}"
        )
        if not row["ok"]:
            print(f"    {row['first_unmatched']}")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
