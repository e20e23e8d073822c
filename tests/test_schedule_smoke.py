"""A fault-free schedule achieves every task of a small mission, and schedules keep the
links FIFO (demircf.harness.sandbox)."""

import pytest

from demircf.harness.random_schedules import random_schedule
from demircf.harness.sandbox import Sandbox, SandboxSetup, Schedule, TaskDef, run
from demircf.runtime.messages import Message

SCENARIO = SandboxSetup(
    robots={"R1": ("A",), "R2": ("A",), "R3": ("A",)},
    tasks=(TaskDef(0, ("A",), 1), TaskDef(1, ("A",), 2, (0,)), TaskDef(2, ("A",), 1)),
    costs={"R1": {0: 3, 1: 5, 2: 7}, "R2": {0: 4, 1: 2, 2: 1}, "R3": {0: 1, 1: 9, 2: 6}},
)


def test_fault_free_run_achieves_everything() -> None:
    outcome = run(Schedule(SCENARIO, []))
    assert outcome.ok, outcome.violations
    assert outcome.sandbox.world.done == {0, 1, 2}


def test_json_round_trip() -> None:
    schedule = Schedule(SCENARIO, [["tick", 0], ["deliver", 2], ["suspect", 0, 1]])
    assert Schedule.from_json(schedule.to_json()) == schedule


class LinkWatch(Sandbox):
    """A sandbox that numbers every copy it carries and logs each delivery's number."""

    def __init__(self, scenario: SandboxSetup) -> None:
        self.sent: list[Message] = []
        self.delivered_copies: list[tuple[str, str, int]] = []
        super().__init__(scenario)

    def _send(self, out: list[Message]) -> None:
        self.sent += out
        super()._send(out)

    def _deliver(self, msg: Message) -> None:
        number = next(i for i, sent in enumerate(self.sent) if sent is msg)
        self.delivered_copies.append((msg.src, msg.dst, number))
        super()._deliver(msg)


@pytest.mark.parametrize("seed", range(3))
def test_deliveries_and_duplicates_take_only_the_heads_of_links(seed: int) -> None:
    for index in range(30):
        schedule = random_schedule(seed, index)
        box = LinkWatch(schedule.scenario)
        for step in schedule.steps:
            box.apply(step)
        box.heal()
        last: dict[tuple[str, str], int] = {}
        for src, dst, number in box.delivered_copies:
            assert number >= last.get((src, dst), -1), (index, src, dst)
            last[(src, dst)] = number


def test_a_crash_empties_the_crashed_robot_s_links_both_ways() -> None:
    box = Sandbox(SCENARIO)
    for robot in range(3):
        box.apply(["tick", robot])
    assert {(m.src, m.dst) for m in box.inflight} >= {("R2", "R1"), ("R1", "R2")}
    box.apply(["crash", 1])
    box.apply(["deliver", 0])
    box.apply(["tick", 0])
    assert box.inflight and all("R2" not in (m.src, m.dst) for m in box.inflight)
