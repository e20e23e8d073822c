#!/usr/bin/env python3
"""The pins of spec/manifest.json beside those of an earlier commit: one markdown row per
model and per liveness job (constraint, distinct states, depth), old and new, with
TLC's seconds of a `scripts/check_models.py --json` run when given.

    scripts/compare_pins.py 905a418 --seconds check.json

Exit 2 when the commit has no spec/manifest.json or a JSON file cannot be read.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def manifest_at(ref: str) -> dict:
    """spec/manifest.json as it was at git revision `ref`."""
    shown = subprocess.run(
        ["git", "show", f"{ref}:spec/manifest.json"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
    )
    if shown.returncode != 0:
        raise ValueError(f"{ref}: no spec/manifest.json ({shown.stderr.strip()})")
    return json.loads(shown.stdout)


def pins(manifest: dict) -> dict[str, dict]:
    """Name -> pins of every model and liveness job that has them."""
    found = {}
    for kind in ("models", "liveness"):
        for job in manifest.get(kind, []):
            if "violates" not in job:
                found[job["name"]] = {**job, "kind": kind}
    return found


def cell(job: dict | None) -> list[str]:
    """Bound, distinct states and depth of one side, `—` where absent."""
    if job is None:
        return ["—", "—", "—"]
    states = job.get("distinct_states")
    return [
        job.get("constraint", "none"),
        f"{states:,}" if states else "—",
        str(job.get("depth", "—")),
    ]


def table(old: dict[str, dict], new: dict[str, dict], seconds: dict[str, float]) -> str:
    """The markdown table, in the order of the new manifest."""
    head = "| job | kind | old bound | old states | old depth | bound | states | depth | s |"
    lines = [head, "|" + "---|" * 9]
    for name, job in new.items():
        kind = "model" if job["kind"] == "models" else "liveness"
        s = seconds.get(name)
        row = [name, kind, *cell(old.get(name)), *cell(job), "—" if s is None else f"{s:.0f}"]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def main() -> int:
    """Print the table."""
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    parser.add_argument("ref", help="the earlier git revision (a commit, tag or branch)")
    parser.add_argument("--seconds", type=Path, help="a check_models.py --json file")
    args = parser.parse_args()
    try:
        old = pins(manifest_at(args.ref))
        new = pins(json.loads((ROOT / "spec" / "manifest.json").read_text(encoding="utf-8")))
        seconds = {}
        if args.seconds:
            run = json.loads(args.seconds.read_text(encoding="utf-8"))
            seconds = {j["name"]: j["seconds"] for j in run["jobs"] if j.get("seconds")}
    except (ValueError, OSError) as error:
        print(f"compare_pins: {error}", file=sys.stderr)
        return 2
    print(table(old, new, seconds))
    return 0


if __name__ == "__main__":
    sys.exit(main())
