#!/usr/bin/env python3
"""Model-check the DEMiR-CF spec: every model, reachability witness and mutant of
spec/manifest.json, with tla-checker (and TLC when TLA2TOOLS_JAR is set).

A model passes when no invariant or action property is violated in the states it
explores; the manifest bounds that exploration (`max_states`), and the report says
whether the state space was exhausted or the bound was reached.  A reachability
witness passes when its `Never*` invariant IS violated (the goal is reachable), and a
mutant passes when the checker finds a violation of the property it must break.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

SPEC_DIR = Path(__file__).resolve().parents[1] / "spec"
ROOT_MODULE = "MCDemircf.tla"


@dataclass(frozen=True)
class Job:
    """One run of the checker: a model, possibly with other invariants or a mutated spec."""

    kind: str  # "model", "reach" or "mutant"
    name: str
    cfg: str
    max_states: int
    invariants: tuple[str, ...] = ()
    expect_violation: str | None = None
    mutation: dict | None = None
    constraint: str | None = None
    exhaustive: bool = False
    properties: tuple[str, ...] = ()


@dataclass
class Outcome:
    """What a run found, and whether that is what the manifest expects."""

    job: Job
    status: str
    violated: str | None
    states: int
    depth: int
    seconds: float
    ok: bool
    detail: str


def load_jobs(manifest: dict, only: set[str] | None) -> list[Job]:
    """Turn spec/manifest.json into the list of checker runs (liveness only when asked)."""
    jobs: list[Job] = []
    for m in manifest["models"]:
        jobs.append(
            Job(
                "model",
                m["name"],
                m["cfg"],
                m["max_states"],
                constraint=m.get("constraint"),
                exhaustive=m.get("exhaustive", False),
            )
        )
    for r in manifest.get("reachability", []):
        jobs.append(
            Job(
                "reach",
                f"{r['model']}:{r['invariant']}",
                cfg_of(manifest, r["model"]),
                r["max_states"],
                (r["invariant"],),
                r["invariant"],
                constraint=r.get("constraint"),
            )
        )
    for mu in manifest.get("mutants", []):
        jobs.append(
            Job(
                "mutant",
                mu["name"],
                cfg_of(manifest, mu["model"]),
                mu["max_states"],
                expect_violation=mu["violates"],
                mutation=mu,
                constraint=mu.get("constraint"),
            )
        )
    for lv in manifest.get("liveness", []):
        jobs.append(
            Job(
                "live",
                lv["name"],
                cfg_of(manifest, lv["model"]),
                lv["max_states"],
                expect_violation=lv.get("violates"),
                mutation=lv if "edits" in lv else None,
                exhaustive=True,
                properties=tuple(lv["properties"]),
            )
        )
    return [j for j in jobs if j.kind in only] if only else [j for j in jobs if j.kind != "live"]


def cfg_of(manifest: dict, model: str) -> str:
    """The cfg path of a model named in the manifest."""
    for m in manifest["models"]:
        if m["name"] == model:
            return m["cfg"]
    raise SystemExit(f"spec/manifest.json: unknown model {model!r}")


def prepare(job: Job, workdir: Path) -> Path:
    """Copy the spec into workdir, apply the job's mutation, invariants and guiding
    constraint; return the cfg."""
    for f in SPEC_DIR.glob("*.tla"):
        shutil.copy(f, workdir / f.name)
    cfg_text = (SPEC_DIR / job.cfg).read_text()
    if job.invariants:
        cfg_text = re.sub(
            r"INVARIANTS\n(?:    \w+\n)+",
            "INVARIANTS\n" + "".join(f"    {i}\n" for i in job.invariants),
            cfg_text,
        )
        cfg_text = re.sub(r"PROPERTY \w+\n", "", cfg_text)
    if job.constraint:
        cfg_text = cfg_text.replace("INVARIANTS\n", f"CONSTRAINT {job.constraint}\nINVARIANTS\n", 1)
    if job.properties:
        cfg_text = cfg_text.replace("VIEW ModelView\n", "")
        cfg_text = cfg_text.replace("INIT Init\nNEXT Next\n", "SPECIFICATION LivenessSpec\n")
        cfg_text = re.sub(
            r"PROPERTY \w+\n",
            "PROPERTIES\n" + "".join(f"    {p}\n" for p in job.properties),
            cfg_text,
        )
    for edit in job.mutation["edits"] if job.mutation else []:
        target = workdir / edit["file"]
        text = target.read_text()
        count = text.count(edit["find"])
        if count != 1:
            raise SystemExit(
                f"mutant {job.name}: its `find` text occurs {count} times in "
                f"spec/{edit['file']} (it must occur once)"
            )
        target.write_text(text.replace(edit["find"], edit["replace"]))
    cfg = workdir / "job.cfg"
    cfg.write_text(cfg_text)
    return cfg


def run_job(job: Job, tla: str) -> Outcome:
    """Run tla-checker on one job and judge the result against the manifest."""
    with tempfile.TemporaryDirectory(prefix="demircf-check-") as tmp:
        work = Path(tmp)
        cfg = prepare(job, work)
        cmd = [
            tla,
            ROOT_MODULE,
            "--config",
            str(cfg),
            "--max-states",
            str(job.max_states),
            "--max-depth",
            "10000",
            "--json",
            *(["--check-liveness"] if job.properties else []),
        ]
        start = time.monotonic()
        proc = subprocess.run(cmd, cwd=work, capture_output=True, text=True)
        seconds = time.monotonic() - start
    result = parse_json(proc.stdout)
    stats = result.get("stats", {})
    status = result.get("status", "error")
    violated = violated_name(result)
    ok, detail = judge(job, status, violated)
    if detail == "checker failed":
        detail = (proc.stderr.strip().splitlines() or [detail])[-1]
    if not ok:
        detail += "\n" + counterexample_text(result, proc)
    states = int(stats.get("states_explored", 0))
    depth = int(stats.get("max_depth", 0))
    return Outcome(job, status, violated, states, depth, seconds, ok, detail)


def judge(job: Job, status: str, violated: str | None) -> tuple[bool, str]:
    """Whether a run's status and violated property are what the manifest expects."""
    if status in ("ok", "success", "max_states_exceeded"):
        bounded = status == "max_states_exceeded"
        if bounded and job.exhaustive:
            return False, "bound reached, but the manifest asks for an exhaustive search"
        detail = "bound reached" if bounded else "exhausted"
        if job.expect_violation:
            return False, f"{detail}; expected a violation of {job.expect_violation}"
        return True, detail
    if violated is not None:
        return job.expect_violation == violated, f"violates {violated}"
    return False, "checker failed"


def parse_json(stdout: str) -> dict:
    """The checker's JSON result (the last JSON object it prints)."""
    for line in reversed(stdout.strip().splitlines()):
        line = line.strip()
        if line.startswith("{"):
            try:
                return json.loads(line)
            except json.JSONDecodeError:
                continue
    return {}


def violated_name(result: dict) -> str | None:
    """The name of the invariant or property a result reports violated, if any."""
    for key in ("invariant_name", "property_name", "invariant", "property"):
        value = result.get(key)
        if isinstance(value, str):
            return value
        if isinstance(value, dict) and isinstance(value.get("name"), str):
            return value["name"]
    return None


def counterexample_text(result: dict, proc: subprocess.CompletedProcess[str]) -> str:
    """A short rendering of the counterexample (or the checker's stderr)."""
    trace = result.get("trace") or result.get("counterexample") or []
    if isinstance(trace, list) and trace:
        steps = [
            f"  {i}: {s.get('action')} -> {json.dumps(s.get('state'))[:600]}"
            for i, s in enumerate(trace)
            if isinstance(s, dict)
        ]
        return "\n".join(steps[-4:])
    return "\n".join(proc.stderr.strip().splitlines()[-15:])


def run_tlc(jar: str, manifest: dict) -> bool:
    """Run TLC on every model (only with TLA2TOOLS_JAR set); TLC explores exhaustively."""
    ok = True
    for m in manifest["models"]:
        cmd = [
            "java",
            "-XX:+UseParallelGC",
            "-jar",
            jar,
            "-deadlock",
            "-workers",
            "auto",
            "-config",
            str(SPEC_DIR / m["cfg"]),
            str(SPEC_DIR / ROOT_MODULE),
        ]
        print(f"TLC {m['name']}: {' '.join(cmd)}", flush=True)
        ok &= subprocess.run(cmd, cwd=SPEC_DIR).returncode == 0
    return ok


def main(argv: list[str] | None = None) -> int:
    """Run the jobs two at a time, print a table, exit non-zero on any failure."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tla", default=shutil.which("tla") or "tla", help="tla-checker binary")
    parser.add_argument(
        "--only",
        action="append",
        choices=["model", "reach", "mutant", "live"],
        help="run only this kind of job (repeatable); liveness jobs (live) run only when named",
    )
    parser.add_argument("--jobs", type=int, default=2, help="checker runs at once (default 2)")
    parser.add_argument("--json", type=Path, help="also write the results to this JSON file")
    args = parser.parse_args(argv)
    manifest = json.loads((SPEC_DIR / "manifest.json").read_text())
    jobs = load_jobs(manifest, set(args.only) if args.only else None)
    print(f"model checking {len(jobs)} runs with {args.tla} ({args.jobs} at a time)", flush=True)
    outcomes: list[Outcome] = []
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for out in pool.map(lambda j: run_job(j, args.tla), jobs):
            mark = "ok  " if out.ok else "FAIL"
            print(
                f"{mark} {out.job.kind:6} {out.job.name:44} {out.states:7d} states "
                f"depth {out.depth:3d} {out.seconds:7.1f}s  {out.detail.splitlines()[0]}",
                flush=True,
            )
            if not out.ok:
                print("\n".join(out.detail.splitlines()[1:]), flush=True)
            outcomes.append(out)
    if args.json:
        args.json.write_text(
            json.dumps(
                [
                    {
                        "kind": o.job.kind,
                        "name": o.job.name,
                        "ok": o.ok,
                        "status": o.status,
                        "violated": o.violated,
                        "states": o.states,
                        "depth": o.depth,
                        "seconds": round(o.seconds, 2),
                    }
                    for o in outcomes
                ],
                indent=2,
            )
            + "\n"
        )
    ok = all(o.ok for o in outcomes)
    jar = os.environ.get("TLA2TOOLS_JAR")
    if jar:
        ok &= run_tlc(jar, manifest)
    failed = sum(not o.ok for o in outcomes)
    print(f"{len(outcomes) - failed} passed, {failed} failed")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
