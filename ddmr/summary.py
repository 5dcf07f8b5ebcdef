"""The key numbers of a run: the values Sec. V is compared on, each with its unit, its
definition and the paper's value, and as figures/key_numbers.json publishes them (rounded); and
how a study publishes numbers of its own (write_numbers, extrapolated).

The quotes are typed once in ddmr.paper, the metrics are ddmr.metrics'; the comparison with the
readings of Sec. V's text (verdicts, tables) is ddmr.reproduction.
"""
from __future__ import annotations

import functools
import json
import warnings

from .files import write_text
from .formatting import round_significant
from .metrics import PEAK_WINDOW, full_record, settle_time, signal_at, signed_extreme
from .paper import PAPER_QUOTES, QUOTE_TITLES
from .parameters import TABLE_I
from .simulation import ATOL, RTOL
from .region import certificate, certified_radius, measured_radius
from .stability import monodromy

__all__ = ["KEY_DEFINITIONS", "paper_value", "paper_text", "key_numbers", "FLOQUET_DEFINITIONS",
           "floquet_key_numbers", "STABILITY_DEFINITIONS", "STABILITY_DIGITS",
           "stability_key_numbers", "KEY_NUMBER_DIGITS", "rounded_key_numbers", "FLOQUET_DIGITS",
           "published_key_numbers", "write_numbers", "extrapolated"]


#: Definitions and units of key_numbers(); the paper's value comes from PAPER_QUOTES.
KEY_DEFINITIONS = {
    "tau_R_0": ("N m", "right wheel torque (11) at t = 0"),
    "tau_L_0": ("N m", "left wheel torque (11) at t = 0"),
    "tau_R_0p1": ("N m", "right wheel torque (11) at t = 0.1 s"),
    "tau_L_0p1": ("N m", "left wheel torque (11) at t = 0.1 s"),
    "u1_0": ("m/s^2", "acceleration input u1 (27) at t = 0"),
    "u2_0": ("rad/s^2", "acceleration input u2 (27) at t = 0"),
    "max_abs_x_e": ("m", "largest |x_e| over the run, x_e the robot-frame error of (14)"),
    "max_abs_y_e": ("m", "largest |y_e| over the run, y_e the robot-frame error of (14)"),
    "max_abs_phi_e": ("rad", "largest |phi_e| over the run, phi_e = phi_r - phi of (14)"),
    "extreme_x_e": ("m", "x_e (14) where |x_e| is largest, with its sign"),
    "extreme_y_e": ("m", "y_e (14) where |y_e| is largest, with its sign"),
    "extreme_phi_e": ("rad", "phi_e (14) where |phi_e| is largest, with its sign"),
    "extreme_x_e_time": ("s", "the time of extreme_x_e"),
    "extreme_y_e_time": ("s", "the time of extreme_y_e"),
    "extreme_phi_e_time": ("s", "the time of extreme_phi_e"),
    "tau_R_peak": ("N m", "largest right wheel torque (11) over the first 0.5 s"),
    "tau_R_peak_time": ("s", "the time of tau_R_peak"),
    "settle_time": ("s", "time after which sqrt(x_e^2 + y_e^2) < 0.02 m and |phi_e| < 0.02 rad "
                         "for the rest of the run (null: not settled by the end)"),
    "settle_time_1cm": ("s", "as settle_time, with 0.01 m and 0.01 rad"),
    "settle_time_5mm": ("s", "as settle_time, with 0.005 m and 0.005 rad"),
    "final_abs_x_e": ("m", "|x_e| at the end of the run"),
    "final_abs_y_e": ("m", "|y_e| at the end of the run"),
    "final_abs_phi_e": ("rad", "|phi_e| at the end of the run"),
}


#: Keys of key_numbers() that are the size of another key's quote.
_SIZE_OF = {"max_abs_x_e": "extreme_x_e", "max_abs_y_e": "extreme_y_e",
            "max_abs_phi_e": "extreme_phi_e"}
#: What each of several quotes on one key is about (the key numbers' "paper:" text).
_QUOTE_CONTEXT = {"pose_agreement_time": "pose", "error_convergence_time": "errors"}


def paper_value(key):
    """The paper's value for a key of key_numbers(): a number, a list if Sec. V quotes several,
    or None.  For max_abs_* it is the magnitude of the signed quote."""
    base = _SIZE_OF.get(key, key)
    values = [q["value"] for q in PAPER_QUOTES.values() if q["key"] == base]
    if base != key:
        values = [abs(val) for val in values]
    if not values:
        return None
    return values[0] if len(values) == 1 else values


def paper_text(key):
    """The paper's value for a key of key_numbers() as Sec. V prints it, with its unit and what
    a bare number would leave unsaid; None if Sec. V quotes none.

    >>> paper_text("settle_time")
    '1.8 s (pose), 2 s (errors)'
    >>> paper_text("extreme_phi_e"), paper_text("tau_R_0")
    ('1 rad (no sign)', '0 N m (read off Fig. 8)')
    """
    base = _SIZE_OF.get(key, key)
    quotes = [(name, q) for name, q in PAPER_QUOTES.items() if q["key"] == base]
    parts = []
    for name, q in quotes:
        notes = [_QUOTE_CONTEXT.get(name, QUOTE_TITLES[name])] if len(quotes) > 1 else []
        if not q["signed"] and base == key:
            notes.append("no sign")
        if q["read"] == "plot":
            notes.append(f"read off Fig. {q['figure']}")
        printed = q["printed"].lstrip("-") if base != key else q["printed"]
        parts.append(f"{printed} {q['unit']}" + (f" ({', '.join(notes)})" if notes else ""))
    return ", ".join(parts) or None


def key_numbers(sim):
    """The key numbers of a run: the values Sec. V is compared on, with units and definitions.

    Extremes are the grid extremes refined on the dense output (the grid is fine enough that
    refining it changes nothing at 4 significant figures: reproduce/04_numerical_trust.ipynb).
    A run with a dense output is read on ddmr.metrics.full_record(): its numbers are those of
    the whole run, from t = 0, whatever output grid it was recorded on.

    Parameters
    ----------
    sim : ddmr.simulation.Simulation
        The run (continuous, sampled or stepped).

    Returns
    -------
    dict
        ``{key: {"value", "unit", "definition", "paper_value"}}`` for every key of
        KEY_DEFINITIONS, in that order.  ``value`` is a float, or None where the run does not
        give it (a settling time of a run that has not settled, the torque at 0.1 s of a
        shorter run); ``paper_value`` is paper_value(key).

    Warns
    -----
    UserWarning
        If the run was integrated more loosely than the main scenario (RTOL, ATOL): its
        settling times and values near 0 may be off.

    Examples
    --------
    The first half second of the paper's scenario: the right torque at 0.1 s against Sec. V's
    2.116 N m; the run ends before it settles.

    >>> from ddmr.simulation import simulate
    >>> numbers = key_numbers(simulate(t_final=0.5))
    >>> entry = numbers["tau_R_0p1"]
    >>> round(entry["value"], 3), entry["unit"], entry["paper_value"]
    (2.117, 'N m', 2.116)
    >>> numbers["settle_time"]["value"] is None
    True
    """
    st = sim.settings
    if st.get("kind") in ("continuous", "steps") and (st["rtol"] > RTOL or st["atol"] > ATOL):
        warnings.warn(f"key numbers of a run with rtol = {st['rtol']:g}, atol = {st['atol']:g}, looser "
                      f"than the main scenario's ({RTOL:g}, {ATOL:g}): settling times and values near "
                      f"0 may be off", UserWarning, stacklevel=2)
    sim = full_record(sim)
    values = {}
    for name in ("tau_R", "tau_L"):
        values[f"{name}_0"] = signal_at(sim, name, 0.0)
        values[f"{name}_0p1"] = signal_at(sim, name, 0.1) if sim.t[-1] >= 0.1 else None
    values["u1_0"] = signal_at(sim, "u1", 0.0)
    values["u2_0"] = signal_at(sim, "u2", 0.0)
    for name in ("x_e", "y_e", "phi_e"):
        when, extreme = signed_extreme(sim, name)
        values[f"max_abs_{name}"] = abs(extreme)
        values[f"extreme_{name}"] = extreme
        values[f"extreme_{name}_time"] = when
        values[f"final_abs_{name}"] = abs(float(getattr(sim, name)[-1]))
    values["tau_R_peak_time"], values["tau_R_peak"] = signed_extreme(sim, "tau_R", t_max=PEAK_WINDOW,
                                                                     sign=1)
    values["settle_time"] = settle_time(sim)
    values["settle_time_1cm"] = settle_time(sim, 0.01, 0.01)
    values["settle_time_5mm"] = settle_time(sim, 0.005, 0.005)
    return {key: {"value": values[key], "unit": unit, "definition": definition,
                  "paper_value": paper_value(key)}
            for key, (unit, definition) in KEY_DEFINITIONS.items()}


#: Definitions and units of floquet_key_numbers(), published beside key_numbers() (derivations/07).
FLOQUET_DEFINITIONS = {
    "floquet_spectral_radius": ("1", "largest modulus of the Floquet multipliers (the eigenvalues "
                                     "of the monodromy matrix over one period, 2 pi s) of the "
                                     "closed loop linearised at e = 0, for Sec. V's reference"),
    "floquet_slowest_exponent": ("1/s", "log(floquet_spectral_radius) / (2 pi s), the slowest "
                                        "Floquet exponent of the linearised loop"),
}


def floquet_key_numbers(params=TABLE_I):
    """The Floquet numbers of Sec. V's reference, in the form of key_numbers(): the monodromy
    matrix of the loop linearised at e = 0, from its variational equation (ddmr.stability)."""
    floquet = monodromy(params)
    values = {"floquet_spectral_radius": floquet.spectral_radius,
              "floquet_slowest_exponent": floquet.slowest_exponent}
    return {key: {"value": values[key], "unit": unit, "definition": definition, "paper_value": None}
            for key, (unit, definition) in FLOQUET_DEFINITIONS.items()}


#: What |e| means in the stability numbers: the error eps of derivations/07 in SI units.
_NORM = ("|e| = sqrt(x_e^2 + y_e^2 + phi_e^2 + e4^2 + e5^2), in m, rad, m/s and rad/s added with "
         "unit weights (erratum E28)")
_REFERENCE = "Sec. V's reference (v_r = 2, omega_r = 2 + sin t in [1, 3], v_r' = 0)"

#: Definitions and units of stability_key_numbers(): derivations/07's strict Lyapunov function
#: W = |e|^2/2 + mu v_r y_e phi_e and the region it proves, published beside key_numbers().
STABILITY_DEFINITIONS = {
    "stability_mu_star": ("s/m", f"mu*, the weight of the cross term mu v_r y_e phi_e of W that "
                                 f"derivations/07's bound gives for {_REFERENCE}"),
    "stability_c": ("1/s", "c: e^T Q(t) e >= c |e|^2 at mu = mu* for all t (proved), where "
                           "W' = -e^T Q e along the loop linearised at e = 0"),
    "stability_rate_bound": ("1/s", "2c/3: |e(t)| <= sqrt(3) |e(t0)| exp(-rate (t - t0)) along "
                                    "the linearised loop (proved)"),
    "stability_radius_proved": ("1", f"r of derivations/07's general bound, for every reference "
                                     f"within the bounds of {_REFERENCE}: W' <= -(c/2) |e|^2 along "
                                     f"the closed loop wherever |e| <= r, so that {{W <= r^2/4}} is "
                                     f"forward invariant and exponentially attracting (proved); "
                                     f"{_NORM}"),
    "stability_radius_certified": ("1", "the largest multiple of 0.01 on which interval "
                                        "arithmetic proves W' <= -(c/2) |e|^2, for every "
                                        "reference of speed |v_r| = 2 with omega_r in [1, 3] "
                                        "(proved); |e| as in stability_radius_proved"),
    "stability_radius_measured": ("1", f"the smallest |e| found where W' <= -(c/2) |e|^2 fails, "
                                       f"for {_REFERENCE} (measured: a search over 2000 "
                                       f"directions, refined)"),
    "stability_radius_ratio": ("1", "stability_radius_certified / stability_radius_measured"),
}
#: Significant figures of the stability numbers: closed forms in floating point at
#: KEY_NUMBER_DIGITS; the certified radius is a multiple of 0.01; the measured one agrees to
#: 1e-4 between searches (tests/test_stability.py), so 3 figures.
STABILITY_DIGITS = {"stability_mu_star": 6, "stability_c": 6, "stability_rate_bound": 6,
                    "stability_radius_proved": 6, "stability_radius_certified": 3,
                    "stability_radius_measured": 3, "stability_radius_ratio": 3}


@functools.lru_cache(maxsize=None)
def _stability_values(params):
    proved = certificate(params=params)
    certified, measured = certified_radius(params=params), measured_radius(params=params).radius
    return (proved.mu, proved.c, proved.rate, proved.radius, certified, measured,
            certified / measured)


def stability_key_numbers(params=TABLE_I):
    """The stability numbers of Sec. V's reference (ddmr.region's certificate,
    certified_radius and measured_radius), in the form of key_numbers(); computed once per
    parameters in a process (the measurement takes a second or two)."""
    values = dict(zip(STABILITY_DEFINITIONS, _stability_values(params)))
    return {key: {"value": values[key], "unit": unit, "definition": definition, "paper_value": None}
            for key, (unit, definition) in STABILITY_DEFINITIONS.items()}


#: Significant figures of the key numbers as published in figures/key_numbers.json (each digit
#: survives a 100-fold tightening of the tolerances and a second integrator: reproduce/04).
KEY_NUMBER_DIGITS = 6


def rounded_key_numbers(numbers_, digits=KEY_NUMBER_DIGITS):
    """key_numbers() with values and paper values rounded by round_significant()."""
    return {key: {**entry, "value": round_significant(entry["value"], digits),
                  "paper_value": round_significant(entry["paper_value"], digits)}
            for key, entry in numbers_.items()}


#: Significant figures of the Floquet numbers in figures/key_numbers.json: derivations/07 finds
#: the two largest multipliers the same to 1e-6 at tighter tolerances and from another start of
#: the period, and the nonlinear flow's differences agree to 1e-5; four figures keep a margin.
FLOQUET_DIGITS = 4


def published_key_numbers(sim):
    """What figures/key_numbers.json holds: the key numbers and the Floquet numbers, rounded.

    Parameters
    ----------
    sim : ddmr.simulation.Simulation
        The run (the main scenario for figures/key_numbers.json); the Floquet numbers are those
        of its parameters.

    Returns
    -------
    dict
        key_numbers(sim) at KEY_NUMBER_DIGITS significant figures, floquet_key_numbers() at
        FLOQUET_DIGITS, then stability_key_numbers() at STABILITY_DIGITS, in the form of
        key_numbers() (rounded by ddmr.formatting.round_significant).

    Examples
    --------
    >>> from ddmr.simulation import simulate
    >>> published = published_key_numbers(simulate(t_final=0.5))
    >>> published["tau_L_0"]["value"], published["floquet_spectral_radius"]["value"]
    (6.72609, 2.152e-05)
    >>> [published[k]["value"] for k in ("stability_radius_certified", "stability_radius_measured")]
    [2.03, 3.06]
    """
    stability = {key: rounded_key_numbers({key: entry}, STABILITY_DIGITS[key])[key]
                 for key, entry in stability_key_numbers(sim.params).items()}
    return (rounded_key_numbers(key_numbers(sim))
            | rounded_key_numbers(floquet_key_numbers(sim.params), FLOQUET_DIGITS) | stability)


def write_numbers(numbers, path):
    """Write {key: {"value", "unit", "definition"}} as JSON (sorted keys, indent 2), atomically
    (ddmr.files.write_text).

    Parameters
    ----------
    numbers : dict
        The numbers, each with exactly its value, unit and definition.
    path : str or pathlib.Path
        The file.

    Returns
    -------
    pathlib.Path
        path.

    Raises
    ------
    ValueError
        Naming the key, if an entry is not such a dict.
    """
    for key, entry in numbers.items():
        if not isinstance(entry, dict) or set(entry) != {"value", "unit", "definition"}:
            raise ValueError(f"numbers[{key!r}] must be a dict with exactly value, unit and "
                             f"definition, got {entry!r}")
    return write_text(path, json.dumps(numbers, sort_keys=True, indent=2) + "\n")


def extrapolated(values):
    """First-order Richardson extrapolation of a quantity measured at resolutions h, h/2, h/4,
    ...: 2 q(h/2) - q(h) for each consecutive pair (one fewer than values).

    Examples
    --------
    >>> extrapolated([1.5, 1.25, 1.125])   # q(h) = 1 + h
    [1.0, 1.0]
    """
    values = [float(v) for v in values]
    if len(values) < 2:
        raise ValueError(f"values must hold a quantity at two or more resolutions, got {values!r}")
    return [2 * fine - coarse for coarse, fine in zip(values, values[1:])]
