"""The comparison with Sec. V: the readings the text leaves open, the verdict rule, the tables.

READINGS           the readings of the text, each one change from the main scenario
run_readings()     run them ({name: Simulation}; the error-view readings share the main run)
reading_values()   the value of every quote (and shape) under one reading
judge()            the verdict of one quote, by the rule VERDICT_RULE states
score_readings()   every reading judged on all the quotes at once: {name: ReadingScore}
matrix_table(), main_table()   the Markdown tables of reproduce/02 and the README

The quotes are typed once in ddmr.paper; the key numbers a reading is judged on are
ddmr.summary's; the runs come from ddmr.simulation.
"""
from __future__ import annotations

import dataclasses
import math
import warnings
import weakref

import numpy as np

from .checks import choice
from .codegen import LoopConfig
from .formatting import format_significant
from .layout import check_reference
from .metrics import PEAK_WINDOW, grid_extreme, settle_time
from .paper import PAPER_QUOTES, QUOTE_TITLES, SHAPES, figure_scale
from .parameters import TABLE_I
from .scenario import POSE0, T_FINAL, Start, paper_reference
from .simulation import Sampling, Solver, simulate, simulate_sampled
from .summary import key_numbers

__all__ = ["ERROR_VIEWS", "MAIN_VIEW", "SIMULINK_DEFAULTS", "READINGS", "NOT_TRIED", "run_readings",
           "TOLERANCE_RANGE", "tolerances_for_time", "settling_curve", "torque_shapes",
           "reading_values", "RELATIVE_TOLERANCE", "PLOT_FRACTION", "MATCHES", "VERDICT_RULE",
           "judge", "ReadingScore", "score_reading", "score_readings", "main_table", "matrix_table"]

# --- the readings ------------------------------------------------------------------------------

#: Frames and signs in which the tracking error can be plotted (E41): name -> function of a
#: Simulation giving (error in x, in y, in phi) arrays.  The first is (14)'s own.
ERROR_VIEWS = {
    "robot frame, q_r - q": lambda s: (s.x_e, s.y_e, s.phi_e),
    "robot frame, q - q_r": lambda s: (-s.x_e, -s.y_e, -s.phi_e),
    "global frame, q_r - q": lambda s: (s.x_r - s.x, s.y_r - s.y, s.phi_r - s.phi),
    "global frame, q - q_r": lambda s: (s.x - s.x_r, s.y - s.y_r, s.phi - s.phi_r),
}
#: The view of (14) itself: the robot frame, q_r - q.
MAIN_VIEW = "robot frame, q_r - q"

#: Simulink's defaults for a continuous model (R2016b and later): the variable-step ode45
#: (Dormand-Prince 5(4), the pair of solve_ivp's RK45), relative tolerance 1e-3, absolute
#: tolerance "auto" (1e-6 to start), maximum step (t_stop - t_start) / 50, and the output at the
#: solver's steps (refine factor 1).  MathWorks documents them under "Max step size" and
#: "Relative tolerance"; scipy's RK45 controls its step somewhat differently from ode45.
SIMULINK_DEFAULTS = dict(method="RK45", rtol=1e-3, atol=1e-6, max_step=T_FINAL / 50, t_eval="steps")
_SIMULINK = {"solver": Solver(**{k: v for k, v in SIMULINK_DEFAULTS.items() if k != "t_eval"}),
             "t_eval": SIMULINK_DEFAULTS["t_eval"]}
#: The start of the reading "reference_velocity": the robot at the reference's velocity at t = 0.
_AT_REFERENCE_VELOCITY = "reference velocity"

#: The readings of Sec. V, each one change from the main scenario: "run" says how to run it
#: ("simulate" or "sampled", with the keyword arguments "kwargs"; a start of "reference velocity"
#: is the paper's with (v, omega)(0) = (v_r(0), omega_r(0))), "view" which ERROR_VIEWS the errors
#: are read in, "label" what it is, "text" why the text allows it (with the erratum).
READINGS = {
    "main": dict(run="simulate", kwargs={}, label="main scenario",
                 text="phi_r(0) = -1 (2t - cos t), robot at rest at [0, 0, 0], (14) and (27) "
                      "corrected, point C (E44)"),
    "equal_headings": dict(run="simulate", kwargs={"start": Start(reference_pose=POSE0)},
                           label="reference starts on the robot",
                           text="both poses at [0, 0, 0], phi_r(0) = 0 (E39, E44)"),
    "reference_velocity": dict(run="simulate", kwargs={"start": _AT_REFERENCE_VELOCITY},
                               label="robot starts at the reference velocity",
                               text="(v, omega)(0) = (v_r, omega_r)(0); Sec. V gives no initial "
                                    "velocity (E39)"),
    "printed_14": dict(run="simulate", kwargs={"loop": LoopConfig(error_pose="printed")},
                       label="printed (14)",
                       text="the error pose with (14)'s matrix as printed (E22)"),
    "printed_27": dict(run="simulate", kwargs={"loop": LoopConfig(law="printed")},
                       label="printed (27)",
                       text="u1 with v_r where v_r' belongs, as printed twice (E33)"),
    "point_A": dict(run="simulate", kwargs={"loop": LoopConfig(plant_point="A")},
                    label="point-A kinematics",
                    text="the plant moves the paper's point A by (6) (E24)"),
    "robot_q_minus_q_r": dict(run="main", view="robot frame, q - q_r", label="robot frame, $q - q_r$",
                              text="Fig. 9 plots q - q_r in the robot frame (E41)"),
    "global_q_r_minus_q": dict(run="main", view="global frame, q_r - q", label="global frame, $q_r - q$",
                               text="Fig. 9 plots q_r - q in the global frame (E41)"),
    "global_q_minus_q_r": dict(run="main", view="global frame, q - q_r",
                               label="global frame, $q - q_r$",
                               text="Fig. 9 plots q - q_r in the global frame (E41)"),
    "sampled_1e-3": dict(run="sampled", kwargs={"sampling": Sampling(step=1e-3, derivative="exact")},
                         label="sampled law, 1 ms",
                         text="the law at a 1 ms sample step, torques held (E38)"),
    "fd_1e-3": dict(run="sampled", kwargs={"sampling": Sampling(step=1e-3, derivative="backward")},
                    label="finite difference, 1 ms",
                    text="q_e' by a backward difference at 1 ms, Sec. V's 'finite difference' (E38)"),
    "fd_1e-2": dict(run="sampled", kwargs={"sampling": Sampling(step=1e-2, derivative="backward")},
                    label="finite difference, 10 ms",
                    text="q_e' by a backward difference at 10 ms (E38)"),
    "simulink_defaults": dict(run="simulate", kwargs=_SIMULINK, label="Simulink's solver defaults",
                              text="ode45-like RK45, rtol 1e-3, max step 0.2 s, output at the "
                                   "solver's steps (Sec. V used Simulink, settings not given)"),
}

#: Readings the text allows that are not run, and why (the list a "not reproduced" must carry).
NOT_TRIED = (
    "combinations of two or more readings (each reading changes one thing from the main scenario)",
    "other reference headings phi_r(0) between -1 and 0, or other constants of integration: "
    "nothing in the text singles one out besides 0 (tried) and none (the main scenario)",
    "Simulink's own ode45 (step control and error norm differ from scipy's RK45) and its "
    "other solvers",
    "the finite difference applied to v_e itself: (26) contains no v_e', so there is nothing to "
    "apply it to (E38)",
    "a finite difference whose first value is not 0 (a forward difference, or one primed with the "
    "exact rate); the latter is the sampled reading with the exact q_e' at the first sample",
    "torque or velocity limits (|v| <= V_max, |omega| <= W_max below (6)): no values are given (E6)",
    "a robot or controller with parameters other than Table I's",
)


def run_readings(names=None, params=TABLE_I, reference=paper_reference, t_final=T_FINAL):
    """{name: Simulation} for the readings `names` (default all); view readings share "main"."""
    names = list(READINGS) if names is None else list(names)
    for name in names:
        choice("reading", name, tuple(READINGS))
    runs = {}
    for name in ["main"] + [n for n in names if n != "main"]:
        spec = READINGS[name]
        if spec["run"] == "main":
            runs[name] = runs["main"]
            continue
        kwargs = dict(spec.get("kwargs", {}))
        if kwargs.get("start") == _AT_REFERENCE_VELOCITY:
            at = check_reference(reference, 0.0)
            kwargs["start"] = Start(velocity=(at.v_r, at.omega_r))
        run = simulate if spec["run"] == "simulate" else simulate_sampled
        runs[name] = run(params, reference, t_final, **kwargs)
    return {name: runs[name] for name in names}


# --- the values of one reading -----------------------------------------------------------------

#: Settling tolerances a reader of the figures could have meant (m for the position error and
#: rad for the heading, the same number for both): from 1 mm, a hundredth of the smallest error
#: Sec. V quotes (0.097 m) and below what a printed figure resolves, to 5 cm, about half of it,
#: an error still plainly visible on Fig. 9.  A quoted time is "consistent" if one of them gives it.
TOLERANCE_RANGE = (1e-3, 5e-2)


#: Settling times found so far, per run and tolerance: the verdicts bisect on the tolerance for
#: every quote of a run, from the same ends, and half of their settle_time calls (each a root
#: search over the dense output) repeated an earlier one.
_SETTLED = weakref.WeakKeyDictionary()


def _settle(sim, tol):
    known = _SETTLED.setdefault(sim, {})
    if tol not in known:
        time = settle_time(sim, tol, tol)
        known[tol] = math.inf if time is None else time
    return known[tol]


def tolerances_for_time(sim, time, within):
    """(smallest, largest) tolerance whose settling time lies in [time (1 - within), time
    (1 + within)], searched over [1e-4, 1]; None if none does.

    The settling time does not increase as the tolerance grows (a wider band is entered no
    later), so the tolerances that give a time in an interval form an interval, found by
    bisection on log(tolerance) (40 halvings: to a part in 1e4 of the tolerance).
    """
    lo_time, hi_time = time * (1 - within), time * (1 + within)

    def boundary(inside):  # the smallest tolerance for which inside(settle) holds
        a, b = math.log(1e-4), math.log(1.0)
        if not inside(_settle(sim, math.exp(b))):
            return None
        if inside(_settle(sim, math.exp(a))):
            return math.exp(a)
        for _ in range(40):
            mid = (a + b) / 2
            a, b = (a, mid) if inside(_settle(sim, math.exp(mid))) else (mid, b)
        return math.exp(b)

    smallest = boundary(lambda s: s <= hi_time)
    too_early = boundary(lambda s: s < lo_time)   # from here on the run settles too early
    if smallest is None:
        return None
    largest = 1.0 if too_early is None else too_early
    return (smallest, largest) if smallest < largest else None


def settling_curve(sim, tolerances):
    """The settling time (s) at each tolerance (m and rad alike); nan where the run does not settle."""
    times = np.array([_settle(sim, tol) for tol in tolerances])
    return np.where(np.isinf(times), np.nan, times)


def torque_shapes(sim):
    """The two shapes of SHAPES under one run: {name: (holds, detail)}.

    Right torque: its largest value over the first PEAK_WINDOW seconds comes within 5 % of the
    printed 0.1 s, it rises all the way there from t = 0, and it is lower again at the window's
    end.  Left torque: its largest value over the run is at t = 0 and it has lost more than half of
    it by 0.1 s, falling all the way.  (The checks use the run's grid.)
    """
    shape = SHAPES["tau_R_rises_to_peak"]
    early = sim.t <= PEAK_WINDOW
    t, tau_R = sim.t[early], sim.tau_R[early]
    i = int(np.argmax(tau_R))
    rising = bool(np.all(np.diff(tau_R[: i + 1]) >= 0)) and i > 0
    at_time = abs(t[i] - shape["peak_time"]) <= RELATIVE_TOLERANCE * shape["peak_time"]
    right = (rising and at_time and tau_R[-1] < tau_R[i],
             f"peak {format_significant(tau_R[i])} N m at {format_significant(t[i])} s"
             + ("" if rising else "; does not rise from t = 0"))
    first = sim.t <= 0.1
    tau_L = sim.tau_L
    falls = bool(np.all(np.diff(tau_L[first]) <= 0)) and np.argmax(tau_L) == 0
    half = tau_L[first][-1] <= tau_L[0] / 2
    left = (falls and half, f"{format_significant(tau_L[0])} N m at 0, "
                            f"{format_significant(tau_L[first][-1])} N m at 0.1 s")
    return {"tau_R_rises_to_peak": right, "tau_L_falls_from_start": left}


def reading_values(sim, view=MAIN_VIEW):
    """{quote: value} for one run, the errors read in `view`; time quotes get the settling time
    at the key numbers' 2 cm / 0.02 rad (their verdict uses tolerances_for_time)."""
    with warnings.catch_warnings():   # the Simulink-defaults reading is loose on purpose
        warnings.filterwarnings("ignore", "key numbers of a run with rtol", UserWarning)
        numbers = {k: e["value"] for k, e in key_numbers(sim).items()}
    if view != MAIN_VIEW:
        for name, values in zip(("x_e", "y_e", "phi_e"), ERROR_VIEWS[view](sim)):
            numbers[f"extreme_{name}"] = grid_extreme(sim.t, values)[1]
    return {quote: numbers[q["key"]] for quote, q in PAPER_QUOTES.items()}


# --- the verdict rule --------------------------------------------------------------------------

#: One relative tolerance for every number Sec. V prints: wider than the printed digits, because
#: the authors' solver settings are unknown (with Simulink's defaults the largest x error moves
#: by 4 % against a tight run: reproduce/03_readings.ipynb).
RELATIVE_TOLERANCE = 0.05
#: A level read off a figure (the torque "from 0") is judged against the figure's scale instead.
PLOT_FRACTION = 0.05
#: Verdicts that count as a match in a reading's score.
MATCHES = ("reproduced", "consistent", "holds")

#: The verdict rule in words, as reproduce/02 prints it.
VERDICT_RULE = (
    f"a number Sec. V prints is reproduced if ours is within {RELATIVE_TOLERANCE:.0%} of it and of "
    f"the same sign (a size printed without a sign, the orientation error, is compared in size); "
    f"'sign differs' if only the size agrees; a level read off a figure (the right torque 'from "
    f"0') is reproduced within {PLOT_FRACTION:.0%} of that figure's scale (the largest level Sec. V "
    f"quotes on it: {figure_scale(8):g} N m on Fig. 8); a convergence time is consistent if a "
    f"settling tolerance between {TOLERANCE_RANGE[0] * 1e3:g} mm and {TOLERANCE_RANGE[1] * 1e2:g} cm "
    f"(m and rad alike) gives a time within {RELATIVE_TOLERANCE:.0%} of it; a shape holds as "
    f"ddmr.reproduction.torque_shapes states it; anything else is not reproduced.")


def judge(quote_name, value, sim=None):
    """(verdict, reason) for one quote and our value; time quotes need the run `sim`."""
    quote = PAPER_QUOTES[quote_name]
    paper = quote["value"]
    if quote["read"] == "time":
        if sim is None:
            raise ValueError(f"judging {quote_name!r} (a convergence time) needs the run")
        span = tolerances_for_time(sim, paper, RELATIVE_TOLERANCE)
        low, high = TOLERANCE_RANGE
        if span is None:
            return "not reproduced", "no tolerance gives this time (the run does not settle there)"
        text = (f"a tolerance of {format_significant(span[0] * 1e3, 2)} to "
                f"{format_significant(span[1] * 1e3, 2)} mm (and mrad) gives it")
        if span[1] < low or span[0] > high:
            return "not reproduced", text + " (outside the range a reader could mean)"
        return "consistent", text
    if value is None:
        return "not reproduced", "no value"
    if quote["read"] == "plot":
        allowed = PLOT_FRACTION * figure_scale(quote["figure"])
        verdict = "reproduced" if abs(value - paper) <= allowed else "not reproduced"
        return verdict, (f"off by {format_significant(abs(value - paper), 2)} {quote['unit']}; "
                         f"allowed {format_significant(allowed, 2)} (5 % of Fig. {quote['figure']}'s scale)")
    ours = value if quote["signed"] else abs(value)
    rel = abs(ours - paper) / abs(paper)
    size_rel = abs(abs(ours) - abs(paper)) / abs(paper)
    if rel <= RELATIVE_TOLERANCE:
        return "reproduced", f"within {_percent(rel)}" + ("" if quote["signed"] else " in size")
    if ours * paper < 0 and size_rel <= RELATIVE_TOLERANCE:
        return "sign differs", f"opposite sign; sizes within {_percent(size_rel)}"
    side = "larger" if abs(ours) > abs(paper) else "smaller"
    return "not reproduced", (("opposite sign; " if ours * paper < 0 else "")
                              + f"{side} by {_percent(size_rel)} in size")


def _percent(fraction):
    return f"{format_significant(100 * fraction, 2)} %"


@dataclasses.dataclass(frozen=True)
class ReadingScore:
    """One reading judged on every quote and shape: {row: (value, verdict, reason)}."""

    name: str
    rows: dict

    @property
    def matched(self):
        """How many of the rows' verdicts count as a match (MATCHES)."""
        return sum(verdict in MATCHES for _, verdict, _ in self.rows.values())

    @property
    def total(self):
        """How many rows (quotes) were judged."""
        return len(self.rows)

    def failed(self):
        """The rows this reading does not match, in table order."""
        return [row for row, (_, verdict, _) in self.rows.items() if verdict not in MATCHES]


def score_reading(name, sim):
    """Judge one reading on all the quotes and shapes at once."""
    values = reading_values(sim, READINGS[name].get("view", MAIN_VIEW))
    rows = {quote: (value, *judge(quote, value, sim)) for quote, value in values.items()}
    for shape, (holds, detail) in torque_shapes(sim).items():
        rows[shape] = (None, "holds" if holds else "fails", detail)
    return ReadingScore(name, rows)


def score_readings(runs):
    """{name: ReadingScore} for {name: Simulation}."""
    return {name: score_reading(name, sim) for name, sim in runs.items()}


# --- the tables --------------------------------------------------------------------------------

_MARK = {"reproduced": "yes", "consistent": "yes", "holds": "yes", "sign differs": "sign",
         "not reproduced": "no", "fails": "no"}


def _paper_text(row):
    if row in PAPER_QUOTES:
        quote = PAPER_QUOTES[row]
        return quote["printed"], quote["unit"]
    return "(shape)", ""


def main_table(score):
    """The main scenario against every quote: a Markdown table (values at 4 significant figures)."""
    lines = ["| quoted | unit | paper | ours | verdict | reason |",
             "| --- | --- | ---: | ---: | --- | --- |"]
    for row, (value, verdict, reason) in score.rows.items():
        paper, unit = _paper_text(row)
        shown = "-" if value is None or PAPER_QUOTES.get(row, {}).get("read") == "time" \
            else format_significant(value)
        lines.append(f"| {QUOTE_TITLES[row]} | {unit} | {paper} | {shown} | {verdict} | {reason} |")
    return "\n".join(lines) + "\n"


def matrix_table(scores):
    """Readings (rows) against quotes and shapes (columns): yes / sign / no, and the score."""
    rows = list(next(iter(scores.values())).rows)
    head = ["reading"] + [f"{i + 1}" for i in range(len(rows))] + ["score"]
    lines = ["| " + " | ".join(head) + " |", "| --- " + "| :-: " * len(rows) + "| ---: |"]
    for name, score in scores.items():
        marks = [_MARK[score.rows[row][1]] for row in rows]
        lines.append(f"| {READINGS[name]['label']} | " + " | ".join(marks)
                     + f" | {score.matched}/{score.total} |")
    legend = "; ".join(f"{i + 1}: {QUOTE_TITLES[row]}" for i, row in enumerate(rows))
    return "\n".join(lines) + "\n\nColumns: " + legend + ".\n"
