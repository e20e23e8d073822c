"""What makes `VIEW ModelView` (spec/MCDemircf.tla) a bisimulation that keeps every
predicate the checks read (spec/README.md, "Liveness on the quotient"): the spec reads a
robot's model of another robot only as failed-or-not, and the robot-model FSM moves
between those two classes the same way from every state of a class."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from demircf.verify.model_cfg import cfg_entries, parse_cfg
from demircf.verify.subsumption import tla_code
from generated import robot_fsm

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "spec"
FAILED = robot_fsm.RobotState("failed")

# A read of rstate that sees only failed-or-not, or an update through RobotStep.
INDEX = r"\[(?:[^\[\]]|\[[^\]]*\])+\]"  # [x], also [P[x]]
QUOTIENT_READ = re.compile(rf"rstate'?{INDEX}{INDEX} (?:=|#) \"failed\"")
UPDATE = re.compile(rf"rstate' = \[rstate EXCEPT !{INDEX}{INDEX} = RobotStep\(@, ")


def uses_of_rstate(text: str) -> list[tuple[int, str]]:
    """Each line that mentions rstate outside a comment, with its number."""
    found = []
    for number, code in enumerate(tla_code(text).splitlines(), 1):
        if "rstate" in code:
            found.append((number, code))
    return found


def reads_only_failed_or_not(code: str) -> bool:
    """The line reads rstate only as failed-or-not, or as a whole (declarations,
    UNCHANGED, the type invariant, Init, the update through RobotStep)."""
    rest = UPDATE.sub("", QUOTIENT_READ.sub("", code))
    return not re.search(r"rstate'?\s*\[", rest)


@pytest.mark.parametrize("module", ["Demircf.tla", "DemircfProperties.tla", "MCDemircf.tla"])
def test_the_protocol_reads_a_robot_model_only_as_failed_or_not(module: str) -> None:
    bad = [
        f"spec/{module}:{n}: {code.strip()}"
        for n, code in uses_of_rstate((SPEC / module).read_text())
        if not reads_only_failed_or_not(code)
    ]
    assert not bad, "reads of rstate beyond failed-or-not:\n" + "\n".join(bad)


def test_a_read_of_an_idle_or_executing_belief_would_be_seen() -> None:
    assert not reads_only_failed_or_not('    /\\ rstate[r][q] = "executing"')
    assert not reads_only_failed_or_not("    /\\ rstate'[r][q] # rstate[r][q]")
    assert reads_only_failed_or_not('    /\\ rstate[r][q] # "failed" /\\ alive[q]')


def test_the_robot_fsm_moves_between_failed_and_not_failed_alike_from_every_state() -> None:
    for event in robot_fsm.RobotEvent:
        for failed in (True, False):
            sources = [s for s in robot_fsm.RobotState if (s == FAILED) == failed]
            targets = {robot_fsm.step(s, event).state == FAILED for s in sources}
            assert len(targets) == 1, (event, failed, targets)


# VIEW CrashView (spec/README.md, "Crashed robots in the view"): no step reads a crashed
# robot's own variables.  Textual: a read of robot x's own variables, or a call that
# passes x to a definition that reads them, must sit in a definition that also tests
# alive[x]; a parameter a definition reads without the test passes the duty to its
# callers, up to the actions, each of which tests alive[r].
OWN_READ = re.compile(r"\b(?:tstate|owner|rstate|bids|coal|synced)'?\[(\w+)\]")
DEFINITION = re.compile(r"^(\w+)(?:\(([^)]*)\))? ==", re.M)
CALL = re.compile(r"\b(\w+)\(")
ACTIONS = {
    "RobotReceive", "RobotSelectTask", "RobotDirectExecute", "RobotCloseAuction",
    "RobotYieldAuction", "RobotStartTask", "RobotSynchronizeCoalition", "RobotQueryLeader",
    "RobotAchieveTask", "RobotFindUnachievable", "RobotAbandonTask", "RobotTakeOverTask",
    "RobotTimeoutTask", "RobotSuspectRobot", "RobotRebroadcastAchieved",
    "RobotBroadcastExecuting", "RobotBroadcastLeaderInfo", "RobotCrash",
}  # fmt: skip

Definitions = dict[str, tuple[list[str], str]]


def definitions(text: str) -> Definitions:
    """Each definition before `Next ==` (the actions and their helpers): its parameters
    and its body, comments stripped."""
    code = tla_code(text)
    code = code[: code.index("\nNext ==")]
    found = list(DEFINITION.finditer(code))
    ends = [m.start() for m in found[1:]] + [len(code)]
    params = [[p.strip() for p in (m.group(2) or "").split(",") if p.strip()] for m in found]
    return {
        m.group(1): (ps, code[m.end() : end])
        for m, ps, end in zip(found, params, ends, strict=True)
    }


def guarded(body: str, robot: str) -> bool:
    """The definition tests whether `robot` is alive."""
    return re.search(rf"\balive'?\[{re.escape(robot)}\]", body) is not None


def calls(body: str) -> list[tuple[str, list[str]]]:
    """Every call `Name(a, b, ...)` in `body`, nested ones too, with its arguments split
    at the top-level commas."""
    found = []
    for call in CALL.finditer(body):
        depth, args, start = 0, [], call.end()
        for i in range(call.end(), len(body)):
            ch = body[i]
            if ch in "([{<" and not (ch == "<" and body[i + 1 : i + 2] != "<"):
                depth += 1
            elif ch in ")]}>" and not (ch == ">" and body[i + 1 : i + 2] != ">"):
                if depth == 0:
                    args.append(body[start:i].strip())
                    break
                depth -= 1
            elif ch == "," and depth == 0:
                args.append(body[start:i].strip())
                start = i + 1
        found.append((call.group(1), args))
    return found


def robots_read(body: str, defs: Definitions, duty: dict[str, set[int]]) -> set[str]:
    """The robots whose own variables `body` reads, itself or through a call."""
    used = set(OWN_READ.findall(body))
    for name, args in calls(body):
        if name in defs:
            used |= {args[i] for i in duty[name] if i < len(args)}
    return used


def unguarded_crash_reads(text: str) -> tuple[list[str], dict[str, set[str]]]:
    """The reads of a robot's own variables that no alive test covers, and, for each
    definition, the parameters it reads without one (its callers must test them)."""
    defs = definitions(text)
    duty: dict[str, set[int]] = {name: set() for name in defs}
    changed = True
    while changed:  # a fixpoint: a parameter passed on untested is read untested
        changed = False
        for name, (params, body) in defs.items():
            used = robots_read(body, defs, duty)
            new = {i for i, p in enumerate(params) if p in used and not guarded(body, p)}
            if not new <= duty[name]:
                duty[name] |= new
                changed = True
    bad = [
        f"{name}: {x}"
        for name, (params, body) in defs.items()
        for x in sorted(robots_read(body, defs, duty))
        if x not in params and not guarded(body, x)
    ]
    return bad, {name: {defs[name][0][i] for i in idx} for name, idx in duty.items() if idx}


def test_no_step_reads_a_crashed_robots_own_variables() -> None:
    bad, duty = unguarded_crash_reads((SPEC / "Demircf.tla").read_text())
    assert not bad, "reads of a robot's own variables with no alive test:\n" + "\n".join(bad)
    defined = set(definitions((SPEC / "Demircf.tla").read_text()))
    assert defined >= ACTIONS, ACTIONS - defined
    assert not ACTIONS & set(duty), {a: duty[a] for a in ACTIONS & set(duty)}


def test_an_untested_read_of_another_robot_would_be_seen() -> None:
    text = (SPEC / "Demircf.tla").read_text()
    peer = "         /\\ alive[q] /\\ Hears(r, q)\n         /\\ \\/ tstate[q][t] \\in {"
    assert peer in text
    seeded = text.replace(peer, "         /\\ \\/ tstate[q][t] \\in {")
    assert "RobotBroadcastLeaderInfo: q" in unguarded_crash_reads(seeded)[0]
    own = '    /\\ alive[r] /\\ tstate[r][t] = "self_inexec" /\\ t \\notin'
    assert own in text
    seeded = text.replace(own, '    /\\ tstate[r][t] = "self_inexec" /\\ t \\notin')
    assert unguarded_crash_reads(seeded)[1]["RobotAchieveTask"] == {"r"}


# What the models under CrashView may check (spec/README.md, "Crashed robots in the
# view"): each reads a robot's own variables one robot at a time, with the world only
# through done, which never falls back, or behind alive; so it holds in a state whose
# crashed robots froze other values than those of the state TLC explored.
FREEZE_SAFE = {
    "TypeOK", "BelievedAchievedIsDone", "OneExclusiveRole", "HardDepsBeforeExecution",
    "ExecutorsCapable", "JointAchievement", "SyncBeforeJointExecution",
    "CopiesOfTheirTaskTypes", "CopiesBetweenLiveRobots", "AchievedIsAbsorbing",
    "CostlierExecutorYields", "TeammatesAreNotRivals", "CrashedRobotsFrozen",
    "HolderInCoalition",
}  # fmt: skip


def cfg_checks(text: str) -> tuple[str | None, set[str]]:
    """The VIEW of a cfg and the names under its INVARIANTS and PROPERTIES."""
    sections = parse_cfg(text)
    view = cfg_entries(sections, "VIEW")
    names = cfg_entries(sections, "INVARIANTS") | cfg_entries(sections, "PROPERTIES")
    return (min(view) if view else None), names


def test_the_models_under_crash_view_check_only_what_a_freeze_keeps() -> None:
    crash_models = []
    for cfg in sorted((SPEC / "models").glob("*.cfg")):
        view, names = cfg_checks(cfg.read_text())
        if view == "CrashView":
            crash_models.append(cfg.name)
            assert names <= FREEZE_SAFE, (cfg.name, names - FREEZE_SAFE)
            assert "CrashedRobotsFrozen" in names, cfg.name
    assert crash_models, "no model runs under CrashView"


def test_a_check_outside_the_freeze_safe_set_would_be_seen() -> None:
    cfg = "VIEW CrashView\nINVARIANTS\n    TypeOK\n    NeverAchieved\nPROPERTIES\n    Settles\n"
    view, names = cfg_checks(cfg)
    assert view == "CrashView" and names - FREEZE_SAFE == {"NeverAchieved", "Settles"}


def test_calls_are_read_with_nested_arguments() -> None:
    assert calls("Costliest(Partners(q), t) /\\ F(<<a, b>>, Cost[x][t] < 2)") == [
        ("Costliest", ["Partners(q)", "t"]),
        ("Partners", ["q"]),
        ("F", ["<<a, b>>", "Cost[x][t] < 2"]),
    ]
