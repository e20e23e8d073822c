"""`demircf validate`: check mission files against the mission format (§4.2)."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from demircf.mission.files import load_mission
from demircf.mission.model import MissionError


def register(sub: Any) -> None:
    """Add the `validate` sub-command."""
    parser = sub.add_parser(
        "validate",
        help="check mission files (YAML or JSON) and report every problem",
        description="Validate DEMiR-CF mission files; exit 2 if any file is invalid.",
    )
    parser.add_argument("files", nargs="+", metavar="FILE", help="a .yaml, .yml or .json file")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Validate each file, print ``FILE: ok (...)`` or its problems; 2 if any is invalid."""
    status = 0
    for path in args.files:
        try:
            mission = load_mission(path)
        except MissionError as error:
            print(error, file=sys.stderr)
            status = 2
            continue
        tasks, robots = len(mission.tasks), len(mission.robots)
        print(f"{path}: ok ({_count(tasks, 'task')}, {_count(robots, 'robot')})")
    return status


def _count(number: int, noun: str) -> str:
    return f"{number} {noun}" if number == 1 else f"{number} {noun}s"
