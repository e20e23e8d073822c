"""`demircf demo`: the reference mission in the simulator."""

from __future__ import annotations

import argparse
import sys
from typing import Any


def register(sub: Any) -> None:
    """Add the `demo` sub-command."""
    parser = sub.add_parser("demo", help="run the reference mission with a robot failure")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Say plainly that the simulator is not built yet."""
    print(
        "demircf demo: the Box2D simulator (sim/) is not built yet, so there is no "
        "reference mission to run. `make check` model-checks the protocol spec today.",
        file=sys.stderr,
    )
    return 0
