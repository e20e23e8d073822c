"""Every bid rule finishes every MTRP run, and the default's margin on quality (issue 29, item 5).

Completion: CC, FAC (the thesis's Eq. 5.1 rough sets, §5.2.1) and the default insertion
rule on MTRP instances of our own, drawn from a seed in five families that stress the rough
sets: uniform points (`bench.mtrp_instances.generate`); a lattice of integer points 10
apart (distance ties everywhere); targets in three clusters; every robot starting on one
spot; every robot starting on a target. Teams of 10 and 15 robots, 10-30 targets, each run
headless (`bench.mtrp.headless`: run_team, the kinematic stand-in, Plan B timers) and,
with `--sim N`, N instances per cell through the Box2D simulator too
(`bench.mtrp_sim.run_in_simulator`, its 9600-baud radio and a 3000 s limit). A run
finishes when every target is visited and, headless, every robot knows it.

Quality: the default rule on one uniform instance per (R, T) cell of `bench.mtrp`'s grid
(R in 1..15, T in 10..50), seed `--quality-seed`, against the proven optima of HiGHS with
subtour cuts (`bench.mtrp_instances.optimum`, cached in `--cache`).

`--json FILE` keeps every run; `--replay FILE --render-to DIR` writes the page again from
it. Exit 1 when a run did not finish, 2 on bad input.
"""

from __future__ import annotations

import argparse
import json
import shlex
import statistics
import sys
from collections.abc import Sequence
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from bench.mtrp import RESULTS, headless, measure, simulated
from bench.mtrp import ROBOTS as QUALITY_ROBOTS
from bench.mtrp import TARGETS as QUALITY_TARGETS
from bench.mtrp_instances import GRID, Instance, OptimumCache, generate
from bench.options import positive_int
from demircf.mission.model import BidRule, Objective

FAMILIES = ("uniform", "lattice", "clustered", "one-spot", "on-targets")
RULES = (BidRule.CC, BidRule.FAC, BidRule.INSERTION)
ROBOTS = (10, 15)
TARGETS = (10, 20, 30)
SIM_ROBOTS = 15
"""`--sim` runs the cells of this team size (the issue's stalls were teams of 15)."""
SIM_TARGETS = (10,)
PAGE = "mtrp_complete.md"


def family_instance(family: str, robots: int, targets: int, index: int, seed: int) -> Instance:
    """Instance `index` of the (R, T) cell of `family`, drawn from `seed` and all four."""
    if family not in FAMILIES:
        raise ValueError(f"unknown family {family!r}; choose from {FAMILIES}")
    if family == "uniform":
        return replace(generate(robots, targets, index, seed), family=family)
    rng = np.random.default_rng([seed, robots, targets, index, FAMILIES.index(family)])
    points = rng.uniform(0.0, GRID, size=(targets, 2))
    starts = rng.uniform(0.0, GRID, size=(robots, 2))
    if family == "lattice":
        points = rng.integers(0, 11, size=(targets, 2)).astype(np.float64) * 10.0
        starts = rng.integers(0, 11, size=(robots, 2)).astype(np.float64) * 10.0
    elif family == "clustered":
        centres = rng.uniform(15.0, GRID - 15.0, size=(3, 2))
        spread = rng.normal(0.0, 5.0, size=(targets, 2))
        points = np.clip(centres[rng.integers(0, 3, targets)] + spread, 0.0, GRID)
    elif family == "one-spot":
        starts = np.repeat(rng.uniform(0.0, GRID, size=(1, 2)), robots, axis=0)
    elif family == "on-targets":
        starts = points[rng.integers(0, targets, robots)].copy()
    return Instance(robots, targets, index, starts, points, family=family)


@dataclass(frozen=True)
class RuleRun:
    """One rule on one instance: whether it finished, its time and path."""

    family: str
    key: str
    robots: int
    targets: int
    rule: str
    mode: str
    finished: bool
    path: float
    seconds: float


def run_completion(
    families: Sequence[str],
    robots: Sequence[int],
    targets: Sequence[int],
    instances: int,
    sim: int,
    seed: int,
    progress: bool,
) -> list[RuleRun]:
    """Every rule on every instance headless, and on `sim` per cell in Box2D."""
    jobs: list[tuple[Instance, BidRule, str]] = []
    for family in families:
        for r in robots:
            for t in targets:
                for i in range(instances):
                    instance = family_instance(family, r, t, i, seed)
                    jobs += [(instance, rule, "headless") for rule in RULES]
                    if i < sim and r == SIM_ROBOTS and t in SIM_TARGETS:
                        jobs += [(instance, rule, "box2d") for rule in RULES]
    runs = []
    for instance, rule, mode in tqdm(jobs, disable=not progress, unit="run", desc="complete"):
        solve = headless(rule, Objective.PATH) if mode == "headless" else simulated(rule)
        done = measure(instance, f"{mode} {rule}", solve, seed)
        runs.append(
            RuleRun(
                instance.family,
                instance.key,
                instance.robots,
                instance.targets,
                str(rule),
                mode,
                done.ok,
                done.path,
                done.seconds,
            )
        )
    return runs


def run_quality(seed: int, cache: OptimumCache, progress: bool) -> list[dict[str, Any]]:
    """The default rule on one instance per cell of `bench.mtrp`'s grid, with optima."""
    cells = [(r, t) for r in QUALITY_ROBOTS for t in QUALITY_TARGETS]
    rows = []
    for r, t in tqdm(cells, disable=not progress, unit="cell", desc="quality"):
        instance = generate(r, t, 0, seed)
        best = cache.get(instance)
        done = measure(instance, "insertion", headless(BidRule.INSERTION, Objective.PATH), seed)
        rows.append(
            {
                "key": instance.key,
                "robots": r,
                "targets": t,
                "path": done.path,
                "optimum": best.value,
                "finished": done.ok,
            }
        )
    return rows


def above(row: dict[str, Any]) -> float:
    """Percent above the optimum."""
    return 100.0 * (row["path"] - row["optimum"]) / row["optimum"]


def render(stored: dict[str, Any]) -> str:
    """The page: finished/all per family, team size, rule and mode; the quality table."""
    runs = [RuleRun(**r) for r in stored["runs"]]
    lines = [
        "# Every bid rule finishes every MTRP run (issue 29, item 5)",
        "",
        f"Reproduce with `{stored['command']}`. "
        f"Instances of our own, seed {stored['seed']}: {', '.join(stored['families'])} "
        f"(`bench/mtrp_complete.py`); R in {stored['robots']}, T in {stored['targets']}, "
        f"{stored['instances']} per cell; headless runs (run_team, speed 5, Plan B timers) "
        "and Box2D runs (teams of 15, the 9600-baud radio, 3000 s). A run finishes when every "
        "target is visited and, headless, every robot knows it. The rough sets take "
        'orphaned targets (`demircf.runtime.rough`, "Orphaned targets").',
        "",
        "## Runs finished / all",
        "",
    ]
    modes = sorted({r.mode for r in runs}, key=lambda m: (m != "headless", m))
    rules = [str(rule) for rule in RULES]
    header = ["family", "mode", "R", *rules]
    lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for family in stored["families"]:
        for mode in modes:
            for r in sorted({run.robots for run in runs}):
                cell = [x for x in runs if x.family == family and x.mode == mode and x.robots == r]
                if not cell:
                    continue
                counts = []
                for rule in rules:
                    mine = [x for x in cell if x.rule == rule]
                    counts.append(f"{sum(x.finished for x in mine)}/{len(mine)}")
                lines.append(f"| {family} | {mode} | {r} | " + " | ".join(counts) + " |")
    total = sum(r.finished for r in runs)
    lines += ["", f"All: {total}/{len(runs)} finished."]
    unfinished = [r for r in runs if not r.finished]
    if unfinished:
        lines += ["", "Unfinished: " + ", ".join(f"{r.key} {r.rule} {r.mode}" for r in unfinished)]
    quality = stored.get("quality") or []
    if quality:
        gaps = [above(q) for q in quality]
        lines += [
            "",
            f"## The default rule against the optimum, seed {stored['quality_seed']}",
            "",
            "The insertion rule (the default) headless on one uniform instance per (R, T) "
            f"cell of `bench/mtrp.py`'s grid, seed {stored['quality_seed']} (the published "
            "grid, docs/results/mtrp.md, is seed 0); optima by HiGHS with subtour cuts, all "
            f"proven. Mean {statistics.fmean(gaps):.2f} % above the optimum, max "
            f"{max(gaps):.1f} %; {sum(q['finished'] for q in quality)}/{len(quality)} finished.",
            "",
            "| R \\ T | "
            + " | ".join(str(t) for t in sorted({q["targets"] for q in quality}))
            + " |",
            "|---|" + "---|" * len({q["targets"] for q in quality}),
        ]
        for r in sorted({q["robots"] for q in quality}):
            row = sorted((q for q in quality if q["robots"] == r), key=lambda q: q["targets"])
            # round first: a path equal to the optimum within HiGHS's tolerance is 0.00, not -0.00
            lines.append(
                f"| {r} | " + " | ".join(f"{round(above(q), 2) + 0.0:.2f}" for q in row) + " |"
            )
    return "\n".join(lines) + "\n"


def build_parser() -> argparse.ArgumentParser:
    """Command-line options."""
    parser = argparse.ArgumentParser(
        description="Completion of every MTRP run under every bid rule (CC, FAC, insertion) "
        "on instances of our own, and the default rule against proven optima.",
        epilog="Exit status 1 if a run did not finish, 2 on bad input.",
    )
    parser.add_argument(
        "--families",
        nargs="+",
        choices=FAMILIES,
        default=list(FAMILIES),
        help="instance families (default all)",
    )
    parser.add_argument(
        "--robots", type=positive_int, nargs="+", default=list(ROBOTS), help=f"default {ROBOTS}"
    )
    parser.add_argument(
        "--targets", type=positive_int, nargs="+", default=list(TARGETS), help=f"default {TARGETS}"
    )
    parser.add_argument(
        "--instances", type=positive_int, default=2, help="instances per cell (default 2)"
    )
    parser.add_argument("--seed", type=int, default=1, help="instance and run seed (default 1)")
    parser.add_argument(
        "--sim",
        type=int,
        default=0,
        metavar="N",
        help=f"also run N instances per cell of {SIM_ROBOTS} robots and T in {SIM_TARGETS} "
        "in Box2D",
    )
    parser.add_argument(
        "--quality-seed",
        type=int,
        default=None,
        metavar="S",
        help="also run the default rule on bench/mtrp.py's grid of seed S against optima",
    )
    parser.add_argument(
        "--cache",
        type=Path,
        default=RESULTS / "mtrp_complete_optima.json",
        help="JSON file of the quality grid's optima (default docs/results/"
        "mtrp_complete_optima.json)",
    )
    parser.add_argument("--out", type=Path, default=RESULTS, help="folder of the page")
    parser.add_argument(
        "--page", default=PAGE, help=f"file name of the page in --out (default {PAGE})"
    )
    parser.add_argument("--json", type=Path, metavar="FILE", help="also write every run as JSON")
    parser.add_argument("--replay", type=Path, metavar="FILE", help="render a stored --json")
    parser.add_argument("--render-to", type=Path, metavar="DIR", help="with --replay: the folder")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    return parser


def reproduce_command(argv: Sequence[str]) -> str:
    """The command that reproduces this run, --replay and --render-to left out."""
    given = list(argv)
    for option in ("--replay", "--render-to"):
        if option in given:
            at = given.index(option)
            del given[at : at + 2]
    return ("python bench/mtrp_complete.py " + shlex.join(given)).strip()


def load(path: Path) -> dict[str, Any]:
    """A stored --json of this bench, or ValueError naming the file."""
    try:
        stored = json.loads(path.read_text(encoding="utf-8"))
        for run in stored["runs"]:
            RuleRun(**run)
        stored["command"], stored["families"], stored["seed"]
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise ValueError(f"{path}: not a --json file of bench/mtrp_complete.py: {err}") from None
    return dict(stored)


def main(argv: Sequence[str] | None = None) -> int:
    """Run (or replay) the campaign, write the page, print it."""
    given = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(given)
    try:
        if args.render_to and not args.replay:
            raise ValueError("--render-to needs --replay")
        if Path(args.page).name != args.page or not args.page.endswith(".md"):
            raise ValueError(f"--page {args.page!r} is not a file name ending in .md")
        if args.replay:
            stored = load(args.replay)
        else:
            progress = not args.no_progress
            runs = run_completion(
                args.families,
                args.robots,
                args.targets,
                args.instances,
                args.sim,
                args.seed,
                progress,
            )
            stored = {
                "command": reproduce_command(given),
                "families": list(args.families),
                "robots": list(args.robots),
                "targets": list(args.targets),
                "instances": args.instances,
                "seed": args.seed,
                "quality_seed": args.quality_seed,
                "runs": [asdict(r) for r in runs],
                "quality": []
                if args.quality_seed is None
                else run_quality(
                    args.quality_seed, OptimumCache(args.cache, args.quality_seed), progress
                ),
            }
            if args.json:
                args.json.parent.mkdir(parents=True, exist_ok=True)
                args.json.write_text(json.dumps(stored, indent=1) + "\n", encoding="utf-8")
    except ValueError as err:
        print(f"bench/mtrp_complete.py: {err}", file=sys.stderr)
        return 2
    page = render(stored)
    out = args.render_to or args.out
    out.mkdir(parents=True, exist_ok=True)
    (out / args.page).write_text(page, encoding="utf-8")
    print(page, end="")
    finished = all(r["finished"] for r in stored["runs"]) and all(
        q["finished"] for q in stored.get("quality") or []
    )
    return 0 if finished else 1


if __name__ == "__main__":
    raise SystemExit(main())
