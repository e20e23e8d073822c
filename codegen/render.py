"""The Jinja2 environment and the helpers the templates in ``codegen/templates`` call.

One template renders one file of ``generated/``. The environment is configured once
here; the helpers lay out docstrings and the longer expressions (``codegen.pylayout``)
so that the output is already what ``ruff format`` would make of it.
"""

from __future__ import annotations

import textwrap
from collections.abc import Iterable, Sequence

import jinja2

from codegen.ir import EmitPair, GuardGroup, Name, Pairs, Spec, TaskRow, Timer
from codegen.pylayout import LINE_LENGTH, Atom, Brackets, Call, Expr, Keyed, render

OUTPUTS = {
    "__init__.py": ("__init__.py.j2", ()),
    "message_types.py": ("message_types.py.j2", ("DemircfMessages",)),
    "task_fsm.py": ("task_fsm.py.j2", ("DemircfTaskFSM",)),
    "robot_fsm.py": ("robot_fsm.py.j2", ("DemircfRobotFSM",)),
    "roles.py": ("roles.py.j2", ("DemircfRoles",)),
}
"""Each generated file: its template and the spec modules it renders (all, when empty)."""


def paragraphs(text: str | Sequence[str]) -> list[str]:
    """Comment lines joined into paragraphs; an empty line separates two."""
    source = [text] if isinstance(text, str) else list(text)
    found: list[str] = []
    current: list[str] = []
    for line in source:
        if line.strip():
            current.append(line.strip())
        elif current:
            found.append(" ".join(" ".join(current).split()))
            current = []
    if current:
        found.append(" ".join(" ".join(current).split()))
    return found


def _escape(text: str) -> str:
    return text.replace("\\", "\\\\").replace('"""', '\\"\\"\\"')


def sentence(text: str) -> str:
    """A comment as a docstring sentence: capitalised, ending with a full stop."""
    text = text.strip()
    if not text:
        return text
    text = text[0].upper() + text[1:]
    return text if text[-1] in ".!?" else f"{text}."


def described(doc: Sequence[str], fallback: str, definition: str) -> list[str]:
    """The spec's comment on a definition (or ``fallback``), naming the definition."""
    parts = paragraphs(doc) or [fallback]
    first = f"{parts[0].rstrip('. ')} ({definition})."
    lines = [first]
    for part in parts[1:]:
        lines += ["", part]
    return lines


def docstring(text: str | Sequence[str], indent: int = 0) -> str:
    """A docstring at ``indent``: one line when it fits, else wrapped paragraphs."""
    pad = " " * indent
    parts = [_escape(p) for p in paragraphs(text)]
    if len(parts) == 1 and len(f'{pad}"""{parts[0]}"""') <= LINE_LENGTH:
        closing = " " if parts[0].endswith('"') else ""
        return f'{pad}"""{parts[0]}{closing}"""'
    body: list[str] = []
    width = LINE_LENGTH - indent
    for number, part in enumerate(parts):
        if number:
            body.append("")
        opener = '"""' if number == 0 else ""
        wrapped = textwrap.wrap(
            part, width, initial_indent=opener, break_long_words=False, break_on_hyphens=False
        )
        if len(parts) == 1 and len(wrapped) == 1:
            # ruff joins a lone content line with the closing quotes: split it instead
            wrapped = textwrap.wrap(
                part,
                width - 3,
                initial_indent=opener,
                break_long_words=False,
                break_on_hyphens=False,
            )
        body.extend(wrapped)
    lines = [f"{pad}{line}" if line else "" for line in body]
    return "\n".join([*lines, f'{pad}"""'])


def comment(lines: Sequence[str], indent: int = 0) -> str:
    """Spec comment lines as Python ``#`` comments, wrapped to the line length."""
    pad = " " * indent
    width = LINE_LENGTH - indent - 2
    wrapped = [part for line in lines for part in textwrap.wrap(line, width) or [""]]
    return "\n".join(f"{pad}# {part}".rstrip() for part in wrapped)


def guard_doc(guard: Name, group: GuardGroup) -> str:
    """``SenderCheaper (vs SelfCheaper): <the group's comment>.``"""
    others = " / ".join(m.text for m in group.members if m.text != guard.text)
    text = f"{guard.text} (vs {others})" if others else guard.text
    return f"{text}: {group.doc}." if group.doc else f"{text}."


def member(enum: str, name: Name) -> str:
    """``Enum.MEMBER`` for a spec name."""
    return f"{enum}.{name.constant}"


def enum_set(enum: str, names: Iterable[Name], prefix: str = "", indent: int = 0) -> str:
    """``frozenset({Enum.A, ...})`` after ``prefix``."""
    atoms = tuple(Atom(member(enum, name)) for name in names)
    expr = Call("frozenset", (Brackets("{", "}", atoms),) if atoms else ())
    return render(expr, indent, prefix)


def enum_map(
    pairs: Iterable[tuple[str, Expr]], prefix: str = "", indent: int = 0, suffix: str = ""
) -> str:
    """``MappingProxyType({key: value, ...})`` after ``prefix``."""
    items = tuple(Keyed(key, ": ", value) for key, value in pairs)
    return render(Call("MappingProxyType", (Brackets("{", "}", items),)), indent, prefix, suffix)


def name_map(pairs: Pairs, key_enum: str, value_enum: str, prefix: str = "") -> str:
    """A spec map such as ``MsgTaskEvent`` as a read-only mapping; ``value_enum`` empty
    keeps the values as strings."""
    items = (
        (
            member(key_enum, key),
            Atom(member(value_enum, value) if value_enum else pystr(value.text)),
        )
        for key, value in pairs.pairs
    )
    return enum_map(items, prefix)


def timer_map(timers: Sequence[Timer], prefix: str = "") -> str:
    """``TaskTimers`` as a mapping from a state to the timers entering it arms."""
    by_state: dict[str, list[Name]] = {}
    states: dict[str, Name] = {}
    for timer in timers:
        by_state.setdefault(timer.state.text, []).append(timer.timer)
        states.setdefault(timer.state.text, timer.state)
    items = (
        (member("TaskState", states[text]), enum_tuple("TaskTimer", names))
        for text, names in by_state.items()
    )
    return enum_map(items, prefix)


def pystr(text: str) -> str:
    """A Python string literal, double-quoted as ruff writes it."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def enum_tuple(enum: str, names: Iterable[Name]) -> Expr:
    """``(Enum.A, ...)`` as an expression."""
    return Brackets("(", ")", tuple(Atom(member(enum, name)) for name in names))


def emit_expr(emits: Sequence[EmitPair]) -> Expr:
    """The ``emit`` field of a task row: ``(Emit(MsgType.X, Recipient.Y), ...)``."""
    calls = tuple(
        Call("Emit", (Atom(member("MsgType", e.msg_type)), Atom(member("Recipient", e.to))))
        for e in emits
    )
    return Brackets("(", ")", calls)


def task_row(row: TaskRow, events: dict[str, str]) -> Expr:
    """One ``TaskTransition(...)``, one field per line."""
    effects = tuple(Atom(member("TaskEffect", d)) for d in row.do)
    fields = (
        Keyed("from_", "=", Atom(member("TaskState", row.from_))),
        Keyed("on", "=", Atom(member(events[row.on.text], row.on))),
        Keyed("guard", "=", Atom(member("TaskGuard", row.guard))),
        Keyed("to", "=", Atom(member("TaskState", row.to))),
        Keyed("owner", "=", Atom(member("OwnerUpdate", row.owner))),
        Keyed("emit", "=", emit_expr(row.emit)),
        Keyed("do", "=", Call("frozenset", (Brackets("{", "}", effects),) if effects else ())),
    )
    return Call("TaskTransition", fields, explode=True)


def environment() -> jinja2.Environment:
    """The one Jinja2 environment codegen renders with."""
    env = jinja2.Environment(
        loader=jinja2.PackageLoader("codegen", "templates"),
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        undefined=jinja2.StrictUndefined,
        autoescape=False,
    )
    env.filters["pystr"] = pystr
    env.filters["sentence"] = sentence
    env.globals.update(
        docstring=docstring,
        described=described,
        guard_doc=guard_doc,
        comment=comment,
        member=member,
        enum_set=enum_set,
        name_map=name_map,
        timer_map=timer_map,
        task_row=task_row,
        layout=render,
    )
    return env


def render_all(spec: Spec, command: str) -> dict[str, str]:
    """Every file of ``generated/``, by file name."""
    env = environment()
    event_enums = {e.text: "LocalTaskEvent" for e in spec.task.local_events.members}
    event_enums.update({e.text: "MessageTaskEvent" for e in spec.task.message_events.members})
    files = {}
    for filename, (template, names) in OUTPUTS.items():
        sources = [spec.module(n) for n in names] if names else list(spec.modules)
        text = env.get_template(template).render(
            spec=spec, sources=sources, command=command, event_enums=event_enums
        )
        files[filename] = text
    return files
