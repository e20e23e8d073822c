"""Reader for TSPLIB `.tsp` files with a NODE_COORD_SECTION (Reinelt 1991; thesis App. B).

Only what the thesis's Table 5.1 needs: symmetric TSP instances given by 2-D node
coordinates. Node 1 must come first and the nodes must be numbered 1..DIMENSION in file
order, so that "node 1" and "the first node of the file" (the robot's start, App. B) are
the same node. The EDGE_WEIGHT_TYPE is read but not applied: the thesis measures plain
Euclidean distances between the coordinates, whatever the file says.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

_SPECIFICATION_KEYS = frozenset(
    {
        "NAME",
        "TYPE",
        "COMMENT",
        "DIMENSION",
        "CAPACITY",
        "EDGE_WEIGHT_TYPE",
        "EDGE_WEIGHT_FORMAT",
        "EDGE_DATA_FORMAT",
        "NODE_COORD_TYPE",
        "DISPLAY_DATA_TYPE",
    }
)
_COORD_SECTION = "NODE_COORD_SECTION"


class TsplibError(ValueError):
    """A TSPLIB file that cannot be read, with the file, the line (if any) and the problem."""

    def __init__(self, source: str, line: int | None, problem: str) -> None:
        self.source = source
        self.line = line
        self.problem = problem
        where = source if line is None else f"{source}:{line}"
        super().__init__(f"{where}: {problem}")


@dataclass(frozen=True, eq=False)
class TsplibInstance:
    """A TSP instance: its name, comment and node coordinates (row k is node k + 1)."""

    name: str
    comment: str
    points: NDArray[np.float64]

    @property
    def n(self) -> int:
        """Number of nodes."""
        return len(self.points)


def load_tsplib(path: str | Path) -> TsplibInstance:
    """Read and parse a TSPLIB file; every failure is a TsplibError naming the file."""
    file = Path(path)
    try:
        raw = file.read_bytes()
    except OSError as err:
        raise TsplibError(str(file), None, f"cannot read the file: {err.strerror}") from err
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        line = raw[: err.start].count(b"\n") + 1
        raise TsplibError(str(file), line, "not a text file (invalid UTF-8)") from err
    return parse_tsplib(text, source=str(file), default_name=file.stem)


def parse_tsplib(text: str, source: str = "<string>", default_name: str = "") -> TsplibInstance:
    """Parse the text of a TSPLIB file; `source` names it in error messages."""
    header: dict[str, tuple[str, int]] = {}
    coords: list[tuple[float, float]] = []
    coord_line = 0
    dimension = 0
    section = ""
    last_line = 0
    for number, raw_line in enumerate(text.splitlines(), start=1):
        last_line = number
        line = raw_line.strip()
        if not line:
            continue
        if line == "EOF":
            break
        if _starts_keyword(line):
            section = _read_keyword(line, number, source, header)
            if section == _COORD_SECTION:
                if coord_line:
                    raise TsplibError(
                        source, number, f"second {_COORD_SECTION} (first on line {coord_line})"
                    )
                coord_line = number
                dimension = _dimension(header, source, number)
        elif section == _COORD_SECTION:
            if len(coords) == dimension:
                raise TsplibError(
                    source, number, f"more coordinate records than DIMENSION = {dimension}"
                )
            coords.append(_read_node(line, len(coords) + 1, number, source))
        elif not section:
            raise TsplibError(source, number, f"expected 'KEYWORD : value', found {line!r}")
    if not coord_line:
        raise TsplibError(source, None, f"no {_COORD_SECTION}")
    if len(coords) != dimension:
        raise TsplibError(
            source,
            last_line,
            f"{_COORD_SECTION} has {len(coords)} nodes but DIMENSION is {dimension}",
        )
    return TsplibInstance(
        name=header.get("NAME", (default_name, 0))[0] or default_name,
        comment=header.get("COMMENT", ("", 0))[0],
        points=np.array(coords, dtype=np.float64),
    )


def _starts_keyword(line: str) -> bool:
    """True for a specification line or a section header (both start with a letter)."""
    return line[0].isalpha()


def _read_keyword(line: str, number: int, source: str, header: dict[str, tuple[str, int]]) -> str:
    """Return the name of a section header; record a `KEY : value` line and return ""."""
    key, colon, value = line.partition(":")
    key, value = key.strip(), value.strip()
    if key.endswith("_SECTION") and " " not in key and not value:
        return key
    if not colon:
        raise TsplibError(source, number, f"expected 'KEYWORD : value', found {line!r}")
    if key not in _SPECIFICATION_KEYS:
        raise TsplibError(source, number, f"unknown keyword {key!r}")
    if key in header:
        raise TsplibError(source, number, f"{key} given twice (first on line {header[key][1]})")
    if key == "TYPE" and value != "TSP":
        raise TsplibError(source, number, f"TYPE is {value!r}; only 'TSP' instances are supported")
    if key == "NODE_COORD_TYPE" and value != "TWOD_COORDS":
        raise TsplibError(
            source, number, f"NODE_COORD_TYPE is {value!r}; only 'TWOD_COORDS' is supported"
        )
    header[key] = (value, number)
    return ""


def _dimension(header: dict[str, tuple[str, int]], source: str, section_line: int) -> int:
    """The positive integer DIMENSION, which must be given before the coordinates."""
    if "DIMENSION" not in header:
        raise TsplibError(source, section_line, f"DIMENSION must be given before {_COORD_SECTION}")
    value, number = header["DIMENSION"]
    try:
        dimension = int(value)
    except ValueError:
        dimension = 0
    if dimension < 1:
        raise TsplibError(source, number, f"DIMENSION must be a positive integer, got {value!r}")
    return dimension


def _read_node(line: str, expected_id: int, number: int, source: str) -> tuple[float, float]:
    """Parse one `id x y` coordinate record, checking the id and the numbers."""
    fields = line.split()
    if len(fields) != 3:
        raise TsplibError(
            source, number, f"expected 'id x y', found {len(fields)} fields in {line!r}"
        )
    try:
        node_id = int(fields[0])
    except ValueError:
        raise TsplibError(source, number, f"node id {fields[0]!r} is not an integer") from None
    if node_id != expected_id:
        raise TsplibError(source, number, f"expected node id {expected_id}, found {node_id}")
    try:
        x, y = float(fields[1]), float(fields[2])
    except ValueError:
        raise TsplibError(
            source, number, f"coordinates of node {node_id} are not numbers: {line!r}"
        ) from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise TsplibError(source, number, f"coordinates of node {node_id} are not finite")
    return x, y
