"""A campaign over random user missions (`sim.mission_draw`), judged by the campaign's
oracles, with completion reported by factor and every failure's outcome.

`draw_user_cases` writes each drawn scenario to ``DIR/missions/NNNNN.yaml`` and makes it
a `FaultCase` of its own (its faults, a crash or a withheld task, are in the file), judged
feasible or not by `sim.fault_campaign.feasibility`; `sim.fault_campaign.execute` runs
it. `record` joins a case's factors, result and outcome (the summary's ``outcome``,
`sim.outcome`); `factor_table` counts completion of the feasible runs by factor and
`causes` groups the failures by what the outcome says kept them from completing.
"""

from __future__ import annotations

import json
import random
import shutil
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from sim.fault_campaign import FaultCase, FaultCaseResult, feasibility
from sim.mission_draw import draw_scenario, factors, to_yaml
from sim.scenario import load_scenario

FAULT_CLASS = "user"
"""The fault class of a user-mission case: its faults are the scenario's own."""

FACTORS = (
    "radio",
    "start_links",
    "timing",
    "crash",
    "withheld",
    "coalition",
    "obstacles",
    "team",
    "tasks",
    "types",
)
"""The factors of `sim.mission_draw.factors`, in the order the table shows them."""

MEANING = {
    "radio": "radio range limited (`radio: {range_m}`) or not",
    "start_links": "the robots' starts all linked within range, or split",
    "timing": "a `timing` block given, or the defaults",
    "crash": "a robot crashes",
    "withheld": "a task is withheld until the operator adds it",
    "coalition": "some task has reqno > 1",
    "obstacles": "the world has obstacles",
    "team": "robots",
    "tasks": "tasks",
    "types": "runs with a task of this type",
}
"""What each factor's rows count."""


def draw_user_cases(
    runs: int, master_seed: int, folder: Path, time_limit: float | None = None, repeat: int = 0
) -> list[tuple[FaultCase, dict[str, Any]]]:
    """`runs` drawn missions written to `folder` / NNNNN.yaml, each a case with its
    factors; each draws its mission seed and run seed from the stream `master_seed:k`
    (same arguments, same files and cases). The first `repeat` run twice."""
    folder.mkdir(parents=True, exist_ok=True)
    cases = []
    for index in range(runs):
        rng = random.Random(f"user:{master_seed}:{index}")
        seed, run_seed = rng.randint(1, 2**31 - 1), rng.randint(1, 2**31 - 1)
        document = draw_scenario(seed, time_limit)
        path = folder / f"{index:05d}.yaml"
        path.write_text(to_yaml(document), encoding="utf-8")
        judged = feasibility(load_scenario(path))
        case = FaultCase(index, str(path), FAULT_CLASS, run_seed, feasibility=judged)
        cases.append(
            (replace(case, repeat=index < repeat), {"mission_seed": seed, **factors(document)})
        )
    return cases


def cause(result: FaultCaseResult) -> str:
    """What kept a failing run from passing, in a few words, from its findings and its
    outcome: an exception, a time limit with every task achieved but beliefs unsettled,
    a time limit with tasks left (and the states they are held in), or another oracle."""
    oracles = result.oracles()
    if "exception" in oracles:
        return "exception"
    ended = result.outcome
    status = ended.get("status", "")
    if "incomplete" in oracles:
        if ended.get("because"):
            return f"{status}: {'; '.join(ended['because'])}"
        states = sorted({row["state"] for row in ended.get("unsettled", [])})
        if result.tasks_achieved == result.tasks_total:
            return f"{status}: every task achieved, beliefs unsettled ({', '.join(states)})"
        left = result.tasks_total - result.tasks_achieved
        return f"{status}: {left} task(s) not achieved ({', '.join(states) or 'no belief'})"
    return ", ".join(oracles)


def record(case: FaultCase, facts: dict[str, Any], result: FaultCaseResult) -> dict[str, Any]:
    """One run as plain data: the case, its factors, the oracles' findings, the outcome."""
    return {
        **result.to_data(),
        "file": case.scenario,
        "factors": facts,
        "cause": cause(result) if result.failed else None,
    }


def _cell(group: Sequence[dict[str, Any]]) -> dict[str, Any]:
    feasible = [r for r in group if r["feasibility"] == "feasible"]
    done = [r for r in feasible if r["completed"]]
    return {
        "runs": len(group),
        "feasible": len(feasible),
        "completed": len(done),
        "completed_pct": round(100.0 * len(done) / len(feasible), 1) if feasible else None,
        "exceptions": sum(1 for r in group if "exception" in r["oracles"].split()),
        "failing": sum(1 for r in group if r["oracles"]),
    }


def factor_table(records: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Completion (completed / feasible), tracebacks and failing runs, in all and for
    each value of each factor (a run counts under every task type it has)."""
    rows = []
    for name in FACTORS:
        values = sorted({v for r in records for v in _values(r["factors"][name])}, key=_order)
        for value in values:
            group = [r for r in records if value in _values(r["factors"][name])]
            rows.append({"factor": name, "value": value, **_cell(group)})
    return {"total": _cell(records), "rows": rows}


def _values(value: Any) -> list[str]:
    return list(value) if isinstance(value, list) else [value]


def _order(value: str) -> tuple[int, str]:
    head = value.split("-")[0]
    return (int(head), value) if head.isdigit() else (0, value)


def causes(records: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """The failing runs grouped by cause, most frequent first, each with its runs."""
    counted = Counter(r["cause"] for r in records if r["cause"])
    return [
        {"cause": text, "runs": [r["index"] for r in records if r["cause"] == text]}
        for text, _ in counted.most_common()
    ]


def save_failures(out: Path, records: Sequence[dict[str, Any]]) -> list[str]:
    """Copy each failing run's scenario to DIR/failures/NNNNN.yaml and write beside it
    NNNNN.json, which `demircf run --faults-file` replays (its faults are in the
    scenario, so the list of extra faults is empty; ``scenario_faults`` shows them)."""
    folder = out / "failures"
    folder.mkdir(parents=True, exist_ok=True)
    saved = []
    for row in records:
        if not row["oracles"]:
            continue
        name = f"{row['index']:05d}"
        scenario = folder / f"{name}.yaml"
        shutil.copyfile(row["file"], scenario)
        own = load_scenario(scenario).faults.describe()
        replay = {
            "scenario": str(scenario),
            "seed": row["seed"],
            "loss": None,
            "faults": [],
            "scenario_faults": own,
            "fault_class": FAULT_CLASS,
            "feasibility": row["feasibility"],
            "oracles": row["oracles"].split(),
            "findings": row["findings"],
            "cause": row["cause"],
            "outcome": row["outcome"],
        }
        (folder / f"{name}.json").write_text(json.dumps(replay, indent=1) + "\n", encoding="utf-8")
        saved.append(str(folder / f"{name}.json"))
    return saved


def markdown(table: dict[str, Any]) -> str:
    """The factor table as markdown: factor, value, runs, feasible, completed, %,
    tracebacks, failing runs."""
    lines = [
        "| factor | value | runs | feasible | completed | completed % | tracebacks | failing |",
        "|---|---|---:|---:|---:|---:|---:|---:|",
    ]

    def line(name: str, value: str, cell: dict[str, Any]) -> str:
        pct = "-" if cell["completed_pct"] is None else f"{cell['completed_pct']:.1f}"
        return (
            f"| {name} | {value} | {cell['runs']} | {cell['feasible']} | {cell['completed']} "
            f"| {pct} | {cell['exceptions']} | {cell['failing']} |"
        )

    lines.append(line("**all**", "", table["total"]))
    lines += [line(row["factor"], row["value"], row) for row in table["rows"]]
    return "\n".join(lines)


def run_user_missions(
    runs: int,
    master_seed: int,
    out: Path,
    pool: Callable[[Sequence[FaultCase]], list[FaultCaseResult]],
    time_limit: float | None = None,
    repeat: int = 0,
    command: str = "",
) -> dict[str, Any]:
    """Draw `runs` missions into `out`/missions, run them with `pool` (which maps
    `sim.fault_campaign.execute` over the cases), save the failures, and write
    `out`/user_missions.json and .md; the document, with the failures' files."""
    drawn = draw_user_cases(runs, master_seed, out / "missions", time_limit, repeat)
    results = pool([case for case, _ in drawn])
    records = [record(case, facts, r) for (case, facts), r in zip(drawn, results, strict=True)]
    document: dict[str, Any] = {
        "command": command,
        "runs": runs,
        "master_seed": master_seed,
        "time_limit": time_limit,
        "table": factor_table(records),
        "causes": causes(records),
        "records": records,
    }
    document["failures"] = save_failures(out, records)
    text = json.dumps(document, indent=1) + "\n"
    (out / "user_missions.json").write_text(text, encoding="utf-8")
    document["markdown"] = report(document)
    (out / "user_missions.md").write_text(document["markdown"] + "\n", encoding="utf-8")
    return document


def report(document: dict[str, Any]) -> str:
    """The markdown report of a stored run document: the command, the factor table, what
    its factors mean, and the failing runs grouped by cause with their outcomes."""
    records = {r["index"]: r for r in document["records"]}
    lines = [
        f"Reproduce: `{document['command']}`" if document.get("command") else "",
        "",
        markdown(document["table"]),
        "",
        "Completed % is of the feasible runs (`sim.fault_campaign.feasibility`); tracebacks "
        "are runs the `exception` oracle failed; failing are runs any oracle failed. "
        "Factors: " + "; ".join(f"{k}: {v}" for k, v in MEANING.items()) + ".",
        "",
        "## Failing runs by cause",
        "",
    ]
    if not document["causes"]:
        lines.append("None.")
    for group in document["causes"]:
        lines.append(f"- **{group['cause']}** ({len(group['runs'])} run(s))")
        for index in group["runs"]:
            lines.append(f"  - {_failure_line(records[index])}")
    return "\n".join(lines).strip()


def _failure_line(row: dict[str, Any]) -> str:
    """One failing run: its file, seed, factors, findings and what its outcome names."""
    facts = row["factors"]
    brief = ", ".join(
        f"{k}={'+'.join(facts[k]) if isinstance(facts[k], list) else facts[k]}" for k in FACTORS
    )
    ended = row["outcome"]
    waits = [
        f"{u['robot']} holds {u['task']} {u['state']}, waiting for {u['waits_for']}"
        for u in ended.get("unsettled", [])[:3]
    ]
    found = "; ".join(f"{f['oracle']}: {f['detail']}" for f in row["findings"][:2])
    tail = f"; {'; '.join(waits)}" if waits else ""
    return (
        f"{Path(row['file']).name} (run seed {row['seed']}; {brief}): {found}; "
        f"{ended.get('status', 'no outcome')} at {ended.get('at', 0):g} s{tail}"
    )
