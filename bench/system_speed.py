"""Whole-system speed: agents, radio and Box2D on MTRP missions of 10, 25 and 50 robots.

`bench/sim_speed.py` times the physics alone. Here each team runs a whole MTRP mission
(`bench.mtrp_instances.generate`: R robots, 5R targets, scaled into the 5 m x 5 m world
of `bench.mtrp_sim`, 70 mm robots, the thesis's 9600-baud radio with 1 KiB buffers)
through `sim.runner`: the unchanged agents deciding, the radio carrying every copy, the
controllers and the physics. Reported per team size, each in a fresh process:

* simulated seconds per wall second and per CPU second of the process, over the run (to
  completion or `--sim-seconds`; on a shared machine the CPU figure is the one to read);
* copies sent per achieved task;
* decision time: the CPU time of each agent's step (`RobotAgent.tick`: perception,
  timers, selection, planning) and of each anytime-plan slice between decisions
  (`RoughPlanner.think`), median and 99th percentile in milliseconds;
* peak memory (the process's maximum resident set);
* where the CPU time goes, timed around each part (`PARTS`): the agents handling copies
  (`RobotAgent.receive`), their ticks, the planners' slices between decisions, the
  radio, the controllers and the physics, and the runner's own work (the rest);
* what the copies alone bound it to: the copies the agents handle per simulated second
  times the mean CPU time to handle one is the CPU time a simulated second needs even
  if nothing else took any (`copy_bound`, simulated seconds per CPU second);
* with `--profile`, the functions that take the most time, by cProfile.

    python bench/system_speed.py [--robots 10 25 50] [--bid insertion] [--sim-seconds S]
                                 [--seed S] [--profile N] [--json FILE] [--markdown FILE]
    python bench/system_speed.py --replay FILE [--markdown FILE]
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
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

from bench.mtrp_instances import generate
from bench.mtrp_sim import scenario
from bench.options import positive_int
from demircf.mission.model import BidRule
from demircf.runtime.agent import RobotAgent
from demircf.runtime.rough import RoughPlanner
from sim import runner as sim_runner
from sim.radio import Radio
from sim.runner import Run
from sim.world import World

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
    handled: int = 0
    """Copies the agents handled (`RobotAgent.receive` calls)."""
    handled_per_sim_s: float = 0.0
    receive_mean_us: float = 0.0
    copy_bound: float = 0.0
    """Simulated seconds per wall second the copies alone allow: 1 / (copies handled
    per simulated second x mean wall time to handle one)."""
    sim_limit: float = 0.0
    """The `--sim-seconds` the run had."""
    seed: int = 0
    shares: dict[str, float] = field(default_factory=dict)
    """Share of the run's wall time per part (`PARTS`, then "runner" for the rest)."""
    profile: str = ""


def _percentile(values: Sequence[float], q: float) -> float:
    if not values:
        return 0.0
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))]


def _timed(record: list[float], method: Callable[..., Any]) -> Callable[..., Any]:
    """`method`, appending the CPU time of each call to `record` (on a shared machine
    the wall time of a call counts the other processes' turns too)."""
    clock = time.process_time

    def wrapper(*args: Any, **kwargs: Any) -> Any:
        started = clock()
        try:
            return method(*args, **kwargs)
        finally:
            record.append(clock() - started)

    return wrapper


PARTS = ("receive", "tick", "think", "radio", "controllers", "physics")
"""The parts of a run timed apart, in the order of the shares."""


def _instrument() -> dict[str, list[float]]:
    """Wrap the parts of `PARTS` with timers (in this process only: each team size runs
    in a fresh one). The controllers' time is `step_controllers` less the physics."""
    times: dict[str, list[float]] = {part: [] for part in PARTS}
    times["steps"] = []
    RobotAgent.receive = _timed(times["receive"], RobotAgent.receive)  # type: ignore[method-assign]
    RobotAgent.tick = _timed(times["tick"], RobotAgent.tick)  # type: ignore[method-assign]
    RoughPlanner.think = _timed(times["think"], RoughPlanner.think)  # type: ignore[method-assign]
    for name in ("transmit", "advance", "take_inbox"):
        setattr(Radio, name, _timed(times["radio"], getattr(Radio, name)))
    World.step = _timed(times["physics"], World.step)  # type: ignore[method-assign]
    sim_runner.step_controllers = _timed(times["steps"], sim_runner.step_controllers)
    return times


def _shares(times: dict[str, list[float]], cpu: float) -> dict[str, float]:
    """Each part's share of the run's `cpu` time; the controllers without the physics
    they step; the runner's own work is the rest."""
    spent = {part: sum(times[part]) for part in PARTS}
    spent["controllers"] = sum(times["steps"]) - spent["physics"]
    spent["runner"] = cpu - sum(spent.values())
    return {part: round(value / cpu, 4) if cpu > 0 else 0.0 for part, value in spent.items()}


def measure(robots: int, bid: str, sim_seconds: float, seed: int, profile: int) -> SystemSpeed:
    """Run one team in this process and measure it."""
    instance = generate(robots, TARGETS_PER_ROBOT * robots, 0, seed)
    world = replace(scenario(instance, BidRule(bid)), time_limit=sim_seconds)
    times = _instrument()
    decisions, thinks, receives = times["tick"], times["think"], times["receive"]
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
    handled = len(receives)
    receive_mean = statistics.fmean(receives) if receives else 0.0
    per_sim_s = handled / sim if sim > 0 else 0.0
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
        handled=handled,
        handled_per_sim_s=per_sim_s,
        receive_mean_us=1e6 * receive_mean,
        copy_bound=1.0 / (per_sim_s * receive_mean) if per_sim_s * receive_mean > 0 else 0.0,
        sim_limit=sim_seconds,
        seed=seed,
        shares=_shares(times, cpu),
        profile=text,
    )


def _child(args: tuple[int, str, float, int, int]) -> dict[str, Any]:
    return asdict(measure(*args))


def render(rows: Sequence[SystemSpeed]) -> str:
    """The README table."""
    lines = [
        "| robots | targets | bid | completed | achieved | sim s | wall s | CPU s "
        "| sim s per wall s | sim s per CPU s "
        "| copies per task | decision median / p99 ms | plan slice median / p99 ms | peak MB "
        "| copies handled per sim s | µs per copy | copies' bound, sim s per CPU s |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r.robots} | {r.targets} | {r.bid} | {r.completed} | {r.achieved} "
            f"| {r.sim_s:.0f} | {r.wall_s:.1f} | {r.cpu_s:.1f} | {r.speedup:.1f} "
            f"| {r.cpu_speedup:.1f} | {r.copies_per_task:.1f} "
            f"| {r.decision_median_ms:.2f} / {r.decision_p99_ms:.1f} "
            f"| {r.think_median_ms:.2f} / {r.think_p99_ms:.1f} | {r.peak_rss_mb:.0f} "
            f"| {r.handled_per_sim_s:.0f} | {r.receive_mean_us:.0f} | {r.copy_bound:.1f} |"
        )
    return "\n".join(lines)


def render_shares(rows: Sequence[SystemSpeed]) -> str:
    """Where each run's CPU time went, in per cent, part by part (`PARTS`, the rest)."""
    parts = [*PARTS, "runner"]
    lines = [
        "| robots | bid | " + " | ".join(parts) + " |",
        "|---|---|" + "---|" * len(parts),
    ]
    for r in rows:
        cells = " | ".join(f"{100 * r.shares.get(part, 0.0):.0f}" for part in parts)
        lines.append(f"| {r.robots} | {r.bid} | {cells} |")
    return "\n".join(lines)


PAGE = "system_speed.md"
"""The page `--render-to DIR` writes."""


def command(rows: Sequence[SystemSpeed], json_file: str) -> str:
    """The command that measures `rows` again and stores them in `json_file`."""
    first = rows[0] if rows else None
    bid = first.bid if first else BidRule.INSERTION.value
    limit = max((r.sim_limit for r in rows), default=600.0)
    seed = first.seed if first else 0
    robots = " ".join(str(r.robots) for r in rows)
    return (
        f"python bench/system_speed.py --bid {bid} --robots {robots} --sim-seconds {limit:g} "
        f"--seed {seed} --json {json_file} --render-to {Path(json_file).parent}"
    )


def page(rows: Sequence[SystemSpeed], json_file: str = "docs/results/system_speed.json") -> str:
    """The markdown page of `--markdown` and `--render-to`: both tables, from the rows
    alone (`--replay FILE` writes it again byte for byte)."""
    return (
        "# Whole-system speed: teams of 10, 25 and 50\n\n"
        f"Reproduce with `{command(rows, json_file)}`\n\n"
        "MTRP missions of R robots and 5R targets through agents, radio and Box2D "
        '(README, "Whole-system speed"). CPU figures are of the run\'s process; '
        '"copies\' bound" is 1 / (copies handled per simulated second x mean CPU time '
        "to handle one).\n\n"
        f"{render(rows)}\n\nShare of each run's CPU time, per cent:\n\n"
        f"{render_shares(rows)}\n"
    )


def _load(path: Path) -> list[SystemSpeed]:
    """The rows a `--json` file holds; ValueError names what is wrong with it."""
    try:
        data = json.loads(path.read_text())
    except OSError as error:
        raise ValueError(f"{path}: {error.strerror or error}") from None
    except json.JSONDecodeError as error:
        raise ValueError(f"{path}:{error.lineno}: not JSON: {error.msg}") from None
    if not isinstance(data, list):
        raise ValueError(f"{path}: expected a list of rows")
    rows = []
    for number, item in enumerate(data):
        try:
            rows.append(SystemSpeed(**item))
        except TypeError as error:
            raise ValueError(f"{path}: row {number}: {error}") from None
    return rows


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
    parser.add_argument(
        "--markdown", type=Path, metavar="FILE", help="also write both tables as a page"
    )
    parser.add_argument(
        "--render-to",
        type=Path,
        metavar="DIR",
        help=f"also write the page as DIR/{PAGE}",
    )
    parser.add_argument(
        "--replay",
        type=Path,
        metavar="FILE",
        help="run nothing: print (and with --markdown write) the tables of a --json file",
    )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run every team size in its own process; print the table."""
    args = build_parser().parse_args(argv)
    if args.sim_seconds <= 0 or args.profile < 0:
        print("bench/system_speed.py: --sim-seconds must be > 0, --profile >= 0", file=sys.stderr)
        return 2
    if args.replay is not None:
        try:
            stored = _load(args.replay)
        except ValueError as error:
            print(f"bench/system_speed.py: {error}", file=sys.stderr)
            return 2
        print(render(stored) + "\n\n" + render_shares(stored))
        _write_pages(args, stored, str(args.json or args.replay))  # --json: the file named
        return 0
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
    print(render(rows) + "\n\n" + render_shares(rows))
    if args.json:
        args.json.write_text(json.dumps([asdict(r) for r in rows], indent=1) + "\n")
    _write_pages(args, rows, str(args.json or "docs/results/system_speed.json"))
    return 0


def _write_pages(args: argparse.Namespace, rows: Sequence[SystemSpeed], json_file: str) -> None:
    """The page, to `--markdown` and into `--render-to`."""
    text = page(rows, json_file)
    if args.markdown:
        args.markdown.write_text(text)
    if args.render_to:
        args.render_to.mkdir(parents=True, exist_ok=True)
        (args.render_to / PAGE).write_text(text)


if __name__ == "__main__":
    raise SystemExit(main())
