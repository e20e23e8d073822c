"""The radio's links in traces (spec `NetworkChangeLink`, TraceDemircf `LinkLine`): a pair
the radio cannot reach (range, a partition, a blackout) takes the spec's link down, and a
copy delivered on it brings the link up again.

The recorder marks the pairs a line's copies could not reach (``unreachable``);
`annotate` loses those copies outright; `with_links` places the link lines where the
spec can take them (nothing in flight on a link that goes down). TLC then holds the
lines to the spec: a link taken down with a copy in flight, or a line that says a link
comes up when it goes down, is rejected at that line.
"""

from __future__ import annotations

import json
import math
import random
from pathlib import Path
from typing import Any

import pytest

from demircf.harness.windows import Partition
from demircf.runtime.hooks import ActionBegun, ActionEnded, CopySent
from demircf.runtime.messages import Message
from demircf.runtime.trace import (
    LINK_ACTION,
    TraceRecorder,
    annotate,
    read_trace,
    with_links,
    write_trace,
)
from demircf.verify import tracecheck
from demircf.verify.tracecheck import check_trace
from generated.message_types import MsgType
from sim.catalogue import SCENARIO_FOLDER
from sim.outputs import Overrides, prepare, run_to
from sim.radio import Radio, RadioConfig

NOTHING: frozenset[str] = frozenset()


def copy(src: str, dst: str, task: str = "t0", kind: str = "AUCTION") -> dict[str, Any]:
    return {"type": kind, "src": src, "dst": dst, "task": task, "arg": []}


def sends(*copies: dict[str, Any], cut: tuple[tuple[str, str], ...] = ()) -> dict[str, Any]:
    line: dict[str, Any] = {
        "t": 0.0,
        "robot": copies[0]["src"],
        "action": "RobotSelectTask",
        "sent": list(copies),
    }
    if cut:
        line["unreachable"] = [list(pair) for pair in cut]
    return line


def receives(msg: dict[str, Any]) -> dict[str, Any]:
    return {"t": 0.0, "robot": msg["dst"], "action": "RobotReceive", "msg": msg, "sent": []}


def links(lines: list[dict[str, Any]]) -> list[Any]:
    """Per line of `with_links(annotate(lines))`: ``(robot, other, up)`` for a link line,
    the action otherwise."""
    return [
        (line["robot"], line["other"], line["up"])
        if line["action"] == LINK_ACTION
        else line["action"]
        for line in with_links(annotate(lines))
    ]


# --- annotate and with_links ------------------------------------------------------------


def test_a_copy_the_radio_could_not_reach_is_lost_even_if_its_twin_arrives() -> None:
    """A delivery takes the oldest copy of its kind waiting on its link, but a copy the
    radio cut never waits: the later, identical copy is the one delivered."""
    x = copy("R2", "R1")
    lines = annotate([sends(x, cut=(("R2", "R1"),)), sends(x), receives(x)])
    assert [line.get("lost") for line in lines[:2]] == [[x], []]


def test_a_cut_pair_goes_down_before_the_line_and_up_before_a_delivered_copy() -> None:
    """The link names its pair in order, goes down before the line whose copy was cut
    and comes up before the line whose copy on the pair arrives, in either direction."""
    there, back = copy("R2", "R1"), copy("R1", "R2", kind="BID")
    lines = [sends(there, cut=(("R2", "R1"),)), sends(back), receives(back)]
    assert with_links(annotate(lines))[0] == {
        "t": 0.0,
        "robot": "R1",
        "other": "R2",
        "action": LINK_ACTION,
        "up": False,
        "steps": [],
        "sent": [],
        "lost": [],
        "costs": {},
    }
    assert links(lines) == [
        ("R1", "R2", False),
        "RobotSelectTask",
        ("R1", "R2", True),
        "RobotSelectTask",
        "RobotReceive",
    ]


def test_no_link_changes_without_a_cut_nor_a_second_time() -> None:
    """A cut while the link is down changes nothing; a delivered copy on a link that is
    up changes nothing either."""
    x, y = copy("R1", "R2"), copy("R1", "R2", task="t1")
    lines = [sends(x, cut=(("R1", "R2"),)), sends(x, cut=(("R1", "R2"),)), sends(y), receives(y)]
    lines += [sends(x), receives(x)]
    assert links([sends(y), receives(y)]) == ["RobotSelectTask", "RobotReceive"]
    assert links(lines) == [
        ("R1", "R2", False),
        "RobotSelectTask",
        "RobotSelectTask",
        ("R1", "R2", True),
        "RobotSelectTask",
        "RobotReceive",
        "RobotSelectTask",
        "RobotReceive",
    ]


def test_a_link_stays_up_while_a_copy_is_in_flight_on_it_either_way() -> None:
    """The spec loses what is in flight on a link that goes down: while R2's copy to R1
    is still to arrive, a cut of R1's copy to R2 is a loss, not a link change; once it
    arrived, the next cut takes the link down."""
    waiting, cut = copy("R2", "R1"), copy("R1", "R2", kind="BID")
    lines = [sends(waiting), sends(cut, cut=(("R1", "R2"),)), receives(waiting)]
    lines.append(sends(cut, cut=(("R1", "R2"),)))
    assert links(lines) == [
        "RobotSelectTask",
        "RobotSelectTask",
        "RobotReceive",
        ("R1", "R2", False),
        "RobotSelectTask",
    ]


def test_a_duplicated_delivery_keeps_its_copy_in_flight() -> None:
    """A delivery marked ``dup`` leaves its copy in flight for the second one: the link
    may go down only after that."""
    x, cut = copy("R2", "R1"), copy("R1", "R2", kind="BID")
    lines = [sends(x), receives(x), sends(cut, cut=(("R1", "R2"),)), receives(x)]
    lines.append(sends(cut, cut=(("R1", "R2"),)))
    assert links(lines)[:4] == [
        "RobotSelectTask",
        "RobotReceive",
        "RobotSelectTask",
        "RobotReceive",
    ]
    assert links(lines)[4] == ("R1", "R2", False)


def test_each_copy_in_flight_counts_whatever_its_kind() -> None:
    """Two copies of one bundle on a link, or the same copy sent by two lines: the link
    goes down only once the last of them has arrived."""
    x, y, cut = copy("R2", "R1"), copy("R2", "R1", task="t1"), copy("R1", "R2", kind="BID")
    for first, second in ((sends(x, y), None), (sends(x), sends(x))):
        lines = [first] if second is None else [first, second]
        lines += [receives(x), sends(cut, cut=(("R1", "R2"),))]
        lines += [receives(y if second is None else x), sends(cut, cut=(("R1", "R2"),))]
        changes = [i for i, step in enumerate(links(lines)) if isinstance(step, tuple)]
        assert changes == [len(lines) - 1], links(lines)


def test_a_copy_no_line_sent_takes_nothing_from_the_link() -> None:
    """A delivery of a copy no line sent before (the spec's ExtraCopy) leaves the link's
    copies as they are: the same copy sent afterwards still holds the link up."""
    x, cut = copy("R2", "R1"), copy("R1", "R2", kind="BID")
    lines = [receives(x), sends(x), sends(cut, cut=(("R1", "R2"),)), receives(x)]
    assert not [step for step in links(lines) if isinstance(step, tuple)]


def test_the_header_counts_the_link_changes(tmp_path: Path) -> None:
    x = copy("R2", "R1")
    path = tmp_path / "trace.jsonl"
    write_trace(path, {"format": "demircf-trace", "version": 1}, [sends(x, cut=(("R2", "R1"),))])
    head, lines = read_trace(path)
    assert head["link_changes"] == 1 and lines[0]["action"] == LINK_ACTION


# --- the recorder and the radio --------------------------------------------------------------


def _auction(recorder: TraceRecorder, dst: str) -> dict[str, Any]:
    hook = recorder.hook("R1")
    hook(ActionBegun("RobotSelectTask", "R1", 1.0, task=0))
    hook(CopySent(Message(MsgType.AUCTION, "R1", dst, 0)))
    hook(ActionEnded("RobotSelectTask", NOTHING, NOTHING, NOTHING))
    return recorder.lines[-1]


def test_the_recorder_asks_the_network_of_every_copy_it_logs() -> None:
    recorder = TraceRecorder(lambda src, dst: (src, dst) != ("R1", "R3"))
    assert "unreachable" not in _auction(recorder, "R2")
    assert _auction(recorder, "R3")["unreachable"] == [["R1", "R3"]]
    assert "unreachable" not in _auction(TraceRecorder(), "R3")


def test_the_radio_says_which_pairs_it_cuts() -> None:
    """Range and partitions cut a pair, a robot not attached does not (its copies are
    lost for another reason); a radio of unlimited range with no cut cuts none."""
    spots = {"a": (0.0, 0.0), "b": (1.0, 0.0), "c": (5.0, 0.0)}
    air = Radio[str](RadioConfig(range_m=2.0), spots.__getitem__, random.Random(1))
    for robot in ("a", "b", "c"):
        air.attach(robot)
    assert air.cuts and air.reaches("a", "b") and not air.reaches("a", "c")
    assert air.reaches("a", "nobody")
    split = Radio[str](
        RadioConfig(range_m=math.inf),
        spots.__getitem__,
        random.Random(1),
        partitions=[Partition([["a"], ["b"]], 0.0, 10.0)],
    )
    for robot in ("a", "b"):
        split.attach(robot)
    assert split.cuts and not split.reaches("a", "b") and not split.reaches("b", "a")
    assert not Radio[str](RadioConfig(), spots.__getitem__, random.Random(1)).cuts


# --- TLC ----------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def meeting(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The trace of meeting_box at seed 1: the robots start out of range of each other."""
    folder = tmp_path_factory.mktemp("meeting")
    run_to(prepare(SCENARIO_FOLDER / "meeting_box.yaml", Overrides()), 1, folder, render=False)
    return folder / "trace.jsonl"


def _rewrite(path: Path, out: Path, edit: Any) -> None:
    rows = path.read_text(encoding="utf-8").splitlines()
    head, lines = json.loads(rows[0]), [json.loads(row) for row in rows[1:]]
    lines = edit(lines)
    head["link_changes"] = sum(1 for line in lines if line["action"] == LINK_ACTION)
    records = [head, *lines]
    out.write_text("".join(json.dumps(r, sort_keys=True) + "\n" for r in records), "utf-8")


@pytest.mark.usefixtures("tlc")
def test_a_run_out_of_range_takes_its_links_down_and_up(meeting: Path) -> None:
    _, lines = read_trace(meeting)
    changes = {line["up"] for line in lines if line["action"] == LINK_ACTION}
    assert changes == {False, True}
    result = check_trace(meeting)
    assert result.ok, result.describe()


def _down_while_in_flight(lines: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """A link line taking R1-R2 down between a delivered copy's send and its delivery."""
    for index, line in enumerate(lines):
        if line["action"] != "RobotReceive" or line.get("dup"):
            continue
        pair = sorted((line["msg"]["src"], line["msg"]["dst"]))
        sent = next(i for i in range(index - 1, -1, -1) if line["msg"] in lines[i].get("sent", []))
        if sent + 1 < index:
            down = {"t": line["t"], "robot": pair[0], "other": pair[1], "action": LINK_ACTION}
            down.update(up=False, steps=[], sent=[], lost=[], costs={})
            return [*lines[:index], down, *lines[index:]]
    raise AssertionError("no copy in flight across a line")


@pytest.mark.usefixtures("tlc")
def test_a_link_taken_down_with_a_copy_in_flight_is_rejected_at_its_line(
    meeting: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """LinkLine holds the trace to what the spec's step loses: a link that goes down
    while a copy the runtime delivers is in flight on it is rejected there. Without
    that clause (a copy of the spec, the mutant) the trace is not rejected at that line."""
    bad = tmp_path / "trace.jsonl"
    _rewrite(meeting, bad, _down_while_in_flight)
    result = check_trace(bad)
    assert not result.ok and result.error is None, result.describe()
    assert result.record is not None and result.record["action"] == LINK_ACTION
    where = result.line

    _mutate(tmp_path, monkeypatch, "    /\\ e.up \\/ (net[r][q] = <<>> /\\ net[q][r] = <<>>)\n", "")
    loose = check_trace(bad)
    assert loose.ok or loose.line != where, loose.describe()


@pytest.mark.usefixtures("tlc")
def test_a_link_line_that_says_up_where_the_link_goes_down_is_rejected(
    meeting: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """LinkLine holds the link's new state to the line's `up`: the first link line of
    the run, flipped to say the link comes up, is rejected at that line. Without that
    clause (the mutant) NetworkChangeLink still toggles the link, and the line passes."""

    def flip(lines: list[dict[str, Any]]) -> list[dict[str, Any]]:
        first = next(i for i, line in enumerate(lines) if line["action"] == LINK_ACTION)
        lines[first]["up"] = not lines[first]["up"]
        return lines

    bad = tmp_path / "trace.jsonl"
    _rewrite(meeting, bad, flip)
    _, lines = read_trace(bad)
    flipped = 2 + next(i for i, line in enumerate(lines) if line["action"] == LINK_ACTION)
    result = check_trace(bad)
    assert not result.ok and result.error is None, result.describe()
    assert result.line == flipped, result.describe()

    _mutate(tmp_path, monkeypatch, "    /\\ ({r, q} \\in links') = e.up\n", "")
    loose = check_trace(bad)
    assert loose.ok or (loose.line or 0) > flipped, loose.describe()


def _mutate(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, clause: str, by: str) -> None:
    """check_trace runs on a copy of the spec whose TraceDemircf has `clause` (once)
    replaced `by`."""
    mutant = tmp_path / "mutant"
    mutant.mkdir()
    tracecheck.copy_spec(mutant)
    module = mutant / f"{tracecheck.TRACE_MODULE}.tla"
    text = module.read_text(encoding="utf-8")
    assert text.count(clause) == 1
    module.write_text(text.replace(clause, by), encoding="utf-8")
    original = tracecheck.copy_spec
    monkeypatch.setattr(tracecheck, "copy_spec", lambda work: original(work, mutant))


@pytest.mark.usefixtures("tlc")
def test_sent_copies_to_a_robot_out_of_hearing_are_not_in_flight(
    meeting: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """SentMatch asks only the copies the spec carries to be in flight (Carried, Hears):
    without that (the mutant) the run out of range is rejected."""
    clause = "{c \\in S : alive'[c.dst] /\\ Links!Hears(c.src, c.dst)}"
    _mutate(tmp_path, monkeypatch, clause, "{c \\in S : alive'[c.dst]}")
    result = check_trace(meeting)
    assert not result.ok and result.error is None, result.describe()
