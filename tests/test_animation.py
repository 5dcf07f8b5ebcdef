"""ddmr.animation: the robot drawn to scale, where the run puts it, in a byte-stable GIF."""
import math
import types

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from PIL import Image  # noqa: E402

from ddmr import TABLE_I, animation  # noqa: E402
from ddmr.codegen import LoopConfig  # noqa: E402


def _run(t_final=2.0, plant_point="C"):
    """A stand-in for a Simulation: the robot drives along y = 0.5 x, the reference 0.7 m above."""
    t = np.linspace(0.0, t_final, int(round(t_final / 1e-3)) + 1)
    phi = np.full_like(t, math.atan2(0.5, 1.0))
    x, y = 0.8 * t, 0.4 * t
    return types.SimpleNamespace(t=t, x=x, y=y, phi=phi, x_r=x, y_r=y + 0.7, phi_r=phi + 1.0,
                                 params=TABLE_I, loop=LoopConfig(plant_point=plant_point))


def test_shapes_at_the_origin_heading_along_x():
    L, R, d = TABLE_I.L, TABLE_I.R, TABLE_I.d
    s = animation.robot_shapes(0.0, 0.0, 0.0, TABLE_I)
    for name, side in (("left_wheel", +1), ("right_wheel", -1)):
        wheel = s[name]
        assert np.allclose(wheel.mean(axis=0), [0.0, side * L])
        assert np.isclose(np.ptp(wheel[:, 0]), 2 * R)  # 2R long, along the heading
        assert np.isclose(np.ptp(wheel[:, 1]), animation.WHEEL_WIDTH_RATIO * R)
    assert np.allclose(s["A"], [[d, 0.0]])
    assert np.allclose(np.hypot(*s["body"].T), L)


def test_shapes_turned_a_quarter_and_moved():
    L, R, d = TABLE_I.L, TABLE_I.R, TABLE_I.d
    s = animation.robot_shapes(1.0, 2.0, math.pi / 2, TABLE_I)
    # Heading +y: the right wheel is on the +x side, and a wheel is 2R long in y.
    assert np.allclose(s["right_wheel"].mean(axis=0), [1.0 + L, 2.0])
    assert np.allclose(s["left_wheel"].mean(axis=0), [1.0 - L, 2.0])
    assert np.isclose(np.ptp(s["right_wheel"][:, 1]), 2 * R)
    assert np.allclose(s["A"], [[1.0, 2.0 + d]])


def test_shapes_reject_a_non_finite_pose():
    with pytest.raises(ValueError, match="phi must be finite"):
        animation.robot_shapes(0.0, 0.0, float("nan"), TABLE_I)


def test_axle_midpoint_of_a_run_that_tracks_A():
    run = _run(plant_point="A")
    x, y, phi = animation.axle_midpoint(run, 500)
    assert np.isclose(x, run.x[500] - TABLE_I.d * math.cos(phi))
    assert np.isclose(y, run.y[500] - TABLE_I.d * math.sin(phi))
    assert animation.axle_midpoint(_run(), 500)[:2] == (run.x[500], run.y[500])


def test_frame_indices():
    run = _run(t_final=2.0)
    indices = animation.frame_indices(run, 0.5)
    assert np.allclose(run.t[indices], [0.0, 0.5, 1.0, 1.5, 2.0])
    for bad in (0, -0.1, float("inf"), "0.1", True):
        with pytest.raises(ValueError, match="step must be"):
            animation.frame_indices(run, bad)


def _pixel(fig, ax, x, y):
    """The RGB of the drawn figure at data point (x, y) of `ax`."""
    rgba = np.asarray(fig.canvas.buffer_rgba())
    col, row = ax.transData.transform((x, y))
    return rgba[int(round(rgba.shape[0] - row)), int(round(col)), :3] / 255


@pytest.mark.slow
def test_the_robot_is_drawn_where_the_run_puts_it():
    """Inside the base, off the C-A line, both panels show the base's colour; the reference's
    pose (an outline) stays white inside."""
    run = _run()
    fig, (whole, close), update, indices = animation.animation_figure(run)
    base = 0.35 * np.array(mcolors.to_rgb(animation.ROBOT_COLOR)) + 0.65
    try:
        for k in (0, len(indices) // 2, len(indices) - 1):
            update(k)
            fig.canvas.draw()
            i = indices[k]
            x, y, phi = run.x[i], run.y[i], run.phi[i]
            # Half-way from C towards the left wheel: inside the base, away from the C-A line.
            inside = (x - 0.5 * TABLE_I.L * math.sin(phi), y + 0.5 * TABLE_I.L * math.cos(phi))
            for ax in (whole, close):
                assert np.allclose(_pixel(fig, ax, *inside), base, atol=0.03), (k, ax.get_title())
            ref_inside = (run.x_r[i] - 0.5 * TABLE_I.L * math.sin(run.phi_r[i]),
                          run.y_r[i] + 0.5 * TABLE_I.L * math.cos(run.phi_r[i]))
            assert np.allclose(_pixel(fig, whole, *ref_inside), 1.0, atol=0.03)
    finally:
        plt.close(fig)


@pytest.mark.slow
def test_gif_frames_timing_white_background_and_same_bytes_twice(tmp_path):
    run = _run(t_final=2.0)
    first = animation.write_animation(run, tmp_path / "a.gif", step=0.5)
    second = animation.write_animation(run, tmp_path / "b.gif", step=0.5)
    assert first.read_bytes() == second.read_bytes()
    with Image.open(first) as gif:
        assert gif.n_frames == 5
        assert gif.info["duration"] == 500  # real time: 0.5 s of the run per frame
        assert gif.convert("RGB").getpixel((1, 1)) == (255, 255, 255)
        assert len(gif.getpalette()) // 3 <= animation.PALETTE_COLORS
    assert not list(tmp_path.glob("tmp*")), "the temporary file was left behind"


def test_write_animation_rejects_a_path_that_is_not_a_gif(tmp_path):
    with pytest.raises(ValueError, match="must end in .gif"):
        animation.write_animation(_run(), tmp_path / "robot.png")


def test_shared_palette_keeps_white_exact(tmp_path):
    """Frames nearly all light greys (as antialiasing makes), white only in a strip: median cut
    alone gives no exact white; the writer keeps the white exactly white."""
    fig = plt.figure(figsize=(2, 2), dpi=50)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_axis_off()
    shades = np.tile(np.linspace(0.9, 1.0, 64), (64, 1))
    image = ax.imshow(shades, cmap="gray", vmin=0, vmax=1, aspect="auto", extent=(0, 0.95, 0, 1))
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    path = tmp_path / "shades.gif"
    writer = animation.SharedPalettePillowWriter(fps=2, colors=8)
    with writer.saving(fig, path, 50):
        for shift in range(3):
            image.set_data(np.roll(shades, 8 * shift, axis=1))
            writer.grab_frame()
    plt.close(fig)
    with Image.open(path) as gif:
        assert gif.n_frames == 3
        for k in range(gif.n_frames):
            gif.seek(k)
            frame = gif.convert("RGB")
            assert frame.getpixel((frame.width - 1, 0)) == (255, 255, 255)


def test_each_frame_is_drawn_once(tmp_path, monkeypatch):
    """One Figure.draw per frame: the figure keeps no layout engine after tight_layout (a
    placeholder engine made savefig draw every frame twice)."""
    calls, draw = [], matplotlib.figure.Figure.draw

    def counted(fig, renderer):
        calls.append(fig)
        return draw(fig, renderer)
    monkeypatch.setattr(matplotlib.figure.Figure, "draw", counted)
    animation.write_animation(_run(t_final=2.0), tmp_path / "a.gif", step=0.5)
    assert len(calls) == 5
