"""The cfg `demircf replay-cex --mutant` has TLC check a mutant on
(`demircf.verify.cex.mutant_cfg`): the property the mutant violates alone, under
INVARIANTS when its model checks it as an invariant and under PROPERTIES when it is an
action property (spec/DemircfProperties.tla), the job's constraint beside the model's.

TLC is not run: `run_tlc` is replaced by a stand-in that keeps the cfg it is given."""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

import pytest

from demircf.cli.main import main
from demircf.verify import cex
from demircf.verify.cex import CexError, model_counterexample, mutant_cfg
from demircf.verify.model_cfg import parse_cfg
from demircf.verify.tlc import TlcResult
from demircf.verify.tracecheck import SPEC_DIR

MANIFEST = json.loads((SPEC_DIR / "manifest.json").read_text(encoding="utf-8"))
MODELS = {m["name"]: m for m in MANIFEST["models"]}


def _mutant(name: str) -> dict[str, Any]:
    return next(m for m in MANIFEST["mutants"] if m["name"] == name)


def _sections(model: str) -> dict[str, list[str]]:
    """A model's cfg as section -> entries (each section once in the models)."""
    return dict(parse_cfg((SPEC_DIR / MODELS[model]["cfg"]).read_text(encoding="utf-8")))


def _checked(
    monkeypatch: pytest.MonkeyPatch, mutant: str, out: Path
) -> list[tuple[str, list[str]]]:
    """The sections of the cfg TLC is given for `mutant`; the stand-in for TLC reports a
    violation of the mutant's property and writes an empty counterexample."""
    seen: dict[str, str] = {}

    def fake_tlc(module: Path, cfg: Path, **options: Any) -> TlcResult:
        # One worker: the counterexample is then the same every run.
        assert options.get("workers") == "1"
        seen["cfg"] = cfg.read_text(encoding="utf-8")
        out.write_text("{}", encoding="utf-8")
        return TlcResult(status="violation", violated=_mutant(mutant)["violates"])

    monkeypatch.setattr(cex, "run_tlc", fake_tlc)
    model_counterexample(mutant, out)
    return parse_cfg(seen["cfg"])


def _once(sections: list[tuple[str, list[str]]]) -> None:
    names = [name for name, _ in sections]
    assert len(names) == len(set(names)), f"a section twice: {names}"


def test_an_invariant_is_checked_alone_under_invariants(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    # auction_while_busy violates OneExclusiveRole, an invariant of a2_loss.
    model = _sections("a2_loss")
    assert "OneExclusiveRole" in model["INVARIANTS"] and model["PROPERTIES"]
    sections = _checked(monkeypatch, "auction_while_busy", tmp_path / "cex.json")
    checked = dict(sections)
    assert checked["INVARIANTS"] == ["OneExclusiveRole"]
    assert "PROPERTIES" not in checked
    assert {k: v for k, v in checked.items() if k != "INVARIANTS"} == {
        k: v for k, v in model.items() if k not in ("INVARIANTS", "PROPERTIES")
    }
    _once(sections)


def test_an_action_property_is_checked_alone_under_properties(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    # holder_rival_ignores_coalition violates WarnedTeammatesStay, an action property
    # ([][A]_v) of the guided model f_joiner_rival, under the job's constraint InFlight6.
    model = _sections("f_joiner_rival")
    assert "WarnedTeammatesStay" in model["PROPERTIES"]
    sections = _checked(monkeypatch, "holder_rival_ignores_coalition", tmp_path / "cex.json")
    checked = dict(sections)
    assert checked["PROPERTIES"] == ["WarnedTeammatesStay"]
    assert "INVARIANTS" not in checked
    assert checked["CONSTRAINTS"] == ["GuideJoinerRival", "InFlight6"]
    assert checked["CONSTANTS"] == model["CONSTANTS"] and checked["VIEW"] == model["VIEW"]
    _once(sections)


def test_a_constraint_is_added_to_a_model_without_one() -> None:
    job = _mutant("join_without_resync")
    cfg = (SPEC_DIR / MODELS[job["model"]]["cfg"]).read_text(encoding="utf-8")
    assert "CONSTRAINTS" not in dict(parse_cfg(cfg))
    checked = dict(parse_cfg(mutant_cfg(job, cfg, MODELS[job["model"]]["cfg"])))
    assert checked["CONSTRAINTS"] == [job["constraint"]]
    assert checked["INVARIANTS"] == [job["violates"]]


@pytest.mark.parametrize(
    "job",
    [m for m in MANIFEST["mutants"] if "module" not in MODELS[m["model"]]],
    ids=lambda m: m["name"],
)
def test_every_mutant_of_demircf_has_its_property_in_its_model(job: dict[str, Any]) -> None:
    cfg = (SPEC_DIR / MODELS[job["model"]]["cfg"]).read_text(encoding="utf-8")
    model = _sections(job["model"])
    checked = dict(parse_cfg(mutant_cfg(job, cfg, MODELS[job["model"]]["cfg"])))
    (section,) = (s for s in ("INVARIANTS", "PROPERTIES") if s in checked)
    assert checked[section] == [job["violates"]]
    assert job["violates"] in model[section]


def test_a_property_the_model_does_not_check_is_named(tmp_path: Path) -> None:
    job = {"name": "made_up", "model": "d_crash", "violates": "TakeoversGoCheaper"}
    cfg = (SPEC_DIR / MODELS["d_crash"]["cfg"]).read_text(encoding="utf-8")
    with pytest.raises(CexError, match=r"mutant made_up: 'TakeoversGoCheaper' is neither"):
        mutant_cfg(job, cfg, MODELS["d_crash"]["cfg"])


def test_the_command_names_the_job_and_the_property(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = tmp_path / "spec"
    shutil.copytree(SPEC_DIR, spec)
    manifest = json.loads((spec / "manifest.json").read_text(encoding="utf-8"))
    manifest["mutants"].append(
        {**_mutant("takeover_by_costlier"), "name": "made_up", "model": "d_crash"}
    )
    (spec / "manifest.json").write_text(json.dumps(manifest), encoding="utf-8")
    monkeypatch.setattr(cex, "SPEC_DIR", spec)
    assert main(["replay-cex", str(tmp_path / "cex.json"), "--mutant", "made_up"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("demircf replay-cex: mutant made_up: 'TakeoversGoCheaper'")
    assert "models/d_crash.cfg" in err and "Traceback" not in err


def test_a_mutant_of_another_module_is_refused(tmp_path: Path) -> None:
    with pytest.raises(CexError, match=r"brigade_forgets_who_agreed: .*MCDemircfBrigade\.tla"):
        model_counterexample("brigade_forgets_who_agreed", tmp_path / "cex.json")


def test_an_edit_whose_text_is_not_in_the_spec_once_is_named(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    """As `make check` does (demircf.verify.jobs.apply_edits), a mutant's `find` text must
    occur exactly once: an edit that matches nothing, or twice, names the mutant and
    the file instead of checking the unmutated spec or a half-mutated one."""
    spec = tmp_path / "spec"
    shutil.copytree(SPEC_DIR, spec)
    manifest = json.loads((spec / "manifest.json").read_text(encoding="utf-8"))
    job = _mutant("takeover_by_costlier")
    edit = {**job["edits"][0], "find": "no such text in the spec"}
    twice = {**job["edits"][0], "find": "\n"}
    manifest["mutants"] += [
        {**job, "name": "matches_nothing", "edits": [edit]},
        {**job, "name": "matches_twice", "edits": [twice]},
    ]
    (spec / "manifest.json").write_text(json.dumps(manifest), encoding="utf-8")
    monkeypatch.setattr(cex, "SPEC_DIR", spec)
    with pytest.raises(CexError, match=r"matches_nothing: its edit's `find` text occurs 0 "):
        model_counterexample("matches_nothing", tmp_path / "cex.json")
    with pytest.raises(CexError, match=r"matches_twice: its edit's `find` text occurs \d+ "):
        model_counterexample("matches_twice", tmp_path / "cex.json")
