"""The figures of Sec. V (Figs 3-9, numbered as the text numbers them; erratum E18) and the
comparison figures of the readings, drawn from Simulation objects of ddmr.simulate.

Each fig* function takes the run to show and, optionally, `others`: a sequence of
(label, Simulation) drawn beside it; it returns a matplotlib Figure in the project's style
(ddmr.plotting).  Save with ddmr.plotting.save_figure(fig, name) under the keys of MAIN_FIGURES.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .plotting import ACTUAL, REFERENCE, apply_style
from .simulate import ERROR_VIEWS

#: Line styles of the extra runs drawn beside the main one.
_OTHER_STYLES = [{"color": c, "linestyle": ls, "linewidth": 1.2}
                 for c, ls in (("C1", "-"), ("C2", "-."), ("C3", ":"), ("C4", "-"), ("C5", "-."),
                               ("C6", ":"), ("C7", "-"), ("C8", "-."))]
TIME_LABEL = "t (s)"


def _figure(rows=1, height=None):
    apply_style()
    width, base = plt.rcParams["figure.figsize"]
    fig, axes = plt.subplots(rows, 1, sharex=rows > 1, squeeze=False,
                             figsize=(width, height or (base if rows == 1 else 2.0 + 1.7 * rows)))
    return fig, list(axes[:, 0])


def _style(i):
    return _OTHER_STYLES[i % len(_OTHER_STYLES)]


def _time_plot(sim, others, panels, title, reference_label="reference", label="robot"):
    """Panels: (y label, robot signal, reference signal or None).  One axes per panel."""
    fig, axes = _figure(len(panels))
    for ax, (ylabel, name, ref) in zip(axes, panels):
        if ref is not None:
            ax.plot(sim.t, getattr(sim, ref), label=reference_label, **REFERENCE)
        ax.plot(sim.t, getattr(sim, name), label=label, **ACTUAL)
        for i, (other_label, other) in enumerate(others):
            ax.plot(other.t, getattr(other, name), label=other_label, **_style(i))
        ax.set_ylabel(ylabel)
        ax.legend(loc="best", fontsize=8)
    axes[-1].set_xlabel(TIME_LABEL)
    axes[0].set_title(title)
    fig.tight_layout()
    return fig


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


def fig4_coordinates(sim, others=()):
    """Fig. 4: x, y and phi of the robot and of the reference against time."""
    return _time_plot(sim, others, [("x (m)", "x", "x_r"), ("y (m)", "y", "y_r"),
                                    ("phi (rad)", "phi", "phi_r")],
                      "Fig. 4: reference and actual coordinates")


def fig5_linear_velocity(sim, others=()):
    """Fig. 5: the reference linear velocity v_r and the robot's v."""
    return _time_plot(sim, others, [("v (m/s)", "v", "v_r")],
                      "Fig. 5: reference and actual linear velocities")


def fig6_angular_velocity(sim, others=()):
    """Fig. 6: the reference angular velocity omega_r and the robot's omega."""
    return _time_plot(sim, others, [("omega (rad/s)", "omega", "omega_r")],
                      "Fig. 6: reference and actual angular velocities")


def fig7_control_input(sim, others=()):
    """Fig. 7: the acceleration input u = (u1, u2) of (27)."""
    return _time_plot(sim, others, [("u1 (m/s$^2$)", "u1", None), ("u2 (rad/s$^2$)", "u2", None)],
                      "Fig. 7: control input u", label="robot")


def fig8_wheel_torques(sim, others=()):
    """Fig. 8: the wheel torques tau_R, tau_L of the torque law (11)."""
    fig, (ax,) = _figure()
    ax.plot(sim.t, sim.tau_R, label="tau_R (right)", **ACTUAL)
    ax.plot(sim.t, sim.tau_L, label="tau_L (left)", color="C1", linestyle="-")
    for i, (label, other) in enumerate(others):
        style = _style(i + 1)
        ax.plot(other.t, other.tau_R, label=f"tau_R, {label}", **style)
        ax.plot(other.t, other.tau_L, label=f"tau_L, {label}", **{**style, "linestyle": "--"})
    ax.set_xlabel(TIME_LABEL)
    ax.set_ylabel("torque (N m)")
    ax.set_title("Fig. 8: wheel torques")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    return fig


def fig9_tracking_errors(sim, others=()):
    """Fig. 9: the robot-frame tracking errors x_e, y_e, phi_e of (14)."""
    return _time_plot(sim, others, [("x_e (m)", "x_e", None), ("y_e (m)", "y_e", None),
                                    ("phi_e (rad)", "phi_e", None)],
                      "Fig. 9: tracking errors (robot frame, (14))", label="robot")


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


def readings_errors(runs, t_max=None):
    """The tracking errors (14) of several runs ({label: Simulation}), one line each."""
    return _runs_plot(runs, (("x_e (m)", "x_e"), ("y_e (m)", "y_e"), ("phi_e (rad)", "phi_e")),
                      "Readings of Sec. V: tracking errors", t_max)


def readings_torques(runs, t_max=0.5):
    """tau_R and tau_L of several runs over the first t_max seconds (the start the paper quotes);
    sampled runs as steps, since their torques are held between samples."""
    return _runs_plot(runs, (("tau_R (N m)", "tau_R"), ("tau_L (N m)", "tau_L")),
                      "Readings of Sec. V: wheel torques at the start", t_max, held=True)


def readings_error_frames(sim, t_max=None):
    """One run's tracking error in each frame and sign of ddmr.simulate.ERROR_VIEWS."""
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
    axes[0].set_title("Tracking error: frame and sign")
    fig.tight_layout()
    return fig


#: Figs 3-9 by file stem (the text's figure numbers): {name: function}.
MAIN_FIGURES = {
    "fig3_path": fig3_path,
    "fig4_coordinates": fig4_coordinates,
    "fig5_linear_velocity": fig5_linear_velocity,
    "fig6_angular_velocity": fig6_angular_velocity,
    "fig7_control_input": fig7_control_input,
    "fig8_wheel_torques": fig8_wheel_torques,
    "fig9_tracking_errors": fig9_tracking_errors,
}
