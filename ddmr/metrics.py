"""Run metrics: where a signal is largest, and when a run settles.

grid_extreme(t, values)          the grid point where |values| is largest
signed_extreme(sim, name)        the same, refined on a run's dense output (with its sign)
settle_margin(values, ...)       how far inside (< 0) or outside the settling band a state is
settle_time(run, ...)            the time after which the run (or each run of a batch) stays
                                 inside the band
signal_at(sim, name, t)          a state or signal of a run at any time inside it
full_record(sim)                 the run on a grid over its whole span, as the metrics read it

A run is a ddmr.simulation.Simulation (a batch: ddmr.batch.BatchResult); phi_e is the heading
error modulo 2 pi.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from .checks import positive, real
from .layout import SIGNAL_NAMES, STATE_NAMES
from .simulation import MAX_OUTPUT_POINTS, OUTPUT_STEP, evaluate, make_simulation, output_grid

__all__ = ["SETTLE_POSITION", "SETTLE_HEADING", "PEAK_WINDOW", "signal_at", "full_record",
           "grid_extreme", "signed_extreme", "settle_margin", "settle_time"]

#: The settling criterion of the key numbers: position error below 2 cm, heading error below
#: 0.02 rad, for the rest of the run.
SETTLE_POSITION = 0.02
#: The heading half of the band (rad); SETTLE_POSITION the position's (m).
SETTLE_HEADING = 0.02
#: The window (s) in which the key numbers look for the right torque's early peak (Sec. V, Fig. 8).
PEAK_WINDOW = 0.5


def signal_at(sim, name, t):
    """The state or signal `name` of a run at time t, between grid points too.

    Parameters
    ----------
    sim : ddmr.simulation.Simulation
        The run.
    name : str
        A state or signal of the run (``"x"``, ``"tau_R"``, ``"y_e"``, ...: a field of
        Simulation).
    t : float
        A time inside the run (s).

    Returns
    -------
    float
        The value at t (ddmr.simulation.evaluate): from the dense output of a continuous
        run, by linear interpolation between the points of a sampled one.

    Raises
    ------
    ValueError
        If t is not finite or lies outside the run.
    KeyError
        If name is not a state or signal of a run.

    Examples
    --------
    >>> from ddmr.simulation import simulate
    >>> round(signal_at(simulate(t_final=0.5), "tau_R", 0.1), 3)   # Sec. V: 2.116 N m
    2.117
    """
    return float(evaluate(sim, [real("t", t, low=None, arrays=False)])[name][0])


def full_record(sim):
    """The run as its metrics read it: on a grid from t = 0 to its end, no coarser than
    simulate()'s default (OUTPUT_STEP; at most MAX_OUTPUT_POINTS points).

    A grid can miss what the metrics look for: a peak between two output times (the right
    torque's, 2.117 N m at 0.100 s, on a grid of 1 s steps), or everything before the first
    output time (a run recorded from t = 5 s "settles" at 0).  So a run with a dense output
    recorded on a coarser grid, or on part of its span, is evaluated on the default grid from its
    dense output; a run without one (sampled, at the solver's steps, MuJoCo's) is its own record.

    Parameters
    ----------
    sim : ddmr.simulation.Simulation
        The run.

    Returns
    -------
    ddmr.simulation.Simulation
        sim itself if its grid is such a grid (or it has no dense output), else the same run on
        simulation.output_grid(t_final).

    Raises
    ------
    ValueError
        Naming its span, for a run with no dense output whose record does not start at t = 0:
        nothing says what it did before.

    Examples
    --------
    >>> import numpy as np
    >>> from ddmr.simulation import simulate
    >>> coarse = simulate(t_final=1.0, t_eval=np.linspace(0.0, 1.0, 3))
    >>> full = full_record(coarse)
    >>> full.t.size, round(float(full.tau_R.max()), 3)
    (1001, 2.117)
    >>> full_record(full) is full
    True
    """
    first, last = sim.span
    if sim.solution is None:
        if first != 0.0:
            raise ValueError(f"the run is recorded on [{first:g}, {last:g}] s, not from t = 0, and "
                             f"has no dense output: its metrics (values at 0, extremes, settling) "
                             f"need the record from 0")
        return sim
    steps = min(max(1, round(last / OUTPUT_STEP)), MAX_OUTPUT_POINTS - 1)
    t = sim.t
    if t[0] == 0.0 and abs(t[-1] - last) <= 1e-12 * last \
            and np.max(np.diff(t)) <= last / steps * (1 + 1e-9):
        return sim
    grid = output_grid(last) if steps == round(last / OUTPUT_STEP) else np.linspace(0.0, last, steps + 1)
    values = evaluate(sim, grid)
    return make_simulation(grid, [values[n] for n in STATE_NAMES], [values[n] for n in SIGNAL_NAMES],
                           sim.params, sim.reference, sim.start, sim.loop, sim.settings, sim.solution)


def grid_extreme(t, values):
    """(t, value) at the grid point where |values| is largest."""
    i = int(np.argmax(np.abs(values)))
    return float(t[i]), float(values[i])


def signed_extreme(sim, name, t_max=None, sign=None):
    """(t, value) where |signal `name`| is largest: the grid maximum, refined on the dense output.

    t_max: look only at t <= t_max (s, one number keeping two output times at least); sign=1:
    the largest value instead of the largest magnitude (sign=None).  A sampled or plotted run (no
    dense output) is not refined: its grid is what it has; a run with one is read on its
    full_record() (so a peak between coarse output times is found).  ValueError naming t_max or
    sign if it is not one of those.
    """
    if sign not in (None, 1):
        raise ValueError(f"sign must be None (the largest magnitude) or 1 (the largest value), "
                         f"got {sign!r}")
    sim = full_record(sim)
    n = len(sim.t) if t_max is None else sim.samples_until(t_max, name="t_max")
    grid = getattr(sim, name)[:n]
    size = (lambda val: val) if sign == 1 else abs
    i = int(np.argmax(size(grid)))
    if sim.solution is None:
        return float(sim.t[i]), float(grid[i])
    lo, hi = sim.t[max(i - 1, 0)], sim.t[min(i + 1, len(grid) - 1)]
    res = minimize_scalar(lambda t: -size(signal_at(sim, name, t)), bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-10})
    if size(signal_at(sim, name, res.x)) >= size(grid[i]):
        return float(res.x), signal_at(sim, name, res.x)
    return float(sim.t[i]), float(grid[i])


def settle_margin(values, position=SETTLE_POSITION, heading=SETTLE_HEADING):
    """max(sqrt(x_e^2 + y_e^2) / position, |phi_e| / heading) - 1 (< 0: inside the band)."""
    return np.maximum(np.hypot(values["x_e"], values["y_e"]) / position,
                      np.abs(values["phi_e"]) / heading) - 1.0


def settle_time(run, position=SETTLE_POSITION, heading=SETTLE_HEADING):
    """The time after which sqrt(x_e^2 + y_e^2) < position and abs(phi_e) < heading to the end.

    Parameters
    ----------
    run : ddmr.simulation.Simulation or ddmr.batch.BatchResult
        One run, or a batch of runs (then every run gets its own time).
    position : float, optional
        The band's radius around the reference position (m), > 0; default SETTLE_POSITION.
    heading : float, optional
        The band's half-width in heading error phi_e (rad), > 0; default SETTLE_HEADING.

    Returns
    -------
    float or None, or numpy.ndarray
        For one run: 0.0 if it never leaves the band, None if it ends outside it, else the
        time.  The last grid point outside the band is found; the crossing after it is located
        on the dense output by Brent's method (xtol 1e-12 s), or by linear interpolation of the
        margin between samples for a sampled run.  For a batch: an array over runs, by linear
        interpolation between output times, NaN for a run that ends outside the band or diverged.

        One run is read on its full_record(): from t = 0 and between coarse output times.

    Raises
    ------
    ValueError
        If position or heading is not a finite number > 0, or the run (a batch, a run with no
        dense output) is recorded from a time other than 0, naming it.

    Examples
    --------
    >>> import numpy as np
    >>> from ddmr.simulation import simulate
    >>> round(settle_time(simulate()), 3)
    1.616
    >>> late = simulate(t_eval=np.linspace(5.0, 10.0, 6))   # recorded from 5 s
    >>> round(settle_time(late), 3)
    1.616
    """
    position, heading = positive("position", position), positive("heading", heading)
    one = hasattr(run, "solution")
    if one:
        run = full_record(run)
    elif run.t[0] != 0.0:
        raise ValueError(f"the batch is recorded on [{run.t[0]:g}, {run.t[-1]:g}] s, not from t = 0: "
                         f"its settling times need the record from 0")
    errors = {n: np.atleast_2d(getattr(run, n) if one else run[n]) for n in ("x_e", "y_e", "phi_e")}
    margin = settle_margin(errors, position, heading)
    last, times = _last_exit(run.t, margin)
    if not one:
        return times
    j = int(last[0])
    if j < 0 or j == len(run.t) - 1 or run.solution is None:
        return None if np.isnan(times[0]) else float(times[0])
    return float(brentq(lambda t: settle_margin(evaluate(run, [t]), position, heading)[0],
                        run.t[j], run.t[j + 1], xtol=1e-12))


def _last_exit(t, margin):
    """(last, times) for margins (runs, len(t)): per run the index of the last grid point outside
    the band (-1 if none), and the time the margin crosses 0 after it by linear interpolation
    (0.0 if never outside; NaN if the run ends outside or has a non-finite margin)."""
    outside = margin >= 0
    n_out = margin.shape[1]
    last = np.where(outside.any(axis=1), n_out - 1 - np.argmax(outside[:, ::-1], axis=1), -1)
    unsettled = (last == n_out - 1) | ~np.isfinite(margin).all(axis=1)
    j = np.clip(last, 0, n_out - 2)
    rows = np.arange(margin.shape[0])
    a, b = t[j], t[j + 1]
    with np.errstate(invalid="ignore", divide="ignore"):
        cross = a + (b - a) * margin[rows, j] / (margin[rows, j] - margin[rows, j + 1])
    return last, np.where(unsettled, np.nan, np.where(last < 0, 0.0, cross))
