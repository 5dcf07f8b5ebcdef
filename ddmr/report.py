"""A robot's report: its run, key numbers, Figs 3-9 and verdicts, as `ddmr run` writes them.

make_report(robot) runs a RobotFile (ddmr.robot_file) through the paper's loop and computes
everything in memory; ddmr.cli.write_report writes its files:

key_numbers.json   the keys, units and rounding of figures/key_numbers.json, for this robot (a key
                   that does not apply is null, with the reason in its definition; paper_value
                   only for the paper's robot, gains, reference and start), plus the whole-run
                   peak torque of each wheel and its time
fig3_path.svg ...  Figs 3-9 for this robot (SVG and PNG), titled with its name, no Sec. V marks
report.md          the robot and its gains (which from the file, which from Table I), the
                   reference and the start, the verdicts with their numbers and pages, the key
                   numbers and the figures
report.html        the same, one page a browser opens offline (no script, no web font)
"""
from __future__ import annotations

import dataclasses
import html
import json
import math
import os
import pathlib

from markdown_it import MarkdownIt

from . import control, summary
from .expressions import Reference
from .formatting import round_significant
from .metrics import signed_extreme
from .numeric import error_state_function
from .plotting import close
from .robot_file import GAIN_KEYS, ROBOT_KEYS, START_KEYS
from .scenario import Start
from .simulation import simulate
from .stability import error_path, monodromy
from .verdicts import (friction_need, friction_verdict, hypotheses, saturated_run,
                       settling_verdict, stability_verdicts, torque_verdict)

__all__ = ["STEPS", "PEAK_DEFINITIONS", "FLOQUET_PERIOD_OF_CONSTANT", "start_of", "run_robot",
           "robot_key_numbers", "published", "page_link", "Report", "make_report"]

#: The steps of make_report, for a progress bar.
STEPS = ("simulating", "torques", "friction", "stability", "figures", "report")

#: The key numbers a report adds to figures/key_numbers.json's: the whole run's peak torques.
PEAK_DEFINITIONS = {
    "max_abs_tau_R": ("N m", "largest |tau_R| (11) over the whole run"),
    "max_abs_tau_R_time": ("s", "the time of max_abs_tau_R"),
    "max_abs_tau_L": ("N m", "largest |tau_L| (11) over the whole run"),
    "max_abs_tau_L_time": ("s", "the time of max_abs_tau_L"),
}
#: The period a constant reference's Floquet numbers are taken over (any serves: the slowest
#: exponent is the same, the largest real part of the constant A's eigenvalues).
FLOQUET_PERIOD_OF_CONSTANT = 2 * math.pi


def start_of(robot):
    """The ddmr.scenario.Start of a RobotFile's [start]."""
    value = robot.start
    return Start(pose=(value["x"], value["y"], value["phi"]),
                 velocity=(value["v"], value["omega"]),
                 reference_pose=(value["x_r"], value["y_r"], value["phi_r"]))


def run_robot(robot):
    """The RobotFile's closed loop: ddmr.simulation.simulate with its robot, gains, reference,
    start and t_final (the main scenario's law, plant and solver)."""
    return simulate(robot.params, robot.reference, robot.start["t_final"], start=start_of(robot))


def _period(reference):
    """The period the Floquet numbers are taken over (s), or None for a reference that is not
    periodic."""
    if reference.period is None:
        return None
    return FLOQUET_PERIOD_OF_CONSTANT if reference.period == 0 else float(reference.period)


def robot_key_numbers(robot, sim, floquet=None):
    """The key numbers of a robot's run, unrounded, in the form of ddmr.summary.key_numbers().

    figures/key_numbers.json's keys (ddmr.summary.key_numbers, the Floquet numbers, and any
    other key ddmr.summary.published_key_numbers publishes) and PEAK_DEFINITIONS'.  The Floquet
    numbers are the monodromy's of this robot's gains along its reference over the reference's
    period (null, with the reason, when it is not periodic); a published key that is defined for
    Sec. V's reference alone is null for another reference, with the reason; the paper's values
    are kept only when the whole scenario is the paper's (RobotFile.is_paper).

    Parameters
    ----------
    robot : ddmr.robot_file.RobotFile
    sim : ddmr.simulation.Simulation
        Its run (run_robot()).
    floquet : ddmr.stability.Floquet, optional
        The monodromy along the reference (None for a reference that is not periodic).

    Returns
    -------
    dict
        {key: {"value", "unit", "definition", "paper_value"}}.
    """
    numbers = summary.key_numbers(sim)
    for wheel in ("tau_R", "tau_L"):
        when, value = signed_extreme(sim, wheel)
        for key, number in ((f"max_abs_{wheel}", abs(value)), (f"max_abs_{wheel}_time", when)):
            unit, definition = PEAK_DEFINITIONS[key]
            numbers[key] = {"value": number, "unit": unit, "definition": definition,
                            "paper_value": None}
    if not robot.reference.is_paper:
        period = _period(robot.reference)
        values = ({"floquet_spectral_radius": floquet.spectral_radius,
                   "floquet_slowest_exponent": floquet.slowest_exponent}
                  if floquet is not None else {})
        over = (None if period is None else
                f"one period of this reference, {period:.6g} s" if robot.reference.period else
                f"{period:.6g} s (the reference is constant: any time serves)")
        definitions = {
            "floquet_spectral_radius": ("1", f"largest modulus of the Floquet multipliers (the "
                                             f"eigenvalues of the monodromy matrix over {over}) "
                                             f"of the closed loop linearised at e = 0")
            if period else ("1", "largest modulus of the Floquet multipliers of the closed loop "
                                 "linearised at e = 0 (null: the reference is not periodic, so "
                                 "there is no monodromy matrix)"),
            "floquet_slowest_exponent": ("1/s", "log(floquet_spectral_radius) / the period, the "
                                                "slowest Floquet exponent of the linearised loop"
                                         + ("" if period else " (null: the reference is not "
                                                              "periodic)")),
        }
        numbers |= {key: {"value": values.get(key), "unit": unit, "definition": definition,
                          "paper_value": None} for key, (unit, definition) in definitions.items()}
    # Every other key figures/key_numbers.json publishes (ddmr.summary.published_key_numbers,
    # rounded as published): its own value for Sec. V's reference (it depends on the gains and
    # the reference only), else null, with the reason.
    for key, entry in summary.published_key_numbers(sim).items():
        if key in numbers:
            continue
        if robot.reference.is_paper:
            numbers[key] = dict(entry)
        else:
            numbers[key] = {**entry, "value": None, "definition": entry["definition"] + (
                " (null: defined for Sec. V's reference, v_r = 2, omega_r = 2 + sin t; not "
                "computed for this one)")}
    for key, entry in numbers.items():
        if not robot.is_paper:
            entry["paper_value"] = None
        if entry["value"] is None and "null" not in entry["definition"]:
            entry["definition"] += f" (null: {_why_null(key, sim)})"
    return numbers


def _why_null(key, sim):
    if key.endswith("_0p1"):
        return f"the run ends at {sim.t[-1]:g} s, before 0.1 s"
    return "not given by this run"


def published(numbers):
    """Key numbers rounded as figures/key_numbers.json rounds them (ddmr.summary's digits)."""
    floquet = {key: entry for key, entry in numbers.items() if key.startswith("floquet_")}
    others = {key: entry for key, entry in numbers.items() if key not in floquet}
    return (summary.rounded_key_numbers(others)
            | summary.rounded_key_numbers(floquet, summary.FLOQUET_DIGITS))


def page_link(page, folder, site=None):
    """A relative link from `folder` to a page of the book when the book is built (`site`; by
    default the checkout's _build/html, where make book puts it, when ddmr runs from a
    checkout), else None (the report then names the page).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> site = pathlib.Path(tempfile.mkdtemp())
    >>> page_link("derivations/07_stability_proof.ipynb", site / "report", site) is None
    True
    >>> (site / "derivations").mkdir()
    >>> _ = (site / "derivations" / "07_stability_proof.html").write_text("")
    >>> page_link("derivations/07_stability_proof.ipynb", site / "report", site)
    '../derivations/07_stability_proof.html'
    """
    if site is None:
        site = pathlib.Path(__file__).resolve().parent.parent / "_build" / "html"
    built = pathlib.Path(site) / pathlib.Path(page).with_suffix(".html")
    if not built.is_file():
        return None
    return pathlib.Path(os.path.relpath(built, pathlib.Path(folder).resolve())).as_posix()


@dataclasses.dataclass(frozen=True, eq=False)
class Report:
    """Everything a report holds, computed, before anything is written.

    Attributes
    ----------
    robot : ddmr.robot_file.RobotFile
    sim : ddmr.simulation.Simulation
    numbers : dict
        robot_key_numbers(), unrounded.
    verdicts : list of ddmr.verdicts.Verdict
    figures : dict
        {file stem: matplotlib Figure}: Figs 3-9 for this robot.
    """

    robot: object
    sim: object
    numbers: dict
    verdicts: list
    figures: dict

    def key_numbers_json(self):
        """key_numbers.json's text: published(numbers), sorted keys, indent 2."""
        return json.dumps(published(self.numbers), sort_keys=True, indent=2) + "\n"

    def markdown(self, folder=None):
        """report.md's text (links to the book's pages relative to `folder` when built)."""
        return _markdown(self, folder)

    def html(self, folder=None):
        """report.html's text: the Markdown rendered, one page with its own style."""
        body = MarkdownIt("commonmark").enable("table").render(self.markdown(folder))
        title = html.escape(f"ddmr run: {self.robot.name}")
        return (f"<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                f"<title>{title}</title>\n<style>\n{_CSS}</style>\n</head>\n<body>\n{body}"
                f"</body>\n</html>\n")


_CSS = """body { font-family: sans-serif; max-width: 60em; margin: 2em auto; padding: 0 1em;
       line-height: 1.45; color: #222; }
table { border-collapse: collapse; margin: 1em 0; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #eee; }
img { max-width: 100%; }
code { background: #f3f3f3; padding: 0 0.2em; }
"""


def make_report(robot, step=lambda description: None):
    """Run a robot file's robot and compute its report.

    Parameters
    ----------
    robot : ddmr.robot_file.RobotFile
        The robot, gains, reference and start.
    step : callable, optional
        step(description) at the start of each of STEPS (a progress bar).

    Returns
    -------
    Report

    Raises
    ------
    ddmr.layout.SimulationError
        If the run blows up or is given up (saying when and why).
    """
    from .figures import MAIN_FIGURES

    step("simulating")
    sim = run_robot(robot)
    t_final = robot.start["t_final"]
    step("torques")
    peaks = {wheel: signed_extreme(sim, wheel) for wheel in ("tau_R", "tau_L")}
    limit = robot.torque_limit
    exceeds = limit is not None and max(abs(value) for _, value in peaks.values()) > limit
    saturated = saturated_run(robot.params, robot.reference, t_final, start_of(robot), limit) \
        if exceeds else None
    step("friction")
    need = friction_need(sim)
    step("stability")
    hyp = hypotheses(robot.reference, t_final)
    period = _period(robot.reference)
    floquet = monodromy(robot.params, robot.reference, period=period) if period else None
    numbers = robot_key_numbers(robot, sim, floquet)
    errors = error_path(sim)[:, 0]
    v2_start = float(error_state_function(control.lyapunov_V2_errors())(*errors))
    verdicts = [torque_verdict(peaks, limit, saturated),
                friction_verdict(need, robot.mu, robot.params),
                settling_verdict(numbers, t_final),
                *stability_verdicts(hyp, robot.reference, floquet, v2_start, float(errors[2]),
                                    numbers["settle_time"]["value"])]
    step("figures")
    name = pathlib.Path(robot.name).name if robot.name.endswith(".toml") else "Table I"
    figures = {stem: function(sim, robot=name) for stem, function in MAIN_FIGURES.items()}
    for fig in figures.values():
        close(fig)    # out of pyplot's hands (a notebook would show them all): saved, not shown
    step("report")
    return Report(robot, sim, numbers, verdicts, figures)


# --- report.md -------------------------------------------------------------------------------------

def _value(number):
    return "null" if number is None else f"{number:.6g}"


def _cell(text):
    """Text for a Markdown table cell (a | would end the cell)."""
    return str(text).replace("|", "\\|")


def _markdown(report, folder):
    robot = report.robot
    lines = [f"# ddmr run: {robot.name}", "",
             "The paper's model and controller (Mao and Dai) run for this robot: the reduced "
             "model (10), the torque law (11) and the corrected law (27), tracking the point C. "
             "Every number below is computed by ddmr from the file; every verdict names the "
             "page that justifies it.", ""]
    lines += ["## The robot and its gains", "", "| quantity | value | unit | from |",
              "| --- | --- | --- | --- |"]
    values = robot.params.as_dict()
    for key in ROBOT_KEYS + GAIN_KEYS:
        table = "gains" if key in GAIN_KEYS else "robot"
        lines.append(f"| `{key}` | {values[key]:.6g} | {robot.params.unit(key)} | "
                     f"{robot.source(table, key)} |")
    lines += ["", f"Derived: m = {robot.params.m:.6g} kg, I = {robot.params.I:.6g} kg m^2.", ""]
    ref = robot.reference
    lines += ["## The reference and the start", "",
              f"- v_r = `{ref.v_r}` m/s, omega_r = `{ref.omega_r}` rad/s "
              f"({'Sec. V' if ref.is_paper else 'the file'}; their rates derived by SymPy)",
              f"- period: " + ("none found (not periodic)" if ref.period is None else
                               "constant" if ref.period == 0 else f"`{ref.period}` s"), ""]
    lines += ["| start | value | unit | from |", "| --- | --- | --- | --- |"]
    for key in START_KEYS:
        lines.append(f"| `{key}` | {robot.start[key]:.6g} | {robot.unit(key)} | "
                     f"{robot.source('start', key)} |")
    for key, value in (("mu", robot.mu), ("torque_limit", robot.torque_limit)):
        lines.append(f"| `{key}` | {_value(value)} | {robot.unit(key)} | "
                     f"{'file' if value is not None else 'not given'} |")
    lines += ["", "## Verdicts", ""]
    for verdict in report.verdicts:
        link = page_link(verdict.page, folder) if folder is not None else None
        where = f"[{verdict.page}]({link})" if link else f"`{verdict.page}`"
        lines += [f"### {verdict.topic}: {verdict.verdict}", "", f"- **Numbers**: {verdict.numbers}",
                  f"- **Why**: {verdict.why}", f"- **Justified by**: {where}, section "
                  f"\"{verdict.section}\"", ""]
    lines += ["## Key numbers", "", "As `key_numbers.json` holds them (rounded as "
              "`figures/key_numbers.json` is).", "", "| key | value | unit | definition |",
              "| --- | --- | --- | --- |"]
    for key, entry in sorted(published(report.numbers).items()):
        lines.append(f"| `{key}` | {_value(entry['value'])} | {entry['unit']} | "
                     f"{_cell(entry['definition'])} |")
    lines += ["", "## Figures", ""]
    for stem, fig in report.figures.items():
        lines += [f"![{fig.get_suptitle()}]({stem}.svg)", ""]
    return "\n".join(lines)
