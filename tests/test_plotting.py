"""Figures are saved byte-identically, with no dates or software stamps; an interrupted write leaves
the old file whole."""
import hashlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

from ddmr import plotting  # noqa: E402
from ddmr.plotting import apply_style, save_figure  # noqa: E402


def _draw_and_save(directory):
    apply_style()
    fig, ax = plt.subplots()
    ax.plot([0, 1, 2], [0, 1, 4], label="robot")
    ax.set_xlabel("t (s)")
    ax.legend()
    paths = save_figure(fig, "probe", directory)
    plt.close(fig)
    return {p.suffix: p.read_bytes() for p in paths}


@pytest.mark.slow
def test_two_saves_are_byte_identical(tmp_path):
    first = _draw_and_save(tmp_path / "a")
    second = _draw_and_save(tmp_path / "b")
    assert set(first) == {".svg", ".png"}
    for suffix in first:
        assert hashlib.sha256(first[suffix]).digest() == hashlib.sha256(second[suffix]).digest()


def test_no_stamps(tmp_path):
    files = _draw_and_save(tmp_path)
    assert b"<dc:date>" not in files[".svg"]
    assert b"Matplotlib v" not in files[".svg"]
    assert b"Software" not in files[".png"]


@pytest.mark.parametrize("bad", ["", "sub/name", "fig.png"])
def test_bad_names(tmp_path, bad):
    fig = plt.figure()
    with pytest.raises(ValueError, match="name"):
        save_figure(fig, bad, tmp_path)
    plt.close(fig)

# --- bad input, interruptions, odd installs -----------------------------------------------------

def test_an_interrupted_figure_write_leaves_the_old_file_whole(tmp_path, monkeypatch):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    old = plotting.save_figure(fig, "f", directory=tmp_path)
    before = [p.read_bytes() for p in old]

    def interrupted(self, handle, **kwargs):   # writes half a file, then Ctrl-C
        handle.write(b"<svg half")
        raise KeyboardInterrupt

    monkeypatch.setattr(type(fig), "savefig", interrupted)
    with pytest.raises(KeyboardInterrupt):
        plotting.save_figure(fig, "f", directory=tmp_path)
    assert [p.read_bytes() for p in old] == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.png", "f.svg"]   # no temporary left
    plt.close(fig)


def _counting_draws(monkeypatch):
    """A list that grows by one at every Figure.draw (savefig's layout pass included)."""
    calls, draw = [], matplotlib.figure.Figure.draw

    def counted(fig, renderer):
        calls.append(fig)
        return draw(fig, renderer)
    monkeypatch.setattr(matplotlib.figure.Figure, "draw", counted)
    return calls


def _constrained_save(directory):
    apply_style()
    fig, ax = plt.subplots(layout="constrained")
    ax.plot([0, 1, 2], [0, 1, 4])
    ax.set_ylabel(r"$\tau_R$ (N m)")
    paths = save_figure(fig, "probe", directory)
    plt.close(fig)
    return {p.suffix: p.read_bytes() for p in paths}


def test_a_laid_out_figure_is_drawn_once_per_file(tmp_path, monkeypatch):
    """The layout by its engine alone, then one drawing per file: with matplotlib's placeholder
    engine (set_layout_engine("none")) each savefig drew twice, and the layout pass was a draw
    with the output off, 5 draws in all."""
    calls = _counting_draws(monkeypatch)
    _constrained_save(tmp_path)
    assert len(calls) == 2


@pytest.mark.slow
def test_the_layout_engine_alone_gives_the_bytes_of_a_layout_drawn_whole(tmp_path):
    # the figures of the main scenario (Fig. 3's equal aspect among them), laid out as before:
    # drawn whole with the output off, the engine then dropped, so save_figure lays out nothing
    from ddmr import figures
    from ddmr.simulation import simulate
    sim = simulate(t_final=2.0)
    for name in ("fig3_path", "fig9_tracking_errors"):
        new, old = (figures.MAIN_FIGURES[name](sim) for _ in range(2))
        old.draw_without_rendering()
        plotting.drop_layout_engine(old)
        written = [save_figure(fig, name, tmp_path / label) for fig, label in ((new, "a"), (old, "b"))]
        plt.close(new)
        plt.close(old)
        assert [p.read_bytes() for p in written[0]] == [p.read_bytes() for p in written[1]], name


@pytest.mark.slow
def test_dropping_the_layout_engine_changes_no_byte(tmp_path, monkeypatch):
    dropped = _constrained_save(tmp_path / "dropped")
    monkeypatch.setattr(plotting, "drop_layout_engine", lambda fig: fig.set_layout_engine("none"))
    placeholder = _constrained_save(tmp_path / "placeholder")
    assert dropped == placeholder
