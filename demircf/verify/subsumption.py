"""Models within a larger budget (spec/README.md, "Models within a larger budget"): a
model `subsumed_by` another explores a subset of that one's behaviours, which the runner
checks when it reads the manifest."""

from __future__ import annotations

import re
from pathlib import Path

from demircf.verify.model_cfg import cfg_constants, cfg_entries, parse_cfg
from demircf.verify.tlc_job import ManifestError
from demircf.verify.tracecheck import SPEC_DIR

# A fault budget read as a conjunct `/\ faults.k < Max` (a guard), as the choice of
# keeping a delivered copy (`IF faults.k < Max THEN BOOLEAN ELSE {FALSE}`), or as the
# range `0..Max` of the type invariant: a larger budget only allows more.
_BUDGET_READ = (
    r"/\\ faults\.\w+ < {name}\b"
    r"|IF faults\.\w+ < {name} THEN BOOLEAN ELSE \{{FALSE\}}"
    r"|\.\.{name}\b"
)


def tla_code(text: str) -> str:
    """A module's text with its comments blanked (line numbers kept)."""
    text = re.sub(r"\(\*.*?\*\)", lambda c: re.sub(r"[^\n]", " ", c.group()), text, flags=re.S)
    return "\n".join(line.split("\\*", 1)[0] for line in text.splitlines())


def budget_misreads(name: str, spec_dir: Path = SPEC_DIR) -> list[str]:
    """Where a module of spec/ reads the constant `name` other than as a fault budget
    (_BUDGET_READ), outside its declaration (or its definition as a literal default) and
    an ASSUME that it is a natural number;
    each as file:line: code.  A unit is a line at column 0 and the indented lines under
    it.  The check is textual: a negation around a whole guard would pass it."""
    found = []
    budget_read = re.compile(_BUDGET_READ.format(name=name))
    for module in sorted(spec_dir.glob("*.tla")):
        units: list[list[tuple[int, str]]] = []
        for number, code in enumerate(tla_code(module.read_text()).splitlines(), 1):
            if code.strip() and (not code[0].isspace() or not units):
                units.append([])
            if units:
                units[-1].append((number, code))
        for unit in units:
            text = " ".join(code for _, code in unit)
            # declared as a constant, or defined as a literal default (`MaxLinkChanges`,
            # which a model with limited range overrides in its cfg)
            declared = re.match(r"CONSTANTS?\b", text) or re.fullmatch(
                rf"{name} == \d+", text.strip()
            )
            if declared or (text.startswith("ASSUME") and "\\subseteq Nat" in text):
                continue
            found += [
                f"spec/{module.name}:{number}: {code.strip()}"
                for number, code in unit
                if re.search(rf"\b{name}\b", budget_read.sub("", code))
            ]
    return found


def check_subsumed(small: dict, models: dict[str, dict], spec_dir: Path = SPEC_DIR) -> None:
    """A model marked `subsumed_by` another explores a subset of that one's behaviours:
    the same cfg and constraint but for fault budgets no larger than the other's, each
    read only as a budget (spec/README.md, "Models within a larger budget"); it is deep,
    and the larger model is not.  Raise ManifestError saying what breaks this."""
    where = f"manifest: models/{small['name']}: subsumed_by"
    big = models.get(small["subsumed_by"])
    if big is None:
        raise ManifestError(f"{where}: unknown model {small['subsumed_by']!r}")
    if not small.get("deep") or big.get("deep") or "subsumed_by" in big:
        raise ManifestError(
            f"{where}: a subsumed model must be deep, and {big['name']!r} neither deep nor subsumed"
        )
    if small.get("constraint") != big.get("constraint") or small.get("module") != big.get("module"):
        raise ManifestError(f"{where}: {big['name']!r} has another constraint or module")
    s, b = (parse_cfg((spec_dir / m["cfg"]).read_text()) for m in (small, big))
    cs, cb = cfg_constants(s), cfg_constants(b)
    checks = ("INVARIANTS", "PROPERTIES")
    if [x for x in s if x[0] not in ("CONSTANTS", *checks)] != [
        x for x in b if x[0] not in ("CONSTANTS", *checks)
    ] or any(not cfg_entries(s, c) <= cfg_entries(b, c) for c in checks):
        raise ManifestError(
            f"{where}: spec/{big['cfg']} is not the same model checking at least as much "
            "(a section differs, or it leaves out an invariant or property)"
        )
    for const in sorted(set(cs) | set(cb)):
        if cs.get(const) == cb.get(const):
            continue
        here, there = (re.fullmatch(r"= (\d+)", c.get(const, "")) for c in (cs, cb))
        if not (here and there and int(here[1]) <= int(there[1])):
            raise ManifestError(
                f"{where}: {const} is {cs.get(const, 'unset')!r} here and "
                f"{cb.get(const, 'unset')!r} in {big['name']!r}: only fault budgets may "
                "differ, each no larger here"
            )
        misreads = budget_misreads(const, spec_dir)
        if misreads:
            raise ManifestError(f"{where}: {const} is not only a fault budget: {misreads[0]}")
