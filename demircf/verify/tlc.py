"""Finding and running the TLA+ tools (TLC, SANY) of the project's model checking.

The project's checker is TLC, release line 1.8.0 of the TLA+ tools (DESIGN §3).  The jar
is found through ``TLA2TOOLS_JAR``, then a per-user cache, then (where the network
allows) downloaded once from the v1.8.0 release of tlaplus/tlaplus into that cache.
CommunityModules (IOUtils, for ``IOEnv``) is put on the class path when a
``CommunityModules*.jar`` lies beside tla2tools.jar.  TLC needs Java 11 or newer.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
import time
import urllib.request
from dataclasses import dataclass, field
from pathlib import Path

TLA_TOOLS_VERSION = "1.8.0"
RELEASE_URL = (
    f"https://github.com/tlaplus/tlaplus/releases/download/v{TLA_TOOLS_VERSION}/tla2tools.jar"
)
COMMUNITY_URL = (
    "https://github.com/tlaplus/CommunityModules/releases/download/"
    "202412190202/CommunityModules-deps.jar"
)


class TlcSetupError(RuntimeError):
    """TLC cannot be run here: no jar, no Java, or a Java that is too old."""


def cache_dir() -> Path:
    """The per-user folder that keeps a downloaded tla2tools.jar."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "demircf" / f"tla2tools-{TLA_TOOLS_VERSION}"


def find_jar(download: bool = True) -> Path:
    """The tla2tools.jar to use: ``TLA2TOOLS_JAR``, the cache, or a one-time download."""
    env = os.environ.get("TLA2TOOLS_JAR")
    if env:
        jar = Path(env)
        if not jar.is_file():
            raise TlcSetupError(f"TLA2TOOLS_JAR={env} is not a file; point it at tla2tools.jar")
        return jar
    cached = cache_dir() / "tla2tools.jar"
    if cached.is_file():
        return cached
    if download:
        try:
            cached.parent.mkdir(parents=True, exist_ok=True)
            # tla2tools.jar last: once it is in the cache, so is CommunityModules.
            for url, name in (
                (COMMUNITY_URL, "CommunityModules-deps.jar"),
                (RELEASE_URL, "tla2tools.jar"),
            ):
                part = cached.parent / (name + ".part")
                with urllib.request.urlopen(url, timeout=60) as resp, part.open("wb") as out:
                    shutil.copyfileobj(resp, out)
                part.rename(cached.parent / name)
            return cached
        except OSError:
            pass
    raise TlcSetupError(
        "TLC (tla2tools.jar, TLA+ tools v1.8.0) not found: set TLA2TOOLS_JAR to its path"
    )


def check_java() -> str:
    """The ``java`` executable, after checking that it is Java 11 or newer."""
    java = shutil.which("java")
    if java is None:
        raise TlcSetupError("TLC needs Java 11 or newer, and `java` is not on the PATH")
    out = subprocess.run([java, "-version"], capture_output=True, text=True).stderr
    match = re.search(r'version "(\d+)(?:\.(\d+))?', out)
    major = int(match.group(1)) if match else 0
    if major == 1 and match and match.group(2):
        major = int(match.group(2))
    if major < 11:
        raise TlcSetupError(f"TLC needs Java 11 or newer; `java -version` says: {out.strip()}")
    return java


def class_path(jar: Path) -> str:
    """tla2tools.jar and, when one lies beside it, the CommunityModules jar."""
    extra = sorted(jar.parent.glob("CommunityModules*.jar"))
    return os.pathsep.join(str(p) for p in [jar, *extra[:1]])


@dataclass
class TlcResult:
    """What one TLC run found, read off its output."""

    status: str  # "ok", "violation", "timeout" or "error"
    violated: str | None = None  # invariant or property; "temporal" if unnamed; "deadlock"
    distinct: int = 0
    generated: int = 0
    left: int = -1
    depth: int = 0
    seconds: float = 0.0
    output: str = ""
    coverage: dict[str, int] = field(default_factory=dict)  # action -> states it generated
    rows: set[str] = field(default_factory=set)  # "from/on/guard" of the rows TLC took
    actions: set[str] = field(default_factory=set)  # the actions TLC took
    table: set[str] = field(default_factory=set)  # every row of the table, as TLC read it

    @property
    def exhaustive(self) -> bool:
        """TLC explored every reachable state: it finished with 0 states on its queue."""
        return self.status == "ok" and self.left == 0

    def error_lines(self, limit: int = 12) -> list[str]:
        """The lines of TLC's report that say what went wrong (for a failure message)."""
        lines = self.output.splitlines()
        first = next((i for i, x in enumerate(lines) if x.startswith("Error:")), None)
        if first is None:
            return lines[-limit:]
        return lines[first : first + limit]


_STATS = re.compile(
    r"([\d,]+) states generated, ([\d,]+) distinct states found, ([\d,]+) states left"
)
_DEPTH = re.compile(r"The depth of the complete state graph search is (\d+)")
_INV = re.compile(r"Error: Invariant (\w+) is violated")
_ACTPROP = re.compile(r"Error: Action property (\w+) is violated")
_TEMPORAL = re.compile(r"Error: Temporal property (\w+) was violated")
_TEMPORALS = re.compile(r"Error: Temporal properties ([\w, ]+) were violated")
_COVER = re.compile(
    r"^<(\w+)(?: line (\d+), col (\d+) to line \d+, col \d+ of module (\w+))?"
    r"(?: \((\d+) (\d+) \d+ \d+\))?>: (\d+):(\d+)"
)
_COVER_HEAD = "The coverage statistics at"
ROW_TAG = "DEMIRCF_ROW"
TABLE_TAG = "DEMIRCF_TABLE_ROW"
ACTION_TAG = "DEMIRCF_ACTION"
_MARK = re.compile(r'^"(DEMIRCF_ROW|DEMIRCF_TABLE_ROW|DEMIRCF_ACTION) ([\w/]+)"$')
_APPLIED = re.compile(r"\b([A-Z]\w*)\(")


def _num(text: str) -> int:
    return int(text.replace(",", ""))


def _action_at(workdir: Path | None, module: str, line: int, col: int) -> str | None:
    """The operator a disjunct of Next applies, for a disjunct TLC names by its place
    (it does so for ``\\E r \\in Robots : \\E m \\in Heads(r) : RobotReceive(r, m)``: a
    bound set reads a variable).  The disjunct runs from its place to the next line that
    opens another disjunct; the action is the last operator it applies (the ones before
    it name bound sets).  None when the source is not at hand."""
    if workdir is None or not (workdir / f"{module}.tla").is_file():
        return None
    lines = (workdir / f"{module}.tla").read_text().splitlines()
    if not 0 < line <= len(lines):
        return None
    text = [lines[line - 1][col - 1 :]]
    for more in lines[line:]:
        if not more.strip() or more.lstrip().startswith(("\\/", "/\\")):
            break
        text.append(more)
    applied = _APPLIED.findall(" ".join(text))
    return applied[-1] if applied else None


def parse_coverage(text: str, workdir: Path | None = None) -> dict[str, int]:
    """The last coverage report of a ``-coverage`` run: for each action of Next, how
    many states it generated (0: never enabled in any explored state).  The actions
    are the counted entries after Init, up to the first uncounted one (an invariant)."""
    block = text.rsplit(_COVER_HEAD, 1)
    if len(block) < 2:
        return {}
    coverage: dict[str, int] = {}
    in_actions = False
    for line in block[1].splitlines():
        if not line.startswith("<"):
            continue
        cov = _COVER.match(line)
        if cov and cov.group(1) == "Init":
            in_actions = True
            continue
        if not in_actions:
            continue
        if not cov:
            break
        name, module, at_line, at_col = cov.group(1), cov.group(4), cov.group(5), cov.group(6)
        if at_line and module:
            name = _action_at(workdir, module, int(at_line), int(at_col)) or (
                f"{name}@{at_line}:{at_col}"
            )
        coverage[name] = coverage.get(name, 0) + int(cov.group(8))
    return coverage


def parse_output(
    text: str, seconds: float, timed_out: bool, workdir: Path | None = None
) -> TlcResult:
    """Turn TLC's printed report into a TlcResult."""
    res = TlcResult(status="error", seconds=seconds, output=text)
    stats = _STATS.findall(text)
    if stats:
        gen, dist, left = stats[-1]
        res.generated, res.distinct, res.left = _num(gen), _num(dist), _num(left)
    depth = _DEPTH.findall(text)
    if depth:
        res.depth = int(depth[-1])
    res.coverage = parse_coverage(text, workdir)
    for line in text.splitlines():
        mark = _MARK.match(line)
        if mark:
            tag, key = mark.groups()
            {ROW_TAG: res.rows, TABLE_TAG: res.table, ACTION_TAG: res.actions}[tag].add(key)
    if (m := _INV.search(text)) or (m := _ACTPROP.search(text)) or (m := _TEMPORAL.search(text)):
        res.status, res.violated = "violation", m.group(1)
    elif m := _TEMPORALS.search(text):
        # "Temporal properties A, B and C were violated": all of them, comma-separated.
        names = re.split(r",\s*|\s+and\s+", m.group(1).strip())
        res.status, res.violated = "violation", ",".join(n for n in names if n)
    elif "Error: Temporal properties were violated" in text:
        res.status, res.violated = "violation", "temporal"
    elif "Error: Deadlock reached" in text:
        res.status, res.violated = "violation", "deadlock"
    elif timed_out:
        res.status = "timeout"
    elif "No error has been found" in text and res.left >= 0:
        # A run stopped by its time limit says "Model checking completed. No error has
        # been found" too: only an empty queue means every reachable state was explored.
        res.status = "ok" if res.left == 0 else "timeout"
    return res


# The collector TLC asks for (it warns without it), with a young generation of a fixed
# 256 MB: TLC's states die young, and two runs at once on two cores then spend less in
# collection (spec/README.md, "What make check proves").
JVM_OPTIONS = ("-XX:+UseParallelGC", "-Xmn256m")


def tlc_command(
    java: str,
    jar: Path,
    module: Path,
    cfg: Path,
    states: str,
    *,
    workers: str = "auto",
    timeout: float | None = None,
    coverage: bool = False,
    extra: tuple[str, ...] = (),
    properties: dict[str, str] | None = None,
) -> list[str]:
    """The command line of one TLC run (`run_tlc`): ``properties`` become Java system
    properties, after the time limit's ``tlc2.TLC.stopAfter``."""
    # TLC unpacks the standard modules into a folder of java.io.tmpdir and leaves that
    # folder behind: inside ``states``, it goes when the run's temporary folder does.
    system = {"java.io.tmpdir": states}
    system |= {"tlc2.TLC.stopAfter": str(max(1, int(timeout)))} if timeout else {}
    system |= properties or {}
    # Coverage is printed every N minutes and at the end: only the end counts.
    cover = ["-coverage", "100000"] if coverage else []
    cmd = [java, *JVM_OPTIONS, *(f"-D{key}={value}" for key, value in system.items())]
    cmd += ["-cp", class_path(jar), "tlc2.TLC"]
    cmd += ["-workers", workers, "-metadir", states, "-noGenerateSpecTE", *cover]
    return [*cmd, "-config", str(cfg), *extra, module.name]


def run_tlc(
    module: Path,
    cfg: Path,
    *,
    workers: str = "auto",
    timeout: float | None = None,
    coverage: bool = False,
    extra: tuple[str, ...] = (),
    properties: dict[str, str] | None = None,
    env: dict[str, str] | None = None,
) -> TlcResult:
    """Model-check ``module`` under ``cfg`` with TLC, stopping after ``timeout`` seconds
    (the run then has states left on its queue); with ``coverage``, TLC reports how
    often each action was enabled; ``properties`` are Java system properties of TLC's
    (``tlc2.TLC.progressInterval``, ...).  TLC's state files go to a temporary folder;
    TLC runs beside the module, which should be a scratch copy of the spec."""
    jar = find_jar()
    java = check_java()
    work = module.parent
    start = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="demircf-states-") as states:
        cmd = tlc_command(
            java,
            jar,
            module,
            cfg,
            states,
            workers=workers,
            timeout=timeout,
            coverage=coverage,
            extra=extra,
            properties=properties,
        )
        try:
            proc = subprocess.run(
                cmd,
                cwd=work,
                capture_output=True,
                text=True,
                timeout=timeout + 60 if timeout else None,
                env={**os.environ, **(env or {})},
            )
            text, timed_out = proc.stdout + proc.stderr, False
        except subprocess.TimeoutExpired as exc:
            out = exc.stdout.decode() if isinstance(exc.stdout, bytes) else (exc.stdout or "")
            text, timed_out = out, True
    seconds = time.monotonic() - start
    return parse_output(text, seconds, timed_out, work)


_SANY_SEMANTIC = re.compile(
    r"line (\d+), col \d+ to line \d+, col \d+ of module (\w+)\s*\n\s*\n(.+)"
)
_SANY_LINE = re.compile(r"line (\d+)")


def sany_errors(text: str, root: str) -> list[str]:
    """The errors of a SANY report as ``file:line: message``, each once (SANY repeats a
    semantic error for every module that extends the faulty one)."""
    errors = [
        f"{m.group(2)}.tla:{m.group(1)}: {m.group(3).strip()}"
        for m in _SANY_SEMANTIC.finditer(text)
    ]
    current = root
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if line.startswith("Parsing file "):
            current = Path(line.split()[2]).name
        elif line.startswith("Lexical {error") or line.startswith("***Parse Error***"):
            after = [x for x in lines[i + 1 : i + 4] if x.strip()][:1]
            msg = line if line.startswith("Lexical") else " ".join(after) or line
            where = _SANY_LINE.search(msg)
            errors.append(f"{current}:{where.group(1) if where else '?'}: {msg.strip()}")
    if not errors and re.search(r"\*\*\* Errors: [1-9]|Fatal errors", text):
        last = [x.strip() for x in lines if x.strip()][-1:]
        errors.append(f"{current}: SANY failed: {' '.join(last)}")
    return list(dict.fromkeys(errors))


def run_sany(module: Path) -> list[str]:
    """Parse ``module`` (and what it extends) with SANY; its errors as ``file:line: text``.
    SANY exits 0 after semantic errors, so its report is read, not its exit code."""
    jar = find_jar()
    java = check_java()
    with tempfile.TemporaryDirectory(prefix="demircf-sany-") as scratch:
        scratch_option = f"-Djava.io.tmpdir={scratch}"
        proc = subprocess.run(
            [java, scratch_option, "-cp", class_path(jar), "tla2sany.SANY", module.name],
            cwd=module.parent,
            capture_output=True,
            text=True,
        )
    errors = sany_errors(proc.stdout + proc.stderr, module.name)
    if proc.returncode != 0 and not errors:
        errors.append(f"{module.name}: SANY exited with status {proc.returncode}")
    return errors
