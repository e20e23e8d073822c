"""`demircf validate`: check mission files (§4.2) and scenario files with their missions."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from demircf.mission.files import load_mission
from demircf.mission.located import parse_yaml_with_lines
from demircf.mission.model import MissionError, Problem


def register(sub: Any) -> None:
    """Add the `validate` sub-command."""
    parser = sub.add_parser(
        "validate",
        help="check mission and scenario files (YAML or JSON) and report every problem",
        description=(
            "Validate DEMiR-CF mission files and simulator scenario files (a file with a "
            "top-level `scenario:` key; its mission is checked with it). Every problem "
            "reads FILE:LINE: FIELD: problem, every warning FILE:LINE: FIELD: warning: "
            "what the run will do. Exit 2 if any file is invalid, else 0."
        ),
    )
    parser.add_argument("files", nargs="+", metavar="FILE", help="a .yaml, .yml or .json file")
    parser.add_argument(
        "--json", action="store_true", help="print the reports as a JSON list instead"
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Validate each file, print ``FILE: ok (...)`` or its problems; 2 if any is invalid."""
    reports = [check(path) for path in args.files]
    if args.json:
        print(json.dumps(reports, indent=1))
    for report in reports if not args.json else ():
        for line in report["errors"]:
            print(line["text"], file=sys.stderr)
        for line in report["warnings"]:
            print(line["text"], file=sys.stderr)
        if report["ok"]:
            counts = f"{_count(report['tasks'], 'task')}, {_count(report['robots'], 'robot')}"
            if report["warnings"]:
                counts += f", {_count(len(report['warnings']), 'warning')}"
            kind = "scenario: " if report["kind"] == "scenario" else ""
            print(f"{report['file']}: ok ({kind}{counts})")
    return 0 if all(report["ok"] for report in reports) else 2


def check(path: str) -> dict[str, Any]:
    """What is wrong with the mission or scenario file `path`, and what deserves a word."""
    report: dict[str, Any] = {"file": path, "kind": _kind(path), "ok": False}
    report.update(errors=[], warnings=[], tasks=None, robots=None)
    try:
        if report["kind"] == "scenario":
            from sim.lint import lint
            from sim.scenario import load_scenario

            scenario = load_scenario(path)
            mission = scenario.mission
            for problem in lint(scenario):
                warning = Problem(problem.path, f"warning: {problem.message}", problem.line)
                report["warnings"].append(_entry(warning, path, problem.message))
        else:
            mission = load_mission(path)
    except MissionError as error:
        source = error.source or path
        report["errors"] = [_entry(p, source, p.message) for p in error.problems]
        return report
    report.update(ok=True, tasks=len(mission.tasks), robots=len(mission.robots))
    return report


def _kind(path: str) -> str:
    """``scenario`` for a document with a top-level ``scenario`` key, else ``mission``
    (an unreadable file is reported by the mission loader)."""
    try:
        data, _ = parse_yaml_with_lines(Path(path).read_text(encoding="utf-8"), path)
    except (OSError, UnicodeDecodeError, MissionError):
        return "mission"
    return "scenario" if isinstance(data, dict) and "scenario" in data else "mission"


def _entry(problem: Problem, source: str, message: str) -> dict[str, Any]:
    field = Problem(problem.path, "").render().rstrip(": ")
    return {
        "file": source,
        "line": problem.line,
        "field": field,
        "message": message,
        "text": problem.render(source),
    }


def _count(number: int, noun: str) -> str:
    return f"{number} {noun}" if number == 1 else f"{number} {noun}s"
