"""Action and table-row coverage of the model-checking runs (issue 9, "Coverage").

TLC's ``-coverage`` names every action of ``Next`` and counts the states each one
generated, but it profiles every expression and makes a run 2-3 times slower, too
slow for every model in CI.  So the runner asks ``-coverage`` once, on a run that
explores no state, for the list of actions, and records what the models reach in an
instrumented copy of the spec instead, which costs about a tenth of a run (model c:
57 s without the marks, 64 s with them):

* each action's definition becomes ``(body) /\\ CoverAction("Name")``: TLC evaluates
  a conjunction left to right, so the marker is reached exactly when the action
  yields a successor, i.e. is enabled in an explored (reachable) state;
* ``TaskStep`` (Demircf.tla) picks the row of ``TaskTransitions`` it takes with
  ``CHOOSE``; the copy wraps that choice in ``CoverRow``.  Every action evaluates
  ``TaskStep`` after its own guards, and a step that picks a row is then taken, so a
  recorded row was taken in a reachable state.  An ASSUME prints every row of the
  table: the total comes from TLC's own reading of the spec.

Each marker prints its name the first time a TLC worker passes it, remembering what
it printed in a per-worker TLC register (``TLCGetOrDefault``/``TLCSet``), and equals
TRUE (``CoverRow(x)`` equals ``x``): the state space, and the pinned counts, do not
change.  A row is remembered as the row itself and named only when printed: building
its name at every step made model c take 74 s.
"""

from __future__ import annotations

import re
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from demircf.verify.tlc import ACTION_TAG, ROW_TAG, TABLE_TAG, TlcResult, run_tlc

ROOT_SPEC = "Demircf.tla"
_ROW_REGISTER, _ACTION_REGISTER = 42, 43

# TLC wraps long printed values over lines, so each mark is printed as one string.
_COVER_DEFS = f"""\\* Coverage marks of the runner's scratch copy (demircf/verify/spec_coverage.py).
LOCAL CoverTLC == INSTANCE TLC
LOCAL CoverTLCExt == INSTANCE TLCExt
CoverKey(x) == x.from \\o "/" \\o x.on \\o "/" \\o x.guard
ASSUME \\A x \\in TaskTransitions : CoverTLC!PrintT("{TABLE_TAG} " \\o CoverKey(x))
CoverOnce(reg, key, label, tag) ==
    \\/ key \\in CoverTLCExt!TLCGetOrDefault(reg, {{}})
    \\/ /\\ CoverTLC!PrintT(tag \\o " " \\o label)
       /\\ CoverTLC!TLCSet(reg, CoverTLCExt!TLCGetOrDefault(reg, {{}}) \\cup {{key}})
CoverRow(x) == IF CoverOnce({_ROW_REGISTER}, x, CoverKey(x), "{ROW_TAG}") THEN x ELSE x
CoverAction(name) == CoverOnce({_ACTION_REGISTER}, name, name, "{ACTION_TAG}")

"""

_CHOICE = re.compile(r"CHOOSE \w+ \\in [^:]+ : TRUE")
_NOTHING = "CoverExploreNothing"


class CoverageSetupError(RuntimeError):
    """The spec no longer has the shape the instrumentation relies on."""


def _definition(text: str, name: str) -> re.Match[str] | None:
    """The top-level definition of operator ``name``: its head, then its body up to
    the next line that starts in column 1."""
    return re.search(rf"^({re.escape(name)}(?:\([^)]*\))? ==)(.*?)(?=^\S|\Z)", text, re.M | re.S)


def list_actions(spec_dir: Path, root: str, cfg_text: str) -> set[str]:
    """The actions of Next as TLC splits them, from a ``-coverage`` run whose state
    constraint is FALSE: it lists every action and explores no state."""
    with tempfile.TemporaryDirectory(prefix="demircf-actions-") as tmp:
        work = Path(tmp)
        for f in spec_dir.glob("*.tla"):
            shutil.copy(f, work / f.name)
        module = work / root
        text = module.read_text()
        end = [m.start() for m in re.finditer(r"^====+\s*$", text, re.M)][-1]
        module.write_text(f"{text[:end]}{_NOTHING} == vars # vars\n{text[end:]}")
        cfg = work / "actions.cfg"
        cfg.write_text(f"{cfg_text}\nCONSTRAINT {_NOTHING}\n")
        res = run_tlc(module, cfg, workers="1", timeout=300, coverage=True)
    if not res.coverage:
        raise CoverageSetupError(
            "TLC listed no actions: " + " / ".join(res.error_lines(3) or ["no output"])
        )
    odd = sorted(a for a in res.coverage if "@" in a)
    if odd:
        raise CoverageSetupError(
            f"a disjunct of Next applies no operator, so its coverage cannot be "
            f"recorded: {', '.join(odd)} (line:col); make it a named action"
        )
    return set(res.coverage)


def instrument(workdir: Path, actions: set[str]) -> None:
    """Add the coverage marks to the spec copy in ``workdir`` (rows and ``actions``)."""
    path = workdir / ROOT_SPEC
    text = path.read_text()
    for name in sorted(actions):
        found = _definition(text, name)
        if found is None:
            raise CoverageSetupError(f"spec/{ROOT_SPEC}: no definition of action {name}")
        head, body = found.group(1), found.group(2).rstrip()
        marked = f'{head}\n    (\n{body}\n    ) /\\ CoverAction("{name}")\n\n'
        text = text[: found.start()] + marked + text[found.end() :]
    step = _definition(text, "TaskStep")
    if step is None:
        raise CoverageSetupError(f"spec/{ROOT_SPEC}: no definition `TaskStep(...) ==` found")
    choices = _CHOICE.findall(step.group(0))
    if len(choices) != 1:
        raise CoverageSetupError(
            f"spec/{ROOT_SPEC}: TaskStep must pick its row with exactly one "
            f"`CHOOSE y \\in rows : TRUE` for row coverage; found {len(choices)}"
        )
    body = step.group(0).replace(choices[0], f"CoverRow({choices[0]})")
    # The marks go before TaskStep: after the table, before any action that uses them.
    path.write_text(text[: step.start()] + _COVER_DEFS + body + text[step.end() :])


@dataclass
class ModelCoverage:
    """Actions and rows reached over several TLC runs."""

    actions: set[str] = field(default_factory=set)  # every action of Next
    enabled: set[str] = field(default_factory=set)
    rows: set[str] = field(default_factory=set)
    table: set[str] = field(default_factory=set)  # every row of TaskTransitions

    def add(self, result: TlcResult) -> None:
        """Count one run's coverage in."""
        self.enabled |= result.actions
        self.rows |= result.rows
        self.table |= result.table

    @property
    def unreached_actions(self) -> set[str]:
        return self.actions - self.enabled

    @property
    def unreached_rows(self) -> set[str]:
        return self.table - self.rows

    def summary(self) -> str:
        """One line: rows hit / rows (%), actions enabled / actions."""
        rows, hit = len(self.table), len(self.rows & self.table)
        pct = 100.0 * hit / rows if rows else 0.0
        acts = len(self.actions)
        return (
            f"row coverage: {hit}/{rows} rows of TaskTransitions taken ({pct:.1f}%); "
            f"actions enabled: {acts - len(self.unreached_actions)}/{acts}"
        )

    def problems(self, exempt_actions: dict[str, str], exempt_rows: dict[str, str]) -> list[str]:
        """What makes coverage fail: unreached and unexempted actions or rows, and
        exemptions that name nothing or something that is reached after all."""
        out = [
            f"action {a}: never enabled in any model"
            for a in sorted(self.unreached_actions - exempt_actions.keys())
        ]
        out += [
            f"row {r}: never taken in any model"
            for r in sorted(self.unreached_rows - exempt_rows.keys())
        ]
        for name in sorted(exempt_actions):
            if name not in self.actions:
                out.append(f"coverage.unreached_actions: {name} is not an action of Next")
            elif name in self.enabled:
                out.append(f"coverage.unreached_actions: {name} is enabled after all; drop it")
        for key in sorted(exempt_rows):
            if key not in self.table:
                out.append(f"coverage.unreached_rows: {key} is not a row (from/on/guard)")
            elif key in self.rows:
                out.append(f"coverage.unreached_rows: {key} is taken after all; drop it")
        return out
