"""The TSPLIB reader: well-formed files, the thesis's instances, and clear errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from demircf.planning.tsplib import TsplibError, load_tsplib, parse_tsplib

SMALL = """NAME: small
COMMENT : four nodes
TYPE : TSP
DIMENSION : 4
EDGE_WEIGHT_TYPE : EUC_2D
NODE_COORD_SECTION
1 0 0
2\t3.5\t4
3 -1e1 2.25
4 7 8
EOF
"""


def write(tmp_path: Path, text: str, name: str = "bad.tsp") -> Path:
    """Write `text` to a file in tmp_path and return its path."""
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_a_well_formed_file_gives_its_name_comment_and_coordinates() -> None:
    instance = parse_tsplib(SMALL)
    assert (instance.name, instance.comment, instance.n) == ("small", "four nodes", 4)
    np.testing.assert_array_equal(instance.points, [[0, 0], [3.5, 4], [-10, 2.25], [7, 8]])


def test_the_name_defaults_to_the_file_stem(tmp_path: Path) -> None:
    path = write(tmp_path, SMALL.replace("NAME: small\n", ""), "stem.tsp")
    assert load_tsplib(path).name == "stem"


def test_a_file_without_eof_and_with_blank_lines_is_read() -> None:
    text = SMALL.replace("EOF\n", "\n\n").replace("TYPE : TSP", "\nTYPE : TSP")
    assert parse_tsplib(text).n == 4


def test_a_section_header_may_end_with_a_colon() -> None:
    assert parse_tsplib(SMALL.replace("NODE_COORD_SECTION", "NODE_COORD_SECTION :")).n == 4


def test_other_sections_are_skipped() -> None:
    text = SMALL.replace("EOF\n", "DISPLAY_DATA_SECTION\n1 0 0\n2 1 1\n3 2 2\n4 3 3\nEOF\n")
    assert parse_tsplib(text).n == 4


@pytest.mark.parametrize(
    ("text", "line", "problem"),
    [
        (SMALL.replace("DIMENSION : 4\n", ""), 5, "DIMENSION must be given before"),
        (SMALL.replace("DIMENSION : 4", "DIMENSION : four"), 4, "positive integer"),
        (SMALL.replace("DIMENSION : 4", "DIMENSION : 0"), 4, "positive integer"),
        (SMALL.replace("4 7 8\n", ""), 10, "has 3 nodes but DIMENSION is 4"),
        (SMALL.replace("EOF", "5 1 1\nEOF"), 11, "more coordinate records than DIMENSION"),
        (SMALL.replace("3 -1e1", "5 -1e1"), 9, "expected node id 3, found 5"),
        (SMALL.replace("3 -1e1", "x3 -1e1"), 9, "expected 'KEYWORD : value'"),
        (SMALL.replace("4 7 8", "4 7 eight"), 10, "not numbers"),
        (SMALL.replace("4 7 8", "4 7 nan"), 10, "not finite"),
        (SMALL.replace("4 7 8", "4 7 8 9"), 10, "found 4 fields"),
        (SMALL.replace("2\t3.5", "two\t3.5"), 8, "expected 'KEYWORD : value'"),
        (SMALL.replace("1 0 0", "1.0 0 0"), 7, "node id '1.0' is not an integer"),
        (SMALL.replace("TYPE : TSP", "TYPE : ATSP"), 3, "only 'TSP'"),
        (SMALL.replace("EDGE_WEIGHT_TYPE", "EDGE_WEIGHTS"), 5, "unknown keyword 'EDGE_WEIGHTS'"),
        (SMALL.replace("TYPE : TSP", "NAME : again"), 3, "NAME given twice (first on line 1)"),
        (SMALL.replace("COMMENT : four nodes", "just words"), 2, "expected 'KEYWORD : value'"),
        (SMALL.replace("EOF", "NODE_COORD_SECTION\nEOF"), 11, "second NODE_COORD_SECTION"),
        (
            SMALL.replace("TYPE : TSP", "NODE_COORD_TYPE : THREED_COORDS"),
            3,
            "only 'TWOD_COORDS'",
        ),
    ],
)
def test_a_malformed_file_names_the_file_line_and_problem(
    tmp_path: Path, text: str, line: int, problem: str
) -> None:
    path = write(tmp_path, text)
    with pytest.raises(TsplibError) as caught:
        load_tsplib(path)
    assert problem in caught.value.problem
    assert caught.value.line == line
    assert str(caught.value).startswith(f"{path}:{line}: ")


def test_a_file_without_coordinates_is_rejected() -> None:
    with pytest.raises(TsplibError, match="no NODE_COORD_SECTION"):
        parse_tsplib("NAME : x\nTYPE : TSP\nDIMENSION : 3\nEOF\n", source="x.tsp")


def test_the_error_is_a_value_error() -> None:
    assert issubclass(TsplibError, ValueError)


def test_a_missing_file_is_reported_as_unreadable(tmp_path: Path) -> None:
    with pytest.raises(TsplibError, match="cannot read the file"):
        load_tsplib(tmp_path / "absent.tsp")


def test_a_binary_file_is_reported_with_the_line_of_the_bad_byte(tmp_path: Path) -> None:
    path = tmp_path / "binary.tsp"
    path.write_bytes(b"NAME : x\nTYPE : TSP\n\xff\xfe\n")
    with pytest.raises(TsplibError, match="not a text file") as caught:
        load_tsplib(path)
    assert caught.value.line == 3


@pytest.mark.parametrize(
    ("name", "n", "first"),
    [
        ("att48", 48, (6734, 1453)),
        ("eil51", 51, (37, 52)),
        ("berlin52", 52, (565, 575)),
        ("eil101", 101, (41, 49)),
    ],
)
def test_the_thesis_instances_parse_with_node_one_first(
    tsplib_dir: Path, name: str, n: int, first: tuple[int, int]
) -> None:
    instance = load_tsplib(tsplib_dir / f"{name}.tsp")
    assert (instance.name, instance.n) == (name, n)
    assert tuple(instance.points[0]) == first
