"""The interest points of a search area (§6.4): the centres of a square grid's cells that
lie in the area's polygon. A split search's grid is `Scenario.search_spacing` apart."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from demircf.mission.model import Point
from sim.pathplan import polygon_distance


def interest_points(area: Sequence[Point], spacing: float) -> tuple[Point, ...]:
    """Centres of the `spacing` grid cells whose centre lies in the polygon `area`, row
    by row from the bottom."""
    xs, ys = [x for x, _ in area], [y for _, y in area]
    cols = np.arange(min(xs) + 0.5 * spacing, max(xs), spacing)
    rows = np.arange(min(ys) + 0.5 * spacing, max(ys), spacing)
    gx, gy = np.meshgrid(cols, rows)
    inside = polygon_distance(gx, gy, area) == 0.0
    return tuple(
        (round(float(x), 6), round(float(y), 6))
        for x, y, keep in zip(gx.ravel(), gy.ravel(), inside.ravel(), strict=True)
        if keep
    )
