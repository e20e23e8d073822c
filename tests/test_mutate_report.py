"""scripts/mutate.py's report (`make mutate`): scores per module, and the equivalents file
held to the mutants it names (issue 30 item 1)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import pytest

SCRIPT = Path(__file__).resolve().parent.parent / "scripts" / "mutate.py"


def load() -> ModuleType:
    spec = importlib.util.spec_from_file_location("mutate_script", SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


mutate = load()

FOUND = {
    "pkg.a": {
        "pkg.a.x_f__mutmut_1": "killed",
        "pkg.a.x_f__mutmut_2": "survived",
        "pkg.a.x_f__mutmut_3": "survived",
        "pkg.a.x_f__mutmut_4": "timeout",
        "pkg.a.x_f__mutmut_5": "no tests",
    }
}


def entries(tmp_path: Path, text: str) -> list:
    path = tmp_path / "equivalent.toml"
    path.write_text(text, encoding="utf-8")
    return mutate.load_equivalents(path)


def test_the_score_counts_kills_over_the_mutants_not_argued_equivalent(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(mutate, "shown_lines", lambda name: ["x = 2"])
    argued = entries(
        tmp_path, '[[equivalent]]\nmutant = "pkg.a.x_f__mutmut_2"\nmutation = "x = 2"\nwhy = "w"\n'
    )
    (row,), problems = mutate.score(FOUND, argued, tmp_path / "equivalent.toml")
    assert problems == []
    assert (row.mutants, row.killed, row.survived, row.equivalent) == (5, 2, 2, 1)
    assert row.score == 50.0
    assert row.survivors == ["pkg.a.x_f__mutmut_3 (survived)", "pkg.a.x_f__mutmut_5 (no tests)"]
    assert "| `pkg.a` | 5 | 2 | 2 | 1 | 50.0 % |" in mutate.table([row])


def test_a_stale_equivalent_fails_the_report(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(mutate, "shown_lines", lambda name: ["y = 3"])
    argued = entries(
        tmp_path,
        '[[equivalent]]\nmutant = "pkg.a.x_f__mutmut_1"\nmutation = "y = 3"\nwhy = "w"\n'
        '[[equivalent]]\nmutant = "pkg.a.x_f__mutmut_3"\nmutation = "x = 2"\nwhy = "w"\n'
        '[[equivalent]]\nmutant = "pkg.a.x_f__mutmut_9"\nmutation = ""\nwhy = "w"\n',
    )
    _, problems = mutate.score(FOUND, argued, Path("eq.toml"))
    assert problems == [
        "eq.toml:6: pkg.a.x_f__mutmut_3: mutmut no longer shows `x = 2`",
        "eq.toml:10: pkg.a.x_f__mutmut_9: no such mutant",
        "eq.toml:2: pkg.a.x_f__mutmut_1: killed, so not equivalent",
    ]


def test_a_deletion_is_argued_with_an_empty_mutation(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(mutate, "shown_lines", lambda name: [])
    argued = entries(
        tmp_path, '[[equivalent]]\nmutant = "pkg.a.x_f__mutmut_2"\nmutation = ""\nwhy = "w"\n'
    )
    (row,), problems = mutate.score(FOUND, argued, Path("eq.toml"))
    assert problems == [] and row.equivalent == 1


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('[[equivalent]]\nmutant = "m"\nmutation = "x"\n', r"entry 1 \(m\): missing \['why'\]"),
        ('[[equivalent]]\nmutant = "m"\nwhy = "w"\n', r"entry 1 \(m\): missing \['mutation'\]"),
        ("[[equivalent]\n", "not TOML"),
        (
            '[[equivalent]]\nmutant = "m"\nmutation = ""\nwhy = "w"\n' * 2,
            "mutants listed twice: m",
        ),
    ],
)
def test_a_bad_equivalents_file_is_named(tmp_path: Path, text: str, message: str) -> None:
    with pytest.raises(mutate.MutateError, match=message):
        entries(tmp_path, text)


def test_the_project_file_parses() -> None:
    argued = mutate.load_equivalents(mutate.EQUIVALENTS)
    assert argued and all(entry.why for entry in argued)
    assert set(mutate.config()["only_mutate"]) >= {
        "demircf/runtime/guards.py",
        "sim/radio.py",
        "codegen/pipeline.py",
    }


def test_bad_options_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        mutate.main(["--jobs", "0"])
    assert stop.value.code == 2
    assert "--jobs: 0: must be at least 1" in capsys.readouterr().err
