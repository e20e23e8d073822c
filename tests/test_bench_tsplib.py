"""bench/tsp_table.py, the Table 5.1 comparison: its rows, outputs and exit statuses."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from bench.tsp_table import TOLERANCE_PERCENT, main

INSTANCES = {"att48", "eil51", "berlin52", "eil101"}


def test_the_table_matches_the_thesis_and_writes_json_and_csv(
    tsplib_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out_json, out_csv = tmp_path / "t.json", tmp_path / "t.csv"
    assert main(["--data", str(tsplib_dir), "--json", str(out_json), "--csv", str(out_csv)]) == 0
    assert "berlin52" in capsys.readouterr().out
    records = json.loads(out_json.read_text())
    assert {r["instance"] for r in records} == INSTANCES
    for record in records:
        assert abs(record["fac_vs_thesis"]) <= TOLERANCE_PERCENT
        assert record["fac_improved"] <= record["fac"]
        assert record["optimum"] < record["fac_improved"]
    with out_csv.open(newline="") as handle:
        assert [row["instance"] for row in csv.DictReader(handle)] == [
            r["instance"] for r in records
        ]


def test_a_folder_without_the_instances_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["--data", str(tmp_path)]) == 2
    assert "bench/tsp_table.py" in capsys.readouterr().err
