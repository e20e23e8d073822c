"""An in-memory discrete-event network with faults, for tests and fuzzing (§4.6.2, §4.8).

`Network` carries opaque messages between named robots. Every send creates *copies*:
one for a peer-to-peer message, one per other robot for a broadcast. Copies are
numbered 0, 1, 2, ... in the order they are created; that number is how a scripted
fault names a copy. Each copy, independently:

* is lost with probability `LinkModel.loss`, or when a partition separates its sender
  and receiver at the time it is sent, or when either has crashed (`Network.crash`);
* is duplicated with probability `LinkModel.duplication` (the duplicate travels on
  its own delay);
* arrives after `LinkModel.delay` plus a uniform share of `LinkModel.jitter`.

Each ordered pair of robots is a lossy FIFO *link*, as the spec's network is (spec
`Demircf`: receiving takes a link's head, a duplication delivers the head without
removing it, a crash empties the links into and out of the crashed robot): a copy is
never due before the copy sent before it on its link, nor delivered while an earlier
copy (or a duplicate of one) is still in flight on that link. Jitter therefore spreads
arrivals but never reorders a link. A `DelayCopy` delay is a lower bound: a copy whose
scripted delay would make it overtake an earlier copy of its link is clamped to that
copy's due time, and the copies sent after it on its link are held back until it has
arrived (a lost copy still holds them back until its due time).

All chance comes from the random source passed in (`random.Random` or
`numpy.random.Generator`), four draws per copy whatever the faults, so the same seed and
the same sends give the same trace, and a scripted fault changes only the copy it names
(and the due times of the copies behind it on its link).
A fault schedule (`DropCopy`, `DuplicateCopy`, `DelayCopy` and the fault window
`demircf.harness.windows.Partition`) scripts events exactly; with ``loss=duplication=0``
the schedule is the only source of faults.

Time moves only when `Network.advance` is called; copies due by then are put in their
receivers' inboxes, which `Endpoint.receive` empties. A fuzzer can instead hold every
copy (``delay=math.inf``) and pick, step by step, which in-flight copy to `deliver`
(the first copy of its link), `drop` or `duplicate`.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Generic, Literal, Protocol, TypeVar

from demircf.harness.windows import Partition
from demircf.runtime.transport import Envelope

M = TypeVar("M")


class RandomSource(Protocol):
    """A source of uniform floats in [0, 1): `random.Random` or `numpy.random.Generator`."""

    def random(self) -> float:
        """The next uniform float in [0, 1)."""
        ...


@dataclass(frozen=True)
class LinkModel:
    """Per-copy fault probabilities and latency of every link.

    Attributes:
        loss: probability that a copy is dropped.
        duplication: probability that a copy is delivered twice.
        delay: the least latency of a copy, in seconds (math.inf holds copies until a
            manual `Network.deliver`).
        jitter: extra latency drawn uniformly from [0, jitter); never reorders a link.
    """

    loss: float = 0.0
    duplication: float = 0.0
    delay: float = 0.0
    jitter: float = 0.0

    def __post_init__(self) -> None:
        for name in ("loss", "duplication"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"{name} is a probability in [0, 1], got {value}")
        if not self.delay >= 0.0:
            raise ValueError(f"delay must be >= 0, got {self.delay}")
        if not (math.isfinite(self.jitter) and self.jitter >= 0.0):
            raise ValueError(f"jitter must be a finite number >= 0, got {self.jitter}")


@dataclass(frozen=True)
class DropCopy:
    """Scripted fault: copy number `copy` is lost."""

    copy: int


@dataclass(frozen=True)
class DuplicateCopy:
    """Scripted fault: copy number `copy` is delivered twice, the second `after` seconds
    after the first."""

    copy: int
    after: float = 0.0


@dataclass(frozen=True)
class DelayCopy:
    """Scripted fault: copy number `copy` takes `delay` seconds (no jitter), or as long as
    the copy before it on its link when that is longer (links are FIFO)."""

    copy: int
    delay: float


Fault = DropCopy | DuplicateCopy | DelayCopy | Partition
"""A scripted event of a fault schedule."""

TraceKind = Literal["send", "drop", "duplicate", "deliver"]


@dataclass(frozen=True)
class TraceEvent:
    """One line of the network's trace.

    Attributes:
        time: network time of the event.
        kind: ``send`` (a copy is created), ``drop``, ``duplicate`` or ``deliver``.
        copy: the copy number (a duplicate shares its original's number).
        flight: the in-flight id of the copy or duplicate concerned; -1 for a copy
            lost at send time, which never flies.
        src: sender.
        dst: receiver.
        reason: for drops, ``loss``, ``partition``, ``scripted``, ``crash`` or ``manual``.
    """

    time: float
    kind: TraceKind
    copy: int
    flight: int
    src: str
    dst: str
    reason: str = ""


@dataclass(frozen=True)
class InFlight(Generic[M]):
    """A copy (or duplicate) on its way: `flight` identifies it for manual control."""

    flight: int
    copy: int
    receiver: str
    due: float
    envelope: Envelope[M]


Link = tuple[str, str]
"""An ordered pair (sender, receiver): one FIFO link of the spec's network."""


class Network(Generic[M]):
    """The in-memory discrete-event network; see the module docstring.

    Args:
        robots: the robots attached at the start; `endpoint` attaches more.
        rng: the random source every chance draw comes from.
        link: the fault probabilities and latency of every link.
        faults: the scripted fault schedule.
    """

    def __init__(
        self,
        robots: Iterable[str],
        rng: RandomSource,
        link: LinkModel | None = None,
        faults: Iterable[Fault] = (),
    ) -> None:
        self._rng = rng
        self._link = link or LinkModel()
        self._now = 0.0
        self._inboxes: dict[str, list[Envelope[M]]] = {}
        self._flights: dict[int, InFlight[M]] = {}
        self._links: dict[Link, deque[int]] = {}
        self._copies: dict[int, list[int]] = {}
        self._last_due: dict[Link, float] = {}
        self._crashed: set[str] = set()
        self._next_copy = 0
        self._next_flight = 0
        self._drops: set[int] = set()
        self._duplicates: dict[int, float] = {}
        self._delays: dict[int, float] = {}
        self._partitions: list[Partition] = []
        self.trace: list[TraceEvent] = []
        for fault in faults:
            self._schedule(fault)
        for robot in robots:
            self._inboxes.setdefault(robot, [])

    def _schedule(self, fault: Fault) -> None:
        match fault:
            case DropCopy(copy):
                self._drops.add(copy)
            case DuplicateCopy(copy, after):
                self._duplicates[copy] = after
            case DelayCopy(copy, delay):
                self._delays[copy] = delay
            case Partition():
                self._partitions.append(fault)

    @property
    def now(self) -> float:
        """The network's clock, in seconds."""
        return self._now

    @property
    def robots(self) -> tuple[str, ...]:
        """The attached robots, sorted."""
        return tuple(sorted(self._inboxes))

    def endpoint(self, robot: str) -> Endpoint[M]:
        """The `Transport` of `robot`, attaching it first if it is new."""
        self._inboxes.setdefault(robot, [])
        return Endpoint(self, robot)

    def post(self, src: str, dst: str | None, payload: M) -> None:
        """Send `payload` from `src` to `dst`, or to every other robot when `dst` is None."""
        if src not in self._inboxes:
            raise KeyError(f"robot {src!r} is not attached")
        if dst is not None and dst not in self._inboxes:
            raise KeyError(f"robot {dst!r} is not attached")
        envelope = Envelope(src, dst, payload, self._now)
        receivers = [dst] if dst is not None else [r for r in self.robots if r != src]
        for receiver in receivers:
            self._send_copy(envelope, receiver)

    def crash(self, robot: str) -> None:
        """`robot` fails (fail-stop): the copies in flight into and out of it are lost, and
        so are those sent to it later (spec `RobotCrash`, `Carried`)."""
        self._crashed.add(robot)
        for lost in self.in_flight():
            if robot in (lost.envelope.src, lost.receiver):
                self._lose(lost.flight, "crash")

    def _send_copy(self, envelope: Envelope[M], receiver: str) -> None:
        copy = self._next_copy
        self._next_copy += 1
        link = self._link
        lost, doubled, jitter, jitter_again = (self._rng.random() for _ in range(4))
        src = envelope.src
        reason = ""
        if copy in self._drops:
            reason = "scripted"
        elif {src, receiver} & self._crashed:
            reason = "crash"
        elif any(cut.separates(src, receiver, self._now) for cut in self._partitions):
            reason = "partition"
        elif lost < link.loss:
            reason = "loss"
        if reason:
            self.trace.append(TraceEvent(self._now, "send", copy, -1, src, receiver))
            self.trace.append(TraceEvent(self._now, "drop", copy, -1, src, receiver, reason))
            return
        if copy in self._delays:
            due = self._now + self._delays[copy]
        else:
            due = self._now + link.delay + jitter * link.jitter
        pair = (src, receiver)
        floor = self._last_due.get(pair, -math.inf)
        self._links.setdefault(pair, deque()).append(copy)
        due = max(due, floor)
        flight = self._fly(copy, receiver, due, envelope)
        self.trace.append(TraceEvent(self._now, "send", copy, flight, src, receiver))
        if copy in self._duplicates:
            self._fly_duplicate(copy, receiver, due + self._duplicates[copy], envelope)
        elif doubled < link.duplication:
            again = self._now + link.delay + jitter_again * link.jitter
            self._fly_duplicate(copy, receiver, max(again, floor), envelope)
        self._last_due[pair] = max(self._flights[f].due for f in self._copies[copy])

    def _fly(self, copy: int, receiver: str, due: float, envelope: Envelope[M]) -> int:
        flight = self._next_flight
        self._next_flight += 1
        self._flights[flight] = InFlight(flight, copy, receiver, due, envelope)
        self._copies.setdefault(copy, []).append(flight)
        return flight

    def _fly_duplicate(self, copy: int, receiver: str, due: float, envelope: Envelope[M]) -> int:
        flight = self._fly(copy, receiver, due, envelope)
        self.trace.append(TraceEvent(self._now, "duplicate", copy, flight, envelope.src, receiver))
        return flight

    def in_flight(self) -> tuple[InFlight[M], ...]:
        """The copies on their way, in the order they were sent."""
        return tuple(self._flights[key] for key in sorted(self._flights))

    def _heads(self) -> list[InFlight[M]]:
        """The flights of every link's first copy (spec: the links' heads)."""
        return [self._flights[f] for queue in self._links.values() for f in self._copies[queue[0]]]

    def next_due(self) -> float | None:
        """When the next in-flight copy arrives by itself, or None when none will."""
        return min((f.due for f in self._heads() if math.isfinite(f.due)), default=None)

    def advance(self, now: float) -> None:
        """Move the clock to `now`, delivering every copy due by then in due order
        (copies due at the same time in the order they were sent), each link first in,
        first out."""
        if now < self._now:
            raise ValueError(f"time runs forward: {now} < {self._now}")
        while ready := [(f.due, f.flight) for f in self._heads() if f.due <= now]:
            due, flight = min(ready)
            self._now = max(self._now, due)
            self._arrive(flight)
        self._now = now

    def deliver(self, flight: int) -> None:
        """Deliver in-flight copy `flight` now, whatever its due time; it must be the first
        copy in flight on its link (ValueError otherwise)."""
        taken = self._take(flight)
        first = self._links[(taken.envelope.src, taken.receiver)][0]
        if taken.copy != first:
            raise ValueError(
                f"copy {taken.copy} is behind copy {first} on link "
                f"{taken.envelope.src}->{taken.receiver}: links are FIFO"
            )
        self._arrive(flight)

    def drop(self, flight: int) -> None:
        """Lose in-flight copy `flight`."""
        self._lose(self._take(flight).flight, "manual")

    def duplicate(self, flight: int) -> int:
        """Add a second copy of in-flight copy `flight`, due at the same time; its id."""
        original = self._take(flight)
        return self._fly_duplicate(
            original.copy, original.receiver, original.due, original.envelope
        )

    def _take(self, flight: int) -> InFlight[M]:
        try:
            return self._flights[flight]
        except KeyError:
            raise KeyError(f"no copy {flight} in flight") from None

    def _land(self, flight: int) -> InFlight[M]:
        """Take `flight` out of the air; its copy leaves its link with its last flight."""
        landed = self._flights.pop(flight)
        flights = self._copies[landed.copy]
        flights.remove(flight)
        if not flights:
            del self._copies[landed.copy]
            pair = (landed.envelope.src, landed.receiver)
            self._links[pair].remove(landed.copy)
            if not self._links[pair]:
                del self._links[pair]
        return landed

    def _lose(self, flight: int, reason: str) -> None:
        lost = self._land(flight)
        src = lost.envelope.src
        self.trace.append(
            TraceEvent(self._now, "drop", lost.copy, flight, src, lost.receiver, reason)
        )

    def _arrive(self, flight: int) -> None:
        arriving = self._land(flight)
        self._inboxes[arriving.receiver].append(arriving.envelope)
        self.trace.append(
            TraceEvent(
                self._now,
                "deliver",
                arriving.copy,
                flight,
                arriving.envelope.src,
                arriving.receiver,
            )
        )

    def take_inbox(self, robot: str) -> list[Envelope[M]]:
        """Empty and return the inbox of `robot`, oldest delivery first."""
        inbox = self._inboxes[robot]
        self._inboxes[robot] = []
        return inbox


class Endpoint(Generic[M]):
    """One robot's `Transport` on a `Network`."""

    def __init__(self, network: Network[M], robot: str) -> None:
        self._network = network
        self.robot = robot

    def send(self, dst: str, msg: M) -> None:
        """Send `msg` to `dst` alone."""
        self._network.post(self.robot, dst, msg)

    def broadcast(self, msg: M) -> None:
        """Send a copy of `msg` to every other attached robot."""
        self._network.post(self.robot, None, msg)

    def receive(self) -> list[Envelope[M]]:
        """The copies delivered to this robot since the last call."""
        return self._network.take_inbox(self.robot)
