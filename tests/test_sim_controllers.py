"""Controllers: GoTo around obstacles and an unreachable goal (§5.5.3), box pushing by
one or two robots (§7.3), pick-up and delivery, coverage, and the spiral search (§5.4)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from control_loop import run

from bench import sim_speed
from sim.bodies import GRAVITY, GROUND_FRICTION
from sim.controllers import (
    DONE,
    FAILED,
    Carry,
    Controller,
    ControlOutcome,
    CoverRegion,
    Drop,
    GoTo,
    PickUp,
    SpiralSearch,
    lawnmower,
)
from sim.pushing import PushBox, box_depth
from sim.world import World

RADIUS = 0.07
MAX_FORCE = 2.0


def robot(world: World, id: str, pos: tuple[float, float], *caps: str) -> None:
    world.add_robot(id, pos, frozenset(caps), RADIUS, 0.4, MAX_FORCE, mass=0.5)


def test_goto_reaches_a_point_behind_a_wall() -> None:
    world = World(seed=0, size=(5.0, 5.0))
    world.add_obstacle(rect=(2.0, 0.0, 2.3, 4.0))
    robot(world, "r", (1.0, 1.0))
    go = GoTo("r", (4.0, 1.0))
    assert run(world, {"r": go}, 60.0) == {"r": DONE}
    assert math.dist(world.position("r"), (4.0, 1.0)) <= RADIUS
    # It went round the wall's free end, never through it.
    assert all(not (2.0 - RADIUS < x < 2.3 + RADIUS) or y > 4.0 for x, y in world.paths()["r"])
    assert world.path_length("r") > 6.0


def test_a_walled_in_target_fails_as_unreachable() -> None:
    world = World(seed=0, size=(5.0, 5.0))
    for wall in (
        (3.0, 3.0, 4.0, 3.1),
        (3.0, 3.9, 4.0, 4.0),
        (3.0, 3.0, 3.1, 4.0),
        (3.9, 3.0, 4.0, 4.0),
    ):
        world.add_obstacle(rect=wall)
    robot(world, "r", (1.0, 1.0))
    assert GoTo("r", (3.5, 3.5)).step(world) == FAILED("unreachable")


def test_a_crashed_robot_goes_nowhere() -> None:
    world = World(seed=0, size=(5.0, 5.0))
    robot(world, "r", (1.0, 1.0))
    world.robot_crash("r")
    assert GoTo("r", (3.0, 3.0)).step(world) == FAILED("crashed")


def heavy_box_world(pushers: int) -> tuple[World, dict[str, Controller]]:
    world = World(seed=0, size=(5.0, 5.0))
    heavy = 1.5 * MAX_FORCE / (GROUND_FRICTION * GRAVITY)
    world.add_box("box", (2.0, 2.5), (0.4, 0.4), mass=heavy)
    offsets = [0.0] if pushers == 1 else [-0.1, 0.1]
    controllers: dict[str, Controller] = {}
    for index, offset in enumerate(offsets):
        robot(world, f"r{index}", (1.0, 1.5 + index * 2.0))
        controllers[f"r{index}"] = PushBox(f"r{index}", "box", (3.5, 2.5), offset=offset)
    return world, controllers


def test_two_robots_push_the_heavy_box_to_its_goal() -> None:
    world, controllers = heavy_box_world(2)
    assert run(world, controllers, 60.0) == {"r0": DONE, "r1": DONE}
    assert math.dist(world.position("box"), (3.5, 2.5)) < 0.1


def test_one_robot_alone_cannot_push_the_heavy_box() -> None:
    world, controllers = heavy_box_world(1)
    status = run(world, controllers, 20.0)
    assert status["r0"].outcome is ControlOutcome.RUNNING
    assert math.dist(world.position("box"), (2.0, 2.5)) < 0.02
    assert controllers["r0"].pushing  # type: ignore[attr-defined]


def test_an_item_is_picked_up_carried_and_dropped() -> None:
    world = World(seed=0, size=(5.0, 5.0))
    robot(world, "r", (1.0, 1.0), "GRIPPER")
    world.add_item("item", (2.0, 3.0))
    for controller in (PickUp("r", "item"), Carry("r", (4.0, 1.0)), Drop("r")):
        assert run(world, {"r": controller}, 60.0) == {"r": DONE}
    assert math.dist(world.position("item"), (4.0, 1.0)) <= RADIUS + 1e-3
    assert world.items["item"].carrier is None


def test_picking_up_needs_a_gripper() -> None:
    world = World(seed=0, size=(5.0, 5.0))
    robot(world, "r", (1.0, 1.0))
    world.add_item("item", (2.0, 3.0))
    assert PickUp("r", "item").step(world) == FAILED("no gripper")


def test_the_lawnmower_sweeps_rows_spacing_apart_alternating_ends() -> None:
    assert lawnmower([(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (0.0, 1.0)], 0.5) == [
        (0.0, 0.25),
        (2.0, 0.25),
        (2.0, 0.75),
        (0.0, 0.75),
    ]


def test_coverage_visits_the_whole_region() -> None:
    world = World(seed=0, size=(5.0, 5.0))
    robot(world, "r", (0.5, 0.5))
    region = [(1.0, 1.0), (3.0, 1.0), (3.0, 2.5), (1.0, 2.5)]
    spacing = 0.3
    assert run(world, {"r": CoverRegion("r", region, spacing)}, 120.0) == {"r": DONE}
    path = world.paths()["r"]
    for k in range(11):
        for j in range(6):
            probe = (1.0 + 0.2 * k, 1.0 + 0.3 * j)
            assert min(math.dist(probe, p) for p in path) <= spacing, probe


def test_the_spiral_grows_as_a_plus_b_theta_and_stops_at_the_deadline() -> None:
    world = World(seed=0, size=(10.0, 10.0))
    robot(world, "r", (5.2, 5.0))
    search = SpiralSearch("r", (5.0, 5.0), a=0.2, b=0.1, deadline=30.0)
    samples = []
    while (status := search.step(world)).outcome is ControlOutcome.RUNNING:
        world.step()
        samples.append((search.theta, math.dist(world.position("r"), (5.0, 5.0))))
    assert status == FAILED("deadline")
    assert world.time == pytest.approx(30.0)
    assert search.radius == pytest.approx(0.2 + 0.1 * search.theta)
    assert search.theta > 2 * math.pi
    for theta, radius in samples[len(samples) // 4 :]:
        assert radius == pytest.approx(0.2 + 0.1 * theta, abs=3 * RADIUS)
    # The robot brakes once the search is over.
    world.run(2.0)
    assert math.hypot(*world.robots["r"].body.linearVelocity) < 1e-3


def test_the_spiral_stops_when_the_object_is_found() -> None:
    world = World(seed=0, size=(10.0, 10.0))
    robot(world, "r", (5.2, 5.0))
    world.add_target("lost", (4.0, 5.5))
    found = lambda w: math.dist(w.position("r"), w.position("lost")) < 0.3  # noqa: E731
    search = SpiralSearch("r", (5.0, 5.0), a=0.2, b=0.1, deadline=100.0, found=found)
    assert run(world, {"r": search}, 100.0) == {"r": DONE}
    assert world.time < 100.0


def test_the_speed_benchmark_prints_its_table_and_writes_json(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "speed.json"
    assert sim_speed.main(["--robots", "3", "--seconds", "2", "--json", str(out)]) == 0
    assert "real time" in capsys.readouterr().out
    (row,) = json.loads(out.read_text())["rows"]
    assert row["robots"] == 3
    assert row["steps"] == 40
    assert row["speedup"] > 0
    assert sim_speed.main(["--robots", "0"]) == 2


def test_two_robots_push_a_heavy_box_diagonally_to_its_goal() -> None:
    # 34° off the box's axes: the back of the box is a corner, and each robot meets the
    # box nearer its centre than that corner (regression: they dropped out of pushing).
    world = World(seed=0, size=(5.0, 5.0))
    heavy = 1.5 * MAX_FORCE / (GROUND_FRICTION * GRAVITY)
    world.add_box("box", (1.5, 1.0), (0.4, 0.4), mass=heavy)
    goal = (3.7, 2.5)
    controllers: dict[str, Controller] = {}
    for index, offset in enumerate([-0.16, 0.16]):
        robot(world, f"r{index}", (0.5, 1.5 + index))
        controllers[f"r{index}"] = PushBox(f"r{index}", "box", goal, offset=offset)
    assert run(world, controllers, 120.0) == {"r0": DONE, "r1": DONE}
    assert math.dist(world.position("box"), goal) < 0.1


def test_the_box_depth_is_taken_on_the_robots_own_line_of_push() -> None:
    assert box_depth((0.2, 0.2), 0.0, (1.0, 0.0), 0.05) == pytest.approx(0.1)
    # Turned 45°: the back corner on the centre line, nearer on a line beside it.
    diagonal = math.sqrt(2) * 0.1
    assert box_depth((0.2, 0.2), math.pi / 4, (1.0, 0.0), 0.0) == pytest.approx(diagonal)
    assert box_depth((0.2, 0.2), math.pi / 4, (1.0, 0.0), 0.05) == pytest.approx(diagonal - 0.05)
    # A line that misses the box grazes its outermost corner.
    assert box_depth((0.2, 0.2), math.pi / 4, (1.0, 0.0), 0.5) == pytest.approx(0.0, abs=1e-9)


def test_goto_gives_up_on_a_goal_its_body_cannot_get_near_as_unreachable() -> None:
    # On the world's edge: the robot stalls against the wall, re-plans once, and the
    # goal lies in the static geometry grown by its clearance, for good.
    world = World(seed=0, size=(5.0, 5.0))
    robot(world, "r", (4.0, 2.5))
    go = GoTo("r", (5.0, 2.5), tolerance=0.01)
    assert run(world, {"r": go}, 60.0) == {"r": FAILED("unreachable")}
    assert go._replanned
    assert world.time < 30.0


def test_goto_gives_up_as_stalled_when_its_robot_cannot_move() -> None:
    world = World(seed=0, size=(5.0, 5.0))
    robot(world, "r", (1.0, 2.5))
    world.trap("r", 100.0)
    go = GoTo("r", (4.0, 2.5))
    assert run(world, {"r": go}, 60.0) == {"r": FAILED("stalled")}
    assert go._replanned and world.time < 30.0


def test_coverage_skips_sweep_points_it_stalls_short_of() -> None:
    world = World(seed=0, size=(5.0, 5.0))
    robot(world, "r", (4.0, 1.0))
    # The region runs over the edge of the world: its far sweep points lie beyond it.
    cover = CoverRegion("r", [(3.5, 0.5), (5.2, 0.5), (5.2, 1.5), (3.5, 1.5)], 0.5)
    assert run(world, {"r": cover}, 120.0) == {"r": DONE}
    assert cover.skipped and all(x == 5.2 for x, _ in cover.skipped)
