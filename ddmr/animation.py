"""The robot moving: an animated GIF of a closed-loop run, the robot drawn to scale with its wheels.

The dimensions come from the run's parameters (Table I for the main scenario): the wheels sit
L either side of the axle midpoint C and are 2R long; the centre of mass A is d ahead of C.
Table I gives no outline of the base and no wheel width, so two drawing choices are made here
and nowhere else: the base is a disc of radius L about C (through the wheel centres) and a wheel
is WHEEL_WIDTH_RATIO * R wide.

Two panels: the whole path (robot and reference to the same scale), and a close-up that follows
the robot, where the robot (solid) and the reference pose (dashed outline) can be told apart.
The GIF is written by matplotlib's Pillow writer into a temporary file and renamed into place;
with the pinned matplotlib and Pillow its bytes are the same on every run.
"""
from __future__ import annotations

import pathlib

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import PillowWriter
from matplotlib.patches import Polygon
from matplotlib.ticker import MultipleLocator
from PIL import Image

from .checks import positive
from .files import atomic_path
from .plotting import OKABE_ITO, apply_style, drop_layout_engine, figures_dir

__all__ = ["WHEEL_WIDTH_RATIO", "CLOSE_UP_HALF_WIDTH", "FRAME_STEP", "PALETTE_COLORS",
           "ROBOT_COLOR", "REFERENCE_COLOR", "WHEEL_COLOR", "axle_midpoint", "robot_shapes",
           "frame_indices", "SharedPalettePillowWriter", "animation_figure", "write_animation"]

#: A wheel's drawn width as a fraction of its radius R (Table I has no wheel width).
WHEEL_WIDTH_RATIO = 0.6
#: Points on the disc drawn for the base.
_DISC_POINTS = 48
#: Half the side of the close-up window, in multiples of L.
CLOSE_UP_HALF_WIDTH = 4.0
#: Default time between frames (s of simulated time) and the frame rate: real time.
FRAME_STEP = 0.1
#: Colours in the GIF's one palette (the figure has few: white, greys, blue, their blends).
PALETTE_COLORS = 32
#: The colours: the robot as the figures draw it (ddmr.plotting.ACTUAL), the reference dark grey.
ROBOT_COLOR = OKABE_ITO["blue"]
#: The reference's colour, dark grey.
REFERENCE_COLOR = "0.2"
#: The wheels' colour, near-black.
WHEEL_COLOR = "0.15"


def axle_midpoint(sim, i):
    """(x_C, y_C, phi) of run `sim` at grid index i.  The run's (x, y) is its tracked point:
    C in the main scenario, A when it was run with plant_point "A" (then C = A - d e_phi)."""
    x, y, phi = float(sim.x[i]), float(sim.y[i]), float(sim.phi[i])
    if sim.loop.plant_point == "A":
        d = sim.params.d
        x, y = x - d * np.cos(phi), y - d * np.sin(phi)
    return x, y, phi


def robot_shapes(x, y, phi, params):
    """The robot with its axle midpoint C at (x, y), heading phi: a dict of (n, 2) arrays.

    "body": the base's disc (radius L about C); "right_wheel", "left_wheel": rectangles 2R long
    along the heading, centred L to the right and left of C; "A": the centre of mass, d ahead.
    """
    for name, value in (("x", x), ("y", y), ("phi", phi)):
        if not np.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value!r}")
    c, s = np.cos(phi), np.sin(phi)
    forward, left = np.array([c, s]), np.array([-s, c])
    centre = np.array([x, y], dtype=float)
    L, R, d = params.L, params.R, params.d
    angles = np.linspace(0.0, 2 * np.pi, _DISC_POINTS, endpoint=False)
    body = centre + L * (np.cos(angles)[:, None] * forward + np.sin(angles)[:, None] * left)
    half_width = WHEEL_WIDTH_RATIO * R / 2
    corners = [(R, half_width), (-R, half_width), (-R, -half_width), (R, -half_width)]

    def wheel(side):
        hub = centre + side * L * left
        return np.array([hub + a * forward + b * left for a, b in corners])

    return {"body": body, "right_wheel": wheel(-1), "left_wheel": wheel(+1),
            "A": (centre + d * forward)[None, :]}


def frame_indices(sim, step=FRAME_STEP):
    """Grid indices of the frames: one every `step` seconds of the run, the last point included."""
    step = positive("step", step)
    times = np.arange(0.0, sim.t[-1] + step / 2, step)
    return np.unique(np.clip(np.searchsorted(sim.t, times - 1e-9), 0, len(sim.t) - 1))


class SharedPalettePillowWriter(PillowWriter):
    """matplotlib's Pillow writer, with every frame put on one palette before Pillow writes it.

    Pillow would give each frame its own palette; then nearly every pixel's index changes from
    frame to frame and each frame is stored whole (1.3 MB for the main scenario).  On one shared
    palette only the pixels that really change are stored.  The palette is Pillow's median cut of
    a sample of the frames; each pixel then takes its nearest palette colour, exactly (Pillow's
    own mapping rounds colours, which would turn the white background grey).  No dithering, so
    the GIF is the same on every run.
    """

    def __init__(self, *args, colors=PALETTE_COLORS, sample_every=10, **kwargs):
        super().__init__(*args, **kwargs)
        self.colors, self.sample_every = colors, sample_every

    def finish(self):
        # The frames as matplotlib gives them (RGBA); the alpha is dropped where a colour is read.
        frames = np.stack([np.asarray(frame if frame.mode == "RGBA" else frame.convert("RGBA"))
                           for frame in self._frames])
        rgb = frames[..., :3]
        montage = Image.fromarray(np.concatenate(list(rgb[:: self.sample_every]) + [rgb[-1]]))
        quantized = montage.quantize(colors=self.colors, method=Image.Quantize.MEDIANCUT,
                                     dither=Image.Dither.NONE)
        palette = np.array(quantized.getpalette()[: 3 * self.colors], dtype=int).reshape(-1, 3)
        # White is in every frame: make the entry nearest to it exactly white.
        palette[np.argmin(((palette - 255) ** 2).sum(axis=1))] = 255
        # Each distinct colour (its RGBA bytes read as one little-endian integer, the alpha
        # masked off) is matched once, not each pixel; the colours present are marked in a table
        # over all 2^24 (linear, where sorting the pixels to find them took a second), which
        # then maps each pixel to its entry.
        packed = frames.view("<u4")[..., 0] & 0xFFFFFF
        table = np.zeros(1 << 24, dtype=np.uint8)
        table[packed] = 1
        codes = np.flatnonzero(table)
        colours = np.stack([codes & 255, (codes >> 8) & 255, codes >> 16], axis=1)
        table[codes] = np.argmin(((colours[:, None, :] - palette[None]) ** 2).sum(axis=2), axis=1)
        indices = table[packed]
        shared = []
        for frame in indices:
            image = Image.frombytes("P", (frame.shape[1], frame.shape[0]), frame.tobytes())
            image.putpalette(palette.astype(np.uint8).ravel().tolist())
            shared.append(image)
        shared[0].save(self.outfile, save_all=True, append_images=shared[1:],
                       duration=int(round(1000 / self.fps)), loop=0)


class _Robot:
    """One robot drawn on one axes (base, wheels, and a line from C to A), moved by set_pose."""

    def __init__(self, ax, params, color, dashed=False):
        self.params = params
        style = dict(linestyle="--" if dashed else "-", linewidth=1.0)
        body = dict(facecolor="none" if dashed else color, edgecolor=color,
                    alpha=1.0 if dashed else 0.35)
        wheel = dict(facecolor="none" if dashed else WHEEL_COLOR, edgecolor=color if dashed else WHEEL_COLOR)
        self.patches = {"body": Polygon(np.zeros((3, 2)), closed=True, **body, **style),
                        "right_wheel": Polygon(np.zeros((4, 2)), closed=True, **wheel, **style),
                        "left_wheel": Polygon(np.zeros((4, 2)), closed=True, **wheel, **style)}
        for patch in self.patches.values():
            ax.add_patch(patch)
        self.heading, = ax.plot([], [], color=color, linewidth=1.0, **({"linestyle": "--"} if dashed else {}))

    def set_pose(self, x, y, phi):
        shapes = robot_shapes(x, y, phi, self.params)
        for name, patch in self.patches.items():
            patch.set_xy(shapes[name])
        self.heading.set_data([x, shapes["A"][0, 0]], [y, shapes["A"][0, 1]])


def animation_figure(sim, step=FRAME_STEP, dpi=72):
    """The figure and its update function: update(k) poses frame k (of frame_indices(sim, step)).

    Returns (fig, (whole, close), update, indices): the axes of the whole path and of the
    close-up.  The trail is the path of the run's tracked point (C in the main scenario); the
    reference is drawn as a robot whose axle midpoint is the reference point.
    """
    apply_style()
    indices = frame_indices(sim, step)
    fig, (whole, close) = plt.subplots(1, 2, figsize=(7.2, 3.6), dpi=dpi,
                                       gridspec_kw={"width_ratios": [1.25, 1]})
    for ax in (whole, close):
        ax.plot(sim.x_r, sim.y_r, color=REFERENCE_COLOR, linestyle="--", linewidth=1.0)
        ax.set_aspect("equal")
    whole.set_xlabel(r"$x$ (m)")
    whole.set_ylabel(r"$y$ (m)")
    # Ticks every metre: fewer labels to lay out in every frame.
    whole.xaxis.set_major_locator(MultipleLocator(1.0))
    whole.yaxis.set_major_locator(MultipleLocator(1.0))
    margin = 0.25
    whole.set_xlim(min(sim.x.min(), sim.x_r.min()) - margin, max(sim.x.max(), sim.x_r.max()) + margin)
    whole.set_ylim(min(sim.y.min(), sim.y_r.min()) - margin, max(sim.y.max(), sim.y_r.max()) + margin)
    half = CLOSE_UP_HALF_WIDTH * sim.params.L
    whole.set_title("the path, to scale", fontsize=9)
    close.set_title(f"following the robot: a {2 * half:g} m square", fontsize=9)
    # The close-up moves every frame: no ticks or grid to redraw (and to re-encode in the GIF).
    close.grid(False)
    close.set_xticks([])
    close.set_yticks([])
    close.set_xlabel("robot (solid), reference (dashed)")
    for spine in close.spines.values():
        spine.set_visible(True)
    trails = [ax.plot([], [], color=ROBOT_COLOR, linewidth=1.2)[0] for ax in (whole, close)]
    robots = [_Robot(ax, sim.params, ROBOT_COLOR) for ax in (whole, close)]
    references = [_Robot(ax, sim.params, REFERENCE_COLOR, dashed=True) for ax in (whole, close)]
    clock = whole.text(0.02, 0.97, "", transform=whole.transAxes, va="top", fontsize=9)
    fig.tight_layout()
    drop_layout_engine(fig)   # each frame then drawn once, not twice

    def update(k):
        i = indices[k]
        x_C, y_C, heading = axle_midpoint(sim, i)
        for trail, robot, reference in zip(trails, robots, references):
            trail.set_data(sim.x[: i + 1], sim.y[: i + 1])
            robot.set_pose(x_C, y_C, heading)
            reference.set_pose(float(sim.x_r[i]), float(sim.y_r[i]), float(sim.phi_r[i]))
        close.set_xlim(x_C - half, x_C + half)
        close.set_ylim(y_C - half, y_C + half)
        clock.set_text(f"$t$ = {sim.t[i]:.1f} s")

    return fig, (whole, close), update, indices


def write_animation(sim, path=None, step=FRAME_STEP, dpi=72):
    """Write the GIF of run `sim` (one frame every `step` s, played in real time); return its path.

    Default path: figures/robot_animation.gif.  Written to a temporary file beside it and renamed,
    so an interrupted run never leaves half a GIF.
    """
    path = pathlib.Path(path) if path is not None else figures_dir() / "robot_animation.gif"
    if path.suffix != ".gif":
        raise ValueError(f"path must end in .gif, got {str(path)!r}")
    with matplotlib.rc_context():
        fig, _, update, indices = animation_figure(sim, step, dpi)
        writer = SharedPalettePillowWriter(fps=1.0 / step)
        try:
            with atomic_path(path) as temporary, writer.saving(fig, temporary, dpi):
                for k in range(len(indices)):
                    update(k)
                    writer.grab_frame()
        finally:
            plt.close(fig)
    return path
