"""Task selection: which task a free robot announces next (the DPTSS decision, §4.4).

The agent asks a `Selector` for a task to auction whenever it is free. The agent still
checks the spec's preconditions of `RobotSelectTask` and `RobotDirectExecute` itself, so
a selector only ranks. `cheapest_candidate` is a plain rule that needs nothing but the
agent's beliefs; `demircf.dptss` decisions plug in through the same interface.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol


class Candidates(Protocol):
    """What a selector reads of a free robot."""

    def candidates(self) -> Sequence[int]:
        """Tasks the robot may announce now, in topological order (`RobotSelectTask`)."""
        ...

    def executable(self, task: int) -> bool:
        """Whether enough capable robots are believed alive for the task's reqno (§4.4)."""
        ...

    def cost(self, robot: str, task: int) -> float:
        """A robot's cost for a task."""
        ...

    @property
    def me(self) -> str:
        """The robot's id."""
        ...


class Selector(Protocol):
    """Chooses the task a free robot auctions, or None to stay idle."""

    def __call__(self, agent: Candidates) -> int | None:
        """The task to announce, among `agent.candidates()`, or None."""
        ...


def cheapest_candidate(agent: Candidates) -> int | None:
    """The executable candidate with the lowest own cost (ties: the earlier in topological
    order); a candidate that is not executable only when no other is, since the belief
    that its robots failed may be false."""
    options = agent.candidates()
    if not options:
        return None
    return min(
        enumerate(options),
        key=lambda pair: (not agent.executable(pair[1]), agent.cost(agent.me, pair[1]), pair[0]),
    )[1]
