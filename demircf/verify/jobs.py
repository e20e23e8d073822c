"""Running the manifest's jobs: SANY on every module of spec/, and each TLC job on a
scratch copy of spec/*.tla with the job's edits and cfg (and, for the models of
Demircf, the coverage marks of demircf.verify.spec_coverage), several at once."""

from __future__ import annotations

import shutil
import tempfile
import time
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from pathlib import Path

from tqdm import tqdm

from demircf.verify.model_cfg import job_cfg
from demircf.verify.spec_coverage import CoverageSetupError, ModelCoverage, instrument
from demircf.verify.tlc import TlcResult, TlcSetupError, run_sany, run_tlc
from demircf.verify.tlc_job import ROOT_COVERED, ManifestError, TlcJob
from demircf.verify.tracecheck import SPEC_DIR, copy_spec
from demircf.verify.verdicts import JobVerdict, verdict_line, verdict_of


def apply_edits(job: TlcJob, workdir: Path) -> None:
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
    job: TlcJob, workdir: Path, spec_dir: Path = SPEC_DIR, actions: set[str] | None = None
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


# A liveness proof checks once, on the whole graph: TLC's periodic checks on the growing
# graph cost more than the final one.
LIVENESS_PROOF = ("-lncheck", "final")
# A liveness mutant keeps the periodic checks, so that its violation is found before the
# whole graph is built, and has them every 2 s instead of TLC's 60 (progressInterval:
# the period of TLC's progress reports and checks; TLC spends at most a fifth of its time
# on them): no_sync_timeout took 66 s, and is found in 6.
LIVENESS_HUNT = {"tlc2.TLC.progressInterval": "2"}


def tlc_options(job: TlcJob) -> tuple[tuple[str, ...], dict[str, str] | None]:
    """TLC's options and Java system properties for a job: a liveness proof checks once,
    at the end; a liveness mutant checks every 2 s."""
    if job.kind != "live":
        return (), None
    return ((), LIVENESS_HUNT) if job.expect else (LIVENESS_PROOF, None)


def run_job(
    job: TlcJob, workers: str, actions: set[str] | None
) -> tuple[JobVerdict, TlcResult | None]:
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
        return JobVerdict(job.kind, job.name, False, str(exc), "error", None, 0, 0, -1, 0.0), None
    return verdict_of(job, res), res


def run_sany_all(spec_dir: Path = SPEC_DIR) -> list[JobVerdict]:
    """SANY on every module of spec/, each as its own root, in a scratch copy
    (`demircf.verify.tracecheck.copy_spec`)."""
    verdicts = []
    with tempfile.TemporaryDirectory(prefix="demircf-sany-") as tmp:
        copy_spec(Path(tmp), spec_dir)
        errors_of = {m.name: run_sany(Path(tmp) / m.name) for m in sorted(spec_dir.glob("*.tla"))}
    for module in sorted(spec_dir.glob("*.tla")):
        errors = errors_of[module.name]
        verdict = "parses" if not errors else errors[0]
        verdicts.append(
            JobVerdict(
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
    return verdicts


HEARTBEAT_S = 60.0


def run_jobs(
    pool: ThreadPoolExecutor,
    jobs: list[TlcJob],
    workers: str,
    actions: set[str] | None,
    verdicts: list[JobVerdict],
    coverage: ModelCoverage,
) -> dict[tuple[str, str], TlcResult]:
    """Run the jobs on the pool, printing each line as it ends, under a progress bar
    (on a terminal) or, in a log, a line about what still runs every minute."""
    results: dict[tuple[str, str], TlcResult] = {}
    if jobs:
        print(f"TLC: {len(jobs)} runs, -workers {workers} each", flush=True)
    started: dict[str, float] = {}

    def timed(job: TlcJob) -> tuple[JobVerdict, TlcResult | None]:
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
                verdicts.append(out)
                if res is not None:
                    results[(out.kind, out.name)] = res
                    if out.kind == "model":
                        coverage.add(res)
                bar.write(verdict_line(out))
                for d in out.details:
                    bar.write(f"     {d}")
                bar.update()
    return results
