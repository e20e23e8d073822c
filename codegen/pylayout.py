"""Python expressions laid out the way ``ruff format`` lays them out, for the templates.

An expression goes on one line when it fits in ``LINE_LENGTH``; otherwise its
brackets open and each element takes its own line with a trailing comma, and the
elements are laid out the same way, one level deeper. A call with one argument moves
that argument to its own line without a comma. ``explode=True`` keeps a call open
even when it fits (ruff honours the trailing comma), so each field of a table row
stays on its own line and a one-field change in the spec is a one-line change here.
"""

from __future__ import annotations

from dataclasses import dataclass

LINE_LENGTH = 100
INDENT = 4


@dataclass(frozen=True)
class Atom:
    """Text that is never split: a name, a literal."""

    text: str


@dataclass(frozen=True)
class Call:
    """``func(args)``."""

    func: str
    args: tuple[Expr, ...]
    explode: bool = False


@dataclass(frozen=True)
class Brackets:
    """A tuple ``(...)``, set ``{...}`` or dict display; a one-item tuple gets its comma."""

    open: str
    close: str
    items: tuple[Expr, ...]


@dataclass(frozen=True)
class Keyed:
    """``key=value`` in a call, or ``key: value`` in a dict (``sep`` says which)."""

    key: str
    sep: str
    value: Expr


Expr = Atom | Call | Brackets | Keyed


def flat(expr: Expr) -> str:
    """The expression on one line."""
    if isinstance(expr, Atom):
        return expr.text
    if isinstance(expr, Call):
        return f"{expr.func}({', '.join(flat(arg) for arg in expr.args)})"
    if isinstance(expr, Keyed):
        return f"{expr.key}{expr.sep}{flat(expr.value)}"
    inner = ", ".join(flat(item) for item in expr.items)
    lone_tuple_comma = "," if expr.open == "(" and len(expr.items) == 1 else ""
    return f"{expr.open}{inner}{lone_tuple_comma}{expr.close}"


def _forced(expr: Expr) -> bool:
    if isinstance(expr, Call):
        return expr.explode or any(_forced(arg) for arg in expr.args)
    if isinstance(expr, Brackets):
        return any(_forced(item) for item in expr.items)
    if isinstance(expr, Keyed):
        return _forced(expr.value)
    return False


def lines(expr: Expr, indent: int = 0, prefix: str = "", suffix: str = "") -> list[str]:
    """The expression as lines at ``indent``, after ``prefix`` and before ``suffix``."""
    pad = " " * indent
    one = f"{pad}{prefix}{flat(expr)}{suffix}"
    if isinstance(expr, Atom) or (len(one) <= LINE_LENGTH and not _forced(expr)):
        return [one]
    if isinstance(expr, Keyed):
        return lines(expr.value, indent, f"{prefix}{expr.key}{expr.sep}", suffix)
    deeper = indent + INDENT
    if isinstance(expr, Call):
        head, items, close = f"{expr.func}(", expr.args, ")"
        if len(items) == 1 and not expr.explode:
            body = lines(items[0], deeper)
            return [f"{pad}{prefix}{head}", *body, f"{pad}{close}{suffix}"]
    else:
        head, items, close = expr.open, expr.items, expr.close
    body = [line for item in items for line in lines(item, deeper, suffix=",")]
    return [f"{pad}{prefix}{head}", *body, f"{pad}{close}{suffix}"]


def render(expr: Expr, indent: int = 0, prefix: str = "", suffix: str = "") -> str:
    """``lines`` joined into one string."""
    return "\n".join(lines(expr, indent, prefix, suffix))
