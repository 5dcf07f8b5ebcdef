"""One figure style and one way to save figures, byte-identical on every run, into the folder
figures_dir() names.  (Text files are written by ddmr.files.write_text.)"""
from __future__ import annotations

import math
import os
import pathlib

import matplotlib
import matplotlib.pyplot as plt

from .files import atomic_path, file_in_the_way

__all__ = ["OUTPUT_VARIABLE", "figures_dir", "OKABE_ITO", "STYLE", "REFERENCE", "ACTUAL",
           "SECOND", "apply_style", "save_figure", "drop_layout_engine", "POSITION_DECIMALS",
           "LIMIT_DIGITS", "close"]

#: The environment variable that sends every file the notebooks write to a folder of the user's
#: choosing (make reproduce's runner and the test run set it; see figures_dir).
OUTPUT_VARIABLE = "DDMR_FIGURES_DIR"


def figures_dir(cwd=None) -> pathlib.Path:
    """Where the notebooks write their figures, tables and JSON files: $DDMR_FIGURES_DIR when it
    is set (``~`` expanded; relative to the working directory), else a figures/ folder in the
    working directory.  A blank variable (``DDMR_FIGURES_DIR=$UNSET``) or one naming a file is
    refused: either would send the files somewhere the user did not mean, perhaps a checkout's
    published figures/.

    ddmr looks for no checkout: whoever runs the notebooks of one says where its figures/ is
    (tools/run_notebooks.py, behind `make reproduce`, and the test run set the variable); a
    notebook run by hand writes beside itself.

    Parameters
    ----------
    cwd : str or pathlib.Path, optional
        The working directory to decide from; default the process's.

    Returns
    -------
    pathlib.Path
        The folder, absolute (it need not exist yet).

    Raises
    ------
    ValueError
        Naming DDMR_FIGURES_DIR, if it is set but blank, or it or a folder above it is a file.

    Examples
    --------
    >>> import os, tempfile
    >>> from unittest import mock
    >>> here = pathlib.Path(tempfile.mkdtemp()).resolve()
    >>> with mock.patch.dict(os.environ, {OUTPUT_VARIABLE: "out"}):
    ...     figures_dir(here).relative_to(here).as_posix()
    'out'
    >>> with mock.patch.dict(os.environ, {OUTPUT_VARIABLE: " "}):
    ...     figures_dir(here)
    Traceback (most recent call last):
    ...
    ValueError: DDMR_FIGURES_DIR is set but blank (' '): unset it, or name a folder
    """
    here = pathlib.Path(cwd or os.getcwd()).resolve()
    chosen = os.environ.get(OUTPUT_VARIABLE)
    if chosen is None:
        return here / "figures"
    if not chosen.strip():
        raise ValueError(f"{OUTPUT_VARIABLE} is set but blank ({chosen!r}): unset it, or name a "
                         f"folder")
    folder = (here / pathlib.Path(chosen).expanduser()).resolve()
    blocker = file_in_the_way(folder)
    if blocker is not None:
        raise ValueError(f"{OUTPUT_VARIABLE} = {chosen!r} is not a folder: {blocker} is a file")
    return folder


#: The Okabe-Ito palette (Okabe and Ito, "Color Universal Design", 2008): eight colours that stay
#: apart under the common colour-vision deficiencies and in greyscale print.
OKABE_ITO = {
    "blue": "#0072B2", "orange": "#E69F00", "green": "#009E73", "purple": "#CC79A7",
    "sky": "#56B4E9", "vermillion": "#D55E00", "yellow": "#F0E442", "black": "#000000",
}

#: The project's figure style: one look for every figure (reproduce/, extensions/, derivations/).
STYLE = {
    "figure.figsize": (6.4, 4.0),
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    # C0, C1, ... are the Okabe-Ito colours; yellow last (faint on white), vermillion reserved
    # for Sec. V's quoted times (ddmr.figures.QUOTED_TIME) and so late in the cycle.
    "axes.prop_cycle": matplotlib.cycler(color=[OKABE_ITO[c] for c in (
        "blue", "orange", "green", "purple", "sky", "black", "vermillion", "yellow")]),
    "legend.frameon": False,
    "legend.fontsize": 8,
    "lines.linewidth": 1.6,
    "font.size": 10,
    "figure.titlesize": 11,
    "axes.titlesize": 10,
    # mathtext in the labels ($\tau_R$, $\varphi_e$) set in the same sans-serif as the text
    "mathtext.fontset": "dejavusans",
    # A fixed salt makes the ids inside an SVG the same on every run.
    "svg.hashsalt": "ddmr",
    # Text as paths: the SVG then does not depend on the fonts of the reader's machine.
    "svg.fonttype": "path",
}

#: Line roles shared by every figure: the reference dashed near-black, the robot solid blue, a
#: second robot quantity (the left wheel, a second run) orange.
REFERENCE = {"color": "0.15", "linestyle": "--"}
#: The robot's line: solid blue.
ACTUAL = {"color": OKABE_ITO["blue"], "linestyle": "-"}
#: A second robot quantity (the left wheel, a second run): solid orange.
SECOND = {"color": OKABE_ITO["orange"], "linestyle": "-"}


def apply_style() -> None:
    """Use the project's style for figures made after this call."""
    matplotlib.rcParams.update(STYLE)


def save_figure(fig, name: str, directory=None) -> list[pathlib.Path]:
    """Save `fig` as `name`.svg and `name`.png with no dates or software stamps, atomically.

    The layout is fixed and rounded first, so that the bytes are the same on every run with the
    pinned matplotlib (``make reproduce`` leaves ``git status`` clean).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    name : str
        A bare file stem, such as ``"fig3_path"`` (no folder, no extension).
    directory : str or pathlib.Path, optional
        Where to write; default figures_dir().  Created if missing.

    Returns
    -------
    list of pathlib.Path
        The SVG's path and the PNG's.

    Raises
    ------
    ValueError
        If name is empty, holds a "/" or ends in .svg or .png, or directory (or a folder above
        it) is a file.
    """
    if not name or "/" in name or name.endswith((".svg", ".png")):
        raise ValueError(f"name must be a bare file stem such as 'fig3_path', got {name!r}")
    directory = pathlib.Path(directory) if directory is not None else figures_dir()
    blocker = file_in_the_way(directory)
    if blocker is not None:
        raise ValueError(f"directory {str(directory)!r} is not a folder: {blocker} is a file")
    directory.mkdir(parents=True, exist_ok=True)
    paths = [directory / f"{name}.svg", directory / f"{name}.png"]
    _steady(fig)
    with matplotlib.rc_context({"svg.hashsalt": STYLE["svg.hashsalt"]}):
        for path, kind, metadata in zip(paths, ("svg", "png"), ({"Date": None, "Creator": None},
                                                                 {"Software": None})):
            with atomic_path(path) as tmp, open(tmp, "wb") as handle:
                fig.savefig(handle, format=kind, metadata=metadata)
    return paths


#: Positions are rounded to this many decimals of the figure's size before saving (1e-6 of a
#: 1000-pixel figure is 1e-3 pixel), and axis limits to LIMIT_DIGITS significant figures of
#: their span.
POSITION_DECIMALS = 6
#: Significant figures of an axis's span its limits are rounded to.
LIMIT_DIGITS = 9


def _steady(fig):
    """Lay the figure out once, then round its axes' positions and stop further layout.

    The SVG names each clip path by a hash of its rectangle's exact coordinates, which the layout
    derives from the drawn data; the last bits of those change between CPUs (and with a 1e-12
    change of a simulation's start), and with them every clip-path id.  The axis limits, and with
    them the pixel of every tick, grid line and snapped marker, follow the data's last bits too.
    Rounded, they are the same numbers on every machine; what can still differ is the drawn data
    itself, below a thousandth of a pixel, which moves anti-aliased pixels by a level or two.
    """
    engine = fig.get_layout_engine()
    if engine is not None:   # the layout alone: a draw (even with the output off) costs as much again
        engine.execute(fig)
    drop_layout_engine(fig)
    for ax in fig.axes:
        ax.set_position([round(v, POSITION_DECIMALS) for v in ax.get_position().bounds])
        # Autoscaled limits follow the data's last bits, and with them every tick and grid line.
        for axis, get, set_ in ((ax.xaxis, ax.get_xlim, ax.set_xlim),
                                (ax.yaxis, ax.get_ylim, ax.set_ylim)):
            if axis.get_scale() == "linear":
                set_(*_round_limits(get()))


def drop_layout_engine(fig):
    """Take the figure's layout engine away once it has laid the figure out.

    matplotlib's own way, set_layout_engine("none"), leaves a placeholder engine, and savefig
    then draws the figure twice (a layout pass, discarded, then the drawing); with no engine it
    draws once, the same pixels and bytes.
    """
    with matplotlib.rc_context({"figure.autolayout": False, "figure.constrained_layout.use": False}):
        fig.set_layout_engine(None)   # None under these rcParams: no engine at all


def _round_limits(limits):
    """Axis limits rounded to LIMIT_DIGITS significant figures of their span."""
    low, high = limits
    span = abs(high - low)
    if not math.isfinite(span) or span == 0:
        return low, high
    decimals = LIMIT_DIGITS - 1 - math.floor(math.log10(span))
    return round(low, decimals), round(high, decimals)


def close(fig) -> None:
    """Close a figure that has been saved (frees memory in long notebooks)."""
    plt.close(fig)
