"""`ZenohTransport`: the `TimedTransport` a `FaultLayer` runs over in a launched run.

A robot puts its COPY frames (`demircf.transport.wire`) on ``demircf/<run>/copy/<robot>``
with reliable, blocking congestion control, so that Zenoh never drops one: every loss
is the fault layer's, and recorded. It subscribes to every robot's copies; the
subscriber's callback only queues the raw bytes (no Zenoh call, no blocking in a
callback). `receive` decodes them: a frame that is malformed, of another wire version,
not from the robot its key names, or of a robot not in the run is rejected whole,
counted in `rejected` and otherwise ignored, as a lost copy is (§4.8).
"""

from __future__ import annotations

import contextlib
import queue
import time
from collections.abc import Collection, Mapping, Sequence
from dataclasses import replace

import zenoh

from demircf.runtime.messages import Message
from demircf.runtime.transport import Envelope
from demircf.transport.keys import KeySpace
from demircf.transport.links import Timed
from demircf.transport.wire import CopyFrame, Entry, WireError, decode, encode_copy


class ZenohTransport:
    """Robot `robot`'s COPY frames over `session` in run `keys`; `team`: the robots
    whose frames are taken."""

    def __init__(
        self, session: zenoh.Session, keys: KeySpace, robot: str, team: Collection[str]
    ) -> None:
        self.robot = robot
        self.keys = keys
        self.team = frozenset(team)
        self._inbox: queue.SimpleQueue[tuple[str, bytes, float]] = queue.SimpleQueue()
        self._publisher = session.declare_publisher(
            keys.copy(robot), congestion_control=zenoh.CongestionControl.BLOCK
        )
        self._subscriber = session.declare_subscriber(keys.copy("*"), self._on_sample)
        self.frames_sent = 0
        self.frames_seen: dict[str, int] = {}
        self.rejected: list[str] = []
        self.latencies: list[float] = []
        """Wall seconds from each frame's put to its arrival here (one machine's clock)."""
        self._ready: list[Envelope[Timed[Message]]] = []

    def _on_sample(self, sample: zenoh.Sample) -> None:
        self._inbox.put((str(sample.key_expr), sample.payload.to_bytes(), time.time()))

    def send_frame(self, copies: Sequence[tuple[str, Timed[Message]]], sent_at: float) -> None:
        """One COPY frame: the message of the copies, an entry for each addressee."""
        if not copies:
            return
        self.frames_sent += 1
        first = copies[0][1]
        entries = [Entry(dst, t.seq, t.due, t.times) for dst, t in copies]
        data = encode_copy(
            first.lamport,
            self.robot,
            self.frames_sent,
            sent_at,
            entries,
            first.payload,
            time.time(),
        )
        self._publisher.put(data)

    def _drain(self) -> None:
        while True:
            try:
                key, data, arrived = self._inbox.get_nowait()
            except queue.Empty:
                return
            self._take(key, data, arrived)

    def _take(self, key: str, data: bytes, arrived: float) -> None:
        try:
            frame = decode(data)
        except WireError as error:
            self.rejected.append(f"{key}: {error}")
            return
        if not isinstance(frame, CopyFrame):
            self.rejected.append(f"{key}: not a COPY frame")
            return
        if frame.src != self.keys.name_of(key) or frame.src not in self.team:
            self.rejected.append(f"{key}: a frame of {frame.src!r}, not of this key's robot")
            return
        if frame.src == self.robot:
            return
        self.latencies.append(arrived - frame.wall)
        seen = self.frames_seen.get(frame.src, 0)
        self.frames_seen[frame.src] = max(seen, frame.number)
        for entry in frame.entries:
            if entry.dst != self.robot:
                continue
            msg = replace(frame.message, dst=self.robot)
            timed = Timed(msg, entry.due, entry.seq, entry.times, frame.lamport)
            self._ready.append(Envelope(frame.src, self.robot, timed, frame.sent_at))

    def receive(self) -> list[Envelope[Timed[Message]]]:
        """The copies to this robot received since the last call, in arrival order."""
        self._drain()
        ready, self._ready = self._ready, []
        return ready

    def wait_frames(self, counts: Mapping[str, int], timeout: float) -> bool:
        """Wait until `counts[src]` frames of each `src` are in; False at `timeout` s."""
        deadline = time.monotonic() + timeout
        while True:
            self._drain()
            seen = self.frames_seen
            missing = [s for s, n in counts.items() if s != self.robot and seen.get(s, 0) < n]
            if not missing:
                return True
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            try:
                key, data, arrived = self._inbox.get(timeout=min(left, 0.05))
            except queue.Empty:
                continue
            self._take(key, data, arrived)

    def close(self) -> None:
        """Undeclare the subscriber and the publisher (the session is the caller's)."""
        for entity in (self._subscriber, self._publisher):
            with contextlib.suppress(zenoh.ZError):
                entity.undeclare()
