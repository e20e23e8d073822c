"""The DPTSS benchmark's random missions and command line (no timing is asserted)."""

from __future__ import annotations

import json
import random
from pathlib import Path

import pytest

from bench.dptss_speed import main, random_beliefs, random_mission


def test_random_missions_are_reproducible_dags_of_the_asked_size() -> None:
    first = random_mission(50, random.Random(3))
    assert len(first.tasks) == 50
    assert len(first.topological_order()) == 50
    assert first == random_mission(50, random.Random(3))
    assert first != random_mission(50, random.Random(4))


def test_random_beliefs_start_with_a_fifth_achieved() -> None:
    rng = random.Random(1)
    beliefs = random_beliefs(random_mission(100, rng), rng)
    assert sum(state == "achieved" for state in beliefs.states.values()) == 20


def test_the_command_line_prints_the_table_and_writes_json(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "dptss.json"
    assert main(["--sizes", "10", "--rule", "mslk", "--repeat", "1", "--json", str(out)]) == 0
    assert "MSLK" in capsys.readouterr().out
    record = json.loads(out.read_text())
    assert [(row["tasks"], row["rule"]) for row in record["rows"]] == [(10, "MSLK")]
    assert record["rows"][0]["median_us"] > 0


def test_bad_sizes_are_refused() -> None:
    assert main(["--sizes", "0"]) == 2
