"""One TLC run of `make check`: a model of spec/manifest.json, possibly checked otherwise
(a reachability witness, a liveness property) or mutated (spec/README.md, "What make
check proves")."""

from __future__ import annotations

from dataclasses import dataclass

KINDS = ("sany", "model", "reach", "mutant", "live")
ROOT_COVERED = "MCDemircf.tla"  # coverage counts the actions and table rows of Demircf


class ManifestError(Exception):
    """The manifest (or a file it names) is not what the runner can use."""


@dataclass(frozen=True)
class TlcJob:
    """One TLC run: a model of the manifest, possibly checked otherwise or mutated."""

    kind: str  # "model", "reach", "mutant" or "live"
    name: str
    model: str
    cfg: str
    timeout: float
    root: str = "MCDemircf.tla"  # the module TLC checks (the model's, else checker.root_module)
    invariants: tuple[str, ...] | None = None  # None: the cfg's own
    constraint: str | None = None
    properties: tuple[str, ...] = ()  # live: the temporal properties to check
    edits: tuple[tuple[str, str, str], ...] = ()  # (file, find, replace)
    expect: str | None = None  # the property that must be violated
    pin_states: int | None = None
    pin_depth: int | None = None
    deep: bool = False  # run only with --deep (too slow for make check)
    unreduced: bool = False  # live: explore without the model's VIEW
