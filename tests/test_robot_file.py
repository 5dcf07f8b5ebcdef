"""The robot file and the grammar of its expressions: what each table gives, the paper's values
where it gives nothing, and every bad value refused by name, without running anything."""
import math
import sys

import numpy as np
import pytest
import sympy as sp

from ddmr import expressions
from ddmr.expressions import ExpressionError, Reference, not_finite, parse_expression
from ddmr.parameters import TABLE_I
from ddmr.robot_file import (MAX_T_FINAL, START_KEYS, RobotFileError, read_robot_file,
                             robot_from_tables)
from ddmr.scenario import paper_reference
from ddmr.symbols import t


# --- the grammar ------------------------------------------------------------------------------

@pytest.mark.parametrize("text, value", [
    ("2 + sin(t)", 2 + math.sin(0.7)),
    ("-t**2/4 + 3*t - 1e-3", -0.7**2 / 4 + 3 * 0.7 - 1e-3),
    ("sqrt(t + 1) * exp(-t/3) * cos(2*pi*t/5)",
     math.sqrt(1.7) * math.exp(-0.7 / 3) * math.cos(2 * math.pi * 0.7 / 5)),
    ("tanh(t - 3)**2 + atan(t) - log(1 + t) + sinh(t)/cosh(t) - tan(t/10)",
     math.tanh(-2.3)**2 + math.atan(0.7) - math.log(1.7) + math.tanh(0.7) - math.tan(0.07)),
    ("(((t)))", 0.7),
    ("+-+-t", 0.7),
])
def test_an_expression_means_what_python_would_compute(text, value):
    # the expected values are Python's own arithmetic on the same text, written out by hand
    assert float(parse_expression(text).subs(t, 0.7)) == pytest.approx(value, rel=1e-13, abs=0)


@pytest.mark.parametrize("text, named", [
    ("__import__('os').system('true')", "an attribute (.system)"),
    ("__import__('os')", "a call of __import__"),
    ("t.real", "an attribute (.real)"),
    ("sin.__globals__", "an attribute (.__globals__)"),
    ("(lambda: 1)()", "a call of something other than a function's name"),
    ("lambda t: t", "a lambda"),
    ("[t][0]", "a subscript"),
    ("open('f', 'w')", "a call of open"),
    ("eval('1')", "a call of eval"),
    ("exec('1')", "a call of exec"),
    ("x + 1", "the name 'x'"),
    ("e**t", "the name 'e'"),
    ("9**9**9**9", "the exponent 387420489 is larger than 10"),
    ("10**100", "the exponent 100 is larger than 10"),
    ("2**t", "an exponent that depends on t"),
    ("1e10 * t", "larger than 1e+09"),
    ("exp(exp(exp(3)))", "larger than 1e+09"),
    ("1/0", "not a finite number"),
    ("1/(t - t)", "not a finite number"),
    ("sqrt(-1) * t", "not a real number"),
    ("t^2", "the operator ^ (write ** for a power)"),
    ("t % 2", "the operator %"),
    ("t if t else 1", "an if expression"),
    ("t < 1", "a comparison"),
    ("'t'", "a string"),
    ("(t := 1)", "an assignment"),
    ("sin(t, 1)", "sin takes one argument"),
    ("sin(x=t)", "sin takes one argument"),
    ("t t", "not an expression"),
    ("", "not an expression"),
    ("(" * 210 + "t" + ")" * 210, "not an expression: too many nested parentheses"),
    ("-" * 300 + "t", "more than 200"),
    ("t + " * 200 + "t", "characters, more than 500"),
])
def test_the_grammar_refuses_by_name(text, named):
    with pytest.raises(ExpressionError) as error:
        parse_expression(text)
    assert named in str(error.value)


def test_a_hostile_expression_runs_nothing(tmp_path):
    # An audit hook sees every import, file opening, exec and subprocess start of the process; none
    # happens while the grammar reads these (ast.parse's own "compile" of the text is allowed).
    seen = []
    watching = [False]

    def hook(event, args):
        if watching[0] and event not in ("compile",):
            seen.append(event)
    sys.addaudithook(hook)
    target = tmp_path / "ran"
    hostile = [f"__import__('pathlib').Path({str(target)!r}).touch()",
               f"open({str(target)!r}, 'w')",
               "exec('import os')", "eval('1')", "(lambda: __import__('os'))()",
               "().__class__.__bases__[0].__subclasses__()", "9**9**9**9**9"]
    watching[0] = True
    try:
        for text in hostile:
            with pytest.raises(ExpressionError):
                parse_expression(text)
    finally:
        watching[0] = False
    assert seen == []
    assert not target.exists()


def test_the_audit_hook_would_see_an_import():
    # the check above can fail: the same hook records an import the process does
    seen = []
    watching = [True]
    sys.addaudithook(lambda event, args: seen.append(event) if watching[0] else None)
    __import__("importlib").import_module("ddmr.expressions")
    exec("1")   # noqa: S102 - the event the hook must see
    watching[0] = False
    assert "exec" in seen


def test_constant_powers_are_refused_before_they_are_computed():
    # 9**(9**9) would take SymPy minutes and gigabytes; the check of the exponent comes first
    import time
    start = time.perf_counter()
    with pytest.raises(ExpressionError):
        parse_expression("9**9**9**9")
    assert time.perf_counter() - start < 1.0


@pytest.mark.slow
def test_the_rates_are_derived():
    # the reference's v_r' and omega_r' against central differences of its own v_r and omega_r
    ref = Reference.from_expressions(parse_expression("1 + 0.3*sin(2*t)"),
                                     parse_expression("exp(-t/4)*cos(t)"))
    h = 1e-6
    for time in (0.0 + h, 1.3, 7.9):
        v, w, v_dot, w_dot = ref(time)
        ahead, behind = ref(time + h), ref(time - h)
        assert v_dot == pytest.approx((ahead[0] - behind[0]) / (2 * h), rel=1e-7, abs=0)
        assert w_dot == pytest.approx((ahead[1] - behind[1]) / (2 * h), rel=1e-7, abs=0)
        assert v == pytest.approx(1 + 0.3 * math.sin(2 * time), rel=1e-13, abs=0)


@pytest.mark.slow
def test_sec_v_s_reference_is_recognised_however_written():
    ref = Reference.from_expressions(parse_expression("4/2"), parse_expression("sin(t) + 2"))
    assert ref.is_paper and ref.kind == "Sec. V's"
    assert ref.function is paper_reference
    other = Reference.from_expressions(parse_expression("2"), parse_expression("2 + sin(t + 0)*1.0001"))
    assert not other.is_paper and other.kind == "expressions"


@pytest.mark.slow
@pytest.mark.parametrize("v_r, omega_r, period", [
    ("2", "2 + sin(t)", 2 * math.pi),
    ("1 + 0.1*cos(3*t)", "sin(2*t)", 2 * math.pi),
    ("1", "cos(pi*t)", 2.0),
    ("1", "0.5", 0.0),
    ("1", "sin(t) + sin(sqrt(2)*t)", None),
    ("1 + t", "0", None),
])
def test_a_periodic_reference_is_recognised(v_r, omega_r, period):
    ref = Reference.from_expressions(parse_expression(v_r), parse_expression(omega_r))
    if period is None:
        assert ref.period is None
    else:
        assert float(ref.period) == pytest.approx(period, rel=1e-13, abs=0)
        if period:   # and it is a period: the values repeat
            for time in (0.3, 2.1):
                assert np.allclose(ref(time + period), ref(time), rtol=1e-12, atol=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("text, where", [
    ("1/(t - 5)", "at t = 5 s"), ("1/(t - 0.12345)", "at t = 0.12345 s"),
    ("log(t)", "at t = 0 s"), ("sqrt(t - 1)", "at t = 0 s"), ("tan(t)", "at t = 1.5708 s"),
    ("sqrt(t)", "the rate of sqrt(t)"), ("exp(exp(t))", "not finite at t = 6.5"),
])
def test_a_reference_not_finite_on_the_run_is_found(text, where):
    problem = not_finite(parse_expression(text), 10.0)
    assert problem is not None and where in problem
    # and the same expression on a shorter run that avoids the trouble passes (where it can)
    if text in ("1/(t - 5)", "tan(t)", "exp(exp(t))"):
        assert not_finite(parse_expression(text), 1.0) is None


def test_the_grammar_s_functions_are_the_listed_ones():
    # every listed function parses, and one not listed does not
    for name in expressions.FUNCTIONS:
        assert parse_expression(f"{name}(t/100 + 1)").has(t)
    with pytest.raises(ExpressionError, match="a call of asin"):
        parse_expression("asin(t)")


# --- the file -----------------------------------------------------------------------------------

def test_an_empty_file_is_the_paper_s_robot_and_scenario():
    robot = robot_from_tables({})
    assert robot.params == TABLE_I and robot.reference.is_paper and robot.is_paper
    assert dict(robot.start) == {"x": 0.0, "y": 0.0, "phi": 0.0, "v": 0.0, "omega": 0.0,
                                 "x_r": 0.0, "y_r": 0.0, "phi_r": -1.0, "t_final": 10.0}
    assert robot.mu is None and robot.torque_limit is None and robot.given == frozenset()


def test_each_value_comes_from_the_file_or_from_the_paper(tmp_path):
    path = tmp_path / "robot.toml"
    path.write_text("[robot]\nm_a = 18\nR = 0.05\n[gains]\nk3 = 4.5\n"
                    "[reference]\nv_r = 1.5\nomega_r = '0.5 + 0.2*sin(t)'\n"
                    "[start]\nphi = 0.5\nt_final = 8\nmu = 0.6\ntorque_limit = 3\n")
    robot = read_robot_file(path)
    assert (robot.params.m_a, robot.params.R, robot.params.k3) == (18.0, 0.05, 4.5)
    assert (robot.params.m_w, robot.params.k1) == (TABLE_I.m_w, TABLE_I.k1)
    assert robot.source("robot", "m_a") == "file" and robot.source("robot", "m_w") == "Table I"
    assert robot.source("gains", "k3") == "file" and robot.source("gains", "k4") == "Table I"
    assert robot.source("start", "phi") == "file" and robot.source("start", "x") == "Sec. V"
    assert robot.start["phi"] == 0.5 and robot.start["phi_r"] == -1.0
    assert robot.start["t_final"] == 8.0 and (robot.mu, robot.torque_limit) == (0.6, 3.0)
    assert robot.reference(0.0) == (1.5, 0.5, 0.0, 0.2)
    assert not robot.is_paper


@pytest.mark.parametrize("tables", [
    {"robot": {"m_a": 10.0}}, {"gains": {"k1": 5}},
    {"reference": {"v_r": 2, "omega_r": "2 + sin(t)"}}, {"start": {"phi_r": -1, "t_final": 10}},
])
def test_the_paper_s_values_written_out_are_still_the_paper_s(tables):
    assert robot_from_tables(tables).is_paper


@pytest.mark.parametrize("tables", [
    {"robot": {"m_a": 10.5}}, {"gains": {"k1": 5.001}},
    {"reference": {"v_r": 2, "omega_r": "2 + cos(t)"}}, {"start": {"phi": 0.1}},
    {"start": {"t_final": 9}},
])
def test_anything_else_is_not_the_paper_s(tables):
    assert not robot_from_tables(tables).is_paper


def _message(text, tmp_path):
    path = tmp_path / "robot.toml"
    path.write_text(text)
    with pytest.raises(RobotFileError) as error:
        read_robot_file(path)
    message = str(error.value)
    assert "\n" not in message and message.startswith(f"{path}: ")
    return message[len(f"{path}: "):]


@pytest.mark.parametrize("text, message", [
    ("[robot]\nma = 18\n", "[robot] ma: unknown key; did you mean m_a?"),
    ("[gains]\nk_1 = 1\n", "[gains] k_1: unknown key; did you mean k1?"),
    ("[robot]\nmass = 1\n", "[robot] mass: unknown key (valid: m_a, m_w, I_a, I_m, I_w, L, d, R)"),
    ("[start]\nmuu = 1\n", "[start] muu: unknown key; did you mean mu?"),
    ("[robots]\nm_a = 1\n", "[robots]: unknown table; did you mean [robot]?"),
    ("m_a = 1\n", "m_a: outside any table; it belongs in [robot]"),
    ("[robot]\nk1 = 1\n", "[robot] k1: belongs in [gains], not [robot]"),
    ("[gains]\nR = 0.05\n", "[gains] R: belongs in [robot], not [gains]"),
    ("[start]\nv_r = 1\n", "[start] v_r: belongs in [reference], not [start]"),
    ("[robot]\nm_a = -1\n", "[robot] m_a: must be > 0, got -1.0"),
    ("[robot]\nd = -0.01\n", "[robot] d: must be >= 0, got -0.01"),
    ("[gains]\nk2 = 0\n", "[gains] k2: must be > 0, got 0.0"),
    ("[robot]\nI_w = nan\n", "[robot] I_w: must be finite, got nan"),
    ("[robot]\nL = inf\n", "[robot] L: must be finite, got inf"),
    ("[robot]\nm_a = '10'\n", "[robot] m_a: must be a number, got the string '10'"),
    ("[robot]\nm_a = true\n", "[robot] m_a: must be a number, got true (a boolean)"),
    ("[robot]\nm_a = [10]\n", "[robot] m_a: must be a number, got an array"),
    ("[start]\nx = 1979-05-27\n", "[start] x: must be a number, got the date or time 1979-05-27"),
    ("[robot.wheel]\nR = 1\n", "[robot] wheel: unknown key"),
    ("robot = 1\n", "[robot]: must be a table ([robot] on a line of its own), got a number"),
    ("[start]\nt_final = 0\n", "[start] t_final: must be > 0, got 0"),
    ("[start]\nt_final = 2000\n", f"[start] t_final: must be at most {MAX_T_FINAL:g} s"),
    ("[start]\nmu = -0.5\n", "[start] mu: must be > 0, got -0.5"),
    ("[start]\ntorque_limit = nan\n", "[start] torque_limit: must be finite and > 0, got nan"),
    ("[reference]\nv_r = 1\n", "[reference] omega_r: missing"),
    ("[reference]\nomega_r = 1\n", "[reference] v_r: missing"),
    ("[reference]\nv_r = 1\nomega_r = '1/(t - 5)'\n",
     "[reference] omega_r: 1/(t - 5) is not finite (or not real) at t = 5 s, inside "
     "[0, t_final = 10 s]"),
    ("[reference]\nv_r = 'exp(t)'\nomega_r = 0\n[start]\nt_final = 800\n",
     "[reference] v_r: exp(t) is not finite at t = 709.8"),
    ("[reference]\nv_r = nan\nomega_r = 0\n", "[reference] v_r: must be finite, got nan"),
    ("[reference]\nv_r = [1]\nomega_r = 0\n",
     "[reference] v_r: must be a number or an expression of t in quotes, got an array"),
    ("[reference]\nv_r = 1\nomega_r = '__import__(\"os\").system(\"true\")'\n",
     "[reference] omega_r: an attribute (.system) is not allowed"),
    ("[reference]\nv_r = 1\nomega_r = 'lambda: 0'\n", "[reference] omega_r: a lambda is not allowed"),
    ("[reference]\nv_r = 'print(t)'\nomega_r = 0\n", "[reference] v_r: a call of print is not allowed"),
    ("[reference]\nv_r = '9**9**9**9'\nomega_r = 0\n",
     "[reference] v_r: the exponent 387420489 is larger than 10 in size"),
    ("[robot]\nm_a = 10\nthis is not toml\n",
     "not a TOML file: Expected '=' after a key in a key/value pair (at line 3, column 6)"),
    ("[robot]\nm_a = 1\nm_a = 2\n", "not a TOML file: Cannot overwrite a value (at line 3"),
])
def test_a_bad_file_gets_one_line_naming_table_and_key(text, message, tmp_path):
    assert _message(text, tmp_path).startswith(message)


def test_a_file_that_cannot_be_read(tmp_path):
    with pytest.raises(RobotFileError, match=r"missing.toml: cannot be read: No such file"):
        read_robot_file(tmp_path / "missing.toml")
    with pytest.raises(RobotFileError, match=r": cannot be read: Is a directory"):
        read_robot_file(tmp_path)
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"[robot]\nm_a = \"\xff\"\n")
    with pytest.raises(RobotFileError, match=r"binary.toml: not a TOML file"):
        read_robot_file(binary)


def test_the_start_keys_are_the_scenario_s():
    # the defaults are ddmr.scenario's, not retyped: the paper's reference heading is
    # the antiderivative of omega_r at 0 (erratum E44), -cos(0) = -1
    assert START_KEYS["phi_r"] == float(-sp.cos(0)) and START_KEYS["t_final"] == 10.0
