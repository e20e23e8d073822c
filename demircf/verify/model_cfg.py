"""TLC model configurations (spec/models/*.cfg): parsed into sections, written back, and
turned into the cfg of one job of the manifest (its checks in place of the model's)."""

from __future__ import annotations

from demircf.verify.tlc_job import ManifestError, TlcJob

_KEYWORDS = {
    "CONSTANT": "CONSTANTS",
    "CONSTANTS": "CONSTANTS",
    "INIT": "INIT",
    "NEXT": "NEXT",
    "SPECIFICATION": "SPECIFICATION",
    "INVARIANT": "INVARIANTS",
    "INVARIANTS": "INVARIANTS",
    "PROPERTY": "PROPERTIES",
    "PROPERTIES": "PROPERTIES",
    "CONSTRAINT": "CONSTRAINTS",
    "CONSTRAINTS": "CONSTRAINTS",
    "ACTION_CONSTRAINT": "ACTION_CONSTRAINTS",
    "ACTION_CONSTRAINTS": "ACTION_CONSTRAINTS",
    "VIEW": "VIEW",
    "SYMMETRY": "SYMMETRY",
    "CHECK_DEADLOCK": "CHECK_DEADLOCK",
    "POSTCONDITION": "POSTCONDITION",
    "ALIAS": "ALIAS",
}


def parse_cfg(text: str) -> list[tuple[str, list[str]]]:
    """A TLC cfg as (section, entries) in file order, comments dropped: a CONSTANTS
    entry is one assignment line, any other entry one name."""
    sections: list[tuple[str, list[str]]] = []
    for number, raw in enumerate(text.splitlines(), 1):
        line = raw.split("\\*", 1)[0].strip()
        if not line:
            continue
        head, _, rest = line.partition(" ")
        if head in _KEYWORDS:
            sections.append((_KEYWORDS[head], []))
            line = rest.strip()
            if not line:
                continue
        if not sections:
            raise ManifestError(f"cfg line {number}: {line!r} comes before any section keyword")
        name, entries = sections[-1]
        entries.extend([line] if name == "CONSTANTS" else line.split())
    return sections


_LISTS = ("CONSTANTS", "INVARIANTS", "PROPERTIES", "CONSTRAINTS", "ACTION_CONSTRAINTS")


def render_cfg(sections: list[tuple[str, list[str]]]) -> str:
    """Write sections back as a cfg TLC reads."""
    out = []
    for name, entries in sections:
        if name in _LISTS:
            out.append(name)
            out.extend(f"    {e}" for e in entries)
        else:
            out.append(f"{name} {' '.join(entries)}")
    return "\n".join(out) + "\n"


def cfg_constants(sections: list[tuple[str, list[str]]]) -> dict[str, str]:
    """The CONSTANTS of a parsed cfg: name -> the rest of its line (`= 1`, `<- MC_x`)."""
    return {
        e.split()[0]: e[len(e.split()[0]) :].strip()
        for name, entries in sections
        if name == "CONSTANTS"
        for e in entries
    }


def cfg_entries(sections: list[tuple[str, list[str]]], section: str) -> set[str]:
    """The entries of every `section` of a parsed cfg."""
    return {e for name, entries in sections if name == section for e in entries}


# The views a liveness job explores under: ModelView is a bisimulation that keeps every
# predicate of Fairness and of the properties (spec/README.md, "Liveness on the
# quotient").  A symmetry does not (a2's A2View: each fairness condition names one robot
# and one task, tlaplus/tlaplus#59), so such a view is dropped.
LIVENESS_VIEWS = {"ModelView"}


def job_cfg(job: TlcJob, cfg_text: str) -> str:
    """The cfg of a job: its model's cfg with the job's checks in place of the model's."""
    sections = parse_cfg(cfg_text)
    if job.kind == "live":
        drop = {"INIT", "NEXT", "SPECIFICATION", "INVARIANTS", "PROPERTIES"}
        sections = [
            s
            for s in sections
            if s[0] not in drop
            and not (s[0] == "VIEW" and (job.unreduced or set(s[1]) - LIVENESS_VIEWS))
        ]
        sections.append(("SPECIFICATION", ["LivenessSpec"]))
        sections.append(("PROPERTIES", list(job.properties)))
    elif job.invariants is not None:
        sections = [s for s in sections if s[0] not in ("INVARIANTS", "PROPERTIES")]
        sections.append(("INVARIANTS", list(job.invariants)))
    if job.constraint:
        constraints = [s for s in sections if s[0] == "CONSTRAINTS"]
        if constraints:
            constraints[0][1].append(job.constraint)
        else:
            sections.append(("CONSTRAINTS", [job.constraint]))
    return render_cfg(sections)
