#!/usr/bin/env python3
"""Mutation testing of the runtime's decision code (`make mutate`, issue 30 item 1).

Runs mutmut (configured in pyproject.toml, `[tool.mutmut]`: the modules of `only_mutate`,
against the test files of `pytest_add_cli_args_test_selection`; mutmut runs each mutant
against the tests that call its function) in a `mutants/` copy of the tree, then prints
one row per module: mutants, killed, survived, argued equivalent, and the score, killed
over the mutants not argued equivalent.

The equivalent mutants are argued one by one in tests/mutation/equivalent.toml; each entry
names the mutant, the mutated line as mutmut shows it (empty for a deletion) and why no
test can tell the mutant from the code.  An entry whose mutant no longer survives, no
longer exists or no longer shows that line is reported and fails the run, so the file
cannot go stale silently.

    scripts/mutate.py                      # run (incremental: mutmut keeps its results)
    scripts/mutate.py --report-only        # the table of the last run
    scripts/mutate.py 'demircf.runtime.guards*' --survivors

Exit 0 when every module scores at least --fail-under percent and the equivalents file
holds; 1 otherwise; 2 when mutmut is missing, the configuration or the equivalents file
cannot be read, or mutmut itself fails.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
import tomllib
from collections import Counter
from dataclasses import asdict, dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EQUIVALENTS = ROOT / "tests" / "mutation" / "equivalent.toml"
KILLED = frozenset({"killed", "timeout", "caught by type check"})
"""mutmut's statuses that count as a kill (its own score counts killed and timeout)."""

STATUS_BY_EXIT_CODE = {
    1: "killed",
    3: "killed",
    0: "survived",
    5: "no tests",
    33: "no tests",
    34: "skipped",
    36: "timeout",
    37: "caught by type check",
    -24: "timeout",
    24: "timeout",
    152: "timeout",
    255: "timeout",
    -11: "segfault",
    -9: "segfault",
}
"""mutmut 3.10's exit codes (mutmut.stats.status_by_exit_code); others are suspicious."""


class MutateError(Exception):
    """The run cannot go on: mutmut, its configuration or the equivalents file."""


@dataclass(frozen=True)
class Equivalent:
    """One argued equivalent mutant of tests/mutation/equivalent.toml."""

    mutant: str
    mutation: str
    why: str
    line: int


@dataclass
class ModuleScore:
    """The mutants of one module by outcome."""

    module: str
    mutants: int = 0
    killed: int = 0
    survived: int = 0
    equivalent: int = 0
    not_checked: int = 0
    survivors: list[str] = field(default_factory=list)

    @property
    def score(self) -> float:
        """Killed over the mutants not argued equivalent, in percent."""
        judged = self.mutants - self.equivalent
        return 100.0 if judged <= 0 else 100.0 * self.killed / judged


def config() -> dict:
    """pyproject.toml's `[tool.mutmut]`."""
    try:
        data = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
        section = data["tool"]["mutmut"]
    except (OSError, tomllib.TOMLDecodeError, KeyError) as exc:
        raise MutateError(f"pyproject.toml: no readable [tool.mutmut] section ({exc})") from exc
    if not section.get("only_mutate"):
        raise MutateError("pyproject.toml: [tool.mutmut] only_mutate lists no module")
    return section


def module_name(path: str) -> str:
    """`demircf/runtime/guards.py` -> `demircf.runtime.guards`."""
    return path.removesuffix(".py").replace("/", ".")


def load_equivalents(path: Path) -> list[Equivalent]:
    """The entries of the equivalents file, each with mutant, mutation and why."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise MutateError(f"{path}: cannot read ({exc.strerror})") from exc
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise MutateError(f"{path}: not TOML ({exc})") from exc
    entries: list[Equivalent] = []
    lines = text.splitlines()
    for index, entry in enumerate(data.get("equivalent", []), 1):
        missing = [key for key in ("mutant", "why") if not entry.get(key)]
        if not isinstance(entry.get("mutation"), str):
            missing.append("mutation")
        name = entry.get("mutant", "")
        line = next((n for n, row in enumerate(lines, 1) if name and name in row), 0)
        if missing:
            raise MutateError(f"{path}: entry {index} ({name or 'no mutant'}): missing {missing}")
        entries.append(Equivalent(name, entry["mutation"].strip(), entry["why"].strip(), line))
    seen = Counter(entry.mutant for entry in entries)
    twice = sorted(name for name, count in seen.items() if count > 1)
    if twice:
        raise MutateError(f"{path}: mutants listed twice: {', '.join(twice)}")
    return entries


def mutmut(args: list[str], capture: bool = True) -> subprocess.CompletedProcess[str]:
    """`python -m mutmut ARGS` at the checkout's root, with no PYTHONPATH (mutmut puts
    its `mutants/` copy first on the path, and the checkout must not shadow it)."""
    env = {key: value for key, value in os.environ.items() if key != "PYTHONPATH"}
    try:
        import mutmut as _  # noqa: F401  (only whether it is installed)
    except ImportError as exc:
        raise MutateError("mutmut is not installed: run `make setup` (the dev extra)") from exc
    return subprocess.run(
        [sys.executable, "-m", "mutmut", *args],
        cwd=ROOT,
        env=env,
        capture_output=capture,
        text=True,
        check=False,
    )


def statuses(modules: list[str]) -> dict[str, dict[str, str]]:
    """Module -> mutant -> status, read from mutmut's `mutants/*.meta` files."""
    found: dict[str, dict[str, str]] = {}
    for path in modules:
        meta = ROOT / "mutants" / f"{path}.meta"
        if not meta.is_file():
            raise MutateError(f"{meta.relative_to(ROOT)}: missing; run without --report-only")
        codes = json.loads(meta.read_text(encoding="utf-8"))["exit_code_by_key"]
        found[module_name(path)] = {
            name: "not checked" if code is None else STATUS_BY_EXIT_CODE.get(code, "suspicious")
            for name, code in sorted(codes.items())
        }
    return found


def shown_lines(mutant: str) -> list[str]:
    """The added lines of `mutmut show MUTANT`, stripped."""
    shown = mutmut(["show", mutant])
    return [
        row[1:].strip()
        for row in shown.stdout.splitlines()
        if row.startswith("+") and not row.startswith("+++")
    ]


def score(
    found: dict[str, dict[str, str]], equivalents: list[Equivalent], path: Path
) -> tuple[list[ModuleScore], list[str]]:
    """The per-module scores and the problems of the equivalents file."""
    by_name = {entry.mutant: entry for entry in equivalents}
    problems: list[str] = []
    rows: list[ModuleScore] = []
    known = {name for mutants in found.values() for name in mutants}
    for entry in equivalents:
        module = entry.mutant.split(".x", 1)[0]
        if entry.mutant not in known:
            if module in found:
                problems.append(f"{path}:{entry.line}: {entry.mutant}: no such mutant")
            continue
        shown = shown_lines(entry.mutant)
        if (entry.mutation not in shown) if entry.mutation else shown:
            problems.append(
                f"{path}:{entry.line}: {entry.mutant}: mutmut no longer shows `{entry.mutation}`"
            )
    for module, mutants in found.items():
        row = ModuleScore(module, mutants=len(mutants))
        for name, status in mutants.items():
            if status in KILLED:
                row.killed += 1
                if name in by_name:
                    problems.append(
                        f"{path}:{by_name[name].line}: {name}: killed, so not equivalent"
                    )
            elif name in by_name:
                row.equivalent += 1
            elif status == "not checked":
                row.not_checked += 1
                row.survivors.append(f"{name} (not checked)")
            else:
                row.survived += 1
                row.survivors.append(f"{name} ({status})")
        rows.append(row)
    return rows, problems


def table(rows: list[ModuleScore]) -> str:
    """The per-module markdown table, with a total row."""
    lines = [
        "| module | mutants | killed | survived | equivalent | score |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    total = ModuleScore("total")
    for row in rows:
        lines.append(
            f"| `{row.module}` | {row.mutants} | {row.killed} | {row.survived + row.not_checked}"
            f" | {row.equivalent} | {row.score:.1f} % |"
        )
        total.mutants += row.mutants
        total.killed += row.killed
        total.survived += row.survived + row.not_checked
        total.equivalent += row.equivalent
    lines.append(
        f"| total | {total.mutants} | {total.killed} | {total.survived} | {total.equivalent}"
        f" | {total.score:.1f} % |"
    )
    return "\n".join(lines)


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(
        prog="scripts/mutate.py",
        description=__doc__.split("\n\n")[0] if __doc__ else None,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="The modules and test files are pyproject.toml's [tool.mutmut].",
    )
    parser.add_argument(
        "mutants",
        nargs="*",
        help="mutmut name globs to run (e.g. 'demircf.runtime.guards*'); all by default",
    )
    parser.add_argument("--jobs", type=int, default=2, help="mutants run at once (default 2)")
    parser.add_argument(
        "--report-only", action="store_true", help="print the table of the last run, run nothing"
    )
    parser.add_argument(
        "--equivalents",
        type=Path,
        default=EQUIVALENTS,
        help="the argued equivalent mutants (default tests/mutation/equivalent.toml)",
    )
    parser.add_argument(
        "--json",
        type=Path,
        default=ROOT / "out" / "mutate" / "report.json",
        help="where to write the scores and survivors (default out/mutate/report.json)",
    )
    parser.add_argument(
        "--fail-under",
        type=float,
        default=90.0,
        help="exit 1 when a module scores below this percent (default 90)",
    )
    parser.add_argument(
        "--survivors", action="store_true", help="list every surviving mutant by module"
    )
    args = parser.parse_args(argv)
    if args.jobs < 1:
        parser.error(f"--jobs: {args.jobs}: must be at least 1")
    if not 0 <= args.fail_under <= 100:
        parser.error(f"--fail-under: {args.fail_under}: must be a percent, 0 to 100")
    return args


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    try:
        modules = list(config()["only_mutate"])
        equivalents = load_equivalents(args.equivalents)
        seconds = 0.0
        if not args.report_only:
            start = time.monotonic()
            ran = mutmut(["run", "--max-children", str(args.jobs), *args.mutants], capture=False)
            seconds = time.monotonic() - start
            if ran.returncode != 0:
                raise MutateError(f"mutmut run exited {ran.returncode}")
        rows, problems = score(statuses(modules), equivalents, args.equivalents)
    except MutateError as exc:
        print(f"scripts/mutate.py: {exc}", file=sys.stderr)
        return 2
    print(table(rows))
    if seconds:
        print(f"\nmutmut ran {seconds:.0f} s with {args.jobs} jobs")
    if args.survivors:
        for row in rows:
            for name in row.survivors:
                print(f"survivor: {name}")
    for problem in problems:
        print(f"equivalents: {problem}", file=sys.stderr)
    low = [row for row in rows if row.score < args.fail_under]
    for row in low:
        print(f"{row.module}: {row.score:.1f} % killed, under {args.fail_under:g} %")
    args.json.parent.mkdir(parents=True, exist_ok=True)
    report = {
        "fail_under": args.fail_under,
        "seconds": round(seconds, 1),
        "modules": [{**asdict(row), "score": round(row.score, 2)} for row in rows],
        "problems": problems,
    }
    args.json.write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    return 1 if low or problems else 0


if __name__ == "__main__":
    sys.exit(main())
