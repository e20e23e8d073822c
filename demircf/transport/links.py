"""A fault layer any transport can take: the scenario's radio at the transport (§4.8).

`FaultLayer` wraps a transport of `Timed` copies and is itself a `Transport` of plain
messages. It decides each copy's fate at the sender, as `sim.radio` does, with one
uniform draw per copy from the sender's seeded source (and one more for a duplicate):

* lost when the receiver is out of `LinkConfig.range_m` of the sender at send time (the
  bodies' positions come from the world's clock), when a partition or a blackout cuts
  the pair, with probability `loss` (a loss window may change it), or when the sender's
  buffer of frames not yet on the air is full;
* duplicated with probability `dup` (delivered twice in a row: the spec's duplicate of
  a link's head);
* due at the receiver ``latency`` plus a uniform jitter in ``[0, jitter]`` seconds after
  its frame's air time ends (frames of one sender go on the air one after another), and
  never before the copy sent before it on the same link: each ordered pair of robots is
  a FIFO link, as the spec's network is (spec `Demircf`).

The receiver holds each copy until its due time and delivers only copies sent before its
current time, in due order (ties by sender and link sequence). A crashed robot's copies
still held are dropped (`detach`; spec `RobotCrash` empties its links). Every fate is an
event in `events`, so every loss is recorded; the transport below must lose nothing
(Zenoh's reliable, blocking congestion control).
"""

from __future__ import annotations

import math
import random
from collections import deque
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Generic, Protocol, TypeVar

from demircf.harness.windows import Blackout, LossWindow, Partition, loss_at
from demircf.mission.model import Point
from demircf.runtime.transport import Envelope

M = TypeVar("M")


@dataclass(frozen=True)
class Timed(Generic[M]):
    """A copy as the fault layer hands it down: its payload, its due time at the
    receiver, its link sequence number, how many deliveries (2: duplicated) and the
    sender's Lamport stamp."""

    payload: M
    due: float
    seq: int
    times: int = 1
    lamport: int = 0


class TimedTransport(Protocol[M]):
    """What `FaultLayer` needs below it: one frame to many addressees, and receipt."""

    def send_frame(self, copies: Sequence[tuple[str, Timed[M]]], sent_at: float) -> None:
        """Put one frame on the wire carrying each ``(dst, copy)``."""
        ...

    def receive(self) -> list[Envelope[Timed[M]]]:
        """The copies received since the last call."""
        ...


@dataclass(frozen=True)
class LinkConfig:
    """The links' physical limits and fault rates.

    Attributes:
        range_m: how far a copy reaches, in metres (inf: everywhere).
        loss: the base probability that a copy is lost.
        latency: seconds from the end of a frame's air time to its delivery.
        jitter: the delay's uniform spread on top of `latency`, in seconds.
        dup: the probability that a delivered copy is delivered twice.
        air_time: seconds one frame takes on the air (0: no bandwidth limit).
        buffer_frames: frames a sender holds that are not yet on the air.
    """

    range_m: float = math.inf
    loss: float = 0.0
    latency: float = 0.01
    jitter: float = 0.0
    dup: float = 0.0
    air_time: float = 0.0
    buffer_frames: int = 1 << 30

    def __post_init__(self) -> None:
        for name in ("loss", "dup"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"{name} is a probability in [0, 1], got {value}")
        if not (self.range_m > 0 and self.latency >= 0 and self.jitter >= 0):
            raise ValueError("range_m must be > 0, latency and jitter >= 0")
        if self.air_time < 0 or self.buffer_frames < 1:
            raise ValueError("air_time must be >= 0 and buffer_frames >= 1")


@dataclass(frozen=True)
class LinkEvent:
    """One copy's fate: ``deliver`` or ``drop`` (with the reason), at `time`."""

    time: float
    kind: str
    src: str
    dst: str
    payload: object
    reason: str = ""


@dataclass
class Windows:
    """The fault schedule's windows in force over the links (`demircf.harness.windows`)."""

    partitions: list[Partition] = field(default_factory=list)
    blackouts: list[Blackout] = field(default_factory=list)
    losses: list[LossWindow] = field(default_factory=list)


class FaultLayer(Generic[M]):
    """Robot `robot`'s side of the faulty links over `inner`; see the module docstring.

    Args:
        inner: the transport below (it must not lose copies).
        robot: this robot.
        config: the links' limits and rates.
        rng: this sender's seeded source.
        windows: partitions, blackouts and loss windows.
        stamp: the Lamport stamp to put on a frame sent now.
    """

    def __init__(
        self,
        inner: TimedTransport[M],
        robot: str,
        config: LinkConfig,
        rng: random.Random,
        windows: Windows | None = None,
        stamp: Callable[[], int] = lambda: 0,
    ) -> None:
        self.inner = inner
        self.robot = robot
        self.config = config
        self.windows = windows or Windows()
        self._rng = rng
        self._stamp = stamp
        self.now = 0.0
        self.positions: Mapping[str, Point] = {}
        self.peers: tuple[str, ...] = ()
        self.gone: set[str] = set()
        self.events: list[LinkEvent] = []
        self.frames_sent = 0
        """Frames handed to the transport below (the receivers' barrier counts them)."""
        self._seq: dict[str, int] = {}
        self._last_due: dict[str, float] = {}
        self._busy = 0.0
        self._queue: deque[float] = deque()
        self._held: list[tuple[float, str, int, Envelope[Timed[M]]]] = []

    # ---- the world's view ----

    def advance(self, now: float, positions: Mapping[str, Point], peers: Iterable[str]) -> None:
        """Move to time `now`, with the bodies at `positions` and `peers` the live robots."""
        if now < self.now:
            raise ValueError(f"time runs forward: {now} < {self.now}")
        self.now = now
        self.positions = dict(positions)
        self.peers = tuple(sorted(set(peers) - {self.robot}))

    def detach(self, robot: str) -> None:
        """`robot` crashed: the copies from it still held here are dropped."""
        self.gone.add(robot)
        kept = []
        for item in self._held:
            if item[1] == robot:
                envelope = item[3]
                self._log("drop", robot, self.robot, envelope.payload.payload, "crash")
            else:
                kept.append(item)
        self._held = kept

    # ---- Transport ----

    def send(self, dst: str, msg: M) -> None:
        """Send `msg` to `dst` alone (one frame)."""
        self.transmit([(dst, msg)])

    def broadcast(self, msg: M) -> None:
        """One frame with a copy of `msg` for every live peer."""
        self.transmit([(dst, msg) for dst in self.peers])

    def transmit(self, copies: Sequence[tuple[str, M]]) -> None:
        """One frame carrying a copy for each addressee, each copy's fate drawn."""
        if not copies:
            return
        config = self.config
        draws = [(self._rng.random(), self._rng.random(), self._rng.random()) for _ in copies]
        while self._queue and self._queue[0] <= self.now:
            self._queue.popleft()
        if len(self._queue) + 1 > config.buffer_frames:
            for dst, payload in copies:
                self._log("drop", self.robot, dst, payload, "send-buffer")
            return
        end = max(self.now, self._busy) + config.air_time
        self._busy = end
        self._queue.append(end)
        loss = loss_at(self.windows.losses, self.now, config.loss)
        stamp = self._stamp()
        out: list[tuple[str, Timed[M]]] = []
        for (dst, payload), (draw, twice, spread) in zip(copies, draws, strict=True):
            reason = self._cut(dst, draw, loss)
            if reason:
                self._log("drop", self.robot, dst, payload, reason)
                continue
            due = end + config.latency + spread * config.jitter
            due = max(due, self._last_due.get(dst, -math.inf))
            self._last_due[dst] = due
            seq = self._seq[dst] = self._seq.get(dst, 0) + 1
            times = 2 if twice < config.dup else 1
            out.append((dst, Timed(payload, due, seq, times, stamp)))
        if out:
            self.frames_sent += 1
            self.inner.send_frame(out, self.now)

    def _cut(self, dst: str, draw: float, loss: float) -> str:
        reason = self._unreachable(dst)
        if reason:
            return reason
        if draw < loss:
            return "loss"
        return ""

    def _unreachable(self, dst: str) -> str:
        """Why no copy from this robot reaches `dst` now whatever the loss draw, or ""."""
        now, src = self.now, self.robot
        if dst in self.gone or dst not in self.peers:
            return "absent"
        if any(cut.separates(src, dst, now) for cut in self.windows.partitions):
            return "partition"
        if any(cut.cuts(src, dst, now) for cut in self.windows.blackouts):
            return "blackout"
        here, there = self.positions.get(src), self.positions.get(dst)
        if here is not None and there is not None and math.dist(here, there) > self.config.range_m:
            return "range"
        return ""

    @property
    def cuts(self) -> bool:
        """Whether range, a partition or a blackout can ever cut a pair."""
        windows = self.windows
        return self.config.range_m != math.inf or bool(windows.partitions or windows.blackouts)

    def reaches(self, _src: str, dst: str) -> bool:
        """A copy from this robot (the layer sends no other's) reaches `dst` now but for
        chance and buffers: neither range nor a cut stops it (`demircf.runtime.trace.Reach`)."""
        return self._unreachable(dst) in ("", "absent")

    def receive(self) -> list[Envelope[M]]:
        """The copies due by now (sent before now), oldest due first."""
        return [envelope for envelope, _ in self.receive_stamped()]

    def receive_stamped(self) -> list[tuple[Envelope[M], int]]:
        """As `receive`, each copy with its sender's Lamport stamp."""
        for envelope in self.inner.receive():
            timed = envelope.payload
            if envelope.dst != self.robot:
                continue
            if envelope.src in self.gone:  # in flight when its sender crashed
                self._log("drop", envelope.src, self.robot, timed.payload, "crash")
                continue
            self._held.append((timed.due, envelope.src, timed.seq, envelope))
        self._held.sort(key=lambda item: item[:3])
        due = [i for i in self._held if i[0] <= self.now and i[3].sent_at < self.now]
        self._held = [i for i in self._held if not (i[0] <= self.now and i[3].sent_at < self.now)]
        out: list[tuple[Envelope[M], int]] = []
        for _, src, _, envelope in due:
            timed = envelope.payload
            plain = Envelope(src, envelope.dst, timed.payload, envelope.sent_at)
            for _ in range(timed.times):
                out.append((plain, timed.lamport))
                self._log("deliver", src, self.robot, timed.payload)
        return out

    def held(self) -> int:
        """Copies received and not yet due."""
        return len(self._held)

    def in_flight_until(self) -> float | None:
        """When the last copy this robot sent is due; None before it sent any."""
        return max(self._last_due.values(), default=None)

    def _log(self, kind: str, src: str, dst: str, payload: object, reason: str = "") -> None:
        self.events.append(LinkEvent(self.now, kind, src, dst, payload, reason))

    def take_events(self) -> list[LinkEvent]:
        """The events since the last call."""
        events, self.events = self.events, []
        return events
