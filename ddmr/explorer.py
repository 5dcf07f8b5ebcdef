"""Sliders over a robot's gains, its initial heading error and the floor's mu (ipywidgets): the
notebook extensions/08_your_robot.ipynb's widget.

Each change re-runs the loop through the command line's own functions (ddmr.report.run_robot,
ddmr.verdicts) and redraws the path and the wheel torques; the friction and settling verdicts
follow.  ipywidgets and matplotlib are imported here, not by the command line.
"""
from __future__ import annotations

import dataclasses
import io
import itertools
import types

import numpy as np

from .plotting import ACTUAL, REFERENCE, SECOND, apply_style
from .report import run_robot
from .robot_file import GAIN_KEYS
from .verdicts import friction_need, friction_verdict, settling_verdict

__all__ = ["HEADING_RANGE", "with_settings", "path_and_torques", "Explorer", "explorer"]

#: The widget's model ids, counted: a notebook that shows the widget stores the same id on every
#: run (a random one would change the committed notebook's bytes each time it is run).
_MODEL_IDS = (f"ddmr-explorer-{n}" for n in itertools.count(1))

#: The initial heading error phi_e(0) = phi_r(0) - phi(0) the slider spans (rad): inside
#: (-pi, pi), where the error pose's heading lives.
HEADING_RANGE = (-3.0, 3.0)


def with_settings(robot, gains=None, heading_error=None, mu=None):
    """A RobotFile like `robot` with other gains ({k1: ...}), initial heading error
    phi_e(0) (the robot's phi moved, the reference's kept) or floor mu.

    Examples
    --------
    >>> from ddmr.robot_file import robot_from_tables
    >>> robot = with_settings(robot_from_tables({}), {"k1": 2.0}, heading_error=0.5, mu=0.8)
    >>> robot.params.k1, robot.start["phi"], robot.mu
    (2.0, -1.5, 0.8)
    """
    params = dataclasses.replace(robot.params, **(gains or {}))
    start = dict(robot.start)
    if heading_error is not None:
        start["phi"] = start["phi_r"] - float(heading_error)
    return dataclasses.replace(robot, params=params, start=types.MappingProxyType(start),
                               mu=robot.mu if mu is None else float(mu))


def path_and_torques(sim, title):
    """The path (x_r, y_r), (x, y) and the wheel torques of a run, side by side: a Figure."""
    import matplotlib.pyplot as plt

    apply_style()
    fig, (path, torques) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
    path.plot(sim.x_r, sim.y_r, label=r"reference $(x_r, y_r)$", **REFERENCE)
    path.plot(sim.x, sim.y, label=r"robot $(x, y)$", **ACTUAL)
    path.set_xlabel(r"$x$ (m)")
    path.set_ylabel(r"$y$ (m)")
    path.set_aspect("equal", adjustable="datalim")
    path.legend(loc="best")
    torques.plot(sim.t, sim.tau_R, label=r"$\tau_R$ (right wheel)", **ACTUAL)
    torques.plot(sim.t, sim.tau_L, label=r"$\tau_L$ (left wheel)", **SECOND)
    torques.set_xlabel(r"$t$ (s)")
    torques.set_ylabel(r"$\tau$ (N m)")
    torques.legend(loc="best")
    fig.suptitle(title)
    return fig


@dataclasses.dataclass(eq=False)
class Explorer:
    """The widget and what a test needs to reach: its sliders, its figure, its update.

    Attributes
    ----------
    widget : ipywidgets.Widget
        What the notebook displays.
    sliders : dict
        {"k1".."k4", "heading_error", "mu": ipywidgets.FloatSlider}.
    figure : matplotlib.figure.Figure
        The path and the torques of the current settings, redrawn in place.
    verdicts : ipywidgets.HTML
        The friction and settling verdicts of the current settings.
    image : ipywidgets.Image
        The figure as the widget shows it (PNG): no display message, so a notebook run without a
        browser stores no figure of it.
    robot : ddmr.robot_file.RobotFile
        The current settings.
    """

    widget: object
    sliders: dict
    figure: object
    verdicts: object
    image: object
    robot: object

    def update(self, change=None):
        """Re-run the loop with the sliders' values, redraw, and show the verdicts."""
        values = {name: slider.value for name, slider in self.sliders.items()}
        self.robot = with_settings(self.robot, {k: values[k] for k in GAIN_KEYS},
                                   values["heading_error"], values["mu"])
        sim = run_robot(self.robot)
        (path, torques) = self.figure.axes
        path.lines[0].set_data(sim.x_r, sim.y_r)
        path.lines[1].set_data(sim.x, sim.y)
        torques.lines[0].set_data(sim.t, sim.tau_R)
        torques.lines[1].set_data(sim.t, sim.tau_L)
        for ax in (path, torques):
            ax.relim()
            ax.autoscale_view()
        from .summary import key_numbers
        settle = settling_verdict(key_numbers(sim), self.robot.start["t_final"])
        friction = friction_verdict(friction_need(sim), self.robot.mu)
        self.verdicts.value = "".join(
            f"<p><b>{v.topic}: {v.verdict}</b>: {v.numbers}</p>" for v in (settle, friction))
        png = io.BytesIO()
        self.figure.savefig(png, format="png", dpi=80)
        self.image.value = png.getvalue()


def explorer(robot):
    """Sliders over a robot's gains k1..k4 (from a fifth to four times the file's), its initial
    heading error and mu, with the path, the torques and two verdicts redrawn on each change.

    Parameters
    ----------
    robot : ddmr.robot_file.RobotFile
        The starting point (read_robot_file()).

    Returns
    -------
    Explorer
    """
    import ipywidgets as widgets
    import matplotlib.pyplot as plt

    style = {"description_width": "11em"}
    layout = widgets.Layout(width="34em")
    sliders = {k: widgets.FloatSlider(value=getattr(robot.params, k), min=getattr(robot.params, k) / 5,
                                      max=4 * getattr(robot.params, k), step=0.05,
                                      description=f"gain {k} (1/s)", style=style, layout=layout,
                                      continuous_update=False)
               for k in GAIN_KEYS}
    heading = robot.start["phi_r"] - robot.start["phi"]
    sliders["heading_error"] = widgets.FloatSlider(
        value=float(np.clip(heading, *HEADING_RANGE)), min=HEADING_RANGE[0], max=HEADING_RANGE[1],
        step=0.05, description="heading error φ_e(0) (rad)", style=style, layout=layout,
        continuous_update=False)
    sliders["mu"] = widgets.FloatSlider(
        value=robot.mu if robot.mu is not None else 0.8, min=0.05, max=6.0, step=0.05,
        description="floor friction μ", style=style, layout=layout, continuous_update=False)
    sim = run_robot(robot)
    figure = path_and_torques(sim, f"{robot.name.rsplit('/', 1)[-1]}: path and wheel torques")
    plt.close(figure)   # shown as the image widget's PNG only
    image, verdicts = widgets.Image(format="png"), widgets.HTML()
    box = widgets.VBox([*sliders.values(), verdicts, image], model_id=next(_MODEL_IDS))
    explorer_ = Explorer(box, sliders, figure, verdicts, image, robot)
    for slider in sliders.values():
        slider.observe(explorer_.update, names="value")
    explorer_.update()
    return explorer_
