"""Merging per-process traces by Lamport order (docs/trace-format.md, "Launched runs").

Each process of a launched run writes its trace lines with the Lamport stamp it gave
them (`demircf.transport.lamport`). A copy's receipt is stamped past its send, and a
process's lines are stamped in its own order, so sorting by stamp (ties by process,
then by the process's own order) is a linear extension of happened-before: every
receive comes after its send, every process's lines keep their order.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


@dataclass(frozen=True, order=True)
class Stamped:
    """One trace line of process `proc`, its Lamport stamp and its place in the process."""

    lamport: int
    proc: str
    seq: int
    line: dict[str, Any] = field(compare=False)


class MergeError(ValueError):
    """A per-process trace file that cannot be read (where and why in the message)."""


def read_stamped(path: Path) -> list[Stamped]:
    """The stamped lines of a per-process trace file (`write_stamped`)."""
    out: list[Stamped] = []
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise MergeError(f"{path}: cannot read: {error.strerror}") from None
    for number, raw in enumerate(text.splitlines(), 1):
        try:
            record = json.loads(raw)
            out.append(
                Stamped(
                    int(record["lamport"]),
                    str(record["proc"]),
                    int(record["seq"]),
                    dict(record["line"]),
                )
            )
        except (json.JSONDecodeError, KeyError, TypeError, ValueError) as error:
            raise MergeError(f"{path}:{number}: not a stamped trace line: {error}") from None
    return out


def stamped_record(item: Stamped) -> str:
    """One line of a per-process trace file."""
    record = {"lamport": item.lamport, "proc": item.proc, "seq": item.seq, "line": item.line}
    return json.dumps(record, sort_keys=True, separators=(",", ":"))


def merge(streams: Iterable[Iterable[Stamped]]) -> list[dict[str, Any]]:
    """The lines of all `streams` in Lamport order (ties: process, then its order)."""
    every = sorted(item for stream in streams for item in stream)
    return [item.line for item in every]
