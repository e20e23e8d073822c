"""Shared fixtures: the TLA+ tools for the tests that run TLC or SANY, and the TSPLIB data.

These fixtures are the only place that decides whether TLC or the TSPLIB instances are
there (tests/test_no_silent_skips.py holds every other test file to it).  Without them
a test is skipped, but under CI=true it fails: CI must run every check.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import NoReturn

import pytest

from demircf.verify.tlc import TlcSetupError, check_java, find_jar

TSPLIB_DIR = Path(__file__).resolve().parents[2] / "shared" / "data" / "tsplib"
"""The TSPLIB instances, in the shared data folder beside the checkout."""
THESIS_INSTANCES = ("att48", "eil51", "berlin52", "eil101")
"""The instances of the thesis's Table 5.1, which the TSPLIB tests load."""


def in_ci() -> bool:
    """The run is a CI run: ``CI`` is set to 1, true or yes."""
    return os.environ.get("CI", "").lower() in ("1", "true", "yes")


def unavailable(what: str, reason: str) -> NoReturn:
    """Skip the test for want of ``what`` (TLC, the TSPLIB data); under CI=true fail it.

    The one place a test is skipped for a missing tool or data set; ``reason`` is put on
    one line."""
    reason = " ".join(reason.split())
    if in_ci():
        pytest.fail(f"CI=true needs {what}: {reason}", pytrace=False)
    pytest.skip(reason)


@pytest.fixture(scope="session")
def tlc() -> Path:
    """tla2tools.jar, found as the project finds it (``TLA2TOOLS_JAR``, then the per-user
    cache; no download), with Java 11+ checked.  Every test that runs TLC or SANY uses
    it, as an argument or through ``pytest.mark.usefixtures("tlc")``."""
    try:
        jar = find_jar(download=False)
        check_java()
    except TlcSetupError as exc:
        reason = str(exc)
    else:
        return jar
    unavailable("TLC", reason)  # out of the except: the report is the reason alone


@pytest.fixture(scope="session")
def tsplib_dir() -> Path:
    """The folder of the thesis's TSPLIB instances, every one of them checked present."""
    missing = [n for n in THESIS_INSTANCES if not (TSPLIB_DIR / f"{n}.tsp").is_file()]
    if missing:
        files = ", ".join(f"{n}.tsp" for n in missing)
        unavailable("the TSPLIB data", f"TSPLIB instances {files} not found in {TSPLIB_DIR}")
    return TSPLIB_DIR


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Mark every test that uses the `tlc` fixture `tlc`, so that a run may leave the
    TLC tests out by name (``-m "not tlc"``, as `make mutate` does) rather than skip them."""
    for item in items:
        if "tlc" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.tlc)
