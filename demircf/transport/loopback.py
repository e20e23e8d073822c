"""An in-memory `TimedTransport` hub: the fault layer's tests and in-process runs."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Generic, TypeVar

from demircf.runtime.transport import Envelope
from demircf.transport.links import Timed

M = TypeVar("M")


class LoopbackHub(Generic[M]):
    """Lossless FIFO delivery between endpoints of one process."""

    def __init__(self) -> None:
        self.inboxes: dict[str, list[Envelope[Timed[M]]]] = {}
        self.frames = 0

    def endpoint(self, robot: str) -> LoopbackEndpoint[M]:
        """The transport of `robot` on this hub."""
        self.inboxes.setdefault(robot, [])
        return LoopbackEndpoint(self, robot)


class LoopbackEndpoint(Generic[M]):
    """One robot's side of a `LoopbackHub`."""

    def __init__(self, hub: LoopbackHub[M], robot: str) -> None:
        self.hub = hub
        self.robot = robot

    def send_frame(self, copies: Sequence[tuple[str, Timed[M]]], sent_at: float) -> None:
        """Deliver each copy to its addressee's inbox at once."""
        self.hub.frames += 1
        for dst, timed in copies:
            if dst in self.hub.inboxes:
                self.hub.inboxes[dst].append(Envelope(self.robot, dst, timed, sent_at))

    def receive(self) -> list[Envelope[Timed[M]]]:
        """Empty and return this robot's inbox."""
        inbox = self.hub.inboxes[self.robot]
        self.hub.inboxes[self.robot] = []
        return inbox
