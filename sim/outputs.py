"""Load a scenario with command-line overrides, run it and write its output folder."""

from __future__ import annotations

import json
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from demircf.mission.model import Objective
from demircf.runtime.trace import write_trace
from sim.faults import FaultSchedule, parse_fault
from sim.runner import Result, run_scenario
from sim.scenario import Scenario, load_scenario


@dataclass(frozen=True)
class Overrides:
    """What the command line changes in a scenario."""

    robots: int | None = None
    loss: float | None = None
    faults: Sequence[str] = ()
    time_limit: float | None = None
    objective: str | None = None
    bid: str | None = None
    task_switching: float | None = None


def prepare(path: str | Path, overrides: Overrides) -> Scenario:
    """Load `path` and apply `overrides`; raises `ScenarioError`, `MissionError` or
    `FaultError` (a `ValueError`) on bad input."""
    scenario = load_scenario(path)
    if overrides.robots is not None:
        scenario = scenario.with_robots(overrides.robots)
    if overrides.loss is not None:
        scenario = scenario.with_loss(overrides.loss)
    if overrides.time_limit is not None:
        scenario = replace(scenario, time_limit=overrides.time_limit).validate()
    if (overrides.objective, overrides.bid, overrides.task_switching) != (None, None, None):
        mission = scenario.mission.with_strategy(
            None if overrides.objective is None else Objective(overrides.objective),
            overrides.bid,
            overrides.task_switching,
        )
        scenario = replace(scenario, mission=mission)
    if overrides.faults:
        scenario = scenario.with_faults(
            FaultSchedule(tuple(parse_fault(spec) for spec in overrides.faults))
        )
    return scenario


def write_jsonl(path: Path, records: list[dict[str, Any]]) -> None:
    """Write one JSON object a line, keys sorted, so equal runs give equal files."""
    with open(path, "w", encoding="utf-8") as out:
        for record in records:
            out.write(json.dumps(record, sort_keys=True, separators=(",", ":")) + "\n")


def writable_problem(out: Path) -> str | None:
    """Why output folder `out` cannot be written (None: it can), checked before a run by
    creating it and a probe file in it."""
    try:
        out.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=out):
            pass
    except OSError as error:
        return f"cannot write there: {error.strerror or error}"
    return None


def run_to(
    scenario: Scenario,
    seed: int,
    out: Path | None,
    render: bool = True,
    recording: str | None = None,
    progress: bool = False,
) -> Result:
    """Run and write `summary.json`, `trace.jsonl`, the pictures and `run.<recording>`
    (``gif`` or ``mp4``) into `out`."""
    frame_every = 5 if recording else 0
    result = run_scenario(scenario, seed, progress=progress, frame_every=frame_every)
    if out is None:
        return result
    write_outputs(result, out, render, recording)
    return result


def write_outputs(
    result: Result,
    out: Path,
    render: bool = True,
    recording: str | None = None,
    trace: bool = True,
) -> None:
    """Write a finished run's `summary.json`, `events.jsonl`, pictures and, with `trace`,
    its `trace.jsonl` into `out` (a launched run merges its trace apart)."""
    out.mkdir(parents=True, exist_ok=True)
    summary: dict[str, Any] = result.summary
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    if trace:
        write_trace(out / "trace.jsonl", result.header, result.lines)
    write_jsonl(out / "events.jsonl", result.trace)
    if render or recording:
        from sim.pictures import record, render_paths

        if render:
            render_paths(result, out / "paths.png")
        if recording:
            record(result, out / f"run.{recording}")
