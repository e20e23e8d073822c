"""The intermediate representation codegen builds from the spec and renders into Python.

Every name keeps the place it is written (``Loc``), so validation can point at the
spec line. Sequences keep the spec's written order, which makes the output
deterministic and keeps a one-row edit of the spec a one-line edit of the code.
"""

from __future__ import annotations

import keyword
from dataclasses import dataclass

from codegen.errors import Loc


def words(text: str) -> list[str]:
    """Split a spec name into words: ``RecvAuction`` and ``self_inexec`` both give two."""
    found: list[str] = []
    current = ""
    for index, char in enumerate(text):
        if not char.isalnum():
            if current:
                found.append(current)
            current = ""
            continue
        previous = text[index - 1] if index else ""
        following = text[index + 1] if index + 1 < len(text) else ""
        boundary = char.isupper() and (
            previous.islower() or previous.isdigit() or (previous.isupper() and following.islower())
        )
        if boundary and current:
            found.append(current)
            current = ""
        current += char
    if current:
        found.append(current)
    return found


def is_python_name(text: str) -> bool:
    """Whether ``text`` can name a Python attribute."""
    return text.isidentifier() and not keyword.iskeyword(text) and not text.startswith("_")


@dataclass(frozen=True)
class Name:
    """A name the spec declares or uses, where it is written, and its comment."""

    text: str
    loc: Loc
    doc: str = ""

    @property
    def constant(self) -> str:
        """The enum member name: ``RecvAuction`` gives ``RECV_AUCTION``."""
        return "_".join(words(self.text)).upper()

    @property
    def method(self) -> str:
        """The method name: ``CanBid`` gives ``can_bid``."""
        return "_".join(words(self.text)).lower()


@dataclass(frozen=True)
class Vocabulary:
    """A declared set of names, such as ``TaskStates``: it becomes an enum or a frozenset."""

    definition: str
    loc: Loc
    doc: tuple[str, ...]
    members: tuple[Name, ...]

    def texts(self) -> set[str]:
        """The declared names."""
        return {member.text for member in self.members}

    @property
    def constant(self) -> str:
        """The Python constant: ``ExclusiveTaskStates`` gives ``EXCLUSIVE_TASK_STATES``."""
        return "_".join(words(self.definition)).upper()


@dataclass(frozen=True)
class Pairs:
    """A record written as a map, such as ``MsgTaskEvent`` (message type -> event)."""

    definition: str
    loc: Loc
    doc: tuple[str, ...]
    pairs: tuple[tuple[Name, Name], ...]


@dataclass(frozen=True)
class EmitPair:
    """One ``<<type, recipient>>`` pair of a row's ``emit``."""

    msg_type: Name
    to: Name


@dataclass(frozen=True)
class TaskRow:
    """One row ``R(from, on, guard, to, owner, emit, do)`` of ``TaskTransitions``."""

    label: str
    loc: Loc
    lead: tuple[str, ...]
    from_: Name
    on: Name
    guard: Name
    to: Name
    owner: Name
    emit: tuple[EmitPair, ...]
    do: tuple[Name, ...]


@dataclass(frozen=True)
class RobotRow:
    """One row ``RR(from, on, to)`` of ``RobotTransitions``."""

    label: str
    loc: Loc
    lead: tuple[str, ...]
    from_: Name
    on: Name
    to: Name


@dataclass(frozen=True)
class GuardGroup:
    """A member of ``TaskGuardGroups``: mutually exclusive guards covering every case."""

    loc: Loc
    doc: str
    members: tuple[Name, ...]


@dataclass(frozen=True)
class Timer:
    """A ``[state, timer]`` record of ``TaskTimers``: entering ``state`` arms ``timer``."""

    state: Name
    timer: Name


@dataclass(frozen=True)
class TaskFSM:
    """``DemircfTaskFSM``: the task-model FSM (thesis §4.8.1)."""

    states: Vocabulary
    initial: Name
    state_sets: tuple[Vocabulary, ...]
    local_events: Vocabulary
    message_events: Vocabulary
    events: Vocabulary
    msg_event: Pairs
    guard_groups: tuple[GuardGroup, ...]
    guard_groups_loc: Loc
    guard_groups_doc: tuple[str, ...]
    guards: Vocabulary
    owner_updates: Vocabulary
    effects: Vocabulary
    default: Name
    timers: tuple[Timer, ...]
    timers_loc: Loc
    timers_doc: tuple[str, ...]
    rows: tuple[TaskRow, ...]
    rows_loc: Loc

    @property
    def timer_names(self) -> Vocabulary:
        """The distinct timer names of ``TaskTimers``, in written order."""
        seen: dict[str, Name] = {}
        for timer in self.timers:
            seen.setdefault(timer.timer.text, timer.timer)
        return Vocabulary("TaskTimers", self.timers_loc, self.timers_doc, tuple(seen.values()))


@dataclass(frozen=True)
class RobotFSM:
    """``DemircfRobotFSM``: what a robot believes of each other robot (thesis §4.8.1)."""

    states: Vocabulary
    initial: Name
    events: Vocabulary
    msg_event: Pairs
    default: Name
    rows: tuple[RobotRow, ...]
    rows_loc: Loc


@dataclass(frozen=True)
class Messages:
    """``DemircfMessages``: the message types of Table 4.3 and the recipient kinds."""

    types: Vocabulary
    geometry: Vocabulary
    modelled: Vocabulary
    arg_meaning: Pairs
    recipients: Vocabulary


@dataclass(frozen=True)
class Roles:
    """``DemircfRoles``: the roles of §4.6.3 and the role each task state confers."""

    roles: Vocabulary
    exclusive: Vocabulary
    role_of_state: Pairs


@dataclass(frozen=True)
class SourceModule:
    """A spec module codegen read: its file name, SHA-256 and opening comment."""

    name: str
    filename: str
    sha256: str
    doc: tuple[str, ...]


@dataclass(frozen=True)
class Spec:
    """Everything codegen reads from ``spec/``."""

    task: TaskFSM
    robot: RobotFSM
    messages: Messages
    roles: Roles
    modules: tuple[SourceModule, ...]

    def module(self, name: str) -> SourceModule:
        """The source module called ``name``."""
        return next(module for module in self.modules if module.name == name)
