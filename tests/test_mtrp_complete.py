"""bench/mtrp_complete.py (issue 29, item 5): its instance families, a small campaign, the
page rendered again from its JSON, and its errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from bench import mtrp_complete
from bench.mtrp_complete import FAMILIES, family_instance


@pytest.mark.parametrize("family", FAMILIES)
def test_a_family_draws_the_same_instance_from_one_seed(family: str) -> None:
    one = family_instance(family, 4, 6, 1, seed=3)
    two = family_instance(family, 4, 6, 1, seed=3)
    other = family_instance(family, 4, 6, 1, seed=4)
    assert one.key == f"{family}-r4-t6-1"
    assert np.array_equal(one.starts, two.starts) and np.array_equal(one.points, two.points)
    assert not np.array_equal(one.points, other.points)
    assert one.starts.shape == (4, 2) and one.points.shape == (6, 2)
    assert (one.points >= 0).all() and (one.points <= 100).all()


def test_the_families_stress_what_they_name() -> None:
    lattice = family_instance("lattice", 10, 20, 0, seed=1)
    assert (np.mod(lattice.points, 10.0) == 0).all() and (np.mod(lattice.starts, 10.0) == 0).all()
    spot = family_instance("one-spot", 10, 20, 0, seed=1)
    assert (spot.starts == spot.starts[0]).all()
    on = family_instance("on-targets", 10, 20, 0, seed=1)
    assert all(any((s == p).all() for p in on.points) for s in on.starts)
    with pytest.raises(ValueError, match="unknown family"):
        family_instance("nowhere", 2, 2, 0, seed=1)


def test_a_small_campaign_finishes_and_its_page_is_rendered_again(tmp_path: Path) -> None:
    stored = tmp_path / "runs.json"
    args = ["--families", "one-spot", "lattice", "--robots", "3", "--targets", "4"]
    args += ["--instances", "1", "--no-progress", "--out", str(tmp_path), "--json", str(stored)]
    assert mtrp_complete.main(args) == 0
    page = (tmp_path / "mtrp_complete.md").read_text(encoding="utf-8")
    assert "| one-spot | headless | 3 | 1/1 | 1/1 | 1/1 |" in page
    assert "All: 6/6 finished." in page
    again = tmp_path / "again"
    assert mtrp_complete.main([*args, "--replay", str(stored), "--render-to", str(again)]) == 0
    assert (again / "mtrp_complete.md").read_text(encoding="utf-8") == page
    record = json.loads(stored.read_text(encoding="utf-8"))
    record["runs"][0]["finished"] = False
    stored.write_text(json.dumps(record), encoding="utf-8")
    assert mtrp_complete.main(["--replay", str(stored), "--render-to", str(again)]) == 1
    assert "Unfinished: one-spot-r3-t4-0 cc headless" in (again / "mtrp_complete.md").read_text()


def test_bad_input_is_a_clear_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert mtrp_complete.main(["--replay", str(tmp_path / "none.json")]) == 2
    assert "none.json: not a --json file" in capsys.readouterr().err
    assert mtrp_complete.main(["--render-to", str(tmp_path)]) == 2
    assert "--render-to needs --replay" in capsys.readouterr().err
    assert mtrp_complete.main(["--page", "../x.md", "--out", str(tmp_path)]) == 2
    assert "is not a file name ending in .md" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exit_:
        mtrp_complete.main(["--families", "nowhere"])
    assert exit_.value.code == 2
