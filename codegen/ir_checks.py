"""Checks of the IR before anything is rendered; each problem names the spec line.

The task table may hold several rows on one (from, on) when their guards are
different members of one group of ``TaskGuardGroups`` (Demircf.tla's
``TaskTableAssumption``); the robot table must have one row per (from, on)
(``RobotTableAssumption``). Beyond those assumptions codegen also refuses a state no
transition reaches from the initial state and an event that no table uses.
"""

from __future__ import annotations

from collections.abc import Iterable

from codegen.errors import SpecError
from codegen.ir import GuardGroup, Name, Pairs, Spec, TaskRow, Vocabulary, is_python_name

TASK_DEFAULTS = ("ignore", "error")
ROBOT_DEFAULTS = ("keep", "error")


def validate(spec: Spec) -> list[SpecError]:
    """Every problem of the spec, in no particular order (SpecErrors sorts them)."""
    errors: list[SpecError] = []
    errors += _vocabularies(spec)
    errors += _subsets(spec)
    errors += _maps(spec)
    errors += _guard_groups(spec.task.guard_groups, spec.task.guards)
    errors += _defaults(spec)
    errors += _timers(spec)
    errors += _task_rows(spec)
    errors += _robot_rows(spec)
    errors += _reachable(
        spec.task.states, spec.task.initial, [(r.from_, r.to) for r in spec.task.rows]
    )
    errors += _reachable(
        spec.robot.states, spec.robot.initial, [(r.from_, r.to) for r in spec.robot.rows]
    )
    used_task = {row.on.text for row in spec.task.rows}
    for events in (spec.task.local_events, spec.task.message_events):
        errors += _unused(events, used_task, "TaskTransitions")
    errors += _unused(
        spec.robot.events, {row.on.text for row in spec.robot.rows}, "RobotTransitions"
    )
    return errors


def _error(name: Name, message: str) -> SpecError:
    return SpecError(name.loc, message)


def _vocabularies(spec: Spec) -> list[SpecError]:
    """Names listed twice, and names that make no Python identifier (or collide)."""
    errors = []
    enums = (
        spec.task.states,
        spec.task.local_events,
        spec.task.message_events,
        spec.task.guards,
        spec.task.owner_updates,
        spec.task.effects,
        spec.task.timer_names,
        spec.robot.states,
        spec.robot.events,
        spec.messages.types,
        spec.messages.recipients,
        spec.roles.roles,
    )
    for vocabulary in enums:
        seen: dict[str, Name] = {}
        for member in vocabulary.members:
            if not is_python_name(member.constant.lower()):
                errors.append(_error(member, f'"{member.text}" makes no Python name'))
            elif member.constant in seen:
                other = seen[member.constant]
                if other.text == member.text:
                    message = f'"{member.text}" is listed twice'
                else:
                    message = f'"{member.text}" and "{other.text}" both become {member.constant}'
                errors.append(_error(member, message))
            seen.setdefault(member.constant, member)
    return errors


def _undeclared(names: Iterable[Name], declared: Vocabulary, what: str) -> list[SpecError]:
    texts = declared.texts()
    return [
        _error(name, f'{what} "{name.text}" is not declared in {declared.definition}')
        for name in names
        if name.text not in texts
    ]


def _subsets(spec: Spec) -> list[SpecError]:
    """Derived sets lie inside the sets they are drawn from."""
    task, messages, roles = spec.task, spec.messages, spec.roles
    errors = _undeclared([task.initial], task.states, "state")
    for states in task.state_sets:
        errors += _undeclared(states.members, task.states, "state")
    errors += _undeclared([spec.robot.initial], spec.robot.states, "state")
    errors += _undeclared(messages.geometry.members, messages.types, "message type")
    errors += _undeclared(roles.exclusive.members, roles.roles, "role")
    local, message = task.local_events.texts(), task.message_events.texts()
    for event in task.message_events.members:
        if event.text in local:
            errors.append(_error(event, f'event "{event.text}" is both local and a message event'))
    if task.events.texts() != local | message:
        errors.append(SpecError(task.events.loc, "must be LocalTaskEvents \\cup MessageTaskEvents"))
    modelled = messages.types.texts() - messages.geometry.texts()
    if messages.modelled.texts() != modelled:
        errors.append(SpecError(messages.modelled.loc, "must be MsgTypes \\ GeometryMsgTypes"))
    return errors


def _maps(spec: Spec) -> list[SpecError]:
    """The keys and values of the record-shaped maps are declared names."""
    task, robot, messages, roles = spec.task, spec.robot, spec.messages, spec.roles
    errors = _map(task.msg_event, messages.modelled, "message type", task.message_events, "event")
    errors += _map(robot.msg_event, messages.modelled, "message type", robot.events, "event")
    errors += _map(roles.role_of_state, task.states, "state", roles.roles, "role")
    errors += _undeclared(
        (k for k, _ in messages.arg_meaning.pairs), messages.types, "message type"
    )
    return errors


def _map(
    pairs: Pairs, keys: Vocabulary, key_what: str, values: Vocabulary, value_what: str
) -> list[SpecError]:
    errors = _undeclared((k for k, _ in pairs.pairs), keys, key_what)
    return errors + _undeclared((v for _, v in pairs.pairs), values, value_what)


def _guard_groups(groups: tuple[GuardGroup, ...], guards: Vocabulary) -> list[SpecError]:
    """Each guard sits in one group, and TaskGuards is their union."""
    errors = []
    home: dict[str, GuardGroup] = {}
    for group in groups:
        for member in group.members:
            if member.text in home and home[member.text] is not group:
                where = home[member.text].loc.line
                errors.append(
                    _error(member, f'guard "{member.text}" is also in the group of line {where}')
                )
            home.setdefault(member.text, group)
    if set(home) != guards.texts():
        errors.append(SpecError(guards.loc, "must be UNION TaskGuardGroups"))
    return errors


def _defaults(spec: Spec) -> list[SpecError]:
    """The behaviour for unlisted (state, event) pairs is one codegen knows."""
    errors = []
    for name, allowed in ((spec.task.default, TASK_DEFAULTS), (spec.robot.default, ROBOT_DEFAULTS)):
        if name.text not in allowed:
            choices = " or ".join(f'"{a}"' for a in allowed)
            errors.append(_error(name, f'default "{name.text}" is unknown; use {choices}'))
    if spec.task.default.text == "ignore" and "keep" not in spec.task.owner_updates.texts():
        errors.append(
            SpecError(
                spec.task.owner_updates.loc, 'TaskDefault "ignore" keeps the owner: declare "keep"'
            )
        )
    return errors


def _timers(spec: Spec) -> list[SpecError]:
    errors = _undeclared((t.state for t in spec.task.timers), spec.task.states, "state")
    seen = set()
    for timer in spec.task.timers:
        pair = (timer.state.text, timer.timer.text)
        if pair in seen:
            errors.append(_error(timer.timer, f'state "{pair[0]}" arms "{pair[1]}" twice'))
        seen.add(pair)
    return errors


def _task_rows(spec: Spec) -> list[SpecError]:
    task, messages = spec.task, spec.messages
    errors = []
    states, events = task.states.texts(), task.events.texts()
    guards, owners = task.guards.texts(), task.owner_updates.texts()
    effects, recipients = task.effects.texts(), messages.recipients.texts()
    for row in task.rows:
        checks: tuple[tuple[Iterable[Name], set[str], str], ...] = (
            ([row.from_], states, "starts from undeclared state"),
            ([row.to], states, "goes to undeclared state"),
            ([row.on], events, "is on undeclared event"),
            ([row.guard], guards, "uses undeclared guard"),
            ([row.owner], owners, "sets undeclared owner update"),
            (row.do, effects, "applies undeclared effect"),
            ([e.to for e in row.emit], recipients, "sends to undeclared recipient"),
        )
        for names, declared, message in checks:
            for name in names:
                if name.text not in declared:
                    errors.append(_error(name, f'row {row.label} {message} "{name.text}"'))
        for emit in row.emit:
            kind = emit.msg_type
            if kind.text not in messages.types.texts():
                errors.append(
                    _error(kind, f'row {row.label} emits undeclared message type "{kind.text}"')
                )
            elif kind.text not in messages.modelled.texts():
                message = (
                    f'row {row.label} emits "{kind.text}", which is not modelled (GeometryMsgTypes)'
                )
                errors.append(_error(kind, message))
        errors += _repeats(row, [(e.msg_type.text, e.to.text) for e in row.emit], "emit")
        errors += _repeats(row, [(d.text,) for d in row.do], "do")
    return errors + _task_keys(spec)


def _repeats(row: TaskRow, items: list[tuple[str, ...]], field: str) -> list[SpecError]:
    duplicates = sorted({item for item in items if items.count(item) > 1})
    return [
        SpecError(row.loc, f"row {row.label} lists {', '.join(item)} twice in {field}")
        for item in duplicates
    ]


def _task_keys(spec: Spec) -> list[SpecError]:
    """Rows on one (from, on) are told apart by exclusive guards of one group."""
    groups = {m.text: g for g in spec.task.guard_groups for m in g.members}
    by_key: dict[tuple[str, str], list[TaskRow]] = {}
    errors = []
    for row in spec.task.rows:
        by_key.setdefault((row.from_.text, row.on.text), []).append(row)
    for (source, event), rows in by_key.items():
        first_of_guard: dict[str, TaskRow] = {}
        for row in rows:
            earlier = first_of_guard.get(row.guard.text)
            if earlier is not None:
                key = f'("{source}", "{event}", "{row.guard.text}")'
                message = (
                    f"row {row.label} duplicates the key (from, on, guard) = {key} "
                    f"of the row at line {earlier.loc.line}"
                )
                errors.append(SpecError(row.loc, message))
                continue
            first_of_guard[row.guard.text] = row
            first = rows[0]
            group = groups.get(row.guard.text)
            if row is first or group is None or groups.get(first.guard.text) is None:
                continue
            if group is not groups[first.guard.text] or len(group.members) < 2:
                message = (
                    f'row {row.label} shares (from, on) = ("{source}", "{event}") with the row at '
                    f'line {first.loc.line}, but guards "{first.guard.text}" and '
                    f'"{row.guard.text}" are not exclusive members of one TaskGuardGroups '
                    "group (duplicate key)"
                )
                errors.append(SpecError(row.loc, message))
    return errors


def _robot_rows(spec: Spec) -> list[SpecError]:
    robot = spec.robot
    errors = []
    states, events = robot.states.texts(), robot.events.texts()
    first: dict[tuple[str, str], int] = {}
    for row in robot.rows:
        for name, declared, message in (
            (row.from_, states, "starts from undeclared state"),
            (row.to, states, "goes to undeclared state"),
            (row.on, events, "is on undeclared event"),
        ):
            if name.text not in declared:
                errors.append(_error(name, f'row {row.label} {message} "{name.text}"'))
        key = (row.from_.text, row.on.text)
        if key in first:
            message = (
                f'row {row.label} duplicates the key (from, on) = ("{key[0]}", "{key[1]}") '
                f"of the row at line {first[key]}"
            )
            errors.append(SpecError(row.loc, message))
        first.setdefault(key, row.loc.line)
    return errors


def _reachable(
    states: Vocabulary, initial: Name, edges: list[tuple[Name, Name]]
) -> list[SpecError]:
    """States that no chain of transitions reaches from the initial state."""
    successors: dict[str, set[str]] = {}
    for source, goal in edges:
        successors.setdefault(source.text, set()).add(goal.text)
    reached = {initial.text}
    frontier = [initial.text]
    while frontier:
        for target in successors.get(frontier.pop(), ()):
            if target not in reached:
                reached.add(target)
                frontier.append(target)
    return [
        _error(
            s,
            f'state "{s.text}" is reached by no transition from the initial state "{initial.text}"',
        )
        for s in states.members
        if s.text not in reached
    ]


def _unused(events: Vocabulary, used: set[str], table: str) -> list[SpecError]:
    return [
        _error(e, f'event "{e.text}" is used by no row of {table}')
        for e in events.members
        if e.text not in used
    ]
