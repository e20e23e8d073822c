"""The layers of the code base, as the README's "Layout" section draws them.

Every import of every module is read with `ast` (those inside functions and under
`TYPE_CHECKING` too) and held against the stack: a layer imports only the layers it
stands on. Also: no import cycle, no private name imported from another module, no two
modules with one stem, no two public classes with one name.
"""

from __future__ import annotations

import ast
import graphlib
from collections import defaultdict
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("demircf", "sim", "bench", "codegen", "generated", "scripts")

_ROBOT = ("demircf.mission", "demircf.planning", "demircf.runtime", "generated")
LAYERS: Mapping[str, frozenset[str]] = {
    "generated": frozenset(),
    "codegen": frozenset(),
    "demircf.mission": frozenset({"generated"}),
    "demircf.planning": frozenset({"demircf.mission", "generated"}),
    "demircf.runtime": frozenset(_ROBOT),
    "demircf.harness": frozenset(_ROBOT),
    "demircf.transport": frozenset({*_ROBOT, "demircf.harness"}),
    "sim": frozenset({*_ROBOT, "demircf.harness", "demircf.transport"}),
    "demircf.verify": frozenset({*_ROBOT, "demircf.harness", "demircf.transport"}),
    "bench": frozenset({*_ROBOT, "demircf.harness", "demircf.transport", "demircf.verify", "sim"}),
    "scripts": frozenset({*_ROBOT, "demircf.harness", "demircf.transport", "demircf.verify"}),
    "demircf.cli": frozenset(
        {
            *_ROBOT,
            "demircf.harness",
            "demircf.transport",
            "demircf.verify",
            "sim",
            "bench",
            "codegen",
            "demircf",
        }
    ),
    "demircf": frozenset({"demircf.cli"}),
}
"""Each layer and the layers it may import (besides itself). `demircf` alone is the
package's own `__init__` and `__main__`; `sim` and `demircf.verify` stand side by side."""


@dataclass(frozen=True)
class Import:
    """One imported module (and the names taken from it) at a line of a module."""

    module: str
    names: tuple[str, ...]
    line: int


def module_name(path: Path) -> str:
    """The dotted name of the module at `path`, relative to the repository root."""
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def project_sources() -> dict[str, str]:
    """Every Python module of the project's packages (tests and the virtualenv excepted)."""
    return {
        module_name(p): p.read_text(encoding="utf-8")
        for package in PACKAGES
        for p in sorted((ROOT / package).rglob("*.py"))
    }


def imports_of(name: str, source: str, is_package: bool) -> list[Import]:
    """The imports of module `name`, relative ones resolved."""
    found: list[Import] = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found.extend(Import(a.name, (), node.lineno) for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            module = node.module or ""
            if node.level:
                base = name.split(".") if is_package else name.split(".")[:-1]
                base = base[: len(base) - node.level + 1]
                module = ".".join([*base, module] if module else base)
            found.append(Import(module, tuple(a.name for a in node.names), node.lineno))
    return found


def layer_of(module: str) -> str | None:
    """The layer `module` belongs to: the longest layer name that prefixes it."""
    matches = [lay for lay in LAYERS if module == lay or module.startswith(lay + ".")]
    return max(matches, key=len) if matches else None


def resolve(imp: Import, modules: Iterable[str]) -> list[str]:
    """The project modules an import names: the module, and any submodule taken from it."""
    known = set(modules)
    hits = [imp.module] if imp.module in known else []
    hits += [f"{imp.module}.{n}" for n in imp.names if f"{imp.module}.{n}" in known]
    return hits


def violations(sources: Mapping[str, str], packages: Iterable[str] = ()) -> list[str]:
    """Every breach of the stack, of privacy and of acyclicity, one line each."""
    pkgs = set(packages) | {m for m in sources if any(k.startswith(m + ".") for k in sources)}
    problems: list[str] = []
    graph: dict[str, set[str]] = defaultdict(set)
    for name, source in sources.items():
        own = layer_of(name)
        for imp in imports_of(name, source, name in pkgs):
            if imp.module == "__future__":
                continue
            for target in resolve(imp, sources):
                if target == name:
                    continue
                graph[name].add(target)
                theirs = layer_of(target)
                if theirs is not None and theirs != own and theirs not in LAYERS.get(own, ()):
                    problems.append(
                        f"{name}:{imp.line}: layer {own} imports {target} of layer {theirs}"
                    )
            private = [n for n in imp.names if n.startswith("_") and not n.startswith("__")]
            if private and imp.module in sources:
                problems.append(f"{name}:{imp.line}: imports private {private} of {imp.module}")
    try:
        graphlib.TopologicalSorter(graph).prepare()
    except graphlib.CycleError as err:
        problems.append(f"import cycle: {' -> '.join(err.args[1])}")
    return problems


def test_every_module_lies_in_a_layer() -> None:
    unplaced = [m for m in project_sources() if layer_of(m) is None]
    assert not unplaced, f"modules in no layer of LAYERS: {unplaced}"


def test_imports_run_down_the_stack_only() -> None:
    assert violations(project_sources()) == []


def test_a_seeded_upward_import_is_caught() -> None:
    sources = project_sources()
    seeded = dict(sources)
    seeded["demircf.runtime.agent"] += "\nfrom sim.world import World\n"
    assert any("layer demircf.runtime imports sim.world" in v for v in violations(seeded))


def test_a_seeded_sideways_import_is_caught() -> None:
    seeded = dict(project_sources())
    seeded["demircf.verify.tlc"] += "\nimport sim.world\n"
    assert any("layer demircf.verify imports sim.world" in v for v in violations(seeded))


def test_a_seeded_private_import_is_caught() -> None:
    seeded = dict(project_sources())
    seeded["sim.world"] += "\nfrom demircf.mission.files import _private\n"
    assert any("imports private ['_private']" in v for v in violations(seeded))


def test_a_seeded_cycle_is_caught() -> None:
    seeded = dict(project_sources())
    seeded["demircf.mission.model"] += "\nfrom demircf.mission import files\n"
    assert any(v.startswith("import cycle") for v in violations(seeded))


def test_no_two_modules_share_a_stem() -> None:
    stems: dict[str, list[str]] = defaultdict(list)
    for name in project_sources():
        stem = name.rsplit(".", 1)[-1]
        if stem not in {"__main__", *PACKAGES} and name not in LAYERS:
            stems[stem].append(name)  # a layer's package is named by the layer table
    assert {s: m for s, m in stems.items() if len(m) > 1} == {}


def test_no_two_public_classes_share_a_name() -> None:
    homes: dict[str, list[str]] = defaultdict(list)
    for name, source in project_sources().items():
        for node in ast.parse(source).body:
            if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
                homes[node.name].append(name)
    assert {c: m for c, m in homes.items() if len(m) > 1} == {}
