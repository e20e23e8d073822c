"""DPTSS behaviours that mutation testing found untested (issue 30, `make mutate`).

Each test names one rule of Algorithms 1, 2, 7 and 9 (Sariel 2007, §4.4, §4.5.1.2, §4.7)
or of spec `RobotSelectTask` / `DepsBelievedAchieved` that a one-line change of
demircf/runtime/dptss.py broke without any other test failing.
"""

from __future__ import annotations

from builders import robot, task

from demircf.mission.model import Mission, Task
from demircf.runtime.dptss import Beliefs, Choice, decide, rough_schedule, task_sets

# --- task sets (§4.4, spec DepsBelievedAchieved) -------------------------------------------


def test_a_task_blocked_by_an_unachievable_predecessor_leaves_later_tasks_eligible() -> None:
    """Task 1 hard-depends on unachievable task 0 and is never eligible (spec
    `RobotGiveUpDependent`); task 2, later in the topological order and independent of
    both, still is: one blocked task does not end the scan of the mission."""
    mission = Mission([task(0, "X"), task(1, "X", "H0"), task(2, "X")], [robot("A", "X")])
    assert mission.topological_order() == (0, 1, 2)
    beliefs = Beliefs(mission, "A", states={0: "unachievable"})
    assert task_sets(beliefs).eligible == {2}
    assert (decide(beliefs).choice, decide(beliefs).task) == (Choice.AUCTION, 2)


def test_a_soft_predecessor_too_few_live_robots_can_do_orders_nothing() -> None:
    """Task 0 needs two Y robots; A believes B, the other one with Y, failed, so task 0
    cannot start and its soft successor 1 is active at once (spec `RobotSelectTask` reads
    the hard deps only). With B believed alive the same soft dependency orders task 1
    after task 0."""
    tasks = [task(0, "Y", reqno=2), task(1, "X", "S0")]
    mission = Mission(tasks, [robot("A", "X", "Y"), robot("B", "X", "Y")])
    sets = task_sets(Beliefs(mission, "A", failed=frozenset({"B"})))
    assert sets.eligible == {1}
    assert sets.active == {1}
    sets = task_sets(Beliefs(mission, "A"))
    assert sets.active == {0}
    assert sets.inactive == {1}


# --- the priority list (Algorithm 7, §4.5.1.2) ---------------------------------------------


def test_a_task_of_unknown_cost_and_duration_takes_no_time_in_the_rules() -> None:
    """`Beliefs.durations`: a task not listed takes its cost, or 0 when it has none. Under
    SPT (smallest processing time first) a task with neither comes before one of
    duration 0.5, though the cost tie-break puts costless tasks last."""
    mission = Mission([task(0, "X"), task(1, "X")], [robot("A", "X")])
    beliefs = Beliefs(mission, "A", costs={1: 0.5})
    assert rough_schedule(beliefs, "SPT").order == (0, 1)
    assert rough_schedule(beliefs, "LPT").order == (1, 0)


# --- capacity (Algorithms 1 and 8) ---------------------------------------------------------


def test_a_task_without_reqcs_needs_no_capacity() -> None:
    """reqcs(t_i) is 0 when not given: with no capacity left, a critical task that needs
    none is still reserved, the mission stays achievable and the task is selected."""
    mission = Mission([task(0, "X")], [robot("A", "X")])
    schedule = rough_schedule(Beliefs(mission, "A", capacity=0.0))
    assert schedule.sets.critical == (0,)
    assert schedule.achievable is True
    assert schedule.reserve == 0.0
    assert schedule.selected == 0


def test_critical_tasks_beyond_the_capacity_make_the_schedule_unachievable_false() -> None:
    """Algorithm 1: when the critical tasks do not fit, the mission is believed
    unachievable: `RoughSchedule.achievable` is the bool False (it is reported as
    such), and the reservation is dropped."""
    mission = Mission([task(0, "X", reqcs=3.0)], [robot("A", "X")])
    schedule = rough_schedule(Beliefs(mission, "A", capacity=2.0))
    assert schedule.achievable is False
    assert schedule.reserve == 2.0


# --- joining a coalition (§4.7, Algorithm 2) -----------------------------------------------


def coalitions(
    *tasks: Task, costs: dict[int, float], capacity: float | None = None, **max_cost: float
) -> Beliefs:
    """Robot C, free, believes every task in execution by others (so none is eligible
    for selection), with the leaders' announced maximum member costs `max_cost`
    (keyword ``t<id>``, in the order given)."""
    mission = Mission(list(tasks), [robot("A", "X", "Y"), robot("B", "X", "Y"), robot("C", "X")])
    return Beliefs(
        mission,
        "C",
        states=dict.fromkeys((t.id for t in tasks), "others_inexec"),
        costs=costs,
        capacity=capacity,
        coalitions={int(name[1:]): cost for name, cost in max_cost.items()},
    )


def joined(beliefs: Beliefs) -> tuple[Choice, int | None]:
    decision = decide(beliefs)
    assert decision.schedule.selected is None
    return decision.choice, decision.task


def test_a_coalition_the_robot_has_no_cost_for_is_passed_over_for_the_next() -> None:
    """A coalition whose task the robot has no cost for is skipped, and the next one in
    the leaders' announcements is still considered."""
    beliefs = coalitions(task(0, "X"), task(1, "X"), costs={1: 2.0}, t0=5.0, t1=5.0)
    assert joined(beliefs) == (Choice.JOIN, 1)


def test_a_coalition_not_in_execution_is_passed_over_for_the_next() -> None:
    """Only a coalition believed in execution (``others_inexec``) can be joined; one
    believed auctioned is skipped and the next is still considered."""
    beliefs = coalitions(task(0, "X"), task(1, "X"), costs={0: 1.0, 1: 2.0}, t0=5.0, t1=5.0)
    states = {0: "others_auctioned", 1: "others_inexec"}
    beliefs = Beliefs(
        beliefs.mission, "C", states=states, costs=beliefs.costs, coalitions=beliefs.coalitions
    )
    assert joined(beliefs) == (Choice.JOIN, 1)


def test_a_coalition_of_a_task_the_robot_cannot_do_is_never_joined() -> None:
    """C has no Y: though its cost of task 0 is below the coalition's costliest member,
    it does not join (§4.7: only a suitable robot joins)."""
    beliefs = coalitions(task(0, "Y"), costs={0: 1.0}, t0=9.0)
    assert joined(beliefs) == (Choice.IDLE, None)


def test_a_coalition_the_robot_is_not_cheaper_for_is_passed_over_for_the_next() -> None:
    """Joining pays only below the costliest member's cost (§4.7); a coalition where the
    robot would be no cheaper is skipped and the next is still considered."""
    beliefs = coalitions(task(0, "X"), task(1, "X"), costs={0: 2.0, 1: 2.0}, t0=1.0, t1=5.0)
    assert joined(beliefs) == (Choice.JOIN, 1)


def test_a_coalition_beyond_the_capacity_is_passed_over_for_the_next() -> None:
    """Algorithm 2's capacity test R - reqcs >= 0: a coalition needing more than the
    capacity left is skipped and the next is still considered."""
    beliefs = coalitions(
        task(0, "X", reqcs=3.0),
        task(1, "X", reqcs=1.0),
        costs={0: 1.0, 1: 2.0},
        capacity=2.0,
        t0=9.0,
        t1=5.0,
    )
    assert joined(beliefs) == (Choice.JOIN, 1)


def test_a_coalition_needing_exactly_the_capacity_left_is_joined() -> None:
    """R - reqcs(t_iek) >= 0 holds with equality: a coalition that takes the whole
    remaining capacity (no critical task reserves any) is joined."""
    beliefs = coalitions(task(0, "X", reqcs=2.0), costs={0: 1.0}, capacity=2.0, t0=5.0)
    assert decide(beliefs).schedule.reserve == 2.0
    assert joined(beliefs) == (Choice.JOIN, 0)
