"""Trace validation with TLC: is a run's ``trace.jsonl`` a behaviour of the spec?

`check_trace` prepares a scratch folder with the spec's modules and a cfg that sets the
constants `TraceDemircf` passes on to Demircf (all of Demircf's but `Cost`, which the
trace gives line by line: spec/TraceDemircf.tla, `Core`) from the trace's header, and
runs TLC on `TraceDemircf` with one worker. TLC violating the invariant
`TraceNotMatched` means it found a behaviour that matches every line. Otherwise the
deepest line it reached is the first no behaviour matches; a second, short run prints
what the spec let that line's robot do there.
"""

from __future__ import annotations

import re
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from demircf.runtime.trace import Line, read_trace
from demircf.verify.tlc import TlcResult, run_tlc

SPEC_DIR = Path(__file__).resolve().parents[2] / "spec"
TRACE_MODULE = "TraceDemircf"
UNBOUNDED = 1_000_000
"""A fault budget no recorded run reaches: the trace, not the budget, says what happened."""

_SETTINGS = {
    "Robots": "<- TraceRobots",
    "Tasks": "<- TraceTasks",
    "Capabilities": "<- TraceCapabilities",
    "RobotCaps": "<- TraceRobotCaps",
    "ReqCap": "<- TraceReqCap",
    "ReqNo": "<- TraceReqNo",
    "HardDeps": "<- TraceHardDeps",
    "SoftDeps": "<- TraceSoftDeps",
    "Untraversable": "<- TraceUntraversable",
    "NoRobot": '= "none"',
}
"""How the cfg sets each constant TraceDemircf passes on to Demircf; budgets (`Max...`)
are unbounded."""

LINK_BUDGET = "MaxLinkChanges"
"""Demircf's budget of link changes, a definition the cfg overrides with the number of
the trace's `NetworkChangeLink` lines (the header's ``link_changes``): in a run whose
radio cut no pair, no link changes, as in a model of full range (spec `FullRange`)."""


class TraceSpecError(RuntimeError):
    """TraceDemircf.tla has a shape check-trace cannot write a cfg for."""


def _units(text: str) -> list[str]:
    """The module split into top-level units: each starts at a line that starts in
    column 0 with something other than a comment."""
    units: list[str] = []
    for line in text.splitlines(keepends=True):
        starts = line[:1] not in ("", " ", "\t", "\n") and not line.startswith("\\*")
        if starts or not units:
            units.append(line)
        else:
            units[-1] += line
    return units


def constants(text: str) -> list[str]:
    """The names a module's first CONSTANTS declaration declares: in TraceDemircf.tla,
    those it passes on to Demircf."""
    unit = next((u for u in _units(text) if u.startswith("CONSTANT")), None)
    if unit is None:
        raise TraceSpecError(f"{TRACE_MODULE}.tla: no CONSTANTS declaration")
    body = re.sub(r"\\\*[^\n]*", "", unit.split(None, 1)[1])
    return [name.strip() for name in body.split(",") if name.strip()]


def cfg_text(names: list[str], report_at: int = 0, strict: bool = False) -> str:
    """The cfg of one check: Demircf's constants from the trace's header."""
    lines = ["\\* Written by demircf check-trace for one run.", "CONSTANTS"]
    for name in names:
        if name in _SETTINGS:
            lines.append(f"    {name} {_SETTINGS[name]}")
        elif name.startswith("Max"):
            lines.append(f"    {name} = {UNBOUNDED}")
        else:
            raise TraceSpecError(
                f"{TRACE_MODULE}.tla declares constant {name}, which check-trace does not set: "
                "add it to demircf/verify/tracecheck.py (_SETTINGS)"
            )
    lines += [
        f"    {LINK_BUDGET} <- [Demircf] TraceLinkChanges",
        f"    ReportAt = {report_at}",
        f"    StrictPeriodic = {'TRUE' if strict else 'FALSE'}",
        "INIT TraceInit",
        "NEXT TraceNext",
        "CONSTRAINT Progress",
        "CHECK_DEADLOCK FALSE",
    ]
    return "\n".join(lines) + "\n"


@dataclass
class CheckResult:
    """The verdict on one trace.

    Attributes:
        ok: TLC found a behaviour of the spec matching every line.
        lines: the number of trace lines (the header excluded).
        line: the file line (1-based, the header is line 1) no behaviour matches.
        record: that trace line.
        enabled: the spec actions of its robot enabled there, as TLC prints them.
        state: what the spec's state held of that robot there, as TLC prints it.
        seconds: TLC's time, both runs.
        distinct: distinct states TLC found.
        error: TLC's own error, when it could not check at all.
    """

    ok: bool
    lines: int
    line: int | None = None
    record: Line | None = None
    enabled: list[str] = field(default_factory=list)
    state: str = ""
    seconds: float = 0.0
    distinct: int = 0
    error: str | None = None

    def describe(self) -> str:
        """One paragraph for people."""
        if self.error:
            return f"TLC could not check the trace: {self.error}"
        if self.ok:
            return f"trace of {self.lines} lines is a behaviour of the spec ({self.seconds:.1f} s)"
        rec = self.record or {}
        what = rec.get("action", "?")
        about = rec.get("task") or rec.get("other") or ""
        msg = rec.get("msg")
        if msg:
            about = f"{msg['type']} from {msg['src']} about {msg['task']}"
        text = (
            f"line {self.line}: no behaviour of the spec matches {rec.get('robot', '?')} "
            f"{what} {about} (t={rec.get('t')})"
        )
        if self.enabled:
            text += "\n  enabled for that robot there: " + ", ".join(self.enabled)
        else:
            text += "\n  no spec action of that robot was enabled there"
        return text


_REACHED = re.compile(r'<<\s*"TRACE-REACHED",\s*(\d+)\s*>>')
_ENABLED = re.compile(r'<<\s*"TRACE-ENABLED",\s*(\d+),\s*\{(.*?)\}\s*>>', re.S)
_STATE = re.compile(r'<<\s*"TRACE-STATE",(.*?)>>\s*$', re.S | re.M)
_TUPLE = re.compile(r"<<([^<>]*)>>")


def copy_spec(work: Path, spec_dir: Path = SPEC_DIR) -> None:
    """The spec's modules in folder `work`, where `TraceDemircf` parses (SANY) and runs
    (TLC)."""
    for module in spec_dir.glob("*.tla"):
        shutil.copy(module, work / module.name)


def _prepare(work: Path, report_at: int, strict: bool) -> None:
    copy_spec(work)
    trace_spec = (SPEC_DIR / f"{TRACE_MODULE}.tla").read_text(encoding="utf-8")
    cfg = cfg_text(constants(trace_spec), report_at, strict)
    (work / f"{TRACE_MODULE}.cfg").write_text(cfg, encoding="utf-8")


def _run(trace: Path, report_at: int, timeout: float, strict: bool) -> TlcResult:
    with tempfile.TemporaryDirectory(prefix="demircf-trace-") as scratch:
        work = Path(scratch)
        _prepare(work, report_at, strict)
        with trace.open(encoding="utf-8") as lines:
            (work / "header.json").write_text(lines.readline(), encoding="utf-8")
        return run_tlc(
            work / f"{TRACE_MODULE}.tla",
            work / f"{TRACE_MODULE}.cfg",
            workers="1",
            timeout=timeout,
            extra=("-nowarning",),
            env={
                "DEMIRCF_TRACE": str(trace.resolve()),
                "DEMIRCF_TRACE_HEADER": str(work / "header.json"),
            },
        )


def _tlc_error(output: str) -> str | None:
    for marker in ("Error: ", "TLC threw an unexpected exception"):
        if marker in output:
            at = output.index(marker)
            return output[at : at + 600].strip()
    return None


def check_trace(trace: Path, timeout: float = 600.0, strict: bool = False) -> CheckResult:
    """Validate `trace` (a ``trace.jsonl``) against the spec with TLC; `strict` holds
    periodic copies to the spec's receiver conditions (TraceDemircf `StrictPeriodic`)."""
    _, lines = read_trace(trace)
    first = _run(trace, 0, timeout, strict)
    output, seconds, distinct = first.output, first.seconds, first.distinct
    reached = [int(x) for x in _REACHED.findall(output)]
    deepest = max(reached, default=0)
    error = _tlc_error(output)
    if not error and deepest == len(lines) + 1:
        return CheckResult(True, len(lines), seconds=seconds, distinct=distinct)
    if not error and first.status == "timeout":
        # An unfinished search has found no mismatch: the line it stopped at may
        # still be matched by a behaviour it did not reach.
        error = (
            f"TLC stopped at its time limit ({timeout:.0f} s, {distinct} distinct states) "
            f"while matching line {deepest + 1}; the search did not end, so no line is "
            "known to diverge"
        )
    if error or deepest == 0 or deepest > len(lines):
        error = error or output.strip()[-800:]
        return CheckResult(False, len(lines), seconds=seconds, distinct=distinct, error=error)
    report = _run(trace, deepest, timeout, strict)
    enabled: list[str] = []
    found = _ENABLED.search(report.output)
    if found:
        enabled = [
            "(".join([parts[0], ", ".join(parts[1:])]) + ")"
            for parts in (
                [p.strip().strip('"') for p in t.split(",")] for t in _TUPLE.findall(found.group(2))
            )
        ]
    state = _STATE.search(report.output)
    return CheckResult(
        False,
        len(lines),
        line=deepest + 1,
        record=lines[deepest - 1],
        enabled=sorted(enabled),
        state=" ".join(state.group(1).split()) if state else "",
        seconds=seconds + report.seconds,
        distinct=distinct,
    )
