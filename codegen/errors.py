"""Errors found in the spec, each naming the file, the line and the TLA+ definition."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, order=True)
class Loc:
    """Where a value comes from: a spec file (as shown to the user), a line, a definition."""

    file: str
    line: int
    definition: str


@dataclass(frozen=True, order=True)
class SpecError:
    """One problem in the spec, printed as ``file:line: Definition: message``."""

    loc: Loc
    message: str

    def __str__(self) -> str:
        return f"{self.loc.file}:{self.loc.line}: {self.loc.definition}: {self.message}"


class SpecErrors(Exception):
    """The spec cannot be turned into code; ``errors`` lists every problem found."""

    def __init__(self, errors: list[SpecError]) -> None:
        self.errors = sorted(set(errors))
        super().__init__("\n".join(str(error) for error in self.errors))
