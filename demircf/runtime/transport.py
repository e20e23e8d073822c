"""The transport a DEMiR-CF robot talks through (§4.6.2).

Robots mostly broadcast and sometimes send peer to peer (§4.6.2); nothing about a link is
assumed reliable: a copy may be lost, duplicated, delayed or reordered (§4.8). The
agent sees only this interface, so the same agent runs over the in-memory network of
`demircf.harness.network`, the simulator's radio or a real one. Messages are opaque payloads of
any type `M`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Generic, Protocol, TypeVar

M = TypeVar("M")


@dataclass(frozen=True)
class Envelope(Generic[M]):
    """One received copy of a message.

    Attributes:
        src: the sending robot.
        dst: the addressee of a peer-to-peer message, None for a broadcast.
        payload: the message itself.
        sent_at: the sender's clock when it was sent.
    """

    src: str
    dst: str | None
    payload: M
    sent_at: float


class Transport(Protocol[M]):
    """What a robot can do with the network: send, broadcast, receive."""

    def send(self, dst: str, msg: M) -> None:
        """Send `msg` to robot `dst` alone."""
        ...

    def broadcast(self, msg: M) -> None:
        """Send a copy of `msg` to every other robot."""
        ...

    def receive(self) -> list[Envelope[M]]:
        """The copies delivered since the last call, oldest delivery first."""
        ...
