"""The simulated radio (sim.radio): loss rate, range limit, partitions, bandwidth, buffers."""

from __future__ import annotations

import math
import random
from collections.abc import Sequence

import pytest

from demircf.harness.windows import Blackout, LossWindow, Partition
from sim.radio import Radio, RadioConfig

SPOTS = {"A": (0.0, 0.0), "B": (1.0, 0.0), "C": (5.0, 0.0)}


def radio(
    config: RadioConfig,
    seed: int = 1,
    partitions: Sequence[Partition] = (),
    blackouts: Sequence[Blackout] = (),
    losses: Sequence[LossWindow] = (),
) -> Radio[str]:
    air = Radio[str](config, SPOTS.__getitem__, random.Random(seed), partitions, blackouts, losses)
    for robot in SPOTS:
        air.attach(robot)
    return air


def delivered(air: Radio[str], robot: str) -> list[str]:
    return [envelope.payload for envelope in air.attach(robot).receive()]


def test_measured_loss_matches_the_rate() -> None:
    air = radio(RadioConfig(loss=0.3, baud=math.inf, buffer_bytes=10**9))
    sent = 20000
    for index in range(sent):
        air.transmit("A", [("B", str(index))])
    air.advance(1.0)
    received = len(delivered(air, "B"))
    assert abs(1 - received / sent - 0.3) < 0.015


def test_range_limit_holds() -> None:
    air = radio(RadioConfig(range_m=2.0))
    air.attach("A").broadcast("hello")
    air.advance(1.0)
    assert delivered(air, "B") == ["hello"]
    assert delivered(air, "C") == []
    assert [e.reason for e in air.trace if e.kind == "drop"] == ["range"]


@pytest.mark.parametrize("range_m", [2.0, 10.0, 100.0])
def test_range_holds_at_its_edge(range_m: float) -> None:
    """Copies reach a receiver at or just inside the range, and none just outside it."""
    spots = {
        "A": (0.0, 0.0),
        "in": (range_m - 0.01, 0.0),
        "edge": (0.0, range_m),
        "out": (range_m + 0.01, 0.0),
        "diag": (range_m / math.sqrt(2) + 0.01, range_m / math.sqrt(2) + 0.01),
    }
    air = Radio[str](RadioConfig(range_m=range_m), spots.__getitem__, random.Random(1))
    for robot in spots:
        air.attach(robot)
    air.attach("A").broadcast("hello")
    air.advance(1.0)
    assert {robot: delivered(air, robot) for robot in spots if robot != "A"} == {
        "in": ["hello"],
        "edge": ["hello"],
        "out": [],
        "diag": [],
    }
    assert sorted(e.dst for e in air.trace if e.kind == "drop" and e.reason == "range") == [
        "diag",
        "out",
    ]


def test_partition_and_blackout_block_delivery() -> None:
    cut = Partition([{"A"}, {"B", "C"}], 0.0, 10.0)
    air = radio(RadioConfig(), partitions=[cut], blackouts=[Blackout(("C",), 10.0, 20.0)])
    air.attach("A").broadcast("cut")
    air.advance(10.0)
    air.attach("A").broadcast("dark")
    air.advance(20.0)
    air.attach("A").broadcast("open")
    air.advance(30.0)
    assert delivered(air, "B") == ["dark", "open"]
    assert delivered(air, "C") == ["open"]


def test_loss_window_overrides_the_base_rate() -> None:
    air = radio(RadioConfig(), losses=[LossWindow(1.0, 0.0, 5.0)])
    air.transmit("A", [("B", "lost")])
    air.advance(5.0)
    air.transmit("A", [("B", "kept")])
    air.advance(6.0)
    assert delivered(air, "B") == ["kept"]


def test_bandwidth_spaces_frames_and_the_send_buffer_overflows() -> None:
    config = RadioConfig(baud=9600, frame_bytes=32, buffer_bytes=1024, latency=0.0)
    air = radio(config)
    for index in range(40):
        air.transmit("A", [("B", str(index))])
    kept = 1024 // 32
    assert sum(e.reason == "send-buffer" for e in air.trace) == 40 - kept
    air.advance(config.air_time * kept - 1e-9)
    assert len(delivered(air, "B")) == kept - 1
    air.advance(config.air_time * kept)
    assert delivered(air, "B") == [str(kept - 1)]


def test_same_seed_same_fates() -> None:
    def fates(seed: int) -> list[tuple[str, str]]:
        air = radio(RadioConfig(loss=0.5), seed)
        for index in range(200):
            air.attach("A").broadcast(str(index))
            air.advance(index * 0.1)
        return [(e.kind, e.dst) for e in air.trace]

    assert fates(3) == fates(3)
    assert fates(3) != fates(4)


def test_bad_configs_are_refused() -> None:
    with pytest.raises(ValueError):
        RadioConfig(loss=1.5)
    with pytest.raises(ValueError):
        RadioConfig(frame_bytes=2048)


@pytest.mark.parametrize("seed", range(5))
def test_random_latencies_never_reorder_a_link(seed: int) -> None:
    rng = random.Random(seed)
    air = radio(RadioConfig(buffer_bytes=10**9), seed)
    for index in range(300):
        air.config = RadioConfig(latency=rng.uniform(0.0, 2.0), buffer_bytes=10**9)
        sender = rng.choice("ABC")
        if rng.random() < 0.5:
            air.attach(sender).broadcast(str(index))
        else:
            air.attach(sender).send(rng.choice([r for r in SPOTS if r != sender]), str(index))
        air.advance(air.now + rng.uniform(0.0, 0.05))
    air.advance(air.now + 10.0)
    links: dict[tuple[str, str], list[tuple[float, int]]] = {}
    for event in air.trace:
        assert event.kind == "deliver"
        links.setdefault((event.src, event.dst), []).append((event.time, int(str(event.payload))))
    assert len(links) == 6
    for arrivals in links.values():
        times, order = zip(*arrivals, strict=True)
        assert list(times) == sorted(times) and list(order) == sorted(order)


def test_a_crash_drops_the_copies_in_flight_to_and_from_the_robot() -> None:
    air = radio(RadioConfig(latency=1.0))
    air.attach("A").broadcast("from A")
    air.attach("B").broadcast("from B")
    air.advance(0.5)
    air.detach("A")
    air.advance(2.0)
    assert delivered(air, "B") == []
    assert delivered(air, "C") == ["from B"]
    crashed = {(e.src, e.dst) for e in air.trace if e.reason == "crash"}
    assert crashed == {("A", "B"), ("A", "C"), ("B", "A")}


# ---- every copy's fate, exactly (Radio.trace), and the edges of the limits ----


class Draws:
    """A random source that returns the given draws in turn (one per copy)."""

    def __init__(self, *values: float) -> None:
        self.values = list(values)

    def random(self) -> float:
        return self.values.pop(0)


def scripted(config: RadioConfig, *draws: float, **cuts: Sequence[object]) -> Radio[str]:
    air = Radio[str](config, SPOTS.__getitem__, Draws(*draws), **cuts)  # type: ignore[arg-type]
    for robot in SPOTS:
        air.attach(robot)
    return air


def test_the_trace_names_each_copy_its_fate_and_its_reason() -> None:
    """deliver, or drop with the reason the module docstring names: absent, partition,
    blackout, range, loss, send-buffer, receive-buffer, crash."""
    config = RadioConfig(range_m=3.0, loss=0.5, latency=0.0, baud=math.inf, buffer_bytes=64)
    cut = Partition([{"A"}, {"B", "C"}], 0.0, 1.0)
    air = scripted(config, *[0.9] * 7, 0.2, 0.9, partitions=[cut])
    air.transmit("A", [("B", "p"), ("Z", "a")])
    air.blackouts = [Blackout(("B",), 1.0, 2.0)]
    air.advance(1.0)
    air.transmit("A", [("B", "b"), ("C", "r")])
    air.blackouts = []
    air.advance(2.0)
    air.transmit("B", [("A", "1"), ("A", "2"), ("A", "3")])  # A's buffer holds two frames
    air.advance(2.5)
    air.transmit("A", [("B", "l")])  # draw 0.2 < loss 0.5
    air.transmit("B", [("A", "x")])
    air.detach("A")
    assert [(e.time, e.kind, e.src, e.dst, e.payload, e.reason) for e in air.trace] == [
        (0.0, "drop", "A", "B", "p", "partition"),
        (0.0, "drop", "A", "Z", "a", "absent"),
        (1.0, "drop", "A", "B", "b", "blackout"),
        (1.0, "drop", "A", "C", "r", "range"),
        (2.0, "deliver", "B", "A", "1", ""),
        (2.0, "deliver", "B", "A", "2", ""),
        (2.0, "drop", "B", "A", "3", "receive-buffer"),
        (2.5, "drop", "A", "B", "l", "loss"),
        (2.5, "drop", "B", "A", "x", "crash"),
    ]
    assert air.robots == ("B", "C")


def test_a_copy_is_lost_only_below_the_loss_rate() -> None:
    """One uniform draw per copy: lost when draw < loss, so a draw equal to it is kept."""
    air = scripted(RadioConfig(loss=0.25, baud=math.inf), 0.25, 0.2499)
    air.transmit("A", [("B", "kept"), ("C", "lost")])
    air.advance(1.0)
    assert delivered(air, "B") == ["kept"] and delivered(air, "C") == []
    sure = scripted(RadioConfig(loss=1.0, baud=math.inf), 0.999999)
    sure.transmit("A", [("B", "gone")])
    sure.advance(1.0)
    assert delivered(sure, "B") == []


def test_a_frame_leaves_the_send_buffer_when_its_air_time_ends() -> None:
    """At 320 baud a frame of 32 bytes takes 1 s: at t = 1 the first of two is gone."""
    air = radio(RadioConfig(baud=320, frame_bytes=32, buffer_bytes=64, latency=0.0))
    air.transmit("A", [("B", "1")])
    air.transmit("A", [("B", "2")])
    air.transmit("C", [("B", "c")])  # each sender has its own buffer
    air.advance(1.0)
    assert delivered(air, "B") == ["1", "c"]
    air.transmit("A", [("B", "3")])
    assert not [e for e in air.trace if e.reason == "send-buffer"]
    air.transmit("A", [("B", "4")])
    assert [e.payload for e in air.trace if e.reason == "send-buffer"] == ["4"]
    assert air.in_flight_until("A") == 3.0 and air.in_flight_until("B") is None
    air.advance(3.0)
    assert delivered(air, "B") == ["2", "3"]


def test_the_receive_buffer_holds_exactly_its_bytes_until_read() -> None:
    air = radio(RadioConfig(baud=math.inf, frame_bytes=32, buffer_bytes=64, latency=0.0))
    for payload in "123":
        air.transmit("A", [("B", payload)])
    air.advance(1.0)
    assert delivered(air, "B") == ["1", "2"]
    for payload in "456":
        air.transmit("A", [("B", payload)])
    air.advance(2.0)
    assert delivered(air, "B") == ["4", "5"]
    assert [e.payload for e in air.trace if e.reason == "receive-buffer"] == ["3", "6"]


def test_an_envelope_names_its_link_and_its_sending_time() -> None:
    air = radio(RadioConfig(baud=math.inf, latency=0.5))
    air.advance(1.0)
    air.attach("A").send("B", "one")
    air.advance(2.0)
    (envelope,) = air.attach("B").receive()
    assert (envelope.src, envelope.dst, envelope.payload, envelope.sent_at) == (
        "A",
        "B",
        "one",
        1.0,
    )
    assert air.attach("C").receive() == []
    air.transmit("Z", [("B", "from nowhere")])  # an unattached sender sends nothing
    assert [e.payload for e in air.trace] == ["one"]


def test_detaching_an_unknown_robot_is_harmless() -> None:
    air = radio(RadioConfig())
    air.detach("Z")
    assert air.robots == ("A", "B", "C")


def test_time_runs_forward() -> None:
    air = radio(RadioConfig())
    air.advance(2.0)
    with pytest.raises(ValueError, match=r"^time runs forward: 1.0 < 2.0$"):
        air.advance(1.0)


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        ({"loss": -0.1}, r"^loss is a probability in \[0, 1\], got -0.1$"),
        ({"loss": 1.01}, r"^loss is a probability in \[0, 1\], got 1.01$"),
        ({"range_m": 0.0}, r"^range_m and baud must be > 0, latency >= 0$"),
        ({"baud": 0.0}, r"^range_m and baud must be > 0, latency >= 0$"),
        ({"latency": -0.01}, r"^range_m and baud must be > 0, latency >= 0$"),
        ({"frame_bytes": 0}, r"^frame_bytes must be > 0 and fit in buffer_bytes$"),
        (
            {"frame_bytes": 65, "buffer_bytes": 64},
            r"^frame_bytes must be > 0 and fit in buffer_bytes$",
        ),
    ],
)
def test_a_bad_config_is_refused_with_its_reason(fields: dict[str, float], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        RadioConfig(**fields)  # type: ignore[arg-type]


def test_configs_at_the_edges_are_accepted() -> None:
    edges = RadioConfig(loss=1.0, range_m=0.5, baud=0.5, latency=0.0, frame_bytes=1, buffer_bytes=1)
    assert edges.air_time == 20.0
    assert RadioConfig(loss=0.0, frame_bytes=64, buffer_bytes=64).frame_bytes == 64


def test_cuts_part_only_the_robots_they_name() -> None:
    """A partition cuts copies between its groups, not within one; a blackout of a
    sender cuts what it sends and what it hears, and no other pair."""
    cut = Partition([{"A"}, {"B", "C"}], 0.0, 1.0)
    air = radio(RadioConfig(baud=math.inf), partitions=[cut])
    air.transmit("B", [("C", "within"), ("A", "across")])
    air.transmit("A", [("B", "across")])
    air.advance(0.5)
    assert delivered(air, "C") == ["within"] and delivered(air, "A") == []
    dark = radio(RadioConfig(baud=math.inf), blackouts=[Blackout(("A",), 0.0, 1.0)])
    dark.transmit("A", [("B", "from A")])
    dark.transmit("B", [("A", "to A"), ("C", "to C")])
    dark.advance(0.5)
    assert delivered(dark, "B") == [] and delivered(dark, "A") == []
    assert delivered(dark, "C") == ["to C"]


def test_a_full_send_buffer_drops_every_copy_of_the_frame_by_name() -> None:
    air = radio(RadioConfig(baud=320, frame_bytes=32, buffer_bytes=32))
    air.transmit("A", [("B", "1")])
    air.transmit("A", [("B", "2"), ("C", "3")])
    assert [(e.kind, e.src, e.dst, e.payload, e.reason) for e in air.trace] == [
        ("drop", "A", "B", "2", "send-buffer"),
        ("drop", "A", "C", "3", "send-buffer"),
    ]


def test_a_robot_attached_again_after_a_crash_has_an_empty_buffer() -> None:
    air = radio(RadioConfig(baud=math.inf, frame_bytes=32, buffer_bytes=64))
    air.transmit("A", [("B", "before")])
    air.advance(1.0)
    air.detach("B")
    air.attach("B")
    air.transmit("A", [("B", "1")])
    air.transmit("A", [("B", "2")])
    air.advance(2.0)
    assert delivered(air, "B") == ["1", "2"]


def test_an_unattached_robot_receives_nothing() -> None:
    air = radio(RadioConfig())
    assert air.take_inbox("Z") == []


def test_hears_is_range_and_no_cut_both_ways() -> None:
    """`Radio.hears` (spec `Hears`): two attached robots in range with no cut between
    them hear each other; out of range, across a partition while it lasts, blacked out,
    or with one of them not attached, neither hears the other, whichever way round."""
    spots = {**SPOTS, "Z": (0.5, 0.0)}
    air = Radio[str](RadioConfig(range_m=2.0), spots.__getitem__, random.Random(1))
    for robot in SPOTS:
        air.attach(robot)
    assert air.hears("A", "B") and air.hears("B", "A")
    assert not air.hears("A", "C") and not air.hears("C", "A")
    assert not air.hears("A", "Z") and not air.hears("Z", "A")
    cut = Partition([{"A"}, {"B", "C"}], 0.0, 1.0)
    split = radio(RadioConfig(range_m=math.inf), partitions=[cut])
    assert not split.hears("A", "B") and not split.hears("B", "A")
    assert split.hears("B", "C")
    split.advance(1.5)
    assert split.hears("A", "B") and split.hears("B", "A")
    dark = radio(RadioConfig(range_m=math.inf), blackouts=[Blackout(("C",), 0.0, 1.0)])
    assert not dark.hears("A", "C") and not dark.hears("C", "B") and dark.hears("A", "B")


def test_a_frame_goes_out_only_from_an_attached_robot_with_copies() -> None:
    """`Radio.transmit`: a robot that is not attached sends nothing, and a frame without
    copies takes no air time (the next frame goes out at once, not after it)."""
    spots = {**SPOTS, "Z": (0.5, 0.0)}
    air = Radio[str](
        RadioConfig(baud=320, frame_bytes=32, latency=0.0), spots.__getitem__, random.Random(1)
    )
    for robot in SPOTS:
        air.attach(robot)
    air.transmit("Z", [("A", "ghost")])
    air.transmit("A", [])
    air.transmit("A", [("B", "first")])
    air.advance(air.config.air_time)
    assert delivered(air, "A") == [] and delivered(air, "B") == ["first"]
