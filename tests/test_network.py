"""The in-memory network: determinism under a seed, loss, duplication, delay, FIFO links,
partitions, crashes, scripted faults and manual control."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from demircf.harness.network import (
    DelayCopy,
    DropCopy,
    DuplicateCopy,
    Fault,
    LinkModel,
    Network,
    RandomSource,
    TraceEvent,
)
from demircf.harness.windows import Partition
from demircf.runtime.transport import Envelope, Transport

ROBOTS = ("R1", "R2", "R3")
NOISY = LinkModel(loss=0.3, duplication=0.2, delay=0.1, jitter=1.0)


def run(rng: RandomSource, link: LinkModel = NOISY, faults: tuple[Fault, ...] = ()) -> Network[int]:
    """Each robot broadcasts and sends to its right neighbour, ten rounds one second apart."""
    network: Network[int] = Network(ROBOTS, rng, link, faults)
    for step in range(10):
        network.advance(float(step))
        for index, name in enumerate(ROBOTS):
            endpoint = network.endpoint(name)
            endpoint.broadcast(100 * step + index)
            endpoint.send(ROBOTS[(index + 1) % len(ROBOTS)], -(100 * step + index + 1))
    network.advance(20.0)
    return network


def payloads(network: Network[int], robot: str) -> list[int]:
    return [envelope.payload for envelope in network.endpoint(robot).receive()]


def test_the_same_seed_gives_the_same_trace() -> None:
    assert run(random.Random(7)).trace == run(random.Random(7)).trace
    numpy_trace = run(np.random.default_rng(7)).trace
    assert numpy_trace == run(np.random.default_rng(7)).trace


def test_different_seeds_give_different_traces() -> None:
    assert run(random.Random(7)).trace != run(random.Random(8)).trace


def test_a_reliable_link_delivers_every_copy_once_in_order() -> None:
    network: Network[str] = Network(ROBOTS, random.Random(0))
    network.endpoint("R1").broadcast("a")
    network.endpoint("R1").broadcast("b")
    network.endpoint("R1").send("R3", "c")
    network.advance(0.0)
    assert network.endpoint("R2").receive() == [
        Envelope("R1", None, "a", 0.0),
        Envelope("R1", None, "b", 0.0),
    ]
    assert [e.payload for e in network.endpoint("R3").receive()] == ["a", "b", "c"]
    assert network.endpoint("R1").receive() == []  # a broadcast skips its sender
    assert network.endpoint("R3").receive() == []  # receive empties the inbox


def test_total_loss_delivers_nothing() -> None:
    network = run(random.Random(1), LinkModel(loss=1.0))
    assert all(payloads(network, robot) == [] for robot in ROBOTS)
    drops = [event for event in network.trace if event.kind == "drop"]
    assert len(drops) == 90 and {event.reason for event in drops} == {"loss"}


def test_loss_drops_about_the_given_share_of_copies() -> None:
    network = run(random.Random(3), LinkModel(loss=0.3))
    sent = sum(1 for event in network.trace if event.kind == "send")
    dropped = sum(1 for event in network.trace if event.kind == "drop")
    assert sent == 90
    assert 0.15 < dropped / sent < 0.45


def test_certain_duplication_delivers_every_copy_twice() -> None:
    network = run(random.Random(1), LinkModel(duplication=1.0))
    received = payloads(network, "R2")
    assert len(received) == 2 * 30
    assert all(received.count(value) == 2 for value in received)


def test_a_copy_arrives_after_its_delay_not_before() -> None:
    network: Network[str] = Network(ROBOTS, random.Random(0), LinkModel(delay=2.0))
    network.endpoint("R1").send("R2", "late")
    network.advance(1.999)
    assert network.endpoint("R2").receive() == []
    assert network.next_due() == 2.0
    network.advance(2.0)
    assert payloads_str(network, "R2") == ["late"]
    assert network.trace[-1] == TraceEvent(2.0, "deliver", 0, 0, "R1", "R2")


def payloads_str(network: Network[str], robot: str) -> list[str]:
    return [envelope.payload for envelope in network.endpoint(robot).receive()]


def test_jitter_spreads_arrivals_but_never_reorders_a_link() -> None:
    network: Network[int] = Network(ROBOTS, random.Random(5), LinkModel(delay=0.5, jitter=1.0))
    for value in range(20):
        network.endpoint("R1").send("R2", value)
        network.advance(network.now + 0.01)
    network.advance(10.0)
    assert payloads(network, "R2") == list(range(20))
    times = [e.time for e in network.trace if e.kind == "deliver"]
    assert times == sorted(times) and len(set(times)) > 1


def link_orders(network: Network[int]) -> dict[tuple[str, str], list[int]]:
    """Per link, the copy numbers in the order they were delivered, repeats merged."""
    orders: dict[tuple[str, str], list[int]] = {}
    for event in network.trace:
        if event.kind == "deliver":
            order = orders.setdefault((event.src, event.dst), [])
            if not order or order[-1] != event.copy:
                order.append(event.copy)
    return orders


@given(
    st.integers(0, 2**32 - 1),
    st.floats(0, 1),
    st.dictionaries(st.integers(0, 89), st.floats(0, 30), max_size=10),
)
def test_no_link_is_reordered_under_jitter_duplicates_and_delays(
    seed: int, duplication: float, delays: dict[int, float]
) -> None:
    link = LinkModel(duplication=duplication, delay=0.1, jitter=3.0)
    faults = tuple(DelayCopy(copy, delay) for copy, delay in delays.items())
    network = run(random.Random(seed), link, faults)
    for order in link_orders(network).values():
        assert order == sorted(order)


def test_time_runs_forward_only() -> None:
    network: Network[int] = Network(ROBOTS, random.Random(0))
    network.advance(3.0)
    with pytest.raises(ValueError, match="time runs forward"):
        network.advance(2.0)


def test_unknown_robots_are_rejected_and_endpoints_attach_new_ones() -> None:
    network: Network[int] = Network(ROBOTS, random.Random(0))
    with pytest.raises(KeyError, match="R9"):
        network.endpoint("R1").send("R9", 1)
    late = network.endpoint("R9")  # a robot arriving during the mission
    network.endpoint("R1").broadcast(1)
    network.advance(0.0)
    assert [envelope.payload for envelope in late.receive()] == [1]
    assert network.robots == ("R1", "R2", "R3", "R9")


def test_an_endpoint_is_a_transport() -> None:
    network: Network[int] = Network(ROBOTS, random.Random(0))
    transport: Transport[int] = network.endpoint("R1")
    transport.send("R2", 5)
    network.advance(0.0)
    assert payloads(network, "R2") == [5]


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("loss", 1.5, "loss is a probability"),
        ("duplication", -0.1, "duplication is a probability"),
        ("delay", -1.0, "delay must be >= 0"),
        ("jitter", math.inf, "jitter must be a finite"),
    ],
)
def test_bad_link_models_are_rejected(field: str, value: float, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        LinkModel(**{field: value})


# --- scripted faults ----------------------------------------------------------------------


def test_drop_copy_loses_exactly_that_copy() -> None:
    # Broadcast from R1: copy 0 goes to R2, copy 1 to R3.
    network: Network[str] = Network(ROBOTS, random.Random(0), faults=[DropCopy(1)])
    network.endpoint("R1").broadcast("x")
    network.advance(0.0)
    assert payloads_str(network, "R2") == ["x"]
    assert payloads_str(network, "R3") == []
    assert TraceEvent(0.0, "drop", 1, -1, "R1", "R3", "scripted") in network.trace


def test_duplicate_copy_delivers_that_copy_twice_before_the_next() -> None:
    network: Network[str] = Network(ROBOTS, random.Random(0), faults=[DuplicateCopy(0, after=1.0)])
    network.endpoint("R1").send("R2", "x")
    network.endpoint("R1").send("R2", "y")
    network.advance(0.5)
    assert payloads_str(network, "R2") == ["x"]
    network.advance(1.0)
    assert payloads_str(network, "R2") == ["x", "y"]


def test_a_delayed_copy_holds_back_the_copies_behind_it() -> None:
    network: Network[str] = Network(
        ROBOTS, random.Random(0), LinkModel(delay=1.0), faults=[DelayCopy(0, 3.0)]
    )
    network.endpoint("R1").send("R2", "first")
    network.endpoint("R1").send("R2", "second")
    network.endpoint("R1").send("R3", "elsewhere")
    network.advance(2.9)
    assert payloads_str(network, "R2") == []
    assert payloads_str(network, "R3") == ["elsewhere"]
    network.advance(3.0)
    assert payloads_str(network, "R2") == ["first", "second"]


def test_a_delay_that_would_overtake_is_clamped() -> None:
    network: Network[str] = Network(
        ROBOTS, random.Random(0), LinkModel(delay=2.0), faults=[DelayCopy(1, 0.5)]
    )
    network.endpoint("R1").send("R2", "first")
    network.endpoint("R1").send("R2", "second")
    network.advance(1.9)
    assert payloads_str(network, "R2") == []
    network.advance(2.0)
    assert payloads_str(network, "R2") == ["first", "second"]


def test_a_crash_empties_the_links_into_and_out_of_the_robot() -> None:
    network: Network[str] = Network(ROBOTS, random.Random(0), LinkModel(delay=1.0))
    for name in ROBOTS:
        network.endpoint(name).broadcast(f"from {name}")
    network.crash("R2")
    network.endpoint("R1").send("R2", "too late")
    network.advance(5.0)
    assert payloads_str(network, "R1") == ["from R3"]
    assert payloads_str(network, "R3") == ["from R1"]
    assert payloads_str(network, "R2") == []
    crashed = {(e.src, e.dst) for e in network.trace if e.reason == "crash"}
    assert crashed == {("R1", "R2"), ("R3", "R2"), ("R2", "R1"), ("R2", "R3")}
    assert network.in_flight() == ()


def test_a_partition_cuts_only_across_groups_and_only_in_its_window() -> None:
    cut = Partition([{"R1", "R2"}, {"R3"}], start=1.0, end=2.0)
    network: Network[str] = Network(ROBOTS, random.Random(0), faults=[cut])
    for time in (0.0, 1.0, 1.5, 2.0):
        network.advance(time)
        network.endpoint("R1").broadcast(f"t{time}")
    network.advance(3.0)
    assert payloads_str(network, "R2") == ["t0.0", "t1.0", "t1.5", "t2.0"]
    assert payloads_str(network, "R3") == ["t0.0", "t2.0"]
    reasons = {event.reason for event in network.trace if event.kind == "drop"}
    assert reasons == {"partition"}


def test_robots_in_no_group_form_one_group() -> None:
    cut = Partition([{"R1"}], start=0.0, end=10.0)
    assert cut.separates("R1", "R2", 5.0)
    assert not cut.separates("R2", "R3", 5.0)
    assert not cut.separates("R1", "R2", 10.0)


def test_partition_groups_must_be_disjoint() -> None:
    with pytest.raises(ValueError, match="in two partition groups"):
        Partition([{"R1", "R2"}, {"R2"}], 0.0, 1.0)


def test_a_scripted_fault_changes_only_the_copy_it_names() -> None:
    plain = run(random.Random(11))
    scripted = run(random.Random(11), faults=(DropCopy(4),))

    def outcome(network: Network[int]) -> dict[int, list[str]]:
        kinds: dict[int, list[str]] = {}
        for event in network.trace:
            kinds.setdefault(event.copy, []).append(event.kind)
        return kinds

    before, after = outcome(plain), outcome(scripted)
    assert after[4] == ["send", "drop"]
    assert before[4] != after[4]
    assert {k: v for k, v in before.items() if k != 4} == {k: v for k, v in after.items() if k != 4}


# --- manual control, for fuzzers ----------------------------------------------------------


def test_held_copies_wait_for_manual_delivery() -> None:
    network: Network[str] = Network(ROBOTS, random.Random(0), LinkModel(delay=math.inf))
    network.endpoint("R1").broadcast("x")
    network.advance(100.0)
    assert network.next_due() is None
    flights = network.in_flight()
    assert [(f.flight, f.copy, f.receiver) for f in flights] == [(0, 0, "R2"), (1, 1, "R3")]
    network.deliver(1)
    assert payloads_str(network, "R3") == ["x"]
    assert payloads_str(network, "R2") == []
    extra = network.duplicate(0)
    network.deliver(0)
    network.drop(extra)
    assert payloads_str(network, "R2") == ["x"]
    assert network.in_flight() == ()
    assert network.trace[-1].reason == "manual"
    with pytest.raises(KeyError, match="no copy 0 in flight"):
        network.deliver(0)


def test_manual_delivery_takes_only_the_first_copy_of_a_link() -> None:
    network: Network[str] = Network(ROBOTS, random.Random(0), LinkModel(delay=math.inf))
    network.endpoint("R1").send("R2", "a")
    network.endpoint("R1").send("R2", "b")
    with pytest.raises(ValueError, match="behind copy 0 on link R1->R2"):
        network.deliver(1)
    network.drop(0)
    network.deliver(1)
    assert payloads_str(network, "R2") == ["b"]


@given(st.integers(0, 2**32 - 1), st.floats(0, 1), st.floats(0, 1))
def test_every_copy_is_delivered_or_dropped_and_counted_once(
    seed: int, loss: float, duplication: float
) -> None:
    network = run(random.Random(seed), LinkModel(loss=loss, duplication=duplication, jitter=3.0))
    sends = [e for e in network.trace if e.kind == "send"]
    drops = [e for e in network.trace if e.kind == "drop"]
    duplicates = [e for e in network.trace if e.kind == "duplicate"]
    delivered = sum(len(payloads(network, robot)) for robot in ROBOTS)
    assert [e.copy for e in sends] == list(range(90))
    assert delivered == len(sends) - len(drops) + len(duplicates)
    assert network.in_flight() == ()
