"""One run of the model-check runner (`make check`, scripts/check_models.py): the
manifest's selected jobs under SANY and TLC on a pool, printed one line each as they
end, the action and row coverage of the models reported and, on a full run, judged
(spec/README.md, "What make check proves")."""

from __future__ import annotations

import re
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

from demircf.verify.jobs import run_jobs, run_sany_all
from demircf.verify.manifest import (
    expected_cost,
    load_jobs,
    load_manifest,
    select_jobs,
    update_pins,
)
from demircf.verify.spec_coverage import CoverageSetupError, ModelCoverage, list_actions
from demircf.verify.tlc import TlcResult, TlcSetupError, check_java, find_jar
from demircf.verify.tlc_job import KINDS, ROOT_COVERED, ManifestError, TlcJob
from demircf.verify.tracecheck import SPEC_DIR
from demircf.verify.verdicts import JobVerdict, verdict_line


class CheckSetupError(Exception):
    """The run cannot start or go on: the manifest, TLC, Java or the coverage setup."""


@dataclass(frozen=True)
class CheckOptions:
    """What one run checks, and how."""

    manifest: Path = SPEC_DIR / "manifest.json"
    kinds: frozenset[str] = frozenset(KINDS)
    names: tuple[str, ...] = ()  # jobs whose name contains one of these (all if none)
    exact: tuple[str, ...] = ()  # jobs of exactly these names
    deep: bool = False  # also the jobs the manifest marks deep
    jobs: int = 2  # TLC runs at once
    workers: str = "1"  # TLC -workers of each run
    timeout_scale: float = 1.0
    coverage: bool = True  # record and report action and row coverage
    traces: Path | None = None  # where to write TLC's whole report of each failed job
    update_pins: bool = False

    @property
    def runs_sany(self) -> bool:
        """SANY runs when its kind is selected and no job is named."""
        return "sany" in self.kinds and not self.names and not self.exact

    @property
    def coverage_judged(self) -> bool:
        """Coverage is judged only on the run make check does: every model but the deep
        ones (a --deep run reports it; what only deep models reach stays excused)."""
        return (
            not self.names
            and not self.exact
            and not self.deep
            and "model" in self.kinds
            and self.coverage
        )


@dataclass
class CheckReport:
    """What a run found: every job's verdict and the models' coverage."""

    verdicts: list[JobVerdict]
    coverage: ModelCoverage
    coverage_judged: bool
    coverage_problems: list[str] = field(default_factory=list)

    @property
    def passed(self) -> int:
        return sum(v.ok for v in self.verdicts)

    @property
    def failed(self) -> int:
        """The failed jobs, and one more if coverage fails."""
        return sum(not v.ok for v in self.verdicts) + (1 if self.coverage_problems else 0)

    def as_json(self) -> dict:
        """The report as the runner's --json file holds it."""
        coverage = self.coverage
        return {
            "jobs": [asdict(v) for v in self.verdicts],
            "coverage": {
                "rows": len(coverage.table),
                "rows_hit": len(coverage.rows & coverage.table),
                "actions": len(coverage.actions),
                "actions_enabled": len(coverage.actions & coverage.enabled),
                "unreached_rows": sorted(coverage.unreached_rows),
                "unreached_actions": sorted(coverage.unreached_actions),
                "judged": self.coverage_judged,
                "problems": self.coverage_problems,
            },
            "passed": self.passed,
            "failed": self.failed,
        }


def describe_tools() -> str:
    """The TLC jar and the Java that runs it; TlcSetupError if either is missing."""
    return f"TLC: {find_jar()} (Java: {check_java()})"


def run_check(options: CheckOptions) -> CheckReport:
    """Run SANY and the selected jobs, printing one line per job and the coverage;
    rewrite the pins if asked.  CheckSetupError if the run cannot start or go on."""
    manifest, jobs = load_selected_jobs(options)
    verdicts: list[JobVerdict] = []
    coverage = ModelCoverage()
    with ThreadPoolExecutor(max_workers=max(1, options.jobs)) as pool:
        listing = start_listing_actions(pool, jobs) if options.coverage else None
        if options.runs_sany:
            verdicts += check_sany()
        actions = None if listing is None else listed_actions(listing)
        if actions is not None:
            coverage.actions = actions
        results = run_jobs(pool, jobs, options.workers, actions, verdicts, coverage)
    if options.traces:
        write_traces(options.traces, verdicts, results)
    problems = report_coverage(options, manifest, verdicts, coverage)
    if options.update_pins:
        n = update_pins(options.manifest, manifest, results)
        print(f"--update-pins: {n} entries rewritten in {options.manifest}")
    return CheckReport(verdicts, coverage, options.coverage_judged, problems)


def load_selected_jobs(options: CheckOptions) -> tuple[dict, list[TlcJob]]:
    """The manifest and the jobs the options select, their time limits scaled, the
    longest first; TLC and Java must be here."""
    try:
        manifest = load_manifest(options.manifest)
        jobs = load_jobs(manifest)
        find_jar()
        check_java()
    except (ManifestError, TlcSetupError) as exc:
        raise CheckSetupError(str(exc)) from None
    jobs = select_jobs(jobs, set(options.kinds), [*options.names], [*options.exact], options.deep)
    if options.timeout_scale <= 0:
        raise CheckSetupError("--timeout-scale must be positive")
    jobs = [replace(j, timeout=j.timeout * options.timeout_scale) for j in jobs]
    jobs.sort(key=lambda j: -expected_cost(j, manifest))
    return manifest, jobs


def start_listing_actions(pool: ThreadPoolExecutor, jobs: list[TlcJob]) -> Future | None:
    """List the actions of Next on the pool, from the first covered model's cfg
    (demircf.verify.spec_coverage.list_actions); None if no job is covered."""
    covered = [j for j in jobs if j.kind == "model" and j.root == ROOT_COVERED]
    if not covered:
        return None
    model = covered[0]
    return pool.submit(list_actions, SPEC_DIR, model.root, (SPEC_DIR / model.cfg).read_text())


def listed_actions(listing: Future) -> set[str]:
    """The actions the listing found, once it ends."""
    try:
        return listing.result()
    except CoverageSetupError as exc:
        raise CheckSetupError(f"coverage: {exc}") from None


def check_sany() -> list[JobVerdict]:
    """SANY on every module of spec/, printing each verdict and what follows its error."""
    verdicts = run_sany_all()
    for v in verdicts:
        print(verdict_line(v), flush=True)
        print("".join(f"     {d}\n" for d in v.details[1:]), end="")
    return verdicts


def write_traces(
    folder: Path, verdicts: list[JobVerdict], results: dict[tuple[str, str], TlcResult]
) -> None:
    """TLC's whole report of each failed job, one file per job in `folder`."""
    folder.mkdir(parents=True, exist_ok=True)
    for v in verdicts:
        if not v.ok and (v.kind, v.name) in results:
            name = re.sub(r"\W", "_", f"{v.kind}-{v.name}") + ".txt"
            (folder / name).write_text(results[(v.kind, v.name)].output)


def report_coverage(
    options: CheckOptions, manifest: dict, verdicts: list[JobVerdict], coverage: ModelCoverage
) -> list[str]:
    """Print the coverage line; on a full run, the problems that make it fail."""
    if not options.coverage or not any(v.kind == "model" for v in verdicts):
        return []
    print(coverage.summary())
    if not options.coverage_judged:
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
