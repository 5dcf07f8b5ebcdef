"""ddmr.figures: every figure function returns a figure with labelled axes and a legend."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

from ddmr import figures  # noqa: E402
from ddmr.simulate import simulate, simulate_sampled  # noqa: E402


@pytest.fixture(scope="module")
def runs():
    return simulate(t_final=0.5), simulate(t_final=0.5, law="printed"), \
        simulate_sampled(t_final=0.5, step=1e-2)


def _check(fig, n_axes):
    try:
        assert isinstance(fig, matplotlib.figure.Figure)
        axes = fig.get_axes()
        assert len(axes) == n_axes
        for ax in axes:
            assert ax.get_ylabel(), "an axes without a y label"
            assert "(" in ax.get_ylabel(), f"no unit in {ax.get_ylabel()!r}"
        assert "(" in axes[-1].get_xlabel(), "no unit on the x axis"
        assert any(ax.get_legend() is not None for ax in axes), "no legend"
        assert all(ax.get_lines() for ax in axes)
    finally:
        plt.close(fig)


@pytest.mark.parametrize("name, n_axes", [
    ("fig3_path", 1), ("fig4_coordinates", 3), ("fig5_linear_velocity", 1),
    ("fig6_angular_velocity", 1), ("fig7_control_input", 2), ("fig8_wheel_torques", 1),
    ("fig9_tracking_errors", 3),
])
def test_main_figures(runs, name, n_axes):
    main, printed, _ = runs
    draw = figures.MAIN_FIGURES[name]
    _check(draw(main), n_axes)
    fig = draw(main, others=[("printed (27)", printed)])
    labels = [t.get_text() for ax in fig.get_axes() if ax.get_legend() for t in ax.get_legend().get_texts()]
    assert any("printed (27)" in label for label in labels)
    _check(fig, n_axes)


def test_every_main_figure_has_a_function():
    assert list(figures.MAIN_FIGURES) == ["fig3_path", "fig4_coordinates", "fig5_linear_velocity",
                                          "fig6_angular_velocity", "fig7_control_input",
                                          "fig8_wheel_torques", "fig9_tracking_errors"]


def test_readings_figures(runs):
    main, printed, sampled = runs
    named = {"main": main, "printed (27)": printed, "sampled": sampled}
    _check(figures.readings_errors(named, "a group"), 3)
    _check(figures.readings_torques(named, "a group", t_max=0.3), 2)
    _check(figures.readings_error_frames(main), 3)
    titles = {figures.readings_errors(named, g).axes[0].get_title() for g in ("one", "two")}
    assert len(titles) == 2                      # two groups are never given the same title
    plt.close("all")


def _quoted_marks(fig):
    """(x, y) of the markers drawn in the quoted style."""
    return [(tuple(line.get_xdata()), tuple(line.get_ydata())) for ax in fig.get_axes()
            for line in ax.get_lines() if line.get_marker() == figures.QUOTED["marker"]]


def test_quotes_are_marked_where_sec_v_puts_them(runs):
    from ddmr.paper import PAPER_QUOTES
    main = runs[0]
    fig = figures.fig8_wheel_torques(main)
    (times, values), = _quoted_marks(fig)
    assert sorted(zip(times, values)) == sorted((q["time"], q["value"]) for q in PAPER_QUOTES.values()
                                                if q["figure"] == 8)
    plt.close(fig)
    fig = figures.fig9_tracking_errors(main)
    levels = [line.get_ydata()[0] for ax in fig.get_axes() for line in ax.get_lines()  # axhline
              if list(line.get_xdata()) == [0, 1] and line.get_ydata()[0] == line.get_ydata()[-1]]
    plt.close(fig)
    assert PAPER_QUOTES["max_x_error"]["value"] in levels and PAPER_QUOTES["max_y_error"]["value"] in levels


def test_transient_figures_stop_at_two_seconds(runs):
    main = simulate(t_final=3.0)
    for name, draw in figures.TRANSIENT_FIGURES.items():
        fig = draw(main)
        data_end = max(max(line.get_xdata()) for ax in fig.get_axes() for line in ax.get_lines()
                       if len(line.get_xdata()) > 2)
        assert data_end <= figures.TRANSIENT, name
        plt.close(fig)
