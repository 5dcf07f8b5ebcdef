"""A reference given by expressions of t: the whitelist grammar that reads them, never
evaluating them, and the reference they make.

An expression is parsed with the ast module; each node is checked against a short list
(numbers, t, pi, + - * / **, parentheses and the functions in FUNCTIONS) and turned node by
node into a SymPy expression, so that the reference's rates v_r', omega_r' are derived, not
typed, and its function is generated from the checked expression alone (as ddmr.scenario's is
from Sec. V's).  Nothing in the text is passed to eval, exec, sympify or parse_expression.
"""
from __future__ import annotations

import ast
import dataclasses
import math

import mpmath
import numpy as np
import sympy as sp
from sympy.calculus.util import continuous_domain, lcim, periodicity

from .scenario import OMEGA_R, V_R, paper_reference
from .symbols import t

__all__ = ["FUNCTIONS", "MAX_TEXT", "MAX_NODES", "MAX_CONSTANT", "MAX_EXPONENT",
           "ExpressionError", "parse_expression", "constant", "Reference", "not_finite",
           "BOUND_PIECES", "bounds"]

#: The functions an expression may call, by the name it calls them.  Each is smooth where it is
#: finite, so the reference is C^1 wherever the check of its domain passes.
FUNCTIONS = {"sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "exp": sp.exp, "log": sp.log,
             "sqrt": sp.sqrt, "sinh": sp.sinh, "cosh": sp.cosh, "tanh": sp.tanh, "atan": sp.atan}
#: The names an expression may use besides the functions: the time and one constant.
_NAMES = {"t": t, "pi": sp.pi}
#: Bounds that keep parsing and SymPy's arithmetic on constants small: the text's length, the
#: nodes of its tree, the size of any constant part (a number or a sub-expression without t),
#: and the size of an exponent (which must be a constant), so that 9**9**9**9 is refused before
#: anything is computed.
MAX_TEXT = 500
MAX_NODES = 200
MAX_CONSTANT = 1e9
MAX_EXPONENT = 10
_OPERATORS = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}
_REFUSED_OPERATORS = {ast.Mod: "%", ast.FloorDiv: "//", ast.MatMult: "@", ast.LShift: "<<",
                      ast.RShift: ">>", ast.BitOr: "|", ast.BitAnd: "&",
                      ast.BitXor: "^ (write ** for a power)"}
#: What a refused node is called in a message (others by their ast class name).
_NODE_NAMES = {ast.Attribute: "an attribute", ast.Subscript: "a subscript", ast.Lambda: "a lambda",
               ast.Compare: "a comparison", ast.BoolOp: "and/or", ast.IfExp: "an if expression",
               ast.List: "a list", ast.Tuple: "a tuple", ast.Dict: "a dict", ast.Set: "a set",
               ast.ListComp: "a comprehension", ast.GeneratorExp: "a generator",
               ast.NamedExpr: "an assignment (:=)", ast.JoinedStr: "a string",
               ast.Starred: "a starred argument", ast.Await: "await", ast.Yield: "yield"}


class ExpressionError(ValueError):
    """An expression of t that the grammar refuses, naming what it refused."""


# --- the grammar of an expression of t ---------------------------------------------------------

def parse_expression(text):
    """An expression of t as a SymPy expression, parsed by a whitelist grammar, never evaluated.

    Parameters
    ----------
    text : str
        Python's syntax for numbers, ``t``, ``pi``, ``+ - * / **``, unary minus, parentheses and
        calls of FUNCTIONS with one argument; at most MAX_TEXT characters.

    Returns
    -------
    sympy.Expr
        The expression in ddmr.symbols.t (a number is a constant expression).

    Raises
    ------
    ExpressionError
        Naming what is refused: any other syntax (an attribute, a subscript, a lambda, a call of
        another function, a name other than t and pi), a constant part larger than MAX_CONSTANT
        or not a finite real number, or an exponent that depends on t or exceeds MAX_EXPONENT.

    Examples
    --------
    >>> import sympy as sp
    >>> from ddmr.symbols import t
    >>> omega_r = parse_expression("2 + sin(t)")
    >>> omega_r, sp.diff(omega_r, t)
    (sin(t) + 2, cos(t))
    >>> parse_expression("0.5*t**2 - 1e-3")
    t**2/2 - 1/1000
    >>> parse_expression("__import__('os').system('true')")
    Traceback (most recent call last):
    ...
    ddmr.expressions.ExpressionError: an attribute (.system) is not allowed
    >>> parse_expression("9**9**9**9")
    Traceback (most recent call last):
    ...
    ddmr.expressions.ExpressionError: the exponent 387420489 is larger than 10 in size
    """
    if not isinstance(text, str):
        raise ExpressionError(f"an expression must be a string, got {text!r}")
    if len(text) > MAX_TEXT:
        raise ExpressionError(f"the expression has {len(text)} characters, more than {MAX_TEXT}")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as error:
        raise ExpressionError(f"not an expression: {error.msg} (column {error.offset})") from None
    except (RecursionError, MemoryError, ValueError):   # deep nesting; a NUL character
        raise ExpressionError("not an expression: nested too deeply or not plain text") from None
    nodes = sum(1 for _ in ast.walk(tree))
    if nodes > MAX_NODES:
        raise ExpressionError(f"the expression has {nodes} parts, more than {MAX_NODES}")
    try:
        expression = _expression(tree.body)
    except RecursionError:
        raise ExpressionError("the expression is nested too deeply") from None
    if expression.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
        raise ExpressionError(f"{expression} is not finite (a division by zero?)")
    return expression


def _expression(node):
    """The SymPy expression of one checked node (its children checked first)."""
    if isinstance(node, ast.Constant):
        value = node.value
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            what = "a string" if isinstance(value, str) else f"the constant {value!r}"
            raise ExpressionError(f"{what} is not allowed (only numbers)")
        return constant(value)
    if isinstance(node, ast.Name):
        if node.id not in _NAMES:
            raise ExpressionError(f"the name {node.id!r} is not allowed (only t and pi, and the "
                                  f"functions {', '.join(FUNCTIONS)})")
        return _NAMES[node.id]
    if isinstance(node, ast.UnaryOp):
        if not isinstance(node.op, (ast.USub, ast.UAdd)):
            raise ExpressionError(f"the operator {_symbol(node.op)} is not allowed")
        operand = _expression(node.operand)
        return -operand if isinstance(node.op, ast.USub) else operand
    if isinstance(node, ast.BinOp):
        if type(node.op) not in _OPERATORS:
            raise ExpressionError(f"the operator {_symbol(node.op)} is not allowed")
        left, right = _expression(node.left), _expression(node.right)
        if isinstance(node.op, ast.Pow):
            return _constant(_power(left, right))
        if isinstance(node.op, ast.Add):
            return _constant(left + right)
        if isinstance(node.op, ast.Sub):
            return _constant(left - right)
        if isinstance(node.op, ast.Mult):
            return _constant(left * right)
        return _constant(left / right)
    if isinstance(node, ast.Call):
        return _call(node)
    if isinstance(node, ast.Attribute):
        raise ExpressionError(f"an attribute (.{node.attr}) is not allowed")
    what = _NODE_NAMES.get(type(node), type(node).__name__)
    raise ExpressionError(f"{what} is not allowed")


def constant(value):
    """A number as an exact SymPy constant: an int as itself, a float as the decimal it spells.

    Raises
    ------
    ExpressionError
        If it is not a finite real number at most MAX_CONSTANT in size.

    Examples
    --------
    >>> constant(0.1), constant(2)
    (1/10, 2)
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ExpressionError(f"{value!r} is not a number")
    if isinstance(value, float) and not math.isfinite(value):
        raise ExpressionError(f"the number {value!r} is not finite")
    # a decimal number as the exact rational it spells, so its derivatives are exact
    return _constant(sp.Integer(value) if isinstance(value, int) else sp.Rational(repr(value)))


def _symbol(op):
    return _REFUSED_OPERATORS.get(type(op), {ast.Not: "not", ast.Invert: "~"}.get(type(op),
                                                                                  type(op).__name__))


def _call(node):
    name = node.func.id if isinstance(node.func, ast.Name) else None
    if name is None:
        if isinstance(node.func, ast.Attribute):
            raise ExpressionError(f"an attribute (.{node.func.attr}) is not allowed")
        raise ExpressionError("a call of something other than a function's name is not allowed")
    if name not in FUNCTIONS:
        raise ExpressionError(f"a call of {name} is not allowed (only {', '.join(FUNCTIONS)})")
    if node.keywords or len(node.args) != 1:
        raise ExpressionError(f"{name} takes one argument, as {name}(t)")
    return _constant(FUNCTIONS[name](_expression(node.args[0])))


def _power(base, exponent):
    """base**exponent, once the exponent is known to be a small constant (checked before SymPy
    computes anything)."""
    if exponent.has(t):
        raise ExpressionError("an exponent that depends on t is not allowed (write exp(...))")
    if abs(_value(exponent)) > MAX_EXPONENT:
        raise ExpressionError(f"the exponent {exponent} is larger than {MAX_EXPONENT} in size")
    return base**exponent


def _value(constant):
    """A constant expression's value, if it is a real number at most MAX_CONSTANT in size."""
    if constant.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
        raise ExpressionError(f"the constant part {constant} is not a finite number "
                              f"(a division by zero?)")
    number = sp.N(constant, 17)     # an mpmath float: no overflow below 10**(10**8) or so
    if not number.is_real:
        raise ExpressionError(f"the constant part {constant} is not a real number")
    if abs(number) > MAX_CONSTANT:
        raise ExpressionError(f"the constant part {constant} is larger than {MAX_CONSTANT:g} "
                              f"in size")
    return float(number)


def _constant(expression):
    """expression, if it depends on t or is a real constant at most MAX_CONSTANT in size."""
    if not expression.has(t):
        _value(expression)
    return expression


# --- the reference ------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True, eq=False)
class Reference:
    """A reference given by v_r(t) and omega_r(t): a callable t -> (v_r, omega_r, v_r', omega_r'),
    what ddmr.simulation takes as a reference.

    Attributes
    ----------
    v_r, omega_r : sympy.Expr
        The velocities as expressions of ddmr.symbols.t (m/s, rad/s).
    period : sympy.Expr or None
        The smallest common period of v_r and omega_r, as SymPy finds it (0: both constant),
        or None when it finds none (not periodic, or not recognised as such).
    is_paper : bool
        Whether v_r and omega_r are Sec. V's (ddmr.scenario.V_R, OMEGA_R), as SymPy simplifies.

    Examples
    --------
    >>> ref = Reference.from_expressions(parse_expression("1"), parse_expression("cos(2*t)"))
    >>> ref(0.0), ref.period
    ((1.0, 1.0, 0.0, 0.0), pi)
    >>> Reference.paper().is_paper, Reference.paper().period
    (True, 2*pi)
    """

    v_r: sp.Expr
    omega_r: sp.Expr
    period: sp.Expr | None
    is_paper: bool
    function: object = dataclasses.field(repr=False)

    @classmethod
    def from_expressions(cls, v_r, omega_r):
        """The reference of two expressions of t; Sec. V's own function when they are Sec. V's."""
        is_paper = sp.simplify(v_r - V_R) == 0 and sp.simplify(omega_r - OMEGA_R) == 0
        if is_paper:
            function = paper_reference
        else:
            signals = [sp.Float(e) if e.is_number else e for e in
                       (v_r, omega_r, sp.diff(v_r, t), sp.diff(omega_r, t))]
            function = sp.lambdify(t, tuple(signals), modules="math")
        return cls(v_r, omega_r, _common_period(v_r, omega_r), is_paper, function)

    @classmethod
    def paper(cls):
        """Sec. V's reference, v_r = 2, omega_r = 2 + sin t."""
        return cls.from_expressions(V_R, OMEGA_R)

    @property
    def kind(self):
        """"Sec. V's", "constant" (a line or a circle) or "expressions"."""
        if self.is_paper:
            return "Sec. V's"
        return "constant" if not (self.v_r.has(t) or self.omega_r.has(t)) else "expressions"

    def __call__(self, time):
        return tuple(float(value) + 0.0 for value in self.function(time))   # no -0.0


def _common_period(v_r, omega_r):
    try:
        periods = [periodicity(e, t) for e in (v_r, omega_r)]
    except (NotImplementedError, ValueError, TypeError):
        return None
    if None in periods:
        return None
    moving = [p for p in periods if p != 0]
    if not moving:
        return sp.Integer(0)
    try:
        return lcim(moving)    # None if the periods have no common multiple
    except (NotImplementedError, ValueError, TypeError):
        return None


def not_finite(expression, t_final):
    """Why an expression of t, or its rate, is not finite and real on [0, t_final]; None if it is.

    t_final is a float or a SymPy number (such as 2*pi).

    SymPy's continuous_domain decides where it can (a pole between grid points included); the
    values on a grid of 10,001 points catch what overflows the floats.

    Examples
    --------
    >>> not_finite(parse_expression("1/(t - 5)"), 10.0)
    '1/(t - 5) is not finite (or not real) at t = 5 s'
    >>> not_finite(parse_expression("sqrt(t)"), 10.0)
    'the rate of sqrt(t) is not finite (or not real) at t = 0 s'
    >>> not_finite(parse_expression("2 + sin(t)"), 10.0) is None
    True
    """
    end = t_final if isinstance(t_final, sp.Basic) else sp.Rational(repr(float(t_final)))
    interval = sp.Interval(0, end)
    grid = np.linspace(0.0, float(end), 10_001)
    for what, e in (("", expression), ("the rate of ", sp.diff(expression, t))):
        try:
            domain = continuous_domain(e, t, interval)
        except (NotImplementedError, ValueError, TypeError):
            domain = interval      # SymPy cannot tell: the grid below still checks
        if domain != interval:
            gap = interval - domain
            where = gap.inf if gap != sp.S.EmptySet else 0
            return f"{what}{expression} is not finite (or not real) at t = {float(where):.6g} s"
        with np.errstate(all="ignore"):
            values = np.broadcast_to(sp.lambdify(t, e, modules="numpy")(grid), grid.shape)
        if not np.all(np.isfinite(values)):
            where = grid[np.flatnonzero(~np.isfinite(values))[0]]
            return f"{what}{expression} is not finite at t = {where:.6g} s"
    return None




# --- certified bounds ----------------------------------------------------------------------------

#: The pieces bounds() cuts an interval into: each piece's range is enclosed by interval
#: arithmetic, which overestimates by about the piece's width times the expression's slope.
BOUND_PIECES = 2048


def bounds(expression, low, high, pieces=BOUND_PIECES):
    """Certified bounds of an expression of t over [low, high]: lo <= expression(t) <= hi there.

    Each of `pieces` equal sub-intervals is evaluated in interval arithmetic (mpmath.iv, outward
    rounded), node by node over the SymPy expression, so the bounds hold for every t, not only
    at sampled points; they are at most a little wider than the true range.

    Parameters
    ----------
    expression : sympy.Expr
        An expression of ddmr.symbols.t made by parse_expression() (its functions only).
    low, high : float or sympy.Expr
        The interval, low < high.
    pieces : int, optional
        The sub-intervals.

    Returns
    -------
    tuple of float
        (lo, hi); -inf or inf where the expression is unbounded (a pole) or undefined.

    Examples
    --------
    >>> import sympy as sp
    >>> lo, hi = bounds(parse_expression("1.5 + 0.3*cos(t)"), 0, 2 * sp.pi)
    >>> 1.2 - 1e-3 < lo <= 1.2, 1.8 <= hi < 1.8 + 1e-3
    (True, True)
    >>> bounds(parse_expression("2"), 0, 1)
    (2.0, 2.0)
    """
    with mpmath.workprec(60):
        start, end = _enclosure(sp.sympify(low))(None), _enclosure(sp.sympify(high))(None)
        try:
            enclose = _enclosure(expression)     # a constant part outside a domain raises here
        except (ValueError, ZeroDivisionError, TypeError):
            return -math.inf, math.inf
        if not expression.has(t):  # a constant has the same range on every piece: evaluate it once
            pieces = 1
        width = (end - start) / pieces
        lo, hi = math.inf, -math.inf
        for i in range(pieces):
            piece = mpmath.iv.mpf([(start + i * width).a, (start + (i + 1) * width).b])
            try:
                value = enclose(piece)
            except (ValueError, ZeroDivisionError, TypeError):   # outside a domain
                return -math.inf, math.inf
            lo, hi = min(lo, float(value.a)), max(hi, float(value.b))
    return lo, hi


#: Functions of the grammar that mpmath.iv lacks, as monotone (or even) wrappers of mpmath's.
def _monotone(f):
    def enclose(x):
        a, b = f(x.a), f(x.b)
        return mpmath.iv.mpf([min(a, b), max(a, b)]) * mpmath.iv.mpf([1 - 2**-50, 1 + 2**-50])
    return enclose


def _cosh(x):
    # cosh is even and grows away from 0: its minimum over x is at 0 when x holds 0
    low = 1 if x.a <= 0 <= x.b else min(mpmath.cosh(x.a), mpmath.cosh(x.b))
    high = max(mpmath.cosh(x.a), mpmath.cosh(x.b))
    return mpmath.iv.mpf([low, high]) * mpmath.iv.mpf([1 - 2**-50, 1 + 2**-50])


_INTERVAL_FUNCTIONS = {sp.sin: mpmath.iv.sin, sp.cos: mpmath.iv.cos, sp.tan: mpmath.iv.tan,
                       sp.exp: mpmath.iv.exp, sp.log: mpmath.iv.log,
                       sp.sinh: _monotone(mpmath.sinh), sp.tanh: _monotone(mpmath.tanh),
                       sp.atan: _monotone(mpmath.atan), sp.cosh: _cosh}


def _enclosure(expression):
    """A function of a piece (an mpmath.iv interval of t) giving the expression's range over it.

    Built once, node by node over the SymPy expression, so that a piece costs only its interval
    arithmetic; a subexpression free of t (such as 17/7 or pi) is evaluated as it is built, once,
    at the caller's precision.  Each piece does the same operations in the same order as an
    evaluation from scratch, so it gives the same bits.
    """
    if expression == t:
        return lambda piece: piece
    enclose = _node(expression)
    if expression.has(t):
        return enclose
    value = enclose(None)
    return lambda piece: value


def _node(expression):
    """The range of one node, from its arguments' enclosures."""
    if expression is sp.pi:
        return lambda piece: mpmath.iv.pi
    if expression.is_Rational:
        return lambda piece: mpmath.iv.mpf(expression.p) / expression.q
    if expression.is_Float:
        return lambda piece: mpmath.iv.mpf(str(expression))
    args = [_enclosure(arg) for arg in expression.args]
    if expression.is_Add or expression.is_Mul:   # from the first term: 0 + x and 1 * x are x
        first, rest = args[0], args[1:]
        if expression.is_Add:
            def total(piece):
                value = first(piece)
                for arg in rest:
                    value = value + arg(piece)
                return value
            return total

        def product(piece):
            value = first(piece)
            for arg in rest:
                value = value * arg(piece)
            return value
        return product
    if expression.is_Pow:
        base, exponent = args
        if expression.exp.is_Integer:
            power = int(expression.exp)
            return lambda piece: base(piece) ** power

        def root(piece):
            low_high = base(piece)
            if low_high.a < 0:      # a root of a negative number: not real there
                raise ValueError("a fractional power of a negative number")
            return low_high ** exponent(piece)
        return root
    function = _INTERVAL_FUNCTIONS.get(expression.func)
    if function is None:
        raise TypeError(f"no interval form for {expression.func}")
    (arg,) = args
    return lambda piece: function(arg(piece))
