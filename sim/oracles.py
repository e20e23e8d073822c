"""The oracles a campaign applies to every run (what a run must and must never do).

- ``exception``: the run raised (`sim.fault_campaign.execute` catches it).
- ``incomplete``: a feasible run did not complete within its time limit.
- ``false_completion``: an infeasible run was reported complete, or a run was reported
  complete with no task achieved.
- ``safety``: a safety invariant of the spec (spec/DemircfProperties.tla; checked by
  `demircf.harness.invariants.Monitor` after every agent tick) was violated: a task believed
  achieved is achieved, one exclusive role, hard dependencies before execution,
  capable executors, joint achievement, synchronization before joint execution, and
  achieved is absorbing.
- ``replay``: a belief change of the spec trace is no row of the generated tables
  (`demircf.runtime.trace.table_problems`).
- ``nondeterminism``: a run repeated with the same scenario, seed and faults gave
  another trace (checked on the campaign's first ``--repeat`` runs).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from demircf.harness.invariants import Monitor
from demircf.harness.standin import StandIn
from demircf.runtime.trace import Line, table_problems
from sim.runner import Run

ORACLES = ("exception", "incomplete", "false_completion", "safety", "replay", "nondeterminism")
"""The oracle names, in the order tables show them."""

KEEP = 5
"""Findings kept per oracle and run; the rest are counted only."""


@dataclass(frozen=True)
class Finding:
    """One thing an oracle found: its name and what, where."""

    oracle: str
    detail: str


class Watch:
    """Checks the spec's safety invariants on a run's agents after every agent tick.

    The truth the invariants compare beliefs with is the runner's: the tasks its
    controllers really finished (`Run.truth`) and who executed them then
    (`Run.achievers`).
    """

    def __init__(self, run: Run) -> None:
        self.run = run
        self.truth = StandIn(run.specs, lambda robot, task: 1, frozenset())
        self.truth.specs = run.specs
        self.truth.done = run.truth
        self.monitor = Monitor(run.agents, self.truth)
        self.violations: list[str] = []
        self.count = 0

    def __call__(self, run: Run) -> None:
        self.truth.achievers = {t: frozenset(team) for t, team in run.achievers.items()}
        for violation in self.monitor.check():
            self.count += 1
            if len(self.violations) < KEEP and violation not in self.violations:
                self.violations.append(f"t={run.now:g}: {violation}")


def judge(
    feasibility: str, summary: dict[str, Any], lines: Sequence[Line], watch: Watch
) -> list[Finding]:
    """The findings of every oracle but ``exception`` on a finished run."""
    found: list[Finding] = []
    completed = bool(summary["completed"])
    if feasibility == "feasible" and not completed:
        achieved, total = summary["tasks_achieved"], summary["tasks_total"]
        detail = f"{achieved}/{total} tasks at {summary['sim_time_s']:g} s"
        found.append(Finding("incomplete", detail))
    if feasibility == "infeasible" and completed:
        found.append(Finding("false_completion", "an infeasible mission reported complete"))
    if completed and summary["tasks_achieved"] == 0:
        found.append(Finding("false_completion", "completed with no task achieved"))
    found += [Finding("safety", v) for v in watch.violations]
    if watch.count > len(watch.violations):
        found.append(Finding("safety", f"{watch.count} violations in all"))
    problems = table_problems(lines)
    found += [Finding("replay", p) for p in problems[:KEEP]]
    return found
