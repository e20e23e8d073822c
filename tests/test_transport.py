"""The wire format, the key space and the fault layer of `demircf.transport` (issue 28)."""

from __future__ import annotations

import contextlib
import math
import random
import struct

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from demircf.harness.windows import Blackout, LossWindow, Partition
from demircf.mission.model import Dependency, DepKind, PrecInfo, RelInfo, Task
from demircf.runtime.messages import Message
from demircf.transport.keys import KeySpace
from demircf.transport.lamport import LamportClock
from demircf.transport.links import FaultLayer, LinkConfig, Windows
from demircf.transport.loopback import LoopbackHub
from demircf.transport.wire import (
    WIRE_VERSION,
    ControlFrame,
    CopyFrame,
    Entry,
    WireError,
    decode,
    encode_control,
    encode_copy,
)
from generated.message_types import MsgType

TASK = Task(
    7,
    "PUSH",
    frozenset({"PUSHER"}),
    (Dependency(3, DepKind.HARD), Dependency(4, DepKind.SOFT)),
    2,
    RelInfo((1.0, 2.0), (3.5, 4.0), ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0)), "box1", 2.0),
    PrecInfo("available", 12.5, None),
)


def _message(kind: MsgType, **extra: object) -> Message:
    fields: dict[str, object] = {
        "type": kind,
        "src": "R1",
        "dst": "",
        "task": 7,
        "arg": frozenset({"R2"}) if kind is MsgType.AWARD_COAL_MEMBER else frozenset(),
        "cost": 3.25,
        "costs": (("R2", 1.5),),
        "sent_at": 4.5,
        "caps": frozenset({"PUSHER", "GRIPPER"}),
        "info": TASK,
        "revision": 2,
    }
    fields.update(extra)
    return Message(**fields)  # type: ignore[arg-type]


@pytest.mark.parametrize("kind", list(MsgType))
def test_every_message_type_round_trips(kind: MsgType) -> None:
    msg = _message(kind)
    entries = [Entry("R2", 5, 4.52, 1), Entry("R3", 1, 4.6, 2)]
    frame = decode(encode_copy(41, "R1", 9, 4.5, entries, msg))
    assert isinstance(frame, CopyFrame)
    assert (frame.lamport, frame.src, frame.number, frame.sent_at) == (41, "R1", 9, 4.5)
    assert frame.entries == tuple(entries)
    assert frame.message == msg


def test_infinite_cost_and_no_info_round_trip() -> None:
    msg = _message(MsgType.ACHIEVED, cost=math.inf, info=None, costs=(), caps=frozenset())
    frame = decode(encode_copy(1, "R1", 1, 0.0, [Entry("R2", 1, 0.1)], msg))
    assert isinstance(frame, CopyFrame) and frame.message == msg


def test_control_frames_round_trip() -> None:
    frame = decode(encode_control(3, {"tick": 2, "now": 0.2}))
    assert frame == ControlFrame(3, {"tick": 2, "now": 0.2})


def _good() -> bytes:
    return encode_copy(1, "R1", 1, 0.5, [Entry("R2", 1, 0.6)], _message(MsgType.AUCTION))


@pytest.mark.parametrize(
    ("data", "why"),
    [
        (b"", "too short"),
        (b"XYZ" + _good()[3:], "bad magic"),
        (_good()[:3] + bytes([WIRE_VERSION + 1]) + _good()[4:], "wire version 2"),
        (_good()[:4] + bytes([9]) + _good()[5:], "unknown frame kind"),
        (_good()[:-3], "truncated"),
        (_good() + b"x", "after the frame's end"),
        (encode_control(1, {"a": 1})[:-1], "not JSON"),
    ],
)
def test_bad_frames_are_rejected_with_a_reason(data: bytes, why: str) -> None:
    with pytest.raises(WireError, match=why):
        decode(data)


def test_negative_cost_and_foreign_task_description_are_rejected() -> None:
    head = encode_copy(1, "R1", 1, 0.5, [Entry("R2", 1, 0.6)], _message(MsgType.BID))
    at = head.index(struct.pack(">d", 3.25))
    bad = head[:at] + struct.pack(">d", -1.0) + head[at + 8 :]
    with pytest.raises(WireError, match="costs"):
        decode(bad)
    other = _message(MsgType.BID, task=8)
    with pytest.raises(WireError, match="another task"):
        decode(encode_copy(1, "R1", 1, 0.5, [Entry("R2", 1, 0.6)], other))


@settings(max_examples=300, deadline=None)
@given(st.binary(max_size=200), st.integers(min_value=0, max_value=120))
def test_decoder_never_raises_but_wire_error(noise: bytes, cut: int) -> None:
    for data in (noise, _good()[:cut] + noise, b"DCF\x01\x01" + noise):
        with contextlib.suppress(WireError):
            decode(data)


def test_key_space_is_per_run_and_checks_run_ids() -> None:
    keys = KeySpace("run-1")
    assert keys.copy("R2") == "demircf/run-1/copy/R2"
    assert keys.name_of(keys.report("R3")) == "R3"
    assert KeySpace("run-2").clock != keys.clock
    with pytest.raises(ValueError, match="run id"):
        KeySpace("a/b")


def test_lamport_clock_moves_past_what_it_observes() -> None:
    clock = LamportClock()
    assert clock.tick() == 1
    assert clock.observe(10) == 11
    assert clock.observe(3) == 12


def _rng(seed: int, robot: str) -> random.Random:
    return random.Random(f"{seed}:{robot}")


def _pair(config: LinkConfig, seed: int = 1, windows: Windows | None = None):  # type: ignore[no-untyped-def]
    hub: LoopbackHub[str] = LoopbackHub()
    layers = {
        robot: FaultLayer(
            hub.endpoint(robot), robot, config, random.Random(f"{seed}:{robot}"), windows
        )
        for robot in ("R1", "R2", "R3")
    }
    return layers


def _advance(layers, now: float, positions=None) -> None:  # type: ignore[no-untyped-def]
    for layer in layers.values():
        layer.advance(now, positions or {}, layers)


def test_links_stay_fifo_under_jitter_and_duplicates() -> None:
    layers = _pair(LinkConfig(latency=0.05, jitter=0.5, dup=0.3))
    got: list[str] = []
    for tick in range(60):
        _advance(layers, tick * 0.1)
        got += [e.payload for e in layers["R2"].receive() if e.src == "R1"]
        layers["R1"].send("R2", f"m{tick:02d}")
    firsts = sorted(set(got))
    assert [m for i, m in enumerate(got) if i == 0 or got[i - 1] != m] == firsts
    assert len(got) > len(firsts), "some copy should be duplicated at dup 0.3"


def test_copies_are_never_delivered_in_the_tick_they_were_sent() -> None:
    layers = _pair(LinkConfig(latency=0.0))
    _advance(layers, 1.0)
    layers["R1"].broadcast("hello")
    assert layers["R2"].receive() == []
    _advance(layers, 1.1)
    assert [e.payload for e in layers["R2"].receive()] == ["hello"]
    assert [e.payload for e in layers["R3"].receive()] == ["hello"]


def test_loss_is_drawn_per_copy_and_recorded() -> None:
    layers = _pair(LinkConfig(loss=0.5), seed=4)
    sent = 400
    for tick in range(sent):
        _advance(layers, tick * 0.1)
        layers["R1"].send("R2", "x")
        layers["R2"].receive()
    _advance(layers, sent * 0.1)
    delivered = len(layers["R2"].receive()) + sum(e.kind == "deliver" for e in layers["R2"].events)
    drops = [e for e in layers["R1"].events if e.kind == "drop"]
    assert all(e.reason == "loss" for e in drops)
    assert delivered + len(drops) == sent
    assert 150 < len(drops) < 250


def test_range_partitions_blackouts_and_loss_windows_cut_links() -> None:
    windows = Windows(
        [Partition([["R1"], ["R2", "R3"]], 0.0, 1.0)],
        [Blackout(("R3",), 1.0, 2.0)],
        [LossWindow(1.0, 2.0, 3.0)],
    )
    layers = _pair(LinkConfig(range_m=5.0), windows=windows)
    far = {"R1": (0.0, 0.0), "R2": (10.0, 0.0), "R3": (1.0, 0.0)}
    for now, src, dst in [
        (0.5, "R1", "R2"),
        (1.5, "R1", "R3"),
        (2.5, "R1", "R3"),
        (3.5, "R1", "R2"),
    ]:
        _advance(layers, now, far)
        layers[src].send(dst, "x")
    reasons = [e.reason for e in layers["R1"].events]
    assert reasons == ["partition", "blackout", "loss", "range"]


def test_a_crashed_senders_held_copies_are_dropped() -> None:
    layers = _pair(LinkConfig(latency=1.0))
    _advance(layers, 0.0)
    layers["R1"].send("R2", "late")
    _advance(layers, 0.1)
    assert layers["R2"].receive() == []
    layers["R2"].detach("R1")
    _advance(layers, 2.0)
    assert layers["R2"].receive() == []
    assert [(e.kind, e.reason) for e in layers["R2"].events] == [("drop", "crash")]


def test_send_buffer_overflow_drops_frames() -> None:
    layers = _pair(LinkConfig(air_time=1.0, buffer_frames=2))
    _advance(layers, 0.0)
    for _ in range(3):
        layers["R1"].send("R2", "x")
    assert [e.reason for e in layers["R1"].events] == ["send-buffer"]


def test_same_seed_same_fates() -> None:
    def fates(seed: int) -> list[str]:
        layers = _pair(LinkConfig(loss=0.3, dup=0.2, jitter=0.1), seed=seed)
        out = []
        for tick in range(50):
            _advance(layers, tick * 0.1)
            layers["R1"].broadcast(f"m{tick}")
            out += [f"{e.dst}:{e.payload}" for e in layers["R2"].receive() for _ in [0]]
        return out + [e.reason for e in layers["R1"].events]

    assert fates(3) == fates(3)
    assert fates(3) != fates(4)
