"""Run an MTRP instance through the Box2D simulator (thesis §5.5.3's setting).

The 100 x 100 grid is scaled into a 5 m x 5 m world (70 mm robots, the Khepera radio of
`scenarios/mtrp_3x10.yaml`); the simulator's robots form rough schedules and bid by a
`demircf.runtime.rough` bid rule from where their beacons place them, as the headless runs do.
The rule is always named (a mission without one would plan by the default, insertion;
``dptss``, the simulator's own CC costs with DPTSS's priority selection instead of
Eq. 5.1's rough schedules and Algorithm 4, is another algorithm, greedy nearest targets,
far above the headless CC figure). The total path
is scaled back to grid units, so that it compares with the headless runs and the
optimum.
"""

from __future__ import annotations

from bench.mtrp_instances import GRID, Instance
from demircf.mission.model import BidRule, Mission, RelInfo, Robot, Task, WorldBounds
from demircf.runtime.agent import Timing
from sim.radio import RadioConfig
from sim.runner import run_scenario
from sim.scenario import Body, Scenario

SIDE = 5.0
"""The simulated world's side in metres."""
MARGIN = 0.15
"""Distance kept from the walls, in metres."""
SPEED = 0.1
"""Robot speed in m/s, as in scenarios/mtrp_3x10.yaml."""


def _scale(value: float) -> float:
    return MARGIN + value / GRID * (SIDE - 2 * MARGIN)


def scenario(instance: Instance, bid: BidRule) -> Scenario:
    """The instance as a simulator scenario whose robots plan by `bid`."""
    robots = [
        Robot(f"R{i + 1}", frozenset(), SPEED, (_scale(x), _scale(y)))
        for i, (x, y) in enumerate(instance.starts)
    ]
    tasks = [
        Task(i, "VISIT", relinfo=RelInfo(location=(_scale(x), _scale(y))))
        for i, (x, y) in enumerate(instance.points)
    ]
    mission = Mission(tasks, robots, [], name=instance.key, world=WorldBounds(SIDE, SIDE), bid=bid)
    return Scenario(
        name=instance.key,
        source=f"bench/mtrp_sim.py:{instance.key}",
        mission=mission,
        bodies={"": Body(radius=0.035, max_force=0.5, sensor_range=0.3)},
        radio=RadioConfig(latency=0.02),
        timing=Timing(silence=10.0, holder_timeout=12.0, beacon=2.0),
        time_limit=3000.0,
    )


def run_in_simulator(
    instance: Instance, seed: int, bid: BidRule
) -> tuple[list[list[int]], float, bool, int]:
    """Routes (visit order), total path in grid units, completion, messages sent."""
    result = run_scenario(scenario(instance, bid), seed)
    summary = result.summary
    factor = GRID / (SIDE - 2 * MARGIN)
    routes: list[list[int]] = [[] for _ in range(instance.robots)]
    for task, robots in sorted(summary["achievers"].items(), key=lambda kv: int(kv[0])):
        first = robots[0] if isinstance(robots, list) else robots
        routes[int(str(first)[1:]) - 1].append(int(task))
    ok = bool(summary["completed"]) and summary["tasks_achieved"] == instance.targets
    return routes, summary["total_path_m"] * factor, ok, int(summary["copies"]["sent"])
