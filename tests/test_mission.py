"""The mission model: the box-mailing mission of §4.2, the DAG view and run-time changes."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from demircf.mission.files import load_mission
from demircf.mission.model import (
    START,
    TASK_STATES,
    TERMINAL,
    Dependency,
    DepKind,
    Mission,
    MissionError,
    PrecInfo,
    Problem,
    RelInfo,
    Robot,
    Task,
    WorldBounds,
    format_path,
)

EXAMPLES = Path(__file__).resolve().parent.parent / "examples" / "missions"


@pytest.fixture
def box_mailing() -> Mission:
    return load_mission(EXAMPLES / "box_mailing.yaml")


def robot(robot_id: str, *capabilities: str) -> Robot:
    return Robot(robot_id, frozenset(capabilities), speed=0.1, start=(0.0, 0.0))


def task(task_id: int, *deps: str, reqcap: tuple[str, ...] = (), reqno: int = 1) -> Task:
    return Task(
        task_id,
        "MOVE",
        frozenset(reqcap),
        tuple(Dependency.parse(dep) for dep in deps),
        reqno,
    )


def test_box_mailing_robots_have_the_capabilities_of_table_4_1(box_mailing: Mission) -> None:
    capabilities = {each.id: each.capabilities for each in box_mailing.robots}
    assert capabilities == {
        "R1": {"BUMPER", "GRIPPER"},
        "R2": {"BUMPER", "GRIPPER", "BRUSH"},
        "R3": {"BUMPER", "GRIPPER"},
    }
    assert box_mailing.capabilities == ("BUMPER", "GRIPPER", "BRUSH")


def test_box_mailing_tasks_have_the_types_reqcap_and_reqno_of_table_4_2(
    box_mailing: Mission,
) -> None:
    rows = [(each.id, each.type, each.reqcap, each.reqno) for each in box_mailing.tasks]
    move_caps = {"BUMPER", "GRIPPER"}
    assert rows == [
        (0, "MOVE", move_caps, 2),
        (1, "MOVE", move_caps, 1),
        (2, "DROP", move_caps, 2),
        (3, "DROP", move_caps, 1),
        (4, "CLEAN", {"BRUSH"}, 1),
    ]


def test_box_mailing_deplists_are_those_of_table_4_2(box_mailing: Mission) -> None:
    deplists = {each.id: [str(dep) for dep in each.deplist] for each in box_mailing.tasks}
    assert deplists == {0: [], 1: ["S0"], 2: ["H0"], 3: ["H1", "H2"], 4: ["H0", "H1"]}


def test_task_3_hard_depends_on_tasks_1_and_2(box_mailing: Mission) -> None:
    assert box_mailing.hard_predecessors(3) == {1, 2}
    assert box_mailing.soft_predecessors(3) == frozenset()


def test_task_1_soft_depends_on_task_0(box_mailing: Mission) -> None:
    assert box_mailing.soft_predecessors(1) == {0}
    assert box_mailing.hard_predecessors(1) == frozenset()


def test_task_4_needs_a_brush_and_only_r2_has_one(box_mailing: Mission) -> None:
    assert box_mailing.task(4).reqcap == {"BRUSH"}
    assert [each.id for each in box_mailing.suitable_robots(4)] == ["R2"]


def test_every_robot_suits_the_move_and_drop_tasks(box_mailing: Mission) -> None:
    for task_id in (0, 1, 2, 3):
        assert [each.id for each in box_mailing.suitable_robots(task_id)] == ["R1", "R2", "R3"]


def test_every_task_starts_available(box_mailing: Mission) -> None:
    assert {each.precinfo for each in box_mailing.tasks} == {PrecInfo()}
    assert PrecInfo().state == "available" == TASK_STATES[0]


def test_graph_adds_a_dummy_start_before_and_terminal_after_the_tasks(
    box_mailing: Mission,
) -> None:
    graph = box_mailing.graph()
    assert graph.order == (START, 0, 1, 2, 3, 4, TERMINAL)
    assert graph.successors(START) == (0,)
    assert graph.predecessors(TERMINAL) == (3, 4)
    assert graph.predecessors(3) == (1, 2)
    assert graph.successors(0) == (1, 2, 4)
    assert graph.kind(0, 1) is DepKind.SOFT
    assert graph.kind(2, 3) is DepKind.HARD
    assert graph.kind(START, 0) is None


def test_graph_connects_independent_tasks_through_the_dummy_nodes() -> None:
    mission = Mission([task(0), task(1), task(2)], [robot("R1")])
    graph = mission.graph()
    assert graph.successors(START) == (0, 1, 2)
    assert graph.predecessors(TERMINAL) == (0, 1, 2)
    assert len(graph.edges) == 6


def test_graph_of_a_mission_without_tasks_links_start_to_terminal() -> None:
    graph = Mission([], [robot("R1")]).graph()
    assert graph.order == (START, TERMINAL)
    assert graph.edges == ((START, TERMINAL),)


def test_topological_order_puts_tasks_after_their_dependencies_smallest_id_first() -> None:
    tasks = [task(5, "H2"), task(2, "H9"), task(9), task(7), task(1, "S7", "H5")]
    mission = Mission(tasks, [robot("R1")])
    assert mission.topological_order() == (7, 9, 2, 5, 1)


def test_dependency_shorthand_reads_and_prints_like_table_4_2() -> None:
    assert Dependency.parse("H0") == Dependency(0, DepKind.HARD)
    assert Dependency.parse("S12") == Dependency(12, DepKind.SOFT)
    assert str(Dependency(3, DepKind.SOFT)) == "S3"


@pytest.mark.parametrize("text", ["X0", "H", "h1", "H-1", "H1.5", "S\u0663", ""])
def test_dependency_shorthand_rejects_malformed_text(text: str) -> None:
    with pytest.raises(ValueError, match="is not a dependency"):
        Dependency.parse(text)


def test_tasks_and_robots_are_immutable(box_mailing: Mission) -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        box_mailing.task(0).reqno = 3  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        box_mailing.robots[0].speed = 1.0  # type: ignore[misc]


def test_tasks_accept_plain_sets_and_lists_and_store_them_immutably() -> None:
    made = Task(0, "MOVE", {"BUMPER"}, [Dependency(1)])  # type: ignore[arg-type]
    assert made.reqcap == frozenset({"BUMPER"})
    assert made.deplist == (Dependency(1),)
    hash(made)


def test_online_task_is_added_to_the_graph(box_mailing: Mission) -> None:
    mailbox = Task(5, "OPEN", frozenset({"GRIPPER"}), (Dependency(3),))
    box_mailing.add_task(mailbox)
    assert box_mailing.task(5) == mailbox
    assert box_mailing.graph().predecessors(TERMINAL) == (4, 5)
    assert box_mailing.topological_order()[-1] == 5


def test_online_task_can_become_a_prerequisite_of_existing_tasks(box_mailing: Mission) -> None:
    stamp_ink = Task(5, "REFILL", frozenset({"GRIPPER"}))
    box_mailing.add_task(stamp_ink, successors={2: DepKind.HARD, 3: DepKind.SOFT})
    assert box_mailing.hard_predecessors(2) == {0, 5}
    assert box_mailing.soft_predecessors(3) == {5}
    assert box_mailing.graph().successors(START) == (0, 5)


def test_online_task_that_closes_a_cycle_is_rejected_and_the_mission_is_unchanged(
    box_mailing: Mission,
) -> None:
    before = box_mailing.tasks
    looping = Task(5, "MOVE", frozenset({"GRIPPER"}), (Dependency(3),))
    with pytest.raises(MissionError, match=r"dependency cycle .*5.*\(each task depends"):
        box_mailing.add_task(looping, successors={1: DepKind.HARD})
    assert box_mailing.tasks == before


def test_online_task_depending_on_an_unknown_task_is_rejected(box_mailing: Mission) -> None:
    with pytest.raises(MissionError) as caught:
        box_mailing.add_task(Task(5, "MOVE", deplist=(Dependency(42),)))
    assert caught.value.problems == (
        Problem(("tasks", 5, "deplist", 0), "unknown task id 42 (known ids: 0, 1, 2, 3, 4, 5)"),
    )


def test_online_task_depending_on_itself_is_rejected(box_mailing: Mission) -> None:
    with pytest.raises(MissionError, match="task 5 depends on itself"):
        box_mailing.add_task(Task(5, "MOVE", deplist=(Dependency(5),)))


def test_online_task_with_an_existing_id_is_rejected(box_mailing: Mission) -> None:
    with pytest.raises(
        MissionError, match=r"tasks\[5\]\.id: duplicate task id 4 \(also tasks\[4\]\)"
    ):
        box_mailing.add_task(Task(4, "MOVE"))


def test_online_task_needing_more_robots_than_are_suitable_is_rejected(
    box_mailing: Mission,
) -> None:
    with pytest.raises(MissionError) as caught:
        box_mailing.add_task(Task(5, "CLEAN", frozenset({"BRUSH"}), reqno=2))
    assert str(caught.value) == (
        "tasks[5].reqno: reqno 2 exceeds the 1 robot(s) (R2) that have BRUSH"
    )


def test_online_task_needing_an_unknown_capability_is_rejected(box_mailing: Mission) -> None:
    with pytest.raises(MissionError) as caught:
        box_mailing.add_task(Task(5, "SCAN", frozenset({"SONAR"})))
    assert str(caught.value) == (
        "tasks[5].reqcap: unknown capability 'SONAR' (vocabulary: BUMPER, GRIPPER, BRUSH)"
    )


def test_task_whose_capabilities_no_single_robot_combines_is_rejected() -> None:
    with pytest.raises(MissionError) as caught:
        Mission(
            [task(0, reqcap=("BRUSH", "GRIPPER"))], [robot("R1", "BRUSH"), robot("R2", "GRIPPER")]
        )
    assert str(caught.value) == (
        "tasks[0].reqno: reqno 1 exceeds the 0 robot(s) that have BRUSH, GRIPPER"
    )


def test_online_task_before_an_unknown_successor_raises_key_error(box_mailing: Mission) -> None:
    with pytest.raises(KeyError, match="no task with id 9"):
        box_mailing.add_task(Task(5, "MOVE"), successors={9: DepKind.HARD})


def test_reqno_relinfo_and_precinfo_change_at_run_time(box_mailing: Mission) -> None:
    moved = RelInfo(object="box1", location=(3.0, 2.0), destination=(4.2, 2.5))
    running = PrecInfo("self_inexec", estimated_achievement_time=42.0, execution_cost=3.5)
    updated = box_mailing.update_task(0, reqno=3, relinfo=moved, precinfo=running)
    assert box_mailing.task(0) == updated
    assert (updated.reqno, updated.relinfo, updated.precinfo) == (3, moved, running)
    assert updated.deplist == () and updated.type == "MOVE"


def test_reqno_beyond_the_suitable_robots_is_rejected_and_the_task_kept(
    box_mailing: Mission,
) -> None:
    with pytest.raises(
        MissionError, match=r"reqno 2 exceeds the 1 robot\(s\) \(R2\) that have BRUSH"
    ):
        box_mailing.update_task(4, reqno=2)
    assert box_mailing.task(4).reqno == 1


@pytest.mark.parametrize("reqno", [0, -1])
def test_reqno_below_one_is_rejected(box_mailing: Mission, reqno: int) -> None:
    with pytest.raises(
        MissionError, match=rf"tasks\[0\]\.reqno: reqno must be at least 1, got {reqno}"
    ):
        box_mailing.update_task(0, reqno=reqno)


def test_unknown_task_state_is_rejected(box_mailing: Mission) -> None:
    with pytest.raises(
        MissionError, match=r"tasks\[1\]\.precinfo\.state: unknown task state 'done'"
    ):
        box_mailing.update_task(1, precinfo=PrecInfo("done"))


def test_negative_estimated_achievement_time_is_rejected(box_mailing: Mission) -> None:
    with pytest.raises(MissionError, match="estimated_achievement_time: must be a finite number"):
        box_mailing.update_task(1, precinfo=PrecInfo(estimated_achievement_time=-1.0))


@pytest.mark.parametrize("location", [(float("nan"), 1.0), (1.0, float("inf")), (1.0, 2.0, 3.0)])
def test_non_finite_or_malformed_positions_are_rejected(
    box_mailing: Mission, location: tuple[float, ...]
) -> None:
    relinfo = RelInfo(location=location)  # type: ignore[arg-type]
    with pytest.raises(MissionError, match=r"relinfo\.location: a position is 2 finite numbers"):
        box_mailing.update_task(2, relinfo=relinfo)


def test_positions_outside_the_world_are_rejected(box_mailing: Mission) -> None:
    with pytest.raises(MissionError, match=r"lies outside the world \[0, 5\] x \[0, 5\]"):
        box_mailing.update_task(2, relinfo=RelInfo(location=(5.5, 1.0)))


def test_area_needs_three_corners(box_mailing: Mission) -> None:
    with pytest.raises(MissionError, match="an area needs at least 3 corners, got 2"):
        box_mailing.update_task(4, relinfo=RelInfo(area=((0.0, 0.0), (1.0, 1.0))))


def test_unknown_task_or_robot_raises_key_error(box_mailing: Mission) -> None:
    with pytest.raises(KeyError, match="no task with id 7"):
        box_mailing.update_task(7, reqno=1)
    with pytest.raises(KeyError, match="no robot with id 'R9'"):
        box_mailing.robot("R9")


def test_mission_built_in_code_derives_its_capability_vocabulary() -> None:
    mission = Mission([task(0, reqcap=("GRIPPER",))], [robot("R1", "GRIPPER", "BUMPER")])
    assert mission.capabilities == ("BUMPER", "GRIPPER")


def test_mission_constructor_reports_every_problem_at_once() -> None:
    tasks = [task(0, "H1", reqcap=("LASER",)), task(1, "H0"), task(1)]
    robots = [robot("R1", "BUMPER"), robot("R1")]
    with pytest.raises(MissionError) as caught:
        Mission(tasks, robots, ["BUMPER", "LASER"], world=WorldBounds(5.0, 5.0))
    assert [format_path(problem.path) for problem in caught.value.problems] == [
        "robots[1].id",
        "tasks[0].reqcap",
        "tasks[2].id",
        "tasks[1].deplist[0]",
    ]
    assert "dependency cycle 0 -> 1 -> 0" in str(caught.value)


def test_robot_capability_outside_the_vocabulary_is_rejected() -> None:
    with pytest.raises(
        MissionError, match=r"robots\[0\]\.capabilities: unknown capability 'LASER'"
    ):
        Mission([], [robot("R1", "LASER")], ["BUMPER"])


def test_robot_speed_and_capacity_must_be_positive_and_non_negative() -> None:
    slow = Robot("R1", frozenset(), speed=0.0, start=(0.0, 0.0), capacity=-1.0)
    with pytest.raises(MissionError) as caught:
        Mission([], [slow])
    assert [format_path(problem.path) for problem in caught.value.problems] == [
        "robots[0].speed",
        "robots[0].capacity",
    ]


def test_field_paths_read_like_the_document() -> None:
    assert format_path(("tasks", 3, "deplist", 1)) == "tasks[3].deplist[1]"
    assert format_path(("world", "width")) == "world.width"
    assert format_path(()) == ""


def test_mission_error_is_a_value_error_naming_file_line_field_and_problem() -> None:
    error = MissionError([Problem(("tasks", 0, "reqno"), "too big", 7)], "m.yaml")
    assert isinstance(error, ValueError)
    assert str(error) == "m.yaml:7: tasks[0].reqno: too big"
    assert str(MissionError([Problem((), "the file is empty")], "m.yaml")) == (
        "m.yaml: the file is empty"
    )
