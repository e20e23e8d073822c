"""The `demircf` command: the top-level parser over the sub-commands of `demircf.cli`."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Sequence
from typing import Any

from demircf import __version__
from demircf.cli import (
    campaign,
    check_trace,
    coverage,
    generate,
    multiproc,
    replay,
    replay_cex,
    run,
    sweep,
    tsp,
    validate,
)

COMMANDS: list[Callable[[Any], None]] = [
    run.register,
    sweep.register,
    campaign.register,
    tsp.register,
    validate.register,
    generate.register,
    replay.register,
    check_trace.register,
    coverage.register,
    replay_cex.register,
    multiproc.register,
]


def build_parser() -> argparse.ArgumentParser:
    """Build the top-level parser with every registered sub-command."""
    parser = argparse.ArgumentParser(
        prog="demircf",
        description="DEMiR-CF: decentralized multi-robot cooperation with a model-checked core.",
    )
    parser.add_argument("--version", action="version", version=f"demircf {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for register in COMMANDS:
        register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Parse the arguments, run the chosen sub-command and return its exit code."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.run(args))
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader of stdout went away (e.g. `| head`)
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
