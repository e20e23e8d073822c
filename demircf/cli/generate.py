"""`demircf generate`: regenerate generated/ from the TLA+ tables of spec/ (DESIGN §4)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any


def register(sub: Any) -> None:
    """Add the `generate` sub-command."""
    parser = sub.add_parser(
        "generate",
        help="regenerate the Python FSMs of generated/ from the TLA+ spec",
        description=(
            "Parse the FSM and vocabulary modules of the TLA+ spec (DemircfTaskFSM, "
            "DemircfRobotFSM, DemircfMessages, DemircfRoles), validate the tables and "
            "render them into Python. Exit 2 when the spec is invalid, listing each problem "
            "as FILE:LINE: DEFINITION: message."
        ),
    )
    parser.add_argument("--spec", type=Path, default=Path("spec"), help="spec folder (spec)")
    parser.add_argument(
        "--out", type=Path, default=Path("generated"), help="output folder (generated)"
    )
    parser.add_argument(
        "--check",
        action="store_true",
        help="write nothing; exit 1 listing the files that differ from what the spec gives",
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Generate (or compare); 0 when done or in sync, 1 when --check finds drift, 2 on errors."""
    from codegen.errors import SpecErrors
    from codegen.pipeline import differences, generate, write

    try:
        files = generate(args.spec)
    except SpecErrors as failure:
        for error in failure.errors:
            print(error, file=sys.stderr)
        count = len(failure.errors)
        print(f"demircf generate: {count} problem{'s' * (count != 1)} in the spec", file=sys.stderr)
        return 2
    out = args.out
    if args.check:
        changed = differences(out, files)
        for name in changed:
            print(f"{out / name}: differs from the spec; run `make generate`", file=sys.stderr)
        if changed:
            return 1
        print(f"{out}: {len(files)} files in sync with {args.spec}")
        return 0
    touched = write(out, files)
    print(f"{out}: {len(files)} files, {len(touched)} rewritten")
    return 0
