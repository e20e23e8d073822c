"""Chapter 7's pick-up/delivery mission across team sizes (thesis §7.3, Fig. 7.1 and 7.2).

Twenty tasks: ten PICKUPs of the parcels of `scenarios/pickup_delivery.yaml`, at their
fixed places in every run, and ten DELIVERs, each hard-dependent on its PICKUP, all to
the centre of the 5 m x 5 m world. Robots (grippers, 0.15 m/s, 70 mm bodies, the
thesis's 9600-baud radio with 1 KiB buffers) start at random places drawn from a
placement seed. For each team size and placement the Box2D simulator runs the mission
(`sim.runner.run_scenario`) at each seed; the mission completion time (Fig. 7.1) and the
team's total path (Fig. 7.2) are reported as mean, standard deviation, minimum and
maximum per team size, beside the thesis's statements: completion time falls steeply
with more robots, the total path varies little since every parcel goes to the centre.

The baseline for the time objective is OR-Tools' pickup-and-delivery routing (a gripper
holds one parcel, each DELIVER on its PICKUP's robot after it, open routes from the
robots' starts), minimizing the longest route under a time limit: travel time at the
robots' speed with no pick-up, put-down or turning time, a strong reference rather
than a bound.

Fig. 7.3's scenarios 1 and 2 and Fig. 7.4's interrelated mission (`scenarios/fig7_*.yaml`)
run over `--figure-seeds` seeds at each message loss; each run's trace is checked with
TLC against the spec, and the table gives completion, time, path, copies per achieved
task and who took which task. A second table says why (§7.2.1, Algorithm 9): each
robot's costs of the tasks at the start, its critical task list L_C with P_ct, the
capacity R left after reserving it, and which tasks do not fit (`demircf.runtime.dptss.fits`:
its own cost of those carries `RESERVE_PENALTY`, so its bids lose).

`--json FILE` stores every run; `--replay FILE --render-to DIR` writes the page again from
them (the page names its command, without those two options).

    python bench/complex.py [--sizes 2 3 ...] [--placements N] [--seeds N]
                            [--figure-seeds N] [--losses L ...] [--no-check] [--skip-sizes]
                            [--ortools-seconds S] [--out DIR] [--json FILE] [--no-progress]
                            [--replay FILE [--render-to DIR]]
"""

from __future__ import annotations

import argparse
import json
import math
import random
import shlex
import statistics
import sys
import tempfile
from collections.abc import Sequence
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

from tqdm import tqdm

from bench.mtrp_baselines import guided_local_search
from bench.options import positive_int
from demircf.mission.model import Mission, Point, Robot
from demircf.runtime.dptss import Beliefs, fits, rough_schedule
from sim.outputs import run_to
from sim.runner import Run, run_scenario
from sim.scenario import Scenario, ScenarioError, load_scenario
from sim.task_costs import task_cost

ROOT = Path(__file__).resolve().parent.parent
SOURCE = ROOT / "scenarios" / "pickup_delivery.yaml"
"""The parcels' places (its PICKUPs) and the rest of the setting."""
CENTRE: Point = (2.5, 2.5)
"""Where every parcel goes (§7.3: delivered to the centre of the world)."""
SIZES = tuple(range(2, 11))
"""Team sizes of Fig. 7.1/7.2."""
SPEED = 0.15
"""Robot speed in m/s, as in scenarios/pickup_delivery.yaml."""
MARGIN = 0.3
"""Distance kept from the walls by the random starts, in metres."""
TIME_LIMIT = 1500.0
"""Simulated seconds a run may take."""
FIG_SCENARIOS = ("fig7_3_s1", "fig7_3_s2", "fig7_4")
"""Fig. 7.3's scenarios 1 and 2 and Fig. 7.4's interrelated mission (`scenarios/`)."""
LOSSES = (0.0, 0.25, 0.5)
"""Message loss of the scenario table."""


@dataclass(frozen=True)
class RunRow:
    """One simulated run."""

    robots: int
    placement: int
    seed: int
    completed: bool
    tasks_achieved: int
    time_s: float
    path_m: float
    copies: int
    wall_s: float


def scenario(robots: int, placement: int, base: Scenario) -> Scenario:
    """The mission with `robots` grippers at starts drawn from `placement`, every
    DELIVER going to `CENTRE`."""
    width, height = base.size
    rng = random.Random(f"complex:{placement}:{robots}")
    team = [
        Robot(
            f"C{i + 1}",
            frozenset({"GRIPPER"}),
            SPEED,
            (
                round(rng.uniform(MARGIN, width - MARGIN), 3),
                round(rng.uniform(MARGIN, height - MARGIN), 3),
            ),
        )
        for i in range(robots)
    ]
    tasks = []
    for task in base.mission.tasks:
        if task.type == "DELIVER":
            task = replace(task, relinfo=replace(task.relinfo, destination=CENTRE))
        tasks.append(task)
    mission = Mission(
        tasks,
        team,
        base.mission.capabilities,
        **{**base.mission.options(), "name": f"complex-r{robots}-p{placement}"},
    )
    return replace(
        base, name=mission.name, mission=mission, faults=type(base.faults)(), time_limit=TIME_LIMIT
    ).validate()


def run(robots: int, placement: int, seed: int, base: Scenario) -> RunRow:
    """One run of the team of `robots` at `placement`."""
    summary = run_scenario(scenario(robots, placement, base), seed).summary
    return RunRow(
        robots=robots,
        placement=placement,
        seed=seed,
        completed=bool(summary["completed"]),
        tasks_achieved=int(summary["tasks_achieved"]),
        time_s=float(summary["sim_time_s"]),
        path_m=float(summary["total_path_m"]),
        copies=int(summary["copies"]["sent"]),
        wall_s=float(summary["wall_time_s"]),
    )


@dataclass(frozen=True)
class ScenarioRow:
    """One run of a Fig. 7.3/7.4 scenario, its trace checked against the spec."""

    scenario: str
    loss: float
    seed: int
    completed: bool
    tasks_achieved: int
    tasks_total: int
    time_s: float
    path_m: float
    copies_per_task: float
    achievers: dict[str, list[str]]
    trace_lines: int
    trace_ok: bool | None
    first_unmatched: str | None


def run_figure(name: str, loss: float, seed: int, check: bool) -> ScenarioRow:
    """Run `scenarios/NAME.yaml` at `loss` and `seed`; with `check`, validate its trace
    with TLC (`demircf.verify.tracecheck.check_trace`, every task-FSM step a step of
    the spec)."""
    base = load_scenario(ROOT / "scenarios" / f"{name}.yaml").with_loss(loss)
    with tempfile.TemporaryDirectory() as out:
        result = run_to(base, seed, Path(out), render=False)
        verdict = None
        if check:
            from demircf.verify.tracecheck import check_trace

            verdict = check_trace(Path(out) / "trace.jsonl")
    summary = result.summary
    achieved = int(summary["tasks_achieved"])
    achievers = {
        str(task): list(team) if isinstance(team, list) else [str(team)]
        for task, team in sorted(summary["achievers"].items(), key=lambda kv: int(kv[0]))
    }
    return ScenarioRow(
        scenario=name,
        loss=loss,
        seed=seed,
        completed=bool(summary["completed"]),
        tasks_achieved=achieved,
        tasks_total=int(summary["tasks_total"]),
        time_s=float(summary["sim_time_s"]),
        path_m=float(summary["total_path_m"]),
        copies_per_task=int(summary["copies"]["sent"]) / max(1, achieved),
        achievers=achievers,
        trace_lines=len(result.lines),
        trace_ok=None if verdict is None else bool(verdict.ok),
        first_unmatched=None if verdict is None or verdict.ok else verdict.describe(),
    )


@dataclass(frozen=True)
class RobotBasis:
    """Why a robot takes what it takes, at the start of a run (§7.2.1, Algorithm 9).

    Attributes:
        robot: the robot's id.
        capabilities: its capabilities.
        capacity: its consumable capacity curcs_j, None when not limited.
        critical: its critical task list L_C as (task, P_ct), highest P_ct first.
        reserve: R, the capacity left after reserving L_C (None when not limited).
        achievable: whether L_C fits its capacity (Algorithm 8).
        costs: its own cost of each task it suits, from its start (Table 7.1).
        reserved_out: the tasks it suits that do not fit after the reservation
            (`dptss.fits`); its own cost of each carries `RESERVE_PENALTY`.
    """

    robot: str
    capabilities: list[str]
    capacity: float | None
    critical: list[tuple[int, float]]
    reserve: float | None
    achievable: bool
    costs: dict[str, float]
    reserved_out: list[int]


def allocation_basis(name: str) -> list[RobotBasis]:
    """Each robot's costs, critical task list and reservation at the start of
    `scenarios/NAME.yaml`: what its DPTSS and its bids read before any task is taken."""
    base = load_scenario(ROOT / "scenarios" / f"{name}.yaml")
    state = Run(base, 1)  # the bodies in place, before the first tick
    mission = base.mission
    basis = []
    for robot in mission.robots:
        cost = task_cost(state, robot.id)
        suited = [task for task in mission.tasks if robot.suits(task)]
        beliefs = Beliefs(mission, robot.id, capacity=robot.capacity)
        schedule = rough_schedule(beliefs)
        sets = schedule.sets
        limited = robot.capacity is not None
        basis.append(
            RobotBasis(
                robot=robot.id,
                capabilities=sorted(robot.capabilities),
                capacity=robot.capacity,
                critical=[(t, round(sets.criticality[t], 4)) for t in sets.critical],
                reserve=schedule.reserve if limited else None,
                achievable=schedule.achievable,
                costs={str(task.id): round(cost(task), 3) for task in suited},
                reserved_out=[task.id for task in suited if not fits(beliefs, task.id)],
            )
        )
    return basis


def basis_report(name: str, basis: Sequence[RobotBasis], rows: Sequence[ScenarioRow]) -> list[str]:
    """The why-table of one scenario: per robot, its costs, L_C, R and what it took."""
    took: dict[str, dict[str, int]] = {}
    for row in rows:
        for task, team in row.achievers.items():
            for robot in team:
                took.setdefault(robot, {})
                took[robot][task] = took[robot].get(task, 0) + 1
    lines = [
        f"### {name}: who took what, and why",
        "",
        "| robot | capabilities | capacity | critical task list L_C (P_ct) | R after L_C "
        "| cost of each task it suits, at the start | took (runs) |",
        "|---|---|---|---|---|---|---|",
    ]
    for entry in basis:
        capacity = "-" if entry.capacity is None else f"{entry.capacity:g}"
        critical = ", ".join(f"{t} ({p:.2f})" for t, p in entry.critical) or "none"
        if entry.reserve is None:
            reserve = "-"
        else:
            reserve = f"{entry.reserve:g}" + ("" if entry.achievable else " (L_C does not fit)")
        costs = ", ".join(
            f"{t}: {c:.2f}" + (" (reserved out)" if int(t) in entry.reserved_out else "")
            for t, c in entry.costs.items()
        )
        mine = took.get(entry.robot, {})
        taken = ", ".join(f"{t} ({n})" for t, n in sorted(mine.items(), key=lambda kv: int(kv[0])))
        lines.append(
            f"| {entry.robot} | {'+'.join(entry.capabilities)} | {capacity} | {critical} "
            f"| {reserve} | {costs or 'none'} | {taken or 'none'} |"
        )
    lines.append("")
    return lines


def figure_report(
    rows: Sequence[ScenarioRow], command: str, bases: dict[str, list[RobotBasis]]
) -> list[str]:
    """The Fig. 7.3/7.4 table: per scenario and loss, over the seeds."""
    lines = [
        "## Fig. 7.3 scenarios 1 and 2, Fig. 7.4's interrelated mission",
        "",
        f"Reproduce with `{command}`.",
        "",
        "`scenarios/fig7_3_s1.yaml`, `fig7_3_s2.yaml` (a two-robot coalition pushes the "
        "heavy box) and `fig7_4.yaml` (push, then carry, then inspect, each hard-dependent "
        "on the one before, Fig. 7.5), on the thesis's radio with the given message loss. "
        "Trace: the run's trace checked with TLC against the spec (every task-FSM step a "
        "step of `Demircf`). Who took which task: the allocations met, with how many runs.",
        "",
        "| scenario | loss | runs | completed | traces valid | time s mean ± std "
        "| path m mean ± std | copies per task | who took which task (runs) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    keys = sorted({(row.scenario, row.loss) for row in rows})
    for name, loss in keys:
        runs = [row for row in rows if (row.scenario, row.loss) == (name, loss)]
        done = [row for row in runs if row.completed]
        checked = [row for row in runs if row.trace_ok is not None]
        valid = f"{sum(bool(r.trace_ok) for r in checked)}/{len(checked)}" if checked else "-"
        time = spread([row.time_s for row in done])
        path = spread([row.path_m for row in done])
        copies = statistics.fmean(row.copies_per_task for row in runs)
        seen: dict[str, int] = {}
        for row in runs:
            text = ", ".join(f"{t}: {'+'.join(team)}" for t, team in row.achievers.items())
            seen[text] = seen.get(text, 0) + 1
        who = "; ".join(f"{k} ({v})" for k, v in sorted(seen.items(), key=lambda kv: -kv[1]))
        lines.append(
            f"| {name} | {loss:g} | {len(runs)} | {len(done)} | {valid} "
            f"| {time['mean']:.1f} ± {time['std']:.1f} | {path['mean']:.2f} ± {path['std']:.2f} "
            f"| {copies:.1f} | {who} |"
        )
    lines += [
        "",
        "Why (§7.2.1, Algorithm 9): a task is critical for a robot when P_ct = reqno / the "
        "number of robots that suit it reaches 0.5; DPTSS reserves the robot's capacity "
        "for its critical tasks, and a task that does not fit what is left after them "
        "(unless they do not fit at all, when the mission is believed unachievable) is "
        "reserved out: the robot does not select it, and its own cost of it, which its BIDs "
        "carry, is raised by `RESERVE_PENALTY` (`demircf.runtime.dptss.fits`), so that it "
        "goes to the cheapest robot it fits. Costs are the simulator's (Table 7.1: the way "
        "to the object, plus the object's way for a push or a delivery), in metres from "
        "each robot's start; later tasks are costed again when they are announced.",
        "",
    ]
    for name in sorted(bases):
        runs = [row for row in rows if row.scenario == name]
        lines += basis_report(name, bases[name], runs)
    return lines


def pickups(base: Scenario) -> list[Point]:
    """The parcels' places, in task order."""
    points = []
    for task in base.mission.tasks:
        if task.type == "PICKUP":
            location = task.relinfo.location
            assert location is not None
            points.append(location)
    return points


def ortools_makespan(starts: Sequence[Point], items: Sequence[Point], seconds: float) -> float:
    """The longest route's travel time (s) of OR-Tools' pickup-and-delivery plan: each
    robot from its start, one parcel held at a time, every parcel to `CENTRE`;
    guided local search for `seconds`. NaN when it finds no plan."""
    from ortools.constraint_solver import pywrapcp

    robots, count = len(starts), len(items)
    places: list[Point] = [*starts, *items, *([CENTRE] * count)]
    ends = len(places)
    size = ends + robots
    scale = 1000.0  # millimetres

    def arc(i: int, j: int) -> int:
        if j >= ends or i >= ends:
            return 0
        return round(math.dist(places[i], places[j]) * scale)

    manager = pywrapcp.RoutingIndexManager(
        size, robots, list(range(robots)), list(range(ends, size))
    )
    routing = pywrapcp.RoutingModel(manager)
    matrix = [[arc(i, j) for j in range(size)] for i in range(size)]
    transit = routing.RegisterTransitMatrix(matrix)
    routing.SetArcCostEvaluatorOfAllVehicles(transit)
    routing.AddDimension(transit, 0, 10**9, True, "distance")
    distance = routing.GetDimensionOrDie("distance")
    distance.SetGlobalSpanCostCoefficient(100)
    loads = [0] * size
    for k in range(count):
        loads[robots + k], loads[robots + count + k] = 1, -1
    load = routing.RegisterUnaryTransitVector(loads)
    routing.AddDimensionWithVehicleCapacity(load, 0, [1] * robots, True, "load")
    for k in range(count):
        pick = manager.NodeToIndex(robots + k)
        drop = manager.NodeToIndex(robots + count + k)
        routing.AddPickupAndDelivery(pick, drop)
        routing.solver().Add(routing.VehicleVar(pick) == routing.VehicleVar(drop))
        routing.solver().Add(distance.CumulVar(pick) <= distance.CumulVar(drop))
    params = guided_local_search(seconds)
    solution = routing.SolveWithParameters(params)
    if solution is None:
        return math.nan
    longest = max(solution.Value(distance.CumulVar(routing.End(v))) for v in range(robots))
    return longest / scale / SPEED


def spread(values: Sequence[float]) -> dict[str, float]:
    """Mean, standard deviation, minimum and maximum (NaN for none)."""
    if not values:
        return {"mean": math.nan, "std": math.nan, "min": math.nan, "max": math.nan}
    return {
        "mean": statistics.fmean(values),
        "std": statistics.pstdev(values),
        "min": min(values),
        "max": max(values),
    }


def report(rows: Sequence[RunRow], baseline: dict[int, list[float]], command: str) -> str:
    """docs/results/complex.md: the Fig. 7.1/7.2 table beside the thesis's statements."""
    lines = [
        "# Chapter 7: pick-up/delivery across team sizes (thesis §7.3, Fig. 7.1 and 7.2)",
        "",
        f"Reproduce with `{command}`. Ten parcels at the fixed places of "
        "`scenarios/pickup_delivery.yaml`, each a PICKUP and a hard-dependent DELIVER to the "
        "centre (2.5, 2.5) of the 5 m x 5 m world: 20 tasks. Grippers at 0.15 m/s start at "
        "random places (one draw per placement and team size), 70 mm bodies, 9600-baud radio "
        "with 1 KiB buffers; Box2D. Time: simulated seconds until every task is achieved. "
        "Path: the team's total. OR-Tools: pickup-and-delivery routing, one parcel held at a "
        "time, longest route minimized by guided local search, travel time only (no pick-up "
        "or put-down time), from the same starts.",
        "",
        "| robots | runs | completed | time s mean ± std | time min-max | OR-Tools time s "
        "| path m mean ± std | path min-max | copies per task |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for size in sorted({row.robots for row in rows}):
        runs = [row for row in rows if row.robots == size]
        done = [row for row in runs if row.completed]
        time = spread([row.time_s for row in done])
        path = spread([row.path_m for row in done])
        base = spread([v for v in baseline.get(size, []) if not math.isnan(v)])
        copies = statistics.fmean(row.copies / max(1, row.tasks_achieved) for row in runs)
        lines.append(
            f"| {size} | {len(runs)} | {len(done)} | {time['mean']:.1f} ± {time['std']:.1f} "
            f"| {time['min']:.1f}-{time['max']:.1f} | {base['mean']:.1f} "
            f"| {path['mean']:.2f} ± {path['std']:.2f} | {path['min']:.2f}-{path['max']:.2f} "
            f"| {copies:.1f} |"
        )
    lines += [
        "",
        "Thesis (§7.3, Fig. 7.1/7.2): the completion time falls steeply as robots are "
        "added; the total path varies little, since every item goes to the centre.",
        "",
        "![Fig. 7.1](complex_fig7_1.png) ![Fig. 7.2](complex_fig7_2.png)",
        "",
    ]
    return "\n".join(lines)


def plot(rows: Sequence[RunRow], baseline: dict[int, list[float]], out: Path) -> None:
    """Fig. 7.1 (time) and Fig. 7.2 (path) against team size, mean with min-max bars."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sizes = sorted({row.robots for row in rows})
    for name, key, label in (
        ("complex_fig7_1.png", "time_s", "mission completion time (s)"),
        ("complex_fig7_2.png", "path_m", "total path length (m)"),
    ):
        means, lows, highs = [], [], []
        for size in sizes:
            values = [getattr(r, key) for r in rows if r.robots == size and r.completed]
            s = spread(values)
            means.append(s["mean"])
            lows.append(s["mean"] - s["min"])
            highs.append(s["max"] - s["mean"])
        figure, axes = plt.subplots(figsize=(6, 4))
        axes.errorbar(sizes, means, yerr=[lows, highs], marker="o", capsize=3, label="DEMiR-CF")
        if key == "time_s":
            base = [spread(baseline.get(s, []))["mean"] for s in sizes]
            axes.plot(sizes, base, marker="s", linestyle="--", label="OR-Tools (travel only)")
        axes.set_xlabel("robots")
        axes.set_ylabel(label)
        axes.set_title(f"Pick-up/delivery, 20 tasks ({label.split(' (')[0]})")
        axes.legend()
        figure.tight_layout()
        figure.savefig(out / name, dpi=110)
        plt.close(figure)


def build_parser() -> argparse.ArgumentParser:
    """The command line."""
    parser = argparse.ArgumentParser(
        description="Fig. 7.1/7.2: the 20-task pick-up/delivery mission across team sizes.",
        epilog="Exit 1 if a run does not complete, 2 on bad input.",
    )
    parser.add_argument(
        "--sizes", type=positive_int, nargs="+", default=list(SIZES), help="team sizes"
    )
    parser.add_argument(
        "--placements", type=positive_int, default=3, help="random placements per size (3)"
    )
    parser.add_argument("--seeds", type=positive_int, default=1, help="run seeds per placement")
    parser.add_argument(
        "--figure-seeds",
        type=int,
        default=10,
        help="seeds of each Fig. 7.3/7.4 scenario and loss (10; 0 skips them)",
    )
    parser.add_argument(
        "--losses", type=float, nargs="+", default=list(LOSSES), help="message losses (0 .25 .5)"
    )
    parser.add_argument(
        "--no-check", action="store_true", help="do not validate the traces with TLC"
    )
    parser.add_argument("--skip-sizes", action="store_true", help="only the Fig. 7.3/7.4 scenarios")
    parser.add_argument(
        "--ortools-seconds", type=float, default=2.0, help="OR-Tools time limit per plan (2)"
    )
    parser.add_argument(
        "--out", type=Path, default=ROOT / "docs" / "results", help="folder for complex.md"
    )
    parser.add_argument("--json", type=Path, metavar="FILE", help="also write every run as JSON")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument(
        "--replay",
        type=Path,
        metavar="FILE",
        help="write the page again from an earlier run's --json (same other options) "
        "without running anything",
    )
    parser.add_argument(
        "--render-to",
        type=Path,
        metavar="DIR",
        help="with --replay: write the page and plots to DIR instead of --out, and no --json",
    )
    return parser


def _stored(
    path: Path,
    jobs: Sequence[tuple[int, int, int]],
    figures: Sequence[tuple[str, float, int]],
) -> tuple[list[RunRow], dict[int, list[float]], list[ScenarioRow], dict[str, list[RobotBasis]]]:
    """The runs of an earlier --json for `jobs` and `figures`, in their order."""
    stored = json.loads(path.read_text(encoding="utf-8"))
    runs = {(r["robots"], r["placement"], r["seed"]): RunRow(**r) for r in stored["runs"]}
    scenes = {
        (r["scenario"], r["loss"], r["seed"]): ScenarioRow(**r) for r in stored.get("scenarios", [])
    }
    missing = [str(job) for job in jobs if job not in runs]
    missing += [str(fig) for fig in figures if fig not in scenes]
    if missing:
        raise ValueError(f"no stored run for {missing[0]} (and {len(missing) - 1} more)")
    baseline = {int(k): list(v) for k, v in stored["ortools_makespan_s"].items()}
    bases = {
        name: [RobotBasis(**{**b, "critical": [tuple(c) for c in b["critical"]]}) for b in basis]
        for name, basis in stored.get("allocation", {}).items()
    }
    return [runs[j] for j in jobs], baseline, [scenes[f] for f in figures], bases


def main(argv: Sequence[str] | None = None) -> int:
    """Run every team size, placement and seed and every figure scenario (or read them
    back with --replay); write the report, the plots, the JSON."""
    args = build_parser().parse_args(argv)
    if args.ortools_seconds <= 0:
        print("bench/complex.py: --ortools-seconds must be positive", file=sys.stderr)
        return 2
    if args.figure_seeds < 0 or any(not 0.0 <= loss <= 1.0 for loss in args.losses):
        print("bench/complex.py: --figure-seeds >= 0, --losses in [0, 1]", file=sys.stderr)
        return 2
    if args.render_to and not args.replay:
        print("bench/complex.py: --render-to needs --replay", file=sys.stderr)
        return 2
    try:
        base = load_scenario(SOURCE)
    except (ScenarioError, ValueError) as err:
        print(f"bench/complex.py: {err}", file=sys.stderr)
        return 2
    jobs = [
        (size, placement, seed)
        for size in ([] if args.skip_sizes else args.sizes)
        for placement in range(args.placements)
        for seed in range(1, args.seeds + 1)
    ]
    figures = [
        (name, loss, seed)
        for name in FIG_SCENARIOS
        for loss in args.losses
        for seed in range(1, args.figure_seeds + 1)
    ]
    if args.replay:
        try:
            rows, baseline, scenario_rows, bases = _stored(args.replay, jobs, figures)
        except (OSError, ValueError, KeyError, TypeError) as error:
            print(f"bench/complex.py: {args.replay}: {error}", file=sys.stderr)
            return 2
    else:
        rows, baseline = [], {}
        items = pickups(base)
        for size, placement, seed in tqdm(jobs, disable=args.no_progress, desc="complex"):
            rows.append(run(size, placement, seed, base))
            if seed == 1:
                starts = [robot.start for robot in scenario(size, placement, base).mission.robots]
                baseline.setdefault(size, []).append(
                    ortools_makespan(starts, items, args.ortools_seconds)
                )
        scenario_rows = [
            run_figure(name, loss, seed, not args.no_check)
            for name, loss, seed in tqdm(figures, disable=args.no_progress, desc="fig 7.3/7.4")
        ]
        bases = {name: allocation_basis(name) for name in sorted({f[0] for f in figures})}
    given = list(argv if argv is not None else sys.argv[1:])
    for flag in ("--replay", "--render-to"):
        if flag in given:
            at = given.index(flag)
            del given[at : at + 2]
    command = ("python bench/complex.py " + shlex.join(given)).strip()
    text = report(rows, baseline, command) if rows else ""
    if scenario_rows:
        text += "\n".join(figure_report(scenario_rows, command, bases))
    out = args.render_to or args.out
    out.mkdir(parents=True, exist_ok=True)
    name = "complex.md" if rows else "complex_scenarios.md"
    (out / name).write_text(text, encoding="utf-8")
    if rows:
        plot(rows, baseline, out)
    record: dict[str, Any] = {
        "command": command,
        "runs": [asdict(row) for row in rows],
        "ortools_makespan_s": {str(k): v for k, v in baseline.items()},
        "scenarios": [asdict(row) for row in scenario_rows],
        "allocation": {k: [asdict(b) for b in v] for k, v in bases.items()},
    }
    if args.json and not args.render_to:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")
    print(text)
    finished = all(row.completed for row in rows) and all(r.completed for r in scenario_rows)
    valid = all(r.trace_ok is not False for r in scenario_rows)
    return 0 if finished and valid else 1


if __name__ == "__main__":
    raise SystemExit(main())
