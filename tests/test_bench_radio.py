"""bench/radio_budget.py: the quick run writes its rows, and the brigade stays frugal."""

from __future__ import annotations

import json
from pathlib import Path

from bench import radio_budget


def test_quick_run_writes_rows_and_the_brigade_sends_each_robot_a_task_about_twice(
    tmp_path: Path,
) -> None:
    out = tmp_path / "radio.json"
    assert radio_budget.main(["--quick", "--no-progress", "--json", str(out)]) == 0
    rows = {r["scenario"]: r for r in json.loads(out.read_text())["rows"]}
    assert set(rows) == set(radio_budget.QUICK)
    ref = rows["reference"]
    achieved = int(ref["tasks"].split("/")[0])
    # The news and its answer per pair, plus the copies to R3 before it is believed
    # failed: the old brigade re-sent every task every period (474 copies).
    assert ref["copies_by_type"]["ACHIEVED"] <= 2 * (ref["robots"] - 1) * achieved
    assert ref["bytes_on_air"] == ref["frames"] * 32


def test_an_unknown_scenario_is_a_clear_error(capsys) -> None:
    assert radio_budget.main(["--scenario", "nope", "--no-progress"]) == 2
    assert "no scenario 'nope'" in capsys.readouterr().err
