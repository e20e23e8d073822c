"""Reproduce Table 6.1 of the thesis (§6.3): the Naval MCM under message loss.

Each run is `scenarios/naval_mcm.yaml` (121 waypoints surveyed by regions, 3 UUVs, 2
crawlers, UUV3 failing and UUV4 arriving late) in the Box2D simulator with the radio's
base loss set to each rate, for several seeds, with the thesis's radio (9600 baud, 1 KiB
buffers, the scenario files' own) and with a faster one (38 400 baud, 8 KiB buffers, the
files' radio before they took the thesis's). From each run's summary (`sim.mcm`, the `mcm`
block): M_C (coverage) and M_I (identification) completion in %, their completion
times, the mean first-visit time of the waypoints, visits per waypoint, and the copies,
frames and bytes sent. The report gives mean and standard deviation per loss rate
beside the thesis's numbers, with the times also as ratios to the time at loss 0 (the
thesis ran ALWSE-MC, whose vehicles and clock are not ours), a plot, and `--json`.

    .venv/bin/python bench/mcm_loss.py [--quick] [--seeds N] [--losses 0,0.5,1]
        [--radio scenario|thesis|fast|both] [--variant regions|waypoints] [--jobs J]
        [--layouts N] [--out DIR] [--json FILE] [--replay FILE] [--no-progress]
"""

from __future__ import annotations

import argparse
import json
import math
import random
import shlex
import statistics
import sys
from collections.abc import Sequence
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

from bench.options import positive_int
from demircf.mission.model import MissionError
from sim.pool import run_all
from sim.runner import run_scenario
from sim.scenario import Scenario, Thing, load_scenario

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "docs" / "results"
SCENARIO = ROOT / "scenarios" / "naval_mcm.yaml"
QUICK_SCENARIO = ROOT / "scenarios" / "naval_mcm_ci.yaml"
LOSSES = (0.0, 0.25, 0.5, 0.75, 1.0)
RADIOS = ("fast", "thesis")
"""The radios `--radio both` runs."""
RADIO_SETTINGS: dict[str, dict[str, float]] = {
    "thesis": {"baud": 9600.0, "buffer_bytes": 1024},
    "fast": {"baud": 38400.0, "buffer_bytes": 8192},
}
"""The thesis's Khepera radio (§5.5.4): 9600 baud, 1 KiB buffers; and a faster one, the
naval scenario files' radio before they took the thesis's. ``scenario``: the file's own."""
RADIO_TITLES = {
    "scenario": "the scenario's radio",
    "thesis": "the thesis's radio (9600 baud, 1 KiB buffers)",
    "fast": "a faster radio (38 400 baud, 8 KiB buffers; the naval scenario files' radio "
    "before they took the thesis's)",
}
MAX_JOBS = 2

THESIS: dict[str, tuple[tuple[float, float] | None, ...]] = {
    "mc_pct": ((100.0, 0.0), (100.0, 0.0), (100.0, 0.0), (100.0, 0.0), (100.0, 0.0)),
    "mi_pct": ((100.0, 0.0), (100.0, 0.0), (100.0, 0.0), (100.0, 0.0), (12.8, 4.1)),
    "mc_time": ((3349.4, 60.5), (3683.2, 167.1), (4909.0, 430.1), (5141.2, 938.1), (6304.2, 139.0)),
    "mi_time": ((2852.8, 35.3), (3227.6, 205.3), (4205.0, 836.9), (5021.2, 692.7), None),
    "first_visit": (
        (1380.1, 6.1),
        (1390.0, 16.3),
        (1922.0, 92.8),
        (2256.6, 334.5),
        (2936.0, 104.5),
    ),
    "visits": ((1.0, 0.0), (1.0, 0.0), (1.01, 0.01), (1.09, 0.04), (3.0, 0.0)),
}
"""Table 6.1 (mean, std over 10 runs) at the loss rates of `LOSSES`; None: N/A."""

ROWS = (
    ("mc_pct", "M_C comp. (%)"),
    ("mi_pct", "M_I comp. (%)"),
    ("mc_time", "M_C comp. time (s)"),
    ("mc_ratio", "M_C comp. time / at loss 0"),
    ("mi_time", "M_I comp. time (s)"),
    ("mi_ratio", "M_I comp. time / at loss 0"),
    ("first_visit", "(w) first visit (s)"),
    ("visits", "(w) # of visits"),
    ("visits_waypoints", "(w) # of visits, std over waypoints"),
    ("settled", "run settled (%)"),
    ("copies", "copies sent"),
    ("frames", "frames sent"),
    ("kib", "KiB sent"),
)
"""Report rows: Table 6.1's, the time ratios, and ours alone (settled, traffic)."""


@dataclass(frozen=True)
class McmCase:
    """One run: scenario file (relative to the repository when inside it), radio, loss
    rate, seed, variant, time limit (None: the scenario's) and object layout (0: the
    scenario's, k > 0: `random_layout` k)."""

    scenario: str
    radio: str
    loss: float
    seed: int
    variant: str
    time_limit: float | None = None
    layout: int = 0


def run_case(case: McmCase) -> dict[str, Any]:
    """Run `case`; its Table 6.1 figures and traffic."""
    scenario = load_scenario(ROOT / case.scenario).with_loss(case.loss)
    scenario = replace(scenario, mcm=replace(scenario.mcm, variant=case.variant))
    if case.radio in RADIO_SETTINGS:
        settings = RADIO_SETTINGS[case.radio]
        scenario = replace(scenario, radio=replace(scenario.radio, **settings))
    if case.time_limit is not None:
        scenario = replace(scenario, time_limit=case.time_limit)
    if case.layout:
        scenario = replace(scenario, mines=random_layout(scenario, case.layout))
    summary = run_scenario(scenario, case.seed).summary
    mcm = summary["mcm"]
    coverage, found = mcm["coverage"], mcm["identification"]
    return {
        **asdict(case),
        "mc_pct": 100.0 * coverage["visited"] / coverage["waypoints"],
        "mi_pct": 100.0 * found["identified"] / found["objects"] if found["objects"] else 100.0,
        "mc_time": coverage["done_at"],
        "mi_time": found["done_at"],
        "first_visit": coverage["first_visit_mean"],
        "visits": coverage["visits_mean"],
        "visits_std": coverage["visits_std"],
        "settled": 100.0 if summary["completed"] else 0.0,
        "sim_time_s": summary["sim_time_s"],
        "copies": summary["copies"]["sent"],
        "frames": summary["frames_sent"],
        "kib": summary["bytes_sent"] / 1024.0,
        "definitions": mcm.get("definitions"),
    }


def random_layout(scenario: Scenario, layout: int) -> tuple[Thing, ...]:
    """The scenario's mines and mine-like objects (ids and kinds) placed anew, uniformly
    over the world, by seed `layout`: Table 6.1 on other layouts than the file's."""
    rng = random.Random(f"layout:{layout}")
    width, height = scenario.size
    return tuple(
        replace(thing, at=(round(rng.uniform(0.0, width), 1), round(rng.uniform(0.0, height), 1)))
        for thing in scenario.mines
    )


def _stats(values: Sequence[float | None]) -> tuple[float, float] | None:
    """(mean, std) of the values that are known; None when none is."""
    known = [v for v in values if v is not None]
    if not known:
        return None
    return statistics.fmean(known), statistics.pstdev(known) if len(known) > 1 else 0.0


def aggregate(rows: Sequence[dict[str, Any]], losses: Sequence[float]) -> dict[str, Any]:
    """Per radio, per report row, per loss rate: (mean, std), None for N/A."""
    table: dict[str, Any] = {}
    for radio in sorted({row["radio"] for row in rows}):
        mine = [row for row in rows if row["radio"] == radio]
        cells: dict[str, list[tuple[float, float] | None]] = {}
        for key, _ in ROWS:
            if key.endswith("_ratio") or key == "visits_waypoints":
                continue
            cells[key] = [_stats([r[key] for r in mine if r["loss"] == loss]) for loss in losses]
        for ratio, time in (("mc_ratio", "mc_time"), ("mi_ratio", "mi_time")):
            base = cells[time][0] if losses and losses[0] == 0.0 else None
            cells[ratio] = [
                None if cell is None or base is None else (cell[0] / base[0], cell[1] / base[0])
                for cell in cells[time]
            ]
        cells["visits_waypoints"] = [
            None if cell is None else (cell[0], _pooled_visits_std(mine, loss))
            for cell, loss in zip(cells["visits"], losses, strict=True)
        ]
        table[radio] = cells
    return table


def _pooled_visits_std(rows: Sequence[dict[str, Any]], loss: float) -> float:
    """The std of visits per waypoint over every waypoint of every run at `loss` (equal sizes)."""
    runs = [r for r in rows if r["loss"] == loss]
    mean = statistics.fmean(r["visits"] for r in runs)
    spread = statistics.fmean(r["visits_std"] ** 2 + (r["visits"] - mean) ** 2 for r in runs)
    return math.sqrt(spread)


def _thesis_cell(key: str, loss: float) -> str:
    if loss not in LOSSES:
        return "-"
    if key in ("mc_ratio", "mi_ratio"):
        values = THESIS[key.replace("ratio", "time")]
        cell, base = values[LOSSES.index(loss)], values[0]
        return "N/A" if cell is None or base is None else f"{cell[0] / base[0]:.2f}"
    if key not in THESIS:
        return "-"
    cell = THESIS[key][LOSSES.index(loss)]
    return "N/A" if cell is None else _fmt(cell)


def _fmt(cell: tuple[float, float] | None) -> str:
    if cell is None:
        return "N/A"
    mean, std = cell
    digits = 2 if abs(mean) < 10 else 1
    return f"{mean:.{digits}f} ± {std:.{digits}f}"


def report(
    table: dict[str, Any],
    losses: Sequence[float],
    seeds: int,
    command: str,
    scenario: str,
    variant: str,
    layouts: int | None = None,
) -> str:
    """The markdown report: one table per radio, ours beside the thesis's."""
    lines = intro_section(seeds, command, scenario, variant, layouts)
    for radio, cells in table.items():
        lines += radio_section(radio, cells, losses)
    return "\n".join(lines)


def intro_section(
    seeds: int, command: str, scenario: str, variant: str, layouts: int | None
) -> list[str]:
    """The title, how the runs were made and read, and how they differ from the thesis's."""
    survey = "by regions" if variant == "regions" else "one task per waypoint"
    drawn = (
        "its mines and mine-like objects placed anew, uniformly over the world, in each "
        "layout (`--layouts`), "
        if layouts
        else ""
    )
    runs = f"{layouts} layout(s) x {seeds} seed(s)" if layouts else f"{seeds} seed(s)"
    return [
        f"# Naval MCM under message loss, {survey} (thesis §6.3, Table 6.1)",
        "",
        f"Reproduce with `{command}`. Scenario `{scenario}` with `mcm.variant: {variant}`, "
        f"{drawn}{runs} per loss "
        "rate; mean ± standard deviation over the runs (and, in its own row, of the "
        "visits of every waypoint of every run). Completion times are the simulated time "
        "of the last first visit "
        "(M_C) and of the last identification (M_I), over the runs that completed them; "
        "N/A when none did. 'run settled' is the share of runs in which every live robot "
        "came to believe every task settled before the time limit; copies are per "
        "addressee, a frame is one transmission of `frame_bytes`.",
        "",
        "Not the thesis's set-up: ALWSE-MC vehicles, speeds and clock are not ours (our "
        "UUVs move 3 ft/s, crawlers 1.5 ft/s), so compare times by their ratio to loss 0. "
        "The scenario is §6.3 scenario 3: UUV3 crashes and UUV4 is released late, so at "
        "loss 1 the three UUVs that survive each cover everything and UUV3 part of it "
        "(above 3 visits per waypoint). With no communication each crawler, hearing no "
        "one, searches the small area of `mcm.local_search` around where it was deployed, "
        "then the rings of cells around it, outward, until it has searched the world, and "
        "identifies what its own camera finds (§6.3); the two crawlers, deployed together, "
        "search the same rings side by side. The thesis's crawlers identified only what "
        "they detected locally (12.8 % of the objects at loss 1); ours search on for as "
        "long as the run lasts, and the time limit lets them search the whole world. A "
        "cell counts as searched once a crawler reaches its centre, so an object in a "
        "cell's corner, beyond camera range of the crawler's path, can go unseen.",
        "",
    ]


def radio_section(
    radio: str, cells: dict[str, list[tuple[float, float] | None]], losses: Sequence[float]
) -> list[str]:
    """One radio's table, ours beside the thesis's per loss rate, and which loss rates
    gave the same run for every seed."""
    lines = [f"## With {RADIO_TITLES[radio]}", ""]
    header = ["loss rate"]
    for loss in losses:
        header += [f"{loss:g} ours", f"{loss:g} thesis"]
    lines.append("| " + " | ".join(header) + " |")
    lines.append("|---|" + "--:|" * (len(header) - 1))
    for key, label in ROWS:
        row = [label]
        for index, loss in enumerate(losses):
            ours = cells[key][index]
            if key.endswith("_ratio"):
                mine = "N/A" if ours is None else f"{ours[0]:.2f}"
            else:
                mine = _fmt(ours)
            row.append(f"{mine} | {_thesis_cell(key, loss)}")
        lines.append("| " + " | ".join(row) + " |")
    alike = [
        f"{loss:g}"
        for index, loss in enumerate(losses)
        if all(
            c[index] is None or c[index][1] == 0.0
            for key, c in cells.items()
            if key != "visits_waypoints"
        )
    ]
    if alike:
        lines += [
            "",
            f"At loss {', '.join(alike)} every seed gave the same run: the seed drives "
            "the radio's loss draws and the agents' retry jitter, and the scenario has "
            "no sensor or odometry noise.",
        ]
    lines.append("")
    return lines


def plot(table: dict[str, Any], losses: Sequence[float], path: Path) -> None:
    """Completion, time ratios, visits per waypoint and bytes sent against loss rate."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(2, 2, figsize=(10, 7.5))
    panels = (
        (axes[0][0], ("mc_pct", "mi_pct"), "completion (%)"),
        (axes[0][1], ("mc_ratio", "mi_ratio"), "completion time / at loss 0"),
        (axes[1][0], ("visits",), "visits per waypoint"),
        (axes[1][1], ("kib",), "KiB sent per run"),
    )
    thesis_losses = [loss for loss in losses if loss in LOSSES]
    for axis, keys, label in panels:
        for key in keys:
            for radio, cells in table.items():
                points = [(x, c[0]) for x, c in zip(losses, cells[key], strict=True) if c]
                if points:
                    xs, ys = zip(*points, strict=True)
                    axis.plot(xs, ys, marker="o", label=f"{key} ours, {radio} radio")
            if key in THESIS or key.endswith("_ratio"):
                values = [_thesis_cell(key, loss) for loss in thesis_losses]
                points = [
                    (x, float(v.split(" ")[0]))
                    for x, v in zip(thesis_losses, values, strict=True)
                    if v not in ("N/A", "-")
                ]
                if points:
                    xs, ys = zip(*points, strict=True)
                    axis.plot(xs, ys, "k--", marker="x", label=f"{key} thesis")
        axis.set_xlabel("message loss rate")
        axis.set_ylabel(label)
        axis.grid(alpha=0.3)
        axis.legend(fontsize=7)
    figure.suptitle("Naval MCM under message loss (Table 6.1)")
    figure.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=110)
    plt.close(figure)


def build_parser() -> argparse.ArgumentParser:
    """Command-line options."""
    parser = argparse.ArgumentParser(
        description="Table 6.1 of the thesis: the Naval MCM under message loss (§6.3).",
        epilog="Exit status 2 on bad input.",
    )
    parser.add_argument(
        "--quick",
        action="store_true",
        help="a small run for tests: naval_mcm_ci, 1 seed, loss 0 and 1, the scenario's "
        "radio, 300 s",
    )
    parser.add_argument("--seeds", type=positive_int, default=None, help="seeds 1..N (default 10)")
    parser.add_argument(
        "--losses",
        type=_losses,
        default=None,
        help="comma list of loss rates in [0, 1] (default 0,0.25,0.5,0.75,1)",
    )
    parser.add_argument(
        "--radio",
        choices=("scenario", "thesis", "fast", "both"),
        default=None,
        help="the scenario file's radio, the thesis's (9600 baud, 1 KiB buffers), a faster "
        "one (38 400 baud, 8 KiB buffers) or both the thesis's and the faster (default both)",
    )
    parser.add_argument(
        "--variant",
        choices=("regions", "waypoints"),
        default="regions",
        help="survey by regions (default) or one task per waypoint",
    )
    parser.add_argument(
        "--scenario", type=Path, default=None, help="scenario file (default naval_mcm.yaml)"
    )
    parser.add_argument(
        "--jobs", type=_jobs, default=MAX_JOBS, help=f"worker processes, 1..{MAX_JOBS} (default 2)"
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=None,
        help="folder for mcm_loss.md and mcm_loss.png (mcm_loss_waypoints.* for that "
        "variant; default docs/results, "
        "out/mcm-quick with --quick)",
    )
    parser.add_argument(
        "--layouts",
        type=positive_int,
        default=None,
        help="run on N layouts of the scenario's objects drawn anew, uniformly over the "
        "world (seeds 1..N), instead of the file's; outputs mcm_loss_layouts.*",
    )
    parser.add_argument("--json", type=Path, metavar="FILE", help="also write every run as JSON")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument(
        "--replay",
        type=Path,
        metavar="FILE",
        help="rebuild the report from an earlier run's --json (same other options) "
        "without running the cases again",
    )
    parser.add_argument(
        "--render-to",
        type=Path,
        metavar="DIR",
        help="with --replay: write the report and the plot to DIR instead of --out, and no "
        "--json (left out of the report's command, so the report reads as the stored run's)",
    )
    return parser


def _jobs(text: str) -> int:
    value = positive_int(text)
    if value > MAX_JOBS:
        raise argparse.ArgumentTypeError(f"at most {MAX_JOBS}, got {text}")
    return value


def _losses(text: str) -> tuple[float, ...]:
    try:
        values = tuple(float(part) for part in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a comma list of numbers: {text!r}") from None
    if not values or any(not 0.0 <= v <= 1.0 for v in values):
        raise argparse.ArgumentTypeError(f"loss rates lie in [0, 1], got {text!r}")
    return tuple(sorted(set(values)))


def _stored(path: Path, cases: Sequence[McmCase]) -> list[dict[str, Any]]:
    """The runs of an earlier --json for `cases`, in their order."""
    stored = json.loads(path.read_text(encoding="utf-8"))["runs"]
    fields = McmCase.__dataclass_fields__.items()
    runs = {McmCase(**{k: r.get(k, f.default) for k, f in fields}): r for r in stored}
    missing = [case for case in cases if case not in runs]
    if missing:
        raise ValueError(f"no run for {asdict(missing[0])} (and {len(missing) - 1} more)")
    return [runs[case] for case in cases]


def _shown(path: Path) -> str:
    """`path` relative to the repository when inside it (no machine path in the outputs)."""
    full = path.resolve()
    return str(full.relative_to(ROOT)) if full.is_relative_to(ROOT) else str(path)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the cases, write the report, the plot and the JSON; print the report."""
    args = build_parser().parse_args(argv)
    quick = args.quick
    scenario = args.scenario or (QUICK_SCENARIO if quick else SCENARIO)
    try:
        load_scenario(scenario)
    except MissionError as error:
        print(f"bench/mcm_loss.py: {error}", file=sys.stderr)
        return 2
    seeds = args.seeds or (1 if quick else 10)
    losses = args.losses or ((0.0, 1.0) if quick else LOSSES)
    radio = args.radio or ("scenario" if quick else "both")
    radios = RADIOS if radio == "both" else (radio,)
    shown = _shown(scenario)
    layouts = range(1, args.layouts + 1) if args.layouts else (0,)
    cases = [
        McmCase(shown, r, loss, seed, args.variant, 300.0 if quick else None, layout)
        for r in radios
        for loss in losses
        for layout in layouts
        for seed in range(1, seeds + 1)
    ]
    if args.render_to and not args.replay:
        print("bench/mcm_loss.py: --render-to needs --replay", file=sys.stderr)
        return 2
    if args.replay:
        try:
            rows = _stored(args.replay, cases)
        except (OSError, ValueError, KeyError, TypeError) as error:
            print(f"bench/mcm_loss.py: {args.replay}: {error}", file=sys.stderr)
            return 2
    else:
        progress = not args.no_progress
        rows = run_all(run_case, cases, jobs=args.jobs, desc="mcm_loss", progress=progress)
    table = aggregate(rows, losses)
    given = list(argv if argv is not None else sys.argv[1:])
    for option in ("--replay", "--render-to"):
        if option in given:
            at = given.index(option)
            del given[at : at + 2]
    command = ("python bench/mcm_loss.py " + shlex.join(given)).strip()
    text = report(table, losses, seeds, command, shown, args.variant, args.layouts)
    out = args.render_to or args.out or (Path("out/mcm-quick") if quick else RESULTS)
    out.mkdir(parents=True, exist_ok=True)
    stem = "mcm_loss" if args.variant == "regions" else f"mcm_loss_{args.variant}"
    stem += "_layouts" if args.layouts else ""
    (out / f"{stem}.md").write_text(text, encoding="utf-8")
    plot(table, losses, out / f"{stem}.png")
    if args.json and not args.render_to:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        payload = {"command": command, "losses": list(losses), "runs": rows, "table": table}
        args.json.write_text(json.dumps(payload, indent=1) + "\n", encoding="utf-8")
    print(text, end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
