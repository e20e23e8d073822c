"""TLC counterexamples of the manifest's spec mutants, replayed on real agents
(`demircf replay-cex`): the real agents do not violate what the mutant violates, and a
runtime mutant with the same defect reproduces the violation."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from demircf.cli.main import main
from demircf.harness.sandbox import Schedule
from demircf.harness.sandbox import run as run_schedule
from demircf.runtime.agent import RobotAgent
from demircf.verify.cex import CexError, model_counterexample, replay
from generated.task_fsm import LocalTaskEvent, TaskState

pytestmark = pytest.mark.usefixtures("tlc")  # conftest.py: skips, or fails under CI=true


class AnnouncesWhileBusy(RobotAgent):
    """Believes itself free whatever its exclusive role (spec mutant auction_while_busy)."""

    def free(self) -> bool:
        return True


class LeaderStartsWithoutSync(RobotAgent):
    """A coalition leader that starts without its members' SYNCHRONIZATION (spec mutant
    leader_starts_without_sync)."""

    def _advance_tasks(self) -> None:
        for task, belief in list(self.tasks.items()):
            if belief.state is TaskState.SELF_INEXEC_WAIT_SYNC and belief.owner == self.me:
                self._local(task, LocalTaskEvent.SYNCED)
        super()._advance_tasks()


@pytest.mark.parametrize(
    ("mutant", "twin", "invariant"),
    [
        ("auction_while_busy", AnnouncesWhileBusy, "OneExclusiveRole"),
        ("leader_starts_without_sync", LeaderStartsWithoutSync, "SyncBeforeJointExecution"),
    ],
)
def test_a_mutant_counterexample_replays_on_real_and_mutated_agents(
    mutant: str, twin: type[RobotAgent], invariant: str, tmp_path: Path
) -> None:
    cex = model_counterexample(mutant, tmp_path / f"{mutant}.json")
    real = replay(cex)
    assert real.violations == [] and real.unmatched == []
    assert real.schedule.steps
    broken = replay(cex, twin)
    assert broken.violations and broken.violations[0].startswith(invariant)
    saved = tmp_path / "schedule.json"
    broken.schedule.save(saved)
    assert not run_schedule(Schedule.load(saved), twin).ok


def test_a_capability_mutant_is_not_taken_by_the_real_agents(tmp_path: Path) -> None:
    cex = model_counterexample("select_without_capability", tmp_path / "cex.json")
    outcome = replay(cex)
    assert outcome.violations == []
    assert outcome.unmatched, "the real agents must refuse the incapable robot's steps"


def test_replay_cex_command(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cex = tmp_path / "cex.json"
    assert main(["replay-cex", str(cex), "--mutant", "auction_while_busy", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["violations"] == [] and report["steps"] > 0
    assert main(["replay-cex", str(tmp_path / "missing.json")]) == 2
    assert main(["replay-cex", str(cex), "--mutant", "no_such_mutant"]) == 2
    assert "no mutant 'no_such_mutant'" in capsys.readouterr().err
    with pytest.raises(CexError):
        (tmp_path / "bad.json").write_text("{}")
        (tmp_path / "bad.constants.json").write_text("{}")
        replay(tmp_path / "bad.json")


def test_an_action_property_mutant_counterexample_replays(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # takeover_by_costlier violates TakeoversGoCheaper, an action property ([][A]_v, a
    # PROPERTY of d_takeover, 1079 states: the cheapest such mutant of the manifest).
    cex, saved = tmp_path / "cex.json", tmp_path / "schedule.json"
    argv = ["replay-cex", str(cex), "--mutant", "takeover_by_costlier", "--save", str(saved)]
    assert main([*argv, "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["violations"] == [] and report["unmatched"] == []
    # TLC's last step is the takeover by the costlier robot: what the property forbids.
    doc = json.loads(cex.read_text(encoding="utf-8"))
    cost = json.loads(cex.with_suffix(".constants.json").read_text(encoding="utf-8"))["cost"]
    before, last, _ = doc["counterexample"]["action"][-1]
    robot, task = last["context"]["r"], last["context"]["t"]
    assert last["name"] == "RobotTakeOverTask"
    assert cost[before[1]["owner"][robot][task]][task] < cost[robot][task]
    # The real agents take every step, and their run settles (liveness checks) after it.
    schedule = Schedule.load(saved)
    assert len(schedule.steps) == report["steps"] > 0
    assert run_schedule(schedule, RobotAgent).ok


def _record(kind: str, arg: list[str]) -> dict[str, object]:
    return {"type": kind, "src": "R1", "dst": "R2", "task": "t1", "arg": arg}


@pytest.mark.parametrize(
    ("bundles", "why"),
    [
        ([["AUCTION"]], "(the real agents' earlier copy AUCTION of task 1 [] is still in flight"),
        ([["AUCTION", "EXECUTING"]], "within the copies one spec step sent on it, AUCTION"),
    ],
)
def test_a_counterexample_that_reorders_a_link_is_reported(
    bundles: list[list[str]], why: str, tmp_path: Path
) -> None:
    # R1 announces t1, closes its auction alone and starts: AUCTION, then EXECUTING, on
    # the link R1->R2. Receiving the EXECUTING first reorders the link (a set network's
    # behaviour, or, when the spec's link holds both in its head bundle, the spec's own
    # order among one step's copies); the replay names it and stops there.
    auction, executing = _record("AUCTION", []), _record("EXECUTING", ["R1"])
    records = {"AUCTION": auction, "EXECUTING": executing}
    link = [[records[kind] for kind in bundle] for bundle in bundles]
    state = {"net": {"R1": {"R1": [], "R2": link}, "R2": {"R1": [], "R2": []}}}

    def action(name: str, context: dict[str, object]) -> list[object]:
        return [[0, state], {"name": name, "context": context}, [1, state]]

    steps = [
        action("RobotSelectTask", {"r": "R1", "t": "t1"}),
        action("RobotCloseAuction", {"r": "R1", "t": "t1"}),
        action("RobotReceive", {"r": "R2", "m": executing}),
        action("RobotReceive", {"r": "R2", "m": auction}),
    ]
    cex = tmp_path / "cex.json"
    cex.write_text(json.dumps({"counterexample": {"action": steps}}))
    constants = {
        "robots": ["R1", "R2"],
        "tasks": ["t1"],
        "robot_caps": {"R1": ["A"], "R2": ["A"]},
        "reqcap": {"t1": ["A"]},
        "reqno": {"t1": 1},
        "hard": {"t1": []},
        "cost": {"R1": {"t1": 1}, "R2": {"t1": 2}},
        "untraversable": [],
    }
    (tmp_path / "cex.constants.json").write_text(json.dumps(constants))
    outcome = replay(cex)
    assert len(outcome.unmatched) == 1
    assert "step 3" in outcome.unmatched[0]
    assert "reorders the link R1->R2" in outcome.unmatched[0]
    assert why in outcome.unmatched[0]
    assert outcome.schedule.steps[-1] == ["fire", 0, 0]
