"""spec/manifest.json, the jobs of `make check`: read and checked against its schema
(manifest.schema.json), turned into TLC jobs, selected, ordered, and its pins rewritten
(spec/README.md, "What make check proves")."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import jsonschema

from demircf.verify.subsumption import check_subsumed
from demircf.verify.tlc import TlcResult
from demircf.verify.tlc_job import ManifestError, TlcJob
from demircf.verify.tracecheck import SPEC_DIR

SCHEMA = Path(__file__).resolve().parent / "manifest.schema.json"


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


def load_jobs(manifest: dict, spec_dir: Path = SPEC_DIR) -> list[TlcJob]:
    """Turn the manifest into TLC runs, checking that what they name exists."""
    default = float(manifest["checker"]["timeout_s"])
    models = models_by_name(manifest)
    jobs = [
        *model_jobs(manifest, default, spec_dir),
        *reach_jobs(manifest, models, default),
        *mutant_jobs(manifest, models, default),
        *live_jobs(manifest, models, default),
    ]
    for m in manifest["models"]:
        if "subsumed_by" in m:
            check_subsumed(m, models, spec_dir)
    names = [(j.kind, j.name) for j in jobs]
    if len(set(names)) != len(names):
        raise ManifestError("manifest: two jobs of one kind share a name")
    root = root_module(manifest, spec_dir)
    return [replace(j, root=models[j.model].get("module", root)) for j in jobs]


def models_by_name(manifest: dict) -> dict[str, dict]:
    """The manifest's models by name; two of one name are an error."""
    models = {m["name"]: m for m in manifest["models"]}
    if len(models) != len(manifest["models"]):
        raise ManifestError("manifest: two models share a name")
    return models


def root_module(manifest: dict, spec_dir: Path = SPEC_DIR) -> str:
    """The module TLC checks unless a model names its own; each must be a file of spec/."""
    root = manifest["checker"]["root_module"]
    if not (spec_dir / root).is_file():
        raise ManifestError(f"manifest: checker/root_module: no file spec/{root}")
    for m in manifest["models"]:
        if "module" in m and not (spec_dir / m["module"]).is_file():
            raise ManifestError(f"manifest: models/{m['name']}: no file spec/{m['module']}")
    return root


def _model_of(entry: dict, models: dict[str, dict], where: str) -> dict:
    if entry["model"] not in models:
        raise ManifestError(f"manifest: {where}: unknown model {entry['model']!r}")
    return models[entry["model"]]


def _timeout(entry: dict, model: dict, default: float) -> float:
    return float(entry.get("timeout_s", model.get("timeout_s", default)))


def _edits(entry: dict) -> tuple[tuple[str, str, str], ...]:
    return tuple((e["file"], e["find"], e["replace"]) for e in entry.get("edits", []))


def model_jobs(manifest: dict, default: float, spec_dir: Path = SPEC_DIR) -> list[TlcJob]:
    """One exhaustive run per model, with its pins; its cfg must be a file of spec/."""
    jobs = []
    for m in manifest["models"]:
        if not (spec_dir / m["cfg"]).is_file():
            raise ManifestError(f"manifest: models/{m['name']}: no file spec/{m['cfg']}")
        jobs.append(
            TlcJob(
                "model",
                m["name"],
                m["name"],
                m["cfg"],
                _timeout(m, m, default),
                constraint=m.get("constraint"),
                pin_states=m.get("distinct_states"),
                pin_depth=m.get("depth"),
                deep=m.get("deep", False),
            )
        )
    return jobs


def reach_jobs(manifest: dict, models: dict[str, dict], default: float) -> list[TlcJob]:
    """One run per reachability witness: its Never* invariant alone, to be violated."""
    jobs = []
    for i, r in enumerate(manifest.get("reachability", [])):
        m = _model_of(r, models, f"reachability/{i}")
        jobs.append(
            TlcJob(
                "reach",
                f"{r['model']}:{r['invariant']}",
                m["name"],
                m["cfg"],
                _timeout(r, m, default),
                invariants=(r["invariant"],),
                constraint=r.get("constraint"),
                expect=r["invariant"],
                deep=r.get("deep", False),
            )
        )
    return jobs


def mutant_jobs(manifest: dict, models: dict[str, dict], default: float) -> list[TlcJob]:
    """One run per mutant: its model with the mutant's edits, to violate what it names."""
    jobs = []
    for i, mu in enumerate(manifest.get("mutants", [])):
        m = _model_of(mu, models, f"mutants/{i}")
        jobs.append(
            TlcJob(
                "mutant",
                mu["name"],
                m["name"],
                m["cfg"],
                _timeout(mu, m, default),
                constraint=mu.get("constraint"),
                edits=_edits(mu),
                expect=mu["violates"],
                deep=mu.get("deep", False),
            )
        )
    return jobs


def live_jobs(manifest: dict, models: dict[str, dict], default: float) -> list[TlcJob]:
    """One run per liveness check under LivenessSpec; a liveness mutant checks only the
    property it must violate."""
    jobs = []
    for i, lv in enumerate(manifest.get("liveness", [])):
        m = _model_of(lv, models, f"liveness/{i}")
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
            TlcJob(
                "live",
                lv["name"],
                m["name"],
                m["cfg"],
                float(lv.get("timeout_s", default)),
                invariants=(),
                properties=props,
                constraint=lv.get("constraint"),
                edits=_edits(lv),
                expect=lv.get("violates"),
                pin_states=lv.get("distinct_states"),
                deep=lv.get("deep", False),
                unreduced=lv.get("unreduced", False),
            )
        )
    return jobs


def select_jobs(
    jobs: list[TlcJob], kinds: set[str], names: list[str], exact: list[str], deep: bool
) -> list[TlcJob]:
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


def expected_cost(job: TlcJob, manifest: dict) -> float:
    """A rough size of a job, to start the longest first and end the pool together: a
    model's pin (else its time limit), ~4 times that for liveness (a liveness state costs
    TLC about that much more with Fairness as written, spec/README.md "Properties");
    jobs that must find a violation (reachability, mutants) usually stop early."""
    if job.expect is not None:
        return 1.0
    pins = {m["name"]: m.get("distinct_states") for m in manifest["models"]}
    size = job.pin_states or pins.get(job.model) or job.timeout * 1000
    return size * (4 if job.kind == "live" else 1)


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
