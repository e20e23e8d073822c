"""Mission files: loading, validation errors with file/field/line, round trips, the CLI."""

from __future__ import annotations

import json
import textwrap
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import yaml
from jsonschema import Draft202012Validator

from demircf.cli.main import main
from demircf.mission.files import (
    dump_mission,
    format_of,
    load_mission,
    mission_from_data,
    mission_schema,
    mission_to_data,
    parse_mission,
    save_mission,
)
from demircf.mission.model import (
    Dependency,
    DepKind,
    Mission,
    MissionError,
    PrecInfo,
    RelInfo,
    Robot,
    Task,
    WorldBounds,
)

EXAMPLES = Path(__file__).resolve().parent.parent / "examples" / "missions"
EXAMPLE_FILES = sorted(EXAMPLES.iterdir())

VALID = """\
capabilities: [BUMPER, GRIPPER, BRUSH]
world: {width: 5, height: 5}
robots:
  - {id: R1, capabilities: [BUMPER, GRIPPER], speed: 0.1, start: [0.5, 1.5]}
  - {id: R2, capabilities: [BUMPER, GRIPPER, BRUSH], speed: 0.1, start: [0.5, 2.5]}
tasks:
  - id: 0
    type: MOVE
    reqcap: [BUMPER, GRIPPER]
    reqno: 2
    relinfo: {location: [2.0, 1.0], destination: [4.0, 2.5]}
  - id: 1
    type: MOVE
    reqcap: [BUMPER, GRIPPER]
    deplist: [S0]
  - id: 2
    type: DROP
    reqcap: [GRIPPER]
    deplist: [H0]
  - id: 3
    type: CLEAN
    reqcap: [BRUSH]
    deplist: [H1, H2]
"""


def write(tmp_path: Path, text: str, name: str = "mission.yaml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def edited(old: str, new: str) -> str:
    """The valid mission with one piece of text replaced."""
    assert old in VALID
    return VALID.replace(old, new, 1)


def line_of(text: str, fragment: str, *, last: bool = False) -> int:
    """1-based number of the first (or last) line of `text` containing `fragment`."""
    numbers = [n for n, line in enumerate(text.splitlines(), start=1) if fragment in line]
    assert numbers, f"{fragment!r} not in the text"
    return numbers[-1] if last else numbers[0]


def error_of(path: Path) -> str:
    with pytest.raises(MissionError) as caught:
        load_mission(path)
    return str(caught.value)


def test_box_mailing_example_loads_with_the_structure_of_tables_4_1_and_4_2() -> None:
    mission = load_mission(EXAMPLES / "box_mailing.yaml")
    assert [each.id for each in mission.tasks] == [0, 1, 2, 3, 4]
    assert [each.type for each in mission.tasks] == ["MOVE", "MOVE", "DROP", "DROP", "CLEAN"]
    assert mission.hard_predecessors(3) == {1, 2}
    assert mission.task(4).reqcap == {"BRUSH"}
    assert [each.id for each in mission.suitable_robots(4)] == ["R2"]
    assert mission.task(0).reqno == 2
    assert mission.world is not None
    assert (mission.world.width, mission.world.height) == (5.0, 5.0)


def test_mtrp_example_has_three_robots_and_ten_independent_targets() -> None:
    mission = load_mission(EXAMPLES / "mtrp_3x10.yaml")
    assert len(mission.robots) == 3
    assert len(mission.tasks) == 10
    assert all(not each.deplist and each.relinfo.location for each in mission.tasks)


@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=lambda path: path.name)
def test_every_example_mission_is_valid_against_the_published_schema(path: Path) -> None:
    text = path.read_text(encoding="utf-8")
    data = json.loads(text) if path.suffix == ".json" else yaml.safe_load(text)
    Draft202012Validator(mission_schema()).validate(data)
    load_mission(path)


@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=lambda path: path.name)
def test_yaml_to_mission_to_json_to_mission_is_the_identity(path: Path) -> None:
    mission = load_mission(path)
    via_json = parse_mission(dump_mission(mission, "json"), "json")
    via_yaml = parse_mission(dump_mission(via_json, "yaml"), "yaml")
    assert via_json == mission
    assert via_yaml == mission
    assert mission_to_data(via_yaml) == mission_to_data(mission)


def test_saved_files_load_back_equal_in_both_formats(tmp_path: Path) -> None:
    mission = load_mission(EXAMPLES / "box_mailing.yaml")
    mission.update_task(0, precinfo=PrecInfo("awarded", 12.0, 3.5))
    for name in ("saved.yaml", "saved.json"):
        save_mission(mission, tmp_path / name)
        assert load_mission(tmp_path / name) == mission


def test_saved_deplists_use_the_canonical_object_form() -> None:
    data = mission_to_data(load_mission(EXAMPLES / "box_mailing.yaml"))
    assert data["tasks"][3]["deplist"] == [
        {"task": 1, "kind": "hard"},
        {"task": 2, "kind": "hard"},
    ]
    assert data["tasks"][1]["deplist"] == [{"task": 0, "kind": "soft"}]


def test_thesis_shorthand_and_canonical_dependencies_load_the_same(tmp_path: Path) -> None:
    shorthand = load_mission(write(tmp_path, VALID, "short.yaml"))
    canonical = load_mission(
        write(
            tmp_path,
            VALID.replace("[S0]", "[{task: 0, kind: soft}]").replace(
                "[H1, H2]", "[{task: 1, kind: hard}, {task: 2, kind: hard}]"
            ),
            "canonical.yaml",
        )
    )
    assert shorthand == canonical


def test_omitted_fields_take_their_documented_defaults(tmp_path: Path) -> None:
    mission = load_mission(
        write(
            tmp_path,
            """\
            robots: [{id: R1, speed: 1, start: [0, 0]}]
            tasks: [{id: 0, type: VISIT}]
            """,
        )
    )
    visit = mission.task(0)
    assert (visit.reqcap, visit.deplist, visit.reqno) == (frozenset(), (), 1)
    assert visit.precinfo.state == "available"
    assert visit.relinfo.location is None
    assert mission.capabilities == ()
    assert mission.world is None
    assert mission.robots[0].capacity is None


def test_parsed_mission_equals_one_built_in_code() -> None:
    built = Mission(
        [
            Task(0, "VISIT", relinfo=RelInfo(location=(1.0, 2.0))),
            Task(1, "VISIT", deplist=(Dependency(0, DepKind.SOFT),)),
        ],
        [Robot("R1", frozenset(), 0.5, (0.0, 0.0))],
        [],
        name="tiny",
        world=WorldBounds(5.0, 5.0),
    )
    text = """\
    name: tiny
    world: {width: 5, height: 5}
    capabilities: []
    robots: [{id: R1, speed: 0.5, start: [0, 0]}]
    tasks:
      - {id: 0, type: VISIT, relinfo: {location: [1, 2]}}
      - {id: 1, type: VISIT, deplist: [S0]}
    """
    assert parse_mission(textwrap.dedent(text), "yaml") == built


def test_missing_capability_vocabulary_is_everything_robots_have_or_tasks_need(
    tmp_path: Path,
) -> None:
    mission = load_mission(
        write(tmp_path, VALID.replace("capabilities: [BUMPER, GRIPPER, BRUSH]\n", ""))
    )
    assert mission.capabilities == ("BRUSH", "BUMPER", "GRIPPER")


def test_schema_violation_names_file_field_path_and_line(tmp_path: Path) -> None:
    text = edited("    deplist: [H0]\n", "    deplist: [H0]\n    reqcaps: [BRUSH]\n")
    path = write(tmp_path, text)
    assert error_of(path) == (
        f"{path}:{line_of(text, '- id: 2')}: tasks[2]: "
        "Additional properties are not allowed ('reqcaps' was unexpected)"
    )


def test_wrong_type_says_what_was_expected(tmp_path: Path) -> None:
    text = edited("speed: 0.1, start: [0.5, 2.5]", "speed: fast, start: [0.5, 2.5]")
    path = write(tmp_path, text)
    assert error_of(path) == (
        f"{path}:{line_of(text, 'fast')}: robots[1].speed: 'fast' is not of type 'number'; "
        "expected: Nominal speed in metres per second, > 0."
    )


def test_missing_required_field_is_reported_on_its_object(tmp_path: Path) -> None:
    text = edited("    type: DROP\n", "")
    path = write(tmp_path, text)
    assert (
        error_of(path)
        == f"{path}:{line_of(text, '- id: 2')}: tasks[2]: 'type' is a required property"
    )


def test_missing_top_level_section_is_reported_without_a_field_path(tmp_path: Path) -> None:
    path = write(tmp_path, "robots: [{id: R1, speed: 1, start: [0, 0]}]\n")
    assert error_of(path) == f"{path}: 'tasks' is a required property"


def test_duplicate_task_ids_are_rejected(tmp_path: Path) -> None:
    text = edited("  - id: 2\n", "  - id: 1\n")
    path = write(tmp_path, text)
    line = line_of(text, "type: DROP") - 1
    assert f"{path}:{line}: tasks[2].id: duplicate task id 1 (also tasks[1])" in error_of(path)


def test_duplicate_robot_ids_are_rejected(tmp_path: Path) -> None:
    text = edited("{id: R2,", "{id: R1,")
    path = write(tmp_path, text)
    assert error_of(path) == (
        f"{path}:{line_of(text, 'BRUSH], speed')}: robots[1].id: "
        "duplicate robot id 'R1' (also robots[0])"
    )


def test_dependency_cycle_is_rejected_and_named(tmp_path: Path) -> None:
    text = edited("    deplist: [S0]\n", "    deplist: [S0, H3]\n")
    path = write(tmp_path, text)
    assert error_of(path) == (
        f"{path}:{line_of(text, '[H1, H2]')}: tasks[3].deplist[0]: "
        "dependency cycle 1 -> 3 -> 1 (each task depends on the next)"
    )


def test_long_dependency_cycle_lists_every_task_on_it(tmp_path: Path) -> None:
    text = edited("  - id: 0\n    type: MOVE\n", "  - id: 0\n    type: MOVE\n    deplist: [H3]\n")
    assert "dependency cycle 0 -> 3 -> 1 -> 0" in error_of(write(tmp_path, text))


def test_unknown_task_in_a_deplist_is_rejected_with_its_index(tmp_path: Path) -> None:
    text = edited("[H1, H2]", "[H1, H7]")
    path = write(tmp_path, text)
    assert error_of(path) == (
        f"{path}:{line_of(text, '[H1, H7]')}: tasks[3].deplist[1]: "
        "unknown task id 7 (known ids: 0, 1, 2, 3)"
    )


def test_unknown_task_in_a_block_style_deplist_points_at_its_own_line(tmp_path: Path) -> None:
    text = edited(
        "    deplist: [H1, H2]\n", "    deplist:\n      - H1\n      - {task: 9, kind: soft}\n"
    )
    path = write(tmp_path, text)
    assert error_of(path).startswith(
        f"{path}:{line_of(text, 'task: 9')}: tasks[3].deplist[1]: unknown task id 9"
    )


def test_malformed_dependency_shorthand_is_a_schema_violation(tmp_path: Path) -> None:
    path = write(tmp_path, edited("[S0]", "[X0]"))
    message = error_of(path)
    assert "tasks[1].deplist[0]: 'X0' does not match" in message
    assert "H (hard) or S (soft) followed by the id" in message


def test_unknown_dependency_kind_is_a_schema_violation(tmp_path: Path) -> None:
    path = write(tmp_path, edited("[S0]", "[{task: 0, kind: firm}]"))
    assert "tasks[1].deplist[0].kind: 'firm' is not one of ['hard', 'soft']" in error_of(path)


def test_capability_no_robot_has_is_rejected(tmp_path: Path) -> None:
    text = edited("[BUMPER, GRIPPER, BRUSH]\nworld", "[BUMPER, GRIPPER, BRUSH, SONAR]\nworld")
    text = text.replace("reqcap: [BRUSH]", "reqcap: [SONAR]")
    path = write(tmp_path, text)
    assert error_of(path) == (
        f"{path}:{line_of(text, '[SONAR]')}: tasks[3].reqcap: no robot has capability 'SONAR'"
    )


def test_capability_outside_the_vocabulary_is_rejected(tmp_path: Path) -> None:
    text = edited("reqcap: [BRUSH]", "reqcap: [MOP]")
    path = write(tmp_path, text)
    assert error_of(path) == (
        f"{path}:{line_of(text, '[MOP]')}: tasks[3].reqcap: "
        "unknown capability 'MOP' (vocabulary: BUMPER, GRIPPER, BRUSH)"
    )


def test_reqno_larger_than_the_robots_with_the_capabilities_is_rejected(tmp_path: Path) -> None:
    text = edited("    reqcap: [BRUSH]\n", "    reqcap: [BRUSH]\n    reqno: 2\n")
    path = write(tmp_path, text)
    assert error_of(path) == (
        f"{path}:{line_of(text, 'reqno: 2', last=True)}: "
        "tasks[3].reqno: reqno 2 exceeds the 1 robot(s) (R2) that have BRUSH"
    )


@pytest.mark.parametrize("reqno", ["0", "-3"])
def test_reqno_below_one_is_rejected(tmp_path: Path, reqno: str) -> None:
    text = edited("reqno: 2", f"reqno: {reqno}")
    path = write(tmp_path, text)
    assert error_of(path) == (
        f"{path}:{line_of(text, f'reqno: {reqno}')}: tasks[0].reqno: "
        f"{reqno} is less than the minimum of 1"
    )


@pytest.mark.parametrize(
    ("coordinates", "problem"),
    [
        ("[2.0]", "[2.0] is too short; expected: A position [x, y] in metres"),
        ("[2.0, 1.0, 0.0]", "[2.0, 1.0, 0.0] is too long; expected: A position [x, y]"),
        ("2.0", "2.0 is not of type 'array'; expected: A position [x, y] in metres"),
        ("[2.0, .inf]", "a position is 2 finite numbers [x, y], got [2.0, inf]"),
        ("[.nan, 1.0]", "a position is 2 finite numbers [x, y], got [nan, 1.0]"),
    ],
)
def test_malformed_coordinates_are_rejected(tmp_path: Path, coordinates: str, problem: str) -> None:
    text = edited("location: [2.0, 1.0]", f"location: {coordinates}")
    path = write(tmp_path, text)
    assert error_of(path).startswith(
        f"{path}:{line_of(text, 'location:')}: tasks[0].relinfo.location: {problem}"
    )


def test_non_numeric_coordinate_is_reported_at_its_index(tmp_path: Path) -> None:
    text = edited("start: [0.5, 1.5]", "start: [0.5, east]")
    path = write(tmp_path, text)
    assert error_of(path) == (
        f"{path}:{line_of(text, 'east')}: robots[0].start[1]: "
        "'east' is not of type 'number'; expected: A coordinate in metres."
    )


def test_position_outside_the_world_is_rejected(tmp_path: Path) -> None:
    text = edited("destination: [4.0, 2.5]", "destination: [6.0, 2.5]")
    path = write(tmp_path, text)
    assert error_of(path) == (
        f"{path}:{line_of(text, 'destination')}: tasks[0].relinfo.destination: "
        "position [6.0, 2.5] lies outside the world [0, 5] x [0, 5]"
    )


def test_every_problem_is_reported_in_line_order(tmp_path: Path) -> None:
    text = edited("reqcap: [BRUSH]", "reqcap: [MOP]").replace("{id: R2,", "{id: R1,")
    text = text.replace("    reqno: 2\n", "    reqno: 2\n    deplist: [H1]\n")
    lines = error_of(write(tmp_path, text)).splitlines()
    assert [line.split(": ")[1] for line in lines] == [
        "robots[1].id",
        "tasks[1].deplist[0]",
        "tasks[3].reqcap",
    ]


def test_schema_violations_are_reported_before_the_other_checks_run(tmp_path: Path) -> None:
    text = edited("reqno: 2", "reqno: 0").replace("{id: R2,", "{id: R1,")
    lines = error_of(write(tmp_path, text)).splitlines()
    assert [line.split(": ")[1] for line in lines] == ["tasks[0].reqno"]


def test_duplicate_yaml_keys_are_rejected_with_their_line(tmp_path: Path) -> None:
    text = edited("    type: DROP\n", "    type: DROP\n    type: MOVE\n")
    path = write(tmp_path, text)
    line = line_of(text, "type: MOVE", last=True)
    assert error_of(path) == f"{path}:{line}: tasks[2].type: duplicate key 'type'"


def test_yaml_syntax_error_gives_its_line(tmp_path: Path) -> None:
    path = write(tmp_path, "robots:\n  - {id: R1\ntasks: []\n")
    assert error_of(path).startswith(f"{path}:3: YAML syntax error:")


def test_empty_file_is_rejected(tmp_path: Path) -> None:
    path = write(tmp_path, "")
    assert error_of(path) == f"{path}: the file is empty"


def test_top_level_that_is_not_a_mapping_is_a_schema_violation(tmp_path: Path) -> None:
    path = write(tmp_path, "- 1\n- 2\n")
    assert error_of(path) == f"{path}: [1, 2] is not of type 'object'"


def test_missing_file_and_unknown_extension_are_mission_errors(tmp_path: Path) -> None:
    assert error_of(tmp_path / "absent.yaml") == (
        f"{tmp_path / 'absent.yaml'}: cannot read: No such file or directory"
    )
    path = write(tmp_path, VALID, "mission.txt")
    assert error_of(path) == f"{path}: unknown file extension (expected .yaml, .yml or .json)"
    with pytest.raises(ValueError, match=r"unknown mission file extension '\.txt'"):
        format_of(path)


def test_json_errors_name_the_file_field_path_and_line(tmp_path: Path) -> None:
    data = yaml.safe_load(edited("[H1, H2]", "[H1, H7]"))
    text = json.dumps(data, indent=2)
    path = write(tmp_path, text, "mission.json")
    line = line_of(text, '"H7"')
    assert error_of(path) == (
        f"{path}:{line}: tasks[3].deplist[1]: unknown task id 7 (known ids: 0, 1, 2, 3)"
    )


def test_tab_indented_json_gets_field_paths_and_lines(tmp_path: Path) -> None:
    text = '{\n\t"robots": [{"id": "R1", "speed": 1, "start": [0, 0]}],\n\t"tasks": [{"id": 0, '
    text += '"type": "A", "deplist": ["H4"]}]\n}\n'
    path = write(tmp_path, text, "tabs.json")
    assert error_of(path) == f"{path}:3: tasks[0].deplist[0]: unknown task id 4 (known ids: 0)"


def test_json_syntax_error_gives_its_line(tmp_path: Path) -> None:
    path = write(tmp_path, '{\n  "robots": [],\n  "tasks": [,]\n}\n', "mission.json")
    assert error_of(path) == f"{path}:3: JSON syntax error: Expecting value"


def test_json_duplicate_keys_and_non_finite_numbers_are_rejected(tmp_path: Path) -> None:
    robots = '"robots": [{"id": "R1", "speed": 1, "start": [0, NaN]}]'
    path = write(tmp_path, "{" + robots + ', "tasks": [], "tasks": []}', "mission.json")
    assert error_of(path) == f"{path}:1: tasks: duplicate key 'tasks'"
    path = write(tmp_path, "{" + robots + ', "tasks": []}', "mission.json")
    assert error_of(path) == (
        f"{path}:1: robots[0].start: a position is 2 finite numbers [x, y], got [0.0, nan]"
    )


def test_data_without_a_file_is_validated_with_field_paths_only() -> None:
    with pytest.raises(MissionError) as caught:
        mission_from_data({"robots": [{"id": "R1", "speed": -1, "start": [0, 0]}], "tasks": []})
    assert str(caught.value) == "robots[0].speed: -1 is less than or equal to the minimum of 0"


def test_published_schema_is_valid_draft_2020_12_with_a_description_on_every_field() -> None:
    schema = mission_schema()
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    Draft202012Validator.check_schema(schema)
    undocumented = [
        path
        for path, node in _subschemas(schema, "")
        if "description" not in node and set(node) != {"$ref"}  # a $ref shares its target's
    ]
    assert undocumented == []


def test_validate_reports_ok_with_task_and_robot_counts(capsys: pytest.CaptureFixture[str]) -> None:
    paths = [str(EXAMPLES / "box_mailing.yaml"), str(EXAMPLES / "mtrp_3x10.yaml")]
    assert main(["validate", *paths]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out == [f"{paths[0]}: ok (5 tasks, 3 robots)", f"{paths[1]}: ok (10 tasks, 3 robots)"]


def test_validate_exits_2_with_the_error_and_no_traceback(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = write(tmp_path, edited("[H1, H2]", "[H1, H7]"))
    good = str(EXAMPLES / "pickup_delivery.json")
    assert main(["validate", str(bad), good, str(tmp_path / "absent.json")]) == 2
    captured = capsys.readouterr()
    assert captured.out == f"{good}: ok (4 tasks, 2 robots)\n"
    assert f"{bad}:" in captured.err and "tasks[3].deplist[1]: unknown task id 7" in captured.err
    assert "absent.json: cannot read" in captured.err
    assert "Traceback" not in captured.err


def test_validate_needs_at_least_one_file(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as caught:
        main(["validate"])
    assert caught.value.code == 2
    assert "FILE" in capsys.readouterr().err


def _subschemas(node: Any, path: str) -> Iterator[tuple[str, dict[str, Any]]]:
    """Every property and definition schema of the mission schema, with its location."""
    if not isinstance(node, dict):
        return
    for name, child in node.get("properties", {}).items():
        yield f"{path}/properties/{name}", child
        yield from _subschemas(child, f"{path}/properties/{name}")
    for name, child in node.get("$defs", {}).items():
        yield f"{path}/$defs/{name}", child
        yield from _subschemas(child, f"{path}/$defs/{name}")
    for key in ("items", "anyOf"):
        children = node.get(key)
        for index, child in enumerate(children if isinstance(children, list) else [children]):
            if isinstance(child, dict):
                yield f"{path}/{key}/{index}", child
                yield from _subschemas(child, f"{path}/{key}/{index}")
