"""A finished run's outputs: its summary (`summary.json`) and its radio events.

The summary says how the run ended (`sim.outcome`), counts tasks, paths, messages,
frames and copies, lists the faults scheduled and applied, and, only for a survey (the
regions variant, or discovery rules over the waypoints), Table 6.1's figures: coverage
(M_C) and identification (M_I), or a split search's (§6.4).
"""

from __future__ import annotations

from collections import Counter
from typing import Any

from demircf.runtime.messages import Message
from sim.lint import scenario_warnings
from sim.mcm import VisitReport
from sim.outcome import outcome
from sim.radio import RadioEvent
from sim.run_state import Record, RunState
from sim.search import Searched
from sim.sensing import Discovery


def radio_records(events: list[RadioEvent]) -> list[Record]:
    """Each copy's fate as an event record: its time, kind, ends, frame type and task."""
    records: list[Record] = []
    for event in events:
        payload = event.payload
        assert isinstance(payload, Message | Discovery | Searched | VisitReport)
        if isinstance(payload, VisitReport):
            task = None
        else:
            task = payload.task.id if isinstance(payload, Discovery) else payload.task
        record: Record = {
            "t": round(event.time, 6),
            "ev": event.kind,
            "src": event.src,
            "dst": event.dst,
            "type": str(payload.type),
            "task": task,
        }
        if event.reason:
            record["reason"] = event.reason
        records.append(record)
    return records


def summarize(state: RunState, completed: bool, wall: float) -> dict[str, Any]:
    """The summary of the run `state` ended, `wall` seconds after it started."""
    drops = Counter(e.reason for e in state.radio.trace if e.kind == "drop")
    world = state.world
    return {
        "scenario": state.scenario.name,
        "seed": state.seed,
        "completed": completed,
        "outcome": outcome(state, completed),
        "tasks_total": len(state.released),
        "tasks_achieved": len(state.truth),
        "tasks_unachievable": sorted(state.unreachable - state.truth),
        "sim_time_s": round(state.now, 6),
        "wall_time_s": round(wall, 3),
        "total_path_m": round(sum(world.path_length(r) for r in world.robots), 4),
        "path_m": {r: round(world.path_length(r), 4) for r in sorted(world.robots)},
        "achievers": {str(t): state.achievers[t] for t in sorted(state.achievers)},
        "messages": dict(sorted(state.messages.items())),
        "frames_sent": sum(state.on_air.values()),
        "bytes_sent": sum(state.on_air.values()) * state.scenario.radio.frame_bytes,
        "copies": {
            "sent": sum(state.messages.values()),
            "delivered": sum(1 for e in state.radio.trace if e.kind == "deliver"),
            "dropped": dict(sorted(drops.items())),
        },
        "frames": dict(sorted(state.on_air.items())),
        "faults": {"scheduled": state.scenario.faults.describe(), "applied": state.marks},
        "warnings": scenario_warnings(state.scenario),
        **_mcm_summary(state),
    }


def _mcm_summary(state: RunState) -> dict[str, Any]:
    """Table 6.1's figures for a survey of waypoints: M_C (coverage) and M_I
    (identification of the world's mine-like objects, by the discovered tasks). A
    mission of VISIT tasks without regions or discovery rules is no survey."""
    survey = state.survey is not None or bool(state.scenario.discover)
    if not state.coverage.waypoints or not survey:
        return {}
    if state.survey is not None and state.survey.search is not None:
        return {"search": _search_summary(state, state.survey.search.task.id)}
    made = {rule.type for rule in state.scenario.discover}
    identified = [
        t
        for t in state.truth
        if state.specs[t].type in made and state.specs[t].relinfo.object in state.world.markers
    ]
    objects = len(state.world.markers)
    times = [state.achieved_at[t] for t in identified]
    mcm: dict[str, Any] = {
        "variant": state.scenario.mcm.variant,
        "coverage": state.coverage.summary(),
        "identification": {
            "objects": objects,
            "identified": len(identified),
            "done_at": max(times) if times and len(identified) == objects else None,
        },
    }
    if state.survey is not None:
        mcm.update(state.survey.summary())
    if state.local is not None:
        mcm["local_search"] = state.local.summary()
    return {"mcm": mcm}


def _search_summary(state: RunState, task: int) -> dict[str, Any]:
    """A split search's figures (§6.4): when each interest point was first searched,
    by whom, and how many times the instances were cut."""
    assert state.survey is not None
    return {"task": task, "coverage": state.coverage.summary(), **state.survey.summary()}
