"""Box pushing by a coalition (§7.3, `sim.pushing`): the face the pushers share, a
creeping push as a stall, a box against one already at the goal, and Fig. 7.3's
scenario 2 on the seed whose box, turned off the way to its goal, was squeezed."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from control_loop import run

from sim.controllers import Controller, ControlOutcome, Status
from sim.pushing import (
    PUSH_CONE,
    PUSH_STALL_WINDOW,
    PUSH_STALLS,
    PushBox,
    face_frame,
    push_face,
)
from sim.runner import run_scenario
from sim.scenario import load_scenario
from sim.world import World

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
RADIUS, SPEED, FORCE = 0.035, 0.1, 0.5
"""Fig. 7.3's robots: radius (m), top speed (m/s) and motor force (N)."""


def heavy_box(world: World, at: tuple[float, float], goal: tuple[float, float]) -> list[PushBox]:
    """Fig. 7.3's heavy box (0.74 N of friction: two robots' worth) at `at`, and two
    robots behind it at the offsets `sim.tasks` gives a coalition of two."""
    world.add_box("box", at, (0.2, 0.2), mass=0.15, mu=0.5)
    pushers = []
    for index, offset in enumerate((-0.08, 0.08)):
        start = (at[0] - 0.3, at[1] - 0.1 + 0.2 * index)
        world.add_robot(f"r{index}", start, frozenset(), RADIUS, SPEED, FORCE, mass=1.0)
        pushers.append(PushBox(f"r{index}", "box", goal, offset=offset))
    return pushers


def bearing(degrees: float) -> tuple[float, float]:
    """The unit vector `degrees` counter-clockwise of +x."""
    return (math.cos(math.radians(degrees)), math.sin(math.radians(degrees)))


def test_the_pushed_face_is_the_nearest_and_kept_until_the_next_one_pushes_straight() -> None:
    box_angle = math.radians(10.0)
    assert push_face(box_angle, bearing(-25.0), None) == 0  # 35° off face 0, 55° off face 3
    assert push_face(box_angle, bearing(-40.0), None) == 3
    # Kept while the goal is less than 90° - the cone off its normal, then the neighbour's.
    keep = 90.0 - math.degrees(PUSH_CONE)
    assert push_face(box_angle, bearing(10.0 - keep + 1.0), 0) == 0
    assert push_face(box_angle, bearing(10.0 - keep - 1.0), 0) == 3
    normal, depth, half = face_frame((0.4, 0.2), box_angle, 1)
    assert normal == pytest.approx(bearing(100.0))
    assert (depth, half) == (0.1, 0.2)


def test_two_pushers_share_a_face_and_bring_a_turned_box_to_its_goal() -> None:
    # The box lies turned 30° off its goal's bearing, outside the friction cone of the
    # face behind it: two legs, on the back face, then on the side face.
    world = World(seed=0, size=(5.0, 5.0))
    goal = (3.2, 1.6)
    pushers = heavy_box(world, (2.0, 2.2), goal)
    world.boxes["box"].body.angle = math.radians(3.0)
    status = run(world, dict(zip(("r0", "r1"), pushers, strict=True)), 120.0)
    assert all(s.outcome is ControlOutcome.DONE for s in status.values()), status
    assert math.dist(world.position("box"), goal) < 2 * RADIUS
    assert world.time < 60.0


class Creep:
    """A robot that holds a box back, giving way at `speed` m/s along +x: the box it
    blocks moves on, as one squeezed between two pushers does, at a crawl."""

    def __init__(self, robot: str, speed: float) -> None:
        self.robot = robot
        self.speed = speed

    def step(self, world: World) -> Status:
        world.drive(self.robot, (self.speed, 0.0))
        return Status(ControlOutcome.RUNNING)


def test_a_push_that_only_creeps_is_a_stall_and_the_pushers_give_up_together() -> None:
    # The box moves on at 1 mm/s: every window is a stall (it once counted as progress),
    # and after PUSH_STALLS fresh approaches both pushers fail at the same step.
    world = World(seed=0, size=(5.0, 5.0))
    pushers = heavy_box(world, (1.5, 2.5), (4.0, 2.5))
    world.add_robot(
        "holder", (1.5 + 0.1 + RADIUS, 2.5), frozenset(), RADIUS, SPEED, 4 * FORCE, 20.0
    )
    controllers: dict[str, Controller] = {"r0": pushers[0], "r1": pushers[1]}
    holder = Creep("holder", 0.001)
    ended: dict[str, float] = {}
    while world.time < 400.0 and len(ended) < 2:
        holder.step(world)
        for id, controller in controllers.items():
            if id not in ended and controller.step(world).outcome is ControlOutcome.FAILED:
                ended[id] = world.time
        world.step()
    assert set(ended) == {"r0", "r1"} and ended["r0"] == ended["r1"]
    assert [p._stalls for p in pushers] == [PUSH_STALLS, PUSH_STALLS]
    assert 0.05 < world.position("box")[0] - 1.5 < 0.5  # it crept, and only crept
    assert world.time < (PUSH_STALLS + 2) * 2 * PUSH_STALL_WINDOW


def test_a_box_against_another_already_at_the_goal_is_done() -> None:
    # Two boxes bound for one place (the box-mailing mission): the second is as close
    # as it gets when it touches the first, which lies there.
    world = World(seed=0, size=(5.0, 5.0))
    goal = (3.0, 2.5)
    world.add_box("first", goal, (0.15, 0.15), mass=0.05, mu=0.5)
    pushers = heavy_box(world, (2.0, 2.5), goal)
    status = run(world, dict(zip(("r0", "r1"), pushers, strict=True)), 120.0)
    assert all(s.outcome is ControlOutcome.DONE for s in status.values()), status
    assert math.dist(world.position("first"), goal) < 0.05
    assert world.time < 40.0


def test_fig7_3_scenario_2_seed_38_at_half_loss_completes() -> None:
    # The squeeze found by bench/complex.py: the box turned 33° off the way to its
    # goal, one pusher on its side face, the box creeping at 1 mm/s until the limit.
    scenario = load_scenario(SCENARIOS / "fig7_3_s2.yaml").with_loss(0.5)
    summary = run_scenario(scenario, 38).summary
    assert summary["completed"], summary["sim_time_s"]
    assert summary["sim_time_s"] < 300.0
