"""Hypothesis fuzzing of message orderings, losses, duplicates, crashes and timers.

The strategy draws a small scenario and a schedule of adversary steps (demircf.harness.sandbox):
which in-flight copy is delivered, dropped or duplicated, which robot crashes and when,
when the clock advances, when timers fire early and when a robot gives its task up
(a stalled motion). After every step the spec's safety
invariants are checked on the real agents; after the steps, a healing phase with
reliable delivery must achieve every achievable task and make the live robots agree.

`FUZZ_EXAMPLES` sets the number of examples (CI: a bounded default; `make fuzz N=...`),
`FUZZ_PROGRESS=1` shows a progress bar.
A failing schedule is written to `FUZZ_FAILURE` (default `fuzz-failure.json`) for
`demircf replay`.
"""

from __future__ import annotations

import os
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from tqdm import tqdm

from demircf.harness.sandbox import SandboxSetup, Schedule, TaskDef, run

EXAMPLES = int(os.environ.get("FUZZ_EXAMPLES", "1000"))
FAILURE = Path(os.environ.get("FUZZ_FAILURE", "fuzz-failure.json"))
PROGRESS = tqdm(total=EXAMPLES, desc="fuzz", unit="ex") if os.environ.get("FUZZ_PROGRESS") else None
CAPS = ("A", "B")


@st.composite
def scenarios(draw: st.DrawFn) -> SandboxSetup:
    """2-3 robots with capabilities, 1-3 tasks (hard deps on earlier ones), a cost table,
    task switching on or off."""
    n_robots = draw(st.integers(2, 3))
    robots = {
        f"R{i + 1}": tuple(sorted(draw(st.sets(st.sampled_from(CAPS), min_size=1))))
        for i in range(n_robots)
    }
    tasks = []
    for task_id in range(draw(st.integers(1, 3))):
        cap = draw(st.sampled_from(CAPS))
        capable = sum(cap in caps for caps in robots.values())
        if capable == 0:
            cap, capable = robots["R1"][0], sum(robots["R1"][0] in c for c in robots.values())
        reqno = draw(st.integers(1, min(2, capable)))
        hard = tuple(
            sorted(draw(st.sets(st.integers(0, task_id - 1)) if task_id else st.just(set())))
        )
        tasks.append(TaskDef(task_id, (cap,), reqno, hard))
    costs = {robot: {t.id: draw(st.integers(1, 20)) for t in tasks} for robot in robots}
    untraversable = draw(st.sets(st.sampled_from([t.id for t in tasks]), max_size=1))
    work = draw(st.integers(1, 12))
    switching = draw(st.sampled_from([None, 0.0]))  # task switching (RobotTakeOverTask)
    return SandboxSetup(robots, tuple(tasks), costs, frozenset(untraversable), work, switching)


INDEX = st.integers(0, 50)
STEP = st.one_of(
    st.tuples(st.just("deliver"), INDEX),
    st.tuples(st.just("deliver"), INDEX),
    st.tuples(st.just("deliver"), INDEX),
    st.tuples(st.just("drop"), INDEX),
    st.tuples(st.just("dup"), INDEX),
    st.tuples(st.just("crash"), st.integers(0, 2)),
    st.tuples(st.just("tick"), st.integers(0, 2)),
    st.tuples(st.just("tick"), st.integers(0, 2)),
    st.tuples(st.just("advance"), st.integers(1, 25)),
    st.tuples(st.just("suspect"), st.integers(0, 2), st.integers(0, 2)),
    st.tuples(st.just("fire"), st.integers(0, 2), st.integers(0, 2)),
    st.tuples(st.just("abandon"), st.integers(0, 2)),
).map(list)


@st.composite
def schedules(draw: st.DrawFn, scenario: st.SearchStrategy[SandboxSetup] | None = None) -> Schedule:
    """A scenario (drawn by `scenarios` unless given) and up to 60 adversary steps."""
    chosen = scenarios() if scenario is None else scenario
    return Schedule(draw(chosen), draw(st.lists(STEP, max_size=60)))


def check(schedule: Schedule) -> None:
    """Run `schedule`; on a violation save it to `FAILURE` and fail."""
    outcome = run(schedule)
    if PROGRESS is not None:
        PROGRESS.update()
    if not outcome.ok:
        schedule.save(FAILURE)
        raise AssertionError(f"step {outcome.step}: {outcome.violations}; saved to {FAILURE}")


@settings(
    max_examples=EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(schedules())
def test_fuzz_safety_and_healing(schedule: Schedule) -> None:
    check(schedule)
