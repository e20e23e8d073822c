"""Fault windows: intervals of time in which the team's communication is degraded (§4.8).

One definition for every place that injects communication faults: the in-memory network
(`demircf.harness.network`), the simulator's radio and its fault schedule (`sim.radio`,
`sim.faults`). Each window holds from `start` to `end` (excluded):

* `LossWindow`: every copy is lost with probability `loss`;
* `Partition`: the team is cut into groups; copies between groups are lost;
* `Blackout`: some robots (everyone when none are named) neither send nor hear.

A window checks its values when it is made and raises `ValueError` if they are wrong.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass


class Window:
    """An interval of time from `start` to `end` (excluded)."""

    start: float
    end: float

    def covers(self, time: float) -> bool:
        """Whether the window holds at `time`."""
        return self.start <= time < self.end

    def _check_interval(self) -> None:
        if self.end < self.start:
            raise ValueError(
                f"an interval must not end ({self.end}) before it starts ({self.start})"
            )


@dataclass(frozen=True)
class LossWindow(Window):
    """From `start` to `end` the loss probability is `loss`."""

    loss: float
    start: float
    end: float

    def __post_init__(self) -> None:
        if not 0.0 <= self.loss <= 1.0:
            raise ValueError(f"loss is a probability in [0, 1], got {self.loss}")
        self._check_interval()


@dataclass(frozen=True)
class Partition(Window):
    """From `start` to `end` copies sent between robots of different `groups` are lost.
    Robots in no group form one more group together.

    Example: ``Partition((("R1", "R2"), ("R3",)), 10.0, 20.0)`` cuts R3 off from R1 and R2.
    """

    groups: tuple[tuple[str, ...], ...]
    start: float
    end: float

    def __init__(self, groups: Iterable[Iterable[str]], start: float, end: float) -> None:
        object.__setattr__(self, "groups", tuple(tuple(group) for group in groups))
        object.__setattr__(self, "start", start)
        object.__setattr__(self, "end", end)
        self._check_interval()
        names = [robot for group in self.groups for robot in group]
        if len(names) != len(set(names)):
            raise ValueError("a robot is in two partition groups")

    def separates(self, src: str, dst: str, time: float) -> bool:
        """Whether a copy sent from `src` to `dst` at `time` is cut by this partition."""
        return self.covers(time) and self._group(src) != self._group(dst)

    def _group(self, robot: str) -> int:
        for index, group in enumerate(self.groups):
            if robot in group:
                return index
        return len(self.groups)


@dataclass(frozen=True)
class Blackout(Window):
    """From `start` to `end` the radios of `robots` (everyone's when empty) are dead."""

    robots: tuple[str, ...]
    start: float
    end: float

    def __post_init__(self) -> None:
        self._check_interval()

    def cuts(self, src: str, dst: str, time: float) -> bool:
        """Whether a copy from `src` to `dst` sent at `time` is blacked out."""
        if not self.covers(time):
            return False
        return not self.robots or src in self.robots or dst in self.robots


def loss_at(windows: Sequence[LossWindow], time: float, base: float) -> float:
    """The loss probability in force at `time`: the latest of `windows` covering it, or
    `base`."""
    for window in reversed(windows):
        if window.covers(time):
            return window.loss
    return base
