"""Documents read with the line of every field, so that each problem names its line.

The mission format (`demircf.mission.files`) and the scenario format (`sim.scenario`) both
report problems as ``FILE:LINE: FIELD.PATH: problem``: a YAML or JSON document is parsed
together with the line of every field and list item (`parse_yaml_with_lines`,
`parse_json_with_lines`), a problem's line is that of the innermost field of its path
whose line is known (`line_of`), and a JSON Schema error becomes a `Problem` at its path
(`schema_problem`).
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping
from dataclasses import replace
from typing import Any

import yaml
from jsonschema import ValidationError
from jsonschema.exceptions import best_match

from demircf.mission.model import FieldPath, MissionError, Problem

FieldLines = dict[FieldPath, int]
"""The line (1-based) of each field and list item of a document, by its path."""

# Validators whose jsonschema message says what is wrong but not what is expected; the
# failing sub-schema's description is added to their message.
_EXPLAINED = frozenset({"pattern", "minItems", "maxItems", "anyOf", "type"})

MAX_NODES = 1_000_000
"""The most values a document may expand to (YAML aliases included)."""

MAX_DEPTH = 64
"""The deepest nesting of lists and mappings a document may have."""


class _Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # type: ignore[misc]
    """PyYAML's safe loader (on libyaml when PyYAML has it), reading exponent floats
    without a dot (``1e12``, ``5e-2``) as numbers as YAML 1.2 and JSON do, not as
    strings as YAML 1.1 does."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


class _TooBig(Exception):
    """The document is too large or too deep to read."""


def parse_yaml_with_lines(text: str, source: str) -> tuple[Any, FieldLines]:
    """Parse YAML keeping the line of every field; duplicate keys are errors, and so is
    a document expanding to more than `MAX_NODES` values or nesting deeper than
    `MAX_DEPTH` (an alias bomb, a runaway generator)."""
    loader = _Loader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            raise MissionError([Problem((), "the file is empty")], source)
        lines: FieldLines = {}
        try:
            duplicates = _walk(node, (), lines, [0])
        except _TooBig as error:
            raise MissionError([Problem((), str(error))], source) from None
        if duplicates:
            raise MissionError(duplicates, source)
        return loader.construct_document(node), lines
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        problem = Problem((), f"YAML syntax error: {error.problem or error.context}")
        raise MissionError(
            [replace(problem, line=mark.line + 1 if mark else None)], source
        ) from None
    except yaml.YAMLError as error:
        raise MissionError([Problem((), f"YAML error: {error}")], source) from None
    except RecursionError:
        message = f"the document nests deeper than {MAX_DEPTH} levels, or its aliases recurse"
        raise MissionError([Problem((), message)], source) from None
    finally:
        loader.dispose()


def parse_json_with_lines(text: str, source: str) -> tuple[Any, FieldLines]:
    """Parse JSON; lines of fields come from reading the same text as YAML when it can."""
    repeated: list[str] = []

    def pairs(items: list[tuple[str, Any]]) -> dict[str, Any]:
        keys = [key for key, _ in items]
        repeated.extend(key for index, key in enumerate(keys) if key in keys[:index])
        return dict(items)

    try:
        data = json.loads(text, object_pairs_hook=pairs)
    except json.JSONDecodeError as error:
        problem = Problem((), f"JSON syntax error: {error.msg}", error.lineno)
        raise MissionError([problem], source) from None
    except RecursionError:
        message = f"the document nests deeper than {MAX_DEPTH} levels"
        raise MissionError([Problem((), message)], source) from None
    lines: FieldLines = {}
    duplicates: list[Problem] = []
    try:
        duplicates = _walk(yaml.compose(text, Loader=_Loader), (), lines, [0])
    except (yaml.YAMLError, RecursionError, _TooBig):
        lines.clear()
    if repeated:
        raise MissionError(
            duplicates or [Problem((), f"duplicate key {key!r}") for key in repeated], source
        )
    return data, lines


def _walk(
    node: yaml.Node | None, path: FieldPath, lines: FieldLines, count: list[int]
) -> list[Problem]:
    """Record the line of every field and item under `node`; return its duplicate keys.
    `count` counts the values seen; `_TooBig` when there are too many or too deep."""
    count[0] += 1
    if count[0] > MAX_NODES:
        raise _TooBig(f"the document expands to more than {MAX_NODES} values (YAML aliases?)")
    if len(path) > MAX_DEPTH:
        raise _TooBig(f"the document nests deeper than {MAX_DEPTH} levels")
    duplicates: list[Problem] = []
    if isinstance(node, yaml.MappingNode):
        seen: set[str] = set()
        for key_node, value_node in node.value:
            key = str(key_node.value)
            line = key_node.start_mark.line + 1
            if key in seen and key_node.tag != "tag:yaml.org,2002:merge":
                duplicates.append(Problem((*path, key), f"duplicate key {key!r}", line))
            seen.add(key)
            lines.setdefault((*path, key), line)
            duplicates += _walk(value_node, (*path, key), lines, count)
    elif isinstance(node, yaml.SequenceNode):
        for index, item in enumerate(node.value):
            lines.setdefault((*path, index), item.start_mark.line + 1)
            duplicates += _walk(item, (*path, index), lines, count)
    return duplicates


def line_of(path: FieldPath, lines: Mapping[FieldPath, int]) -> int | None:
    """The line of the innermost field on `path` whose line is known."""
    for length in range(len(path), 0, -1):
        if path[:length] in lines:
            return lines[path[:length]]
    return None


def schema_problem(error: ValidationError) -> Problem:
    """Turn a jsonschema error into a problem, preferring the branch that nearly matched."""
    if error.validator == "anyOf" and error.context:
        near = [branch for branch in error.context if branch.validator != "type"]
        if near:
            return schema_problem(best_match(near))
    message = error.message
    explain = error.validator in _EXPLAINED and error.absolute_path
    if explain and isinstance(error.schema, dict):
        description = error.schema.get("description")
        if description:
            message = f"{message}; expected: {description}"
    return Problem(tuple(error.absolute_path), message)
