#!/usr/bin/env python3
"""Model-check the DEMiR-CF spec with TLC: every job of spec/manifest.json.

SANY parses every module of spec/ first.  Then each job runs TLC on a scratch copy of
spec/*.tla and its model's cfg, with the job's edits, invariants, constraint and
properties applied to the copy, and is judged:

  model    exhaustive (0 states left on the queue) within its time limit, no violation,
           and distinct states and depth equal to the manifest's pins (if pinned);
  reach    its Never* invariant is violated (the goal state is reachable);
  mutant   the mutated spec violates exactly the property the manifest names;
  live     SPECIFICATION LivenessSpec with the job's PROPERTIES, on the quotient VIEW
           ModelView unless the job is `unreduced` (no other VIEW), is exhaustive and
           holds (a liveness mutant: violates its one property).

Model jobs also collect TLC's action coverage and the rows of TaskTransitions they
take (demircf/tlc_coverage.py); a full run fails when an action or a row is never
reached in any model but the deep ones unless the manifest's `coverage` lists it with a
reason.

Jobs the manifest marks `deep` (models and liveness checks too large for make check on a
2-core machine, and models `subsumed_by` a larger-budget model that make check runs,
which check_subsumed verifies) run only with --deep (make check-deep) or when named with
--job.
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import sys
import tempfile
import time
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import jsonschema
from tqdm import tqdm

from demircf.tlc import TlcResult, TlcSetupError, check_java, find_jar, run_sany, run_tlc
from demircf.tlc_coverage import Coverage, CoverageSetupError, instrument, list_actions
from demircf.tracecheck import copy_spec

ROOT = Path(__file__).resolve().parents[1]
SPEC_DIR = ROOT / "spec"
SCHEMA = ROOT / "demircf" / "schemas" / "manifest.schema.json"
KINDS = ("sany", "model", "reach", "mutant", "live")
ROOT_COVERED = "MCDemircf.tla"  # coverage counts the actions and table rows of Demircf


class ManifestError(Exception):
    """The manifest (or a file it names) is not what the runner can use."""


@dataclass(frozen=True)
class Job:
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


@dataclass
class Outcome:
    """What a run found, and whether that is what the manifest expects."""

    kind: str
    name: str
    ok: bool
    verdict: str
    status: str
    violated: str | None
    distinct: int
    depth: int
    left: int
    seconds: float
    details: list[str] = field(default_factory=list)


# ---------------------------------------------------------------- the manifest


def load_manifest(path: Path) -> dict:
    """Read the manifest and check it against its schema (errors name the field)."""
    try:
        manifest = json.loads(path.read_text())
    except OSError as exc:
        raise ManifestError(f"{path}: cannot read: {exc.strerror}") from None
    except json.JSONDecodeError as exc:
        raise ManifestError(f"{path}:{exc.lineno}: not JSON: {exc.msg}") from None
    schema = json.loads(SCHEMA.read_text())
    errors = sorted(
        jsonschema.Draft202012Validator(schema).iter_errors(manifest), key=lambda e: e.path
    )
    if errors:
        where = "/".join(str(p) for p in errors[0].absolute_path) or "(top level)"
        raise ManifestError(f"{path}: {where}: {errors[0].message}")
    return manifest


def load_jobs(manifest: dict, spec_dir: Path = SPEC_DIR) -> list[Job]:
    """Turn the manifest into TLC runs, checking that what they name exists."""
    default = float(manifest["checker"]["timeout_s"])
    models = {m["name"]: m for m in manifest["models"]}
    if len(models) != len(manifest["models"]):
        raise ManifestError("manifest: two models share a name")

    def model_of(entry: dict, where: str) -> dict:
        if entry["model"] not in models:
            raise ManifestError(f"manifest: {where}: unknown model {entry['model']!r}")
        return models[entry["model"]]

    def timeout(entry: dict, model: dict) -> float:
        return float(entry.get("timeout_s", model.get("timeout_s", default)))

    def edits(entry: dict) -> tuple[tuple[str, str, str], ...]:
        return tuple((e["file"], e["find"], e["replace"]) for e in entry.get("edits", []))

    jobs: list[Job] = []
    for m in manifest["models"]:
        if not (spec_dir / m["cfg"]).is_file():
            raise ManifestError(f"manifest: models/{m['name']}: no file spec/{m['cfg']}")
        jobs.append(
            Job(
                "model",
                m["name"],
                m["name"],
                m["cfg"],
                timeout(m, m),
                constraint=m.get("constraint"),
                pin_states=m.get("distinct_states"),
                pin_depth=m.get("depth"),
                deep=m.get("deep", False),
            )
        )
    for i, r in enumerate(manifest.get("reachability", [])):
        m = model_of(r, f"reachability/{i}")
        jobs.append(
            Job(
                "reach",
                f"{r['model']}:{r['invariant']}",
                m["name"],
                m["cfg"],
                timeout(r, m),
                invariants=(r["invariant"],),
                constraint=r.get("constraint"),
                expect=r["invariant"],
                deep=r.get("deep", False),
            )
        )
    for i, mu in enumerate(manifest.get("mutants", [])):
        m = model_of(mu, f"mutants/{i}")
        jobs.append(
            Job(
                "mutant",
                mu["name"],
                m["name"],
                m["cfg"],
                timeout(mu, m),
                constraint=mu.get("constraint"),
                edits=edits(mu),
                expect=mu["violates"],
                deep=mu.get("deep", False),
            )
        )
    for i, lv in enumerate(manifest.get("liveness", [])):
        m = model_of(lv, f"liveness/{i}")
        props = tuple(lv["properties"])
        if "violates" in lv:
            if lv["violates"] not in props:
                raise ManifestError(
                    f"manifest: liveness/{i} ({lv['name']}): violates {lv['violates']!r} "
                    "is not one of its properties"
                )
            # TLC does not name the temporal property it refutes: check that one alone.
            props = (lv["violates"],)
        jobs.append(
            Job(
                "live",
                lv["name"],
                m["name"],
                m["cfg"],
                float(lv.get("timeout_s", default)),
                invariants=(),
                properties=props,
                edits=edits(lv),
                expect=lv.get("violates"),
                pin_states=lv.get("distinct_states"),
                deep=lv.get("deep", False),
                unreduced=lv.get("unreduced", False),
            )
        )
    for m in manifest["models"]:
        if "subsumed_by" in m:
            check_subsumed(m, models, spec_dir)
    names = [(j.kind, j.name) for j in jobs]
    if len(set(names)) != len(names):
        raise ManifestError("manifest: two jobs of one kind share a name")
    root = manifest["checker"]["root_module"]
    if not (spec_dir / root).is_file():
        raise ManifestError(f"manifest: checker/root_module: no file spec/{root}")
    for m in manifest["models"]:
        if "module" in m and not (spec_dir / m["module"]).is_file():
            raise ManifestError(f"manifest: models/{m['name']}: no file spec/{m['module']}")
    return [replace(j, root=models[j.model].get("module", root)) for j in jobs]


# ---------------------------------------------------------------- subsumed models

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
    (_BUDGET_READ), outside its declaration and an ASSUME that it is a natural number;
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
            declared = re.match(r"CONSTANTS?\b", text)
            if declared or (text.startswith("ASSUME") and "\\subseteq Nat" in text):
                continue
            found += [
                f"spec/{module.name}:{number}: {code.strip()}"
                for number, code in unit
                if re.search(rf"\b{name}\b", budget_read.sub("", code))
            ]
    return found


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


# ---------------------------------------------------------------- preparing a run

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


# The views a liveness job explores under: ModelView is a bisimulation that keeps every
# predicate of Fairness and of the properties (spec/README.md, "Liveness on the
# quotient").  A symmetry does not (a2's A2View: each fairness condition names one robot
# and one task, tlaplus/tlaplus#59), so such a view is dropped.
LIVENESS_VIEWS = {"ModelView"}


def job_cfg(job: Job, cfg_text: str) -> str:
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


def apply_edits(job: Job, workdir: Path) -> None:
    """Apply a mutant's edits to the copy; each `find` must occur exactly once."""
    for file, find, new in job.edits:
        target = workdir / file
        if not target.is_file():
            raise ManifestError(f"{job.kind} {job.name}: edit of unknown file spec/{file}")
        text = target.read_text()
        count = text.count(find)
        if count != 1:
            raise ManifestError(
                f"{job.kind} {job.name}: its `find` text occurs {count} times in "
                f"spec/{file} (it must occur once): {find[:60]!r}"
            )
        target.write_text(text.replace(find, new))


def prepare(
    job: Job, workdir: Path, spec_dir: Path = SPEC_DIR, actions: set[str] | None = None
) -> Path:
    """Copy spec/*.tla into workdir, apply the job to the copy (and the coverage marks
    of ``actions``, when given), write its cfg; return it."""
    for f in spec_dir.glob("*.tla"):
        shutil.copy(f, workdir / f.name)
    apply_edits(job, workdir)
    if actions is not None:
        instrument(workdir, actions)
    cfg = workdir / "job.cfg"
    cfg.write_text(job_cfg(job, (spec_dir / job.cfg).read_text()))
    return cfg


# ---------------------------------------------------------------- judging a run


def judge(job: Job, res: TlcResult) -> tuple[bool, str]:
    """Whether a run found what the manifest expects, and a short verdict."""
    violated = res.violated
    if violated == "temporal" and len(job.properties) == 1:
        violated = job.properties[0]
    if res.status == "error":
        return False, "TLC failed: " + (res.error_lines(1) or ["no report"])[0]
    if res.status == "timeout":
        queue = f"{res.left:,} states left on queue" if res.left >= 0 else "no report"
        what = "a violation" if job.expect else "exhaustive search"
        return False, f"stopped by the time limit ({job.timeout:g} s) before {what}: {queue}"
    if res.status == "violation":
        if job.expect is None:
            shown = violated if violated != "temporal" else " or ".join(job.properties)
            return False, f"violates {shown}"
        if violated == job.expect:
            return True, f"violates {violated}, as expected"
        return False, f"violates {violated}, expected a violation of {job.expect}"
    if job.expect is not None:
        if job.kind == "reach":
            return False, f"{job.expect} holds on every state: the goal is unreachable"
        return False, f"survived: exhaustive, and {job.expect} holds"
    changed = []
    if job.pin_states is not None and res.distinct != job.pin_states:
        changed.append(f"pinned {job.pin_states:,}, now {res.distinct:,} distinct states")
    if job.pin_depth is not None and res.depth != job.pin_depth:
        changed.append(f"pinned depth {job.pin_depth}, now {res.depth}")
    if changed:
        return False, "state space changed: " + "; ".join(changed)
    return True, "exhaustive, holds" + ("" if job.pin_states is not None else " (no pin)")


def failure_details(res: TlcResult) -> list[str]:
    """What to show under a failed job: the error, and for a counterexample its last
    two states (the whole trace is in the --traces file)."""
    lines = res.output.splitlines()
    states = [i for i, x in enumerate(lines) if x.startswith("State ")]
    if res.status != "violation" or not states:
        return res.error_lines(12)
    ends = [i for i, x in enumerate(lines) if _STATS_LINE in x and i > states[-1]]
    tail = lines[states[max(0, len(states) - 2)] : ends[0] if ends else None]
    return [*res.error_lines(1), f"... the trace has {len(states)} states; the last:", *tail]


_STATS_LINE = "distinct states found"

# A liveness proof checks once, on the whole graph: TLC's periodic checks on the growing
# graph cost more than the final one.
LIVENESS_PROOF = ("-lncheck", "final")
# A liveness mutant keeps the periodic checks, so that its violation is found before the
# whole graph is built, and has them every 2 s instead of TLC's 60 (progressInterval:
# the period of TLC's progress reports and checks; TLC spends at most a fifth of its time
# on them): no_sync_timeout took 66 s, and is found in 6.
LIVENESS_HUNT = {"tlc2.TLC.progressInterval": "2"}


def tlc_options(job: Job) -> tuple[tuple[str, ...], dict[str, str] | None]:
    """TLC's options and Java system properties for a job: a liveness proof checks once,
    at the end; a liveness mutant checks every 2 s."""
    if job.kind != "live":
        return (), None
    return ((), LIVENESS_HUNT) if job.expect else (LIVENESS_PROOF, None)


def run_job(job: Job, workers: str, actions: set[str] | None) -> tuple[Outcome, TlcResult | None]:
    """Prepare and run one job in a scratch folder (model jobs record the coverage of
    ``actions`` and of the task table, when given); judge it."""
    try:
        with tempfile.TemporaryDirectory(prefix="demircf-tlc-") as tmp:
            work = Path(tmp)
            covered = job.kind == "model" and job.root == ROOT_COVERED
            cfg = prepare(job, work, actions=actions if covered else None)
            extra, properties = tlc_options(job)
            res = run_tlc(
                work / job.root,
                cfg,
                workers=workers,
                timeout=job.timeout,
                extra=extra,
                properties=properties,
            )
    except (ManifestError, CoverageSetupError, TlcSetupError) as exc:
        return Outcome(job.kind, job.name, False, str(exc), "error", None, 0, 0, -1, 0.0), None
    ok, verdict = judge(job, res)
    details = [] if ok or res.status == "ok" else failure_details(res)
    out = Outcome(
        job.kind,
        job.name,
        ok,
        verdict,
        res.status,
        res.violated,
        res.distinct,
        res.depth,
        res.left,
        round(res.seconds, 1),
        details,
    )
    return out, res


def run_sany_all(spec_dir: Path = SPEC_DIR) -> list[Outcome]:
    """SANY on every module of spec/, each as its own root, in a scratch copy that also
    holds the module the trace spec derives from Demircf (`demircf.tracecheck`)."""
    outcomes = []
    with tempfile.TemporaryDirectory(prefix="demircf-sany-") as tmp:
        copy_spec(Path(tmp), spec_dir)
        errors_of = {m.name: run_sany(Path(tmp) / m.name) for m in sorted(spec_dir.glob("*.tla"))}
    for module in sorted(spec_dir.glob("*.tla")):
        errors = errors_of[module.name]
        verdict = "parses" if not errors else errors[0]
        outcomes.append(
            Outcome(
                "sany",
                module.name,
                not errors,
                verdict,
                "error" if errors else "ok",
                None,
                0,
                0,
                0,
                0.0,
                errors,
            )
        )
    return outcomes


# ---------------------------------------------------------------- the command


def line(o: Outcome) -> str:
    """The one-line report of a job."""
    mark = "ok  " if o.ok else "FAIL"
    if o.kind == "sany":
        return f"{mark} sany   {o.name:40} {o.verdict}"
    return (
        f"{mark} {o.kind:6} {o.name:40} {o.distinct:>10,} states depth {o.depth:3d} "
        f"{o.seconds:7.1f}s  {o.verdict}"
    )


def update_pins(path: Path, manifest: dict, results: dict[tuple[str, str], TlcResult]) -> int:
    """Rewrite the pins of the models (distinct_states, depth) and liveness jobs
    (distinct_states) that ran exhaustively and held; return how many changed."""
    changed = 0
    for kind, entries, keys in (
        ("model", manifest["models"], ("distinct_states", "depth")),
        ("live", manifest.get("liveness", []), ("distinct_states",)),
    ):
        for entry in entries:
            res = results.get((kind, entry["name"]))
            if res is None or not res.exhaustive or "violates" in entry:
                continue
            new = {"distinct_states": res.distinct, "depth": res.depth}
            if any(entry.get(k) != new[k] for k in keys):
                entry.update({k: new[k] for k in keys})
                changed += 1
    if changed:
        path.write_text(json.dumps(manifest, indent=2) + "\n")
    return changed


def select_jobs(
    jobs: list[Job], kinds: set[str], names: list[str], exact: list[str], deep: bool
) -> list[Job]:
    """The jobs of `kinds` whose name contains one of `names` or is one of `exact` (all
    when both are empty); deep jobs only with `deep` or when named exactly."""
    return [
        j
        for j in jobs
        if j.kind in kinds
        and (deep or not j.deep or j.name in exact)
        and (not names or any(n in j.name for n in names))
        and (not exact or j.name in exact)
    ]


def main(argv: list[str] | None = None) -> int:
    """Run SANY and the manifest's jobs, print one line per job, exit 1 on a failure."""
    parser = argparse.ArgumentParser(
        description=(__doc__ or "").split("\n\n")[0],
        epilog="Kinds: " + ", ".join(KINDS) + ".  TLC is found through TLA2TOOLS_JAR.",
    )
    parser.add_argument(
        "--manifest", type=Path, default=SPEC_DIR / "manifest.json", help="the job manifest"
    )
    parser.add_argument(
        "--only", action="append", choices=KINDS, help="run only this kind (repeatable)"
    )
    parser.add_argument(
        "--name", action="append", help="run only jobs whose name contains this text (repeatable)"
    )
    parser.add_argument(
        "--job", action="append", help="run only the job of exactly this name (repeatable)"
    )
    parser.add_argument(
        "--deep",
        action="store_true",
        help="also run the jobs the manifest marks deep (too slow for make check)",
    )
    parser.add_argument("--jobs", type=int, default=2, help="TLC runs at once (default 2)")
    parser.add_argument(
        "--workers", default="1", help="TLC -workers of each run (default 1; 'auto': all cores)"
    )
    parser.add_argument(
        "--timeout-scale",
        type=float,
        default=1.0,
        help="multiply every job's time limit (e.g. 2 on a machine shared with other runs)",
    )
    parser.add_argument("--json", type=Path, help="also write the results to this JSON file")
    parser.add_argument(
        "--update-pins",
        action="store_true",
        help="rewrite the manifest's distinct_states/depth pins from this run",
    )
    parser.add_argument("--no-coverage", action="store_true", help="skip action and row coverage")
    parser.add_argument(
        "--traces", type=Path, help="write TLC's whole report of each failed job into this folder"
    )
    parser.add_argument(
        "--tools", action="store_true", help="only check that TLC and Java are here"
    )
    args = parser.parse_args(argv)
    if args.tools:
        try:
            print(f"TLC: {find_jar()} (Java: {check_java()})")
        except TlcSetupError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 1
        return 0
    try:
        manifest = load_manifest(args.manifest)
        jobs = load_jobs(manifest)
        find_jar()
        check_java()
    except (ManifestError, TlcSetupError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    kinds = set(args.only or KINDS)
    jobs = select_jobs(jobs, kinds, args.name or [], args.job or [], args.deep)
    if args.timeout_scale <= 0:
        print("error: --timeout-scale must be positive", file=sys.stderr)
        return 1
    jobs = [replace(j, timeout=j.timeout * args.timeout_scale) for j in jobs]
    jobs.sort(key=lambda j: -expected_cost(j, manifest))
    outcomes: list[Outcome] = []
    coverage = Coverage()
    actions: set[str] | None = None
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        listing = None
        covered = [j for j in jobs if j.kind == "model" and j.root == ROOT_COVERED]
        if covered and not args.no_coverage:
            model = covered[0]
            listing = pool.submit(
                list_actions, SPEC_DIR, model.root, (SPEC_DIR / model.cfg).read_text()
            )
        if "sany" in kinds and not args.name and not args.job:
            for o in run_sany_all():
                print(line(o), flush=True)
                print("".join(f"     {d}\n" for d in o.details[1:]), end="")
                outcomes.append(o)
        if listing is not None:
            try:
                actions = listing.result()
            except CoverageSetupError as exc:
                print(f"error: coverage: {exc}", file=sys.stderr)
                return 1
            coverage.actions = actions
        results = run_jobs(pool, jobs, args.workers, actions, outcomes, coverage)
    if args.traces:
        args.traces.mkdir(parents=True, exist_ok=True)
        for o in outcomes:
            if not o.ok and (o.kind, o.name) in results:
                name = re.sub(r"\W", "_", f"{o.kind}-{o.name}") + ".txt"
                (args.traces / name).write_text(results[(o.kind, o.name)].output)
    cover_problems = report_coverage(args, manifest, kinds, outcomes, coverage)
    if args.update_pins:
        n = update_pins(args.manifest, manifest, results)
        print(f"--update-pins: {n} entries rewritten in {args.manifest}")
    failed = sum(not o.ok for o in outcomes) + (1 if cover_problems else 0)
    passed = sum(o.ok for o in outcomes)
    if args.json:
        report = {
            "jobs": [asdict(o) for o in outcomes],
            "coverage": {
                "rows": len(coverage.table),
                "rows_hit": len(coverage.rows & coverage.table),
                "actions": len(coverage.actions),
                "actions_enabled": len(coverage.actions & coverage.enabled),
                "unreached_rows": sorted(coverage.unreached_rows),
                "unreached_actions": sorted(coverage.unreached_actions),
                "judged": full_run(args, kinds),
                "problems": cover_problems,
            },
            "passed": passed,
            "failed": failed,
        }
        args.json.write_text(json.dumps(report, indent=2) + "\n")
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


def expected_cost(job: Job, manifest: dict) -> float:
    """A rough size of a job, to start the longest first and end the pool together: a
    model's pin (else its time limit), ~4 times that for liveness (a liveness state costs
    TLC about that much more with Fairness as written, spec/README.md "Properties");
    jobs that must find a violation (reachability, mutants) usually stop early."""
    if job.expect is not None:
        return 1.0
    pins = {m["name"]: m.get("distinct_states") for m in manifest["models"]}
    size = job.pin_states or pins.get(job.model) or job.timeout * 1000
    return size * (4 if job.kind == "live" else 1)


HEARTBEAT_S = 60.0


def run_jobs(
    pool: ThreadPoolExecutor,
    jobs: list[Job],
    workers: str,
    actions: set[str] | None,
    outcomes: list[Outcome],
    coverage: Coverage,
) -> dict[tuple[str, str], TlcResult]:
    """Run the jobs on the pool, printing each line as it ends, under a progress bar
    (on a terminal) or, in a log, a line about what still runs every minute."""
    results: dict[tuple[str, str], TlcResult] = {}
    if jobs:
        print(f"TLC: {len(jobs)} runs, -workers {workers} each", flush=True)
    started: dict[str, float] = {}

    def timed(job: Job) -> tuple[Outcome, TlcResult | None]:
        started[f"{job.kind} {job.name}"] = time.monotonic()
        try:
            return run_job(job, workers, actions)
        finally:
            started.pop(f"{job.kind} {job.name}", None)

    with tqdm(total=len(jobs), unit="run", disable=None, leave=False) as bar:
        pending = {pool.submit(timed, j) for j in jobs}
        while pending:
            done, pending = wait(pending, timeout=HEARTBEAT_S, return_when=FIRST_COMPLETED)
            if not done and bar.disable:
                now = time.monotonic()
                running = ", ".join(f"{n} ({now - t:.0f} s)" for n, t in list(started.items()))
                left = f"{len(pending)} of {len(jobs)} runs left"
                print(f"  ... {left}; running: {running}", flush=True)
            for fut in done:
                out, res = fut.result()
                outcomes.append(out)
                if res is not None:
                    results[(out.kind, out.name)] = res
                    if out.kind == "model":
                        coverage.add(res)
                bar.write(line(out))
                for d in out.details:
                    bar.write(f"     {d}")
                bar.update()
    return results


def full_run(args: argparse.Namespace, kinds: set[str]) -> bool:
    """Coverage is judged only on the run make check does: every model but the deep ones
    (a --deep run reports it; what only deep models reach stays excused)."""
    return (
        not args.name
        and not args.job
        and not args.deep
        and "model" in kinds
        and not args.no_coverage
    )


def report_coverage(
    args: argparse.Namespace,
    manifest: dict,
    kinds: set[str],
    outcomes: list[Outcome],
    coverage: Coverage,
) -> list[str]:
    """Print the coverage line; on a full run, the problems that make it fail."""
    if args.no_coverage or not any(o.kind == "model" for o in outcomes):
        return []
    print(coverage.summary())
    if not full_run(args, kinds):
        print("(a partial run: coverage is reported, not judged)")
        return []
    exempt = manifest.get("coverage", {})
    problems = coverage.problems(
        exempt.get("unreached_actions", {}), exempt.get("unreached_rows", {})
    )
    if problems:
        print(
            "FAIL coverage: what no model reaches must be listed in the manifest's "
            "coverage.unreached_actions / unreached_rows with a reason:"
        )
        print("".join(f"     {p}\n" for p in problems), end="")
    return problems


if __name__ == "__main__":
    sys.exit(main())
