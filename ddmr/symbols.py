"""The SymPy symbols every derivation shares, named as in the paper.

Import these rather than creating new symbols, so that an expression built in a
notebook and one built in the library are the same expression.
"""
import sympy as sp

__all__ = ["t", "dynamicsymbols", "m_a", "m_w", "I_a", "I_m", "I_w", "L", "d", "R", "k1", "k2",
           "k3", "k4", "x", "y", "phi", "theta_R", "theta_L", "v", "omega", "tau_R", "tau_L",
           "u1", "u2", "PARAMETERS", "GAINS", "substitutions"]

#: Time: Symbol("t"), the symbol sympy.physics.mechanics.dynamicsymbols depend on too, so that
#: d/dt works alike on these and on a notebook's own.
t = sp.Symbol("t")


def dynamicsymbols(names):
    """sympy.physics.mechanics.dynamicsymbols(names): functions of t, named as sp.symbols splits
    `names`; the same expressions, without importing sympy.physics (whose units cost about 0.1 s
    of CPU in every process that imports ddmr, the ones that only simulate too)."""
    functions = sp.symbols(names, cls=sp.Function)
    return [f(t) for f in functions] if isinstance(functions, tuple) else functions(t)


#: Parameters of Table I (all positive; d >= 0 is not expressible, so d is positive here).
m_a, m_w, I_a, I_m, I_w, L, d, R = sp.symbols("m_a m_w I_a I_m I_w L d R", positive=True)
#: Controller gains of (18) and (26).
k1, k2, k3, k4 = sp.symbols("k1:5", positive=True)

#: Generalised coordinates: position (x, y) of the reference point (A or C), heading phi,
#: wheel angles theta_R, theta_L.
x, y, phi, theta_R, theta_L = dynamicsymbols("x y phi theta_R theta_L")
#: Forward velocity v of the axle midpoint C (equal to the forward velocity of A) and yaw rate omega.
v, omega = dynamicsymbols("v omega")
#: Wheel torques.
tau_R, tau_L = dynamicsymbols("tau_R tau_L")
#: The auxiliary input u = nu' = [v', omega'] of (11), (12), (19): what the law (27) commands.
u1, u2 = sp.symbols("u1 u2")

#: The robot's parameters, in the order of RobotParameters' fields (the generated functions' too).
PARAMETERS = (m_a, m_w, I_a, I_m, I_w, L, d, R)
#: The gains, k1 to k4.
GAINS = (k1, k2, k3, k4)


def substitutions(params):
    """{symbol: value} for a RobotParameters instance (parameters and gains)."""
    values = params.as_dict()
    return {s: values[s.name] for s in PARAMETERS + GAINS}
