"""Run metrics: where a signal is largest, and when a run settles.

grid_extreme(t, values)          the grid point where |values| is largest
signed_extreme(sim, name)        the same, refined on a run's dense output (with its sign)
settle_margin(values, ...)       how far inside (< 0) or outside the settling band a state is
settle_time(sim, ...)            the time after which the run stays inside the band

A run is a ddmr.simulate.Simulation; phi_e is the heading error modulo 2 pi.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from .checks import positive
from .simulate import evaluate

#: The settling criterion of the key numbers (issue 5): position error below 2 cm, heading error
#: below 0.02 rad, for the rest of the run.
SETTLE_POSITION = 0.02
SETTLE_HEADING = 0.02
#: The window (s) in which the key numbers look for the right torque's early peak (Sec. V, Fig. 8).
PEAK_WINDOW = 0.5


def _signal_at(sim, name, t):
    return float(evaluate(sim, [t])[name][0])


def grid_extreme(t, values):
    """(t, value) at the grid point where |values| is largest."""
    i = int(np.argmax(np.abs(values)))
    return float(t[i]), float(values[i])


def signed_extreme(sim, name, t_max=None, sign=None):
    """(t, value) where |signal `name`| is largest: the grid maximum, refined on the dense output.

    t_max: look only at t <= t_max; sign=1: the largest value instead of the largest magnitude.
    A sampled or plotted run (no dense output) is not refined: its grid is what it has.
    """
    keep = sim.t <= (np.inf if t_max is None else t_max)
    grid = getattr(sim, name)[keep]
    size = (lambda val: val) if sign == 1 else abs
    i = int(np.argmax(size(grid)))
    if sim.solution is None:
        return float(sim.t[i]), float(grid[i])
    lo, hi = sim.t[max(i - 1, 0)], sim.t[min(i + 1, len(grid) - 1)]
    res = minimize_scalar(lambda t: -size(_signal_at(sim, name, t)), bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-10})
    if size(_signal_at(sim, name, res.x)) >= size(grid[i]):
        return float(res.x), _signal_at(sim, name, res.x)
    return float(sim.t[i]), float(grid[i])


def settle_margin(values, position=SETTLE_POSITION, heading=SETTLE_HEADING):
    """max(sqrt(x_e^2 + y_e^2) / position, |phi_e| / heading) - 1 (< 0: inside the band)."""
    return np.maximum(np.hypot(values["x_e"], values["y_e"]) / position,
                      np.abs(values["phi_e"]) / heading) - 1.0


def settle_time(sim, position=SETTLE_POSITION, heading=SETTLE_HEADING):
    """The time after which sqrt(x_e^2 + y_e^2) < position and |phi_e| < heading to the end.

    Defaults: 0.02 m and 0.02 rad (issue 5).  The last grid point outside the band is found;
    the crossing after it is located on the dense output by Brent's method (xtol 1e-12 s), or by
    linear interpolation between samples for a sampled run.  Returns 0.0 if the run never
    leaves the band, None if it ends outside it.
    """
    position, heading = positive("position", position), positive("heading", heading)
    margin = settle_margin({n: getattr(sim, n) for n in ("x_e", "y_e", "phi_e")}, position, heading)
    outside = np.flatnonzero(margin >= 0)
    if outside.size == 0:
        return 0.0
    j = int(outside[-1])
    if j == len(sim.t) - 1:
        return None
    a, b = sim.t[j], sim.t[j + 1]
    if sim.solution is None:
        return float(a + (b - a) * margin[j] / (margin[j] - margin[j + 1]))
    return float(brentq(lambda t: settle_margin(evaluate(sim, [t]), position, heading)[0], a, b,
                        xtol=1e-12))
