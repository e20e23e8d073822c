"""Trace validation with TLC (spec/TraceDemircf.tla): real runs are behaviours of the
spec, and runtime mutants are rejected at the line where they diverge.

Each mutant is a `RobotAgent` subclass with one defect the issue names; it runs a
schedule that reaches the defect, and check-trace must reject the trace at the line of
the faulty action, naming that action.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from demircf.cli.main import main
from demircf.harness.sandbox import Sandbox, SandboxSetup, Schedule, TaskDef, run
from demircf.runtime import operators
from demircf.runtime.agent import RobotAgent
from demircf.runtime.messages import Message
from demircf.runtime.trace import TraceRecorder, header, read_trace, write_trace
from demircf.verify import tracecheck
from demircf.verify.tlc import TlcResult
from demircf.verify.tracecheck import CheckResult, cfg_text, check_trace, constants
from generated.message_types import MsgType
from generated.task_fsm import LocalTaskEvent, TaskState

CORPUS = Path(__file__).parent / "corpus"
SPEC = Path(__file__).parent.parent / "spec"


needs_tlc = pytest.mark.usefixtures("tlc")  # conftest.py: skips, or fails under CI=true


def test_the_trace_spec_passes_on_every_constant_of_demircf_but_cost() -> None:
    """TraceDemircf instantiates Demircf with Cost the line's table (Core); the cfg sets
    every other constant, which TraceDemircf passes on by name."""
    passed = constants((SPEC / "TraceDemircf.tla").read_text())
    assert set(passed) == set(constants((SPEC / "Demircf.tla").read_text())) - {"Cost"}
    cfg = cfg_text(passed)
    assert all(f"\n    {name} " in cfg for name in passed) and "Cost" not in cfg
    assert "Core(c) == INSTANCE Demircf WITH Cost <- c" in (SPEC / "TraceDemircf.tla").read_text()


# ---- mutants: each is the real agent with one defect ----


class SkipsWarningWhenAchieved(RobotAgent):
    """Answers no AUCTION of a task it knows achieved (no WARNING)."""

    def _emit(self, msg: Message) -> None:
        if msg.type is MsgType.WARNING and self.tasks[msg.task].state is TaskState.ACHIEVED:
            return
        super()._emit(msg)


class StartsBeforeSync(RobotAgent):
    """A coalition leader that starts joint execution without its members' SYNCHRONIZATION."""

    def _advance_tasks(self) -> None:
        for task, belief in list(self.tasks.items()):
            if belief.state is TaskState.SELF_INEXEC_WAIT_SYNC and belief.owner == self.me:
                with self._action("RobotSynchronizeCoalition", task):
                    self._local(task, LocalTaskEvent.SYNCED)
        super()._advance_tasks()


def _achieved_then_announced(agent: type[RobotAgent], path: Path) -> None:
    """R1 achieves t0 while every copy it sends is lost; then R2, which never heard,
    announces t0 and R1 receives the AUCTION (Table 4.4: it must answer WARNING)."""
    scenario = SandboxSetup(
        robots={"R1": ("A",), "R2": ("A",)},
        tasks=(TaskDef(0, ("A",)),),
        costs={"R1": {0: 1}, "R2": {0: 2}},
        work=1,
    )
    recorder = TraceRecorder()
    box = Sandbox(scenario, agent=agent, recorder=recorder)
    for _ in range(12):
        box.apply(["tick", 0])
        box.inflight.clear()
        if box.agents["R1"].tasks[0].state is TaskState.ACHIEVED:
            break
        box.apply(["advance", 1])
    assert box.agents["R1"].tasks[0].state is TaskState.ACHIEVED
    box.apply(["tick", 1])
    (auction,) = [m for m in box.inflight if m.type is MsgType.AUCTION]
    box.inflight = [auction]
    box.apply(["deliver", 0])
    mission = scenario.mission()
    write_trace(path, header(mission.robots, mission.tasks, mission.capabilities), recorder.lines)


def _rejected_at(result: CheckResult, path: Path) -> dict[str, object]:
    assert not result.ok and result.error is None, result.describe()
    _, lines = read_trace(path)
    assert result.line is not None and result.record == lines[result.line - 2]
    return result.record


@needs_tlc
def test_the_warning_schedule_validates_on_the_real_agent(tmp_path: Path) -> None:
    path = tmp_path / "trace.jsonl"
    _achieved_then_announced(RobotAgent, path)
    assert check_trace(path).ok


@needs_tlc
def test_skipping_the_warning_for_an_achieved_task_is_rejected(tmp_path: Path) -> None:
    path = tmp_path / "trace.jsonl"
    _achieved_then_announced(SkipsWarningWhenAchieved, path)
    record = _rejected_at(check_trace(path), path)
    assert record["action"] == "RobotReceive" and record["robot"] == "R1"
    assert record["msg"]["type"] == "AUCTION"


# R2 announces t0 (reqno 2), R3 bids and crashes, R2 suspects it, then the deadline.
SUSPECTED_BIDDER = [
    ["tick", 1],
    ["deliver", 1],
    ["deliver", 1],
    ["crash", 2],
    ["suspect", 1, 2],
    ["fire", 1, 0],
]


def _suspected_bidder(agent: type[RobotAgent], path: Path) -> None:
    base = Schedule.load(CORPUS / "failed_bidder_awarded.json")
    run(Schedule(base.scenario, SUSPECTED_BIDDER), agent, trace=path)


@needs_tlc
def test_closing_over_live_bids_only_is_a_behaviour_of_the_spec(tmp_path: Path) -> None:
    path = tmp_path / "trace.jsonl"
    _suspected_bidder(RobotAgent, path)
    result = check_trace(path)
    assert result.ok, result.describe()


@needs_tlc
def test_awarding_a_suspected_bidder_is_rejected(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # The seeded bug: LiveBids over every recorded bid, those of robots believed failed too.
    monkeypatch.setattr(operators, "live_bids", lambda r: frozenset(r.bids))
    path = tmp_path / "trace.jsonl"
    _suspected_bidder(RobotAgent, path)
    record = _rejected_at(check_trace(path), path)
    assert record["action"] == "RobotCloseAuction"


@needs_tlc
def test_starting_a_coalition_task_before_synchronization_is_rejected(tmp_path: Path) -> None:
    path = tmp_path / "trace.jsonl"
    run(Schedule.load(CORPUS / "failed_bidder_awarded.json"), StartsBeforeSync, trace=path)
    result = check_trace(path)
    record = _rejected_at(result, path)
    assert record["action"] == "RobotSynchronizeCoalition"
    assert "RobotSynchronizeCoalition" not in " ".join(result.enabled)


# ---- the fuzz corpus and the command line ----


@needs_tlc
@pytest.mark.parametrize("name", sorted(p.stem for p in CORPUS.glob("*.json")))
def test_corpus_schedule_traces_are_behaviours_of_the_spec(name: str, tmp_path: Path) -> None:
    path = tmp_path / "trace.jsonl"
    run(Schedule.load(CORPUS / f"{name}.json"), trace=path)
    result = check_trace(path)
    assert result.ok, result.describe()


@needs_tlc
def test_check_trace_exit_codes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    good, bad = tmp_path / "good", tmp_path / "bad"
    good.mkdir()
    bad.mkdir()
    _achieved_then_announced(RobotAgent, good / "trace.jsonl")
    _achieved_then_announced(SkipsWarningWhenAchieved, bad / "trace.jsonl")
    assert main(["check-trace", str(good)]) == 0
    assert main(["check-trace", str(bad)]) == 1
    out = capsys.readouterr().out
    assert "is a behaviour of the spec" in out and "no behaviour of the spec matches R1" in out


def test_a_search_stopped_by_its_time_limit_names_no_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "trace.jsonl"
    _achieved_then_announced(RobotAgent, path)
    stopped = TlcResult("timeout", distinct=7, output='<<"TRACE-REACHED", 2>>\n')
    monkeypatch.setattr(tracecheck, "_run", lambda *_: stopped)
    result = check_trace(path, timeout=5)
    assert not result.ok and result.line is None
    assert result.error is not None and "time limit (5 s, 7 distinct states)" in result.error
    assert "while matching line 3" in result.error
    assert main(["check-trace", str(path)]) == 2
    assert "no line is known to diverge" in capsys.readouterr().out


def test_check_trace_names_a_bad_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "trace.jsonl"
    bad.write_text('{"format": "demircf-trace", "version": 1}\n{"robot": "R1"}\n')
    assert main(["check-trace", str(bad)]) == 2
    assert "trace.jsonl:2: field 'action' missing" in capsys.readouterr().err
    bad.write_text("not json\n")
    assert main(["check-trace", str(bad)]) == 2
    assert "trace.jsonl:1: not JSON" in capsys.readouterr().err


def _stale_bid_run(path: Path) -> RobotAgent:
    """R1 auctions t0 and R2's BID is held back; the auction fails, R1 announces t0
    again, and the old BID arrives in the new auction."""
    scenario = SandboxSetup(
        robots={"R1": ("A",), "R2": ("A",)},
        tasks=(TaskDef(0, ("A",), reqno=2),),
        costs={"R1": {0: 1}, "R2": {0: 2}},
    )
    recorder = TraceRecorder()
    box = Sandbox(scenario, recorder=recorder)
    box.apply(["tick", 0])
    box.apply(["deliver", 0])
    (bid,) = [m for m in box.inflight if m.type is MsgType.BID]
    box.inflight.remove(bid)
    box.apply(["fire", 0, 0])
    box.inflight.clear()
    box.apply(["advance", 10])
    box.apply(["tick", 0])
    assert box.agents["R1"].tasks[0].state is TaskState.SELF_AUCTIONED
    box.inflight = [bid]
    box.apply(["deliver", 0])
    mission = scenario.mission()
    write_trace(path, header(mission.robots, mission.tasks, mission.capabilities), recorder.lines)
    return box.agents["R1"]


def test_a_bid_of_an_earlier_auction_is_not_counted(tmp_path: Path) -> None:
    agent = _stale_bid_run(tmp_path / "trace.jsonl")
    assert agent.book.bids == frozenset({"R1"})
    assert any("earlier auction" in why for why in agent.counters.rejected)


@needs_tlc
def test_a_stale_bid_run_is_a_behaviour_of_the_spec(tmp_path: Path) -> None:
    _stale_bid_run(tmp_path / "trace.jsonl")
    result = check_trace(tmp_path / "trace.jsonl")
    assert result.ok, result.describe()


# ---- a logged task state the spec does not reach (TraceDemircf `StepsMatch`) ----

STEP_CLAUSE = "        /\\ tstate'[e.robot][s.task] = s.to\n"


def _wrong_state_at(path: Path, line: int, to: str) -> None:
    """Rewrite the first step of trace line `line` (the file's line `line`) to end in `to`."""
    rows = path.read_text(encoding="utf-8").splitlines()
    record = json.loads(rows[line - 1])
    assert record["steps"][0]["to"] != to
    record["steps"][0]["to"] = to
    rows[line - 1] = json.dumps(record, sort_keys=True)
    path.write_text("\n".join(rows) + "\n", encoding="utf-8")


@needs_tlc
def test_a_logged_task_state_the_spec_does_not_take_is_rejected_at_its_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """StepsMatch holds the logged `to` of each step: a close of t0's auction logged as
    ending in self_inexec (the spec's AuctionWon row goes to awarded) is rejected at that
    line, although the next line's `from` (awarded) is what the spec holds.

    Without the clause ``tstate' = s.to`` (a copy of the spec, the mutant) the trace is
    accepted whole: no other clause reads a step's `to`, so the clause is not redundant."""
    path = tmp_path / "trace.jsonl"
    _achieved_then_announced(RobotAgent, path)
    _, lines = read_trace(path)
    close = next(i for i, r in enumerate(lines, 2) if r["action"] == "RobotCloseAuction")
    assert lines[close - 2]["steps"][0]["to"] == "awarded"
    _wrong_state_at(path, close, "self_inexec")
    record = _rejected_at(result := check_trace(path), path)
    assert result.line == close and record["action"] == "RobotCloseAuction"

    mutant = tmp_path / "mutant"
    mutant.mkdir()
    tracecheck.copy_spec(mutant)
    module = mutant / f"{tracecheck.TRACE_MODULE}.tla"
    text = module.read_text(encoding="utf-8")
    assert text.count(STEP_CLAUSE) == 1
    module.write_text(text.replace(STEP_CLAUSE, ""), encoding="utf-8")
    copy = tracecheck.copy_spec
    monkeypatch.setattr(tracecheck, "copy_spec", lambda work: copy(work, mutant))
    assert check_trace(path).ok, "the mutant without tstate' = s.to accepts the wrong state"
