"""The agent's `TaskIndex` (tasks by task-model state and armed timer) against a scan of
every task model, through runs and through direct writes; and the whole-system
speed bench's command line and page (`bench/system_speed.py`)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from bench import system_speed
from demircf.runtime.agent import RobotAgent, TaskBelief, TaskIndex
from generated.task_fsm import TaskState, TaskTimer
from sim.outputs import Overrides, prepare
from sim.runner import Run, achieved_tasks

SCENARIOS = Path(__file__).parent.parent / "scenarios"


def _scanned(agent: RobotAgent) -> tuple[dict[TaskState, set[int]], set[int]]:
    by_state: dict[TaskState, set[int]] = {state: set() for state in TaskState}
    for task, belief in agent.tasks.items():
        by_state[belief.state].add(task)
    return by_state, {t for t, b in agent.tasks.items() if b.timer is not None}


def _check(run: Run) -> None:
    for name in run.alive:
        agent = run.agents[name]
        by_state, timed = _scanned(agent)
        assert agent.index.by_state == by_state, name
        assert agent.index.timed == timed, name
        assert list(agent.index.rank) == list(agent.tasks), name
        exclusive = agent.index.where({TaskState.SELF_AUCTIONED, TaskState.AWARDED})
        assert exclusive == [
            t
            for t, b in agent.tasks.items()
            if b.state in (TaskState.SELF_AUCTIONED, TaskState.AWARDED)
        ]


@pytest.mark.parametrize(
    ("scenario", "loss", "limit", "reached"),
    [
        ("reference.yaml", 0.2, 25.0, TaskState.OTHERS_INEXEC),  # R2 crashes at 18 s
        ("walled_target.yaml", 0.0, 50.0, TaskState.UNACHIEVABLE),  # found at 43.9 s
        ("fig7_3_s2.yaml", 0.25, None, TaskState.SELF_INEXEC_WAIT_SYNC),
    ],
)
def test_the_index_agrees_with_a_scan_at_every_tick(
    scenario: str, loss: float, limit: float | None, reached: TaskState
) -> None:
    """A crash (reference), a task found unachievable (walled target) and a coalition
    under loss (Fig. 7.3, scenario 2): after every third tick the index holds what a
    scan of every task model finds."""
    run = Run(prepare(SCENARIOS / scenario, Overrides(loss=loss, time_limit=limit)), 1)
    ticks: list[float] = []
    seen: set[TaskState] = set()

    def observe(state: Run) -> None:
        if len(ticks) % 3 == 0:  # every third tick keeps the test fast
            _check(state)
        ticks.append(state.now)
        seen.update(b.state for a in state.agents.values() for b in a.tasks.values())

    run.observer = observe
    result = run.run()
    assert len(ticks) > 10 and reached in seen
    assert result.summary["tasks_achieved"] >= 1
    for name in run.alive:
        assert achieved_tasks(run.agents[name]) == {
            t for t, b in run.agents[name].tasks.items() if b.state is TaskState.ACHIEVED
        }


def test_writing_a_belief_moves_it_in_the_index() -> None:
    """Tests and stand-ins set `state` and `timer` directly: the index follows."""
    index = TaskIndex()
    beliefs = {task: TaskBelief() for task in (5, 2, 9)}
    for task, belief in beliefs.items():
        index.add(task, belief)
    assert index.where({TaskState.AVAILABLE}) == [5, 2, 9]  # the order learnt, not by id
    beliefs[2].state = TaskState.SELF_AUCTIONED
    beliefs[9].state = TaskState.SELF_AUCTIONED
    assert index.where({TaskState.SELF_AUCTIONED}) == [2, 9]
    assert index.where({TaskState.AVAILABLE}) == [5]
    assert index.any_in({TaskState.SELF_AUCTIONED}) and not index.any_in({TaskState.ACHIEVED})
    beliefs[5].timer = TaskTimer.HOLDER_TIMEOUT
    assert index.timed == {5}
    beliefs[5].timer = None
    assert index.timed == set()
    loose = TaskBelief(TaskState.AWARDED, "R1", TaskTimer.SYNC_TIMEOUT, 3.0)
    loose.state = TaskState.ACHIEVED  # not indexed: a mirror's belief
    assert loose == TaskBelief(TaskState.ACHIEVED, "R1", TaskTimer.SYNC_TIMEOUT, 3.0)
    assert "ACHIEVED" in repr(loose).upper()


def test_system_speed_replays_its_json_and_rejects_bad_input(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A 3-robot team for 2 simulated seconds, its JSON replayed into the same page."""
    out, page = tmp_path / "speed.json", tmp_path / "speed.md"
    argv = ["--robots", "3", "--bid", "cc", "--sim-seconds", "2", "--json", str(out)]
    assert system_speed.main([*argv, "--markdown", str(page)]) == 0
    (row,) = json.loads(out.read_text())
    assert row["robots"] == 3 and row["sim_s"] == pytest.approx(2.0)
    assert row["handled"] > 0 and row["receive_mean_us"] > 0 and row["copy_bound"] > 0
    assert set(row["shares"]) == {*system_speed.PARTS, "runner"}
    assert sum(row["shares"].values()) == pytest.approx(1.0, abs=1e-3)
    again = tmp_path / "again.md"
    assert system_speed.main(["--replay", str(out), "--markdown", str(again)]) == 0
    assert again.read_text() == page.read_text()
    capsys.readouterr()
    bad = tmp_path / "bad.json"
    bad.write_text("[{")
    assert system_speed.main(["--replay", str(bad)]) == 2
    assert "bad.json:1: not JSON" in capsys.readouterr().err
    bad.write_text('[{"robots": 3}]')
    assert system_speed.main(["--replay", str(bad)]) == 2
    assert "row 0" in capsys.readouterr().err
    assert system_speed.main(["--replay", str(tmp_path / "none.json")]) == 2
    assert system_speed.main(["--sim-seconds", "0"]) == 2
