"""bench/deploy.py: one case three ways, its table and its plot (issue 28)."""

from __future__ import annotations

from pathlib import Path

import pytest

from bench.deploy import main, measure, plot, render

pytestmark = pytest.mark.deploy


def test_one_case_three_ways(tmp_path: Path) -> None:
    rows = measure([("heavy_box", 1, None, 2)], progress=False)
    assert [r["mode"] for r in rows] == ["in-process", "loopback", "launched"]
    assert all(r["completed"] for r in rows)
    assert len({r["sim_time_s"] for r in rows}) == 1
    launched = rows[2]
    assert launched["processes"] == 3
    assert launched["latency_ms_median"] > 0 and launched["decision_ms_p99"] > 0
    assert launched["rss_mib_per_agent"] > 10
    table = render(rows)
    assert "launched: 1/1 runs completed" in table
    plot(rows, tmp_path / "deploy.png")
    assert (tmp_path / "deploy.png").stat().st_size > 1000


def test_unknown_scenarios_and_bad_losses_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--scenarios", "nope", "--team"]) == 2
    assert "no scenario nope" in capsys.readouterr().err
    assert main(["--losses", "1.5"]) == 2
    assert "not in [0, 1]" in capsys.readouterr().err
