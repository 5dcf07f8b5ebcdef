"""The figures of Sec. V (Figs 3-9, numbered as the text numbers them; erratum E18) and the
comparison figures of the readings, drawn from Simulation objects of ddmr.simulate.

Each fig* function takes the run to show, optionally `others` (a sequence of (label, Simulation)
drawn beside it) and `t_max` (show 0 to t_max only); it returns a matplotlib Figure in the
project's style (ddmr.plotting), with the values Sec. V quotes (ddmr.paper) marked where they
belong.  Save with ddmr.plotting.save_figure(fig, name) under the keys of MAIN_FIGURES and
TRANSIENT_FIGURES (the first 2 s).
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .paper import PAPER_QUOTES
from .plotting import ACTUAL, REFERENCE, apply_style
from .reproduction import ERROR_VIEWS, RELATIVE_TOLERANCE, TOLERANCE_RANGE

#: Line styles of the extra runs drawn beside the main one.
_OTHER_STYLES = [{"color": c, "linestyle": ls, "linewidth": 1.2}
                 for c, ls in (("C1", "-"), ("C2", "-."), ("C3", ":"), ("C4", "-"), ("C5", "-."),
                               ("C6", ":"), ("C7", "-"), ("C8", "-."))]
TIME_LABEL = "t (s)"
#: How Sec. V's quoted values are marked on the figures.
QUOTED = {"color": "k", "marker": "x", "markersize": 7, "markeredgewidth": 1.5, "linestyle": "none",
          "zorder": 5}
QUOTED_LINE = {"color": "0.35", "linestyle": ":", "linewidth": 1.2}
#: Virtual controls v_d, omega_d of (18).
DESIRED = {"color": "C2", "linestyle": "-.", "linewidth": 1.3}


def _figure(rows=1, height=None):
    apply_style()
    width, base = plt.rcParams["figure.figsize"]
    fig, axes = plt.subplots(rows, 1, sharex=rows > 1, squeeze=False,
                             figsize=(width, height or (base if rows == 1 else 2.0 + 1.7 * rows)))
    return fig, list(axes[:, 0])


def _style(i):
    return _OTHER_STYLES[i % len(_OTHER_STYLES)]


def _window(sim, t_max):
    return sim.t <= (np.inf if t_max is None else t_max)


def _time_plot(sim, others, panels, title, reference_label="reference", label="robot", t_max=None,
               desired=None):
    """Panels: (y label, robot signal, reference signal or None); one axes per panel.

    t_max: show 0 to t_max only; desired: per panel a Simulation attribute (v_d, omega_d) drawn
    beside the robot's, or None.
    """
    fig, axes = _figure(len(panels))
    keep = _window(sim, t_max)
    for k, (ax, (ylabel, name, ref)) in enumerate(zip(axes, panels)):
        if ref is not None:
            ax.plot(sim.t[keep], getattr(sim, ref)[keep], label=reference_label, **REFERENCE)
        if desired is not None and desired[k] is not None:
            ax.plot(sim.t[keep], getattr(sim, desired[k])[keep], label=f"{desired[k]} (18)", **DESIRED)
        ax.plot(sim.t[keep], getattr(sim, name)[keep], label=label, **ACTUAL)
        for i, (other_label, other) in enumerate(others):
            shown = _window(other, t_max)
            ax.plot(other.t[shown], getattr(other, name)[shown], label=other_label, **_style(i))
        ax.set_ylabel(ylabel)
        ax.legend(loc="best", fontsize=8)
    axes[-1].set_xlabel(TIME_LABEL)
    axes[0].set_title(title + ("" if t_max is None else f", 0 to {t_max:g} s"))
    fig.tight_layout()
    return fig, axes


def _quoted_time(ax, quote):
    """A vertical line at a convergence time Sec. V quotes."""
    q = PAPER_QUOTES[quote]
    ax.axvline(q["value"], label=f"Sec. V: {q['printed']} s", **QUOTED_LINE)
    ax.legend(loc="best", fontsize=8)


def fig3_path(sim, others=()):
    """Fig. 3: the reference path (x_r, y_r) and the robot's path (x, y)."""
    fig, (ax,) = _figure(height=5.0)
    ax.plot(sim.x_r, sim.y_r, label="reference", **REFERENCE)
    ax.plot(sim.x, sim.y, label="robot", **ACTUAL)
    for i, (label, other) in enumerate(others):
        ax.plot(other.x, other.y, label=label, **_style(i))
    ax.plot(sim.x[:1], sim.y[:1], "o", color="0.2", markersize=4, label="start")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title("Fig. 3: reference and actual paths")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    return fig


def fig4_coordinates(sim, others=(), t_max=None):
    """Fig. 4: x, y and phi of the robot and of the reference against time; Sec. V's 1.8 s marked."""
    fig, axes = _time_plot(sim, others, [("x (m)", "x", "x_r"), ("y (m)", "y", "y_r"),
                                         ("phi (rad)", "phi", "phi_r")],
                           "Fig. 4: reference and actual coordinates", t_max=t_max)
    for ax in axes:
        _quoted_time(ax, "pose_agreement_time")
    return fig


def fig5_linear_velocity(sim, others=(), t_max=None):
    """Fig. 5: the reference linear velocity v_r, the virtual control v_d and the robot's v."""
    return _time_plot(sim, others, [("v (m/s)", "v", "v_r")],
                      "Fig. 5: reference, desired and actual linear velocities", t_max=t_max,
                      desired=["v_d"])[0]


def fig6_angular_velocity(sim, others=(), t_max=None):
    """Fig. 6: the reference angular velocity omega_r, the virtual control omega_d and the robot's."""
    return _time_plot(sim, others, [("omega (rad/s)", "omega", "omega_r")],
                      "Fig. 6: reference, desired and actual angular velocities", t_max=t_max,
                      desired=["omega_d"])[0]


def fig7_control_input(sim, others=(), t_max=None):
    """Fig. 7: the acceleration input u = (u1, u2) of (27)."""
    return _time_plot(sim, others, [("u1 (m/s$^2$)", "u1", None), ("u2 (rad/s$^2$)", "u2", None)],
                      "Fig. 7: control input u", label="robot", t_max=t_max)[0]


def fig8_wheel_torques(sim, others=(), t_max=None):
    """Fig. 8: the wheel torques tau_R, tau_L of the torque law (11), with Sec. V's quoted
    torques marked at the times it gives them."""
    fig, (ax,) = _figure()
    keep = _window(sim, t_max)
    ax.plot(sim.t[keep], sim.tau_R[keep], label="tau_R (right)", **ACTUAL)
    ax.plot(sim.t[keep], sim.tau_L[keep], label="tau_L (left)", color="C1", linestyle="-")
    for i, (label, other) in enumerate(others):
        style, shown = _style(i + 1), _window(other, t_max)
        ax.plot(other.t[shown], other.tau_R[shown], label=f"tau_R, {label}", **style)
        ax.plot(other.t[shown], other.tau_L[shown], label=f"tau_L, {label}", **{**style, "linestyle": "--"})
    quoted = [q for q in PAPER_QUOTES.values() if q["figure"] == 8]
    ax.plot([q["time"] for q in quoted], [q["value"] for q in quoted], label="Sec. V's quotes", **QUOTED)
    ax.set_xlabel(TIME_LABEL)
    ax.set_ylabel("torque (N m)")
    ax.set_title("Fig. 8: wheel torques" + ("" if t_max is None else f", 0 to {t_max:g} s"))
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    return fig


def fig9_tracking_errors(sim, others=(), t_max=None):
    """Fig. 9: the robot-frame tracking errors x_e, y_e, phi_e of (14), with Sec. V's quoted
    largest errors (a size printed without a sign drawn on the side of the run's extreme) and
    its 2 s."""
    fig, axes = _time_plot(sim, others, [("x_e (m)", "x_e", None), ("y_e (m)", "y_e", None),
                                         ("phi_e (rad)", "phi_e", None)],
                           "Fig. 9: tracking errors (robot frame, (14))", label="robot", t_max=t_max)
    for ax, name, quote in zip(axes, ("x_e", "y_e", "phi_e"), ("max_x_error", "max_y_error", "max_phi_error")):
        q = PAPER_QUOTES[quote]
        values = getattr(sim, name)
        level = q["value"] if q["signed"] else abs(q["value"]) * np.sign(values[np.argmax(np.abs(values))])
        ax.axhline(level, label=f"Sec. V: {q['printed']} {q['unit']}", color="k", linestyle=":",
                   linewidth=1.2)
        _quoted_time(ax, "error_convergence_time")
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
    axes[0].legend(loc="best", fontsize=7)
    axes[-1].set_xlabel(TIME_LABEL)
    axes[0].set_title(title)
    fig.tight_layout()
    return fig


def readings_errors(runs, group, t_max=None):
    """The tracking errors (14) of several runs ({label: Simulation}), one line each; `group`
    names the set of readings in the title, so that two such figures are never confused."""
    return _runs_plot(runs, (("x_e (m)", "x_e"), ("y_e (m)", "y_e"), ("phi_e (rad)", "phi_e")),
                      f"Tracking errors: {group}", t_max)


def readings_torques(runs, group, t_max=0.5):
    """tau_R and tau_L of several runs over the first t_max seconds (the start the paper quotes),
    with Sec. V's quoted torques; sampled runs as steps (their torques are held between samples)."""
    fig = _runs_plot(runs, (("tau_R (N m)", "tau_R"), ("tau_L (N m)", "tau_L")),
                     f"Wheel torques at the start: {group}", t_max, held=True)
    for ax, side in zip(fig.axes, ("tau_R", "tau_L")):
        quoted = [q for q in PAPER_QUOTES.values() if q["figure"] == 8 and q["key"].startswith(side)]
        ax.plot([q["time"] for q in quoted], [q["value"] for q in quoted], label="Sec. V's quotes",
                **QUOTED)
    fig.axes[0].legend(loc="best", fontsize=7)
    return fig


def settling_curves(curves, title="Settling time against the tolerance"):
    """Settling time against the tolerance, one line per run: {label: (tolerances, times)};
    Sec. V's two times (within the verdict's relative tolerance) and the range of tolerances a
    reader could mean (ddmr.reproduction.TOLERANCE_RANGE) marked."""
    fig, (ax,) = _figure(height=4.4)
    for i, (label, (tolerances, times)) in enumerate(curves.items()):
        style = ACTUAL if i == 0 else _style(i - 1)
        ax.plot(np.asarray(tolerances) * 1e3, times, label=label, **style)
    for quote in ("pose_agreement_time", "error_convergence_time"):
        q = PAPER_QUOTES[quote]
        ax.axhspan(q["value"] * (1 - RELATIVE_TOLERANCE), q["value"] * (1 + RELATIVE_TOLERANCE),
                   color="0.85", zorder=0)
        ax.axhline(q["value"], label=f"Sec. V: {q['printed']} s (Fig. {q['figure']})", **QUOTED_LINE)
    for bound in TOLERANCE_RANGE:
        ax.axvline(bound * 1e3, color="0.5", linestyle="--", linewidth=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("tolerance (mm for the position error, mrad for the heading)")
    ax.set_ylabel("settling time (s)")
    ax.set_title(title)
    ax.legend(loc="best", fontsize=7)
    fig.tight_layout()
    return fig


def readings_error_frames(sim, t_max=None):
    """One run's tracking error in each frame and sign of ddmr.reproduction.ERROR_VIEWS."""
    fig, axes = _figure(3)
    keep = sim.t <= (t_max if t_max is not None else np.inf)
    for i, (view, errors) in enumerate(ERROR_VIEWS.items()):
        style = ACTUAL if i == 0 else _style(i - 1)
        for ax, values in zip(axes, errors(sim)):
            ax.plot(sim.t[keep], np.asarray(values)[keep], label=view, **style)
    for ax, ylabel in zip(axes, ("error in x (m)", "error in y (m)", "error in phi (rad)")):
        ax.set_ylabel(ylabel)
    axes[0].legend(loc="best", fontsize=7)
    axes[-1].set_xlabel(TIME_LABEL)
    axes[0].set_title("Tracking error of the main scenario in each frame and sign")
    fig.tight_layout()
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

#: The first 2 s of Figs 4-9, where the transient (and every quoted number) lives.
TRANSIENT = 2.0
TRANSIENT_FIGURES = {f"{name}_0-2s": (lambda sim, f=function: f(sim, t_max=TRANSIENT))
                     for name, function in MAIN_FIGURES.items() if name != "fig3_path"}
