"""No silent skips: only conftest.py decides whether TLC or the TSPLIB data are there.

Its fixtures (``tlc``, ``tsplib_dir``) skip a test without them, but under CI=true they
fail it.  A test file that skips by itself on TLC, Java or the TSPLIB data bypasses that
rule and lets a CI run pass without the check.  This test reads every tests/*.py with
``ast`` and reports such skips, and the places that look for TLC themselves.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

TESTS = Path(__file__).parent

ALLOWED = {("conftest.py", "unavailable"), ("conftest.py", "tlc"), ("conftest.py", "tsplib_dir")}
"""(file, function) pairs that may skip for a missing tool or data set: the helper and
the fixtures of conftest.py."""

TOPIC = re.compile(r"tlc|tla2tools|java|tsplib", re.IGNORECASE)
"""What a skip about TLC or the TSPLIB data mentions, in its condition or reason."""

SKIPS = {"skip", "skipif"}
"""``pytest.skip(...)``, ``pytest.mark.skip(...)``, ``pytest.mark.skipif(...)``."""


def _called(func: ast.expr) -> str | None:
    if isinstance(func, ast.Attribute):
        return func.attr
    if isinstance(func, ast.Name):
        return func.id
    return None


def _const(node: ast.expr | None) -> object:
    return node.value if isinstance(node, ast.Constant) else None


class _Scanner(ast.NodeVisitor):
    def __init__(self, source: str, filename: str) -> None:
        self.source = source
        self.filename = filename
        self.where: list[str] = []
        self.found: list[tuple[str, int, str]] = []
        # A skip's condition may name a module-level value or function: read it too.
        self.defined: dict[str, str] = {}
        for node in ast.parse(source).body:
            text = ast.get_source_segment(source, node) or ""
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                self.defined[node.name] = text
            elif isinstance(node, (ast.Assign, ast.AnnAssign)):
                targets = node.targets if isinstance(node, ast.Assign) else [node.target]
                for target in targets:
                    for name in ast.walk(target):
                        if isinstance(name, ast.Name):
                            self.defined[name.id] = text

    def _allowed(self) -> bool:
        return any((self.filename, name) in ALLOWED for name in self.where)

    def _report(self, node: ast.AST, what: str) -> None:
        if not self._allowed():
            self.found.append((self.filename, getattr(node, "lineno", 0), what))

    def visit_FunctionDef(self, node: ast.FunctionDef | ast.AsyncFunctionDef) -> None:
        # Decorators belong to the enclosing scope; the body to the function.
        for decorator in node.decorator_list:
            self.visit(decorator)
        self.where.append(node.name)
        for child in [node.args, *node.body]:
            self.visit(child)
        self.where.pop()

    def visit_AsyncFunctionDef(self, node: ast.AsyncFunctionDef) -> None:
        self.visit_FunctionDef(node)

    def visit_Call(self, node: ast.Call) -> None:
        called = _called(node.func)
        args = [*node.args, *(k.value for k in node.keywords)]
        if called in SKIPS:
            text = ast.get_source_segment(self.source, node) or ""
            names = {n.id for arg in args for n in ast.walk(arg) if isinstance(n, ast.Name)}
            text += "".join(self.defined.get(name, "") for name in sorted(names))
            if TOPIC.search(text):
                self._report(node, f"{called} about TLC or the TSPLIB data")
        elif called == "which" and node.args and _const(node.args[0]) == "java":
            self._report(node, 'which("java") decides whether TLC is there')
        elif called in ("get", "getenv") and node.args and _const(node.args[0]) == "TLA2TOOLS_JAR":
            self._report(node, "reads TLA2TOOLS_JAR to decide whether TLC is there")
        self.generic_visit(node)

    def visit_Subscript(self, node: ast.Subscript) -> None:
        if isinstance(node.ctx, ast.Load) and _const(node.slice) == "TLA2TOOLS_JAR":
            self._report(node, "reads TLA2TOOLS_JAR to decide whether TLC is there")
        self.generic_visit(node)


def silent_skips(source: str, filename: str) -> list[tuple[str, int, str]]:
    """(file, line, what) of each skip about TLC, Java or the TSPLIB data, and of each
    look for TLC, outside conftest.py's helper and fixtures."""
    scanner = _Scanner(source, filename)
    scanner.visit(ast.parse(source, filename))
    return scanner.found


def test_no_test_file_decides_for_itself_whether_tlc_or_tsplib_is_there() -> None:
    files = sorted(TESTS.glob("*.py"))
    assert TESTS / "conftest.py" in files and len(files) > 10
    found = [hit for path in files for hit in silent_skips(path.read_text(), path.name)]
    assert not found, "skip through conftest.py's fixtures (tlc, tsplib_dir): " + "; ".join(
        f"{file}:{line}: {what}" for file, line, what in found
    )


def test_the_allowed_places_exist_in_conftest() -> None:
    """The allow-list names real functions of conftest.py: it cannot go stale unseen."""
    tree = ast.parse((TESTS / "conftest.py").read_text())
    functions = {n.name for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)}
    assert {name for file, name in ALLOWED if file == "conftest.py"} <= functions


SEEDED = [
    (
        "decorator",
        """import os
import pytest


@pytest.mark.skipif(not os.environ.get("X"), reason="TLC: set the jar")
def test_a() -> None:
    pass
""",
        5,
    ),
    (
        "module mark",
        """import pytest

pytestmark = pytest.mark.skipif(True, reason="the TSPLIB data are not present")
""",
        3,
    ),
    (
        "call in a test",
        """import pytest


def test_a() -> None:
    if True:
        pytest.skip("set tla2tools")
""",
        6,
    ),
    (
        "condition named at module level",
        """import os
import pytest

HAVE = bool(os.environ.get("JAVA_HOME"))


@pytest.mark.skipif(not HAVE, reason="no tools")
def test_a() -> None:
    pass
""",
        7,
    ),
    (
        "condition a module function",
        """import os
import pytest


def _ready() -> bool:
    return bool(os.environ.get("TLC_JAR"))


@pytest.mark.skipif(not _ready(), reason="not ready")
def test_a() -> None:
    pass
""",
        9,
    ),
    (
        "which java",
        """import shutil

JAVA = shutil.which("java")
""",
        3,
    ),
    (
        "TLA2TOOLS_JAR read",
        """import os

JAR = os.environ["TLA2TOOLS_JAR"]
""",
        3,
    ),
]


@pytest.mark.parametrize(("case", "source", "line"), SEEDED, ids=[c for c, _, _ in SEEDED])
def test_the_scan_reports_a_seeded_skip_at_its_file_and_line(
    case: str, source: str, line: int
) -> None:
    found = silent_skips(source, "test_seeded.py")
    assert [(file, at) for file, at, _ in found][:1] == [("test_seeded.py", line)], (case, found)


def test_the_scan_reports_a_seeded_skip_in_a_real_test_file() -> None:
    """A real test file, with a skipif on TLA2TOOLS_JAR put back, fails the scan."""
    path = TESTS / "test_trace_check.py"
    source = path.read_text().replace(
        "\ndef test_the_warning_schedule_validates_on_the_real_agent(",
        '\n@pytest.mark.skipif(not os.environ.get("TLA2TOOLS_JAR"), reason="TLC: set it")'
        "\ndef test_the_warning_schedule_validates_on_the_real_agent(",
        1,
    )
    assert source != path.read_text()
    line = source.splitlines().index(
        '@pytest.mark.skipif(not os.environ.get("TLA2TOOLS_JAR"), reason="TLC: set it")'
    )
    found = silent_skips(source, path.name)
    assert {(file, at) for file, at, _ in found} == {(path.name, line + 1)}, found


def test_the_scan_leaves_other_skips_and_conftest_helpers_alone() -> None:
    other = """import importlib.util
import pytest


@pytest.mark.skipif(importlib.util.find_spec("ray") is None, reason="ray is not installed")
def test_a() -> None:
    pass
"""
    assert silent_skips(other, "test_other.py") == []
    helper = """import pytest


def unavailable(what: str, reason: str) -> None:
    pytest.skip(f"TLC: {reason}")


def elsewhere() -> None:
    pytest.skip("TLC is not there")
"""
    assert silent_skips(helper, "conftest.py") == [
        ("conftest.py", 9, "skip about TLC or the TSPLIB data")
    ]
    # The same helper in a test file is not the fixture: it is reported.
    assert [at for _, at, _ in silent_skips(helper, "test_other.py")] == [5, 9]
