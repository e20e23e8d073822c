"""How to share 2 cores among the TLC runs of make check: several runs of 1 worker,
or one run of all workers at a time.

Runs the model-check runner (``demircf.verify.check_run``, without coverage, so each job
is one TLC process; its per-job lines not shown) once per configuration on the same
jobs and prints, per configuration, the wall time, the sum of the jobs' own times and
the verdicts.  Single-worker runs do not share a
state queue or fingerprint set, but one long job left alone at the end uses one core
only: which configuration ends first depends on the mix of jobs.

    .venv/bin/python bench/tlc_pool.py [--name SUBSTR ...] [--only KIND ...]
                                       [--config JOBSxWORKERS ...] [--json FILE]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from tqdm import tqdm

from demircf.verify.check_run import CheckOptions, run_check


@dataclass
class PoolTiming:
    """One configuration's run of the same jobs."""

    config: str
    wall_s: float
    jobs_s: float
    passed: int
    failed: int
    failures: list[str]


def run(config: str, names: list[str], kinds: list[str]) -> PoolTiming:
    """Run the check once as ``JOBSxWORKERS`` (e.g. 2x1, 1xauto)."""
    jobs, _, workers = config.partition("x")
    options = CheckOptions(
        kinds=frozenset(kinds),
        names=tuple(names),
        jobs=int(jobs),
        workers=workers,
        coverage=False,
    )
    start = time.monotonic()
    with contextlib.redirect_stdout(io.StringIO()):
        report = run_check(options)
    wall = time.monotonic() - start
    jobs_s = sum(v.seconds for v in report.verdicts)
    failures = [f"{v.name}: {v.verdict}" for v in report.verdicts if not v.ok]
    return PoolTiming(
        config, round(wall, 1), round(jobs_s, 1), report.passed, report.failed, failures
    )


def main(argv: list[str] | None = None) -> int:
    """Print the table (and write it as JSON)."""
    parser = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    parser.add_argument("--name", action="append", default=[], help="job name filter")
    parser.add_argument(
        "--only",
        action="append",
        choices=["model", "reach", "mutant", "live"],
        help="job kinds (default: all but SANY)",
    )
    parser.add_argument(
        "--config",
        action="append",
        help="JOBSxWORKERS to compare (default: 2x1 and 1xauto)",
    )
    parser.add_argument("--json", type=Path, help="also write the rows to this JSON file")
    args = parser.parse_args(argv)
    kinds = args.only or ["model", "reach", "mutant", "live"]
    configs = args.config or ["2x1", "1xauto"]
    rows = [run(c, args.name, kinds) for c in tqdm(configs, unit="config")]
    print(f"{'config':>8} {'wall s':>8} {'sum of jobs s':>14} {'passed':>7} {'failed':>7}")
    for r in rows:
        print(f"{r.config:>8} {r.wall_s:8.1f} {r.jobs_s:14.1f} {r.passed:7d} {r.failed:7d}")
        for f in r.failures:
            print(f"{'':>8} failed: {f}")
    if args.json:
        args.json.write_text(json.dumps([asdict(r) for r in rows], indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
