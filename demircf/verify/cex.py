"""TLC counterexamples replayed on real agents (the other direction of trace validation).

`model_counterexample` model-checks a mutant of spec/manifest.json with TLC, checking
only the property the mutant violates, in the section of the cfg its model checks it in
(`mutant_cfg`: INVARIANTS for an invariant, PROPERTIES for an action property such as
`WarnedTeammatesStay`), and keeps its counterexample (``-dumpTrace json``: every step's
action name and parameters) and the model's constants (written by an ASSUME of a small
wrapper module of MCDemircf, so only the models of Demircf are replayed). `replay` maps
each step to the fault-schedule operation of `demircf.harness.sandbox` that makes the real
agents take it: a `RobotReceive` of copy m delivers (or duplicates) the link head equal
to m (the sandbox's links are FIFO, as the spec's network), `NetworkDropMessage` drops
the in-flight copy equal to m, `RobotCrash` crashes the robot,
`RobotSuspectRobot` suspects, `RobotAbandonTask` stalls the robot (it gives its task
up), `RobotCloseAuction` and `RobotTimeoutTask` fire the robot's timer,
`RobotSelectTask` and `RobotDirectExecute` are a tick whose selection picks the task,
and every other robot action is a tick of that robot (its own decision).
The schedule runs on `Sandbox` agents with the spec's safety invariants checked after
each step; it is saved as JSON for `demircf replay` and the fuzz corpus, and its crashes
as a simulator fault list. A step the real agents cannot take (a copy they never sent)
is reported, not forced; a receive of a copy sent after another still in flight on its
link is reported and ends the replay: a reordering, which only a set network allows, or
the spec's choice among the copies one step sent on a link (its head bundle), which the
sandbox's links deliver in send order.
"""

from __future__ import annotations

import json
import re
import shutil
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from demircf.harness.sandbox import AgentFactory, Sandbox, SandboxSetup, Schedule, TaskDef
from demircf.runtime.agent import RobotAgent
from demircf.runtime.messages import Message
from demircf.verify.model_cfg import cfg_entries, parse_cfg, render_cfg
from demircf.verify.tlc import run_tlc
from demircf.verify.tlc_job import ManifestError
from demircf.verify.tracecheck import SPEC_DIR

WRAPPER = "CexDemircf"
ROOT = "MCDemircf"  # the module the wrapper extends: the models of Demircf
_TIMED = {"RobotCloseAuction", "RobotTimeoutTask"}
_SELECTS = {"RobotSelectTask", "RobotDirectExecute"}


class CexError(ValueError):
    """A counterexample file that cannot be replayed (names the file and what is wrong)."""


def _wrapper(constants: Path) -> str:
    return f"""---- MODULE {WRAPPER} ----
EXTENDS {ROOT}, Json
\\* Written by demircf.verify.cex: the model's constants, for replaying its counterexample.
ASSUME JsonSerialize("{constants}", [robots |-> Robots, tasks |-> Tasks,
    robot_caps |-> RobotCaps, reqcap |-> ReqCap, reqno |-> ReqNo, hard |-> HardDeps,
    cost |-> Cost, untraversable |-> Untraversable])
====
"""


def mutant_cfg(job: Mapping[str, Any], cfg_text: str, cfg_name: str) -> str:
    """The cfg TLC checks a mutant job of spec/manifest.json on: its model's cfg with only
    the property the job ``violates``, in the section the model checks it in (INVARIANTS
    for a state invariant, PROPERTIES for an action property ``[][A]_v`` or a temporal
    one, spec/DemircfProperties.tla), and the job's state constraint beside the model's.

    Raises `CexError` naming the job and the property when the model checks it in
    neither section (``cfg_name`` names the cfg in that message)."""
    try:
        sections = parse_cfg(cfg_text)
    except ManifestError as error:
        raise CexError(f"spec/{cfg_name}: {error}") from None
    violated = job["violates"]
    kinds = [s for s in ("INVARIANTS", "PROPERTIES") if violated in cfg_entries(sections, s)]
    if not kinds:
        raise CexError(
            f"mutant {job['name']}: {violated!r} is neither an invariant nor a property of "
            f"its model {job['model']} (spec/{cfg_name} lists it under neither INVARIANTS "
            "nor PROPERTIES)"
        )
    checks = [s for s in sections if s[0] not in ("INVARIANTS", "PROPERTIES", "CONSTRAINTS")]
    constraints = [e for name, entries in sections if name == "CONSTRAINTS" for e in entries]
    if job.get("constraint") and job["constraint"] not in constraints:
        constraints.append(job["constraint"])
    if constraints:
        checks.append(("CONSTRAINTS", constraints))
    checks.append((kinds[0], [violated]))
    return render_cfg(checks)


def model_counterexample(mutant: str, out: Path, timeout: float = 300.0) -> Path:
    """Model-check the manifest's mutant `mutant` (on one TLC worker, so that the run is
    deterministic); write ``out`` (TLC's JSON counterexample) and ``out`` with suffix
    ``.constants.json``; return `out`."""
    manifest = json.loads((SPEC_DIR / "manifest.json").read_text(encoding="utf-8"))
    found = [m for m in manifest["mutants"] if m["name"] == mutant]
    if not found:
        names = ", ".join(m["name"] for m in manifest["mutants"])
        raise CexError(f"spec/manifest.json: no mutant {mutant!r} (mutants: {names})")
    job = found[0]
    model = next(m for m in manifest["models"] if m["name"] == job["model"])
    module = model.get("module", manifest["checker"]["root_module"])
    if module != f"{ROOT}.tla":
        raise CexError(
            f"mutant {mutant}: its model {model['name']} is a model of spec/{module}; "
            f"replay-cex replays counterexamples of spec/{ROOT}.tla only"
        )
    cfg = mutant_cfg(job, (SPEC_DIR / model["cfg"]).read_text(encoding="utf-8"), model["cfg"])
    constants = out.with_suffix(".constants.json").resolve()
    with tempfile.TemporaryDirectory(prefix="demircf-cex-") as scratch:
        work = Path(scratch)
        for module_file in SPEC_DIR.glob("*.tla"):
            shutil.copy(module_file, work / module_file.name)
        for edit in job["edits"]:
            target = work / edit["file"]
            text = target.read_text(encoding="utf-8") if target.is_file() else ""
            if text.count(edit["find"]) != 1:
                raise CexError(
                    f"mutant {mutant}: its edit's `find` text occurs "
                    f"{text.count(edit['find'])} times in spec/{edit['file']} (it must occur "
                    f"once): {edit['find'][:60]!r}"
                )
            target.write_text(text.replace(edit["find"], edit["replace"]), encoding="utf-8")
        (work / f"{WRAPPER}.cfg").write_text(cfg, encoding="utf-8")
        (work / f"{WRAPPER}.tla").write_text(_wrapper(constants), encoding="utf-8")
        res = run_tlc(
            work / f"{WRAPPER}.tla",
            work / f"{WRAPPER}.cfg",
            # One worker: TLC's breadth-first search then finds the same counterexample
            # every run (with two, holder_rival_ignores_coalition's differed between runs).
            workers="1",
            timeout=timeout,
            extra=("-nowarning", "-dumpTrace", "json", str(out.resolve())),
        )
    if res.status != "violation" or not out.is_file():
        why = res.status if res.status != "error" else "; ".join(res.error_lines(2))
        raise CexError(f"mutant {mutant}: TLC found no counterexample ({why})")
    # One property is checked: TLC's unnamed "Temporal properties were violated" is it.
    expected = job["violates"]
    if res.violated not in (expected, "temporal"):
        raise CexError(
            f"mutant {mutant}: TLC's counterexample violates {res.violated}, not {expected}"
        )
    return out


def _task_id(name: str) -> int:
    digits = re.sub(r"\D", "", name)
    if not digits:
        raise CexError(f"task {name!r} has no number to use as a runtime task id")
    return int(digits)


def scenario_of(constants: Mapping[str, Any]) -> SandboxSetup:
    """The schedule scenario of a model's constants (tasks "t1" become task 1)."""
    tasks = tuple(
        TaskDef(
            _task_id(t),
            tuple(sorted(constants["reqcap"][t])),
            int(constants["reqno"][t]),
            tuple(sorted(_task_id(h) for h in constants["hard"][t])),
        )
        for t in sorted(constants["tasks"], key=_task_id)
    )
    costs = {
        r: {_task_id(t): int(c) for t, c in row.items()} for r, row in constants["cost"].items()
    }
    robots = {r: tuple(sorted(constants["robot_caps"][r])) for r in sorted(constants["robots"])}
    untraversable = frozenset(_task_id(t) for t in constants["untraversable"])
    return SandboxSetup(robots, tasks, costs, untraversable, work=1)


@dataclass
class Replay:
    """What replaying a counterexample did.

    Attributes:
        schedule: the steps taken, as a schedule (`demircf replay`, the fuzz corpus).
        violations: the safety invariants the real agents violated, first time.
        at_step: the counterexample step after which they were violated.
        unmatched: counterexample steps the real agents could not take.
        faults: the crashes as simulator faults (``crash:R@t``).
    """

    schedule: Schedule
    violations: list[str] = field(default_factory=list)
    at_step: int | None = None
    unmatched: list[str] = field(default_factory=list)
    faults: list[str] = field(default_factory=list)


def _same(msg: Message, m: Mapping[str, Any]) -> bool:
    return (
        str(msg.type) == m["type"]
        and msg.src == m["src"]
        and msg.dst == m["dst"]
        and msg.task == _task_id(m["task"])
        and sorted(msg.arg) == sorted(m["arg"])
    )


def _in_flight(state: Mapping[str, Any]) -> list[Any]:
    """Every copy in flight in a TLC state, with its multiplicity (spec `InFlight`):
    ``net[s][d]`` is the link from s to d, a list of bundles."""
    return [
        m for links in state["net"].values() for link in links.values() for b in link for m in b
    ]


def _count(copies: list[Any], m: Any) -> int:
    return sum(1 for x in copies if x == m)


def _infer(before: Mapping[str, Any], after: Mapping[str, Any]) -> tuple[str, dict[str, Any]]:
    """The network step between two states TLC names only ``Next`` (the quantified
    disjuncts of Next): the copy that left the network was lost or delivered, or the
    copy whose receiver changed was delivered and kept (a duplicate)."""
    was, now = _in_flight(before), _in_flight(after)
    gone = [m for m in was if _count(now, m) < _count(was, m)]
    if gone and after["faults"]["losses"] > before["faults"]["losses"]:
        return "NetworkDropMessage", {"m": gone[0]}
    if gone:
        return "RobotReceive", {"m": gone[0]}
    for m in was:
        r = m["dst"]
        if any(before[v][r] != after[v][r] for v in ("tstate", "owner", "rstate", "bids", "coal")):
            return "RobotReceive", {"m": m}
    return "Next", {}


Step = tuple[str, dict[str, Any], dict[str, Any], dict[str, Any]]


def _steps(doc: Mapping[str, Any], path: Path) -> list[Step]:
    """Each action of the counterexample: its name and context, the states around it."""
    try:
        steps = []
        for a in doc["counterexample"]["action"]:
            name, context = a[1]["name"], a[1].get("context", {})
            if not context:
                name, context = _infer(a[0][1], a[2][1])
            steps.append((name, context, a[0][1], a[2][1]))
        return steps
    except (KeyError, IndexError, TypeError):
        raise CexError(f"{path}: not a TLC counterexample (-dumpTrace json)") from None


def _reorder(box: Sandbox, m: Mapping[str, Any], before: Mapping[str, Any]) -> str:
    """Why the real agents cannot deliver copy `m` now: their link from m's sender to its
    receiver has an earlier copy in flight. Either the spec took m out of the copies one
    step sent on the link (its head bundle, which the spec delivers in any order and the
    sandbox in send order), or the spec's link has no such copy at all."""
    src, dst = m["src"], m["dst"]
    first = next(msg for msg in box.inflight if (msg.src, msg.dst) == (src, dst))
    earlier = f"{first.type} of task {first.task} {sorted(first.arg)}"
    link = before["net"][src][dst]
    bundle = link[0] if link else []
    if m in bundle and any(_same(first, x) for x in bundle):
        why = (
            f"within the copies one spec step sent on it, {earlier} among them, which the "
            "spec delivers in any order and the real agents in send order"
        )
    else:
        why = f"(the real agents' earlier copy {earlier} is still in flight on it)"
    return f"reorders the link {src}->{dst} {why}; replay stopped"


def replay(path: Path, agent: AgentFactory = RobotAgent) -> Replay:
    """Replay the counterexample `path` (its constants beside it) on real agents."""
    constants_path = path.with_suffix(".constants.json")
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
        constants = json.loads(constants_path.read_text(encoding="utf-8"))
    except OSError as error:
        raise CexError(f"{error.filename}: cannot read: {error.strerror}") from None
    except json.JSONDecodeError as error:
        raise CexError(f"{path}: not JSON: {error.msg} (line {error.lineno})") from None
    try:
        scenario = scenario_of(constants)
    except (KeyError, TypeError, AttributeError) as error:
        raise CexError(f"{constants_path}: missing or malformed field {error}") from None
    box = Sandbox(scenario, agent=agent)
    result = Replay(Schedule(scenario))

    def take(step: list[Any]) -> list[str]:
        result.schedule.steps.append(step)
        return box.apply(step)

    for number, (name, context, before, after) in enumerate(_steps(doc, path), 1):
        robot: str = context.get("r", "")
        found: list[str] = []
        if name in {"RobotReceive", "NetworkDropMessage"}:
            m = context["m"]
            index = next((i for i, msg in enumerate(box.inflight) if _same(msg, m)), None)
            if index is None:
                result.unmatched.append(f"step {number}: {name} of {m}: never sent")
                continue
            if name == "NetworkDropMessage":
                found = take(["drop", index])
            else:
                heads = [box.inflight[i] for i in box.heads()]
                head = next((k for k, msg in enumerate(heads) if _same(msg, m)), None)
                if head is None:
                    result.unmatched.append(
                        f"step {number}: {name} of {m}: {_reorder(box, m, before)}"
                    )
                    break
                kept = _count(_in_flight(after), m) == _count(_in_flight(before), m)
                found = take(["dup" if kept else "deliver", head])
        elif name == "RobotCrash":
            found = take(["crash", box.names.index(robot)])
            result.faults.append(f"crash:{robot}@{box.now:g}")
        elif name == "RobotSuspectRobot":
            found = take(["suspect", box.names.index(robot), box.names.index(context["q"])])
        elif name == "RobotAbandonTask":
            found = take(["abandon", box.names.index(robot)])
        elif name in _TIMED:
            armed = sorted(t for t, b in box.agents[robot].tasks.items() if b.timer is not None)
            task = _task_id(context["t"])
            if task not in armed:
                result.unmatched.append(f"step {number}: {name}({robot}, t{task}): no timer")
                continue
            found = take(["fire", box.names.index(robot), armed.index(task)])
        elif name in _SELECTS:
            index = box.names.index(robot)
            found = take(["advance", 1]) + take(["select", index, _task_id(context["t"])])
        elif robot:
            found = take(["advance", 1]) + take(["tick", box.names.index(robot)])
        if found and not result.violations:
            result.violations, result.at_step = found, number
    return result
