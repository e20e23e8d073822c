"""The simulated radio: range-limited, lossy, slow broadcast between robots (§5.5.4, §4.8).

A robot transmits *frames*; a frame carries one copy per addressee (a broadcast is one
frame for every other robot, as on a real shared radio), so it costs air time once. The
thesis's Khepera radio sends at 9600 baud with 1 KiB buffers: a frame of `frame_bytes`
takes ``frame_bytes * 10 / baud`` seconds on the air (8N1), frames of one sender go out
one after another, and a frame that would overflow the sender's buffer of frames still
waiting is dropped. Each copy of a frame, independently:

* is lost when its receiver is out of `range_m` of the sender at transmission time, when
  a partition or a blackout cuts the pair, or with probability `loss` (a loss window of
  the fault schedule may change it for an interval);
* arrives `latency` seconds after the frame's air time ends, and never before the copy
  sent before it from the same sender to the same receiver: each ordered pair of robots
  is a FIFO link, as in the spec's network (spec `Demircf`);
* is dropped when its receiver's buffer already holds `buffer_bytes` not yet read, or
  when its sender or its receiver crashes before it arrives (`Radio.detach`; spec
  `RobotCrash` empties the links into and out of the crashed robot).

One uniform draw per copy from the seeded source, whatever the outcome, so the same
seed and the same sends give the same run. `Radio.trace` records every copy's fate.
"""

from __future__ import annotations

import heapq
import math
import random
from collections import deque
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Generic, TypeVar

from demircf.harness.windows import Blackout, LossWindow, Partition, loss_at
from demircf.mission.model import Point
from demircf.runtime.transport import Envelope

M = TypeVar("M")


@dataclass(frozen=True)
class RadioConfig:
    """The radio's physical limits.

    Attributes:
        range_m: how far a copy reaches, in metres (inf: everywhere).
        loss: probability that a copy is lost.
        latency: seconds from the end of a frame's air time to its delivery.
        baud: bits per second; inf for no bandwidth limit.
        frame_bytes: the size of one frame on the air.
        buffer_bytes: each sender's and receiver's buffer.
    """

    range_m: float = math.inf
    loss: float = 0.0
    latency: float = 0.01
    baud: float = 9600.0
    frame_bytes: int = 32
    buffer_bytes: int = 1024

    def __post_init__(self) -> None:
        if not 0.0 <= self.loss <= 1.0:
            raise ValueError(f"loss is a probability in [0, 1], got {self.loss}")
        if not (self.range_m > 0 and self.latency >= 0 and self.baud > 0):
            raise ValueError("range_m and baud must be > 0, latency >= 0")
        if not 0 < self.frame_bytes <= self.buffer_bytes:
            raise ValueError("frame_bytes must be > 0 and fit in buffer_bytes")

    @property
    def air_time(self) -> float:
        """Seconds one frame takes on the air (10 bits a byte)."""
        return self.frame_bytes * 10.0 / self.baud


@dataclass(frozen=True)
class RadioEvent:
    """One copy's fate: ``deliver`` or ``drop`` (with the reason)."""

    time: float
    kind: str
    src: str
    dst: str
    payload: object
    reason: str = ""


@dataclass
class _Flight(Generic[M]):
    """A copy in the air, due at `dst` at `due` (the heap orders flights by due time,
    then send order)."""

    due: float
    dst: str
    envelope: Envelope[M]


class Radio(Generic[M]):
    """The radio shared by all robots; see the module docstring.

    Args:
        config: the physical limits.
        position: where a robot is now (for the range limit).
        rng: the seeded random source.
        partitions, blackouts, losses: the scheduled cuts and loss windows
            (`demircf.harness.windows`).
    """

    def __init__(
        self,
        config: RadioConfig,
        position: Callable[[str], Point],
        rng: random.Random,
        partitions: Iterable[Partition] = (),
        blackouts: Iterable[Blackout] = (),
        losses: Iterable[LossWindow] = (),
    ) -> None:
        self.config = config
        self._position = position
        self._rng = rng
        self.partitions = list(partitions)
        self.blackouts = list(blackouts)
        self.losses = list(losses)
        self._now = 0.0
        self._inboxes: dict[str, list[Envelope[M]]] = {}
        self._held: dict[str, int] = {}
        self._queue: dict[str, deque[float]] = {}
        self._busy: dict[str, float] = {}
        self._due: list[tuple[float, int, _Flight[M]]] = []
        """The copies in flight as a heap of (due, send order, flight): tuples compare
        in C, where the dataclass's ordering was a Python call per comparison."""
        self._last_due: dict[tuple[str, str], float] = {}
        self._seq = 0
        self.trace: list[RadioEvent] = []

    @property
    def now(self) -> float:
        """The radio's clock."""
        return self._now

    @property
    def robots(self) -> tuple[str, ...]:
        """The attached robots, sorted."""
        return tuple(sorted(self._inboxes))

    def attach(self, robot: str) -> RadioEndpoint[M]:
        """Attach `robot` (a late arrival too) and return its transport."""
        self._inboxes.setdefault(robot, [])
        self._held.setdefault(robot, 0)
        return RadioEndpoint(self, robot)

    def detach(self, robot: str) -> None:
        """A crashed robot neither sends nor hears any more: the copies in flight from it
        or to it are dropped (spec `RobotCrash`)."""
        self._inboxes.pop(robot, None)
        self._held.pop(robot, None)
        kept = []
        for entry in self._due:
            flight = entry[2]
            if robot in (flight.envelope.src, flight.dst):
                self._log("drop", flight.envelope.src, flight.dst, flight.envelope.payload, "crash")
            else:
                kept.append(entry)
        heapq.heapify(kept)
        self._due = kept

    def in_flight_until(self, robot: str) -> float | None:
        """When the last copy now in flight from `robot` arrives; None when none is."""
        dues = [due for due, _, flight in self._due if flight.envelope.src == robot]
        return max(dues, default=None)

    def loss_at(self, time: float) -> float:
        """The loss probability in force at `time`: the latest window covering it, or the base."""
        return loss_at(self.losses, time, self.config.loss)

    def transmit(self, src: str, copies: Sequence[tuple[str, M]]) -> None:
        """Send one frame from `src` carrying a payload for each addressee."""
        if src not in self._inboxes or not copies:
            return
        config = self.config
        queue = self._queue.setdefault(src, deque())
        while queue and queue[0] <= self._now:
            queue.popleft()
        draws = [self._rng.random() for _ in copies]
        if (len(queue) + 1) * config.frame_bytes > config.buffer_bytes:
            for dst, payload in copies:
                self._log("drop", src, dst, payload, "send-buffer")
            return
        start = max(self._now, self._busy.get(src, 0.0))
        end = start + (0.0 if math.isinf(config.baud) else config.air_time)
        self._busy[src] = end
        queue.append(end)
        loss = self.loss_at(self._now)
        for (dst, payload), draw in zip(copies, draws, strict=True):
            reason = self._cut(src, dst, draw, loss)
            if reason:
                self._log("drop", src, dst, payload, reason)
                continue
            envelope = Envelope(src, dst, payload, self._now)
            due = max(end + config.latency, self._last_due.get((src, dst), -math.inf))
            self._last_due[(src, dst)] = due
            heapq.heappush(self._due, (due, self._seq, _Flight(due, dst, envelope)))
            self._seq += 1

    def _cut(self, src: str, dst: str, draw: float, loss: float) -> str:
        unreachable = self._unreachable(src, dst)
        if unreachable:
            return unreachable
        if draw < loss:
            return "loss"
        return ""

    def _unreachable(self, src: str, dst: str) -> str:
        """Why no copy from `src` reaches `dst` now whatever the loss draw, or ""."""
        now = self._now
        if dst not in self._inboxes:
            return "absent"
        if any(cut.separates(src, dst, now) for cut in self.partitions):
            return "partition"
        if any(cut.cuts(src, dst, now) for cut in self.blackouts):
            return "blackout"
        reach = self.config.range_m
        if reach != math.inf and math.dist(self._position(src), self._position(dst)) > reach:
            return "range"  # no position read for a radio of unlimited range
        return ""

    @property
    def cuts(self) -> bool:
        """Whether range, a partition or a blackout can ever cut a pair."""
        return self.config.range_m != math.inf or bool(self.partitions or self.blackouts)

    def reaches(self, src: str, dst: str) -> bool:
        """A copy from `src` reaches `dst` now but for chance and buffers: neither range
        nor a cut stops it (a receiver not attached is no cut of the pair)."""
        return self._unreachable(src, dst) in ("", "absent")

    def hears(self, a: str, b: str) -> bool:
        """`a` and `b` are in range of each other now, both ways, no cut between them
        (spec `Hears`): a copy between them is lost only by chance."""
        return not self._unreachable(a, b) and not self._unreachable(b, a)

    def advance(self, now: float) -> None:
        """Move the clock to `now`, delivering every copy due by then (in due order, ties
        in send order, so each link first in, first out)."""
        if now < self._now:
            raise ValueError(f"time runs forward: {now} < {self._now}")
        while self._due and self._due[0][0] <= now:
            flight = heapq.heappop(self._due)[2]
            self._now = max(self._now, flight.due)
            self._arrive(flight)
        self._now = now

    def _arrive(self, flight: _Flight[M]) -> None:
        envelope = flight.envelope
        dst = flight.dst
        size = self.config.frame_bytes
        if self._held[dst] + size > self.config.buffer_bytes:
            self._log("drop", envelope.src, dst, envelope.payload, "receive-buffer")
            return
        self._held[dst] += size
        self._inboxes[dst].append(envelope)
        self._log("deliver", envelope.src, dst, envelope.payload)

    def take_inbox(self, robot: str) -> list[Envelope[M]]:
        """Empty and return the inbox of `robot`, oldest delivery first."""
        inbox = self._inboxes.get(robot, [])
        if robot in self._inboxes:
            self._inboxes[robot] = []
            self._held[robot] = 0
        return inbox

    def _log(self, kind: str, src: str, dst: str, payload: M, reason: str = "") -> None:
        self.trace.append(RadioEvent(self._now, kind, src, dst, payload, reason))


class RadioEndpoint(Generic[M]):
    """One robot's `demircf.runtime.transport.Transport` over a `Radio`."""

    def __init__(self, radio: Radio[M], robot: str) -> None:
        self._radio = radio
        self.robot = robot

    def send(self, dst: str, msg: M) -> None:
        """Send `msg` to `dst` alone (one frame)."""
        self._radio.transmit(self.robot, [(dst, msg)])

    def broadcast(self, msg: M) -> None:
        """One frame with a copy of `msg` for every other attached robot."""
        others = [robot for robot in self._radio.robots if robot != self.robot]
        self._radio.transmit(self.robot, [(dst, msg) for dst in others])

    def receive(self) -> list[Envelope[M]]:
        """The copies delivered since the last call."""
        return self._radio.take_inbox(self.robot)
