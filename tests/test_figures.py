"""ddmr.figures: every figure function returns a figure fit to print: labelled axes with units,
one legend outside the data, Sec. V's values in marks that cannot be confused, inside the frame."""
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

from ddmr import figures  # noqa: E402
from ddmr.codegen import LoopConfig  # noqa: E402
from ddmr.simulation import Sampling, simulate, simulate_sampled  # noqa: E402


@pytest.fixture(scope="module")
def runs():
    return simulate(t_final=0.5), simulate(t_final=0.5, loop=LoopConfig(law="printed")), \
        simulate_sampled(t_final=0.5, sampling=Sampling(step=1e-2))


def _check(fig, n_axes):
    try:
        assert isinstance(fig, matplotlib.figure.Figure)
        axes = fig.get_axes()
        assert len(axes) == n_axes
        for ax in axes:
            assert ax.get_ylabel(), "an axes without a y label"
            assert "(" in ax.get_ylabel(), f"no unit in {ax.get_ylabel()!r}"
        assert "(" in axes[-1].get_xlabel(), "no unit on the x axis"
        assert len(fig.legends) == 1, f"{len(fig.legends)} figure legends, not one"
        assert all(ax.get_legend() is None for ax in axes), "a legend inside an axes"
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
    labels = [t.get_text() for legend in fig.legends for t in legend.get_texts()]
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
    titles = {figures.readings_errors(named, g).get_suptitle() for g in ("one", "two")}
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


def test_transient_figures_show_the_transient_and_a_little_after(runs):
    main = simulate(t_final=3.0)
    for name, draw in figures.TRANSIENT_FIGURES.items():
        fig = draw(main)
        data_end = max(max(line.get_xdata()) for ax in fig.get_axes() for line in ax.get_lines()
                       if len(line.get_xdata()) > 2)
        assert figures.TRANSIENT < data_end <= figures.TRANSIENT_VIEW, name
        plt.close(fig)


# --- fit to print ------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def every_figure():
    """Every figure of ddmr.figures, drawn from the main scenario over its full 10 s (the
    views' limits depend on the run), and closed afterwards: [(name, Figure)]."""
    sim = simulate()
    named = {"main": sim, "printed (27)": simulate(loop=LoopConfig(law="printed"))}
    drawn = [(name, draw(sim)) for name, draw in {**figures.MAIN_FIGURES,
                                                 **figures.TRANSIENT_FIGURES}.items()]
    drawn += [("readings_errors", figures.readings_errors(named, "a group", t_max=3.0)),
              ("readings_torques", figures.readings_torques(named, "a group")),
              ("readings_error_frames", figures.readings_error_frames(sim, t_max=3.0))]
    yield drawn
    for _, fig in drawn:
        plt.close(fig)


def _marks(fig):
    """(axes, kind, line) of every mark of Sec. V's values: kind "time" (a vertical line),
    "level" (a horizontal line) or "point" (a QUOTED marker)."""
    found = []
    for ax in fig.get_axes():
        for line in ax.get_lines():
            x, y = list(line.get_xdata()), list(line.get_ydata())
            if line.get_marker() == figures.QUOTED["marker"]:
                found.append((ax, "point", line))
            elif len(x) == 2 and x[0] == x[1] and y == [0, 1]:
                found.append((ax, "time", line))
            elif len(y) == 2 and y[0] == y[1] and x == [0, 1]:
                found.append((ax, "level", line))
    return found


@pytest.mark.slow
def test_labels_are_the_papers_symbols_with_units(every_figure):
    for name, fig in every_figure:
        for ax in fig.get_axes():
            label = ax.get_ylabel()
            assert "$" in label and "(" in label, f"{name}: y label {label!r}"
        assert fig.get_axes()[-1].get_xlabel() in (figures.TIME_LABEL, "$x$ (m)"), name
        for text in [t.get_text() for t in fig.legends[0].get_texts()] + [fig.get_suptitle()]:
            prose = re.sub(r"\$[^$]*\$", "", text)
            assert "_" not in prose, f"{name}: a subscript outside mathematics in {text!r}"


@pytest.mark.slow
def test_one_legend_below_the_data(every_figure):
    for name, fig in every_figure:
        fig.canvas.draw()
        (legend,) = fig.legends
        box = legend.get_window_extent()
        for ax in fig.get_axes():
            assert not box.overlaps(ax.get_window_extent()), f"{name}: the legend covers an axes"
            assert box.y1 < ax.get_window_extent().y0, f"{name}: the legend is not below the axes"


def test_quoted_marks_cannot_be_confused():
    styles = [figures.QUOTED, figures.QUOTED_LEVEL, figures.QUOTED_TIME]
    assert len({s["color"] for s in styles[1:]}) == 2 and len({str(s["linestyle"]) for s in styles}) == 3
    reserved = figures.QUOTED_TIME["color"]
    assert reserved not in [s["color"] for s in figures._OTHER_STYLES] + [figures.DESIRED["color"]]


@pytest.mark.slow
def test_fig9_marks_each_kind_in_its_own_style(every_figure):
    for name, fig in every_figure:
        if not name.startswith("fig9"):
            continue
        kinds = {}
        for _, kind, line in _marks(fig):
            kinds.setdefault(kind, set()).add((line.get_color(), str(line.get_linestyle())))
        assert set(kinds) == {"level", "time"} and all(len(v) == 1 for v in kinds.values()), kinds
        (level_colour, level_dash), = kinds["level"]
        (time_colour, time_dash), = kinds["time"]
        assert level_colour != time_colour and level_dash != time_dash, (name, kinds)


def test_every_mark_lies_inside_its_frame(every_figure):
    """A mark at least 6 % of the span from the frame (matplotlib's own margin is 5 % of the
    data's span: a mark at the data's edge fails); a quoted time inside the data shown, 5 % of the
    data's span before its end (in a 0-2 s view the 2 s line must not end the data)."""
    for name, fig in every_figure:
        for ax, kind, line in _marks(fig):
            values = {"time": ([line.get_xdata()[0]], ()), "level": ((), [line.get_ydata()[0]]),
                      "point": (line.get_xdata(), line.get_ydata())}[kind]
            for limits, shown in zip((ax.get_xlim(), ax.get_ylim()), values):
                span = limits[1] - limits[0]
                for value in shown:
                    assert limits[0] + 0.06 * span <= value <= limits[1] - 0.06 * span, \
                        (name, kind, value, limits)
            if kind == "time":
                ends = [max(other.get_xdata()) for other in ax.get_lines() if len(other.get_xdata()) > 2]
                assert line.get_xdata()[0] <= max(ends) - 0.05 * max(ends), (name, max(ends))


def test_fig4_shows_the_heading_start(every_figure):
    fig = dict(every_figure)["fig4_coordinates"]
    heading = fig.get_axes()[2]
    (inset,) = heading.child_axes
    assert inset.get_xlim()[1] <= 1.0
    low, high = inset.get_ylim()
    assert low < -1.0 < 0.0 < high and high - low < 3.0   # the 1 rad gap fills the inset


def test_the_palette_is_okabe_ito():
    from ddmr.plotting import OKABE_ITO, STYLE
    cycle = [c["color"] for c in STYLE["axes.prop_cycle"]]
    assert sorted(cycle) == sorted(OKABE_ITO.values())
    assert OKABE_ITO == {"blue": "#0072B2", "orange": "#E69F00", "green": "#009E73",
                         "purple": "#CC79A7", "sky": "#56B4E9", "vermillion": "#D55E00",
                         "yellow": "#F0E442", "black": "#000000"}   # Okabe and Ito (2008)
