"""Reproduce the MTRP experiments of thesis §5.5.2-5.5.3 (Fig. 5.11-5.15) against exact optima.

Random instances (`bench.mtrp_instances`: R robots and T targets on a 100 x 100 grid,
open paths, total path length) are solved exactly with HiGHS (cached in a JSON file)
and by every method below; each method's total path is reported as a percentage above
the optimum per (R, T) cell (Fig. 5.12), beside the longest route (the makespan in
distance units) and the run time (Fig. 5.11).

Methods: PRIM-ORG and PRIM-SD (Prim allocation), SSI with insertion bids, OR-Tools
routing under a time limit (path and min-makespan), and DEMiR-CF headless
(`demircf.harness.team.run_team`: real agents, auctions and the generated FSMs over the
in-memory network) with the CC, FAC and insertion bid rules under the path objective and
the insertion rule under the time objective. `--sim N` adds N instances per cell run
through the Box2D simulator (CC and insertion bid rules, as headless).

Also: the robot-count sweep of Fig. 5.14 (10 fixed targets, more robots), Fig. 5.13's
allocation pictures for one 15 x 50 instance, and Fig. 5.15 (precautions on and off
over a lossy link: messages sent and total path). Everything goes to markdown and PNGs
in `--out` (docs/results by default), and to `--json`.

    .venv/bin/python bench/mtrp.py [--quick] [--instances N] [--seed S] [--sim N]
                                   [--methods M ...] [--out DIR] [--json FILE]
"""

from __future__ import annotations

import argparse
import gc
import json
import math
import os
import platform
import shlex
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field, replace
from functools import partial
from pathlib import Path
from typing import Any
from unittest.mock import patch

from tqdm import tqdm

from bench.mtrp_baselines import ortools, prim, ssi
from bench.mtrp_instances import (
    Instance,
    OptimumCache,
    generate,
    path_cost,
    route_lengths,
)
from bench.options import positive_int
from demircf.harness.network import LinkModel
from demircf.harness.team import Summary, run_team
from demircf.mission.model import BidRule, Objective
from demircf.runtime.agent import Timing
from demircf.runtime.rough import RoughPlanner

ROBOTS = (1, 2, 3, 5, 10, 15)
TARGETS = (10, 20, 30, 40, 50)
SWEEP_ROBOTS = (1, 2, 3, 4, 5, 6, 8, 10, 12, 15)
PREC_ROBOTS = (2, 3, 5, 10)
PREC_LOSS = 0.2
"""Per-copy loss of the link in the precaution experiment (Fig. 5.15)."""
SPEED = 5.0
"""Robot speed in grid units per second in the headless runs."""
NO_PREC = Timing(
    beacon=None,
    holder_timeout=math.inf,
    silence=math.inf,
    heartbeat=math.inf,
    rebroadcast=math.inf,
    query=math.inf,
)
"""Table 4.5's timers and §4.8.2's periodic messages off (the FSM rows stay: spec)."""
USE_PREC = Timing(beacon=5.0)
SWITCH_MARGIN = 0.2
"""Task-switching margin of the ", switching" methods (§4.4, `--task-switching`)."""

RESULTS = Path(__file__).resolve().parents[1] / "docs" / "results"


@dataclass(frozen=True)
class MethodRun:
    """One method on one instance."""

    method: str
    key: str
    robots: int
    targets: int
    path: float
    makespan: float
    seconds: float
    ok: bool
    messages: int = 0
    routes: list[list[int]] = field(default_factory=list)


Solver = Callable[[Instance, int], tuple[list[list[int]], float, bool, int]]
"""(instance, seed) -> routes, total path, every target visited once, messages."""


def _centralized(solve: Callable[[Instance], list[list[int]]]) -> Solver:
    def run(instance: Instance, seed: int) -> tuple[list[list[int]], float, bool, int]:
        routes = solve(instance)
        visited = sorted(t for route in routes for t in route)
        return routes, path_cost(instance, routes), visited == list(range(instance.targets)), 0

    return run


def routes_of(summary: Summary, instance: Instance) -> list[list[int]]:
    """Each robot's visits in the order it made them."""
    routes: list[list[int]] = [[] for _ in range(instance.robots)]
    for task, robot in sorted(summary.visits.items(), key=lambda kv: summary.finished[kv[0]]):
        routes[int(robot[1:]) - 1].append(task)
    return routes


def headless(
    bid: BidRule,
    objective: Objective,
    timing: Timing = USE_PREC,
    link: LinkModel | None = None,
    until_agreed: bool = True,
    switching: float | None = None,
) -> Solver:
    """DEMiR-CF over the in-memory network with the kinematic stand-in; the run ends when
    every target is visited and, with `until_agreed`, every robot knows it. `switching`:
    the task-switching margin (§4.4), None for none."""

    def run(instance: Instance, seed: int) -> tuple[list[list[int]], float, bool, int]:
        mission = instance.mission(SPEED)
        if switching is not None:
            mission = mission.with_strategy(task_switching=switching)
        summary = run_team(
            mission,
            seed=seed,
            link=link,
            timing=timing,
            bid=bid,
            objective=objective,
            max_time=20_000.0,
            until_agreed=until_agreed,
        )
        ok = summary.achieved == frozenset(range(instance.targets))
        ok = ok and (summary.agreed or not until_agreed)
        return routes_of(summary, instance), summary.total_path, ok, summary.messages

    return run


def simulated(bid: BidRule) -> Solver:
    """The instance in the Box2D simulator, scaled into the thesis's 5 m x 5 m world, its
    robots planning by `bid` as in the headless runs."""

    def run(instance: Instance, seed: int) -> tuple[list[list[int]], float, bool, int]:
        from bench.mtrp_sim import run_in_simulator

        return run_in_simulator(instance, seed, bid)

    return run


SIM_CELL_SIZE = 60
"""`--sim` runs the cells of at most this many robots x targets (Box2D is slow)."""
SIM_METHODS = {
    "Box2D CC": simulated(BidRule.CC),
    "Box2D insertion": simulated(BidRule.INSERTION),
}


def methods(ortools_seconds: float, switching: float = SWITCH_MARGIN) -> dict[str, Solver]:
    """Every method by name, in table order; `switching` is the margin of the
    ", switching" methods."""
    return {
        "PRIM-ORG": _centralized(lambda i: prim(i, smallest_first=False)),
        "PRIM-SD": _centralized(lambda i: prim(i, smallest_first=True)),
        "SSI": _centralized(lambda i: ssi(i, Objective.PATH)),
        "OR-Tools": _centralized(lambda i: ortools(i, Objective.PATH, ortools_seconds)),
        "DEMiR-CF CC": headless(BidRule.CC, Objective.PATH),
        "DEMiR-CF FAC": headless(BidRule.FAC, Objective.PATH),
        "DEMiR-CF insertion": headless(BidRule.INSERTION, Objective.PATH),
        "DEMiR-CF CC, switching": headless(BidRule.CC, Objective.PATH, switching=switching),
        "DEMiR-CF insertion, switching": headless(
            BidRule.INSERTION, Objective.PATH, switching=switching
        ),
        "SSI MiniMax": _centralized(lambda i: ssi(i, Objective.TIME)),
        "OR-Tools min-makespan": _centralized(
            lambda i: ortools(i, Objective.TIME, ortools_seconds)
        ),
        "DEMiR-CF insertion, time": headless(BidRule.INSERTION, Objective.TIME),
    }


TIME_METHODS = ("SSI MiniMax", "OR-Tools min-makespan", "DEMiR-CF insertion, time")


def measure(instance: Instance, name: str, solve: Solver, seed: int) -> MethodRun:
    """Run one method on one instance."""
    started = time.perf_counter()
    routes, path, ok, messages = solve(instance, seed)
    seconds = time.perf_counter() - started
    return MethodRun(
        name,
        instance.key,
        instance.robots,
        instance.targets,
        path,
        max(route_lengths(instance, routes)),
        seconds,
        ok,
        messages,
        routes,
    )


def above(value: float, optimum: float) -> float:
    """Percent above the optimum."""
    return 100.0 * (value - optimum) / optimum if optimum > 0 else 0.0


def _mean_std(values: Sequence[float]) -> str:
    if not values:
        return "-"
    spread = statistics.pstdev(values) if len(values) > 1 else 0.0
    return f"{round(statistics.fmean(values), 1) + 0.0:.1f} ± {spread:.1f}"


def grid_tables(
    outcomes: Sequence[MethodRun],
    optima: dict[str, float],
    robots: Sequence[int],
    targets: Sequence[int],
    names: Sequence[str],
) -> list[str]:
    """Fig. 5.12 as markdown: per method, mean ± std % above the optimum per (R, T)."""
    lines: list[str] = []
    for name in names:
        mine = [o for o in outcomes if o.method == name]
        if not mine:
            continue
        failed = sum(1 for o in mine if not o.ok)
        overall = [above(o.path, optima[o.key]) for o in mine]
        lines += [
            f"#### {name}",
            "",
            f"mean {statistics.fmean(overall):.2f} % above the optimum over {len(mine)} runs"
            + (f"; **{failed} runs did not visit every target once**" if failed else ""),
            "",
            "| R \\ T | " + " | ".join(str(t) for t in targets) + " |",
            "|---|" + "---|" * len(targets),
        ]
        for r in robots:
            cells = []
            for t in targets:
                values = [
                    above(o.path, optima[o.key]) for o in mine if (o.robots, o.targets) == (r, t)
                ]
                cells.append(_mean_std(values))
            lines.append(f"| {r} | " + " | ".join(cells) + " |")
        lines.append("")
    return lines


def summary_table(
    outcomes: Sequence[MethodRun],
    optima: dict[str, float],
    names: Sequence[str],
    makespans: dict[str, float],
) -> list[str]:
    """One line per method: mean % above the optimum, worst cell, makespan, run time."""
    lines = [
        "| method | runs | all visited once | mean % above optimum | max % | "
        "longest route vs OR-Tools min-makespan | mean run time (s) |",
        "|---|---|---|---|---|---|---|",
    ]
    for name in names:
        mine = [o for o in outcomes if o.method == name]
        if not mine:
            continue
        devs = [above(o.path, optima[o.key]) for o in mine]
        spans = [
            above(o.makespan, makespans[o.key])
            for o in mine
            if o.key in makespans and o.method not in SIM_METHODS
        ]
        span = f"{statistics.fmean(spans):+.1f} %" if spans else "-"
        lines.append(
            f"| {name} | {len(mine)} | {sum(o.ok for o in mine)} | "
            f"{statistics.fmean(devs):.2f} | {max(devs):.1f} | {span} | "
            f"{statistics.fmean(o.seconds for o in mine):.3f} |"
        )
    return lines


def cell_wins(
    outcomes: Sequence[MethodRun], optima: dict[str, float], ours: str, others: Sequence[str]
) -> list[str]:
    """The (R, T) cells where `ours` is not below every method of `others`."""
    means: dict[tuple[str, int, int], list[float]] = {}
    for o in outcomes:
        means.setdefault((o.method, o.robots, o.targets), []).append(above(o.path, optima[o.key]))
    lost = []
    for (method, r, t), values in sorted(means.items()):
        if method != ours:
            continue
        mine = statistics.fmean(values)
        for other in others:
            theirs = means.get((other, r, t))
            if theirs is not None and mine >= statistics.fmean(theirs) and mine > 0:
                lost.append(
                    f"R={r}, T={t}: {mine:.2f} % vs {other} {statistics.fmean(theirs):.2f} %"
                )
    return lost


# ---- plots ----


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_grid(
    outcomes: Sequence[MethodRun],
    optima: dict[str, float],
    robots: Sequence[int],
    targets: Sequence[int],
    names: Sequence[str],
    path: Path,
) -> None:
    """Fig. 5.12: % above the optimum against T, one panel per R, one line per method."""
    plt = _pyplot()
    columns = min(3, len(robots))
    rows = math.ceil(len(robots) / columns)
    figure, axes = plt.subplots(rows, columns, figsize=(5 * columns, 3.6 * rows), squeeze=False)
    for panel, r in zip(axes.flat, robots, strict=False):
        for name in names:
            xs, ys, es = [], [], []
            for t in targets:
                values = [
                    above(o.path, optima[o.key])
                    for o in outcomes
                    if o.method == name and (o.robots, o.targets) == (r, t)
                ]
                if values:
                    xs.append(t)
                    ys.append(statistics.fmean(values))
                    es.append(statistics.pstdev(values) if len(values) > 1 else 0.0)
            if xs:
                panel.errorbar(xs, ys, yerr=es, marker="o", capsize=3, label=name)
        panel.set_title(f"{r} robot{'s' * (r > 1)}")
        panel.set_xlabel("targets")
        panel.set_ylabel("% above the optimum")
        panel.grid(alpha=0.3)
    for panel in list(axes.flat)[len(robots) :]:
        panel.axis("off")
    axes.flat[0].legend(fontsize=7)
    figure.suptitle("MTRP total path above the exact optimum (cf. thesis Fig. 5.12)")
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def plot_runtime(
    outcomes: Sequence[MethodRun], solve_times: dict[str, float], names: Sequence[str], path: Path
) -> None:
    """Fig. 5.11: run time against T for one robot, the IP included."""
    plt = _pyplot()
    figure, axes = plt.subplots(figsize=(7, 4.2))
    series = {name: [o for o in outcomes if o.method == name and o.robots == 1] for name in names}
    for name, mine in series.items():
        ts = sorted({o.targets for o in mine})
        if ts:
            axes.plot(
                ts,
                [statistics.fmean(o.seconds for o in mine if o.targets == t) for t in ts],
                marker="o",
                label=name,
            )
    ip: dict[int, list[float]] = {}
    for key, seconds in solve_times.items():
        if key.count("-") != 2:
            continue
        r, t, _ = key.split("-")
        if r == "r1":
            ip.setdefault(int(t[1:]), []).append(seconds)
    if ip:
        ts = sorted(ip)
        axes.plot(ts, [statistics.fmean(ip[t]) for t in ts], "k--", marker="s", label="IP (HiGHS)")
    axes.set_yscale("log")
    axes.set_xlabel("targets (one robot)")
    axes.set_ylabel("run time (s)")
    axes.set_title("Run time, single robot (cf. thesis Fig. 5.11)")
    axes.legend(fontsize=7)
    axes.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def plot_allocations(instance: Instance, panels: dict[str, list[list[int]]], path: Path) -> None:
    """Fig. 5.13: the routes of each approach on one instance."""
    plt = _pyplot()
    columns = min(3, len(panels))
    rows = math.ceil(len(panels) / columns)
    figure, axes = plt.subplots(
        rows, columns, figsize=(4.2 * columns, 4.5 * rows + 0.4), squeeze=False
    )
    colours = plt.get_cmap("tab20")
    for panel in list(axes.flat)[len(panels) :]:
        panel.axis("off")
    for panel, (name, routes) in zip(axes.flat, panels.items(), strict=False):
        panel.scatter(*instance.points.T, s=12, c="k", zorder=3)
        for k, (start, route) in enumerate(zip(instance.starts, routes, strict=True)):
            line = [start, *(instance.points[t] for t in route)]
            xs, ys = zip(*line, strict=True)
            panel.plot(xs, ys, "-", color=colours(k % 20), lw=1.4)
            panel.plot(*start, "^", color=colours(k % 20), ms=7)
        panel.set_title(f"{name}\n{path_cost(instance, routes):.1f}", fontsize=9)
        panel.set_xlim(0, 100)
        panel.set_ylim(0, 100)
        panel.set_aspect("equal")
        panel.set_xticks([])
        panel.set_yticks([])
    figure.suptitle(f"Allocations for {instance.key} (cf. thesis Fig. 5.13)")
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def plot_sweep(rows: Sequence[dict[str, Any]], path: Path) -> None:
    """Fig. 5.14: total path against the number of robots, 10 fixed targets."""
    plt = _pyplot()
    figure, axes = plt.subplots(figsize=(7, 4.2))
    names = sorted({k for row in rows for k in row if k not in ("robots",)})
    for name in names:
        axes.plot(
            [row["robots"] for row in rows], [row[name] for row in rows], marker="o", label=name
        )
    axes.set_xlabel("robots")
    axes.set_ylabel("total path (grid units)")
    axes.set_title("10 fixed targets, more robots (cf. thesis Fig. 5.14)")
    axes.legend(fontsize=8)
    axes.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def plot_precautions(rows: Sequence[dict[str, Any]], path: Path) -> None:
    """Fig. 5.15: messages sent and total path, precautions off and on."""
    plt = _pyplot()
    figure, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    robots = [row["robots"] for row in rows]
    for mode in ("NO_PREC", "USE_PREC"):
        left.plot(robots, [row[f"{mode} messages"] for row in rows], marker="o", label=mode)
        right.plot(robots, [row[f"{mode} path"] for row in rows], marker="o", label=mode)
    left.set_ylabel("messages sent")
    right.set_ylabel("total path (grid units)")
    for axes in (left, right):
        axes.set_xlabel("robots")
        axes.grid(alpha=0.3)
        axes.legend()
    figure.suptitle(f"Precautions off and on, link loss {PREC_LOSS} (cf. thesis Fig. 5.15)")
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


# ---- the experiments ----


def decision_times(seed: int, targets: int = 100, robots: int = 10) -> dict[str, dict[str, float]]:
    """What a robot's decisions cost in one headless run of a `robots` x `targets`
    instance, per bid rule (path objective): every call of a planner, as Algorithm 4's
    selection or as the cost of a task (a bid, the cost a copy carries), timed by the
    wall clock, by the CPU time of the calling thread (the machine may be shared), and
    by that CPU time less what the garbage collector spent within the call.

    Returns, per rule, the number of calls and, for each clock (`wall`, `cpu`, `cpu
    outside gc`), their median, mean, 99th percentile and maximum in milliseconds, the
    first call, the largest later call and how many calls took more than 1 ms."""
    instance = generate(robots, targets, 0, seed)
    times: dict[str, dict[str, float]] = {}
    collector = _GcClock()
    for rule in BidRule:
        wall: list[float] = []
        cpu: list[float] = []
        own: list[float] = []

        def timed(
            method: Callable[..., Any],
            wall: list[float] = wall,
            cpu: list[float] = cpu,
            own: list[float] = own,
        ) -> Callable[..., Any]:
            def call(*args: Any) -> Any:
                started, used = time.perf_counter_ns(), time.thread_time_ns()
                collected = collector.spent
                try:
                    return method(*args)
                finally:
                    spent = time.thread_time_ns() - used
                    cpu.append(spent / 1e6)
                    own.append((spent - (collector.spent - collected)) / 1e6)
                    wall.append((time.perf_counter_ns() - started) / 1e6)

            return call

        gc.callbacks.append(collector)
        try:
            with (
                patch.object(RoughPlanner, "__call__", timed(RoughPlanner.__call__)),
                patch.object(RoughPlanner, "cost", timed(RoughPlanner.cost)),
            ):
                headless(rule, Objective.PATH)(instance, seed)
        finally:
            gc.callbacks.remove(collector)
        times[rule.value] = {"calls": len(wall)}
        for clock, samples in (("wall", wall), ("cpu", cpu), (CPU_OUTSIDE_GC, own)):
            ordered = sorted(samples)
            times[rule.value] |= {
                f"{clock} median": statistics.median(samples),
                f"{clock} mean": statistics.fmean(samples),
                f"{clock} p99": ordered[min(len(ordered) - 1, int(0.99 * len(ordered)))],
                f"{clock} max": ordered[-1],
                f"{clock} first": samples[0],
                f"{clock} later max": max(samples[1:], default=0.0),
                f"{clock} over 1 ms": sum(s > 1.0 for s in samples),
            }
    return times


CPU_OUTSIDE_GC = "cpu outside gc"


class _GcClock:
    """The CPU time the garbage collector spends, summed (a `gc.callbacks` entry)."""

    def __init__(self) -> None:
        self.spent = 0
        self._began = 0

    def __call__(self, phase: str, info: dict[str, int]) -> None:
        if phase == "start":
            self._began = time.thread_time_ns()
        else:
            self.spent += time.thread_time_ns() - self._began


def decision_table(decisions: dict[str, dict[str, float]]) -> list[str]:
    """`decision_times` as markdown rows, one per bid rule and clock."""
    rows = [
        "| bid rule | clock | calls | median ms | mean ms | 99th percentile ms | max ms "
        "| first call ms | calls over 1 ms |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for rule, d in decisions.items():
        for clock in ("wall", "cpu", CPU_OUTSIDE_GC):
            rows.append(
                f"| {rule} | {clock} | {d['calls']:.0f} | {d[f'{clock} median']:.3f} | "
                f"{d[f'{clock} mean']:.3f} | {d[f'{clock} p99']:.3f} | "
                f"{d[f'{clock} max']:.3f} | {d[f'{clock} first']:.3f} | "
                f"{d[f'{clock} over 1 ms']:.0f} |"
            )
    return rows


@dataclass
class Plan:
    """What one invocation runs."""

    robots: Sequence[int]
    targets: Sequence[int]
    instances: int
    sweep_robots: Sequence[int]
    sweep_instances: int
    prec_robots: Sequence[int]
    ortools_seconds: float
    sim: int
    names: Sequence[str]
    seed: int
    decision_size: tuple[int, int] = (10, 100)
    """Robots and targets of the run whose decisions are timed."""
    switching: float = SWITCH_MARGIN
    """Task-switching margin of the ", switching" methods."""


def sweep_instance(robots: int, index: int, seed: int) -> Instance:
    """Fig. 5.14's setting: the same 10 targets for every team, robots placed at random."""
    fixed = generate(15, 10, 0, seed).points
    starts = generate(robots, 10, 1000 + index, seed).starts
    return Instance(robots, 10, index, starts, fixed, family="sweep")


def run_all(
    plan: Plan,
    cache: OptimumCache,
    progress: bool,
    replay: list[MethodRun] | None = None,
    save: Callable[[list[MethodRun]], None] | None = None,
) -> dict[str, Any]:
    """Run every experiment of `plan`, or take the outcomes of `replay` (an earlier
    run's --json) instead of running the methods; optima come from `cache`. `save` is
    called with the outcomes so far after each run."""
    solvers = methods(plan.ortools_seconds, plan.switching)
    grid = [
        generate(r, t, i, plan.seed)
        for r in plan.robots
        for t in plan.targets
        for i in range(plan.instances)
    ]
    sweep = [
        sweep_instance(r, i, plan.seed)
        for r in plan.sweep_robots
        for i in range(plan.sweep_instances)
    ]
    prec = [s for s in sweep if s.robots in plan.prec_robots]
    jobs: list[tuple[Instance, str, Solver]] = [
        (instance, name, solvers[name]) for instance in grid for name in plan.names
    ]
    sweep_methods = {n: solvers[n] for n in ("DEMiR-CF CC", "DEMiR-CF insertion")}
    jobs += [(instance, name, solve) for instance in sweep for name, solve in sweep_methods.items()]
    lossy = LinkModel(loss=PREC_LOSS)
    for mode, timing in (("NO_PREC", NO_PREC), ("USE_PREC", USE_PREC)):
        solve = headless(BidRule.CC, Objective.PATH, timing, lossy, until_agreed=False)
        jobs += [(instance, f"{mode} CC", solve) for instance in prec]
    if plan.sim:
        cells = {(i.robots, i.targets) for i in grid if i.robots * i.targets <= SIM_CELL_SIZE}
        jobs += [
            (generate(r, t, i, plan.seed), name, solve)
            for r, t in sorted(cells)
            for i in range(min(plan.sim, plan.instances))
            for name, solve in SIM_METHODS.items()
        ]
    every = grid + sweep
    optima: dict[str, float] = {}
    solve_times: dict[str, float] = {}
    bar = tqdm(total=len(every) + len(jobs), disable=not progress, unit="run", desc="mtrp")
    for instance in every:
        bar.set_postfix_str(f"optimum {instance.key}")
        found = cache.get(instance)
        optima[instance.key] = found.value
        solve_times[instance.key] = found.seconds
        bar.update()
    if replay is not None:
        jobs = []
    outcomes = list(replay or [])
    for instance, name, solve in jobs:
        bar.set_postfix_str(f"{name} {instance.key}")
        outcomes.append(measure(instance, name, solve, plan.seed))
        if save is not None:
            save(outcomes)
        bar.update()
    bar.close()
    return {
        "grid": grid,
        "sweep": sweep,
        "optima": optima,
        "solve_times": solve_times,
        "outcomes": outcomes,
    }


def sweep_rows(result: dict[str, Any], plan: Plan) -> list[dict[str, Any]]:
    """Fig. 5.14: mean total path per team size, the optimum and two bid rules."""
    rows = []
    for r in plan.sweep_robots:
        keys = [s.key for s in result["sweep"] if s.robots == r]
        row: dict[str, Any] = {
            "robots": r,
            "optimum": statistics.fmean(result["optima"][k] for k in keys),
        }
        for name in ("DEMiR-CF CC", "DEMiR-CF insertion"):
            mine = [o.path for o in result["outcomes"] if o.method == name and o.key in keys]
            row[name] = statistics.fmean(mine)
        rows.append(row)
    return rows


def prec_rows(result: dict[str, Any], plan: Plan) -> list[dict[str, Any]]:
    """Fig. 5.15: mean messages and total path, precautions off and on."""
    rows = []
    for r in plan.prec_robots:
        row: dict[str, Any] = {"robots": r}
        for mode in ("NO_PREC", "USE_PREC"):
            mine = [o for o in result["outcomes"] if o.method == f"{mode} CC" and o.robots == r]
            row[f"{mode} messages"] = statistics.fmean(o.messages for o in mine)
            row[f"{mode} path"] = statistics.fmean(o.path for o in mine)
            row[f"{mode} ok"] = sum(o.ok for o in mine)
            row["runs"] = len(mine)
        rows.append(row)
    return rows


def report(result: dict[str, Any], plan: Plan, out: Path, command: str) -> str:
    """Write the markdown and the plots; return the markdown."""
    out.mkdir(parents=True, exist_ok=True)
    optima: dict[str, float] = result["optima"]
    grid_keys = {i.key for i in result["grid"]}
    on_grid = [o for o in result["outcomes"] if o.key in grid_keys]
    path_names = [n for n in plan.names if n not in TIME_METHODS]
    if plan.sim:
        path_names += list(SIM_METHODS)
    spans = {o.key: o.makespan for o in on_grid if o.method == "OR-Tools min-makespan"}
    sweep = sweep_rows(result, plan)
    prec = prec_rows(result, plan)
    robots, targets = plan.decision_size
    if "decisions" not in result:
        result["decisions"] = decision_times(plan.seed, targets, robots)
        result["measured"] = measured_here()
    big = write_plots(result, plan, out, on_grid, path_names, sweep, prec)
    lines = [
        *intro_section(plan, command),
        *summary_section(on_grid, optima, plan, spans),
        *(box2d_section(on_grid, optima) if plan.sim else []),
        *path_section(on_grid, optima, plan, path_names),
        *time_section(on_grid, plan, spans),
        *runtime_section(on_grid, result["solve_times"], plan),
        *sweep_section(sweep, plan),
        *prec_section(prec),
        *decisions_section(result["decisions"], plan, result["measured"]),
        *plots_section(big),
    ]
    text = "\n".join(lines) + "\n"
    (out / "mtrp.md").write_text(text, encoding="utf-8")
    return text


def write_plots(
    result: dict[str, Any],
    plan: Plan,
    out: Path,
    on_grid: Sequence[MethodRun],
    path_names: Sequence[str],
    sweep: Sequence[dict[str, Any]],
    prec: Sequence[dict[str, Any]],
) -> Instance:
    """Fig. 5.11-5.15 as PNGs in `out`; return the instance Fig. 5.13 pictures (the
    grid's largest)."""
    big = max(result["grid"], key=lambda i: (i.robots * i.targets, i.targets, -i.index))
    panels = {"optimum": cache_routes(result, big)}
    for name in ("PRIM-SD", "SSI", "OR-Tools", "DEMiR-CF CC", "DEMiR-CF insertion"):
        found = next((o for o in result["outcomes"] if o.method == name and o.key == big.key), None)
        if found is not None:
            panels[name] = found.routes
    optima = result["optima"]
    plot_grid(on_grid, optima, plan.robots, plan.targets, path_names, out / "mtrp_fig5_12.png")
    plot_runtime(on_grid, result["solve_times"], plan.names, out / "mtrp_fig5_11.png")
    plot_allocations(big, panels, out / "mtrp_fig5_13.png")
    plot_sweep(sweep, out / "mtrp_fig5_14.png")
    plot_precautions(prec, out / "mtrp_fig5_15.png")
    return big


def intro_section(plan: Plan, command: str) -> list[str]:
    """The title and how the run was made: command, instances, methods' settings."""
    return [
        "# MTRP against exact optima (thesis §5.5.2, Fig. 5.11-5.15)",
        "",
        f"Reproduce with `{command}`. Instances: {plan.instances} per (R, T) cell on a "
        f"100 x 100 grid, seed {plan.seed}; optima by HiGHS with subtour cuts (all proven). "
        f"OR-Tools: guided local search for {plan.ortools_seconds:g} s. DEMiR-CF: headless "
        f"run_team, robot speed {SPEED:g}, reliable link unless said otherwise. Every "
        "DEMiR-CF robot keeps its team plan between decisions (insertion rule) and answers "
        "auctions by Algorithm 5 (path) or 6 (time): it cancels its own auction or "
        "execution for a cheaper announced target. For the time objective a route counts "
        "from the length its robot has driven (the stand-in's odometry), so that the plan "
        "evens out whole routes, which is what the longest route measures. The "
        '", switching" methods add task switching (§4.4): a free robot takes over a target '
        "another robot drives to when its cost is below the holder's by "
        f"{plan.switching:g} of the holder's.",
        "",
    ]


def summary_section(
    on_grid: Sequence[MethodRun], optima: dict[str, float], plan: Plan, spans: dict[str, float]
) -> list[str]:
    """## Summary: one line per method, and the cells DEMiR-CF insertion does not win."""
    names = [*plan.names, *(SIM_METHODS if plan.sim else [])]
    lines = [
        "## Summary",
        "",
        *summary_table(on_grid, optima, names, spans),
        "",
        "Longest route: the largest single-robot path, compared per instance with OR-Tools' "
        "min-makespan solution (positive: longer).",
        "",
    ]
    if {"DEMiR-CF insertion", "SSI", "PRIM-SD"} <= set(plan.names):
        lost = cell_wins(on_grid, optima, "DEMiR-CF insertion", ("SSI", "PRIM-SD"))
        lines += [
            "Cells where DEMiR-CF insertion is not below both SSI and PRIM-SD: "
            + ("none." if not lost else "; ".join(lost)),
            "",
        ]
    return lines


def box2d_section(on_grid: Sequence[MethodRun], optima: dict[str, float]) -> list[str]:
    """The Box2D runs (--sim) beside their headless twins on the same instances."""
    lines = [
        "Box2D: the grid scaled into a 5 m x 5 m world; a target counts as visited "
        "within the controller's reach of it, so a Box2D path can be shorter than the "
        "optimum between the target points. Longest routes are not reported for Box2D "
        "(the simulator's summary does not keep the visiting order). Both Box2D rows "
        "plan by the same bid rule as their headless twins (`demircf.runtime.rough`); before, "
        "Box2D CC ran the simulator's default agent, DPTSS priority selection of the "
        "nearest target without Eq. 5.1's rough schedules, another algorithm.",
        "",
        "| Box2D method | runs | Box2D % above optimum | headless, same instances |",
        "|---|---|---|---|",
    ]
    for name, twin in (("Box2D CC", "DEMiR-CF CC"), ("Box2D insertion", "DEMiR-CF insertion")):
        sim = [o for o in on_grid if o.method == name]
        keys = {o.key for o in sim}
        same = [o for o in on_grid if o.method == twin and o.key in keys]
        if sim and same:
            lines.append(
                f"| {name} | {len(sim)} | "
                f"{statistics.fmean(above(o.path, optima[o.key]) for o in sim):.2f} | "
                f"{statistics.fmean(above(o.path, optima[o.key]) for o in same):.2f} |"
            )
    lines.append("")
    return lines


def path_section(
    on_grid: Sequence[MethodRun], optima: dict[str, float], plan: Plan, path_names: list[str]
) -> list[str]:
    """Fig. 5.12: % above the optimum per cell, one table per path-objective method."""
    return [
        "## Fig. 5.12: % above the optimum, mean ± std per cell (path objective)",
        "",
        *grid_tables(on_grid, optima, plan.robots, plan.targets, path_names),
    ]


def time_section(on_grid: Sequence[MethodRun], plan: Plan, spans: dict[str, float]) -> list[str]:
    """The time objective: each method's longest route against OR-Tools min-makespan."""
    lines = ["## Time objective: longest route, % above OR-Tools min-makespan per cell", ""]
    for name in TIME_METHODS:
        if name not in plan.names or name == "OR-Tools min-makespan":
            continue
        lines += [
            f"#### {name}",
            "",
            "| R \\ T | " + " | ".join(map(str, plan.targets)) + " |",
            "|---|" + "---|" * len(plan.targets),
        ]
        for r in plan.robots:
            cells = []
            for t in plan.targets:
                values = [
                    above(o.makespan, spans[o.key])
                    for o in on_grid
                    if o.method == name and (o.robots, o.targets) == (r, t) and o.key in spans
                ]
                cells.append(_mean_std(values))
            lines.append(f"| {r} | " + " | ".join(cells) + " |")
        lines.append("")
    return lines


def runtime_section(
    on_grid: Sequence[MethodRun], solve_times: dict[str, float], plan: Plan
) -> list[str]:
    """Fig. 5.11: mean run time per target count with one robot, the IP's first."""
    lines = [
        "## Fig. 5.11: mean run time (s), one robot",
        "",
        "| method | " + " | ".join(f"T={t}" for t in plan.targets) + " |",
        "|---|" + "---|" * len(plan.targets),
    ]
    ip_row = []
    for t in plan.targets:
        times = [v for k, v in solve_times.items() if k.startswith(f"r1-t{t}-")]
        ip_row.append(f"{statistics.fmean(times):.3f}" if times else "-")
    lines.append("| IP (HiGHS) | " + " | ".join(ip_row) + " |")
    for name in plan.names:
        cells = []
        for t in plan.targets:
            times = [
                o.seconds for o in on_grid if o.method == name and (o.robots, o.targets) == (1, t)
            ]
            cells.append(f"{statistics.fmean(times):.3f}" if times else "-")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines.append("")
    return lines


def sweep_section(sweep: Sequence[dict[str, Any]], plan: Plan) -> list[str]:
    """Fig. 5.14: 10 fixed targets, more robots."""
    lines = [
        f"## Fig. 5.14: 10 fixed targets, more robots ({plan.sweep_instances} placements each)",
        "",
        "| robots | optimum | DEMiR-CF CC | DEMiR-CF insertion |",
        "|---|---|---|---|",
    ]
    for row in sweep:
        lines.append(
            f"| {row['robots']} | {row['optimum']:.1f} | {row['DEMiR-CF CC']:.1f} | "
            f"{row['DEMiR-CF insertion']:.1f} |"
        )
    lines.append("")
    return lines


def prec_section(prec: Sequence[dict[str, Any]]) -> list[str]:
    """Fig. 5.15: precautions off and on over a lossy link."""
    lines = [
        f"## Fig. 5.15: precautions off and on (CC, link loss {PREC_LOSS})",
        "",
        "NO_PREC: Table 4.5's timers and §4.8.2's periodic messages (heartbeats, "
        "ACHIEVED re-broadcasts, beacons) off; the FSM rows, warnings included, stay, as "
        "the spec has them. A run ends when every target is visited, or at 20000 s; "
        "'finished' counts the runs that visited every target. Messages are copies sent.",
        "",
        "| robots | runs | NO_PREC messages | USE_PREC messages | NO_PREC path | USE_PREC path "
        "| NO_PREC finished | USE_PREC finished |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row in prec:
        lines.append(
            f"| {row['robots']} | {row['runs']} | {row['NO_PREC messages']:.0f} | "
            f"{row['USE_PREC messages']:.0f} | {row['NO_PREC path']:.1f} | "
            f"{row['USE_PREC path']:.1f} | "
            f"{row['NO_PREC ok']} | {row['USE_PREC ok']} |"
        )
    lines.append("")
    return lines


def decisions_section(
    decisions: dict[str, dict[str, float]], plan: Plan, measured: dict[str, str]
) -> list[str]:
    """The planner calls of one run, timed (Algorithms 3-4, bids), with the commit and
    machine of the timing (a clock's figures are measured once, not replayed)."""
    robots, targets = plan.decision_size
    return [
        f"## Decisions at {targets} targets, {robots} robots (Algorithms 3-4, bids)",
        "",
        f"Every call of a robot's planner in one headless run of r{robots}-t{targets}-0 "
        "(path objective), timed: Algorithm 4's selection, or the cost of a task (a bid, or "
        "the cost a copy carries); first: the first call of the run. Under the insertion "
        "rule a robot keeps its team plan between calls; each call folds in what changed "
        "and does a bounded slice of the work the plan owes (SSI, 2-opt/Or-opt, moves "
        "between routes, kicks: `demircf.planning.anytime`), then answers with the best "
        "plan known. Measured once, at commit "
        f"{measured['commit']} on a machine of {measured['machine']} (`--decisions-json` "
        "keeps the timings, and `--replay` reads them back).",
        "",
        *decision_table(decisions),
        "",
        "The machine is shared: wall-clock figures include the process being descheduled; "
        "CPU figures (the calling thread's CPU time) do not, but include the garbage "
        "collections that fell into a call; the last clock leaves those out.",
        "",
    ]


def plots_section(big: Instance) -> list[str]:
    """Links to the PNGs."""
    lines = ["## Plots", ""]
    for name, what in (
        ("mtrp_fig5_12.png", "Fig. 5.12"),
        ("mtrp_fig5_11.png", "Fig. 5.11"),
        ("mtrp_fig5_13.png", f"Fig. 5.13 ({big.key})"),
        ("mtrp_fig5_14.png", "Fig. 5.14"),
        ("mtrp_fig5_15.png", "Fig. 5.15"),
    ):
        lines.append(f"![{what}]({name})")
    return lines


def records(outcomes: Sequence[MethodRun], optimum: Callable[[str], float]) -> list[dict[str, Any]]:
    """The outcomes as JSON records, with the optimum and the % above it."""
    return [
        {**asdict(o), "optimum": optimum(o.key), "above_optimum": above(o.path, optimum(o.key))}
        for o in outcomes
    ]


def cache_routes(result: dict[str, Any], instance: Instance) -> list[list[int]]:
    """The optimal routes of `instance` (from the cache the run filled)."""
    return result["cache"].get(instance).routes


def build_parser() -> argparse.ArgumentParser:
    """Command-line options."""
    parser = argparse.ArgumentParser(
        description="MTRP experiments of thesis §5.5.2 (Fig. 5.11-5.15) against exact optima.",
        epilog="Exit status 1 if a run (NO_PREC ones aside) did not visit every target once "
        "and, headless, end with every robot knowing it; 2 on bad input.",
    )
    parser.add_argument(
        "--quick",
        action="store_true",
        help="a small run for tests: R in {1, 3}, T in {10, 20}, 2 instances",
    )
    add_experiment_options(parser)
    add_output_options(parser)
    return parser


def add_experiment_options(parser: argparse.ArgumentParser) -> None:
    """The options of what runs: instances, team sizes, methods and their settings."""
    parser.add_argument(
        "--instances", type=positive_int, default=10, help="instances per (R, T) cell (default 10)"
    )
    parser.add_argument(
        "--robots", type=positive_int, nargs="+", help=f"team sizes (default {ROBOTS})"
    )
    parser.add_argument(
        "--targets", type=positive_int, nargs="+", help=f"target counts (default {TARGETS})"
    )
    parser.add_argument("--seed", type=int, default=0, help="instance and run seed (default 0)")
    parser.add_argument(
        "--methods",
        nargs="+",
        metavar="M",
        help="methods to run (default all): " + ", ".join(methods(1.0)),
    )
    parser.add_argument(
        "--task-switching",
        type=float,
        default=SWITCH_MARGIN,
        metavar="M",
        help="task-switching margin of the ', switching' methods, in [0, 1) "
        f"(default {SWITCH_MARGIN}; §4.4)",
    )
    parser.add_argument(
        "--ortools-seconds",
        type=float,
        default=2.0,
        help="OR-Tools time limit per instance (default 2)",
    )
    parser.add_argument(
        "--sweep-instances",
        type=positive_int,
        default=None,
        help="robot placements per team size in Fig. 5.14/5.15 (default --instances)",
    )
    parser.add_argument(
        "--sim",
        type=int,
        default=0,
        metavar="N",
        help="also run N instances per cell of at most "
        f"{SIM_CELL_SIZE} robots x targets through the Box2D simulator",
    )


def add_output_options(parser: argparse.ArgumentParser) -> None:
    """The options of where results go, and of the runs that only time or replay."""
    parser.add_argument(
        "--cache",
        type=Path,
        default=None,
        help="JSON file of optima (default OUT/mtrp_optima.json)",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=None,
        help="folder for mtrp.md and the PNGs (default docs/results, out/mtrp-quick with --quick)",
    )
    parser.add_argument(
        "--json", type=Path, metavar="FILE", help="also write every outcome as JSON"
    )
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument(
        "--decisions",
        action="store_true",
        help="only time every planner call of one run per bid rule (the first of --robots "
        "and --targets, default 10 x 100) and print that table; writes no file",
    )
    parser.add_argument(
        "--replay",
        type=Path,
        metavar="FILE",
        help="rebuild the report from an earlier run's --json (same other options) "
        "without running the methods again",
    )
    parser.add_argument(
        "--decisions-json",
        type=Path,
        metavar="FILE",
        help="the timed decisions: written with the commit and machine after timing them; "
        "with --replay, read from FILE instead of timing again",
    )
    parser.add_argument(
        "--render-to",
        type=Path,
        metavar="DIR",
        help="with --replay: write mtrp.md and the PNGs to DIR instead of --out (left out "
        "of the report's command, so the report reads as the stored run's)",
    )


class BenchInputError(Exception):
    """An option or input file the bench cannot use (exit status 2)."""


def chosen_methods(args: argparse.Namespace) -> list[str]:
    """The --methods to run (all by default); each must be known, the margin in [0, 1)."""
    if not 0.0 <= args.task_switching < 1.0:
        raise BenchInputError("--task-switching must be in [0, 1)")
    known = methods(args.ortools_seconds, args.task_switching)
    names = list(args.methods or known)
    unknown = [n for n in names if n not in known]
    if unknown:
        raise BenchInputError(f"unknown method(s) {unknown}; choose from {list(known)}")
    return names


def print_decisions(args: argparse.Namespace) -> None:
    """--decisions: time every planner call of one run and print the table."""
    robots, targets = (args.robots or [10])[0], (args.targets or [100])[0]
    print(f"Decisions of r{robots}-t{targets}-0, seed {args.seed}, path objective\n")
    decisions = decision_times(args.seed, targets, robots)
    print("\n".join(decision_table(decisions)))
    if args.decisions_json:
        plan = replace(plan_of(args, []), decision_size=(robots, targets))
        save_decisions(args.decisions_json, plan, decisions)


def plan_of(args: argparse.Namespace, names: list[str]) -> Plan:
    """What the options ask to run; --quick shrinks the defaults."""
    quick = args.quick
    instances = 2 if quick and args.instances == 10 else args.instances
    return Plan(
        robots=args.robots or ((1, 3) if quick else ROBOTS),
        targets=args.targets or ((10, 20) if quick else TARGETS),
        instances=instances,
        sweep_robots=(1, 3, 5) if quick else SWEEP_ROBOTS,
        sweep_instances=args.sweep_instances or (1 if quick else instances),
        prec_robots=(3, 5) if quick else PREC_ROBOTS,
        ortools_seconds=min(args.ortools_seconds, 0.3) if quick else args.ortools_seconds,
        sim=args.sim,
        names=names,
        seed=args.seed,
        decision_size=(3, 20) if quick else (10, 100),
        switching=args.task_switching,
    )


def load_cache(path: Path, seed: int) -> OptimumCache:
    """The optima cache at `path`."""
    try:
        return OptimumCache(path, seed)
    except (ValueError, KeyError, json.JSONDecodeError) as err:
        raise BenchInputError(str(err)) from None


def load_replay(path: Path) -> list[MethodRun]:
    """The method runs of an earlier run's --json file."""
    try:
        stored = json.loads(path.read_text(encoding="utf-8"))
        fields = MethodRun.__dataclass_fields__
        return [MethodRun(**{k: v for k, v in r.items() if k in fields}) for r in stored]
    except (OSError, ValueError, TypeError) as err:
        raise BenchInputError(f"{path}: not a --json file of this bench: {err}") from None


def save_records(path: Path, optimum: Callable[[str], float], runs: list[MethodRun]) -> None:
    """Write the runs so far as --json records."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(records(runs, optimum)) + "\n", encoding="utf-8")


def reproduce_command(argv: Sequence[str] | None) -> str:
    """The command that reproduces this run, --replay and --render-to left out."""
    given = list(argv if argv is not None else sys.argv[1:])
    for option in ("--replay", "--render-to"):
        if option in given:
            at = given.index(option)
            del given[at : at + 2]
    return ("python bench/mtrp.py " + shlex.join(given)).strip()


def measured_here() -> dict[str, str]:
    """The commit and the kind of machine a timing is made on (no host name, no path)."""
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"],
            cwd=Path(__file__).resolve().parent,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        commit = "unknown"
    machine = f"{os.cpu_count()} cores, {platform.machine()}, Python {platform.python_version()}"
    return {"commit": commit, "machine": machine}


def load_decisions(path: Path, plan: Plan) -> dict[str, Any]:
    """A --decisions-json file: the timings, their commit and machine, for `plan`'s run."""
    try:
        stored = json.loads(path.read_text(encoding="utf-8"))
        size = (stored["robots"], stored["targets"])
        decisions, seed = stored["decisions"], stored["seed"]
        stored["commit"], stored["machine"]
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise BenchInputError(f"{path}: not a --decisions-json file of this bench: {err}") from None
    if size != plan.decision_size or seed != plan.seed:
        raise BenchInputError(
            f"{path}: timed r{size[0]}-t{size[1]} seed {seed}, the report times "
            f"r{plan.decision_size[0]}-t{plan.decision_size[1]} seed {plan.seed}"
        )
    if not isinstance(decisions, dict):
        raise BenchInputError(f"{path}: decisions is not an object")
    return stored


def save_decisions(path: Path, plan: Plan, decisions: dict[str, dict[str, float]]) -> None:
    """Write the timed decisions with the commit and machine they were timed on."""
    robots, targets = plan.decision_size
    record = {"robots": robots, "targets": targets, "seed": plan.seed, **measured_here()}
    record["decisions"] = decisions
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(record, indent=1, sort_keys=True) + "\n", encoding="utf-8")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the experiments, print the markdown, write the files."""
    args = build_parser().parse_args(argv)
    try:
        names = chosen_methods(args)
        if args.decisions:
            print_decisions(args)
            return 0
        plan = plan_of(args, names)
        out = args.out or (Path("out/mtrp-quick") if args.quick else RESULTS)
        cache = load_cache(args.cache or out / "mtrp_optima.json", args.seed)
        if args.render_to and not args.replay:
            raise BenchInputError("--render-to needs --replay")
        replay = load_replay(args.replay) if args.replay else None
        stored = (
            load_decisions(args.decisions_json, plan)
            if args.replay and args.decisions_json
            else None
        )
    except BenchInputError as err:
        print(f"bench/mtrp.py: {err}", file=sys.stderr)
        return 2
    save = partial(save_records, args.json, cache.value) if args.json and not replay else None
    result = run_all(plan, cache, not args.no_progress, replay, save)
    result["cache"] = cache
    if stored is not None:
        result["decisions"], result["measured"] = stored["decisions"], stored
    print(report(result, plan, args.render_to or out, reproduce_command(argv)), end="")
    if save is not None:
        save(result["outcomes"])
    if args.decisions_json and stored is None:
        save_decisions(args.decisions_json, plan, result["decisions"])
    # NO_PREC runs that never visit every target are a finding of Fig. 5.15, not a failure.
    failed = [o for o in result["outcomes"] if not o.ok and not o.method.startswith("NO_PREC")]
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
