"""The figures of Sec. V (Figs 3-9, numbered as the text numbers them; erratum E18) and the
comparison figures of the readings, drawn from Simulation objects of ddmr.simulation.

Each fig* function takes the run to show, optionally `others` (a sequence of (label, Simulation)
drawn beside it) and `t_max` (show 0 to t_max only); it returns a matplotlib Figure in the
project's style (ddmr.plotting), with the values Sec. V quotes (ddmr.paper) marked where they
belong.  Save with ddmr.plotting.save_figure(fig, name) under the keys of MAIN_FIGURES and
TRANSIENT_FIGURES (the transient, where every quote lives).  The switch `robot` (a name) draws
Figs 3-9 for another robot instead: titled with its name, without Sec. V's marks (the command
line's report, ddmr.report); the paper's notebooks keep them.

What every figure shares: labels in the paper's symbols (mathtext) with units; one legend per
figure, below its axes (figure_legend); Sec. V's values in three marks that cannot be confused,
QUOTED (a value at a given time: a cross), QUOTED_LEVEL (a level with no time: a dotted line with
its value written on it) and QUOTED_TIME (a time: a vermillion dash-dot line); limits that hold
every mark inside the frame (hold_in_view); and the line styles of the runs drawn beside the main
one.  The style itself (colours, fonts, saving) is ddmr.plotting's.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .paper import PAPER_QUOTES
from .plotting import ACTUAL, OKABE_ITO, REFERENCE, SECOND, apply_style
from .reproduction import ERROR_VIEWS, RELATIVE_TOLERANCE, TOLERANCE_RANGE

__all__ = ["TIME_LABEL", "QUOTED", "QUOTED_LEVEL", "QUOTED_TIME", "DESIRED", "MARGIN",
           "figure_legend", "hold_in_view", "fig3_path", "FIG4_INSET", "fig4_coordinates",
           "fig5_linear_velocity", "fig6_angular_velocity", "fig7_control_input",
           "fig8_wheel_torques", "fig9_tracking_errors", "readings_errors", "readings_torques",
           "settling_curves", "readings_error_frames", "MAIN_FIGURES", "TRANSIENT",
           "TRANSIENT_VIEW", "TRANSIENT_FIGURES"]

#: Line styles of the extra runs drawn beside the main one (colour and dash both differ, so
#: they stay apart in greyscale); vermillion is left to QUOTED_TIME.
_OTHER_STYLES = [{"color": OKABE_ITO[c], "linestyle": ls, "linewidth": 1.4}
                 for c, ls in (("orange", "-"), ("green", "-."), ("purple", ":"), ("sky", "--"),
                               ("black", (0, (3, 1, 1, 1, 1, 1))), ("orange", "--"),
                               ("green", ":"), ("purple", "-."))]
#: The time axis' label.
TIME_LABEL = r"$t$ (s)"
#: How Sec. V's quoted values are marked: a value at a given time ...
QUOTED = {"color": "k", "marker": "x", "markersize": 7, "markeredgewidth": 1.5, "linestyle": "none",
          "zorder": 5}
#: ... a level quoted without a time (the largest errors) ...
QUOTED_LEVEL = {"color": "k", "linestyle": ":", "linewidth": 1.3}
#: ... and a time (the convergence times).
QUOTED_TIME = {"color": OKABE_ITO["vermillion"], "linestyle": (0, (7, 2, 1.5, 2)), "linewidth": 1.4}
#: Virtual controls v_d, omega_d of (18).
DESIRED = {"color": OKABE_ITO["green"], "linestyle": "-.", "linewidth": 1.3}
#: The share of an axis's span kept free between a mark and the frame (matplotlib's own margin,
#: 5 % of the data's span, would put a mark at the data's edge next to the frame).
MARGIN = 0.08


def _figure(rows=1, height=None, width=None):
    apply_style()
    base_width, base = plt.rcParams["figure.figsize"]
    fig, axes = plt.subplots(rows, 1, sharex=rows > 1, squeeze=False, layout="constrained",
                             figsize=(width or base_width,
                                      height or (base if rows == 1 else 2.3 + 1.7 * rows)))
    return fig, list(axes[:, 0])


def figure_legend(fig, ncols=None):
    """One legend for the whole figure, centred below its axes.

    Every labelled artist of every axes, each label once, in the order drawn.  The figure must
    use the constrained layout (``plt.subplots(..., layout="constrained")``), which makes room
    for it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    ncols : int, optional
        Columns of the legend; default as many as labels, at most 3.

    Returns
    -------
    matplotlib.legend.Legend
        The legend.

    Raises
    ------
    ValueError
        If no artist of the figure has a label.
    """
    handles, labels = [], []
    for ax in fig.axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            if label not in labels:
                handles.append(handle)
                labels.append(label)
    if not labels:
        raise ValueError("the figure has no labelled artist to put in a legend")
    return fig.legend(handles, labels, loc="outside lower center",
                      ncols=ncols or min(len(labels), 3))


def hold_in_view(ax, x=(), y=(), margin=MARGIN):
    """Widen ax's limits so that the values x (and y) lie inside its frame, not on it.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes with linear scales.
    x, y : sequence of float, optional
        Values that must lie inside the frame along each axis.
    margin : float, optional
        The least distance kept from the frame, as a share of the span; default MARGIN.

    Returns
    -------
    None
    """
    for values, get, set_ in ((x, ax.get_xlim, ax.set_xlim), (y, ax.get_ylim, ax.set_ylim)):
        values = [float(v) for v in np.ravel(values)]
        if not values:
            continue
        low, high = get()
        span = max(high, max(values)) - min(low, min(values))
        set_(min(low, min(values) - margin * span), max(high, max(values) + margin * span))


def _style(i):
    return _OTHER_STYLES[i % len(_OTHER_STYLES)]


def _window(sim, t_max):
    return sim.t <= (np.inf if t_max is None else t_max)


def _title(fig, title, t_max, robot=None):
    """The figure's title: the paper's "Fig. N: what", or "robot: what" for another robot."""
    if robot is not None:
        title = f"{robot}: {title.split(': ', 1)[1]}"
    fig.suptitle(title + ("" if t_max is None else f", 0 to {t_max:g} s"))


def _time_plot(sim, others, panels, title, labels, t_max=None, desired=None, robot=None):
    """Panels: (y label, robot signal, reference signal or None); one axes per panel.

    labels: (reference, robot) legend labels; t_max: show 0 to t_max only; desired: per panel
    a (Simulation attribute, label) of the virtual control drawn beside the robot's, or None.
    """
    fig, axes = _figure(len(panels))
    keep = _window(sim, t_max)
    for k, (ax, (ylabel, name, ref)) in enumerate(zip(axes, panels)):
        if ref is not None:
            ax.plot(sim.t[keep], getattr(sim, ref)[keep], label=labels[0], **REFERENCE)
        if desired is not None and desired[k] is not None:
            attribute, label = desired[k]
            ax.plot(sim.t[keep], getattr(sim, attribute)[keep], label=label, **DESIRED)
        ax.plot(sim.t[keep], getattr(sim, name)[keep], label=labels[1], **ACTUAL)
        for i, (other_label, other) in enumerate(others):
            shown = _window(other, t_max)
            ax.plot(other.t[shown], getattr(other, name)[shown], label=other_label, **_style(i))
        ax.set_ylabel(ylabel)
    axes[-1].set_xlabel(TIME_LABEL)
    _title(fig, title, t_max, robot)
    return fig, axes


def _quoted_time(ax, quote):
    """A vertical line at a convergence time Sec. V quotes, inside the frame."""
    q = PAPER_QUOTES[quote]
    ax.axvline(q["value"], label=f"Sec. V: {q['printed']} s", **QUOTED_TIME)
    hold_in_view(ax, x=[q["value"]])


def fig3_path(sim, others=(), *, robot=None):
    """Fig. 3: the reference path (x_r, y_r) and the robot's path (x, y).

    Parameters
    ----------
    sim : ddmr.simulation.Simulation
        The run to show.
    others : sequence of (str, ddmr.simulation.Simulation), optional
        Runs drawn beside it, each with its legend label.
    robot : str, optional
        Draw the figure for this robot (its name in the title), without Sec. V's marks; by
        default the paper's figure.

    Returns
    -------
    matplotlib.figure.Figure
        The figure, in the project's style; save it with ddmr.plotting.save_figure.
    """
    fig, (ax,) = _figure(height=5.4)
    ax.plot(sim.x_r, sim.y_r, label=r"reference $(x_r, y_r)$", **REFERENCE)
    ax.plot(sim.x, sim.y, label=r"robot $(x, y)$", **ACTUAL)
    for i, (label, other) in enumerate(others):
        ax.plot(other.x, other.y, label=label, **_style(i))
    ax.plot(sim.x[:1], sim.y[:1], "o", color="k", markersize=5, label="start (both)")
    ax.set_xlabel(r"$x$ (m)")
    ax.set_ylabel(r"$y$ (m)")
    ax.set_aspect("equal", adjustable="datalim")
    _title(fig, "Fig. 3: reference and actual paths", None, robot)
    figure_legend(fig)
    return fig


#: The start shown in Fig. 4's inset: the heading panel spans some 20 rad, where the 1 rad gap
#: between phi(0) = 0 and phi_r(0) = -1 would be a few pixels.
FIG4_INSET = 0.6


def fig4_coordinates(sim, others=(), t_max=None, *, robot=None):
    """Fig. 4: x, y and phi of the robot and of the reference against time; Sec. V's 1.8 s
    marked.  When the view is longer than 4 FIG4_INSET, the heading panel carries an inset of
    its first FIG4_INSET seconds, where the headings start 1 rad apart.

    Parameters
    ----------
    sim : ddmr.simulation.Simulation
        The run to show.
    others : sequence of (str, ddmr.simulation.Simulation), optional
        Runs drawn beside it, each with its legend label.
    t_max : float, optional
        Show 0 to t_max (s) only; default the whole run.
    robot : str, optional
        Draw the figure for this robot (its name in the title), without Sec. V's marks; by
        default the paper's figure.

    Returns
    -------
    matplotlib.figure.Figure
        The figure, in the project's style; save it with ddmr.plotting.save_figure.
    """
    fig, axes = _time_plot(sim, others, [(r"$x$ (m)", "x", "x_r"), (r"$y$ (m)", "y", "y_r"),
                                         (r"$\varphi$ (rad)", "phi", "phi_r")],
                           "Fig. 4: reference and actual coordinates",
                           (r"reference $(x_r, y_r, \varphi_r)$", r"robot $(x, y, \varphi)$"),
                           t_max=t_max, robot=robot)
    for ax in axes if robot is None else ():
        _quoted_time(ax, "pose_agreement_time")
    if (sim.t[_window(sim, t_max)][-1]) > 4 * FIG4_INSET:
        start = sim.t <= FIG4_INSET
        # upper middle: right of the 1.8 s line, above the heading's climb
        inset = axes[2].inset_axes((0.25, 0.56, 0.25, 0.37))
        inset.plot(sim.t[start], sim.phi_r[start], **REFERENCE)
        inset.plot(sim.t[start], sim.phi[start], **ACTUAL)
        inset.set_title(f"the start, 0 to {FIG4_INSET:g} s", fontsize=8)
        inset.tick_params(labelsize=7)
        inset.grid(False)
        for spine in inset.spines.values():
            spine.set_visible(True)
        axes[2].indicate_inset_zoom(inset, edgecolor="0.4")
    figure_legend(fig)
    return fig


def fig5_linear_velocity(sim, others=(), t_max=None, *, robot=None):
    """Fig. 5: the reference linear velocity v_r, the virtual control v_d and the robot's v.

    Parameters
    ----------
    sim : ddmr.simulation.Simulation
        The run to show.
    others : sequence of (str, ddmr.simulation.Simulation), optional
        Runs drawn beside it, each with its legend label.
    t_max : float, optional
        Show 0 to t_max (s) only; default the whole run.
    robot : str, optional
        Draw the figure for this robot (its name in the title), without Sec. V's marks; by
        default the paper's figure.

    Returns
    -------
    matplotlib.figure.Figure
        The figure, in the project's style; save it with ddmr.plotting.save_figure.
    """
    fig, _ = _time_plot(sim, others, [(r"$v$ (m/s)", "v", "v_r")],
                        "Fig. 5: reference, desired and actual linear velocities",
                        (r"reference $v_r$", r"robot $v$"), t_max=t_max,
                        desired=[("v_d", r"virtual control $v_d$ (18)")], robot=robot)
    figure_legend(fig)
    return fig


def fig6_angular_velocity(sim, others=(), t_max=None, *, robot=None):
    """Fig. 6: the reference angular velocity omega_r, the virtual control omega_d and the robot's.

    Parameters
    ----------
    sim : ddmr.simulation.Simulation
        The run to show.
    others : sequence of (str, ddmr.simulation.Simulation), optional
        Runs drawn beside it, each with its legend label.
    t_max : float, optional
        Show 0 to t_max (s) only; default the whole run.
    robot : str, optional
        Draw the figure for this robot (its name in the title), without Sec. V's marks; by
        default the paper's figure.

    Returns
    -------
    matplotlib.figure.Figure
        The figure, in the project's style; save it with ddmr.plotting.save_figure.
    """
    fig, _ = _time_plot(sim, others, [(r"$\omega$ (rad/s)", "omega", "omega_r")],
                        "Fig. 6: reference, desired and actual angular velocities",
                        (r"reference $\omega_r$", r"robot $\omega$"), t_max=t_max,
                        desired=[("omega_d", r"virtual control $\omega_d$ (18)")], robot=robot)
    figure_legend(fig)
    return fig


def fig7_control_input(sim, others=(), t_max=None, *, robot=None):
    """Fig. 7: the acceleration input u = (u1, u2) of (27).

    Parameters
    ----------
    sim : ddmr.simulation.Simulation
        The run to show.
    others : sequence of (str, ddmr.simulation.Simulation), optional
        Runs drawn beside it, each with its legend label.
    t_max : float, optional
        Show 0 to t_max (s) only; default the whole run.
    robot : str, optional
        Draw the figure for this robot (its name in the title), without Sec. V's marks; by
        default the paper's figure.

    Returns
    -------
    matplotlib.figure.Figure
        The figure, in the project's style; save it with ddmr.plotting.save_figure.
    """
    fig, _ = _time_plot(sim, others, [(r"$u_1$ (m/s$^2$)", "u1", None),
                                      (r"$u_2$ (rad/s$^2$)", "u2", None)],
                        "Fig. 7: the acceleration input $u$",
                        (None, r"$u = (u_1, u_2)$ of the corrected law (27)"), t_max=t_max,
                        robot=robot)
    figure_legend(fig)
    return fig


def fig8_wheel_torques(sim, others=(), t_max=None, *, robot=None):
    """Fig. 8: the wheel torques tau_R, tau_L of the torque law (11), with Sec. V's quoted
    torques marked at the times it gives them.

    Parameters
    ----------
    sim : ddmr.simulation.Simulation
        The run to show.
    others : sequence of (str, ddmr.simulation.Simulation), optional
        Runs drawn beside it, each with its legend label.
    t_max : float, optional
        Show 0 to t_max (s) only; default the whole run.
    robot : str, optional
        Draw the figure for this robot (its name in the title), without Sec. V's marks; by
        default the paper's figure.

    Returns
    -------
    matplotlib.figure.Figure
        The figure, in the project's style; save it with ddmr.plotting.save_figure.
    """
    fig, (ax,) = _figure()
    keep = _window(sim, t_max)
    ax.plot(sim.t[keep], sim.tau_R[keep], label=r"$\tau_R$ (right wheel)", **ACTUAL)
    ax.plot(sim.t[keep], sim.tau_L[keep], label=r"$\tau_L$ (left wheel)", **SECOND)
    for i, (label, other) in enumerate(others):
        style, shown = _style(i + 1), _window(other, t_max)
        ax.plot(other.t[shown], other.tau_R[shown], label=rf"$\tau_R$, {label}", **style)
        ax.plot(other.t[shown], other.tau_L[shown], label=rf"$\tau_L$, {label}",
                **{**style, "linestyle": "--"})
    if robot is None:
        quoted = [q for q in PAPER_QUOTES.values() if q["figure"] == 8]
        times, values = [q["time"] for q in quoted], [q["value"] for q in quoted]
        ax.plot(times, values, label="Sec. V's quoted torques", **QUOTED)
        hold_in_view(ax, times, values)
    ax.set_xlabel(TIME_LABEL)
    ax.set_ylabel(r"$\tau$ (N m)")
    _title(fig, "Fig. 8: wheel torques", t_max, robot)
    figure_legend(fig)
    return fig


def fig9_tracking_errors(sim, others=(), t_max=None, *, robot=None):
    """Fig. 9: the robot-frame tracking errors x_e, y_e, phi_e of (14), with Sec. V's quoted
    largest errors (a size printed without a sign drawn on the side of the run's extreme) and
    its 2 s.

    Parameters
    ----------
    sim : ddmr.simulation.Simulation
        The run to show.
    others : sequence of (str, ddmr.simulation.Simulation), optional
        Runs drawn beside it, each with its legend label.
    t_max : float, optional
        Show 0 to t_max (s) only; default the whole run.
    robot : str, optional
        Draw the figure for this robot (its name in the title), without Sec. V's marks; by
        default the paper's figure.

    Returns
    -------
    matplotlib.figure.Figure
        The figure, in the project's style; save it with ddmr.plotting.save_figure.
    """
    fig, axes = _time_plot(sim, others, [(r"$x_e$ (m)", "x_e", None), (r"$y_e$ (m)", "y_e", None),
                                         (r"$\varphi_e$ (rad)", "phi_e", None)],
                           "Fig. 9: tracking errors $q_e$ in the robot frame, (14)",
                           (None, r"robot, $q_e = (x_e, y_e, \varphi_e)$ of (14)"), t_max=t_max,
                           robot=robot)
    for ax, name, quote in zip(axes if robot is None else (), ("x_e", "y_e", "phi_e"),
                               ("max_x_error", "max_y_error", "max_phi_error")):
        q = PAPER_QUOTES[quote]
        values = getattr(sim, name)
        level = q["value"] if q["signed"] else abs(q["value"]) * np.sign(values[np.argmax(np.abs(values))])
        ax.axhline(level, label="Sec. V: largest error (value on the line)", **QUOTED_LEVEL)
        hold_in_view(ax, y=[level], margin=0.12)
        printed = q["printed"].replace("-", "\N{MINUS SIGN}") + f" {q['unit']}"
        printed += "" if q["signed"] else " (no sign)"
        ax.annotate(printed, (1.0, level), xycoords=("axes fraction", "data"),
                    xytext=(-2, 3 if level > 0 else -3), textcoords="offset points", ha="right",
                    va="bottom" if level > 0 else "top", fontsize=8)
        _quoted_time(ax, "error_convergence_time")
    figure_legend(fig)
    return fig


def _runs_plot(runs, panels, title, t_max, held=False):
    """Several runs ({label: Simulation}) on stacked panels [(ylabel, signal name)], one line
    each, the first in the ACTUAL style; held: sampled runs drawn as steps (held torques)."""
    fig, axes = _figure(len(panels))
    for ax, (ylabel, name) in zip(axes, panels):
        for i, (label, sim) in enumerate(runs.items()):
            style = ACTUAL if i == 0 else _style(i - 1)
            if held and sim.settings.get("kind") == "sampled":
                style = {**style, "drawstyle": "steps-post"}
            keep = sim.t <= (t_max if t_max is not None else np.inf)
            ax.plot(sim.t[keep], getattr(sim, name)[keep], label=label, **style)
        ax.set_ylabel(ylabel)
    axes[-1].set_xlabel(TIME_LABEL)
    fig.suptitle(title)
    return fig


def readings_errors(runs, group, t_max=None):
    """The tracking errors (14) of several runs ({label: Simulation}), one line each; `group`
    names the set of readings in the title, so that two such figures are never confused.

    Parameters
    ----------
    runs : dict
        ``{label: Simulation}``: the runs, one line each, the first in the robot's style.
    group : str
        What the set of readings is, for the title.
    t_max : float, optional
        Show 0 to t_max (s) only; default the whole run.

    Returns
    -------
    matplotlib.figure.Figure
        The figure, in the project's style; save it with ddmr.plotting.save_figure.
    """
    fig = _runs_plot(runs, ((r"$x_e$ (m)", "x_e"), (r"$y_e$ (m)", "y_e"),
                            (r"$\varphi_e$ (rad)", "phi_e")),
                     f"Tracking errors: {group}", t_max)
    figure_legend(fig, ncols=2)
    return fig


def readings_torques(runs, group, t_max=0.5):
    """tau_R and tau_L of several runs over the first t_max seconds (the start the paper quotes),
    with Sec. V's quoted torques; sampled runs as steps (their torques are held between samples).

    Parameters
    ----------
    runs : dict
        ``{label: Simulation}``: the runs, one line each, the first in the robot's style.
    group : str
        What the set of readings is, for the title.
    t_max : float, optional
        Show 0 to t_max (s) only; default 0.5.

    Returns
    -------
    matplotlib.figure.Figure
        The figure, in the project's style; save it with ddmr.plotting.save_figure.
    """
    fig = _runs_plot(runs, ((r"$\tau_R$ (N m)", "tau_R"), (r"$\tau_L$ (N m)", "tau_L")),
                     f"Wheel torques at the start: {group}", t_max, held=True)
    for ax, side in zip(fig.axes, ("tau_R", "tau_L")):
        quoted = [q for q in PAPER_QUOTES.values() if q["figure"] == 8 and q["key"].startswith(side)]
        times, values = [q["time"] for q in quoted], [q["value"] for q in quoted]
        ax.plot(times, values, label="Sec. V's quoted torques", **QUOTED)
        hold_in_view(ax, times, values)
    figure_legend(fig, ncols=2)
    return fig


def settling_curves(curves, title="Settling time against the tolerance"):
    """Settling time against the tolerance, one line per run: {label: (tolerances, times)};
    Sec. V's two times (within the verdict's relative tolerance) and the range of tolerances a
    reader could mean (ddmr.reproduction.TOLERANCE_RANGE) marked.

    Parameters
    ----------
    curves : dict
        ``{label: (tolerances, times)}``: per run, settling times (s) at tolerances (m and rad
        alike), as ddmr.reproduction.settling_curve gives them.
    title : str, optional
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
        The figure, in the project's style; save it with ddmr.plotting.save_figure.
    """
    fig, (ax,) = _figure(height=4.8)
    for i, (label, (tolerances, times)) in enumerate(curves.items()):
        style = ACTUAL if i == 0 else _style(i - 1)
        settles = np.isfinite(times).any()   # a run that never settles draws no line: say so
        ax.plot(np.asarray(tolerances) * 1e3, times, label=label + ("" if settles else
                                                                     " (never settles)"), **style)
    for quote in ("pose_agreement_time", "error_convergence_time"):
        q = PAPER_QUOTES[quote]
        ax.axhspan(q["value"] * (1 - RELATIVE_TOLERANCE), q["value"] * (1 + RELATIVE_TOLERANCE),
                   color="0.88", zorder=0, label=f"Sec. V's times $\\pm${RELATIVE_TOLERANCE:.0%}")
        ax.axhline(q["value"], label="Sec. V's times", **QUOTED_TIME)
        ax.annotate(f"{q['printed']} s (Fig. {q['figure']})", (1.0, q["value"]),
                    xycoords=("axes fraction", "data"), xytext=(-2, 2), textcoords="offset points",
                    ha="right", va="bottom", fontsize=8)
    for bound in TOLERANCE_RANGE:
        ax.axvline(bound * 1e3, color="0.45", linestyle="--", linewidth=0.9,
                   label="the range a reader could mean")
    ax.set_xscale("log")
    low, high = (b * 1e3 for b in TOLERANCE_RANGE)
    ax.set_xlim(low / 1.25, high * 1.25)   # the range's bounds inside the frame, not on it
    ticks = [t for t in (1, 2, 5, 10, 20, 50) if low <= t <= high]
    ax.set_xticks(ticks, [f"{t:g}" for t in ticks])
    ax.set_xticks([], minor=True)
    ax.set_xlabel("tolerance (mm for the position error, mrad for the heading)")
    ax.set_ylabel("settling time (s)")
    fig.suptitle(title)
    figure_legend(fig, ncols=2)
    return fig


def _view_label(view):
    """An ERROR_VIEWS name with its difference set as mathematics."""
    return view.replace("q_r - q", "$q_r - q$").replace("q - q_r", "$q - q_r$")


def readings_error_frames(sim, t_max=None):
    """One run's tracking error in each frame and sign of ddmr.reproduction.ERROR_VIEWS.

    Parameters
    ----------
    sim : ddmr.simulation.Simulation
        The run.
    t_max : float, optional
        Show 0 to t_max (s) only; default the whole run.

    Returns
    -------
    matplotlib.figure.Figure
        The figure, in the project's style; save it with ddmr.plotting.save_figure.
    """
    fig, axes = _figure(3)
    keep = sim.t <= (t_max if t_max is not None else np.inf)
    for i, (view, errors) in enumerate(ERROR_VIEWS.items()):
        style = ACTUAL if i == 0 else _style(i - 1)
        for ax, values in zip(axes, errors(sim)):
            ax.plot(sim.t[keep], np.asarray(values)[keep], label=_view_label(view), **style)
    for ax, ylabel in zip(axes, (r"error in $x$ (m)", r"error in $y$ (m)",
                                 r"error in $\varphi$ (rad)")):
        ax.set_ylabel(ylabel)
    axes[-1].set_xlabel(TIME_LABEL)
    fig.suptitle("Tracking error of the main scenario in each frame and sign")
    figure_legend(fig, ncols=2)
    return fig


#: Figs 3-9 by file stem (the text's figure numbers): {name: function of a Simulation}.
MAIN_FIGURES = {
    "fig3_path": fig3_path,
    "fig4_coordinates": fig4_coordinates,
    "fig5_linear_velocity": fig5_linear_velocity,
    "fig6_angular_velocity": fig6_angular_velocity,
    "fig7_control_input": fig7_control_input,
    "fig8_wheel_torques": fig8_wheel_torques,
    "fig9_tracking_errors": fig9_tracking_errors,
}

#: The transient, where every quoted number lives: its first 2 s (the file names' "0-2s") ...
TRANSIENT = 2.0
#: ... shown to 2.5 s, so that Sec. V's 2 s sits inside the data, with what follows it visible.
TRANSIENT_VIEW = 2.5
#: Figs 4-9 over the transient, by file stem (the MAIN_FIGURES names with "_0-2s").
TRANSIENT_FIGURES = {f"{name}_0-2s": (lambda sim, f=function: f(sim, t_max=TRANSIENT_VIEW))
                     for name, function in MAIN_FIGURES.items() if name != "fig3_path"}
