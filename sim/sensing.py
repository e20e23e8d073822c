"""Online tasks from what the robots sense (§4.2 online tasks, §6.2.2-6.2.3, §6.4).

At every agent tick each live robot senses through `sim.perception` with the scenario's
ranges. An object reported as the `sensed` kind of a `discover` rule becomes one online
task: a side-scan sonar contact an IDENTIFY task for the crawlers (§6.2.2), a hostile
diver an INTERCEPT task (§6.4). Whoever senses the object gets the same task id: the
object's identity stands in for the position matching of the thesis's vehicles. A
crawler whose camera sees a mine nobody told it about gets the task too (§6.2.3).
The robots spread what they discovered as `Discovery` frames over the lossy radio
(the runner sends them), so news travels bucket-brigade style or not at all.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

from demircf.mission.model import RelInfo, Task
from sim.perception import DEFAULT_SENSORS, Detection, RobotSensors
from sim.scenario import DiscoveryRule, Scenario
from sim.world import World


@dataclass(frozen=True)
class Discovery:
    """A radio frame announcing an online task the sender knows of (§6.2.2)."""

    task: Task

    @property
    def type(self) -> str:
        """The frame's name in traces and message counts."""
        return "DISCOVERY"


class Sensing:
    """The discovery rules of `scenario` over `world`; `allocate` gives new task ids."""

    def __init__(self, scenario: Scenario, world: World, allocate: Callable[[], int]) -> None:
        sensors = {
            name: replace(sensor, range=scenario.sensors.get(name, sensor.range))
            for name, sensor in DEFAULT_SENSORS.items()
        }
        self.perception = RobotSensors(world, sensors)
        self.rules = {rule.sensed: rule for rule in scenario.discover}
        self.allocate = allocate
        self.tasks: dict[str, Task] = {}
        self.gone: set[str] = set()

    def sense(self, robot: str) -> list[Task]:
        """The online tasks of what `robot` senses now, in detection order."""
        found: list[Task] = []
        for detection in self.perception.sense(robot):
            rule = self.rules.get(detection.kind)
            if rule is None or detection.id in self.gone:
                continue
            task = self._task(detection, rule)
            if task not in found:
                found.append(task)
        return found

    def neutralize(self, object_id: str) -> None:
        """`object_id` is dealt with (an intercepted diver): sensing it makes no task."""
        self.gone.add(object_id)

    def _task(self, detection: Detection, rule: DiscoveryRule) -> Task:
        task = self.tasks.get(detection.id)
        if task is None:
            info = RelInfo(location=detection.pos, object=detection.id)
            task = Task(self.allocate(), rule.type, reqcap=rule.reqcap, relinfo=info)
            self.tasks[detection.id] = task
        return task
