"""Reproduce Table 5.1 of the thesis: FAC on four TSPLIB instances, single robot, open loop.

For att48, eil51, berlin52 and eil101 the robot starts at node 1 and never returns;
distances are plain Euclidean. Printed side by side: the thesis's FAC length, ours, ours
after 2-opt/Or-opt repair, our CC baseline, the thesis's optimum, and each length's
deviation from that optimum, and the repair's wall time. Exit status 1 if our plain FAC
is more than 0.5 % away from the thesis's figure on any instance or the repaired route
more than 0.5 % above the optimum, 2 on unreadable input.

    .venv/bin/python bench/tsp_table.py [--data DIR] [--json FILE] [--csv FILE] [--plot FILE]
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

from demircf.planning import ils
from demircf.planning.costs import FAC_ALPHA
from demircf.planning.routing import construct_route, improve, route_length
from demircf.planning.tsplib import load_tsplib

DEFAULT_DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "tsplib"
REPAIR_KICKS = ils.KICKS
"""Most double-bridge kicks of the iterated repair (`demircf tsp --improve`'s default)."""
REPAIR_SECONDS = ils.SECONDS
"""Wall-clock budget of the iterated repair (`demircf tsp --improve`'s default)."""
REPAIR_TARGET = 0.5
"""The repaired route's largest accepted deviation from the optimum, in percent."""
TOLERANCE_PERCENT = 0.5
"""Largest accepted gap between our plain FAC length and the thesis's, in percent."""

THESIS_TABLE_5_1: tuple[tuple[str, float, float], ...] = (
    ("att48", 33537.83, 31470.4),
    ("eil51", 444.01, 413.51),
    ("berlin52", 8104.99, 7305.38),
    ("eil101", 725.31, 629.38),
)
"""(instance, FAC length, optimum) as printed in Table 5.1."""


@dataclass(frozen=True)
class TourLengths:
    """One instance of Table 5.1: the thesis's figures beside ours."""

    instance: str
    n: int
    thesis_fac: float
    fac: float
    fac_improved: float
    fac_repaired: float
    cc: float
    optimum: float
    repair_seconds: float = 0.0

    @property
    def fac_vs_thesis(self) -> float:
        """Our plain FAC length relative to the thesis's, in percent."""
        return percent_above(self.fac, self.thesis_fac)

    def deviations(self) -> dict[str, float]:
        """Deviation from the thesis's optimum of every length, in percent."""
        return {
            "thesis_fac_dev": percent_above(self.thesis_fac, self.optimum),
            "fac_dev": percent_above(self.fac, self.optimum),
            "fac_improved_dev": percent_above(self.fac_improved, self.optimum),
            "fac_repaired_dev": percent_above(self.fac_repaired, self.optimum),
            "cc_dev": percent_above(self.cc, self.optimum),
        }

    def record(self) -> dict[str, str | int | float]:
        """Flat record for the JSON and CSV outputs."""
        return {**asdict(self), "fac_vs_thesis": self.fac_vs_thesis, **self.deviations()}


def percent_above(value: float, reference: float) -> float:
    """How far `value` lies above `reference`, in percent of `reference`."""
    return 100.0 * (value - reference) / reference


def measure(data: Path) -> list[TourLengths]:
    """Route every Table 5.1 instance with FAC, FAC + improve, FAC + repair and CC."""
    rows = []
    for name, thesis_fac, optimum in THESIS_TABLE_5_1:
        points = load_tsplib(data / f"{name}.tsp").points
        fac_route = construct_route(points, "fac", FAC_ALPHA)
        started = time.perf_counter()
        repaired = ils.repair(points, fac_route, REPAIR_KICKS, 0, REPAIR_SECONDS).route
        seconds = time.perf_counter() - started
        rows.append(
            TourLengths(
                instance=name,
                n=len(points),
                thesis_fac=thesis_fac,
                fac=route_length(points, fac_route),
                fac_improved=route_length(points, improve(points, fac_route)),
                fac_repaired=route_length(points, repaired),
                cc=route_length(points, construct_route(points, "cc")),
                optimum=optimum,
                repair_seconds=seconds,
            )
        )
    return rows


def render(rows: Sequence[TourLengths]) -> str:
    """Table 5.1 as aligned text: the lengths, then their deviations from the optimum."""
    lengths = (
        f"{'instance':<10}{'n':>4}{'thesis FAC':>12}{'our FAC':>11}{'vs thesis':>11}"
        f"{'our FAC+improve':>17}{'our FAC+repair':>16}{'our CC':>11}{'optimum':>11}"
    )
    deviations = (
        f"{'instance':<10}{'thesis FAC':>12}{'our FAC':>11}{'our FAC+improve':>17}"
        f"{'our FAC+repair':>16}{'our CC':>11}{'repair s':>10}"
    )
    lines = [
        f"Table 5.1: one robot, open loop from node 1, Euclidean distances, alpha = {FAC_ALPHA}",
        "",
        "route length",
        lengths,
        "-" * len(lengths),
    ]
    for row in rows:
        lines.append(
            f"{row.instance:<10}{row.n:>4}{row.thesis_fac:>12.2f}{row.fac:>11.2f}"
            f"{_signed(row.fac_vs_thesis):>11}{row.fac_improved:>17.2f}"
            f"{row.fac_repaired:>16.2f}{row.cc:>11.2f}"
            f"{row.optimum:>11.2f}"
        )
    lines += ["", "deviation from the thesis's optimum", deviations, "-" * len(deviations)]
    for row in rows:
        dev = row.deviations()
        lines.append(
            f"{row.instance:<10}{_signed(dev['thesis_fac_dev']):>12}{_signed(dev['fac_dev']):>11}"
            f"{_signed(dev['fac_improved_dev']):>17}{_signed(dev['fac_repaired_dev']):>16}"
            f"{_signed(dev['cc_dev']):>11}{row.repair_seconds:>10.2f}"
        )
    lines += [
        "",
        "thesis FAC and optimum: Table 5.1 (which truncates its deviations to 6.5, 7.37, "
        "10.94, 15.24).",
        "our FAC+improve: our FAC route repaired by 2-opt and Or-opt to a local optimum.",
        "our FAC+repair: demircf tsp --improve, an iterated local search (2-opt, Or-opt "
        f"and Or-3opt over nearest neighbours) from at most {REPAIR_KICKS} segment-local "
        f"double-bridge kicks within {REPAIR_SECONDS:g} s, seed 0; repair s: its wall time.",
    ]
    return "\n".join(lines)


def _signed(percent: float) -> str:
    """A percentage with its sign and two decimals, never '-0.00%'."""
    return f"{round(percent, 2) + 0.0:+.2f}%"


def write_plot(rows: Sequence[TourLengths], path: Path) -> bool:
    """Bar chart of the deviations from the optimum; False if matplotlib is missing."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    series = {
        "thesis FAC": "thesis_fac_dev",
        "our FAC": "fac_dev",
        "our FAC + improve": "fac_improved_dev",
        "our FAC + repair": "fac_repaired_dev",
        "our CC": "cc_dev",
    }
    width = 0.8 / len(series)
    figure, axes = plt.subplots(figsize=(8, 4.5))
    for offset, (label, key) in enumerate(series.items()):
        values = [row.deviations()[key] for row in rows]
        positions = [index + (offset - (len(series) - 1) / 2) * width for index in range(len(rows))]
        axes.bar(positions, values, width, label=label)
    axes.set_xticks(range(len(rows)), [row.instance for row in rows])
    axes.set_ylabel("deviation from the optimum (%)")
    axes.set_title("Table 5.1: open-loop single-robot routes on TSPLIB")
    axes.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return True


def build_parser() -> argparse.ArgumentParser:
    """Command-line options of the benchmark."""
    parser = argparse.ArgumentParser(
        description="Reproduce thesis Table 5.1 (FAC on att48, eil51, berlin52, eil101).",
        epilog=(
            f"Exit status 1 if our plain FAC is more than {TOLERANCE_PERCENT}% off the "
            "thesis's length on an instance, 2 if an instance cannot be read."
        ),
    )
    parser.add_argument(
        "--data",
        type=Path,
        metavar="DIR",
        default=DEFAULT_DATA,
        help="folder holding the .tsp files (default: ../shared/data/tsplib from the repo root)",
    )
    parser.add_argument("--json", type=Path, metavar="FILE", help="also write the rows as JSON")
    parser.add_argument("--csv", type=Path, metavar="FILE", help="also write the rows as CSV")
    parser.add_argument(
        "--plot", type=Path, metavar="FILE", help="also write a PNG bar chart (needs matplotlib)"
    )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the benchmark, print the table, write the requested files."""
    args = build_parser().parse_args(argv)
    try:
        rows = measure(args.data)
    except ValueError as err:
        print(f"bench/tsp_table.py: {err}", file=sys.stderr)
        return 2
    print(render(rows))
    records = [row.record() for row in rows]
    if args.json:
        args.json.write_text(json.dumps(records, indent=2) + "\n", encoding="utf-8")
    if args.csv:
        with args.csv.open("w", newline="", encoding="utf-8") as handle:
            writer = csv.DictWriter(handle, fieldnames=list(records[0]))
            writer.writeheader()
            writer.writerows(records)
    if args.plot and not write_plot(rows, args.plot):
        print("bench/tsp_table.py: matplotlib is not installed, no plot written", file=sys.stderr)
    off = [row.instance for row in rows if abs(row.fac_vs_thesis) > TOLERANCE_PERCENT]
    if off:
        print(f"our FAC is more than {TOLERANCE_PERCENT}% off the thesis on: {', '.join(off)}")
        return 1
    far = [r.instance for r in rows if r.deviations()["fac_repaired_dev"] > REPAIR_TARGET]
    if far:
        print(f"the repaired route is more than {REPAIR_TARGET}% above the optimum on: {far}")
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
