"""A seeded campaign of random fault schedules, for spec coverage and trace validation.

`random_schedule` draws what the Hypothesis strategy of tests/test_fuzz_protocol.py
draws (2-3 robots with capabilities, 1-3 tasks with hard dependencies and reqno up to
2, a cost table, an untraversable task, up to 60 adversary steps), from a
`random.Random`, so that campaign k of seed s is always the same schedule.
`guided_campaign` mutates the schedules that took new task-table rows, as a
coverage-guided fuzzer does.
"""

from __future__ import annotations

import random
from collections.abc import Callable

from demircf.harness.sandbox import SandboxSetup, Schedule, TaskDef

CAPS = ("A", "B")


def random_scenario(rng: random.Random) -> SandboxSetup:
    """2-3 robots, 1-3 tasks, distinct-enough costs, maybe one untraversable task."""
    robots = {
        f"R{i + 1}": tuple(sorted(set(rng.sample(CAPS, rng.randint(1, len(CAPS))))))
        for i in range(rng.randint(2, 3))
    }
    tasks = []
    for task_id in range(rng.randint(1, 3)):
        cap = rng.choice(CAPS)
        capable = sum(cap in caps for caps in robots.values())
        if capable == 0:
            cap = robots["R1"][0]
            capable = sum(cap in caps for caps in robots.values())
        reqno = rng.randint(1, min(2, capable))
        hard = tuple(sorted({h for h in range(task_id) if rng.random() < 0.4}))
        tasks.append(TaskDef(task_id, (cap,), reqno, hard))
    costs = {robot: {t.id: rng.randint(1, 20) for t in tasks} for robot in robots}
    untraversable = {rng.choice(tasks).id} if rng.random() < 0.2 else set()
    return SandboxSetup(robots, tuple(tasks), costs, frozenset(untraversable), rng.randint(1, 12))


_OPS = (
    ("deliver", 3),
    ("drop", 1),
    ("dup", 1),
    ("crash", 0.3),
    ("tick", 2),
    ("advance", 1),
    ("suspect", 0.5),
    ("fire", 0.5),
    ("abandon", 0.3),
)


def random_steps(rng: random.Random, count: int) -> list[list[int | str]]:
    """`count` adversary steps, weighted as the fuzzer's."""
    names = [op for op, _ in _OPS]
    weights = [w for _, w in _OPS]
    steps: list[list[int | str]] = []
    for _ in range(count):
        op = rng.choices(names, weights)[0]
        match op:
            case "deliver" | "drop" | "dup":
                steps.append([op, rng.randint(0, 50)])
            case "crash" | "tick" | "abandon":
                steps.append([op, rng.randint(0, 2)])
            case "advance":
                steps.append([op, rng.randint(1, 25)])
            case _:
                steps.append([op, rng.randint(0, 2), rng.randint(0, 2)])
    return steps


def random_schedule(seed: int, index: int, max_steps: int = 60) -> Schedule:
    """Schedule `index` of the campaign of `seed`, with up to `max_steps` steps."""
    rng = random.Random(f"campaign:{seed}:{index}:{max_steps}")
    return Schedule(random_scenario(rng), random_steps(rng, rng.randint(0, max_steps)))


def mutate(schedule: Schedule, rng: random.Random) -> Schedule:
    """`schedule` with 1-4 edits: a step removed, or 1-5 random steps inserted."""
    steps = [list(s) for s in schedule.steps]
    for _ in range(rng.randint(1, 4)):
        at = rng.randint(0, len(steps))
        if steps and rng.random() < 0.5:
            del steps[min(at, len(steps) - 1)]
        else:
            steps[at:at] = random_steps(rng, rng.randint(1, 5))
    return Schedule(schedule.scenario, steps)


def guided_campaign(
    seed: int,
    count: int,
    rows_of: Callable[[Schedule, int], set[tuple[str, ...]]],
) -> list[int]:
    """A coverage-guided campaign of `count` schedules: mostly mutants of the
    schedules that took a task-table row none before had taken, else fresh random ones
    (of up to 80 steps). `rows_of(schedule, index)` runs schedule `index` and returns
    the rows it took; the indices of the schedules that found new rows are returned."""
    rng = random.Random(f"guided:{seed}")
    pool: list[Schedule] = []
    seen: set[tuple[str, ...]] = set()
    kept: list[int] = []
    for index in range(count):
        if pool and rng.random() < 0.7:
            schedule = mutate(rng.choice(pool), rng)
        else:
            schedule = random_schedule(seed, index, 80)
        found = rows_of(schedule, index)
        if found - seen:
            seen |= found
            pool.append(schedule)
            kept.append(index)
    return kept
