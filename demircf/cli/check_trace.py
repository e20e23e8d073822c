"""`demircf check-trace RUN_DIR`: is the run's trace.jsonl a behaviour of the spec?"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any


def register(sub: Any) -> None:
    """Add the `check-trace` sub-command."""
    parser = sub.add_parser(
        "check-trace",
        help="validate a run's trace.jsonl against the TLA+ spec with TLC",
        description=(
            "Ask TLC (spec/TraceDemircf.tla) for a behaviour of the spec that matches every "
            "line of RUN_DIR/trace.jsonl (or of the trace file given). Exit 0 when one "
            "exists; 1 with the first trace line no behaviour matches, its robot and event, "
            "and the spec actions of that robot enabled there; 2 on a bad trace or when TLC "
            "cannot run. Needs Java 11+ and TLA2TOOLS_JAR (see spec/README.md)."
        ),
    )
    parser.add_argument("run_dir", type=Path, help="a run's output folder, or a trace file")
    parser.add_argument("--json", action="store_true", help="print the verdict as JSON")
    parser.add_argument("--timeout", type=float, default=600.0, help="seconds TLC may take (600)")
    parser.add_argument(
        "--strict-periodic",
        action="store_true",
        help="hold periodic copies to the spec's receiver conditions (docs/trace-format.md)",
    )
    parser.set_defaults(run=run)


def trace_path(path: Path) -> Path:
    """The trace file of a run folder, or the file itself."""
    return path / "trace.jsonl" if path.is_dir() else path


def check(path: Path, as_json: bool = False, timeout: float = 600.0, strict: bool = False) -> int:
    """Check one trace and print the verdict; the exit code of `check-trace`."""
    from demircf.runtime.trace import TraceError
    from demircf.verify.tlc import TlcSetupError
    from demircf.verify.tracecheck import TraceSpecError, check_trace

    try:
        result = check_trace(trace_path(path), timeout=timeout, strict=strict)
    except (TraceError, TraceSpecError, TlcSetupError) as error:
        print(f"demircf check-trace: {error}", file=sys.stderr)
        return 2
    if as_json:
        report = {
            "trace": str(trace_path(path)),
            "ok": result.ok,
            "lines": result.lines,
            "line": result.line,
            "record": result.record,
            "enabled": result.enabled,
            "state": result.state,
            "seconds": round(result.seconds, 2),
            "distinct_states": result.distinct,
            "error": result.error,
        }
        print(json.dumps(report, indent=1))
    else:
        print(f"{trace_path(path)}: {result.describe()}")
        if result.state:
            print(f"  the spec's state of that robot: {result.state}")
    if result.error:
        return 2
    return 0 if result.ok else 1


def run(args: argparse.Namespace) -> int:
    """Check the trace."""
    return check(args.run_dir, args.json, args.timeout, args.strict_periodic)
