"""Priority rules for ordering a rough schedule (Sariel 2007, §4.5.1.2).

§4.5.1.2 generates rough schedules as a topological sort of the mission DAG "fed by
different priority rules" taken from project scheduling (Brucker and Knust, 2006). This
module computes, for every task of an activity network, the value a rule ranks it by;
a *smaller* value always means a *higher* priority, so the "most"/"greatest" rules are
negated.

The activity network is the unfinished part of a mission (`ActivityNetwork`): each task
has an estimated processing time p, and each arc is a precedence constraint that still
binds. A hard arc u → v is finish-to-start (v starts after u is finished); a soft arc is
start-to-start (v may run in parallel with u but does not start before it), the reading
of §4.2 item 4. Times are measured from now: a task with no binding predecessor may start
at time 0.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Final, Literal, get_args

from demircf.mission.model import DepKind

Rule = Literal[
    "SPT", "LPT", "MIS", "LIS", "MTS", "LTS", "GRPW", "EST", "ECT", "LST", "LCT", "MSLK", "GRR"
]
"""The priority rules listed in §4.5.1.2."""

RULES: Final[tuple[Rule, ...]] = get_args(Rule)

DEFAULT_RULE: Final[Rule] = "ECT"
"""Algorithm 7 orders the depth-first list by ascending estimated completion time."""


@dataclass(frozen=True)
class ActivityNetwork:
    """Tasks, processing times and binding precedence arcs, in topological order.

    Attributes:
        order: task ids, every task after all of its predecessors.
        duration: estimated processing time p of each task in `order`.
        reqno: robots each task needs (the resource of the GRR rule).
        arcs: binding constraints ``(before, after, kind)`` between tasks of `order`.
    """

    order: tuple[int, ...]
    duration: Mapping[int, float]
    reqno: Mapping[int, int]
    arcs: tuple[tuple[int, int, DepKind], ...]

    def __post_init__(self) -> None:
        position = {task: index for index, task in enumerate(self.order)}
        for before, after, _ in self.arcs:
            if before not in position or after not in position:
                raise ValueError(f"arc {before} -> {after} leaves the network")
            if position[before] >= position[after]:
                raise ValueError(f"arc {before} -> {after} goes against the order")

    def successors(self) -> dict[int, list[tuple[int, DepKind]]]:
        """Immediate successors of every task with the kind of the arc to each."""
        succ: dict[int, list[tuple[int, DepKind]]] = {task: [] for task in self.order}
        for before, after, kind in self.arcs:
            succ[before].append((after, kind))
        return succ

    def predecessors(self) -> dict[int, list[tuple[int, DepKind]]]:
        """Immediate predecessors of every task with the kind of the arc from each."""
        pred: dict[int, list[tuple[int, DepKind]]] = {task: [] for task in self.order}
        for before, after, kind in self.arcs:
            pred[after].append((before, kind))
        return pred


def earliest_starts(network: ActivityNetwork) -> dict[int, float]:
    """Earliest starting time of every task, by a forward pass (rule EST).

    EST(v) = max(0, ECT(u) over hard predecessors u, EST(u) over soft predecessors u).
    """
    pred = network.predecessors()
    est: dict[int, float] = {}
    for task in network.order:
        start = 0.0
        for before, kind in pred[task]:
            bound = est[before] + network.duration[before] if kind is DepKind.HARD else est[before]
            start = max(start, bound)
        est[task] = start
    return est


def latest_starts(network: ActivityNetwork, est: Mapping[int, float]) -> dict[int, float]:
    """Latest starting time of every task that keeps the earliest makespan (rule LST).

    The horizon is the largest earliest completion time; a backward pass gives
    LST(u) = min(horizon - p(u), LST(v) - p(u) over hard successors v, LST(v) over soft
    successors v).
    """
    duration = network.duration
    horizon = max((est[task] + duration[task] for task in network.order), default=0.0)
    succ = network.successors()
    lst: dict[int, float] = {}
    for task in reversed(network.order):
        latest = horizon - duration[task]
        for after, kind in succ[task]:
            bound = lst[after] - duration[task] if kind is DepKind.HARD else lst[after]
            latest = min(latest, bound)
        lst[task] = latest
    return lst


def descendants(network: ActivityNetwork) -> dict[int, int]:
    """Every task's transitive successors as a bit set over positions in `order`."""
    position = {task: index for index, task in enumerate(network.order)}
    succ = network.successors()
    below: dict[int, int] = {}
    for task in reversed(network.order):
        bits = 0
        for after, _ in succ[task]:
            bits |= below[after] | (1 << position[after])
        below[task] = bits
    return below


def rule_values(network: ActivityNetwork, rule: str) -> dict[int, float]:
    """The value `rule` ranks each task by; smaller means scheduled earlier (§4.5.1.2).

    The name is read as by `check_rule`.
    """
    return _RULES[check_rule(rule)](network)


def _spt(network: ActivityNetwork) -> dict[int, float]:
    """SPT, activity-based: the smallest processing time first."""
    return {task: network.duration[task] for task in network.order}


def _lpt(network: ActivityNetwork) -> dict[int, float]:
    """LPT, activity-based: the longest processing time first."""
    return {task: -network.duration[task] for task in network.order}


def _immediate_successor_counts(network: ActivityNetwork) -> dict[int, int]:
    return {task: len(after) for task, after in network.successors().items()}


def _mis(network: ActivityNetwork) -> dict[int, float]:
    """MIS, network-based: the most immediate successors first."""
    return {task: -count for task, count in _immediate_successor_counts(network).items()}


def _lis(network: ActivityNetwork) -> dict[int, float]:
    """LIS, network-based: the least immediate successors first."""
    return {task: float(count) for task, count in _immediate_successor_counts(network).items()}


def _mts(network: ActivityNetwork) -> dict[int, float]:
    """MTS, network-based: the most total (transitive) successors first."""
    return {task: -bits.bit_count() for task, bits in descendants(network).items()}


def _lts(network: ActivityNetwork) -> dict[int, float]:
    """LTS, network-based: the least total (transitive) successors first."""
    return {task: float(bits.bit_count()) for task, bits in descendants(network).items()}


def _grpw(network: ActivityNetwork) -> dict[int, float]:
    """GRPW, network-based: the greatest rank positional weight first.

    The weight is the task's own processing time plus that of all its successors, the
    "processing time of all successors" of §4.5.1.2.
    """
    times = [network.duration[task] for task in network.order]
    values: dict[int, float] = {}
    for task, bits in descendants(network).items():
        weight = network.duration[task]
        while bits:
            lowest = bits & -bits
            weight += times[lowest.bit_length() - 1]
            bits ^= lowest
        values[task] = -weight
    return values


def _est(network: ActivityNetwork) -> dict[int, float]:
    """EST, critical-path-based: the smallest earliest starting time first."""
    return earliest_starts(network)


def _ect(network: ActivityNetwork) -> dict[int, float]:
    """ECT, critical-path-based: the smallest earliest completion time first."""
    est = earliest_starts(network)
    return {task: est[task] + network.duration[task] for task in network.order}


def _lst(network: ActivityNetwork) -> dict[int, float]:
    """LST, critical-path-based: the smallest latest starting time first."""
    return latest_starts(network, earliest_starts(network))


def _lct(network: ActivityNetwork) -> dict[int, float]:
    """LCT, critical-path-based: the smallest latest completion time first."""
    lst = latest_starts(network, earliest_starts(network))
    return {task: lst[task] + network.duration[task] for task in network.order}


def _mslk(network: ActivityNetwork) -> dict[int, float]:
    """MSLK, critical-path-based: the minimum slack LST - EST first."""
    est = earliest_starts(network)
    lst = latest_starts(network, est)
    return {task: lst[task] - est[task] for task in network.order}


def _grr(network: ActivityNetwork) -> dict[int, float]:
    """GRR, resource-based: the greatest resource requirement (reqno, §7.2.3) first."""
    return {task: -network.reqno[task] for task in network.order}


_RULES: Final[Mapping[str, Callable[[ActivityNetwork], dict[int, float]]]] = {
    "SPT": _spt,
    "LPT": _lpt,
    "MIS": _mis,
    "LIS": _lis,
    "MTS": _mts,
    "LTS": _lts,
    "GRPW": _grpw,
    "EST": _est,
    "ECT": _ect,
    "LST": _lst,
    "LCT": _lct,
    "MSLK": _mslk,
    "GRR": _grr,
}


def check_rule(name: str) -> Rule:
    """`name` as a `Rule`, case-insensitively; ValueError naming the rules otherwise."""
    upper = name.upper()
    for rule in RULES:
        if rule == upper:
            return rule
    raise ValueError(f"unknown priority rule {name!r}; choose one of {', '.join(RULES)}")
