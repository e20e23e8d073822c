"""Regression schedules of tests/corpus/ (JSON, as `demircf replay` reads them).

Each must pass on the real agents.  join_swap_unsynced.json is the schedule with which
the fuzzer found a defect of the spec itself: a leader that swapped in a cheaper joiner
kept executing before the joiner's SYNCHRONIZATION (SyncBeforeJointExecution).  The spec
now sends the leader back to waiting for synchronization after the swap.
mutual_suspicion_idle.json is the schedule with which it found that DPTSS selection,
plugged in as is, lost liveness: two robots of a reqno-2 task silent past the threshold
suspect each other, find the task not executable and idle for good
(`demircf.runtime.selection.DptssSelector.decide` now retakes such an IDLE decision).

The schedules with a `note` were written to take rows of the task table that random
schedules rarely reach (a copy that arrives after its sender, or its receiver, moved
on); each note names the rows, as ``from --Event [Guard]--> to``, and the run must take
them (`demircf coverage` counts the corpus).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from demircf.cli.main import main
from demircf.harness.sandbox import Sandbox, Schedule, run
from demircf.runtime.messages import Message
from demircf.runtime.trace import TraceRecorder, read_trace
from demircf.verify.trace_coverage import measure, row_keys
from generated.message_types import MsgType
from generated.task_fsm import TaskState

CORPUS_DIR = Path(__file__).parent / "corpus"
CORPUS = sorted(CORPUS_DIR.glob("*.json"))
NOTED = [p for p in CORPUS if Schedule.load(p).note]
ROW = re.compile(r"(\w+) --(\w+)(?: \[(\w+)\])?--> (\w+)")
"""A task-table row as a note names it; no guard means `Always`."""


@pytest.mark.parametrize("path", CORPUS, ids=[p.stem for p in CORPUS])
def test_corpus_schedule_passes(path: Path) -> None:
    outcome = run(Schedule.load(path))
    assert outcome.ok, outcome.violations


@pytest.mark.parametrize("path", NOTED, ids=[p.stem for p in NOTED])
def test_a_noted_schedule_takes_the_rows_its_note_names(path: Path, tmp_path: Path) -> None:
    schedule = Schedule.load(path)
    named = [(m[1], m[2], m[3] or "Always", m[4]) for m in ROW.finditer(schedule.note)]
    assert named and set(named) <= set(row_keys())
    run(schedule, trace=tmp_path / "trace.jsonl")
    taken = measure([read_trace(tmp_path / "trace.jsonl")[1]]).rows
    assert [r for r in named if not taken[r]] == []


def test_abandon_gives_up_only_a_task_worked_on() -> None:
    recorder = TraceRecorder()
    path = CORPUS_DIR / "abandoned_before_synchronization.json"
    box = Sandbox(Schedule.load(path).scenario, recorder=recorder)
    box.apply(["abandon", 0])
    box.apply(["tick", 0])
    box.apply(["abandon", 0])
    assert box.agents["R1"].tasks[0].state is TaskState.SELF_AUCTIONED
    assert [line["action"] for line in recorder.lines] == ["RobotSelectTask"]


class SwapWatch(Sandbox):
    """A sandbox that records the leader's task state whenever it accepts a joiner."""

    swaps: list[TaskState]

    def _send(self, out: list[Message]) -> None:
        for msg in out:
            if msg.type is MsgType.JOIN_ACCEPT:
                self.swaps.append(self.agents[msg.src].tasks[msg.task].state)
        super()._send(out)


def test_join_swap_resynchronizes_before_joint_execution() -> None:
    box = SwapWatch(Schedule.load(CORPUS_DIR / "join_swap_unsynced.json").scenario)
    box.swaps = []
    assert box.heal() == []
    assert box.swaps and all(s is TaskState.SELF_INEXEC_WAIT_SYNC for s in box.swaps)


def test_replay_command(capsys: pytest.CaptureFixture[str]) -> None:
    path = str(CORPUS_DIR / "join_swap_unsynced.json")
    assert main(["replay", path]) == 0
    assert "no violation" in capsys.readouterr().out
    assert main(["replay", str(CORPUS_DIR / "missing.json")]) == 2


def test_replay_names_a_missing_field(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text('{"steps": []}')
    assert main(["replay", str(bad)]) == 2
    assert "missing field 'robots'" in capsys.readouterr().err
