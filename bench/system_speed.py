"""Whole-system speed: agents, radio and Box2D on MTRP missions of 10, 25 and 50 robots.

`bench/sim_speed.py` times the physics alone. Here each team runs a whole MTRP mission
(`bench.mtrp_instances.generate`: R robots, 5R targets, scaled into the 5 m x 5 m world
of `bench.mtrp_sim`, 70 mm robots, the thesis's 9600-baud radio with 1 KiB buffers)
through `sim.runner`: the unchanged agents deciding, the radio carrying every copy, the
controllers and the physics. Reported per team size, each in a fresh process:

* simulated seconds per wall second and per CPU second of the process, over the run (to
  completion or `--sim-seconds`; on a shared machine the CPU figure is the one to read);
* copies sent per achieved task;
* decision time: the wall time of each agent's step (`RobotAgent.tick`: perception,
  timers, selection, planning) and of each anytime-plan slice between decisions
  (`RoughPlanner.think`), median and 99th percentile in milliseconds;
* peak memory (the process's maximum resident set);
* with `--profile`, the functions that take the most time, by cProfile.

    python bench/system_speed.py [--robots 10 25 50] [--bid insertion] [--sim-seconds S]
                                 [--seed S] [--profile N] [--json FILE]
"""

from __future__ import annotations

import argparse
import cProfile
import io
import json
import multiprocessing
import platform
import pstats
import resource
import statistics
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

from bench.mtrp_instances import generate
from bench.mtrp_sim import scenario
from bench.options import positive_int
from demircf.mission.model import BidRule
from demircf.runtime.agent import RobotAgent
from demircf.runtime.rough import RoughPlanner
from sim.runner import Run

ROBOTS = (10, 25, 50)
TARGETS_PER_ROBOT = 5
AIM = 20.0
"""Simulated seconds per wall second aimed at for 50 robots (issue 29)."""


@dataclass(frozen=True)
class SystemSpeed:
    """One team's run."""

    robots: int
    targets: int
    bid: str
    completed: bool
    achieved: int
    sim_s: float
    wall_s: float
    cpu_s: float
    speedup: float
    cpu_speedup: float
    copies: int
    copies_per_task: float
    decision_median_ms: float
    decision_p99_ms: float
    think_median_ms: float
    think_p99_ms: float
    peak_rss_mb: float
    profile: str = ""


def _percentile(values: Sequence[float], q: float) -> float:
    if not values:
        return 0.0
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))]


def _timed(record: list[float], method: Callable[..., Any]) -> Callable[..., Any]:
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        started = time.perf_counter()
        try:
            return method(*args, **kwargs)
        finally:
            record.append(time.perf_counter() - started)

    return wrapper


def measure(robots: int, bid: str, sim_seconds: float, seed: int, profile: int) -> SystemSpeed:
    """Run one team in this process and measure it."""
    instance = generate(robots, TARGETS_PER_ROBOT * robots, 0, seed)
    world = replace(scenario(instance, BidRule(bid)), time_limit=sim_seconds)
    decisions: list[float] = []
    thinks: list[float] = []
    RobotAgent.tick = _timed(decisions, RobotAgent.tick)  # type: ignore[method-assign]
    RoughPlanner.think = _timed(thinks, RoughPlanner.think)  # type: ignore[method-assign]
    run = Run(world, seed)
    profiler = cProfile.Profile() if profile else None
    started, cpu_started = time.perf_counter(), time.process_time()
    if profiler is not None:
        profiler.enable()
    result = run.run()
    if profiler is not None:
        profiler.disable()
    wall = time.perf_counter() - started
    cpu = time.process_time() - cpu_started
    summary = result.summary
    text = ""
    if profiler is not None:
        stream = io.StringIO()
        pstats.Stats(profiler, stream=stream).sort_stats("tottime").print_stats(profile)
        text = stream.getvalue()
    achieved = int(summary["tasks_achieved"])
    copies = int(summary["copies"]["sent"])
    sim = float(summary["sim_time_s"])
    return SystemSpeed(
        robots=robots,
        targets=instance.targets,
        bid=bid,
        completed=bool(summary["completed"]),
        achieved=achieved,
        sim_s=sim,
        wall_s=wall,
        cpu_s=cpu,
        speedup=sim / wall if wall > 0 else 0.0,
        cpu_speedup=sim / cpu if cpu > 0 else 0.0,
        copies=copies,
        copies_per_task=copies / achieved if achieved else float("nan"),
        decision_median_ms=1000 * statistics.median(decisions) if decisions else 0.0,
        decision_p99_ms=1000 * _percentile(decisions, 0.99),
        think_median_ms=1000 * statistics.median(thinks) if thinks else 0.0,
        think_p99_ms=1000 * _percentile(thinks, 0.99),
        peak_rss_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        profile=text,
    )


def _child(args: tuple[int, str, float, int, int]) -> dict[str, Any]:
    return asdict(measure(*args))


def render(rows: Sequence[SystemSpeed]) -> str:
    """The README table."""
    lines = [
        "| robots | targets | bid | completed | achieved | sim s | wall s | CPU s "
        "| sim s per wall s | sim s per CPU s "
        "| copies per task | decision median / p99 ms | plan slice median / p99 ms | peak MB |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r.robots} | {r.targets} | {r.bid} | {r.completed} | {r.achieved} "
            f"| {r.sim_s:.0f} | {r.wall_s:.1f} | {r.cpu_s:.1f} | {r.speedup:.1f} "
            f"| {r.cpu_speedup:.1f} | {r.copies_per_task:.1f} "
            f"| {r.decision_median_ms:.2f} / {r.decision_p99_ms:.1f} "
            f"| {r.think_median_ms:.2f} / {r.think_p99_ms:.1f} | {r.peak_rss_mb:.0f} |"
        )
    return "\n".join(lines)


def build_parser() -> argparse.ArgumentParser:
    """The command line."""
    parser = argparse.ArgumentParser(
        description="Whole-system speed (agents, radio, Box2D) on MTRP missions.",
        epilog=f"Aim: {AIM:g} simulated seconds per wall second for 50 robots.",
    )
    parser.add_argument(
        "--robots", type=positive_int, nargs="+", default=list(ROBOTS), help="team sizes"
    )
    parser.add_argument(
        "--bid",
        choices=[rule.value for rule in BidRule],
        default=BidRule.INSERTION.value,
        help="bid rule (default insertion, the default of such missions)",
    )
    parser.add_argument(
        "--sim-seconds",
        type=float,
        default=600.0,
        help="simulated seconds a run may take (default 600; the run stops on completion)",
    )
    parser.add_argument("--seed", type=int, default=0, help="instance and run seed (default 0)")
    parser.add_argument(
        "--profile",
        type=int,
        default=0,
        metavar="N",
        help="print the N functions with the most own time of each run (cProfile)",
    )
    parser.add_argument("--json", type=Path, metavar="FILE", help="also write the rows as JSON")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run every team size in its own process; print the table."""
    args = build_parser().parse_args(argv)
    if args.sim_seconds <= 0 or args.profile < 0:
        print("bench/system_speed.py: --sim-seconds must be > 0, --profile >= 0", file=sys.stderr)
        return 2
    context = multiprocessing.get_context("spawn")
    rows: list[SystemSpeed] = []
    for robots in args.robots:
        with context.Pool(1) as pool:
            data = pool.map(_child, [(robots, args.bid, args.sim_seconds, args.seed, args.profile)])
        row = SystemSpeed(**data[0])
        rows.append(row)
        print(render([row]).splitlines()[-1], flush=True)
        if row.profile:
            print(row.profile, flush=True)
    print(f"\n{platform.processor() or platform.machine()}, Python {platform.python_version()}")
    print(render(rows))
    if args.json:
        args.json.write_text(json.dumps([asdict(r) for r in rows], indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
