"""One figure style and one way to save figures, byte-identical on every run."""
from __future__ import annotations

import os
import pathlib
import tempfile

import matplotlib
import matplotlib.pyplot as plt

#: Where the reproduction writes its figures (the repository's figures/ folder).
FIGURES_DIR = pathlib.Path(__file__).resolve().parent.parent / "figures"

#: The project's figure style: one look for every figure.
STYLE = {
    "figure.figsize": (6.4, 4.0),
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "legend.frameon": False,
    "lines.linewidth": 1.6,
    "font.size": 10,
    # A fixed salt makes the ids inside an SVG the same on every run.
    "svg.hashsalt": "ddmr",
    # Text as paths: the SVG then does not depend on the fonts of the reader's machine.
    "svg.fonttype": "path",
}

#: Colours: reference dashed grey-black, robot solid blue, a second robot quantity orange.
REFERENCE = {"color": "0.2", "linestyle": "--"}
ACTUAL = {"color": "C0", "linestyle": "-"}


def apply_style() -> None:
    """Use the project's style for figures made after this call."""
    matplotlib.rcParams.update(STYLE)


def save_figure(fig, name: str, directory=None) -> list[pathlib.Path]:
    """Save `fig` as `name`.svg and `name`.png with no dates or software stamps.

    Returns the two paths.  The bytes are the same on every run with the pinned
    matplotlib, so `make reproduce` leaves `git status` clean.
    """
    if not name or "/" in name or name.endswith((".svg", ".png")):
        raise ValueError(f"name must be a bare file stem such as 'fig3_path', got {name!r}")
    directory = pathlib.Path(directory) if directory is not None else FIGURES_DIR
    directory.mkdir(parents=True, exist_ok=True)
    paths = [directory / f"{name}.svg", directory / f"{name}.png"]
    with matplotlib.rc_context({"svg.hashsalt": STYLE["svg.hashsalt"]}):
        fig.savefig(paths[0], format="svg", metadata={"Date": None, "Creator": None})
        fig.savefig(paths[1], format="png", metadata={"Software": None})
    return paths


def write_text(path, text: str) -> pathlib.Path:
    """Write `text` to `path` through a temporary file in the same folder, renamed into place, so
    that an interrupt leaves either the old file or the new one, never half of one."""
    path = pathlib.Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as handle:
            handle.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise
    return path


def close(fig) -> None:
    """Close a figure that has been saved (frees memory in long notebooks)."""
    plt.close(fig)
