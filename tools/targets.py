"""Find a piece of code by its structure, not its text, and replace it: what `make mutate` changes.

A target is a *scope* and a *pattern*:

- the scope is a function, method or class by its qualified name in a module's source
  ("point_positions", "RobotParameters.I"), a module-level assignment by the name it assigns
  ("KINEMATICS"), or a whole source (a notebook's cell: `scope=None`);
- the pattern is Python code, an expression or one statement, that must match exactly one node
  of the scope's syntax tree.  Layout, line breaks, comments and redundant parentheses play no
  part (the trees are compared).  Two rules make a pattern survive edits that change nothing:

  * a name matches itself, or any name *local to the scope* (an argument, or a name assigned
    in it), consistently: `C = A - d * heading()` matches `c_point = a_point - d * heading()`
    when c_point and a_point are locals, but not `C = A - d * heading` with d renamed, because
    d (a module's symbol) is not local;
  * `...` matches any expression ("the first term of a sum whose second is k3 * e4").

The replacement is code of the same kind (an expression for an expression; one or more
statements for a statement).  Its names are renamed as the match bound them, its `...` are what
the pattern's `...` matched (in reading order), and it is spliced in place of the matched node's
source, the rest of the text untouched.

    >>> source = "def f(a):\\n    b = a + 1  # note\\n    return b * 2\\n"
    >>> print(replace(source, "f", "x + 1", "x - 1"), end="")
    def f(a):
        b = (a - 1)  # note
        return b * 2
    >>> replace(source, "f", "b * 3", "b")
    Traceback (most recent call last):
    ...
    targets.TargetError: in f: no match for `b * 3` (an expression); ...
"""
from __future__ import annotations

import ast
import copy
import dataclasses

__all__ = ["TargetError", "Match", "matches", "find", "replace", "scope_node", "local_names"]


class TargetError(ValueError):
    """A target that is not found, is found more than once, or cannot be applied."""


@dataclasses.dataclass(frozen=True)
class Match:
    node: ast.AST          # the matched node of the scope
    names: dict            # pattern name -> the name it matched
    holes: tuple           # what each `...` of the pattern matched, in reading order


def _parse(text: str, what: str) -> ast.Module:
    try:
        return ast.parse(text)
    except SyntaxError as error:
        raise TargetError(f"{what} is not Python ({error.msg}, line {error.lineno})") from None


def _pattern(pattern: str) -> ast.AST:
    body = _parse(pattern, f"the pattern `{pattern}`").body
    if len(body) != 1:
        raise TargetError(f"the pattern `{pattern}` must be one expression or one statement, "
                          f"got {len(body)} statements")
    node = body[0]
    return node.value if isinstance(node, ast.Expr) else node


_SCOPES = (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)


def _assigns(node, name):
    targets = node.targets if isinstance(node, ast.Assign) else [getattr(node, "target", None)]
    return isinstance(node, (ast.Assign, ast.AnnAssign)) and any(
        isinstance(t, ast.Name) and t.id == name for t in targets)


def scope_node(tree: ast.Module, qualname: str | None) -> ast.AST:
    """The node `qualname` names in tree (a def, a class, or a module-level assignment)."""
    if not qualname:
        return tree
    node = tree
    parts = qualname.split(".")
    for depth, part in enumerate(parts):
        last = depth == len(parts) - 1
        found = [n for n in node.body if isinstance(n, _SCOPES) and n.name == part
                 or (last and _assigns(n, part))]
        where = ".".join(parts[:depth]) or "the module"
        if not found:
            names = sorted({n.name for n in node.body if isinstance(n, _SCOPES)})
            raise TargetError(f"{where} defines no {part!r} (it defines: {', '.join(names) or 'nothing'})")
        if len(found) > 1:
            lines = ", ".join(str(n.lineno) for n in found)
            raise TargetError(f"{where} defines {part!r} {len(found)} times (lines {lines})")
        node = found[0]
    return node


def local_names(scope: ast.AST) -> set:
    """Names local to a scope: its arguments and every name it (or a block inside it) assigns."""
    names, declared = set(), set()
    for node in ast.walk(scope):
        if isinstance(node, ast.Name) and isinstance(node.ctx, (ast.Store, ast.Del)):
            names.add(node.id)
        elif isinstance(node, ast.arg):
            names.add(node.arg)
        elif isinstance(node, (ast.Global, ast.Nonlocal)):
            declared.update(node.names)
        elif isinstance(node, _SCOPES) and node is not scope:
            names.add(node.name)
    return names - declared


def _is_hole(node) -> bool:
    return isinstance(node, ast.Constant) and node.value is Ellipsis


class _Matcher:
    def __init__(self, locals_):
        self.locals = locals_
        self.names, self.taken, self.holes = {}, {}, []

    def name(self, wanted: str, found: str) -> bool:
        if wanted in self.names:
            return self.names[wanted] == found
        if found not in self.locals:
            ok = wanted == found   # a global, a module, a builtin: only itself
        else:
            ok = self.taken.get(found, wanted) == wanted   # two pattern names, two locals
        if ok:
            self.names[wanted], self.taken[found] = found, wanted
        return ok

    def match(self, p, c) -> bool:
        if _is_hole(p):
            if not isinstance(c, ast.expr):
                return False
            self.holes.append((p.lineno, p.col_offset, c))
            return True
        if type(p) is not type(c):
            return False
        if isinstance(p, ast.Name):
            return type(p.ctx) is type(c.ctx) and self.name(p.id, c.id)
        for field in p._fields:
            if field == "type_comment":
                continue
            a, b = getattr(p, field, None), getattr(c, field, None)
            if isinstance(a, list):
                if not isinstance(b, list) or len(a) != len(b):
                    return False
                if not all(self._value(x, y) for x, y in zip(a, b)):
                    return False
            elif not self._value(a, b):
                return False
        return True

    def _value(self, a, b) -> bool:
        if isinstance(a, ast.AST):
            return isinstance(b, ast.AST) and self.match(a, b)
        return a == b and type(a) is type(b)


def _kind(node) -> str:
    return "an expression" if isinstance(node, ast.expr) else f"a statement ({type(node).__name__})"


def matches(source: str, scope: str | None, pattern: str) -> list[Match]:
    """Every node of `scope` in `source` that `pattern` matches."""
    tree = _parse(source, f"the source in {scope or 'the cell'}")
    node = scope_node(tree, scope)
    wanted = _pattern(pattern)
    locals_ = local_names(node)
    found = []
    for candidate in ast.walk(node):
        if type(candidate) is type(wanted) or (_is_hole(wanted) and isinstance(candidate, ast.expr)):
            matcher = _Matcher(locals_)
            if matcher.match(wanted, candidate):
                holes = tuple(c for *_, c in sorted(matcher.holes, key=lambda h: h[:2]))
                found.append(Match(candidate, dict(matcher.names), holes))
    return found


def not_one(found: list, pattern: str, where: str) -> str:
    """Why `found` (the matches of pattern) is not exactly one match, in one line."""
    lines = ", ".join(str(n) for n in sorted(m.node.lineno for m in found))
    what = "no match" if not found else f"{len(found)} matches (lines {lines}), not one"
    hint = ("; its layout and its local names do not matter, so the code it stood for has "
            "changed or moved" if not found else "; give the pattern more context")
    return f"{where}: {what} for `{pattern}` ({_kind(_pattern(pattern))}){hint}"


def find(source: str, scope: str | None, pattern: str) -> Match:
    """The one node of `scope` in `source` that `pattern` matches, or TargetError saying why not."""
    found = matches(source, scope, pattern)
    if len(found) != 1:
        raise TargetError(not_one(found, pattern, f"in {scope or 'the cell'}"))
    return found[0]


class _Fill(ast.NodeTransformer):
    def __init__(self, names, holes):
        self.names, self.holes = names, list(holes)

    def visit_Name(self, node):
        node.id = self.names.get(node.id, node.id)
        return node

    def visit_Constant(self, node):
        return copy.deepcopy(self.holes.pop(0)) if node.value is Ellipsis else node


def _offset(lines, lineno, col_bytes) -> int:
    """The character offset in "".join(lines) of ast's (lineno, UTF-8 byte column)."""
    line = lines[lineno - 1]
    return sum(len(x) for x in lines[:lineno - 1]) + len(line.encode()[:col_bytes].decode())


_ATOMS = (ast.Name, ast.Constant, ast.Attribute, ast.Subscript, ast.Call, ast.List, ast.Tuple,
          ast.Dict, ast.Set, ast.ListComp, ast.SetComp, ast.DictComp, ast.GeneratorExp)


def replace(source: str, scope: str | None, pattern: str, replacement: str) -> str:
    """`source` with the one node `pattern` matches in `scope` replaced by `replacement`."""
    match = find(source, scope, pattern)
    holes = sum(_is_hole(n) for n in ast.walk(_pattern(pattern)))
    body = _parse(replacement, f"the replacement `{replacement}`").body
    if sum(_is_hole(n) for b in body for n in ast.walk(b)) != holes:
        raise TargetError(f"the replacement `{replacement}` must hold as many `...` as the "
                          f"pattern `{pattern}` ({holes})")
    fill = _Fill(match.names, match.holes)
    node = match.node
    if isinstance(node, ast.expr):
        if len(body) != 1 or not isinstance(body[0], ast.Expr):
            raise TargetError(f"the pattern `{pattern}` is an expression, so the replacement "
                              f"`{replacement}` must be one")
        new = fill.visit(body[0].value)
        text = ast.unparse(new)
        text = text if isinstance(new, _ATOMS) else f"({text})"
    else:
        lines = source.splitlines(keepends=True)
        indent = lines[node.lineno - 1][:_offset(lines, node.lineno, node.col_offset)
                                        - _offset(lines, node.lineno, 0)]
        text = ("\n" + indent).join(
            line for b in body for line in ast.unparse(fill.visit(b)).splitlines())
    lines = source.splitlines(keepends=True)
    start = _offset(lines, node.lineno, node.col_offset)
    end = _offset(lines, node.end_lineno, node.end_col_offset)
    result = source[:start] + text + source[end:]
    _parse(result, f"the source after replacing `{pattern}` by `{replacement}`")
    return result
