"""Simulated seconds per wall second of the Box2D world with robots moving under GoTo.

Each team moves in a 10 m x 10 m world with four wall obstacles: 70 mm robots (the
thesis's Khepera II, §5.5.4) at 0.2 m/s, each sent by `GoTo` to a random free point
and, on arrival or failure, to another, drawn from the seed. Planning (once per
static geometry, then A* per goal), the controllers and the physics are all timed;
there is no rendering, radio or agent. The aim is at least 100x real time for 10
robots.

    .venv/bin/python bench/sim_speed.py [--robots 3 10 50] [--seconds S] [--seed S]
                                        [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import platform
import random
import sys
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

from sim.controllers import ControlOutcome, GoTo
from sim.world import World

SIZE = (10.0, 10.0)
WALLS = ((2.0, 0.0, 2.2, 6.0), (4.5, 4.0, 4.7, 10.0), (7.0, 0.0, 7.2, 6.0), (3.0, 7.5, 4.0, 8.5))
RADIUS = 0.035
SPEED = 0.2
AIM = 100.0
"""Simulated seconds per wall second aimed at for 10 robots."""


@dataclass(frozen=True)
class TeamRunSpeed:
    """One team's run."""

    robots: int
    sim_s: float
    wall_s: float
    steps: int
    goals: int
    step_ms: float
    speedup: float


def free_point(world: World, rng: random.Random) -> tuple[float, float]:
    """A random point at least a robot diameter clear of the walls."""
    while True:
        x, y = rng.uniform(0.2, SIZE[0] - 0.2), rng.uniform(0.2, SIZE[1] - 0.2)
        if not any(
            x0 - 2 * RADIUS < x < x1 + 2 * RADIUS and y0 - 2 * RADIUS < y < y1 + 2 * RADIUS
            for x0, y0, x1, y1 in WALLS
        ):
            return (x, y)


def measure(robots: int, seconds: float, seed: int) -> TeamRunSpeed:
    """Run `robots` robots for `seconds` of simulated time and time it."""
    rng = random.Random(f"{seed}/{robots}")
    world = World(seed=seed, size=SIZE)
    for corners in WALLS:
        world.add_obstacle(rect=corners)
    goals: dict[str, GoTo] = {}
    for index in range(robots):
        id = f"r{index}"
        world.add_robot(id, free_point(world, rng), frozenset(), RADIUS, SPEED, 0.5, mass=0.08)
        goals[id] = GoTo(id, free_point(world, rng))
    reached = 0
    start = time.perf_counter()
    for _ in range(round(seconds / world.dt)):
        for id, go in goals.items():
            if go.step(world).outcome is not ControlOutcome.RUNNING:
                reached += 1
                goals[id] = GoTo(id, free_point(world, rng))
        world.step()
    wall = time.perf_counter() - start
    return TeamRunSpeed(
        robots=robots,
        sim_s=world.time,
        wall_s=wall,
        steps=world.steps,
        goals=reached,
        step_ms=1e3 * wall / world.steps,
        speedup=world.time / wall,
    )


def render(rows: Sequence[TeamRunSpeed]) -> str:
    """The runs as an aligned table."""
    header = (
        f"{'robots':>7}{'sim s':>8}{'wall s':>9}{'steps':>7}{'goals':>7}"
        f"{'ms/step':>9}{'x real time':>13}"
    )
    lines = [
        f"Box2D world, GoTo in {SIZE[0]:g} m x {SIZE[1]:g} m, no rendering; "
        f"Python {platform.python_version()}",
        "",
        header,
        "-" * len(header),
    ]
    for row in rows:
        lines.append(
            f"{row.robots:>7}{row.sim_s:>8.0f}{row.wall_s:>9.2f}{row.steps:>7}{row.goals:>7}"
            f"{row.step_ms:>9.3f}{row.speedup:>13.0f}"
        )
    ten = [row.speedup for row in rows if row.robots == 10]
    if ten:
        verdict = "met" if min(ten) >= AIM else "missed"
        lines += ["", f"aim: at least {AIM:g}x real time for 10 robots: {verdict}"]
    return "\n".join(lines)


def build_parser() -> argparse.ArgumentParser:
    """Command-line options of the benchmark."""
    parser = argparse.ArgumentParser(
        description="Simulated seconds per wall second for teams moving with GoTo "
        "(aim: ≥ 100x real time for 10 robots).",
    )
    parser.add_argument(
        "--robots",
        type=int,
        nargs="+",
        default=[3, 10, 50],
        metavar="N",
        help="team sizes (default: 3 10 50)",
    )
    parser.add_argument(
        "--seconds", type=float, default=120.0, help="simulated seconds per run (default: 120)"
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of the world and the goals")
    parser.add_argument("--json", type=Path, metavar="FILE", help="also write the rows as JSON")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if any(robots < 1 for robots in args.robots) or args.seconds <= 0:
        print("team sizes and seconds must be positive", file=sys.stderr)
        return 2
    rows = [measure(robots, args.seconds, args.seed) for robots in args.robots]
    print(render(rows))
    if args.json is not None:
        record = {"python": platform.python_version(), "rows": [asdict(row) for row in rows]}
        args.json.write_text(json.dumps(record, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
