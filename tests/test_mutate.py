"""How `make mutate` finds what it changes (tools/targets.py): by where it lives and its
structure, so a reformat and a renamed local variable move nothing."""
import ast
import doctest
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent


sys.path.insert(0, str(ROOT / "tools"))   # tools/ is not a package
import targets  # noqa: E402

def test_the_examples_of_targets_hold():
    assert doctest.testmod(targets, optionflags=doctest.ELLIPSIS).failed == 0


# --- what a pattern matches --------------------------------------------------------------------

SOURCE = '''\
import sympy as sp
from ddmr.symbols import d


def f(point, scale=2):
    """A docstring."""
    A = sp.Matrix([1, 2])
    C = A - d * sp.Matrix([3, 4])  # a comment
    total = {"\u03c9 A": A, "C": C * scale}  # a wide character before a target's column
    return total


class Robot:
    @property
    def I(self):  # noqa: E743
        return self.I_a + 2 * self.m_w


KINEMATICS = {"C": (1, 2), "A": (3, d)}
'''


@pytest.mark.parametrize("scope, pattern", [
    ("f", "C = A - d * sp.Matrix([3, 4])"),
    ("f", "c_point = a_point - d * sp.Matrix([3, 4])"),    # locals match any locals
    ("f", "C * scale"),
    ("f", '{"\u03c9 A": ..., "C": ...}'),
    ("Robot.I", "self.I_a + 2 * self.m_w"),
    ("KINEMATICS", '{"C": ..., "A": (3, d)}'),
])
def test_a_pattern_matches_its_node_whatever_the_local_names(scope, pattern):
    assert isinstance(targets.find(SOURCE, scope, pattern).node, ast.AST)


@pytest.mark.parametrize("scope, pattern, why", [
    ("f", "C = A - e * sp.Matrix([3, 4])", "no match"),          # d is a module's: only itself
    ("f", "C = A - d * np.Matrix([3, 4])", "no match"),          # so is sp
    ("f", "C = C - d * sp.Matrix([3, 4])", "no match"),          # one name, one local
    ("f", "C = A + d * sp.Matrix([3, 4])", "no match"),
    ("f", "sp.Matrix(...)", "2 matches (lines 7, 8), not one"),
    ("f", "...", "matches"),
    ("g", "A", "the module defines no 'g' (it defines: Robot, f)"),
    ("Robot.J", "A", "Robot defines no 'J'"),
])
def test_a_pattern_that_matches_no_node_or_several_is_refused(scope, pattern, why):
    with pytest.raises(targets.TargetError, match="no match|matches|defines") as error:
        targets.find(SOURCE, scope, pattern)
    assert why in str(error.value)


def test_a_replacement_keeps_the_rest_of_the_text_and_follows_renamed_locals():
    renamed = SOURCE.replace("A = ", "a_point = ").replace("C = A", "C = a_point").replace(
        'A": A', 'A": a_point')
    out = targets.replace(renamed, "f", "C = A - d * sp.Matrix([3, 4])", "C = A + d * sp.Matrix([3, 4])")
    assert out == renamed.replace("C = a_point - d", "C = a_point + d")
    # an expression is put in parentheses: its operators cannot bind to its neighbours
    out = targets.replace(SOURCE, "f", "d * sp.Matrix([3, 4])", "d + sp.Matrix([3, 4])")
    assert "C = A - (d + sp.Matrix([3, 4]))  # " in out
    # holes carry what they matched, in reading order; a statement may become two, indented
    out = targets.replace(SOURCE, "f", "C * scale", "C / scale")
    assert 'total = {"\u03c9 A": A, "C": (C / scale)}  # a wide' in out
    out = targets.replace(SOURCE, "f", '{"\u03c9 A": ..., "C": ...}', '{"\u03c9 A": ..., "C": -...}')
    assert "total = {'\u03c9 A': A, 'C': -(C * scale)}  # a wide" in out
    out = targets.replace(SOURCE, "f", "return total", "total = None\nreturn total")
    assert "    total = None\n    return total\n" in out


@pytest.mark.parametrize("pattern, replacement, why", [
    ("C * scale", "C = 1", "must be one"),
    ("C * scale", "...", "as many `...`"),
    ("C * scale", "C *", "is not Python"),
    ("C * scale\nA", "A", "one expression or one statement"),
])
def test_a_replacement_that_does_not_fit_is_refused(pattern, replacement, why):
    with pytest.raises(targets.TargetError, match=why):
        targets.replace(SOURCE, "f", pattern, replacement)
