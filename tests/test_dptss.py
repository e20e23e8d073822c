"""DPTSS (Algorithms 1, 2, 7, 8, 9) on hand-worked cases and random missions."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

import pytest
from builders import robot, task
from hypothesis import given, settings
from hypothesis import strategies as st

from demircf.mission.files import load_mission
from demircf.mission.model import TASK_STATES, Dependency, DepKind, Mission, RelInfo, Task
from demircf.runtime.dptss import (
    Beliefs,
    Choice,
    decide,
    rough_schedule,
    task_sets,
)
from generated.task_fsm import IN_EXEC_TASK_STATES

EXAMPLES = Path(__file__).resolve().parent.parent / "examples" / "missions"


@pytest.fixture
def box() -> Mission:
    """Tables 4.1-4.2: R1, R3 have BUMPER+GRIPPER, R2 also BRUSH; task 4 needs BRUSH."""
    return load_mission(EXAMPLES / "box_mailing.yaml")


# --- task sets (§4.4 definitions, Algorithm 9) -------------------------------------------


def test_initial_box_mailing_sets_of_r1(box: Mission) -> None:
    sets = task_sets(Beliefs(box, "R1"))
    assert sets.eligible == {0, 1, 2, 3}  # R1 has no BRUSH: task 4 is not suitable
    assert sets.active == {0}  # 1 waits for 0 to start (S0), 2 and 3 for achievements
    assert sets.inactive == {1, 2, 3}
    assert sets.in_execution == frozenset()


def test_critical_tasks_have_p_ct_at_least_one_half_highest_first(box: Mission) -> None:
    r1 = task_sets(Beliefs(box, "R1"))
    # Three robots can move boxes: reqno 2 gives P_ct = 2/3, reqno 1 gives 1/3.
    assert r1.criticality == pytest.approx({0: 2 / 3, 1: 1 / 3, 2: 2 / 3, 3: 1 / 3})
    assert r1.critical == (0, 2)
    # Only R2 has a BRUSH: cleaning has P_ct = 1/1 and heads R2's list.
    assert task_sets(Beliefs(box, "R2")).critical == (4, 0, 2)


def test_failed_robots_are_not_suitable_and_p_ct_of_one_half_is_critical(box: Mission) -> None:
    sets = task_sets(Beliefs(box, "R1", failed=frozenset({"R3"})))
    assert sets.criticality[1] == pytest.approx(0.5)
    assert sets.critical == (0, 2, 1, 3)


def test_a_task_needing_more_robots_than_believed_alive_is_not_executable(box: Mission) -> None:
    sets = task_sets(Beliefs(box, "R2", failed=frozenset({"R1", "R3"})))
    assert sets.eligible == {1, 3, 4}  # tasks 0 and 2 need two movers


def test_the_deciding_robot_never_counts_itself_failed(box: Mission) -> None:
    alone = task_sets(Beliefs(box, "R2", failed=frozenset({"R1", "R2", "R3"})))
    assert alone.eligible == {1, 3, 4}


def test_a_soft_predecessor_in_execution_activates_its_successor(box: Mission) -> None:
    sets = task_sets(Beliefs(box, "R1", states={0: "others_inexec"}))
    assert 0 not in sets.eligible  # held by others
    assert sets.active == {1}  # S0 is satisfied by execution
    assert sets.inactive == {2, 3}  # H0 needs task 0 achieved
    assert sets.in_execution == {0}


@pytest.mark.parametrize("state", ["others_auctioned", "self_auctioned", "awarded"])
def test_a_soft_predecessor_only_auctioned_does_not_activate(box: Mission, state: str) -> None:
    assert 1 in task_sets(Beliefs(box, "R1", states={0: state})).inactive


def test_hard_predecessors_must_be_achieved(box: Mission) -> None:
    sets = task_sets(Beliefs(box, "R2", states={0: "achieved"}))
    assert sets.active == {1, 2}
    assert sets.inactive == {3, 4}  # 3 waits for H1 and H2, 4 for H1
    done = task_sets(Beliefs(box, "R2", states={0: "achieved", 1: "achieved"}))
    assert done.active == {2, 4}


def test_hard_successors_of_an_unachievable_task_are_never_eligible(box: Mission) -> None:
    # 2 (H0), 4 (H0) and, through 2, 3 can never start; 1 (S0) only had to start with 0,
    # which never will, so it is free (spec `RobotSelectTask` reads hard predecessors
    # only; a random user mission stalled on a soft successor of an unreachable PICKUP).
    assert task_sets(Beliefs(box, "R2", states={0: "unachievable"})).eligible == {1}


def test_a_soft_predecessor_no_live_robot_can_do_orders_nothing() -> None:
    """Task 1 soft-depends on 0, which only R2 can do, and R1 believes R2 failed: 0
    never starts, so 1 is active for R1 (a random user mission stalled on this)."""
    mission = Mission(
        (task(0, "CAMERA"), task(1, "BUMPER", "S0")),
        (robot("R1", "BUMPER"), robot("R2", "CAMERA")),
    )
    sets = task_sets(Beliefs(mission, "R1", states={0: "uncertain"}, failed=frozenset({"R2"})))
    assert sets.active == {1}
    alive = task_sets(Beliefs(mission, "R1", states={0: "uncertain"}))
    assert alive.active == frozenset() and alive.inactive == {1}


def test_achieved_tasks_are_ineligible(box: Mission) -> None:
    states = dict.fromkeys(range(4), "achieved")
    assert task_sets(Beliefs(box, "R1", states=states)).eligible == frozenset()
    assert task_sets(Beliefs(box, "R2", states=states)).active == {4}


def test_unlisted_tasks_take_the_state_of_their_precinfo(box: Mission) -> None:
    box.update_task(0, precinfo=dataclasses.replace(box.task(0).precinfo, state="achieved"))
    assert task_sets(Beliefs(box, "R1")).active == {1, 2}


# --- the priority list (Algorithm 7) ------------------------------------------------------

# Levels: 0 | 1, 2 | 3, 4. With these costs (= durations): ECT(1) = 5, ECT(2) = 4 + 1 = 5,
# a tie broken by cost; ECT(3) = 5 + 1 = 6 < ECT(4) = 5 + 2 = 7.
COSTS = {0: 4.0, 1: 5.0, 2: 1.0, 3: 1.0, 4: 2.0}


@pytest.mark.parametrize(
    ("rule", "order"),
    [
        ("ECT", (0, 2, 1, 3, 4)),
        ("SPT", (0, 2, 1, 3, 4)),
        ("LPT", (0, 1, 2, 4, 3)),
        ("MTS", (0, 1, 2, 3, 4)),  # 1 precedes 3 and 4; 2 precedes only 3
    ],
)
def test_the_rough_schedule_is_a_topological_order_fed_by_the_rule(
    box: Mission, rule: str, order: tuple[int, ...]
) -> None:
    schedule = rough_schedule(Beliefs(box, "R2", costs=COSTS), rule)
    assert schedule.order == order
    assert schedule.selected == 0


def test_active_tasks_are_ordered_by_the_rule_then_by_cost(box: Mission) -> None:
    beliefs = Beliefs(box, "R2", states={0: "achieved"}, costs={1: 3.0, 2: 3.0}, durations={})
    # Equal durations (= costs): equal ECT, so the costs decide, then the ids.
    assert rough_schedule(beliefs).order[:2] == (1, 2)
    cheaper_2 = dataclasses.replace(beliefs, costs={1: 3.0, 2: 3.0}, durations={1: 3, 2: 3})
    assert rough_schedule(cheaper_2, "GRR").order[:2] == (2, 1)  # reqno 2 beats reqno 1


def test_durations_override_costs_for_the_rules(box: Mission) -> None:
    beliefs = Beliefs(
        box, "R2", states={0: "achieved"}, costs={1: 1.0, 2: 9.0}, durations={1: 9.0, 2: 1.0}
    )
    assert rough_schedule(beliefs, "SPT").order[:2] == (2, 1)
    assert rough_schedule(beliefs, "SPT").selected == 2


def test_a_task_without_a_known_cost_comes_after_the_costed_ones(box: Mission) -> None:
    beliefs = Beliefs(box, "R2", states={0: "achieved"}, costs={2: 50.0}, durations={1: 1, 2: 1})
    assert rough_schedule(beliefs).order[:2] == (2, 1)


# --- capacity (Algorithms 1 and 8) --------------------------------------------------------


@pytest.fixture
def fuel() -> Mission:
    """Three robots can visit (X); only A can inspect (Y), after the visit.

    Task 0 (X, reqcs 4): P_ct = 1/3, active. Task 1 (Y, H0, reqcs 5): P_ct = 1, critical
    for A, inactive until task 0 is achieved. Task 2 (Y, reqcs 5): critical, active.
    """
    team = [robot("A", "X", "Y"), robot("B", "X"), robot("C", "X")]
    tasks = [task(0, "X", reqcs=4), task(1, "Y", "H0", reqcs=5), task(2, "Y", reqcs=5)]
    return Mission(tasks, team)


def without_task_2(mission: Mission) -> Beliefs:
    return Beliefs(mission, "A", states={2: "achieved"}, costs={0: 1.0})


def test_an_achievable_robot_keeps_capacity_for_its_critical_tasks(fuel: Mission) -> None:
    beliefs = dataclasses.replace(without_task_2(fuel), capacity=8.0)
    decision = decide(beliefs)
    # R = 8 - 5 = 3 after reserving task 1: task 0 (4) does not fit, A waits.
    assert decision.schedule.achievable
    assert decision.schedule.reserve == 3.0
    assert decision.schedule.order == (0, 1)
    assert decision.schedule.selected is None
    assert decision.choice is Choice.IDLE


def test_an_unachievable_robot_spends_its_capacity_on_any_active_task(fuel: Mission) -> None:
    beliefs = dataclasses.replace(without_task_2(fuel), capacity=4.0)
    decision = decide(beliefs)
    # 4 - 5 < 0: the critical tasks do not fit, R is reset to 4, task 0 fits exactly.
    assert not decision.schedule.achievable
    assert decision.schedule.reserve == 4.0
    assert (decision.choice, decision.task) == (Choice.AUCTION, 0)


def test_capacity_exhaustion_leaves_the_robot_idle(fuel: Mission) -> None:
    beliefs = dataclasses.replace(without_task_2(fuel), capacity=3.0)
    decision = decide(beliefs)
    assert not decision.schedule.achievable
    assert decision.choice is Choice.IDLE


def test_a_critical_top_task_is_selected_from_the_reservation(fuel: Mission) -> None:
    beliefs = Beliefs(fuel, "A", costs={0: 9.0, 2: 1.0}, capacity=10.0)
    schedule = rough_schedule(beliefs)
    # Reserving tasks 1 and 2 leaves 0; task 2 is on top and critical: selected.
    assert schedule.order[0] == 2
    assert schedule.reserve == 0.0
    assert schedule.selected == 2


def test_a_task_above_the_whole_remaining_capacity_is_never_selected(fuel: Mission) -> None:
    beliefs = Beliefs(fuel, "A", costs={0: 9.0, 2: 1.0}, capacity=4.5)
    schedule = rough_schedule(beliefs)
    assert schedule.order[0] == 2
    assert not schedule.achievable
    assert schedule.selected is None


def test_unlimited_capacity_selects_the_top(fuel: Mission) -> None:
    schedule = rough_schedule(without_task_2(fuel))
    assert schedule.reserve == math.inf
    assert schedule.selected == 0


def test_the_current_task_is_exempt_from_the_capacity_check(fuel: Mission) -> None:
    beliefs = Beliefs(fuel, "A", states={0: "self_inexec", 2: "achieved"}, current=0, capacity=1.0)
    assert (decide(beliefs).choice, decide(beliefs).task) == (Choice.CONTINUE, 0)


# --- the four decisions (Algorithms 2 and 9) ----------------------------------------------


def test_decision_auction_for_the_top_available_task(box: Mission) -> None:
    decision = decide(Beliefs(box, "R1", costs=COSTS))
    assert (decision.choice, decision.task, decision.direct) == (Choice.AUCTION, 0, False)


def test_decision_continue_the_current_task(box: Mission) -> None:
    beliefs = Beliefs(box, "R1", states={0: "self_inexec"}, costs={0: 1.0, 1: 2.0}, current=0)
    decision = decide(beliefs)
    assert decision.schedule.sets.active == {0, 1}
    assert (decision.choice, decision.task) == (Choice.CONTINUE, 0)


def test_a_better_task_makes_the_robot_auction_it_while_executing(box: Mission) -> None:
    beliefs = Beliefs(box, "R1", states={0: "self_inexec"}, costs={0: 3.0, 1: 2.0}, current=0)
    decision = decide(beliefs)  # ECT(1) = 2 < ECT(0) = 3: task switching (§4.7)
    assert (decision.choice, decision.task) == (Choice.AUCTION, 1)


def joinable(box: Mission, own: float, **changes: Any) -> Beliefs:
    """R3 sees task 0 executed by a coalition and task 1 auctioned by another robot."""
    beliefs = Beliefs(
        box,
        "R3",
        states={0: "others_inexec", 1: "others_auctioned"},
        costs={0: own},
        coalitions={0: 5.0},
    )
    return dataclasses.replace(beliefs, **changes)


def test_decision_join_a_coalition_whose_costliest_member_costs_more(box: Mission) -> None:
    decision = decide(joinable(box, own=2.0))
    assert decision.schedule.selected is None
    assert (decision.choice, decision.task) == (Choice.JOIN, 0)


def test_no_join_when_not_cheaper_than_the_costliest_member(box: Mission) -> None:
    assert decide(joinable(box, own=5.0)).choice is Choice.IDLE


def test_no_join_while_holding_a_task(box: Mission) -> None:
    states = {0: "others_inexec", 1: "others_auctioned", 3: "self_auctioned"}
    assert decide(joinable(box, own=2.0, states=states, current=3)).choice is Choice.IDLE


def test_no_join_beyond_the_capacity_left_after_critical_tasks(box: Mission) -> None:
    box.update_task(0, relinfo=dataclasses.replace(box.task(0).relinfo, reqcs=2.0))
    box.update_task(2, relinfo=dataclasses.replace(box.task(2).relinfo, reqcs=2.0))
    # Task 2 (critical, P_ct = 2/3) reserves 2 of 3: task 0's 2 no longer fits.
    assert decide(joinable(box, own=2.0, capacity=3.0)).choice is Choice.IDLE
    assert decide(joinable(box, own=2.0, capacity=4.0)).choice is Choice.JOIN


def test_the_most_profitable_coalition_is_joined(box: Mission) -> None:
    beliefs = joinable(
        box,
        own=2.0,
        states={0: "others_inexec", 1: "others_inexec", 2: "others_auctioned"},
        costs={0: 2.0, 1: 2.0},
        coalitions={0: 5.0, 1: 9.0},
    )
    assert decide(beliefs).task == 1


def test_a_coalition_not_believed_in_execution_is_not_joined(box: Mission) -> None:
    beliefs = joinable(box, own=2.0, states={0: "others_auctioned", 1: "others_auctioned"})
    assert decide(beliefs).choice is Choice.IDLE


def test_decision_idle_with_nothing_suitable_left(box: Mission) -> None:
    states = dict.fromkeys(range(4), "achieved")
    decision = decide(Beliefs(box, "R1", states=states))
    assert decision.schedule.order == ()
    assert (decision.choice, decision.task) == (Choice.IDLE, None)


def test_decision_idle_while_every_eligible_task_is_inactive(box: Mission) -> None:
    decision = decide(Beliefs(box, "R1", states={0: "others_auctioned"}))
    assert decision.schedule.sets.active == frozenset()
    assert decision.choice is Choice.IDLE


def test_an_emergency_task_is_begun_directly(box: Mission) -> None:
    states = {0: "achieved"}
    beliefs = Beliefs(box, "R1", states=states, costs={1: 1.0, 2: 2.0}, emergency=frozenset({1}))
    decision = decide(beliefs)
    assert (decision.choice, decision.task, decision.direct) == (Choice.AUCTION, 1, True)


def test_an_emergency_task_needing_a_coalition_is_still_auctioned(box: Mission) -> None:
    beliefs = Beliefs(box, "R1", emergency=frozenset({0}))
    assert (decide(beliefs).task, decide(beliefs).direct) == (0, False)


# --- online changes (§4.2) ----------------------------------------------------------------


def test_an_online_task_enters_the_schedule(box: Mission) -> None:
    box.add_task(Task(5, "MOVE", frozenset({"BUMPER"})))
    decision = decide(Beliefs(box, "R1", costs={0: 5.0, 5: 1.0}))
    assert decision.schedule.sets.active == {0, 5}
    assert (decision.choice, decision.task) == (Choice.AUCTION, 5)


def test_an_online_predecessor_deactivates_its_successor(box: Mission) -> None:
    box.add_task(Task(5, "MOVE", frozenset({"BUMPER"})), successors={0: DepKind.HARD})
    sets = task_sets(Beliefs(box, "R1"))
    assert sets.active == {5}
    assert 0 in sets.inactive


def test_a_changed_reqno_changes_criticality(box: Mission) -> None:
    assert 1 not in task_sets(Beliefs(box, "R1")).critical
    box.update_task(1, reqno=2)
    assert task_sets(Beliefs(box, "R1")).critical == (0, 1, 2)


def test_a_reqno_above_the_team_makes_a_task_ineligible(box: Mission) -> None:
    box.update_task(1, reqno=3)
    sets = task_sets(Beliefs(box, "R1", failed=frozenset({"R2"})))
    assert 1 not in sets.eligible


# --- beliefs ------------------------------------------------------------------------------


def test_unknown_state_names_are_rejected(box: Mission) -> None:
    with pytest.raises(ValueError, match="unknown state 'done'"):
        Beliefs(box, "R1", states={0: "done"})


def test_beliefs_about_unknown_tasks_are_rejected(box: Mission) -> None:
    with pytest.raises(ValueError, match=r"costs names tasks not in the mission: \[9\]"):
        Beliefs(box, "R1", costs={9: 1.0})


@pytest.mark.parametrize("field", ["states", "costs", "durations", "coalitions", "emergency"])
def test_each_belief_about_an_unknown_task_is_named(box: Mission, field: str) -> None:
    value: Any = (
        frozenset({9}) if field == "emergency" else {9: "available" if field == "states" else 1.0}
    )
    with pytest.raises(ValueError, match=rf"^{field} names tasks not in the mission: \[9\]$"):
        Beliefs(box, "R1", **{field: value})


def test_an_unknown_current_task_is_rejected(box: Mission) -> None:
    with pytest.raises(ValueError, match=r"^current task 9 is not in the mission$"):
        Beliefs(box, "R1", current=9)


def test_an_unknown_robot_is_rejected(box: Mission) -> None:
    with pytest.raises(KeyError, match="R9"):
        Beliefs(box, "R9")


def test_a_negative_capacity_is_rejected(box: Mission) -> None:
    with pytest.raises(ValueError, match="capacity"):
        Beliefs(box, "R1", capacity=-1.0)


def test_an_unknown_rule_is_rejected(box: Mission) -> None:
    with pytest.raises(ValueError, match="unknown priority rule"):
        decide(Beliefs(box, "R1"), "RANDOM")


# --- properties on random missions --------------------------------------------------------

CAPS = ("A", "B", "C")


@st.composite
def random_beliefs(draw: st.DrawFn) -> Beliefs:
    team = [
        robot(f"R{index}", *draw(st.sets(st.sampled_from(CAPS), min_size=1)))
        for index in range(draw(st.integers(1, 4)))
    ]
    have = sorted({cap for member in team for cap in member.capabilities})
    tasks: list[Task] = []
    for task_id in range(draw(st.integers(0, 10))):
        cap = draw(st.sampled_from(have))
        able = sum(1 for member in team if cap in member.capabilities)
        deps = draw(st.sets(st.integers(0, max(task_id - 1, 0)), max_size=3)) if task_id else set()
        deplist = tuple(Dependency(dep, draw(st.sampled_from(list(DepKind)))) for dep in deps)
        tasks.append(
            Task(
                task_id,
                "T",
                frozenset({cap}),
                deplist,
                draw(st.integers(1, able)),
                RelInfo(reqcs=draw(st.floats(0, 5))),
            )
        )
    mission = Mission(tasks, team, CAPS)
    ids = [each.id for each in tasks]
    states = (
        draw(st.dictionaries(st.sampled_from(ids), st.sampled_from(TASK_STATES))) if ids else {}
    )
    costs = draw(st.dictionaries(st.sampled_from(ids), st.floats(0, 100))) if ids else {}
    capacity = draw(st.none() | st.floats(0, 20))
    return Beliefs(mission, team[0].id, states=states, costs=costs, capacity=capacity)


@settings(max_examples=200)
@given(random_beliefs(), st.sampled_from(("ECT", "SPT", "LPT", "MTS", "GRPW", "MSLK", "GRR")))
def test_the_schedule_respects_every_binding_dependency(beliefs: Beliefs, rule: str) -> None:
    schedule = rough_schedule(beliefs, rule)
    assert set(schedule.order) == schedule.sets.eligible
    place = {task_id: index for index, task_id in enumerate(schedule.order)}
    for task_id in schedule.order:
        for dep in beliefs.mission.task(task_id).deplist:
            binding = dep.kind is DepKind.HARD or beliefs.state(
                beliefs.mission.task(dep.task)
            ) not in (IN_EXEC_TASK_STATES | {"achieved"})
            if dep.task in place and binding:
                assert place[dep.task] < place[task_id]


def _never_starts(beliefs: Beliefs, task_id: int) -> bool:
    """`task_id` hard-depends, directly or not, on a task believed unachievable."""
    task_ = beliefs.mission.task(task_id)
    return any(
        dep.kind is DepKind.HARD
        and (
            beliefs.state(beliefs.mission.task(dep.task)) == "unachievable"
            or _never_starts(beliefs, dep.task)
        )
        for dep in task_.deplist
    )


def _doable(beliefs: Beliefs, task_id: int) -> bool:
    """Enough robots not believed failed (the robot itself included) suit `task_id`."""
    task_ = beliefs.mission.task(task_id)
    team = [
        r for r in beliefs.mission.robots if r.id == beliefs.robot or r.id not in beliefs.failed
    ]
    return sum(1 for r in team if r.suits(task_)) >= task_.reqno


@settings(max_examples=200)
@given(random_beliefs())
def test_a_selected_task_is_active_affordable_and_ready(beliefs: Beliefs) -> None:
    decision = decide(beliefs)
    selected = decision.schedule.selected
    if selected is None:
        assert decision.choice in (Choice.IDLE, Choice.JOIN)
        return
    assert selected in decision.schedule.sets.active
    task_ = beliefs.mission.task(selected)
    for dep in task_.deplist:
        state = beliefs.state(beliefs.mission.task(dep.task))
        if dep.kind is DepKind.HARD:
            assert state == "achieved"
        else:  # a soft predecessor that can never start orders nothing
            assert (
                state in {"achieved", "unachievable"}
                or state in IN_EXEC_TASK_STATES
                or _never_starts(beliefs, dep.task)
                or not _doable(beliefs, dep.task)
            )
    if beliefs.capacity is not None:
        assert (task_.relinfo.reqcs or 0.0) <= beliefs.capacity
