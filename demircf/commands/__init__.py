"""Sub-commands of `demircf`; each module exposes `register(subparsers)`."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from demircf.commands import demo, generate, mission, replay, tsp

COMMANDS: list[Callable[[Any], None]] = [
    demo.register,
    tsp.register,
    mission.register,
    generate.register,
    replay.register,
]
