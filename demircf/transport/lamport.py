"""Lamport clocks (Lamport 1978): every envelope carries its sender's, so that the
per-process traces merge into one order consistent with happened-before."""

from __future__ import annotations


class LamportClock:
    """A counter ticked at each event and raised past every stamp received."""

    def __init__(self) -> None:
        self.value = 0

    def tick(self) -> int:
        """A local event (a trace line, a send): the clock's new value."""
        self.value += 1
        return self.value

    def observe(self, stamp: int) -> int:
        """A receipt of something stamped `stamp`: the clock moves past it."""
        self.value = max(self.value, stamp) + 1
        return self.value
