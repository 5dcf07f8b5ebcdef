"""Verdicts a roboticist acts on, each computed from a run and its reference, with the number
behind it and the page that justifies it (a Verdict).

torque_verdict(peaks, limit, saturated)   the peak torques against a torque limit, and the same
                                          run with the torques clipped at it (saturated_run)
friction_need(sim), friction_verdict      the floor friction that keeps both wheels rolling
                                          (erratum E48's computation), against a given mu
settling_verdict(numbers, t_final)        when the run settles, its largest errors
hypotheses(reference, t_final)            (A1) and (A2) of derivations/07: met, broken or
                                          undecided
stability_verdicts(...)                   the theorem's conclusions for this run, the Floquet
                                          numbers, the region of attraction, the constant turn
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import sympy as sp

from .batch import FixedStep, Torques, simulate_batch
from .expressions import bounds, not_finite
from .metrics import settle_time
from .mjcf import GRAVITY, traction_limit
from .numeric import numeric_model
from .symbols import t

__all__ = ["STABILITY_PAGE", "TORQUE_PAGE", "FRICTION_PAGE", "SETTLING_PAGE", "Verdict",
           "SaturatedRun", "saturated_run", "torque_verdict", "LOAD_ASSUMPTION", "FrictionNeed",
           "friction_need", "friction_verdict", "settling_verdict", "Hypotheses", "hypotheses",
           "stability_verdicts"]

#: The pages (and sections) whose results the verdicts apply.
STABILITY_PAGE = "derivations/07_stability_proof.ipynb"
TORQUE_PAGE = "extensions/03_actuator_limits.ipynb"
FRICTION_PAGE = "reproduce/02_quoted_numbers.ipynb"
SETTLING_PAGE = "reproduce/02_quoted_numbers.ipynb"


@dataclasses.dataclass(frozen=True)
class Verdict:
    """One verdict of a report.

    Attributes
    ----------
    topic : str
        What it is about ("Torques", "Friction", ...).
    verdict : str
        The verdict in a few words ("within the limit", "met", ...).
    numbers : str
        The numbers behind it, with units.
    why : str
        How it follows, in a sentence or two.
    page, section : str
        The page of the repository that justifies it, and the section there.
    """

    topic: str
    verdict: str
    numbers: str
    why: str
    page: str
    section: str


def _g(value, digits=4):
    """A number as the report prints it: `digits` significant figures, no -0."""
    return f"{value + 0.0:.{digits}g}"


# --- torques -------------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class SaturatedRun:
    """The run again with each torque clipped to [-limit, limit] (ddmr.batch, one run).

    Attributes
    ----------
    limit : float
        The limit (N m).
    settle_time : float or None
        When it settles (ddmr.metrics.settle_time, on the batch's output grid); None if it has
        not by the end, or diverged.
    max_position_error : float
        The largest sqrt(x_e^2 + y_e^2) over the run (m).
    diverged : bool
        Whether the run blew up.
    """

    limit: float
    settle_time: float | None
    max_position_error: float
    diverged: bool


#: The saturated run's integrator: ddmr.batch's fixed step, finer than its default, since the
#: clipped torques are not smooth where they meet the limit; compiled (5000 steps of one run: 0.2 s
#: against 4.7 s on the NumPy path, the same numbers to 1e-15), or the NumPy path where Numba is
#: not installed (BatchResult.settings["fallback"] says so).
SATURATED_SOLVER = FixedStep(step=0.002, output_step=0.002, engine="compiled")


def saturated_run(params, reference, t_final, start, limit):
    """The same run with the torques clipped at `limit` (N m): a SaturatedRun.

    Examples
    --------
    >>> from ddmr.scenario import Start, paper_reference
    >>> from ddmr.parameters import TABLE_I
    >>> clipped = saturated_run(TABLE_I, paper_reference, 10.0, Start(), 1.08)
    >>> round(clipped.settle_time, 2), round(clipped.max_position_error, 3)   # erratum E48
    (1.78, 0.445)
    """
    batch = simulate_batch(params, reference=reference, t_final=t_final, start=start,
                           torques=Torques(limit=limit), record=("x_e", "y_e", "phi_e"),
                           solver=SATURATED_SOLVER)
    settled = float(settle_time(batch)[0])
    diverged = bool(batch.diverged[0])
    return SaturatedRun(float(limit), None if diverged or math.isnan(settled) else settled,
                        float(np.nanmax(batch.position_error()[0])), diverged)


def torque_verdict(peaks, limit=None, saturated=None):
    """The peak torques, and whether the unsaturated law exceeds a torque limit.

    Parameters
    ----------
    peaks : dict
        {"tau_R": (time, value), "tau_L": (time, value)}: where abs(tau) of each wheel is largest
        over the whole run (s, N m).
    limit : float, optional
        The wheels' torque limit (N m).
    saturated : SaturatedRun, optional
        The run with the torques clipped at the limit (when the law exceeds it).

    Returns
    -------
    Verdict

    Examples
    --------
    >>> peaks = {"tau_R": (0.1, 2.117), "tau_L": (0.0, 6.726)}
    >>> torque_verdict(peaks, 8.0).verdict, torque_verdict(peaks, 6.0).verdict
    ('within the limit', 'exceeds the limit')
    """
    (name, (when, value)) = max(peaks.items(), key=lambda item: abs(item[1][1]))
    numbers = "; ".join(f"peak |{wheel}| = {_g(abs(v))} N m at t = {_g(w)} s"
                        for wheel, (w, v) in peaks.items())
    section = "The paper's torques against the limit"
    if limit is None:
        return Verdict("Torques", "no limit given", numbers,
                       f"The largest torque the law (11) asks is {_g(abs(value))} N m ({name}, at "
                       f"t = {_g(when)} s); give [start] torque_limit to judge it.",
                       TORQUE_PAGE, section)
    numbers += f"; torque_limit = {_g(limit)} N m"
    if abs(value) <= limit:
        return Verdict("Torques", "within the limit", numbers,
                       f"The law never asks more than {_g(abs(value))} N m, within the limit: "
                       f"the run is what the wheels can do.", TORQUE_PAGE, section)
    why = (f"The law asks {_g(abs(value))} N m of {name} at t = {_g(when)} s, more than the "
           f"limit {_g(limit)} N m.")
    if saturated is not None:
        numbers += (f"; clipped at the limit: settles at {_g(saturated.settle_time)} s"
                    if saturated.settle_time is not None else "; clipped at the limit: "
                    + ("diverges" if saturated.diverged else "does not settle"))
        numbers += f", largest position error {_g(saturated.max_position_error)} m"
        why += (" With the torques clipped at it the loop still settles (the clipped law is not "
                "the law (27) the proof is about)." if saturated.settle_time is not None else
                " With the torques clipped at it the loop does not settle by the end of the run.")
    return Verdict("Torques", "exceeds the limit", numbers, why, TORQUE_PAGE, section)


# --- friction ------------------------------------------------------------------------------------

#: How the friction need is computed, stated in the report: the planar model gives no normal
#: loads, so their sharing is an assumption (the same as ddmr.mjcf.traction_limit's).
LOAD_ASSUMPTION = ("the planar model gives no normal loads, so the weight m g is taken to rest "
                   "on the two driving wheels, half on each (a caster that carries part of it "
                   "makes the need larger), and the sideways force lambda_1 to be shared "
                   "equally; a wheel rolls while the floor's force on it, "
                   "sqrt(lambda_wheel^2 + (lambda_1/2)^2), is at most mu m g / 2")


@dataclasses.dataclass(frozen=True)
class FrictionNeed:
    """The floor friction a run needs to keep both wheels rolling (erratum E48's computation).

    Attributes
    ----------
    mu : numpy.ndarray
        The coefficient needed at each output time, under LOAD_ASSUMPTION.
    t : numpy.ndarray
        The output times (s).
    largest, when : float
        The largest need over the run and its time.
    bound : float
        The least any sharing of the weight could need: the largest forward force on one wheel
        over m g (all the weight on that wheel, no sideways force counted; E48's 2.119).
    """

    mu: np.ndarray
    t: np.ndarray
    largest: float
    when: float
    bound: float


def friction_need(sim):
    """The friction coefficient a run needs, from the model's own constraint forces.

    The Lagrange multipliers lambda of (7)-(9) (ddmr.dynamics.multipliers, through
    ddmr.numeric) along the run are the forces the floor must give: lambda_1 sideways (both
    wheels together), lambda_2 and lambda_3 forward on the right and the left wheel.

    Examples
    --------
    >>> from ddmr.simulation import simulate
    >>> need = friction_need(simulate(t_final=0.5))
    >>> round(need.bound, 3), round(need.when, 3)     # erratum E48: mu >= 2.119 at t = 0
    (2.119, 0.0)
    """
    params = sim.params
    lateral, right, left = numeric_model(params, backend="numpy").multipliers(
        sim.phi, sim.v, sim.omega, sim.tau_R, sim.tau_L)
    load = params.m * GRAVITY / 2
    need = np.maximum(np.hypot(right, lateral / 2), np.hypot(left, lateral / 2)) / load
    i = int(np.argmax(need))
    bound = float(np.max(np.maximum(np.abs(right), np.abs(left)))) / (params.m * GRAVITY)
    return FrictionNeed(need, sim.t, float(need[i]), float(sim.t[i]), bound)


def friction_verdict(need, mu=None, params=None):
    """Whether the floor's friction coefficient mu keeps both wheels rolling over the run.

    Examples
    --------
    >>> need = FrictionNeed(np.array([4.2, 0.5]), np.array([0.0, 1.0]), 4.2, 0.0, 2.1)
    >>> friction_verdict(need, 5.0).verdict, friction_verdict(need, 4.0).verdict
    ('keeps rolling', 'slips')
    """
    numbers = (f"mu needed = {_g(need.largest)} (at t = {_g(need.when)} s); no sharing of the "
               f"weight needs less than {_g(need.bound)}")
    section = "10. Erratum E48: what the start asks of the floor"
    why = f"Assumption: {LOAD_ASSUMPTION}."
    if mu is None:
        return Verdict("Friction", "no mu given", numbers,
                       f"Give [start] mu to judge the floor. {why}", FRICTION_PAGE, section)
    numbers += f"; mu = {_g(mu)}"
    if params is not None:
        numbers += f" (the torque friction can pass per wheel: {_g(traction_limit(params, mu))} N m)"
    if mu >= need.largest:
        return Verdict("Friction", "keeps rolling", numbers,
                       f"mu = {_g(mu)} is at least the need at every output time. {why}",
                       FRICTION_PAGE, section)
    first = float(need.t[np.flatnonzero(need.mu > mu)[0]])
    return Verdict("Friction", "slips", numbers,
                   f"The wheels need more than mu = {_g(mu)} from t = {_g(first)} s: the model's "
                   f"no-slip constraint asks forces the floor cannot give, so the run is not "
                   f"what the robot would do there. {why}", FRICTION_PAGE, section)


# --- settling ------------------------------------------------------------------------------------

def settling_verdict(numbers, t_final):
    """When the run settles (the key numbers' band: 2 cm, 0.02 rad) and its largest errors.

    Parameters
    ----------
    numbers : dict
        key_numbers() of the run (ddmr.summary), values unrounded.
    t_final : float
        The run's end (s).

    Examples
    --------
    >>> numbers = {"settle_time": {"value": 1.616}, "max_abs_x_e": {"value": 0.098},
    ...            "max_abs_y_e": {"value": 0.278}, "max_abs_phi_e": {"value": 1.0}}
    >>> settling_verdict(numbers, 10.0).verdict
    'settles'
    """
    value = {key: entry["value"] for key, entry in numbers.items()}
    largest = (f"largest |x_e| = {_g(value['max_abs_x_e'])} m, |y_e| = "
               f"{_g(value['max_abs_y_e'])} m, |phi_e| = {_g(value['max_abs_phi_e'])} rad")
    section = "6. Erratum E40: two convergence times and no criterion"
    if value["settle_time"] is None:
        return Verdict("Settling", "does not settle", f"not settled by t_final = {_g(t_final)} s; "
                       + largest, "The errors are still outside the band (2 cm, 0.02 rad) at the "
                       "end of the run: a longer t_final may settle.", SETTLING_PAGE, section)
    return Verdict("Settling", "settles", f"settle_time = {_g(value['settle_time'])} s; " + largest,
                   "After settle_time the position error stays below 2 cm and the heading error "
                   "below 0.02 rad to the end of the run.", SETTLING_PAGE, section)


@dataclasses.dataclass(frozen=True)
class Hypotheses:
    """(A1) and (A2) of derivations/07 for one reference, each "met", "broken" or "undecided".

    Attributes
    ----------
    a1, a2 : str
        The verdicts.
    why_a1, why_a2 : str
        What decided each, in a sentence.
    over : str
        Where the reference was examined: "one period [0, T]" or "[0, t_final]".
    v_r_max, v_min, omega_r_max, v_r_dot_max : float or None
        The bounds (A1) and (A2) name (m/s, m/s, rad/s, m/s^2), certified by interval
        arithmetic over `over` (ddmr.expressions.bounds): None where they do not exist (v_min
        when (A2) is not met).
    """

    a1: str
    a2: str
    why_a1: str
    why_a2: str
    over: str
    v_r_max: float | None
    v_min: float | None
    omega_r_max: float | None
    v_r_dot_max: float | None

    @property
    def both_met(self):
        return self.a1 == self.a2 == "met"


def _size(low_high):
    low, high = low_high
    return max(abs(low), abs(high))


def _zero_of(expression, end):
    """A time in [0, end] where expression is 0 or changes sign on a fine grid, or None."""
    grid = np.linspace(0.0, float(end), 20_001)
    values = np.broadcast_to(sp.lambdify(t, expression, modules="numpy")(grid), grid.shape)
    hits = np.flatnonzero((values[:-1] == 0) | (np.sign(values[:-1]) != np.sign(values[1:])))
    return None if hits.size == 0 else float(grid[hits[0]])


def _unbounded(expression):
    """Whether abs(expression) grows without bound as t -> oo, as SymPy's limit finds."""
    try:
        return sp.limit(sp.Abs(expression), t, sp.oo) == sp.oo
    except (NotImplementedError, ValueError, TypeError):
        return False


def hypotheses(reference, t_final):
    """Whether a reference meets (A1) and (A2) of the theorem of derivations/07.

    (A1): v_r, omega_r continuously differentiable and bounded on [0, oo), v_r' bounded (the
    gains positive: every RobotParameters has them).  (A2): abs(v_r(t)) >= v_min > 0 for all t.

    A periodic reference (a constant one included) is decided over one period, by bounds that
    interval arithmetic certifies; one that is not periodic can break them on [0, t_final] (v_r
    crosses 0) or as t grows (SymPy finds abs(v_r) -> oo), and is otherwise undecided: nothing on
    [0, t_final] says what it does later.

    Parameters
    ----------
    reference : ddmr.expressions.Reference
        The reference.
    t_final : float
        The run's end (s).

    Returns
    -------
    Hypotheses

    Examples
    --------
    >>> from ddmr.expressions import Reference, parse_expression
    >>> paper = hypotheses(Reference.paper(), 10.0)
    >>> paper.a1, paper.a2, paper.v_min, paper.omega_r_max
    ('met', 'met', 2.0, 3.0)
    >>> turn = Reference.from_expressions(parse_expression("0"), parse_expression("2"))
    >>> hypotheses(turn, 10.0).a2
    'broken'
    >>> ramp = Reference.from_expressions(parse_expression("1 + t"), parse_expression("0"))
    >>> hypotheses(ramp, 10.0).a1
    'broken'
    """
    v_r, omega_r = reference.v_r, reference.omega_r
    v_r_dot = sp.diff(v_r, t)
    period = reference.period
    periodic = period is not None
    end = (2 * sp.pi if period == 0 else period) if periodic else sp.Float(t_final)
    over = f"one period [0, {float(end):.6g} s]" if periodic else f"[0, t_final = {t_final:g} s]"
    ranges = {name: bounds(e, 0, end) for name, e in
              (("v_r", v_r), ("omega_r", omega_r), ("v_r_dot", v_r_dot),
               ("omega_r_dot", sp.diff(omega_r, t)))}
    finite = all(math.isfinite(value) for low_high in ranges.values() for value in low_high)
    sizes = {name: _size(low_high) if finite else None for name, low_high in ranges.items()}

    if periodic and finite:
        a1 = ("met", f"v_r, omega_r and their rates are finite over {over}, and periodic, so "
                     f"bounded for all t")
    elif periodic:
        problem = not_finite(v_r, end) or not_finite(omega_r, end)
        a1 = ("broken", f"{problem}, within {over}") if problem else \
            ("undecided", f"interval arithmetic could not bound v_r, omega_r and their rates "
                          f"over {over}")
    else:
        grows = [name for name, e in (("v_r", v_r), ("omega_r", omega_r), ("v_r'", v_r_dot))
                 if _unbounded(e)]
        a1 = ("broken", f"{', '.join(grows)} grows without bound as t grows") if grows else \
            ("undecided", f"the reference is not periodic: it is C^1 and bounded on {over}, "
                          f"which says nothing of later times")

    low, high = ranges["v_r"]
    v_min = low if low > 0 else -high if high < 0 else None
    if v_min is not None:
        a2 = ("met" if periodic else "undecided",
              f"|v_r| >= {v_min:.6g} m/s over {over}" +
              ("" if periodic else ", which says nothing of later times"))
    else:
        zero = _zero_of(v_r, end)
        a2 = ("broken", f"v_r = 0 at t = {zero:.6g} s" if v_r.has(t) else "v_r = 0 throughout") \
            if zero is not None else \
            ("undecided", f"v_r comes within {min(abs(low), abs(high)):.2g} m/s of 0 over {over}")
    return Hypotheses(a1[0], a2[0], a1[1], a2[1], over, sizes["v_r"], v_min, sizes["omega_r"],
                      sizes["v_r_dot"])


# --- stability -----------------------------------------------------------------------------------

def stability_verdicts(hyp, reference, floquet=None, v2_start=None, phi_e_start=None,
                       settle=None):
    """What derivations/07's theorem says of this run: its hypotheses, its conclusions, the
    region of attraction, the Floquet numbers of a periodic reference, the constant turn.

    Parameters
    ----------
    hyp : Hypotheses
        (A1) and (A2) for the reference (hypotheses()).
    reference : ddmr.expressions.Reference
        The reference.
    floquet : ddmr.stability.Floquet, optional
        The monodromy of the linearised loop over the reference's period (periodic only).
    v2_start, phi_e_start : float, optional
        V2 (24) and phi_e (rad) at the start.
    settle : float or None, optional
        The run's settling time (None: not settled).

    Returns
    -------
    list of Verdict

    Examples
    --------
    >>> from ddmr.expressions import Reference, parse_expression
    >>> turn = Reference.from_expressions(parse_expression("0"), parse_expression("2"))
    >>> [v.verdict for v in stability_verdicts(hypotheses(turn, 10.0), turn, settle=3.0)][:3]
    ['met', 'broken', 'converges all the same']
    """
    page = STABILITY_PAGE
    bounds_text = (f"over {hyp.over}: |v_r| <= {_g(hyp.v_r_max)} m/s, |omega_r| <= "
                   f"{_g(hyp.omega_r_max)} rad/s, |v_r'| <= {_g(hyp.v_r_dot_max)} m/s^2"
                   if hyp.v_r_max is not None else f"over {hyp.over}: not bounded")
    out = [Verdict("Stability (A1)", hyp.a1, bounds_text, hyp.why_a1 + ".", page,
                   "Theorem (the page's opening)"),
           Verdict("Stability (A2)", hyp.a2,
                   f"v_min = {_g(hyp.v_min)} m/s" if hyp.v_min is not None else "no v_min > 0",
                   hyp.why_a2 + ".", page, "Theorem (the page's opening)")]
    settled = (f"this run settles at {_g(settle)} s" if settle is not None else
               "this run does not settle by its end")
    constant = not (reference.v_r.has(t) or reference.omega_r.has(t))
    if hyp.both_met:
        out.append(Verdict(
            "Stability: the theorem", "applies", settled,
            "Under (A1) and (A2) the error is exponentially stable, uniformly in the initial "
            "time, near e = 0 (part 3), and every solution from V2 < 2 with |phi_e| < pi tends "
            "to 0 (part 2).", page, "Theorem; 5. Local exponential stability"))
    elif hyp.a2 == "broken" and constant and reference.omega_r != 0:
        out.append(Verdict(
            "Stability: the theorem", "converges all the same", settled,
            f"A constant turn (v_r = {reference.v_r}, omega_r = {reference.omega_r}) breaks (A2), "
            f"but for a constant reference that moves, LaSalle's principle still gives "
            f"convergence from V2 < 2 with |phi_e| < pi: (A2) is sufficient, not necessary.",
            page, "7. Constant references: LaSalle, and |v_r| >= v_min is not necessary"))
    elif hyp.a2 == "broken" and constant:
        out.append(Verdict(
            "Stability: the theorem", "does not converge", settled,
            "The reference is at rest: every pose beside it with the errors x_e = phi_e = 0 is "
            "an equilibrium, since a differential drive is not moved sideways.",
            page, "7. Constant references: LaSalle, and |v_r| >= v_min is not necessary"))
    else:
        out.append(Verdict(
            "Stability: the theorem", "does not apply" if "broken" in (hyp.a1, hyp.a2) else
            "undecided", settled,
            "The theorem's conclusions need (A1) and (A2) for all t; this reference "
            + ("breaks one." if "broken" in (hyp.a1, hyp.a2) else
               "is not periodic, so [0, t_final] cannot show them."),
            page, "Theorem (the page's opening)"))
    if v2_start is not None:
        inside = v2_start < 2 and abs(phi_e_start) < math.pi
        out.append(Verdict(
            "Stability: the start", "inside the region" if inside else "outside the region",
            f"V2(0) = {_g(v2_start)}, |phi_e(0)| = {_g(abs(phi_e_start))} rad",
            ("The start lies in {V2 < 2, |phi_e| < pi}, from which part 2 proves convergence "
             "under (A1) and (A2)." if inside else
             "The start lies outside {V2 < 2, |phi_e| < pi}: the theorem says nothing of it, "
             f"only the run does ({settled})."),
            page, "4.2 The region: phi_e stays inside (-pi, pi) when V2(0) < 2"))
    if floquet is not None:
        stable = floquet.spectral_radius < 1
        out.append(Verdict(
            "Stability: Floquet", "exponentially stable" if stable else "not stable",
            f"spectral radius {_g(floquet.spectral_radius)} over {_g(floquet.period)} s, slowest "
            f"exponent {_g(floquet.slowest_exponent)} 1/s",
            ("All the Floquet multipliers of the loop linearised along this periodic reference "
             "lie inside the unit circle: small errors shrink by the spectral radius each period."
             if stable else "A Floquet multiplier lies on or outside the unit circle: the "
             "linearised loop is not exponentially stable along this reference."),
            page, "6. The Floquet multipliers of the paper's reference"))
    elif reference.period is None:
        out.append(Verdict("Stability: Floquet", "not periodic", "no Floquet numbers",
                           "SymPy finds no common period of v_r and omega_r, so the linearised "
                           "loop has no monodromy matrix to judge it by.", page,
                           "6. The Floquet multipliers of the paper's reference"))
    return out
