"""A schematic of the robot (the paper's Fig. 1, lost in conversion), drawn from ddmr's geometry.

geometry(params, pose)  the points the drawing shows, as numbers: A, C, the wheel centres P_R,
                        P_L and the robot's centre of mass G, from ddmr.kinematics.point_positions
                        with the lengths of `params`, for the pose (x_A, y_A, phi) of A
draw(params, pose)      a matplotlib Figure: the base, the wheels, the front castor, A, C, G,
                        P_R, P_L, the lengths d and L, the inertial frame {X_I, O, Y_I}, the robot
                        frame {X_R, C, Y_R} and the heading phi

Only the outline of the base and the castor are drawn freely (the paper gives neither); every
labelled point comes from the same expressions the model is derived from, so a change of the
geometry in ddmr changes the picture.  Save it with ddmr.plotting.save_figure.
"""
from __future__ import annotations

import math

import numpy as np
import sympy as sp

from . import kinematics as kin
from .parameters import TABLE_I, robot_parameters
from .plotting import OKABE_ITO, apply_style
from .symbols import L, R, d, m_a, m_w, phi, x, y

__all__ = ["POSE", "geometry", "draw"]

#: The pose (x_A, y_A, phi) drawn: A off the origin, heading 30 degrees.
POSE = (0.26, 0.17, math.pi / 6)
#: The base outline in the robot frame (forward along X_R, left along Y_R), m: not given by the paper.
_BASE = ((-0.06, -0.075), (0.13, -0.075), (0.16, -0.04), (0.16, 0.04), (0.13, 0.075), (-0.06, 0.075))
_CASTOR = (0.125, 0.0)  # the front free wheel


def geometry(params=TABLE_I, pose=POSE) -> dict:
    """{"A", "C", "P_R", "P_L", "G"}: 2-vectors (numpy) of the points, and "e", "n" (the heading
    and the unit vector to its left), for the pose (x_A, y_A, phi) of A."""
    robot_parameters("params", params)
    if len(pose) != 3 or not all(math.isfinite(float(p)) for p in pose):
        raise ValueError(f"pose must be three finite numbers (x_A, y_A, phi), got {pose!r}")
    values = {L: params.L, d: params.d, R: params.R, m_a: params.m_a, m_w: params.m_w,
              **dict(zip((x, y, phi), pose))}
    points = dict(kin.point_positions("A"))
    points["G"] = (m_a * points["A"] + m_w * (points["P_R"] + points["P_L"])) / (m_a + 2 * m_w)
    out = {name: np.array(sp.Matrix(p).xreplace(values), dtype=float).ravel() for name, p in points.items()}
    out["e"] = np.array([math.cos(pose[2]), math.sin(pose[2])])
    out["n"] = np.array([-math.sin(pose[2]), math.cos(pose[2])])
    return out


def _body(g, u, w):
    """The point u forward and w to the left of C."""
    return g["C"] + u * g["e"] + w * g["n"]


def _arrow(ax, start, end, label, offset, color="0.1", **text):
    ax.annotate("", xy=end, xytext=start,
                arrowprops=dict(arrowstyle="-|>", color=color, lw=1.0, shrinkA=0, shrinkB=0))
    ax.text(*(np.asarray(end) + offset), label, color=color, ha="center", va="center", **text)


def _dimension(ax, start, end, label, offset):
    ax.annotate("", xy=end, xytext=start,
                arrowprops=dict(arrowstyle="<->", color=OKABE_ITO["vermillion"], lw=0.9, shrinkA=0, shrinkB=0))
    ax.text(*((np.asarray(start) + np.asarray(end)) / 2 + offset), label, color=OKABE_ITO["vermillion"],
            ha="center", va="center")


def _draw_body(ax, g, params):
    from matplotlib.patches import Circle, Polygon

    outline = [_body(g, u, w) for u, w in _BASE]
    ax.add_patch(Polygon(outline, closed=True, facecolor="0.93", edgecolor="0.35", lw=1.0))
    for wheel in ("P_R", "P_L"):  # each wheel: 2R long along the heading, drawn 0.02 m wide
        c = g[wheel]
        corners = [c + su * params.R * g["e"] + sw * 0.01 * g["n"] for su, sw in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
        ax.add_patch(Polygon(corners, closed=True, facecolor="0.3", edgecolor="0.1", lw=0.8))
    ax.add_patch(Circle(_body(g, *_CASTOR), 0.008, facecolor="white", edgecolor="0.35", lw=0.8))
    ax.plot(*np.array([_body(g, -0.06, 0), _body(g, 0.16, 0)]).T, color="0.55", lw=0.6, ls="-.")
    ax.plot(*np.array([g["P_R"], g["P_L"]]).T, color="0.55", lw=0.6, ls="-.")  # the axle


def _draw_points(ax, g):
    for name, style, offset in (("A", dict(color=OKABE_ITO["blue"], marker="o"), (0.004, 0.014)),
                                ("C", dict(color="k", marker="o"), (-0.012, -0.014)),
                                ("G", dict(color=OKABE_ITO["orange"], marker="x"), (0.012, -0.016)),
                                ("P_R", dict(color="k", marker="."), (0.018, -0.014)),
                                ("P_L", dict(color="k", marker="."), (-0.022, 0.010))):
        ax.plot(*g[name], ms=5, ls="none", **style)
        label = {"P_R": "$P_R$", "P_L": "$P_L$"}.get(name, f"${name}$")
        ax.text(*(g[name] + np.array(offset)), label, ha="center", va="center", color=style["color"])


def _draw_frames(ax, g, pose):
    from matplotlib.patches import Arc

    origin = np.zeros(2)
    _arrow(ax, origin, (0.42, 0.0), "$X_I$", (0.0, -0.018))
    _arrow(ax, origin, (0.0, 0.34), "$Y_I$", (-0.02, 0.0))
    ax.text(-0.014, -0.014, "$O$", ha="center", va="center")
    _arrow(ax, g["C"], g["C"] + 0.2 * g["e"], "$X_R$", 0.02 * g["e"], color=OKABE_ITO["green"])
    _arrow(ax, g["C"], g["C"] + 0.13 * g["n"], "$Y_R$", 0.02 * g["n"], color=OKABE_ITO["green"])
    ax.plot(*np.array([g["C"], g["C"] + (0.2, 0.0)]).T, color=OKABE_ITO["green"], lw=0.7, ls=":")
    ax.add_patch(Arc(g["C"], 0.24, 0.24, theta1=0.0, theta2=math.degrees(pose[2]), color=OKABE_ITO["green"], lw=0.9))
    mid = pose[2] / 2
    ax.text(*(g["C"] + 0.14 * np.array([math.cos(mid), math.sin(mid)])), r"$\varphi$", color=OKABE_ITO["green"],
            ha="center", va="center")


def draw(params=TABLE_I, pose=POSE):
    """The schematic as a matplotlib Figure (lengths to scale, Table I's by default)."""
    import matplotlib.pyplot as plt

    g = geometry(params, pose)
    apply_style()
    fig, ax = plt.subplots(figsize=(6.0, 4.6))
    _draw_body(ax, g, params)
    _draw_frames(ax, g, pose)
    _draw_points(ax, g)
    _dimension(ax, g["C"] - 0.03 * g["n"], g["A"] - 0.03 * g["n"], "$d$", -0.014 * g["n"])
    _dimension(ax, g["C"] + 0.025 * g["e"], g["P_L"] + 0.025 * g["e"], "$L$", 0.012 * g["e"])
    ax.set_aspect("equal")
    ax.set_xlim(-0.04, 0.5)
    ax.set_ylim(-0.04, 0.42)
    ax.grid(False)
    ax.set_xlabel(r"$x$ (m)")
    ax.set_ylabel(r"$y$ (m)")
    ax.set_title(r"The robot: base, wheels, $A$, $C$, $G$; frames and heading $\varphi$", fontsize=10)
    fig.tight_layout()
    return fig
