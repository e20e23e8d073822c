"""Mission pieces the DPTSS tests build by hand (§4.4, Algorithms 8-9)."""

from __future__ import annotations

from demircf.mission.model import Dependency, RelInfo, Robot, Task


def robot(robot_id: str, *caps: str) -> Robot:
    """A robot with `caps`, at the origin, of unit speed."""
    return Robot(robot_id, frozenset(caps), speed=1.0, start=(0.0, 0.0))


def task(task_id: int, cap: str, *deps: str, reqno: int = 1, reqcs: float | None = None) -> Task:
    """A VISIT task needing `cap`, with dependencies such as ``"H0"`` or ``"S1"``."""
    return Task(
        task_id,
        "VISIT",
        frozenset({cap}),
        tuple(Dependency.parse(dep) for dep in deps),
        reqno,
        RelInfo(reqcs=reqcs),
    )
