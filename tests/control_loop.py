"""Stepping simulator controllers by hand, for the controller tests (sim.controllers)."""

from __future__ import annotations

from sim.controllers import Controller, ControlOutcome, Status
from sim.world import World


def run(world: World, controllers: dict[str, Controller], limit: float) -> dict[str, Status]:
    """Step every controller until none is running or `limit` simulated seconds pass."""
    status = {id: Status(ControlOutcome.RUNNING) for id in controllers}
    while world.time < limit:
        for id, controller in controllers.items():
            if status[id].outcome is ControlOutcome.RUNNING:
                status[id] = controller.step(world)
        if all(s.outcome is not ControlOutcome.RUNNING for s in status.values()):
            break
        world.step()
    return status
