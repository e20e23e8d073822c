"""MCM regions (§6.2.1-6.2.2, Eq. 6.1/6.2): how they are cut, named, described, walked;
and the small area a crawler cut off from the team searches, then the rings around it
(§6.3)."""

from __future__ import annotations

import math

from demircf.planning.regions import (
    REGION_TYPE,
    RegionNames,
    define,
    local_cells,
    local_rings,
    members,
    next_waypoint,
    region_cost,
    region_task,
)

GRID = {i: (float(10 * (i % 5)), float(10 * (i // 5))) for i in range(25)}


def test_regions_partition_the_unvisited_waypoints_in_near_equal_shares() -> None:
    positions = {"U1": (0.0, 0.0), "U2": (40.0, 0.0), "U3": (20.0, 40.0)}
    cut = define(("U1", "U2", "U3"), positions, GRID)
    parts = list(cut.values())
    assert sorted(w for part in parts for w in part) == sorted(GRID)
    assert sorted(len(part) for part in parts) == [8, 8, 9]
    assert 0 in cut["U1"] and 4 in cut["U2"] and 22 in cut["U3"]  # each its nearest corner


def test_anyone_with_the_same_knowledge_cuts_the_same_regions() -> None:
    positions = {"U1": (3.0, 1.0), "U2": (5.0, 1.0)}
    unvisited = {w: p for w, p in GRID.items() if w % 3}
    assert define(("U1", "U2"), positions, unvisited) == define(
        ("U1", "U2"), dict(reversed(positions.items())), dict(reversed(unvisited.items()))
    )


def test_a_lone_uuv_takes_every_waypoint_and_fewer_waypoints_than_uuvs_leave_some_none() -> None:
    assert define(("U1",), {"U1": (0.0, 0.0)}, GRID) == {"U1": tuple(sorted(GRID))}
    positions = {"U1": (0.0, 0.0), "U2": (1.0, 0.0), "U3": (2.0, 0.0)}
    cut = define(("U1", "U2", "U3"), positions, {7: GRID[7]})
    assert list(cut.values()) == [(7,)]


def test_region_ids_rank_newer_and_better_informed_definitions_higher() -> None:
    names = RegionNames(waypoints=121, slots=4)
    early, informed, later = names.id(10, 5, 3), names.id(10, 40, 0), names.id(11, 0, 0)
    assert names.epoch(early) < names.epoch(informed) < names.epoch(later)
    assert names.visited(informed) == 40 and (informed - names.base) % names.slots == 0
    assert names.is_region(early) and not names.is_region(120)


def test_a_region_task_names_its_waypoints_and_bids_by_its_interest_point() -> None:
    task = region_task(names_id := 1_000_123, (3, 8, 13), GRID, frozenset({"SONAR"}))
    assert task.id == names_id and task.type == REGION_TYPE and task.reqcap == {"SONAR"}
    assert members(task) == (3, 8, 13)
    assert task.relinfo.location == (30.0, 10.0)
    points = [GRID[w] for w in members(task)]
    assert region_cost((30.0, -5.0), points) == 5.0  # the nearer end: its first waypoint
    assert region_cost((0.0, 0.0), []) == 0.0


def test_the_walk_leans_toward_a_boundary_waypoint() -> None:
    """Eq. 6.2 with alpha 2/3: of two waypoints equally near, the robot goes first to
    the one nearer an end of the region, so that its diameter is travelled once."""
    row = [(0.0, 0.0), (10.0, 0.0), (20.0, 0.0), (30.0, 0.0), (50.0, 0.0)]
    assert next_waypoint((15.0, 0.0), row) == 1
    assert next_waypoint((0.0, 0.0), row) == 0


def test_a_crawlers_small_area_is_the_cells_whose_centres_lie_within_its_radius() -> None:
    """§6.3 at loss 1: 40-wide cells (two 20 ft camera ranges) tile the area from its
    origin; a crawler deployed in the corner gets the 2 x 2 block within 80 of it."""
    cells = local_cells((4.0, 4.0), 80.0, 40.0, (200.0, 200.0))
    assert cells == ((20.0, 20.0), (60.0, 20.0), (20.0, 60.0), (60.0, 60.0))
    assert local_cells((4.0, 4.0), 0.0, 40.0, (200.0, 200.0)) == ()
    # The last cell of a row or column is narrower when the area is not a multiple.
    assert local_cells((95.0, 95.0), 10.0, 40.0, (100.0, 100.0)) == ((90.0, 90.0),)
    middle = local_cells((100.0, 100.0), 50.0, 40.0, (200.0, 200.0))
    assert (100.0, 100.0) in middle and len(middle) == 5  # the centre cell and its four sides


def test_the_rings_around_a_small_area_partition_the_world_outward() -> None:
    """§6.3 at loss 1: ring 0 is the small area; ring k adds the cells within one more
    cell spacing, so a cut-off crawler searches outward until the world is searched."""
    anchor, spacing, size = (4.0, 4.0), 40.0, (200.0, 200.0)
    rings = local_rings(anchor, 80.0, spacing, size)
    assert rings[0] == local_cells(anchor, 80.0, spacing, size)
    assert [len(ring) for ring in rings] == [4, 4, 5, 7, 4, 1]
    every = [c for ring in rings for c in ring]
    assert sorted(every) == sorted(local_cells(anchor, 1e9, spacing, size))  # each once
    for k, ring in enumerate(rings[1:], start=1):
        far = [math.dist(c, anchor) for c in ring]
        assert 80.0 + (k - 1) * spacing < min(far) and max(far) <= 80.0 + k * spacing
    assert local_rings(anchor, 0.0, spacing, size) == ()
    assert local_rings(anchor, 80.0, spacing, (0.0, 0.0)) == ()  # a world with no cells
    # An empty ring is left out: from the centre of a lone cell the world is one ring.
    assert local_rings((20.0, 20.0), 10.0, spacing, (40.0, 40.0)) == (((20.0, 20.0),),)
