"""The wire format of a multi-process run, version 1 (docs/trace-format.md, "Launched runs").

Every frame starts with the same 14 bytes: the magic ``DCF``, the wire version, the
frame kind and the sender's Lamport clock (an unsigned 64-bit integer, big-endian).

* A ``COPY`` frame (kind 1) is one transmission of a protocol message (Table 4.3; all 21
  types, the geometry ones ``OBS_LOCATE``, ``OBS_CLEAR`` and ``MY_LOCATION`` included): the
  sender, the frame's number among the sender's frames, the send time, then one entry per
  addressee that the fault layer let through (the addressee, its link's sequence number,
  the time the copy is due at it, how many times it is delivered: 2 for a duplicate),
  then the fields of `demircf.runtime.messages.Message` but its addressee. Numbers are
  big-endian; strings are UTF-8 behind a 1-byte length (2 bytes for the task description,
  which is compact JSON of the septuple of §4.2).
* A ``CONTROL`` frame (kind 2) carries one JSON object: the clock, the body states, the
  agents' reports and the commands of the agent↔body seam.

`decode` never raises anything but `WireError`: a truncated, foreign or other-version
frame, or one whose message fails `demircf.runtime.messages.problem`'s shape checks, is
rejected whole, and the receiver counts it as lost (§4.8).
"""

from __future__ import annotations

import json
import math
import struct
from dataclasses import dataclass
from typing import Any

from demircf.mission.model import Dependency, DepKind, PrecInfo, RelInfo, Task
from demircf.runtime.messages import Message
from generated.message_types import MsgType

MAGIC = b"DCF"
WIRE_VERSION = 1
KIND_COPY = 1
KIND_CONTROL = 2
_HEAD = struct.Struct(">3sBBQ")
_ENTRY = struct.Struct(">IdB")
_MAX_DSTS = 255


class WireError(ValueError):
    """A frame that is not a frame of this wire version (why, in the message)."""


@dataclass(frozen=True)
class Entry:
    """One addressee of a COPY frame: its link's sequence number (1, 2, ... on the link
    from the sender to it), when the copy is due there, and how many deliveries (2: the
    fault layer duplicated it)."""

    dst: str
    seq: int
    due: float
    times: int = 1


@dataclass(frozen=True)
class CopyFrame:
    """A decoded COPY frame: `message` has an empty addressee (each entry names one)."""

    lamport: int
    src: str
    number: int
    sent_at: float
    entries: tuple[Entry, ...]
    message: Message
    wall: float = 0.0


@dataclass(frozen=True)
class ControlFrame:
    """A decoded CONTROL frame: its Lamport stamp and JSON object."""

    lamport: int
    body: dict[str, Any]


Frame = CopyFrame | ControlFrame


class _Writer:
    def __init__(self) -> None:
        self.parts: list[bytes] = []

    def str8(self, text: str) -> None:
        raw = text.encode("utf-8")
        if len(raw) > 255:
            raise WireError(f"string too long for the wire: {text[:20]!r}...")
        self.parts += [bytes([len(raw)]), raw]

    def pack(self, fmt: str, *values: Any) -> None:
        self.parts.append(struct.pack(fmt, *values))


class _Reader:
    def __init__(self, data: bytes, at: int) -> None:
        self.data = data
        self.at = at

    def take(self, size: int) -> bytes:
        if self.at + size > len(self.data):
            raise WireError(f"truncated frame: {len(self.data)} bytes")
        chunk = self.data[self.at : self.at + size]
        self.at += size
        return chunk

    def unpack(self, fmt: str) -> tuple[Any, ...]:
        return struct.unpack(fmt, self.take(struct.calcsize(fmt)))

    def str8(self) -> str:
        (size,) = self.unpack(">B")
        try:
            return self.take(size).decode("utf-8")
        except UnicodeDecodeError:
            raise WireError("a string is not UTF-8") from None


def task_record(task: Task) -> list[Any]:
    """The compact JSON form of a task's septuple (§4.2)."""
    info, prec = task.relinfo, task.precinfo
    return [
        task.id,
        task.type,
        sorted(task.reqcap),
        [[d.task, d.kind.letter] for d in task.deplist],
        task.reqno,
        [
            info.location,
            info.destination,
            [list(p) for p in info.area],
            info.object,
            info.reqcs,
            [[robot, [list(p) for p in points]] for robot, points in info.instances],
        ],
        [prec.state, prec.estimated_achievement_time, prec.execution_cost],
    ]


def _point(value: Any) -> tuple[float, float] | None:
    if value is None:
        return None
    x, y = value
    return (float(x), float(y))


def task_from_record(record: Any) -> Task:
    """The task `task_record` wrote; WireError when `record` is not one."""
    try:
        tid, kind, reqcap, deps, reqno, info, prec = record
        location, destination, area, obj, reqcs, instances = info
        kinds = {k.letter: k for k in DepKind}
        task = Task(
            int(tid),
            str(kind),
            frozenset(str(c) for c in reqcap),
            tuple(Dependency(int(t), kinds[k]) for t, k in deps),
            int(reqno),
            RelInfo(
                _point(location),
                _point(destination),
                tuple(_point(p) for p in area),  # type: ignore[misc]
                None if obj is None else str(obj),
                None if reqcs is None else float(reqcs),
                tuple((str(r), tuple(_point(p) for p in ps)) for r, ps in instances),  # type: ignore[misc]
            ),
            PrecInfo(str(prec[0]), prec[1], prec[2]),
        )
    except (TypeError, ValueError, KeyError, IndexError) as error:
        raise WireError(f"malformed task description: {error}") from None
    if isinstance(record[0], bool) or not isinstance(record[0], int):
        raise WireError("a task id must be an integer")
    return task


def encode_copy(
    lamport: int,
    src: str,
    number: int,
    sent_at: float,
    entries: list[Entry],
    msg: Message,
    wall: float = 0.0,
) -> bytes:
    """One COPY frame of `msg` from `src` to `entries` (the message's own dst is ignored)."""
    if len(entries) > _MAX_DSTS:
        raise WireError(f"at most {_MAX_DSTS} addressees a frame")
    out = _Writer()
    out.parts.append(_HEAD.pack(MAGIC, WIRE_VERSION, KIND_COPY, lamport))
    out.str8(src)
    out.pack(">Idd", number, sent_at, wall)
    out.pack(">B", len(entries))
    for entry in entries:
        out.str8(entry.dst)
        out.parts.append(_ENTRY.pack(entry.seq, entry.due, entry.times))
    out.str8(str(msg.type))
    out.pack(">q", msg.task)
    out.pack(">B", len(msg.arg))
    for robot in sorted(msg.arg):
        out.str8(robot)
    out.pack(">d", msg.cost)
    out.pack(">B", len(msg.costs))
    for robot, cost in msg.costs:
        out.str8(robot)
        out.pack(">d", cost)
    out.pack(">d", msg.sent_at)
    out.pack(">B", len(msg.caps))
    for cap in sorted(msg.caps):
        out.str8(cap)
    out.pack(">I", msg.revision)
    info = b"" if msg.info is None else _compact(task_record(msg.info)).encode("utf-8")
    if len(info) > 0xFFFF:
        raise WireError("task description too long for the wire")
    out.pack(">H", len(info))
    out.parts.append(info)
    return b"".join(out.parts)


def encode_control(lamport: int, body: dict[str, Any]) -> bytes:
    """One CONTROL frame carrying the JSON object `body`."""
    return _HEAD.pack(MAGIC, WIRE_VERSION, KIND_CONTROL, lamport) + _compact(body).encode("utf-8")


def _compact(value: Any) -> str:
    return json.dumps(value, separators=(",", ":"), sort_keys=True, allow_nan=True)


def decode(data: bytes) -> Frame:
    """The frame `data` holds; WireError when it is not a frame of this version."""
    if len(data) < _HEAD.size:
        raise WireError(f"too short for a frame: {len(data)} bytes")
    magic, version, kind, lamport = _HEAD.unpack_from(data)
    if magic != MAGIC:
        raise WireError("not a DEMiR-CF frame (bad magic)")
    if version != WIRE_VERSION:
        raise WireError(f"wire version {version}, this agent speaks {WIRE_VERSION}")
    if kind == KIND_CONTROL:
        try:
            body = json.loads(data[_HEAD.size :].decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as error:
            raise WireError(f"control frame is not JSON: {error}") from None
        if not isinstance(body, dict):
            raise WireError("control frame is not a JSON object")
        return ControlFrame(lamport, body)
    if kind != KIND_COPY:
        raise WireError(f"unknown frame kind {kind}")
    return _decode_copy(_Reader(data, _HEAD.size), lamport)


def _decode_copy(read: _Reader, lamport: int) -> CopyFrame:
    src = read.str8()
    number, sent_at, wall = read.unpack(">Idd")
    entries = []
    for _ in range(read.unpack(">B")[0]):
        dst = read.str8()
        seq, due, times = _ENTRY.unpack(read.take(_ENTRY.size))
        if not (math.isfinite(due) and times in (1, 2)):
            raise WireError(f"bad entry for {dst!r}")
        entries.append(Entry(dst, seq, due, times))
    name = read.str8()
    try:
        kind = MsgType(name)
    except ValueError:
        raise WireError(f"unknown message type {name!r}") from None
    (task,) = read.unpack(">q")
    arg = frozenset(read.str8() for _ in range(read.unpack(">B")[0]))
    (cost,) = read.unpack(">d")
    costs = []
    for _ in range(read.unpack(">B")[0]):
        robot = read.str8()
        costs.append((robot, read.unpack(">d")[0]))
    (msg_sent,) = read.unpack(">d")
    caps = frozenset(read.str8() for _ in range(read.unpack(">B")[0]))
    (revision,) = read.unpack(">I")
    (size,) = read.unpack(">H")
    raw = read.take(size)
    if read.at != len(read.data):
        raise WireError(f"{len(read.data) - read.at} bytes after the frame's end")
    info = None
    if size:
        try:
            info = task_from_record(json.loads(raw.decode("utf-8")))
        except (UnicodeDecodeError, json.JSONDecodeError) as error:
            raise WireError(f"task description is not JSON: {error}") from None
    if not (math.isfinite(sent_at) and math.isfinite(msg_sent) and math.isfinite(wall)):
        raise WireError("send times must be finite")
    message = Message(kind, src, "", task, arg, cost, tuple(costs), msg_sent, caps, info, revision)
    if math.isnan(cost) or cost < 0 or any(math.isnan(c) or c < 0 for _, c in costs):
        raise WireError("costs must be numbers >= 0")
    if info is not None and info.id != task:
        raise WireError("the task description is of another task")
    return CopyFrame(lamport, src, number, sent_at, tuple(entries), message, wall)
