"""Sub-commands of `demircf`; each module exposes `register(subparsers)`."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from demircf.commands import (
    campaign,
    check_trace,
    coverage,
    generate,
    mission,
    replay,
    replay_cex,
    run,
    sweep,
    tsp,
)

COMMANDS: list[Callable[[Any], None]] = [
    run.register,
    sweep.register,
    campaign.register,
    tsp.register,
    mission.register,
    generate.register,
    replay.register,
    check_trace.register,
    coverage.register,
    replay_cex.register,
]
