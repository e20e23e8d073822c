"""The check manifest and the runner's logic (demircf.verify), without TLC:
what each job checks, how a mutant edits the spec, and how a run is judged (on
outputs TLC printed, fixtures/tlc/)."""

from __future__ import annotations

import json
import re
import shutil
from dataclasses import replace
from pathlib import Path

import pytest

from demircf.mission.model import TASK_STATES
from demircf.verify.check_run import CheckOptions, CheckSetupError, run_check
from demircf.verify.jobs import prepare, tlc_options
from demircf.verify.manifest import load_jobs, load_manifest, select_jobs, update_pins
from demircf.verify.model_cfg import cfg_entries, job_cfg, parse_cfg, render_cfg
from demircf.verify.spec_coverage import CoverageSetupError, ModelCoverage, instrument
from demircf.verify.subsumption import budget_misreads
from demircf.verify.tlc import parse_output, tlc_command
from demircf.verify.tlc_job import KINDS, ROOT_COVERED, ManifestError, TlcJob
from demircf.verify.verdicts import failure_details, judge

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "spec"
FIXTURES = Path(__file__).parent / "fixtures" / "tlc"


def manifest() -> dict:
    return load_manifest(SPEC / "manifest.json")


def jobs(kind: str) -> list:
    return [j for j in load_jobs(manifest()) if j.kind == kind]


def fixture(name: str, seconds: float = 1.0):
    return parse_output((FIXTURES / name).read_text(), seconds, False)


# ---------------------------------------------------------------- the manifest


def test_the_manifest_is_valid_and_every_kind_has_jobs() -> None:
    kinds = {j.kind for j in load_jobs(manifest())}
    assert kinds == {"model", "reach", "mutant", "live"}


def test_every_mutant_edit_matches_the_spec_exactly_once() -> None:
    m = manifest()
    for mutant in m["mutants"] + [lv for lv in m["liveness"] if "edits" in lv]:
        for edit in mutant["edits"]:
            text = (SPEC / edit["file"]).read_text()
            assert text.count(edit["find"]) == 1, (mutant["name"], edit["find"])


def test_every_mutant_names_a_property_its_model_checks() -> None:
    for job in jobs("mutant"):
        sections = dict(parse_cfg((SPEC / job.cfg).read_text()))
        checked = sections.get("INVARIANTS", []) + sections.get("PROPERTIES", [])
        assert job.expect in checked, job.name


def unkilled(m: dict) -> set[str]:
    """The invariants and properties some model or liveness job checks that no mutant of
    `m` violates: a check nothing has been seen to fail may be vacuous."""
    checks = set()
    for cfg in (SPEC / "models").glob("*.cfg"):
        sections = parse_cfg(cfg.read_text())
        checks |= cfg_entries(sections, "INVARIANTS")
        checks |= cfg_entries(sections, "PROPERTIES")
    jobs_of_m = load_jobs(m)
    checks |= {p for j in jobs_of_m if j.kind == "live" and not j.expect for p in j.properties}
    killed = {j.expect for j in jobs_of_m if j.kind in ("mutant", "live") and j.expect}
    return checks - killed


def test_every_check_is_violated_by_some_mutant() -> None:
    assert unkilled(manifest()) == set()


def unheld(m: dict) -> list[str]:
    """The equivalent mutants of `m` whose argument rests on an invariant that some model
    of Demircf does not check, or that no mutant is seen to violate, or whose edit does
    not apply to the spec exactly once (spec/README.md, "Equivalent mutants")."""
    killed = {mu["violates"] for mu in m["mutants"]}
    demircf = [x["cfg"] for x in m["models"] if "module" not in x]
    bad = []
    for eq in m.get("equivalent_mutants", []):
        for cfg in demircf:
            if eq["held_by"] not in cfg_entries(parse_cfg((SPEC / cfg).read_text()), "INVARIANTS"):
                bad.append(f"{eq['name']}: {cfg} does not check {eq['held_by']}")
        if eq["held_by"] not in killed:
            bad.append(f"{eq['name']}: no mutant violates {eq['held_by']}")
        for edit in eq["edits"]:
            if (SPEC / edit["file"]).read_text().count(edit["find"]) != 1:
                bad.append(f"{eq['name']}: its edit does not match spec/{edit['file']} once")
    return bad


def test_every_equivalent_mutant_is_held_by_an_invariant_every_model_checks() -> None:
    m = manifest()
    assert m["equivalent_mutants"], "the manifest argues no equivalent mutant"
    assert unheld(m) == []


def test_an_equivalent_mutant_a_model_does_not_hold_is_seen() -> None:
    m = manifest()
    m["mutants"] = [mu for mu in m["mutants"] if mu["violates"] != "HolderInCoalition"]
    m["models"] = [*m["models"], {"name": "x", "cfg": "models/brigade_loss.cfg"}]
    assert unheld(m) == [
        "holder_rival_ignores_leader: models/brigade_loss.cfg does not check HolderInCoalition",
        "holder_rival_ignores_leader: no mutant violates HolderInCoalition",
    ]


def test_a_check_without_its_mutant_is_seen() -> None:
    m = manifest()
    m["mutants"] = [mu for mu in m["mutants"] if mu["violates"] != "TeammatesAreNotRivals"]
    assert unkilled(m) == {"TeammatesAreNotRivals"}


def test_every_predicate_a_job_names_is_defined_in_the_checking_modules() -> None:
    text = "".join(p.read_text() for p in SPEC.glob("*.tla"))
    for job in load_jobs(manifest()):
        for name in [*(job.invariants or ()), *job.properties, job.constraint]:
            if name:
                assert f"\n{name} ==" in text, (job.name, name)


def test_a_model_runs_on_its_own_module_and_only_demircf_models_are_covered() -> None:
    """The brigade models check MCDemircfBrigade; coverage counts Demircf's actions."""
    roots = {j.model: j.root for j in load_jobs(manifest())}
    assert roots["brigade_loss"] == "MCDemircfBrigade.tla"
    assert roots["d_one_task_exhaustive"] == ROOT_COVERED == "MCDemircf.tla"


def test_every_table_row_starts_in_a_state_the_mission_model_knows() -> None:
    """The spec's task states and the mission model's precinfo states are the same ten."""
    fsm = (SPEC / "DemircfTaskFSM.tla").read_text()
    rows = [line.strip() for line in fsm.splitlines() if line.strip().startswith('R("')]
    assert len(rows) > 100
    for row in rows:
        assert row[3:].split('"', 1)[0] in TASK_STATES, row


@pytest.mark.parametrize(
    ("change", "says"),
    [
        (lambda m: m["models"][0].pop("cfg"), "models/0: 'cfg' is a required property"),
        (lambda m: m["models"][0].update(distinct_state=5), "models/0: Additional properties"),
        (lambda m: m["mutants"][0].update(model="nope"), "mutants/0: unknown model 'nope'"),
        (lambda m: m["models"][0].update(cfg="models/none.cfg"), "no file spec/models/none.cfg"),
        (lambda m: m["checker"].update(timeout_s=0), "checker/timeout_s: 0 is less than"),
        (lambda m: m["models"][0].update(module="None.tla"), "no file spec/None.tla"),
    ],
)
def test_a_bad_manifest_is_a_clear_error(tmp_path: Path, change, says: str) -> None:
    bad = manifest()
    change(bad)
    path = tmp_path / "manifest.json"
    path.write_text(json.dumps(bad))
    with pytest.raises(CheckSetupError, match=re.escape(says)):
        run_check(CheckOptions(manifest=path))


def test_a_manifest_that_is_not_json_names_the_line(tmp_path: Path) -> None:
    path = tmp_path / "manifest.json"
    path.write_text('{\n  "checker": {\n  oops\n}')
    with pytest.raises(CheckSetupError, match=re.escape(f"{path}:3: not JSON")):
        run_check(CheckOptions(manifest=path))


SUBSUMED = {
    "d_one_task_exhaustive": "d_takeover",
    "d_loss": "d_takeover",
    "e_pair": "e_pair_crash",
}


def model_entry(m: dict, name: str) -> dict:
    return next(e for e in m["models"] if e["name"] == name)


def test_a_subsumed_model_is_deep_and_its_larger_model_runs_in_make_check() -> None:
    """Each subsumed model's behaviours lie within its larger model's, which make check
    runs (check_subsumed holds, or load_jobs would raise)."""
    subsumed = {j.name: j for j in jobs("model") if j.name in SUBSUMED}
    assert set(subsumed) == set(SUBSUMED) and all(j.deep for j in subsumed.values())
    shallow = {j.name for j in jobs("model") if not j.deep}
    assert set(SUBSUMED.values()) <= shallow
    for small, big in SUBSUMED.items():
        assert model_entry(manifest(), small)["subsumed_by"] == big


@pytest.mark.parametrize(
    ("small", "big", "says"),
    [
        ("e_pair", "nope", "unknown model 'nope'"),
        ("e_pair", "c_heterogeneous", "Capabilities is '<- MC_a_Caps' here"),
        ("f_three_reqno2", "f_loss", "another constraint or module"),
        ("d_takeover", "d_loss", "leaves out an invariant or property"),
        ("e_pair_crash", "d_crash", "ReqNo is"),
        ("d_crash", "d_suspicion", "MaxCrashes is '= 1' here and '= 0'"),
    ],
)
def test_a_subsumption_that_does_not_hold_is_a_clear_error(small: str, big: str, says: str) -> None:
    bad = manifest()
    entry = model_entry(bad, small)
    entry.update(subsumed_by=big, deep=True)
    for e in bad["models"]:
        if e["name"] == big:
            e.pop("subsumed_by", None)
            e.pop("deep", None)
        if e.get("subsumed_by") == small:
            e.pop("subsumed_by")
    with pytest.raises(ManifestError, match=re.escape(says)):
        load_jobs(bad)


def test_a_subsumed_model_must_be_deep() -> None:
    bad = manifest()
    model_entry(bad, "e_pair").pop("deep")
    with pytest.raises(ManifestError, match="must be deep"):
        load_jobs(bad)


def test_the_fault_budgets_are_read_only_as_budgets() -> None:
    """Every Max* constant of the spec is read as `faults.k < Max` or `0..Max` only, so a
    larger budget only adds behaviours (spec/README.md, "Models within a larger budget")."""
    text = "".join(p.read_text() for p in SPEC.glob("*.tla"))
    budgets = set(re.findall(r"\bMax[A-Z]\w*", text))
    assert {"MaxLosses", "MaxCrashes", "MaxTakeovers"} <= budgets
    assert {b: budget_misreads(b) for b in budgets} == {b: [] for b in budgets}


@pytest.mark.parametrize(
    "read",
    [
        "IF MaxLosses > 0 THEN {m} ELSE {}",
        "faults.losses >= MaxLosses",
        "MaxLosses - faults.losses",
        "IF faults.losses < MaxLosses THEN {} ELSE {m}",
    ],
)
def test_a_budget_read_otherwise_is_seen_with_its_line(tmp_path: Path, read: str) -> None:
    for f in SPEC.glob("*.tla"):
        shutil.copy(f, tmp_path / f.name)
    spec_text = (tmp_path / "Demircf.tla").read_text()
    find = "    /\\ net' = [net EXCEPT ![m.src][m.dst] = Without(@, i, m)]\n"
    assert spec_text.count(find) == 1
    (tmp_path / "Demircf.tla").write_text(spec_text.replace(find, f"    /\\ net' = {read}\n"))
    found = budget_misreads("MaxLosses", tmp_path)
    assert len(found) == 1 and found[0].startswith("spec/Demircf.tla:") and read in found[0]
    assert budget_misreads("MaxCrashes", tmp_path) == []


# ---------------------------------------------------------------- preparing a run


def test_a_mutant_applies_each_edit_exactly_once(tmp_path: Path) -> None:
    job = jobs("mutant")[0]
    prepare(job, tmp_path)
    for file, find, new in job.edits:
        text = (tmp_path / file).read_text()
        assert find not in text.replace(new, "") and new in text
        original = (SPEC / file).read_text()
        assert text == original.replace(find, new, 1) or len(job.edits) > 1


@pytest.mark.parametrize("find", ["no such text", "=="])
def test_a_mutant_whose_text_is_missing_or_ambiguous_is_a_clear_error(
    tmp_path: Path, find: str
) -> None:
    job = replace(jobs("mutant")[0], edits=(("Demircf.tla", find, "x"),))
    with pytest.raises(ManifestError, match=r"occurs \d+ times in spec/Demircf"):
        prepare(job, tmp_path)


def test_the_cfg_sections_survive_a_round_trip() -> None:
    for m in manifest()["models"]:
        sections = parse_cfg((SPEC / m["cfg"]).read_text())
        rendered = render_cfg(sections)
        assert parse_cfg(rendered) == sections
        assert dict(sections)["CONSTANTS"], m["name"]


def test_a_model_job_keeps_its_cfg() -> None:
    job = jobs("model")[0]
    cfg = (SPEC / job.cfg).read_text()
    assert parse_cfg(job_cfg(job, cfg)) == parse_cfg(cfg)


def test_a_reachability_job_checks_its_witness_alone_under_its_guide() -> None:
    job = next(j for j in jobs("reach") if j.constraint)
    sections = parse_cfg(job_cfg(job, (SPEC / job.cfg).read_text()))
    assert ("INVARIANTS", [job.expect]) in sections
    assert ("CONSTRAINTS", [job.constraint]) in sections
    assert "PROPERTIES" not in dict(sections)


def test_a_liveness_job_checks_the_liveness_spec_on_the_model_view() -> None:
    job = next(j for j in jobs("live") if j.expect is None)
    sections = dict(parse_cfg(job_cfg(job, (SPEC / job.cfg).read_text())))
    assert sections["SPECIFICATION"] == ["LivenessSpec"]
    assert sections["PROPERTIES"] == list(job.properties) and len(job.properties) > 1
    assert sections["VIEW"] == ["ModelView"]
    assert not {"INIT", "NEXT", "INVARIANTS"} & sections.keys()


def test_an_unreduced_liveness_job_and_a_symmetric_view_drop_the_view() -> None:
    job = next(j for j in jobs("live") if j.unreduced)
    assert "VIEW" not in dict(parse_cfg(job_cfg(job, (SPEC / job.cfg).read_text())))
    a2 = replace(job, cfg="models/a2_loss.cfg", unreduced=False)
    cfg = job_cfg(a2, (SPEC / a2.cfg).read_text())
    assert "VIEW" not in dict(parse_cfg(cfg))


def test_a_liveness_mutant_checks_only_the_property_it_must_violate() -> None:
    for job in jobs("live"):
        if job.expect is not None:
            assert job.properties == (job.expect,) and job.edits


def test_a_liveness_proof_checks_at_the_end_and_a_liveness_mutant_every_two_seconds() -> None:
    proof = next(j for j in jobs("live") if j.expect is None)
    mutant = next(j for j in jobs("live") if j.expect is not None)
    assert tlc_options(proof) == (("-lncheck", "final"), None)
    assert tlc_options(mutant) == ((), {"tlc2.TLC.progressInterval": "2"})
    assert tlc_options(jobs("model")[0]) == ((), None)
    command = tlc_command(
        "java",
        Path("tla2tools.jar"),
        Path("MC.tla"),
        Path("job.cfg"),
        "states",
        timeout=60,
        properties={"tlc2.TLC.progressInterval": "2"},
    )
    jvm = command[: command.index("tlc2.TLC")]
    assert {
        "-Dtlc2.TLC.stopAfter=60",
        "-Dtlc2.TLC.progressInterval=2",
        "-XX:+UseParallelGC",
        "-Xmn256m",
    } <= set(jvm)
    assert command[-1] == "MC.tla"


def test_a_constraint_joins_the_cfgs_own() -> None:
    job = TlcJob("reach", "x", "m", "c.cfg", 1.0, invariants=("NeverX",), constraint="GuideY")
    cfg = "INIT Init\nNEXT Next\nCONSTRAINT Own\nINVARIANT TypeOK\n"
    assert ("CONSTRAINTS", ["Own", "GuideY"]) in parse_cfg(job_cfg(job, cfg))


# ---------------------------------------------------------------- judging a run

MODEL = TlcJob("model", "toy", "toy", "toy.cfg", 60.0, pin_states=5, pin_depth=5)


def test_an_exhaustive_run_that_holds_with_its_pins_passes() -> None:
    assert judge(MODEL, fixture("toy_ok.txt")) == (True, "exhaustive, holds")


def test_a_run_stopped_by_the_time_limit_fails_although_no_error_was_found() -> None:
    ok, verdict = judge(MODEL, fixture("c_stopped_by_time_limit.txt"))
    assert not ok and verdict.startswith("stopped by the time limit (60 s)")
    assert "4,616 states left on queue" in verdict


def test_a_changed_state_space_fails_against_its_pin() -> None:
    ok, verdict = judge(replace(MODEL, pin_states=4539), fixture("toy_ok.txt"))
    assert (ok, verdict) == (False, "state space changed: pinned 4,539, now 5 distinct states")
    ok, verdict = judge(replace(MODEL, pin_depth=30), fixture("toy_ok.txt"))
    assert (ok, verdict) == (False, "state space changed: pinned depth 30, now 5")
    unpinned = replace(MODEL, pin_states=None, pin_depth=None)
    assert judge(unpinned, fixture("toy_ok.txt"))[0]


@pytest.mark.parametrize("name", ["toy_inv.txt", "toy_act.txt", "toy_temp.txt"])
def test_a_model_with_a_violation_fails(name: str) -> None:
    ok, verdict = judge(MODEL, fixture(name))
    assert not ok and verdict.startswith("violates ")


@pytest.mark.parametrize(
    ("name", "prop"),
    [("toy_inv.txt", "Small"), ("toy_act.txt", "Monotone"), ("toy_temp.txt", "ReachesFour")],
)
def test_a_mutant_must_violate_exactly_the_property_it_names(name: str, prop: str) -> None:
    mutant = TlcJob("mutant", "m", "toy", "toy.cfg", 60.0, expect=prop)
    assert judge(mutant, fixture(name))[0]
    other = replace(mutant, expect="TypeOK")
    assert judge(other, fixture(name)) == (
        False,
        f"violates {prop}, expected a violation of TypeOK",
    )


def test_a_mutant_that_survives_or_times_out_fails() -> None:
    mutant = TlcJob("mutant", "m", "toy", "toy.cfg", 60.0, expect="Small")
    assert judge(mutant, fixture("toy_ok.txt")) == (
        False,
        "survived: exhaustive, and Small holds",
    )
    ok, verdict = judge(mutant, fixture("c_stopped_by_time_limit.txt"))
    assert not ok and "before a violation" in verdict


def test_a_reachability_witness_must_be_violated() -> None:
    reach = TlcJob(
        "reach", "toy:Small", "toy", "toy.cfg", 60.0, invariants=("Small",), expect="Small"
    )
    assert judge(reach, fixture("toy_inv.txt"))[0]
    assert judge(reach, fixture("toy_ok.txt")) == (
        False,
        "Small holds on every state: the goal is unreachable",
    )


def test_an_unnamed_temporal_violation_is_named_by_the_one_property_checked() -> None:
    text = "Error: Temporal properties were violated.\n"
    text += "9 states generated, 7 distinct states found, 0 states left on queue.\n"
    res = parse_output(text, 1.0, False)
    live = TlcJob("live", "l", "toy", "toy.cfg", 60.0, properties=("P",), expect="P")
    assert judge(live, res) == (True, "violates P, as expected")
    both = TlcJob("live", "l", "toy", "toy.cfg", 60.0, properties=("P", "Q"))
    assert judge(both, res) == (False, "violates P or Q")


def test_update_pins_rewrites_the_pins_of_exhaustive_runs(tmp_path: Path) -> None:
    m = {"models": [{"name": "toy", "cfg": "t.cfg", "distinct_states": 4, "depth": 1}]}
    m["liveness"] = [{"name": "l", "model": "toy", "properties": ["P"], "description": "x"}]
    path = tmp_path / "manifest.json"
    results = {("model", "toy"): fixture("toy_ok.txt"), ("live", "l"): fixture("toy_ok.txt")}
    assert update_pins(path, m, results) == 2
    written = json.loads(path.read_text())
    assert written["models"][0] == {
        "name": "toy",
        "cfg": "t.cfg",
        "distinct_states": 5,
        "depth": 5,
    }
    assert written["liveness"][0]["distinct_states"] == 5
    stopped = {("model", "toy"): fixture("c_stopped_by_time_limit.txt")}
    assert update_pins(path, written, stopped) == 0


# ---------------------------------------------------------------- coverage


def test_coverage_fails_on_what_is_unreached_and_not_excused() -> None:
    cov = ModelCoverage(actions={"A", "B", "C"}, table={"s/e/g", "s/f/g"})
    res = parse_output('"DEMIRCF_ACTION A"\n"DEMIRCF_ROW s/e/g"\n', 1.0, False)
    cov.add(res)
    assert cov.summary().startswith("row coverage: 1/2 rows of TaskTransitions taken (50.0%)")
    problems = cov.problems({}, {})
    assert problems == [
        "action B: never enabled in any model",
        "action C: never enabled in any model",
        "row s/f/g: never taken in any model",
    ]
    assert cov.problems({"B": "why", "C": "why"}, {"s/f/g": "why"}) == []
    stale = cov.problems({"A": "x", "B": "x", "C": "x", "D": "x"}, {"s/f/g": "x", "q/q/q": "x"})
    assert stale == [
        "coverage.unreached_actions: A is enabled after all; drop it",
        "coverage.unreached_actions: D is not an action of Next",
        "coverage.unreached_rows: q/q/q is not a row (from/on/guard)",
    ]


def test_instrumenting_marks_each_action_and_the_row_choice(tmp_path: Path) -> None:
    for f in SPEC.glob("*.tla"):
        shutil.copy(f, tmp_path / f.name)
    instrument(tmp_path, {"RobotCrash", "RobotReceive"})
    text = (tmp_path / "Demircf.tla").read_text()
    assert text.count('CoverAction("RobotCrash")') == 1
    assert text.count('CoverAction("RobotReceive")') == 1
    assert text.count("CoverRow(CHOOSE") == 1
    assert text.index("CoverRow(x) ==") < text.index("TaskStep(r, t, e, s, m) ==")
    with pytest.raises(CoverageSetupError, match="no definition of action NoSuchAction"):
        instrument(tmp_path, {"NoSuchAction"})


def test_a_counterexample_is_shown_by_its_error_and_last_two_states() -> None:
    details = failure_details(fixture("toy_inv.txt"))
    assert details[:2] == [
        "Error: Invariant Small is violated.",
        "... the trace has 4 states; the last:",
    ]
    assert details[2].startswith("State 3:") and "x = 3" in details
    assert not any("distinct states found" in d for d in details)


def test_deep_jobs_run_only_with_deep_or_by_exact_name() -> None:
    jobs = load_jobs(manifest())
    deep = {j.name for j in jobs if j.deep}
    assert deep, "the manifest marks some jobs deep"
    kinds = set(KINDS)
    default = {j.name for j in select_jobs(jobs, kinds, [], [], False)}
    assert default and not default & deep
    assert {j.name for j in select_jobs(jobs, kinds, [], [], True)} >= deep
    one = sorted(deep)[0]
    assert [j.name for j in select_jobs(jobs, kinds, [], [one], False)] == [one]
