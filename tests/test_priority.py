"""Priority rules of §4.5.1.2 on a hand-computed activity network, and their invariants."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from demircf.mission.model import DepKind
from demircf.runtime.priority import (
    DEFAULT_RULE,
    RULES,
    ActivityNetwork,
    check_rule,
    descendants,
    earliest_starts,
    latest_starts,
    rule_values,
)

H, S = DepKind.HARD, DepKind.SOFT

# 0 (p=2) -H-> 2 (p=1) -H-> 4 (p=2)
# 0       -S-> 3 (p=4) -H-> 4
# 1 (p=3) stands alone.
NETWORK = ActivityNetwork(
    order=(0, 1, 2, 3, 4),
    duration={0: 2.0, 1: 3.0, 2: 1.0, 3: 4.0, 4: 2.0},
    reqno={0: 1, 1: 3, 2: 2, 3: 1, 4: 1},
    arcs=((0, 2, H), (0, 3, S), (2, 4, H), (3, 4, H)),
)

# By hand: EST(2) = ECT(0) = 2; EST(3) = EST(0) = 0 (start-to-start);
# EST(4) = max(ECT(2), ECT(3)) = max(3, 4) = 4. The horizon is ECT(4) = 6.
# Backward: LST(4) = 4; LST(3) = LST(4) - 4 = 0; LST(2) = LST(4) - 1 = 3;
# LST(1) = 6 - 3 = 3; LST(0) = min(6 - 2, LST(2) - 2, LST(3)) = 0.
EXPECTED: dict[str, dict[int, float]] = {
    "SPT": {0: 2, 1: 3, 2: 1, 3: 4, 4: 2},
    "LPT": {0: -2, 1: -3, 2: -1, 3: -4, 4: -2},
    "MIS": {0: -2, 1: 0, 2: -1, 3: -1, 4: 0},
    "LIS": {0: 2, 1: 0, 2: 1, 3: 1, 4: 0},
    "MTS": {0: -3, 1: 0, 2: -1, 3: -1, 4: 0},
    "LTS": {0: 3, 1: 0, 2: 1, 3: 1, 4: 0},
    "GRPW": {0: -9, 1: -3, 2: -3, 3: -6, 4: -2},
    "EST": {0: 0, 1: 0, 2: 2, 3: 0, 4: 4},
    "ECT": {0: 2, 1: 3, 2: 3, 3: 4, 4: 6},
    "LST": {0: 0, 1: 3, 2: 3, 3: 0, 4: 4},
    "LCT": {0: 2, 1: 6, 2: 4, 3: 4, 4: 6},
    "MSLK": {0: 0, 1: 3, 2: 1, 3: 0, 4: 0},
    "GRR": {0: -1, 1: -3, 2: -2, 3: -1, 4: -1},
}


def test_every_rule_of_section_4_5_1_2_has_a_hand_computed_case() -> None:
    assert set(EXPECTED) == set(RULES)
    assert len(RULES) == 13


@pytest.mark.parametrize("rule", RULES)
def test_rule_values_match_the_hand_computation(rule: str) -> None:
    assert rule_values(NETWORK, rule) == pytest.approx(EXPECTED[rule])


def test_algorithm_7_orders_by_completion_time_by_default() -> None:
    assert DEFAULT_RULE == "ECT"


def test_descendants_are_transitive_bit_sets_over_positions() -> None:
    assert descendants(NETWORK) == {0: 0b11100, 1: 0, 2: 0b10000, 3: 0b10000, 4: 0}


def test_rule_names_are_read_case_insensitively() -> None:
    assert check_rule("mslk") == "MSLK"
    assert rule_values(NETWORK, "grr") == EXPECTED["GRR"]


def test_an_unknown_rule_is_rejected_with_the_rule_list() -> None:
    with pytest.raises(ValueError, match=r"unknown priority rule 'FIFO'.*SPT"):
        rule_values(NETWORK, "FIFO")


def test_an_arc_against_the_order_is_rejected() -> None:
    with pytest.raises(ValueError, match="against the order"):
        ActivityNetwork((0, 1), {0: 1.0, 1: 1.0}, {0: 1, 1: 1}, ((1, 0, H),))


def test_an_arc_to_a_task_outside_the_network_is_rejected() -> None:
    with pytest.raises(ValueError, match="leaves the network"):
        ActivityNetwork((0,), {0: 1.0}, {0: 1}, ((0, 7, H),))


def test_an_empty_network_has_no_values() -> None:
    empty = ActivityNetwork((), {}, {}, ())
    assert all(rule_values(empty, rule) == {} for rule in RULES)


@st.composite
def networks(draw: st.DrawFn) -> ActivityNetwork:
    size = draw(st.integers(0, 12))
    durations = draw(st.lists(st.floats(0, 10), min_size=size, max_size=size))
    arcs = []
    for after in range(size):
        for before in draw(st.sets(st.integers(0, max(after - 1, 0)), max_size=3)):
            if before < after:
                arcs.append((before, after, draw(st.sampled_from([H, S]))))
    return ActivityNetwork(
        tuple(range(size)),
        dict(enumerate(durations)),
        dict.fromkeys(range(size), 1),
        tuple(arcs),
    )


@given(networks())
def test_earliest_and_latest_times_respect_every_arc(network: ActivityNetwork) -> None:
    est = earliest_starts(network)
    lst = latest_starts(network, est)
    p = network.duration
    tolerance = 1e-9
    for task in network.order:
        assert est[task] >= 0
        assert lst[task] >= est[task] - tolerance
    for before, after, kind in network.arcs:
        if kind is H:
            assert est[after] >= est[before] + p[before] - tolerance
            assert lst[after] >= lst[before] + p[before] - tolerance
        else:
            assert est[after] >= est[before] - tolerance
            assert lst[after] >= lst[before] - tolerance


@given(networks())
def test_some_task_has_zero_slack_on_a_non_empty_network(network: ActivityNetwork) -> None:
    slack = rule_values(network, "MSLK")
    if network.order:
        assert min(slack.values()) == pytest.approx(0.0, abs=1e-9)


def test_a_task_cannot_precede_itself() -> None:
    with pytest.raises(ValueError, match=r"^arc 0 -> 0 goes against the order$"):
        ActivityNetwork((0,), {0: 1.0}, {0: 1}, ((0, 0, H),))


def test_an_unknown_rule_is_refused_naming_every_rule() -> None:
    with pytest.raises(ValueError) as refused:
        check_rule("nope")
    assert str(refused.value) == f"unknown priority rule 'nope'; choose one of {', '.join(RULES)}"
