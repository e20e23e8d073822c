"""The trace a run writes (demircf/runtime/trace.py, docs/trace-format.md): the mapping of
agent steps to the lines TraceDemircf.tla matches, and the Python check of those lines
against the generated tables (`table_problems`).

The golden traces of tests/fixtures/traces/ are what five corpus schedules write today,
byte for byte: a crash, lost and duplicated copies, a coalition swap and an untraversable
task among them. Each is a behaviour of the spec (checked with TLC below). A change of
the trace format changes them; then run this file as a script to write them again, and
check them with `demircf check-trace`.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import pytest

from demircf.harness.sandbox import Schedule, run
from demircf.runtime.trace import NO_ROW, TraceError, read_trace, table_problems
from demircf.verify.tracecheck import check_trace

TESTS = Path(__file__).resolve().parent
CORPUS = TESTS / "corpus"
GOLDEN = TESTS / "fixtures" / "traces"
NAMES = sorted(p.stem for p in GOLDEN.glob("*.jsonl"))


def write(name: str, path: Path) -> None:
    """The trace of corpus schedule `name` at `path`."""
    run(Schedule.load(CORPUS / f"{name}.json"), trace=path)


def test_the_golden_traces_cover_what_the_format_maps() -> None:
    lines = [line for name in NAMES for line in read_trace(GOLDEN / f"{name}.jsonl")[1]]
    actions = {line["action"] for line in lines}
    assert {"RobotCrash", "RobotReceive", "RobotFindUnachievable"} <= actions
    assert any(line.get("dup") for line in lines)
    assert any(line.get("lost") for line in lines)
    assert any(line.get("heard") for line in lines)
    assert len(NAMES) == 5


@pytest.mark.parametrize("name", NAMES)
def test_a_run_writes_its_golden_trace(name: str, tmp_path: Path) -> None:
    write(name, tmp_path / "trace.jsonl")
    assert (tmp_path / "trace.jsonl").read_bytes() == (GOLDEN / f"{name}.jsonl").read_bytes(), (
        f"the trace of {name} changed: if on purpose, run `python tests/test_trace_format.py`"
    )


@pytest.mark.usefixtures("tlc")
@pytest.mark.parametrize("name", NAMES)
def test_a_golden_trace_is_a_behaviour_of_the_spec(name: str) -> None:
    result = check_trace(GOLDEN / f"{name}.jsonl")
    assert result.ok, result.describe()


def test_the_golden_steps_are_runs_of_the_generated_tables() -> None:
    for name in NAMES:
        assert table_problems(read_trace(GOLDEN / f"{name}.jsonl")[1]) == [], name


def steps_line(*steps: dict[str, str], heard: tuple[dict[str, str], ...] = ()) -> dict:
    return {"robot": "R1", "action": "RobotReceive", "steps": list(steps), "heard": list(heard)}


def step(frm: str, on: str, guard: str, to: str, task: str = "t0") -> dict[str, str]:
    return {"task": task, "from": frm, "on": on, "guard": guard, "to": to}


def test_table_problems_names_each_step_that_is_no_row_and_each_broken_chain() -> None:
    lines = [
        steps_line(step("available", "Select", "Always", "self_auctioned")),
        steps_line(step("self_auctioned", "AuctionWon", "Always", "achieved")),
        steps_line(step("achieved", "RecvAuction", NO_ROW, "available")),
        steps_line(step("self_inexec", "Achieve", "Always", "achieved")),
        steps_line(step("available", "Select", "Always", "self_auctioned", task="t1")),
    ]
    assert table_problems(lines) == [
        "line 3: self_auctioned -AuctionWon-> achieved is no row",
        "line 4: an ignored RecvAuction changed achieved",
        "line 5: ('R1', 't0') was available, not self_inexec",
    ]


def test_table_problems_checks_the_robot_model_rows_and_chains() -> None:
    def heard(frm: str, on: str, to: str) -> dict[str, str]:
        return {"about": "R2", "from": frm, "on": on, "to": to}

    good = [steps_line(heard=(heard("idle", "Silence", "failed"),))]
    assert table_problems(good) == []
    bad = [
        steps_line(heard=(heard("idle", "Silence", "idle"),)),
        steps_line(heard=(heard("failed", "Silence", "failed"),)),
    ]
    assert table_problems(bad) == [
        "line 2: idle -Silence-> idle is no robot row",
        "line 3: ('R1', 'R2') was idle, not failed",
    ]


def test_read_trace_names_what_is_wrong_with_a_file(tmp_path: Path) -> None:
    path = tmp_path / "trace.jsonl"
    head = {"format": "demircf-trace", "version": 1}
    cases = [
        ("", "trace.jsonl:1: no demircf-trace header (written by an older version?)"),
        ("[1]\n", "trace.jsonl:1: not a JSON object"),
        ('{"a": 1}\n{\n', "trace.jsonl:2: not JSON: Expecting property name"),
        (json.dumps({**head, "version": 9}), "trace.jsonl:1: trace format version 9, this "),
        (json.dumps(head) + '\n{"robot": "R1", "action": 3}\n', "trace.jsonl:2: field 'action'"),
        (json.dumps(head) + '\n{"action": "RobotCrash"}\n', "trace.jsonl:2: field 'robot'"),
    ]
    for text, message in cases:
        path.write_text(text, encoding="utf-8")
        with pytest.raises(TraceError, match=re.escape(message)):
            read_trace(path)
    with pytest.raises(TraceError, match="cannot read: No such file"):
        read_trace(tmp_path / "missing.jsonl")
    path.write_text(json.dumps(head) + '\n{"robot": "R1", "action": "RobotCrash"}\n')
    assert read_trace(path) == (head, [{"robot": "R1", "action": "RobotCrash"}])


if __name__ == "__main__":
    for name in NAMES if len(sys.argv) < 2 else sys.argv[1:]:
        write(name, GOLDEN / f"{name}.jsonl")
        print(f"wrote {GOLDEN / f'{name}.jsonl'}")
