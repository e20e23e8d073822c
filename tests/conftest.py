"""Shared fixtures: the TLA+ tools for the tests that run TLC or SANY."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from demircf.verify.tlc import TlcSetupError, check_java, find_jar


@pytest.fixture(scope="session")
def tlc() -> Path:
    """tla2tools.jar, with Java 11+ checked.  Without them the test is skipped, but
    under CI=true it fails: CI must run every check."""
    try:
        jar = find_jar(download=False)
        check_java()
    except TlcSetupError as exc:
        if os.environ.get("CI", "").lower() in ("1", "true", "yes"):
            pytest.fail(f"CI=true needs TLC: {exc}")
        pytest.skip(str(exc))
    return jar
