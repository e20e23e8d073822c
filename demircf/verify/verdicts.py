"""Judging a TLC run of the manifest: whether it found what the manifest expects
(exhaustive and holding with its pins, or violating the property it names), and how
the runner reports it."""

from __future__ import annotations

from dataclasses import dataclass, field

from demircf.verify.tlc import TlcResult
from demircf.verify.tlc_job import TlcJob


@dataclass
class JobVerdict:
    """What a run found, and whether that is what the manifest expects."""

    kind: str
    name: str
    ok: bool
    verdict: str
    status: str
    violated: str | None
    distinct: int
    depth: int
    left: int
    seconds: float
    details: list[str] = field(default_factory=list)


def judge(job: TlcJob, res: TlcResult) -> tuple[bool, str]:
    """Whether a run found what the manifest expects, and a short verdict."""
    violated = res.violated
    if violated == "temporal" and len(job.properties) == 1:
        violated = job.properties[0]
    if res.status == "error":
        return False, "TLC failed: " + (res.error_lines(1) or ["no report"])[0]
    if res.status == "timeout":
        queue = f"{res.left:,} states left on queue" if res.left >= 0 else "no report"
        what = "a violation" if job.expect else "exhaustive search"
        return False, f"stopped by the time limit ({job.timeout:g} s) before {what}: {queue}"
    if res.status == "violation":
        if job.expect is None:
            shown = violated if violated != "temporal" else " or ".join(job.properties)
            return False, f"violates {shown}"
        if violated == job.expect:
            return True, f"violates {violated}, as expected"
        return False, f"violates {violated}, expected a violation of {job.expect}"
    if job.expect is not None:
        if job.kind == "reach":
            return False, f"{job.expect} holds on every state: the goal is unreachable"
        return False, f"survived: exhaustive, and {job.expect} holds"
    changed = []
    if job.pin_states is not None and res.distinct != job.pin_states:
        changed.append(f"pinned {job.pin_states:,}, now {res.distinct:,} distinct states")
    if job.pin_depth is not None and res.depth != job.pin_depth:
        changed.append(f"pinned depth {job.pin_depth}, now {res.depth}")
    if changed:
        return False, "state space changed: " + "; ".join(changed)
    return True, "exhaustive, holds" + ("" if job.pin_states is not None else " (no pin)")


_STATS_LINE = "distinct states found"


def failure_details(res: TlcResult) -> list[str]:
    """What to show under a failed job: the error, and for a counterexample its last
    two states (the whole trace is in the --traces file)."""
    lines = res.output.splitlines()
    states = [i for i, x in enumerate(lines) if x.startswith("State ")]
    if res.status != "violation" or not states:
        return res.error_lines(12)
    ends = [i for i, x in enumerate(lines) if _STATS_LINE in x and i > states[-1]]
    tail = lines[states[max(0, len(states) - 2)] : ends[0] if ends else None]
    return [*res.error_lines(1), f"... the trace has {len(states)} states; the last:", *tail]


def verdict_of(job: TlcJob, res: TlcResult) -> JobVerdict:
    """The judged verdict of a finished run, with what to show under it if it failed."""
    ok, verdict = judge(job, res)
    details = [] if ok or res.status == "ok" else failure_details(res)
    return JobVerdict(
        job.kind,
        job.name,
        ok,
        verdict,
        res.status,
        res.violated,
        res.distinct,
        res.depth,
        res.left,
        round(res.seconds, 1),
        details,
    )


def verdict_line(v: JobVerdict) -> str:
    """The one-line report of a job."""
    mark = "ok  " if v.ok else "FAIL"
    if v.kind == "sany":
        return f"{mark} sany   {v.name:40} {v.verdict}"
    return (
        f"{mark} {v.kind:6} {v.name:40} {v.distinct:>10,} states depth {v.depth:3d} "
        f"{v.seconds:7.1f}s  {v.verdict}"
    )
