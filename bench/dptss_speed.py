"""Time one DPTSS decision (Algorithm 9) on random missions of 10, 100 and 1000 tasks.

Each mission is a random DAG drawn from the seed: ten robots with random capability
sets over four capabilities, tasks needing one or two capabilities and up to three
robots, up to three hard or soft dependencies on recent earlier tasks, and consumable
requirements. The deciding robot believes about a fifth of the tasks achieved, some in
execution or auctioned by others, and knows its cost of every task it suits. A
decision is `demircf.runtime.dptss.decide` from the beliefs to the `Decision`, the task sets,
critical list, priority list and capacity check included. The aim is under 1 ms for
100 tasks.

    .venv/bin/python bench/dptss_speed.py [--sizes 10 100 1000] [--rule ECT | --all-rules]
                                    [--seed S] [--repeat R] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import platform
import random
import statistics
import sys
import timeit
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

from demircf.mission.model import Dependency, DepKind, Mission, RelInfo, Robot, Task
from demircf.runtime.dptss import Beliefs, decide
from demircf.runtime.priority import DEFAULT_RULE, RULES, check_rule

CAPABILITIES = ("SONAR", "CAMERA", "GRIPPER", "BRUSH")
TEAM_SIZE = 10
AIM_SECONDS = 1e-3
"""The target for one decision on the 100-task mission."""


def random_mission(tasks: int, rng: random.Random) -> Mission:
    """A random mission DAG of `tasks` tasks and `TEAM_SIZE` robots."""
    team = [
        Robot(
            f"R{index}",
            frozenset(rng.sample(CAPABILITIES, rng.randint(2, 3))),
            speed=1.0,
            start=(rng.uniform(0, 100), rng.uniform(0, 100)),
            capacity=10.0 * tasks,
        )
        for index in range(TEAM_SIZE)
    ]
    listed: list[Task] = []
    for task_id in range(tasks):
        reqcap = frozenset(rng.sample(CAPABILITIES, rng.choice((1, 1, 2))))
        suitable = sum(1 for robot in team if robot.suits(Task(task_id, "T", reqcap)))
        if suitable == 0:
            reqcap = frozenset(sorted(team[0].capabilities)[:1])
            suitable = sum(1 for robot in team if reqcap <= robot.capabilities)
        earlier = range(max(0, task_id - 20), task_id)
        deps = rng.sample(earlier, min(len(earlier), rng.randint(0, 3)))
        listed.append(
            Task(
                task_id,
                "T",
                reqcap,
                tuple(Dependency(dep, rng.choice((DepKind.HARD, DepKind.SOFT))) for dep in deps),
                rng.randint(1, min(3, suitable)),
                RelInfo(reqcs=rng.uniform(0, 5)),
            )
        )
    return Mission(listed, team, CAPABILITIES)


def random_beliefs(mission: Mission, rng: random.Random) -> Beliefs:
    """Beliefs of the first robot part-way through the mission."""
    me = mission.robots[0]
    order = mission.topological_order()
    states: dict[int, str] = {}
    for task_id in order[: len(order) // 5]:
        states[task_id] = "achieved"
    for task_id in order[len(order) // 5 :]:
        draw = rng.random()
        if draw < 0.05:
            states[task_id] = "others_inexec"
        elif draw < 0.10:
            states[task_id] = "others_auctioned"
    costs = {
        task.id: rng.uniform(1, 100)
        for task in mission.tasks
        if me.suits(task) and states.get(task.id) != "achieved"
    }
    coalitions = {
        task_id: rng.uniform(1, 100)
        for task_id, state in states.items()
        if state == "others_inexec"
    }
    return Beliefs(
        mission,
        me.id,
        states=states,
        costs=costs,
        capacity=me.capacity,
        coalitions=coalitions,
    )


@dataclass(frozen=True)
class DecisionTiming:
    """Timing of one decision on one mission size under one rule."""

    tasks: int
    arcs: int
    rule: str
    eligible: int
    active: int
    critical: int
    decision: str
    runs: int
    median_us: float
    min_us: float


def measure(size: int, rule: str, seed: int, repeat: int) -> DecisionTiming:
    """Time `decide` on the random mission of `size` tasks drawn from `seed`."""
    rng = random.Random(f"{seed}/{size}")
    mission = random_mission(size, rng)
    beliefs = random_beliefs(mission, rng)
    decision = decide(beliefs, rule)
    timer = timeit.Timer(lambda: decide(beliefs, rule))
    number, _ = timer.autorange()
    per_call = [total / number for total in timer.repeat(repeat, number)]
    sets = decision.schedule.sets
    return DecisionTiming(
        tasks=size,
        arcs=sum(len(task.deplist) for task in mission.tasks),
        rule=rule,
        eligible=len(sets.eligible),
        active=len(sets.active),
        critical=len(sets.critical),
        decision=f"{decision.choice} {'' if decision.task is None else decision.task}".strip(),
        runs=number * repeat,
        median_us=1e6 * statistics.median(per_call),
        min_us=1e6 * min(per_call),
    )


def render(rows: Sequence[DecisionTiming]) -> str:
    """The timings as an aligned table."""
    header = (
        f"{'tasks':>6}{'arcs':>6}{'rule':>6}{'eligible':>10}{'active':>8}{'critical':>10}"
        f"{'decision':>14}{'runs':>8}{'median µs':>11}{'min µs':>9}"
    )
    lines = [
        f"One DPTSS decision (Algorithm 9), {TEAM_SIZE} robots; Python {platform.python_version()}",
        "",
        header,
        "-" * len(header),
    ]
    for row in rows:
        lines.append(
            f"{row.tasks:>6}{row.arcs:>6}{row.rule:>6}{row.eligible:>10}{row.active:>8}"
            f"{row.critical:>10}{row.decision:>14}{row.runs:>8}{row.median_us:>11.1f}"
            f"{row.min_us:>9.1f}"
        )
    hundred = [row.median_us for row in rows if row.tasks == 100]
    if hundred:
        verdict = "met" if max(hundred) < 1e6 * AIM_SECONDS else "missed"
        lines += ["", f"aim: under {1e3 * AIM_SECONDS:g} ms for 100 tasks: {verdict}"]
    return "\n".join(lines)


def build_parser() -> argparse.ArgumentParser:
    """Command-line options of the benchmark."""
    parser = argparse.ArgumentParser(
        description="Time one DPTSS decision on random missions (aim: < 1 ms for 100 tasks).",
    )
    parser.add_argument(
        "--sizes",
        type=int,
        nargs="+",
        default=[10, 100, 1000],
        metavar="N",
        help="mission sizes in tasks (default: 10 100 1000)",
    )
    rules = parser.add_mutually_exclusive_group()
    rules.add_argument(
        "--rule",
        type=check_rule,
        default=DEFAULT_RULE,
        help=f"priority rule of §4.5.1.2 (default: {DEFAULT_RULE}; one of {', '.join(RULES)})",
    )
    rules.add_argument("--all-rules", action="store_true", help="time every priority rule")
    parser.add_argument("--seed", type=int, default=0, help="seed of the random missions")
    parser.add_argument(
        "--repeat", type=int, default=7, help="timing repetitions per row (default: 7)"
    )
    parser.add_argument("--json", type=Path, metavar="FILE", help="also write the rows as JSON")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the benchmark, print the table, write the JSON file if asked."""
    args = build_parser().parse_args(argv)
    if any(size < 1 for size in args.sizes) or args.repeat < 1:
        print("bench/dptss_speed.py: sizes and --repeat must be at least 1", file=sys.stderr)
        return 2
    chosen = RULES if args.all_rules else (args.rule,)
    rows = [measure(size, rule, args.seed, args.repeat) for size in args.sizes for rule in chosen]
    print(render(rows))
    if args.json:
        record = {
            "benchmark": "dptss-decision",
            "team_size": TEAM_SIZE,
            "seed": args.seed,
            "python": platform.python_version(),
            "rows": [asdict(row) for row in rows],
        }
        args.json.write_text(json.dumps(record, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
