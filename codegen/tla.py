"""TLA+ modules read with tree-sitter-tlaplus, and their constant definitions evaluated.

Codegen never matches TLA+ text with regular expressions: a module is parsed into a
syntax tree, and each definition codegen needs is evaluated from that tree. The
evaluator covers the constant fragment the FSM and vocabulary modules are written in:
strings, numbers, set/tuple/record literals, references to other definitions,
applications of record-building operators such as ``R(f, e, ...)``, and the set
operators ``\\cup``, ``\\cap``, ``\\`` and ``UNION``.
"""

from __future__ import annotations

import hashlib
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path

import tree_sitter_tlaplus
from tree_sitter import Language, Node, Parser

from codegen.errors import Loc, SpecError, SpecErrors

with warnings.catch_warnings():
    # tree-sitter-tlaplus 1.5.0 hands over its grammar as an int, which tree-sitter 0.25
    # still accepts but deprecates; both are pinned in pyproject.toml.
    warnings.filterwarnings("ignore", "int argument support", DeprecationWarning)
    LANGUAGE = Language(tree_sitter_tlaplus.language())


@dataclass(frozen=True, kw_only=True)
class Value:
    """A constant TLA+ value with the place it is written and the comments around it."""

    loc: Loc
    label: str = ""
    lead: tuple[str, ...] = ()
    """Comment lines standing alone right above it, inside a set literal."""
    note: str = ""
    """The comment that ends its line."""


@dataclass(frozen=True, kw_only=True)
class Str(Value):
    """A string."""

    text: str


@dataclass(frozen=True, kw_only=True)
class Num(Value):
    """A natural number."""

    number: int


@dataclass(frozen=True, kw_only=True)
class SetV(Value):
    """A finite set; ``items`` keep the written order (and any element written twice)."""

    items: tuple[Value, ...]


@dataclass(frozen=True, kw_only=True)
class Tup(Value):
    """A tuple ``<<a, b>>``."""

    items: tuple[Value, ...]


@dataclass(frozen=True, kw_only=True)
class Rec(Value):
    """A record ``[f |-> v, ...]``."""

    fields: tuple[tuple[str, Value], ...]


Key = tuple[object, ...]


def key(value: Value) -> Key:
    """The value's identity under TLA+ equality (positions and comments aside)."""
    if isinstance(value, Str):
        return ("str", value.text)
    if isinstance(value, Num):
        return ("num", value.number)
    if isinstance(value, SetV):
        return ("set", frozenset(key(item) for item in value.items))
    if isinstance(value, Tup):
        return ("tuple", tuple(key(item) for item in value.items))
    assert isinstance(value, Rec)
    return ("record", tuple(sorted((name, key(item)) for name, item in value.fields)))


@dataclass(frozen=True)
class Definition:
    """An operator definition ``Name(params) == body`` and the comment right above it."""

    name: str
    params: tuple[str, ...]
    body: Node
    line: int
    doc: tuple[str, ...]


@dataclass
class Module:
    """One parsed ``.tla`` file."""

    name: str
    file: str
    """The path as shown in messages."""
    filename: str
    sha256: str
    doc: tuple[str, ...]
    """The module's opening boxed comment, as lines."""
    definitions: dict[str, Definition]
    notes: dict[int, list[tuple[int, str]]] = field(default_factory=dict)
    """Line comments by row: (column, text)."""


def comment_lines(node: Node) -> list[str]:
    """The text of a ``\\*`` comment or a boxed ``(* ... *)`` comment, as lines."""
    text = _text(node)
    if node.type == "comment":
        return [text.removeprefix("\\*").strip()]
    lines = []
    for raw in text.splitlines():
        line = raw.strip()
        line = line.removeprefix("(*").removesuffix("*)").strip()
        if line and set(line) <= {"*"}:
            continue
        lines.append(line)
    while lines and not lines[0]:
        lines.pop(0)
    while lines and not lines[-1]:
        lines.pop()
    return lines


def parse_module(path: Path, shown: str) -> Module:
    """Parse one module; a syntax error raises SpecErrors naming its line."""
    source = path.read_bytes()
    tree = Parser(LANGUAGE).parse(source)
    root = tree.root_node
    modules = [child for child in root.children if child.type == "module"]
    if root.has_error or len(modules) != 1:
        line = _first_error_line(root)
        raise SpecErrors([SpecError(Loc(shown, line, path.stem), "TLA+ syntax error")])
    module = modules[0]
    name_node = module.child_by_field_name("name")
    name = _text(name_node) if name_node else ""
    if name != path.stem:
        loc = Loc(shown, module.start_point.row + 1, name or path.stem)
        raise SpecErrors([SpecError(loc, f"module {name!r} must live in {name}.tla")])
    result = Module(
        name=name,
        file=shown,
        filename=path.name,
        sha256=hashlib.sha256(source).hexdigest(),
        doc=(),
        definitions={},
    )
    _collect_notes(module, result.notes)
    pending: list[Node] = []
    last_row = module.start_point.row
    errors = []
    for child in module.children:
        if child.type in ("comment", "block_comment"):
            if child.start_point.row > last_row:
                pending.append(child)
            last_row = child.end_point.row
            continue
        if not result.definitions and not result.doc:
            result.doc = tuple(line for node in pending for line in comment_lines(node))
        if child.type == "operator_definition":
            doc = _doc_above(pending, child.start_point.row)
            definition = _definition(child, doc)
            if definition.name in result.definitions:
                first = result.definitions[definition.name].line
                loc = Loc(shown, definition.line, definition.name)
                errors.append(SpecError(loc, f"defined twice (first at line {first})"))
            result.definitions[definition.name] = definition
        pending = []
        last_row = child.end_point.row
    if errors:
        raise SpecErrors(errors)
    return result


def _first_error_line(node: Node) -> int:
    """The 1-based line of the innermost first ERROR or missing node."""
    for child in node.children:
        if child.has_error or child.type == "ERROR" or child.is_missing:
            if child.children and child.type != "ERROR":
                return _first_error_line(child)
            inner = [c for c in child.children if c.has_error or c.type == "ERROR"]
            return _first_error_line(inner[0]) if inner else child.start_point.row + 1
    return node.start_point.row + 1


def _collect_notes(node: Node, notes: dict[int, list[tuple[int, str]]]) -> None:
    if node.type == "comment":
        notes.setdefault(node.start_point.row, []).append(
            (node.start_point.column, comment_lines(node)[0])
        )
    for child in node.children:
        _collect_notes(child, notes)


def _doc_above(comments: list[Node], row: int) -> tuple[str, ...]:
    """The lines of the comments that end right above ``row``, touching each other."""
    block: list[Node] = []
    expected = row - 1
    for node in reversed(comments):
        if node.end_point.row != expected:
            break
        block.insert(0, node)
        expected = node.start_point.row - 1
    return tuple(line for node in block for line in comment_lines(node))


def _definition(node: Node, doc: tuple[str, ...]) -> Definition:
    name_node = node.child_by_field_name("name")
    body = node.child_by_field_name("definition")
    assert name_node is not None and body is not None
    params = tuple(_text(p) for p in _parameters(node))
    return Definition(_text(name_node), params, body, node.start_point.row + 1, doc)


def _parameters(node: Node) -> list[Node]:
    """The parameters of a definition or the arguments of a call (the field also holds
    the punctuation)."""
    found = node.children_by_field_name("parameter")
    return [child for child in found if child.is_named and child.type != "comment"]


def _text(node: Node | None) -> str:
    assert node is not None and node.text is not None
    return node.text.decode("utf-8")


def _unquote(node: Node) -> str:
    """The content of a TLA+ string literal, escapes resolved."""
    raw = _text(node)[1:-1]
    out = []
    chars = iter(raw)
    for char in chars:
        if char == "\\":
            escaped = next(chars, "\\")
            out.append({"n": "\n", "t": "\t", "r": "\r", "f": "\f"}.get(escaped, escaped))
        else:
            out.append(char)
    return "".join(out)


def _collapse(text: str) -> str:
    return " ".join(text.split())


class Evaluator:
    """Evaluates the constant definitions of a set of modules that see each other."""

    def __init__(self, modules: list[Module]) -> None:
        self.modules = modules
        self.scope: dict[str, tuple[Module, Definition]] = {}
        self._cache: dict[str, Value] = {}
        errors = []
        for module in modules:
            for name, definition in module.definitions.items():
                if name in self.scope:
                    other = self.scope[name][0]
                    loc = Loc(module.file, definition.line, name)
                    errors.append(SpecError(loc, f"also defined in {other.filename}"))
                self.scope[name] = (module, definition)
        if errors:
            raise SpecErrors(errors)

    def definition(self, name: str, module: Module) -> Definition:
        """The definition ``name``, which must be in ``module``."""
        found = self.scope.get(name)
        if found is None or found[0] is not module:
            loc = Loc(module.file, 1, name)
            raise SpecErrors([SpecError(loc, f"not defined in {module.filename}")])
        return found[1]

    def value(self, name: str, module: Module) -> Value:
        """Evaluate the parameterless definition ``name`` of ``module``."""
        definition = self.definition(name, module)
        if name not in self._cache:
            self._cache[name] = self._eval(definition.body, module, name, {})
        return self._cache[name]

    def _error(self, node: Node, module: Module, where: str, message: str) -> SpecErrors:
        return SpecErrors([SpecError(Loc(module.file, node.start_point.row + 1, where), message)])

    def _eval(self, node: Node, module: Module, where: str, env: dict[str, Value]) -> Value:
        loc = Loc(module.file, node.start_point.row + 1, where)
        kind = node.type
        named = [child for child in node.named_children if child.type != "comment"]
        if kind == "string":
            return Str(loc=loc, text=_unquote(node), label=_text(node))
        if kind == "nat_number":
            return Num(loc=loc, number=int(_text(node)), label=_text(node))
        if kind == "parentheses":
            return self._eval(named[0], module, where, env)
        if kind == "finite_set_literal":
            return SetV(loc=loc, items=self._set_items(node, module, where, env))
        if kind == "tuple_literal":
            items = [c for c in named if c.type not in ("langle_bracket", "rangle_bracket")]
            values = tuple(self._eval(item, module, where, env) for item in items)
            return Tup(loc=loc, items=values, label=_collapse(_text(node)))
        if kind == "record_literal":
            return self._record(node, module, where, env)
        if kind == "identifier_ref":
            return self._reference(node, module, where, env)
        if kind == "bound_op":
            return self._apply(node, module, where, env)
        if kind == "bound_infix_op":
            return self._infix(node, module, where, env)
        if kind == "bound_prefix_op" and named and named[0].type == "union":
            inner = self._eval(named[1], module, where, env)
            return SetV(loc=loc, items=self._union_of(inner, node, module, where))
        raise self._error(node, module, where, f"codegen cannot evaluate a {kind!r} expression")

    def _set_items(
        self, node: Node, module: Module, where: str, env: dict[str, Value]
    ) -> tuple[Value, ...]:
        items: list[Value] = []
        lead: list[str] = []
        previous_row = node.start_point.row
        for child in node.named_children:
            if child.type == "comment":
                if child.start_point.row > previous_row:
                    lead.extend(comment_lines(child))
                continue
            value = self._eval(child, module, where, env)
            if not value.label:
                value = replace(value, label=_collapse(_text(child)))
            note = self._note(child, module)
            items.append(replace(value, lead=tuple(lead), note=note))
            lead = []
            previous_row = child.end_point.row
        return tuple(items)

    def _note(self, node: Node, module: Module) -> str:
        """The comment ending the element's line, if the element is last on its line."""
        row, column = node.end_point.row, node.end_point.column
        parent = node.parent
        if parent is not None:
            for sibling in parent.named_children:
                same_row = sibling.type != "comment" and sibling.start_point.row == row
                if same_row and sibling.start_point.column >= column:
                    return ""
        notes = [text for col, text in module.notes.get(row, []) if col >= column]
        return notes[0] if notes else ""

    def _record(self, node: Node, module: Module, where: str, env: dict[str, Value]) -> Rec:
        names = [c for c in node.named_children if c.type == "identifier"]
        fields = []
        for name in names:
            value_node = name.next_named_sibling
            while value_node is not None and value_node.type in ("all_map_to", "comment"):
                value_node = value_node.next_named_sibling
            assert value_node is not None
            fields.append((_text(name), self._eval(value_node, module, where, env)))
        loc = Loc(module.file, node.start_point.row + 1, where)
        return Rec(loc=loc, fields=tuple(fields), label=_collapse(_text(node))[:40])

    def _reference(self, node: Node, module: Module, where: str, env: dict[str, Value]) -> Value:
        name = _text(node)
        if name in env:
            return env[name]
        found = self.scope.get(name)
        if found is None:
            raise self._error(node, module, where, f"{name} is not defined in the FSM modules")
        if found[1].params:
            raise self._error(node, module, where, f"{name} needs arguments")
        return self.value(name, found[0])

    def _apply(self, node: Node, module: Module, where: str, env: dict[str, Value]) -> Value:
        name_node = node.child_by_field_name("name")
        name = _text(name_node)
        args = _parameters(node)
        found = self.scope.get(name)
        if found is None:
            raise self._error(node, module, where, f"{name} is not defined in the FSM modules")
        owner, definition = found
        if len(args) != len(definition.params):
            message = f"{name} takes {len(definition.params)} arguments, given {len(args)}"
            raise self._error(node, module, where, message)
        bound = {
            param: self._eval(arg, module, where, env)
            for param, arg in zip(definition.params, args, strict=True)
        }
        result = self._eval(definition.body, owner, name, bound)
        shown = ", ".join(_collapse(_text(arg)) for arg in args[:3])
        label = f"{name}({shown}{', ...' if len(args) > 3 else ''})"
        return replace(result, loc=Loc(module.file, node.start_point.row + 1, where), label=label)

    def _infix(self, node: Node, module: Module, where: str, env: dict[str, Value]) -> Value:
        lhs, symbol, rhs = (node.child_by_field_name(f) for f in ("lhs", "symbol", "rhs"))
        assert lhs is not None and symbol is not None and rhs is not None
        left = self._eval(lhs, module, where, env)
        right = self._eval(rhs, module, where, env)
        if not isinstance(left, SetV) or not isinstance(right, SetV):
            raise self._error(node, module, where, f"{symbol.type} needs two sets")
        right_keys = {key(item) for item in right.items}
        left_keys = {key(item) for item in left.items}
        loc = Loc(module.file, node.start_point.row + 1, where)
        if symbol.type == "cup":
            extra = tuple(item for item in right.items if key(item) not in left_keys)
            return SetV(loc=loc, items=left.items + extra)
        if symbol.type == "cap":
            return SetV(loc=loc, items=tuple(i for i in left.items if key(i) in right_keys))
        if symbol.type == "setminus":
            return SetV(loc=loc, items=tuple(i for i in left.items if key(i) not in right_keys))
        raise self._error(node, module, where, f"codegen cannot evaluate {symbol.type!r}")

    def _union_of(self, value: Value, node: Node, module: Module, where: str) -> tuple[Value, ...]:
        if not isinstance(value, SetV) or not all(isinstance(i, SetV) for i in value.items):
            raise self._error(node, module, where, "UNION needs a set of sets")
        items: list[Value] = []
        seen: set[Key] = set()
        for inner in value.items:
            assert isinstance(inner, SetV)
            for item in inner.items:
                if key(item) not in seen:
                    seen.add(key(item))
                    items.append(item)
        return tuple(items)
