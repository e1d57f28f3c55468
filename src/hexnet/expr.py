"""The small expression language of ``for``, ``when``, ``never`` and ``always``.

Expressions use Python syntax restricted to literals, names, calls of known
terms, ``and``/``or``/``not``, comparisons, ``in``, integer arithmetic and
behavior references such as ``free_leg[i]``. They are parsed with :mod:`ast`,
checked against a vocabulary, and compiled to plain functions, so nothing in a
spec is ever executed as arbitrary code.

>>> clauses = parse_for("i in legs, j in adjacent(i)")
>>> [c.targets for c in clauses]
[('i',), ('j',)]
>>> env = {"legs": range(3), "adjacent": lambda i: [k for k in (i - 1, i + 1) if 0 <= k < 3]}
>>> expand_for(clauses, env)
[{'i': 0, 'j': 1}, {'i': 1, 'j': 0}, {'i': 1, 'j': 2}, {'i': 2, 'j': 1}]
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from typing import Any, Callable, Iterable, Mapping

__all__ = ["ExprError", "ForClause", "parse_expr", "parse_for", "expand_for", "names_used",
           "substitute", "compile_condition", "eval_static"]

_ALLOWED = (
    ast.Expression, ast.BoolOp, ast.And, ast.Or, ast.UnaryOp, ast.Not, ast.USub, ast.UAdd,
    ast.Compare, ast.Eq, ast.NotEq, ast.Lt, ast.LtE, ast.Gt, ast.GtE, ast.In, ast.NotIn,
    ast.Name, ast.Load, ast.Constant, ast.Call, ast.Subscript, ast.Tuple, ast.List,
    ast.BinOp, ast.Add, ast.Sub, ast.Mult, ast.Mod, ast.FloorDiv, ast.IfExp,
)


class ExprError(ValueError):
    """An expression is malformed; ``offset`` is the 0-based column inside its text."""

    def __init__(self, message: str, offset: int = 0, code: str = "E107"):
        super().__init__(message)
        self.message, self.offset, self.code = message, offset, code


@dataclass(frozen=True, slots=True)
class ForClause:
    """One generator of a ``for`` template: ``targets in iterable``."""

    targets: tuple[str, ...]
    iterable: ast.expr
    offset: int  # column of the clause inside the whole for-text
    text: str


def _check_nodes(tree: ast.AST, text: str) -> None:
    for node in ast.walk(tree):
        if not isinstance(node, _ALLOWED):
            raise ExprError(f"'{ast.get_source_segment(text, node) or type(node).__name__}' is not allowed "
                            "in spec expressions", getattr(node, "col_offset", 0))
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name) or node.keywords:
                raise ExprError("only calls of named terms with positional arguments are allowed",
                                node.col_offset)
        if isinstance(node, ast.Subscript) and not isinstance(node.value, ast.Name):
            raise ExprError("only behavior references like free_leg[i] may be indexed", node.col_offset)
        if isinstance(node, ast.Name) and node.id.startswith("_"):
            raise ExprError(f"name '{node.id}' is not allowed", node.col_offset)
        if isinstance(node, ast.Constant) and not isinstance(node.value, (int, float, bool, str)):
            raise ExprError("only numbers, booleans and text literals are allowed", node.col_offset)


def parse_expr(text: str) -> ast.Expression:
    """Parse ``text`` as a restricted expression, or raise :class:`ExprError`."""
    if not isinstance(text, str) or not text.strip():
        raise ExprError("empty expression")
    try:
        tree = ast.parse(text.strip("\n"), mode="eval")
    except SyntaxError as exc:
        raise ExprError(f"cannot parse: {exc.msg}", max(0, (exc.offset or 1) - 1)) from None
    except (RecursionError, MemoryError):
        raise ExprError(f"the expression is nested too deeply (at most {MAX_DEPTH} levels)") from None
    if _depth(tree) > MAX_DEPTH:
        raise ExprError(f"the expression is nested too deeply (at most {MAX_DEPTH} levels)")
    _check_nodes(tree, text)
    return tree


MAX_DEPTH = 100
"""Deepest expression accepted: the compiler and checker walk trees recursively."""


def _depth(tree: ast.AST) -> int:
    deepest, stack = 0, [(tree, 1)]
    while stack:
        node, d = stack.pop()
        deepest = max(deepest, d)
        stack.extend((child, d + 1) for child in ast.iter_child_nodes(node))
    return deepest


def _split_top(text: str) -> list[tuple[int, str]]:
    parts, depth, start = [], 0, 0
    for k, ch in enumerate(text):
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append((start, text[start:k]))
            start = k + 1
    parts.append((start, text[start:]))
    return parts


def parse_for(text: str) -> list[ForClause]:
    """Parse ``"i in legs, j in adjacent(i)"`` into clauses, outermost first."""
    clauses = []
    for start, part in _split_top(text):
        lead = len(part) - len(part.lstrip())
        offset = start + lead
        tree = parse_expr(part.strip())
        body = tree.body
        if not (isinstance(body, ast.Compare) and len(body.ops) == 1 and isinstance(body.ops[0], ast.In)):
            raise ExprError("a for-clause has the form 'i in legs' or '(i, j) in adjacency'", offset)
        target = body.left
        if isinstance(target, ast.Name):
            names = (target.id,)
        elif isinstance(target, ast.Tuple) and all(isinstance(e, ast.Name) for e in target.elts):
            names = tuple(e.id for e in target.elts)
        else:
            raise ExprError("the loop variable must be a name or a tuple of names", offset + target.col_offset)
        clauses.append(ForClause(names, body.comparators[0], offset, part.strip()))
    seen: set[str] = set()
    for c in clauses:
        for n in c.targets:
            if n in seen:
                raise ExprError(f"loop variable '{n}' is bound twice", c.offset)
            seen.add(n)
    return clauses


def names_used(tree: ast.AST) -> list[tuple[str, int, int]]:
    """Every name in ``tree`` as ``(name, arity, col)``; arity -1 for a plain name, -2 for an indexed ref."""
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
            out.append((node.func.id, len(node.args), node.func.col_offset))
        elif isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name):
            out.append((node.value.id, -2, node.value.col_offset))
    called = {id(n.func) for n in ast.walk(tree) if isinstance(n, ast.Call)}
    indexed = {id(n.value) for n in ast.walk(tree) if isinstance(n, ast.Subscript)}
    for node in ast.walk(tree):
        if isinstance(node, ast.Name) and id(node) not in called and id(node) not in indexed:
            out.append((node.id, -1, node.col_offset))
    return sorted(out, key=lambda t: t[2])


def eval_static(node: ast.expr | ast.Expression, env: Mapping[str, Any]) -> Any:
    """Evaluate a checked expression over ``env`` (names and plain functions)."""
    tree = node if isinstance(node, ast.Expression) else ast.Expression(node)
    code = compile(ast.fix_missing_locations(tree), "<spec>", "eval")
    return eval(code, {"__builtins__": {}}, dict(env))  # noqa: S307 - AST checked by _check_nodes


MAX_BINDINGS = 100_000
"""Most instances one for-template may generate (a template is per leg or per pair, not per number)."""


def expand_for(clauses: list[ForClause], env: Mapping[str, Any]) -> list[dict[str, int]]:
    """All variable bindings the clauses generate, in order (outer clause first)."""
    results: list[dict[str, int]] = [{}]
    for clause in clauses:
        nxt = []
        for binding in results:
            values = eval_static(clause.iterable, {**env, **binding})
            for item in values:
                if len(nxt) >= MAX_BINDINGS:
                    raise ExprError(f"the template generates more than {MAX_BINDINGS:,} instances", clause.offset)
                if len(clause.targets) == 1:
                    nxt.append({**binding, clause.targets[0]: item})
                else:
                    item = tuple(item)
                    if len(item) != len(clause.targets):
                        raise ExprError(f"cannot unpack {item!r} into {clause.targets}", clause.offset)
                    nxt.append({**binding, **dict(zip(clause.targets, item))})
        results = nxt
    return results


class _Substitute(ast.NodeTransformer):
    def __init__(self, bindings: Mapping[str, Any], refs: Callable[[str, Any], str] | None):
        self.bindings, self.refs = bindings, refs

    def visit_Name(self, node: ast.Name) -> ast.AST:
        if node.id in self.bindings:
            return ast.copy_location(ast.Constant(self.bindings[node.id]), node)
        return node

    def visit_Subscript(self, node: ast.Subscript) -> ast.AST:
        index = eval_static(self.visit(node.slice), {})
        name = self.refs(node.value.id, index) if self.refs else f"{node.value.id}[{index}]"
        return ast.copy_location(ast.Constant(name), node)


def substitute(tree: ast.Expression, bindings: Mapping[str, Any]) -> str:
    """The expression's text with loop variables replaced by their values and refs resolved."""
    new = _Substitute(bindings, None).visit(_copy(tree))
    text = ast.unparse(new)
    return text


def _copy(tree: ast.AST) -> ast.AST:
    return ast.parse(ast.unparse(tree), mode="eval")


class _ToView(ast.NodeTransformer):
    """Rewrite free terms as calls on the view object ``_v``."""

    def __init__(self, nullary: frozenset[str]):
        self.nullary = nullary
        self.called: set[int] = set()

    def visit_Call(self, node: ast.Call) -> ast.AST:
        node.args = [self.visit(a) for a in node.args]
        func = ast.Attribute(ast.Name("_v", ast.Load()), node.func.id, ast.Load())
        return ast.copy_location(ast.Call(func, node.args, []), node)

    def visit_Name(self, node: ast.Name) -> ast.AST:
        if node.id in self.nullary:
            func = ast.Attribute(ast.Name("_v", ast.Load()), node.id, ast.Load())
            return ast.copy_location(ast.Call(func, [], []), node)
        return node


def compile_condition(text: str, nullary: Iterable[str]) -> Callable[[Any], Any]:
    """Compile a fully substituted expression into ``f(view)``.

    Calls ``t(x)`` become ``view.t(x)`` and the nullary terms ``n`` become
    ``view.n()``; behavior references are already text constants.
    """
    tree = parse_expr(text)
    body = _ToView(frozenset(nullary)).visit(tree.body)
    lam = ast.Expression(ast.Lambda(
        ast.arguments(posonlyargs=[], args=[ast.arg("_v")], kwonlyargs=[], kw_defaults=[], defaults=[]),
        body))
    code = compile(ast.fix_missing_locations(lam), "<condition>", "eval")
    return eval(code, {"__builtins__": {}}, {})  # noqa: S307 - AST checked by parse_expr
