"""Randomized fault-injection campaigns: draw fault schedules, judge feasibility, run.

A campaign is a list of `FaultCase`s, each a scenario, a seed, an optional base loss and a
list of `--fault` specs (`sim.faults`), drawn for one fault class from a master seed.
Each case is marked feasible or infeasible *by construction* (`feasibility`): feasible
when the robots that never crash (those that arrive late included) still cover every
task's reqcap and reqno, the discovery rules' reqcaps and the online tasks; infeasible
when some mission task cannot be covered by the robots left at t = 0, so no run can
ever achieve it. A draw that is neither is marked ``unknown`` and not judged on
completion. `execute` runs one case and applies the oracles of `sim.oracles`.
"""

from __future__ import annotations

import functools
import hashlib
import json
import random
import traceback
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

from sim.faults import Crash, OnlineTask, parse_fault
from sim.oracles import Finding, Watch, judge
from sim.outputs import Overrides, prepare
from sim.runner import Run
from sim.scenario import Scenario, load_scenario

FAULT_CLASSES = (
    "crash",
    "loss",
    "partition",
    "blackout",
    "losswindow",
    "arrive",
    "online",
    "release",
    "trap",
    "combo",
)
"""The fault classes a campaign draws from; ``combo`` mixes two or three of the others."""

INFEASIBLE_SHARE = 0.15
"""Share of crash draws that, where the scenario allows it, are made infeasible on purpose."""

MAX_LOSS = 0.9
"""The largest base loss a ``loss`` draw picks."""

Requirement = tuple[frozenset[str], int]
"""A reqcap and a reqno some robots must cover together."""


@dataclass(frozen=True)
class FaultCase:
    """One run of a campaign: what to run and what its fault schedule makes of it."""

    index: int
    scenario: str
    fault_class: str
    seed: int
    faults: tuple[str, ...] = ()
    loss: float | None = None
    feasibility: str = "feasible"
    repeat: bool = False

    def overrides(self) -> Overrides:
        """The overrides `sim.outputs.prepare` applies for this case."""
        return Overrides(loss=self.loss, faults=self.faults)

    def to_file(self) -> dict[str, Any]:
        """The replayable form `demircf run --faults-file` reads."""
        return {
            "scenario": self.scenario,
            "seed": self.seed,
            "loss": self.loss,
            "faults": list(self.faults),
            "fault_class": self.fault_class,
            "feasibility": self.feasibility,
        }


@dataclass
class FaultCaseResult:
    """What one case came to: the run's figures and the findings of the oracles."""

    case: FaultCase
    completed: bool = False
    sim_time_s: float = 0.0
    wall_time_s: float = 0.0
    tasks_total: int = 0
    tasks_achieved: int = 0
    findings: list[Finding] = field(default_factory=list)
    outcome: dict[str, Any] = field(default_factory=dict)
    """The summary's ``outcome`` (`sim.outcome`): how the run ended, and why."""

    @property
    def failed(self) -> bool:
        """Whether any oracle found something."""
        return bool(self.findings)

    def oracles(self) -> list[str]:
        """The names of the oracles that failed, sorted, once each."""
        return sorted({finding.oracle for finding in self.findings})

    def row(self) -> dict[str, Any]:
        """One CSV/JSON row."""
        case = self.case
        return {
            "index": case.index,
            "scenario": Path(case.scenario).stem,
            "fault_class": case.fault_class,
            "seed": case.seed,
            "loss": case.loss,
            "faults": " ".join(case.faults),
            "feasibility": case.feasibility,
            "completed": self.completed,
            "tasks_total": self.tasks_total,
            "tasks_achieved": self.tasks_achieved,
            "sim_time_s": self.sim_time_s,
            "wall_time_s": self.wall_time_s,
            "oracles": " ".join(self.oracles()),
        }

    def to_data(self) -> dict[str, Any]:
        """Everything, as plain data."""
        findings = [asdict(f) for f in self.findings]
        return {**self.row(), "findings": findings, "outcome": self.outcome}


# ---- feasibility by construction ----


def requirements(scenario: Scenario, faults: Sequence[object]) -> list[Requirement]:
    """What the team must cover: every mission task, every discovery rule's reqcap and
    every online task a fault adds (reqcap none, reqno 1)."""
    needs = [(task.reqcap, task.reqno) for task in scenario.mission.tasks]
    needs += [(rule.reqcap, 1) for rule in scenario.discover]
    if any(isinstance(f, OnlineTask) and f.task is None for f in faults):
        needs.append((frozenset(), 1))
    return needs


def covered(scenario: Scenario, robots: Iterable[str], needs: Iterable[Requirement]) -> bool:
    """Whether `robots` of the scenario cover every requirement of `needs`."""
    team = [scenario.mission.robot(name) for name in robots]
    return all(sum(1 for r in team if cap <= r.capabilities) >= no for cap, no in needs)


def feasibility(scenario: Scenario) -> str:
    """``feasible``, ``infeasible`` or ``unknown`` for the scenario with all its faults.

    Feasible: the robots no crash names cover every requirement (a crash after the k-th
    task counts as a crash). Infeasible: the robots left once the crashes at t = 0 have
    happened cannot cover some mission task, so nobody can ever execute it.
    """
    faults = scenario.faults.faults
    robots = [robot.id for robot in scenario.mission.robots]
    crashed = {f.robot for f in faults if isinstance(f, Crash)}
    if covered(scenario, [r for r in robots if r not in crashed], requirements(scenario, faults)):
        return "feasible"
    at_zero = {f.robot for f in faults if isinstance(f, Crash) and f.at == 0.0}
    left = [r for r in robots if r not in at_zero]
    mission = [(task.reqcap, task.reqno) for task in scenario.mission.tasks]
    if not all(covered(scenario, left, [need]) for need in mission):
        return "infeasible"
    return "unknown"


# ---- drawing ----


@functools.cache
def _base(path: str) -> Scenario:
    return load_scenario(path)


@functools.cache
def nominal_time(path: str) -> float:
    """How long the scenario takes with its own faults only (seed 1), or a quarter of its
    time limit if it does not complete: faults are drawn within this horizon, so that
    they strike while the mission runs."""
    scenario = _base(path)
    summary = Run(scenario, 1).run().summary
    return float(summary["sim_time_s"]) if summary["completed"] else scenario.time_limit / 4


class Drawer:
    """Draws the faults of one case for a scenario, from a seeded `random.Random`; their
    times lie within `horizon` seconds."""

    def __init__(self, scenario: Scenario, rng: random.Random, horizon: float) -> None:
        self.scenario = scenario
        self.rng = rng
        self.robots = [robot.id for robot in scenario.mission.robots]
        own = scenario.faults.faults
        self.crashed = {f.robot for f in own if isinstance(f, Crash)}
        self.late = set(scenario.late())
        self.horizon = horizon
        self.faults: list[str] = []
        self.loss: float | None = None

    def draw(self, fault_class: str) -> None:
        """Add the faults of `fault_class` (``combo``: of two or three other classes)."""
        if fault_class == "combo":
            simple = [c for c in FAULT_CLASSES if c != "combo"]
            chosen = self.rng.sample(simple, self.rng.randint(2, 3))
            # Arrivals first, so that crashes spare the late robots.
            for each in sorted(chosen, key=lambda c: c != "arrive"):
                self.draw(each)
            return
        getattr(self, f"_{fault_class}")()

    def _time(self) -> float:
        return round(self.rng.uniform(0.0, self.horizon), 1)

    def _span(self, low: float, high: float) -> tuple[float, float]:
        start = self._time()
        return start, round(start + self.rng.uniform(low, high), 1)

    def _needs(self) -> list[Requirement]:
        parsed = [parse_fault(spec) for spec in self.faults]
        return requirements(self.scenario, [*self.scenario.faults.faults, *parsed])

    def _survivors(self, extra: set[str]) -> list[str]:
        return [r for r in self.robots if r not in self.crashed | extra]

    def _crash(self) -> None:
        candidates = [r for r in self._survivors(set()) if r not in self.late]
        needs = self._needs()
        if self.rng.random() < INFEASIBLE_SHARE:
            mission = [(t.reqcap, t.reqno) for t in self.scenario.mission.tasks]
            victims = self._minimal_break(candidates, mission)
            for robot in victims:
                self.faults.append(f"crash:{robot}@0")
                self.crashed.add(robot)
            if victims:
                return
        self.rng.shuffle(candidates)
        for count in range(self.rng.randint(1, max(1, len(candidates))), 0, -1):
            victims = candidates[:count]
            if covered(self.scenario, self._survivors(set(victims)), needs):
                for robot in victims:
                    if self.rng.random() < 0.5:
                        self.faults.append(f"crash:{robot}@{self._time()}")
                    else:
                        self.faults.append(f"crash:{robot}#{self.rng.randint(1, 3)}")
                    self.crashed.add(robot)
                return

    def _minimal_break(self, candidates: list[str], mission: list[Requirement]) -> list[str]:
        """A random smallest set of candidates whose crash at 0 uncovers a mission task."""
        for size in range(1, len(candidates) + 1):
            for _ in range(20):
                victims = self.rng.sample(candidates, size)
                if not covered(self.scenario, self._survivors(set(victims)), mission):
                    return victims
        return []

    def _loss(self) -> None:
        self.loss = round(self.rng.uniform(0.0, MAX_LOSS), 2)

    def _partition(self) -> None:
        team = self.robots[:]
        self.rng.shuffle(team)
        cut = self.rng.randint(1, len(team) - 1)
        start, end = self._span(5.0, 60.0)
        groups = "|".join(",".join(sorted(part)) for part in (team[:cut], team[cut:]))
        self.faults.append(f"partition:{groups}@{start}-{end}")

    def _blackout(self) -> None:
        start, end = self._span(5.0, 40.0)
        if self.rng.random() < 0.2:
            who = "*"
        else:
            who = ",".join(sorted(self.rng.sample(self.robots, self.rng.randint(1, 2))))
        self.faults.append(f"blackout:{who}@{start}-{end}")

    def _losswindow(self) -> None:
        start, end = self._span(5.0, 60.0)
        self.faults.append(f"loss:{round(self.rng.uniform(0.3, 1.0), 2)}@{start}-{end}")

    def _arrive(self) -> None:
        present = [r for r in self.robots if r not in self.late | self.crashed]
        if len(present) < 2:
            return
        for robot in self.rng.sample(present, self.rng.randint(1, len(present) - 1)):
            self.faults.append(f"arrive:{robot}@{max(1.0, self._time())}")
            self.late.add(robot)

    def _online(self) -> None:
        for _ in range(self.rng.randint(1, 3)):
            x, y = self._free_point()
            self.faults.append(f"task:VISIT@{max(1.0, self._time())}:{x},{y}")

    def _free_point(self) -> tuple[float, float]:
        """A point inside the world's margin, outside every obstacle and box."""
        width, height = self.scenario.size
        margin = 0.1 * min(width, height)
        while True:
            x = round(self.rng.uniform(margin, width - margin), 2)
            y = round(self.rng.uniform(margin, height - margin), 2)
            if all(_outside((x, y), outline, margin) for outline in _outlines(self.scenario)):
                return x, y

    def _release(self) -> None:
        mission = self.scenario.mission
        withheld = self.scenario.withheld() | {
            f.task
            for f in map(parse_fault, self.faults)
            if isinstance(f, OnlineTask) and f.task is not None
        }
        needed = {dep.task for task in mission.tasks for dep in task.deplist}
        sinks = [t.id for t in mission.tasks if t.id not in needed and t.id not in withheld]
        if not sinks:
            return
        for task in self.rng.sample(sinks, min(len(sinks), self.rng.randint(1, 2))):
            self.faults.append(f"task:{task}@{max(1.0, self._time())}")

    def _trap(self) -> None:
        for robot in self.rng.sample(self.robots, min(len(self.robots), self.rng.randint(1, 2))):
            at, end = self._span(5.0, 60.0)
            self.faults.append(f"trap:{robot}@{at}+{round(end - at, 1)}")


def _outlines(scenario: Scenario) -> list[list[tuple[float, float]]]:
    boxes = [
        [
            (b.at[0] - b.size[0], b.at[1] - b.size[1]),
            (b.at[0] + b.size[0], b.at[1] - b.size[1]),
            (b.at[0] + b.size[0], b.at[1] + b.size[1]),
            (b.at[0] - b.size[0], b.at[1] + b.size[1]),
        ]
        for b in scenario.boxes
    ]
    return [list(o) for o in scenario.obstacles] + boxes


def _outside(point: tuple[float, float], outline: list[tuple[float, float]], pad: float) -> bool:
    """Whether `point` lies more than `pad` outside the bounding box of `outline`."""
    xs, ys = [p[0] for p in outline], [p[1] for p in outline]
    return not (
        min(xs) - pad <= point[0] <= max(xs) + pad and min(ys) - pad <= point[1] <= max(ys) + pad
    )


def draw_cases(
    scenarios: Sequence[str], runs: int, seed: int, classes: Sequence[str], repeat: int = 0
) -> list[FaultCase]:
    """`runs` cases, round-robin over the scenarios and, every round, the next class;
    each drawn from its own stream of the master `seed` (same arguments, same cases).
    The first `repeat` cases run twice, to check that their traces are equal."""
    cases = []
    for index in range(runs):
        path = scenarios[index % len(scenarios)]
        kind = classes[(index // len(scenarios)) % len(classes)]
        rng = random.Random(f"{seed}:{index}")
        drawer = Drawer(_base(path), rng, nominal_time(path))
        drawer.draw(kind)
        run_seed = rng.randint(1, 2**31 - 1)
        case = FaultCase(index, path, kind, run_seed, tuple(drawer.faults), drawer.loss)
        cases.append(replace(_judged(case), repeat=index < repeat))
    return cases


def _judged(case: FaultCase) -> FaultCase:
    """`case` with the feasibility its whole fault schedule gives."""
    return replace(case, feasibility=feasibility(prepare(case.scenario, case.overrides())))


def with_faults(case: FaultCase, faults: Sequence[str], loss: float | None) -> FaultCase:
    """`case` with another fault list and base loss, judged again."""
    return _judged(replace(case, faults=tuple(faults), loss=loss))


# ---- running ----


def execute(case: FaultCase) -> FaultCaseResult:
    """Run `case` and apply every oracle; an exception is a finding, not a crash."""
    outcome = FaultCaseResult(case)
    try:
        scenario = prepare(case.scenario, case.overrides())
        run = Run(scenario, case.seed)
        watch = Watch(run)
        run.observer = watch
        result = run.run()
    except Exception as error:  # the `exception` oracle reports any error
        text = "".join(traceback.format_exception_only(error)).strip()
        where = traceback.extract_tb(error.__traceback__)[-1]
        detail = f"{text} (at {Path(where.filename).name}:{where.lineno})"
        outcome.findings.append(Finding("exception", detail))
        return outcome
    summary = result.summary
    outcome.completed = bool(summary["completed"])
    outcome.sim_time_s = float(summary["sim_time_s"])
    outcome.wall_time_s = float(summary["wall_time_s"])
    outcome.tasks_total = int(summary["tasks_total"])
    outcome.tasks_achieved = int(summary["tasks_achieved"])
    outcome.outcome = dict(summary.get("outcome", {}))
    outcome.findings = judge(case.feasibility, summary, result.lines, watch)
    if case.repeat:
        again = Run(prepare(case.scenario, case.overrides()), case.seed).run()
        if digest([*again.lines, *again.trace]) != digest([*result.lines, *result.trace]):
            detail = "the same scenario, seed and faults gave another trace"
            outcome.findings.append(Finding("nondeterminism", detail))
    return outcome


def digest(trace: Sequence[dict[str, Any]]) -> str:
    """A fingerprint of a run's spec trace and events, one sorted JSON object a line."""
    text = "\n".join(json.dumps(r, sort_keys=True, separators=(",", ":")) for r in trace)
    return hashlib.sha256(text.encode()).hexdigest()


def loss_of(case: FaultCase) -> float:
    """The base loss the case runs with (the scenario's own when it sets none)."""
    return _base(case.scenario).radio.loss if case.loss is None else case.loss
