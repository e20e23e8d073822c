"""Sub-commands of `demircf`; each module exposes `register(subparsers)`."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from demircf.commands import campaign, generate, mission, replay, run, sweep, tsp

COMMANDS: list[Callable[[Any], None]] = [
    run.register,
    sweep.register,
    campaign.register,
    tsp.register,
    mission.register,
    generate.register,
    replay.register,
]
