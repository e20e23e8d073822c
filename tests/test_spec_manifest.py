"""The check manifest and the mutation mechanism, without running the checker."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

from demircf.mission import TASK_STATES

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "spec"
spec = importlib.util.spec_from_file_location("check_models", ROOT / "scripts" / "check_models.py")
assert spec and spec.loader
check_models = importlib.util.module_from_spec(spec)
sys.modules["check_models"] = check_models
spec.loader.exec_module(check_models)


def manifest() -> dict:
    return json.loads((SPEC / "manifest.json").read_text())


def test_every_mutant_edit_matches_the_spec_exactly_once() -> None:
    m = manifest()
    for mutant in m["mutants"] + [lv for lv in m["liveness"] if "edits" in lv]:
        for edit in mutant["edits"]:
            text = (SPEC / edit["file"]).read_text()
            assert text.count(edit["find"]) == 1, (mutant["name"], edit["find"])


def test_every_mutant_names_a_property_the_models_check() -> None:
    for mutant in manifest()["mutants"]:
        cfg = (SPEC / check_models.cfg_of(manifest(), mutant["model"])).read_text()
        assert mutant["violates"] in cfg, mutant["name"]


def test_every_reachability_predicate_is_defined_in_the_checking_module() -> None:
    mc = (SPEC / "MCDemircf.tla").read_text()
    for witness in manifest()["reachability"]:
        assert f"\n{witness['invariant']} ==" in mc


def test_prepare_applies_the_mutation_and_replaces_the_invariants(tmp_path: Path) -> None:
    job = check_models.Job(
        "reach",
        "x",
        "models/c_heterogeneous.cfg",
        10,
        ("NeverAchieved",),
        "NeverAchieved",
        {
            "edits": [
                {"file": "DemircfRoles.tla", "find": '|-> "bidder"', "replace": '|-> "bidder2"'}
            ]
        },
    )
    cfg = check_models.prepare(job, tmp_path)
    text = cfg.read_text()
    assert "INVARIANTS\n    NeverAchieved\n" in text and "TypeOK" not in text
    assert "PROPERTY" not in text
    assert '"bidder2"' in (tmp_path / "DemircfRoles.tla").read_text()


def test_a_mutant_whose_text_is_missing_is_a_clear_error(tmp_path: Path) -> None:
    edit = {"file": "Demircf.tla", "find": "no such text", "replace": ""}
    job = check_models.Job(
        "mutant", "m", "models/a_two_robots_loss.cfg", 10, (), "TypeOK", {"edits": [edit]}
    )
    with pytest.raises(SystemExit, match="occurs 0 times"):
        check_models.prepare(job, tmp_path)


def test_every_table_row_starts_in_a_state_the_mission_model_knows() -> None:
    """The spec's task states and the mission model's precinfo states are the same ten."""
    fsm = (SPEC / "DemircfTaskFSM.tla").read_text()
    rows = [line.strip() for line in fsm.splitlines() if line.strip().startswith('R("')]
    assert len(rows) > 100
    for row in rows:
        assert row[3:].split('"', 1)[0] in TASK_STATES, row


def test_every_guide_is_defined_in_the_checking_module() -> None:
    mc = (SPEC / "MCDemircf.tla").read_text()
    m = manifest()
    for entry in m["reachability"] + m["mutants"]:
        if "constraint" in entry:
            assert f"\n{entry['constraint']} ==" in mc, entry


def test_prepare_adds_the_guiding_constraint(tmp_path: Path) -> None:
    job = check_models.Job(
        "reach",
        "x",
        "models/b_coalition_crash.cfg",
        10,
        ("NeverCoalitionAchieves",),
        "NeverCoalitionAchieves",
        constraint="GuideCoalition",
    )
    cfg = check_models.prepare(job, tmp_path).read_text()
    assert "CONSTRAINT GuideCoalition\nINVARIANTS\n    NeverCoalitionAchieves\n" in cfg


def test_judge_requires_exhaustion_where_the_manifest_asks_for_it() -> None:
    bounded = check_models.Job("model", "d", "models/d_one_task_exhaustive.cfg", 10)
    exhaustive = check_models.Job(
        "model", "d", "models/d_one_task_exhaustive.cfg", 10, exhaustive=True
    )
    assert check_models.judge(bounded, "max_states_exceeded", None)[0]
    assert not check_models.judge(exhaustive, "max_states_exceeded", None)[0]
    assert check_models.judge(exhaustive, "ok", None) == (True, "exhausted")


def test_judge_wants_the_named_violation() -> None:
    reach = check_models.Job("reach", "r", "models/c_heterogeneous.cfg", 10, (), "NeverAchieved")
    assert check_models.judge(reach, "invariant_violated", "NeverAchieved")[0]
    assert not check_models.judge(reach, "invariant_violated", "TypeOK")[0]
    assert not check_models.judge(reach, "ok", None)[0]


def test_liveness_jobs_check_the_liveness_spec(tmp_path: Path) -> None:
    job = next(j for j in check_models.load_jobs(manifest(), {"live"}) if j.mutation is None)
    cfg = check_models.prepare(job, tmp_path).read_text()
    assert "SPECIFICATION LivenessSpec\n" in cfg and "VIEW" not in cfg
    assert "PROPERTIES\n    AchievableTasksAchieved\n" in cfg


def test_liveness_jobs_run_only_when_asked_for() -> None:
    assert all(j.kind != "live" for j in check_models.load_jobs(manifest(), None))
    assert {j.kind for j in check_models.load_jobs(manifest(), {"live"})} == {"live"}
