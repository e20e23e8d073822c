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
            for url, name in (
                (RELEASE_URL, "tla2tools.jar"),
                (COMMUNITY_URL, "CommunityModules-deps.jar"),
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
    violated: str | None = None  # invariant or property name, "temporal", "deadlock"
    distinct: int = 0
    generated: int = 0
    left: int = -1
    depth: int = 0
    seconds: float = 0.0
    output: str = ""
    coverage: dict[str, int] = field(default_factory=dict)

    @property
    def exhaustive(self) -> bool:
        """TLC explored every reachable state: it finished with 0 states on its queue."""
        return self.status == "ok" and self.left == 0


_STATS = re.compile(
    r"([\d,]+) states generated, ([\d,]+) distinct states found, ([\d,]+) states left"
)
_DEPTH = re.compile(r"The depth of the complete state graph search is (\d+)")
_INV = re.compile(r"Error: Invariant (\w+) is violated")
_ACTPROP = re.compile(r"Error: Action property (\w+) is violated")
_COVER = re.compile(
    r"^<(\w+)(?:\([^)]*\))? line \d+, col \d+ to line \d+, col \d+ of module \w+>: (\d+):(\d+)"
)


def _num(text: str) -> int:
    return int(text.replace(",", ""))


def parse_output(text: str, seconds: float, timed_out: bool) -> TlcResult:
    """Turn TLC's printed report into a TlcResult."""
    res = TlcResult(status="error", seconds=seconds, output=text)
    stats = _STATS.findall(text)
    if stats:
        gen, dist, left = stats[-1]
        res.generated, res.distinct, res.left = _num(gen), _num(dist), _num(left)
    depth = _DEPTH.findall(text)
    if depth:
        res.depth = int(depth[-1])
    for line in text.splitlines():
        cov = _COVER.match(line)
        if cov:
            res.coverage[cov.group(1)] = res.coverage.get(cov.group(1), 0) + int(cov.group(3))
    if (m := _INV.search(text)) or (m := _ACTPROP.search(text)):
        res.status, res.violated = "violation", m.group(1)
    elif "Error: Temporal properties were violated" in text:
        res.status, res.violated = "violation", "temporal"
    elif "Error: Deadlock reached" in text:
        res.status, res.violated = "violation", "deadlock"
    elif timed_out:
        res.status = "timeout"
    elif "No error has been found" in text:
        # A run stopped by its time limit says so too: only an empty queue is exhaustive.
        res.status = "ok" if res.left == 0 or "Model checking completed" in text else "timeout"
    return res


def run_tlc(
    module: Path,
    cfg: Path,
    *,
    workers: str = "auto",
    timeout: float | None = None,
    extra: tuple[str, ...] = (),
    env: dict[str, str] | None = None,
) -> TlcResult:
    """Model-check ``module`` under ``cfg`` with TLC, stopping after ``timeout`` seconds;
    its state files go to a ``states`` folder beside the module (a scratch copy)."""
    jar = find_jar()
    java = check_java()
    work = module.parent
    stop = [f"-Dtlc2.TLC.stopAfter={int(timeout)}"] if timeout else []
    cmd = [
        java,
        "-XX:+UseParallelGC",
        *stop,
        "-cp",
        class_path(jar),
        "tlc2.TLC",
        "-workers",
        workers,
        "-metadir",
        str(work / "states"),
        "-config",
        str(cfg),
        *extra,
        module.name,
    ]
    start = time.monotonic()
    try:
        proc = subprocess.run(
            cmd,
            cwd=work,
            capture_output=True,
            text=True,
            timeout=timeout + 30 if timeout else None,
            env={**os.environ, **(env or {})},
        )
        text, timed_out = proc.stdout + proc.stderr, False
    except subprocess.TimeoutExpired as exc:
        out = exc.stdout.decode() if isinstance(exc.stdout, bytes) else (exc.stdout or "")
        text, timed_out = out, True
    seconds = time.monotonic() - start
    return parse_output(text, seconds, timed_out)


_SANY_ERR = re.compile(r"line (\d+), col(?:umn)? (\d+)")


def run_sany(module: Path) -> list[str]:
    """Parse ``module`` (and what it extends) with SANY; its errors as ``file:line: text``."""
    jar = find_jar()
    java = check_java()
    proc = subprocess.run(
        [java, "-cp", class_path(jar), "tla2sany.SANY", module.name],
        cwd=module.parent,
        capture_output=True,
        text=True,
    )
    text = proc.stdout + proc.stderr
    errors: list[str] = []
    current = module.name
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if line.startswith("Parsing file "):
            current = Path(line.split()[2]).name
        if "rror" in line and not line.startswith("*** Errors: 0"):
            loc = _SANY_ERR.search(line) or next(
                (_SANY_ERR.search(x) for x in lines[i + 1 : i + 4] if _SANY_ERR.search(x)), None
            )
            where = f"{current}:{loc.group(1)}" if loc else current
            errors.append(f"{where}: {line.strip()}")
    if proc.returncode != 0 and not errors:
        errors.append(f"{module.name}: SANY failed: {text.strip().splitlines()[-1:]}")
    return errors
