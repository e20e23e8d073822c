"""What the protocol costs the radio: copies, frames and bytes per achieved task.

Runs each scenario of scenarios/ (naval_mcm_ci for the naval MCM) with the given seeds
and prints, per scenario, the copies and frames sent by type, the bytes on the air
(frames x the radio's frame size), copies per achieved task and bytes per achieved task
per robot.  `--radio thesis` runs every scenario on the thesis's Khepera radio (9600
baud, 1 KiB buffers, §5.5.4) instead of its own.  `--before F` adds the columns of an
earlier run's JSON (written with `--json`) for comparison; docs/radio-budget.md is
written that way.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

from tqdm import tqdm

from sim.catalogue import SCENARIO_FOLDER, TRACE_SCENARIOS
from sim.outputs import Overrides, prepare, run_to

QUICK = ["reference", "walled_target"]


def measure(name: str, seed: int, thesis_radio: bool) -> dict[str, object]:
    """Run scenario `name` once; the radio figures of its summary."""
    scenario = prepare(SCENARIO_FOLDER / f"{name}.yaml", Overrides())
    if thesis_radio:
        radio = replace(scenario.radio, baud=9600.0, buffer_bytes=1024)
        scenario = replace(scenario, radio=radio)
    with tempfile.TemporaryDirectory() as out:
        summary = run_to(scenario, seed, Path(out), render=False).summary
    achieved = max(1, int(summary["tasks_achieved"]))
    robots = max(1, len(summary["path_m"]))
    copies = int(summary["copies"]["sent"])
    on_air = int(summary["bytes_sent"])
    return {
        "scenario": name,
        "seed": seed,
        "completed": bool(summary["completed"]),
        "tasks": f"{summary['tasks_achieved']}/{summary['tasks_total']}",
        "sim_time_s": summary["sim_time_s"],
        "robots": robots,
        "copies": copies,
        "copies_by_type": summary["messages"],
        "frames": sum(summary.get("frames", {}).values()),
        "bytes_on_air": on_air,
        "dropped": summary["copies"]["dropped"],
        "copies_per_task": round(copies / achieved, 1),
        "bytes_per_task_per_robot": round(on_air / achieved / robots, 1),
    }


def table(rows: list[dict], before: dict[str, dict]) -> str:
    """The markdown table of `rows` (mean over seeds), with `before`'s figures beside."""
    names = list(dict.fromkeys(r["scenario"] for r in rows))
    head = [
        "| scenario | completed | copies / task | bytes / task / robot | ACHIEVED copies "
        "| frames | bytes on air | sim s |",
        "|---|---|---|---|---|---|---|---|",
    ]
    if before:
        head = [
            "| scenario | completed | copies / task (before → now) | bytes / task / robot "
            "(before → now) | ACHIEVED copies (before → now) | sim s (before → now) |",
            "|---|---|---|---|---|---|",
        ]
    lines = list(head)
    for name in names:
        mine = [r for r in rows if r["scenario"] == name]
        now = _mean(mine)
        done = f"{sum(r['completed'] for r in mine)}/{len(mine)}"
        if before:
            old = before.get(name)
            lines.append(
                f"| {name} | {done} | {_pair(old, now, 'copies_per_task')} "
                f"| {_pair(old, now, 'bytes_per_task_per_robot')} "
                f"| {_pair(old, now, 'achieved_copies')} | {_pair(old, now, 'sim_time_s')} |"
            )
        else:
            lines.append(
                f"| {name} | {done} | {now['copies_per_task']:.1f} "
                f"| {now['bytes_per_task_per_robot']:.1f} | {now['achieved_copies']:.0f} "
                f"| {now['frames']:.0f} | {now['bytes_on_air']:.0f} | {now['sim_time_s']:.1f} |"
            )
    return "\n".join(lines)


def _mean(rows: list[dict]) -> dict[str, float]:
    keys = ["copies_per_task", "bytes_per_task_per_robot", "frames", "bytes_on_air", "sim_time_s"]
    out = {k: statistics.fmean(float(r[k]) for r in rows) for k in keys}
    out["achieved_copies"] = statistics.fmean(
        float(r["copies_by_type"].get("ACHIEVED", 0)) for r in rows
    )
    return out


def _pair(old: dict | None, now: dict[str, float], key: str) -> str:
    return f"{now[key]:.1f}" if old is None else f"{old[key]:.1f} → {now[key]:.1f}"


def main(argv: list[str] | None = None) -> int:
    """Measure the scenarios and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenario", action="append", help="only this one (repeatable)")
    parser.add_argument("--seeds", type=int, default=1, help="seeds 1..N per scenario")
    parser.add_argument("--radio", choices=["own", "thesis"], default="own")
    parser.add_argument("--quick", action="store_true", help=f"only {', '.join(QUICK)}")
    parser.add_argument("--json", type=Path, help="write the rows as JSON")
    parser.add_argument("--before", type=Path, help="an earlier --json to compare with")
    parser.add_argument("--no-progress", action="store_true")
    args = parser.parse_args(argv)
    names = args.scenario or (QUICK if args.quick else TRACE_SCENARIOS)
    unknown = [n for n in names if not (SCENARIO_FOLDER / f"{n}.yaml").is_file()]
    if unknown or args.seeds < 1:
        why = f"no scenario {unknown[0]!r}" if unknown else "--seeds must be >= 1"
        print(f"error: {why}", file=sys.stderr)
        return 2
    before: dict[str, dict] = {}
    if args.before is not None:
        try:
            old_rows = json.loads(args.before.read_text())["rows"]
        except (OSError, ValueError, KeyError, TypeError) as exc:
            print(f"error: {args.before}: not a --json of this script ({exc})", file=sys.stderr)
            return 2
        before = {
            n: _mean([r for r in old_rows if r["scenario"] == n])
            for n in {r["scenario"] for r in old_rows}
        }
    runs = [(n, s) for n in names for s in range(1, args.seeds + 1)]
    rows = [
        measure(n, s, args.radio == "thesis")
        for n, s in tqdm(runs, desc="runs", disable=args.no_progress)
    ]
    print(table(rows, before))
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"radio": args.radio, "rows": rows}, indent=1) + "\n")
    return 0 if all(r["completed"] for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
