"""The Box2D world: determinism, ground friction that makes a heavy box need two robots,
carried items, crashes, traps and perception (DESIGN.md §6, §6.3)."""

from __future__ import annotations

import math

import pytest

from sim.bodies import GRAVITY, GROUND_FRICTION
from sim.perception import CONTACT, DIVER, RobotSensors
from sim.world import World

MAX_FORCE = 2.0
HEAVY = 1.5 * MAX_FORCE / (GROUND_FRICTION * GRAVITY)
"""A box mass whose ground friction is 1.5 times one robot's maximum force."""


def run_pushers(count: int, seconds: float = 8.0) -> tuple[World, float]:
    """`count` robots side by side pushing a heavy box along +x at full force."""
    world = World(seed=0, size=(5.0, 5.0))
    world.add_box("box", (2.5, 2.5), (0.4, 0.4), mass=HEAVY)
    for index in range(count):
        y = 2.5 + (index - (count - 1) / 2) * 0.15
        world.add_robot(f"r{index}", (2.2, y), frozenset(), 0.07, 0.2, MAX_FORCE, mass=0.5)
    for _ in range(round(seconds / world.dt)):
        for index in range(count):
            world.push(f"r{index}", (1.0, 0.0))
        world.step()
    return world, world.position("box")[0] - 2.5


def scripted_run(seed: int) -> list[tuple[float, float, float]]:
    """Poses after a fixed command script with a box, an item and a diver."""
    world = World(seed=seed, size=(5.0, 5.0))
    world.add_obstacle(rect=(2.0, 1.0, 2.2, 3.0))
    world.add_box("box", (3.0, 3.0), (0.3, 0.3), mass=0.2)
    world.add_item("item", (1.0, 1.2))
    world.add_diver("diver", [(4.0, 4.0), (1.0, 4.0)], speed=0.3, radius=0.1)
    for index in range(3):
        world.add_robot(f"r{index}", (1.0, 1.0 + index), frozenset(), 0.07, 0.3, 2.0)
    for tick in range(300):
        for index in range(3):
            angle = world.rng.uniform(-math.pi, math.pi) if tick % 20 == 0 else tick * 0.01
            world.drive(f"r{index}", (0.3 * math.cos(angle + index), 0.3 * math.sin(angle)))
        world.step()
    return [world.pose(id) for id in ("r0", "r1", "r2", "box", "item", "diver")]


def test_the_same_seed_and_commands_give_identical_poses() -> None:
    assert scripted_run(7) == scripted_run(7)


def test_one_robot_cannot_move_the_heavy_box() -> None:
    world, moved = run_pushers(1)
    assert abs(moved) < 0.01
    assert world.position("r0")[0] < 2.5


def test_two_robots_pushing_together_move_the_heavy_box() -> None:
    _, moved = run_pushers(2)
    assert moved > 0.5


def test_a_light_box_moves_under_one_robot() -> None:
    world = World(seed=0, size=(5.0, 5.0))
    world.add_box("box", (2.5, 2.5), (0.4, 0.4), mass=0.5 * HEAVY)
    world.add_robot("r", (2.2, 2.5), frozenset(), 0.07, 0.2, MAX_FORCE, mass=0.5)
    for _ in range(100):
        world.push("r", (1.0, 0.0))
        world.step()
    assert world.position("box")[0] > 2.8


def test_a_robot_stops_when_no_longer_commanded() -> None:
    world = World(seed=0, size=(5.0, 5.0))
    world.add_robot("r", (1.0, 1.0), frozenset(), 0.07, 0.3, 2.0)
    for _ in range(20):
        world.drive("r", (0.3, 0.0))
        world.step()
    world.run(1.0)
    x = world.position("r")[0]
    world.run(1.0)
    assert world.position("r")[0] == pytest.approx(x, abs=1e-6)
    assert world.pose("r")[2] == pytest.approx(0.0)
    assert world.path_length("r") == pytest.approx(x - 1.0, rel=1e-3)


def test_a_carried_item_follows_its_robot_and_stays_where_dropped() -> None:
    world = World(seed=0, size=(5.0, 5.0))
    world.add_robot("r", (1.0, 1.0), frozenset({"GRIPPER"}), 0.07, 0.3, 2.0)
    world.add_item("item", (1.03, 1.0))
    world.attach("r", "item")
    for _ in range(100):
        world.drive("r", (0.2, 0.1))
        world.step()
        assert math.dist(world.position("item"), world.position("r")) < 1e-3
    assert world.detach("r") == "item"
    dropped = world.position("item")
    for _ in range(40):
        world.drive("r", (-0.2, 0.0))
        world.step()
    assert math.dist(world.position("item"), dropped) < 1e-3
    assert math.dist(world.position("r"), dropped) > 0.2


def test_an_item_out_of_reach_cannot_be_picked_up() -> None:
    world = World(seed=0, size=(5.0, 5.0))
    world.add_robot("r", (1.0, 1.0), frozenset({"GRIPPER"}), 0.07, 0.3, 2.0)
    world.add_item("item", (2.0, 1.0))
    with pytest.raises(ValueError, match="reach"):
        world.attach("r", "item")


def test_a_crashed_robot_stops_and_blocks_the_way() -> None:
    world = World(seed=0, size=(5.0, 5.0))
    world.add_robot("dead", (2.0, 1.0), frozenset(), 0.07, 0.3, 2.0)
    world.add_robot("r", (1.5, 1.0), frozenset(), 0.07, 0.3, 2.0)
    world.robot_crash("dead")
    for _ in range(100):
        world.push("r", (1.0, 0.0))
        world.step()
    assert world.position("dead") == pytest.approx((2.0, 1.0))
    assert world.position("r")[0] < 2.0 - 0.13


def test_a_trapped_robot_does_not_move_until_released() -> None:
    world = World(seed=0, size=(5.0, 5.0))
    world.add_robot("r", (1.0, 1.0), frozenset(), 0.07, 0.3, 2.0)
    world.trap("r", until=1.0)
    while world.time < 1.0:
        world.drive("r", (0.3, 0.0))
        world.step()
    assert world.position("r") == pytest.approx((1.0, 1.0))
    for _ in range(20):
        world.drive("r", (0.3, 0.0))
        world.step()
    assert world.position("r")[0] > 1.2


def test_the_diver_loops_along_its_path_at_its_speed() -> None:
    world = World(seed=0, size=(10.0, 10.0))
    world.add_diver("d", [(1.0, 1.0), (5.0, 1.0)], speed=1.0)
    world.run(2.0)
    assert world.position("d") == pytest.approx((3.0, 1.0), abs=1e-3)
    world.run(4.0)
    assert world.position("d") == pytest.approx((3.0, 1.0), abs=1e-3)
    assert world.path_length("d") == pytest.approx(6.0, abs=1e-2)


def test_markers_have_poses_and_ids_are_unique() -> None:
    world = World(seed=0, size=(10.0, 10.0))
    world.add_target("t1", (1.0, 2.0))
    world.add_mine("m1", (3.0, 3.0), "mine_like")
    assert world.pose("t1") == (1.0, 2.0, 0.0)
    assert world.markers["m1"].kind.value == "mine_like"
    with pytest.raises(ValueError, match="duplicate"):
        world.add_waypoint("t1", (0.0, 0.0))


def test_sonar_detects_contacts_and_the_camera_identifies_them() -> None:
    world = World(seed=0, size=(200.0, 200.0))
    world.add_robot("uuv", (10.0, 10.0), frozenset({"SIDE_SCAN_SONAR"}), 1.0, 2.0, 50.0)
    world.add_robot("crawler", (10.0, 10.0), frozenset({"CAMERA"}), 1.0, 1.0, 50.0)
    world.add_mine("near", (35.0, 10.0))
    world.add_mine("clutter", (10.0, 25.0), "mine_like")
    world.add_mine("far", (100.0, 100.0))
    world.add_diver("diver", [(10.0, 20.0)], speed=0.0)
    sensing = RobotSensors(world)
    assert [(d.id, d.kind) for d in sensing.sense("uuv")] == [
        ("near", CONTACT),
        ("clutter", CONTACT),
    ]
    assert [(d.id, d.kind) for d in sensing.sense("crawler")] == [
        ("clutter", "mine_like"),
        ("diver", DIVER),
    ]
    world.robot_crash("uuv")
    assert sensing.sense("uuv") == []


def test_noise_is_gaussian_and_seeded() -> None:
    def noisy(seed: int) -> list[tuple[float, float, float]]:
        world = World(seed=seed, size=(10.0, 10.0))
        world.add_robot("r", (5.0, 5.0), frozenset({"CAMERA"}), 0.1, 1.0, 5.0)
        sensing = RobotSensors(world, sensor_noise=0.1, odometry_noise=0.05)
        return [sensing.odometry("r") for _ in range(500)]

    poses = noisy(3)
    assert poses == noisy(3)
    xs = [x for x, _, _ in poses]
    mean = sum(xs) / len(xs)
    spread = math.sqrt(sum((x - mean) ** 2 for x in xs) / len(xs))
    assert mean == pytest.approx(5.0, abs=0.01)
    assert spread == pytest.approx(0.05, rel=0.15)
    assert RobotSensors(World(seed=0, size=(1.0, 1.0))).sensors["CAMERA"].range == 20.0


def test_obstacles_must_be_convex_polygons() -> None:
    world = World(seed=0, size=(10.0, 10.0))
    world.add_obstacle([(1.0, 1.0), (2.0, 1.0), (1.5, 2.0)])
    for bad in ([(1.0, 1.0), (2.0, 2.0), (3.0, 3.0)], [(0, 0), (4, 0), (2, 1), (4, 4), (0, 4)]):
        with pytest.raises(ValueError, match="convex"):
            world.add_obstacle(bad)
    with pytest.raises(ValueError, match="either"):
        world.add_obstacle()
