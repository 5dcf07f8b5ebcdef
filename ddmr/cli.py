"""The command line: ``ddmr run [ROBOT.toml] --out DIR`` (also ``python -m ddmr run ...``).

It reads the robot file (ddmr.robot_file), runs its robot through the paper's loop and writes
the report into DIR.  Everything is checked and computed before the first file is written: a bad
file or a bad DIR gets one line on stderr and exit status 2, and DIR is left as it was.

The rules for DIR, so that no file of the user's is ever lost:

- DIR is created if it is missing;
- an existing DIR must be empty or a previous report of this command (it holds MARKER, which
  this command writes first); anything else is refused, and nothing in it is ever deleted;
- a DIR inside a checkout's figures/ (where the published figures live) is refused;
- each file is replaced atomically (ddmr.files.atomic_path): an interrupt leaves the old file or
  the new one, never half of one.
"""
from __future__ import annotations

import argparse
import contextlib
import pathlib
import sys

from .files import atomic_path

__all__ = ["MARKER", "EXIT_BAD_INPUT", "OutputFolderError", "published_figures", "output_folder",
           "write_files", "progress", "parser", "NO_FILE", "write_report", "main"]

#: The file that marks a folder as a report of `ddmr run`: only such a folder (or an empty one)
#: is written into.
MARKER = ".ddmr-run"
_MARKER_TEXT = ("This folder is a report of `ddmr run`. Running it again with --out here replaces "
                "the files it wrote; nothing else in the folder is touched.\n")
#: The exit status of a bad robot file, a bad --out, or a bad command line (argparse's too).
EXIT_BAD_INPUT = 2


class OutputFolderError(ValueError):
    """An --out folder the command refuses to write into, saying why."""


def published_figures(path):
    """The figures/ folder of a checkout of this repository that holds `path`, or None.

    A checkout is a folder with paper_errata.md and figures/ side by side; path counts as inside
    figures/ if it, or a folder above it, is that figures/ (symbolic links resolved first).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> root = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (root / "paper_errata.md").write_text("")
    >>> (root / "figures").mkdir()
    >>> published_figures(root / "figures" / "mine") == (root / "figures").resolve()
    True
    >>> published_figures(root / "mine") is None
    True
    """
    path = pathlib.Path(path).expanduser().resolve()
    for folder in (path, *path.parents):
        if folder.name == "figures" and (folder.parent / "paper_errata.md").is_file():
            return folder
    return None


def output_folder(out):
    """The --out folder, if the command may write its report there.

    Parameters
    ----------
    out : str or pathlib.Path
        The folder as the user gave it.

    Returns
    -------
    pathlib.Path
        The folder, absolute, symbolic links resolved (it need not exist yet).

    Raises
    ------
    OutputFolderError
        If out is not a folder, is inside a checkout's figures/, or is a folder with files in
        it that is not a previous report of this command (no MARKER).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> output_folder(folder / "new") == (folder / "new").resolve()
    True
    >>> _ = (folder / "notes.txt").write_text("mine")
    >>> output_folder(folder)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ddmr.cli.OutputFolderError: --out ...: the folder has files and is not a report of ddmr run ...
    """
    folder = pathlib.Path(out).expanduser().resolve()
    if folder.exists() and not folder.is_dir():
        raise OutputFolderError(f"--out {out}: not a folder")
    figures = published_figures(folder)
    if figures is not None:
        raise OutputFolderError(f"--out {out}: inside the checkout's published figures "
                                f"({figures}); choose a folder outside it")
    if folder.is_dir() and not (folder / MARKER).is_file() and any(folder.iterdir()):
        raise OutputFolderError(f"--out {out}: the folder has files and is not a report of ddmr "
                                f"run (it has no {MARKER}); choose a new or an empty folder")
    return folder


def write_files(folder, files):
    """Write a report's files into a folder output_folder() accepted: MARKER first, then each file
    through ddmr.files.atomic_path.

    Parameters
    ----------
    folder : pathlib.Path
        The folder (created if missing).
    files : dict
        {file name: write(path)}, each writing its file whole to the temporary path it is given.

    Returns
    -------
    list of pathlib.Path
        The files written, MARKER first.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> folder = pathlib.Path(tempfile.mkdtemp()) / "report"
    >>> [p.name for p in write_files(folder, {"a.txt": lambda p: p.write_text("1")})]
    ['.ddmr-run', 'a.txt']
    """
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for name, write in {MARKER: lambda path: path.write_text(_MARKER_TEXT), **files}.items():
        with atomic_path(folder / name) as tmp:
            write(tmp)
        written.append(folder / name)
    return written


@contextlib.contextmanager
def progress(total, stream=None):
    """A progress bar over `total` steps on a terminal (tqdm), and nothing when stream is not one.

    Parameters
    ----------
    total : int
        The number of steps.
    stream : file, optional
        Where the bar goes; default sys.stderr.

    Yields
    ------
    callable
        step(description): the step described starts (the one before it is done).

    Examples
    --------
    >>> import io
    >>> with progress(2, io.StringIO()) as step:   # not a terminal: silent
    ...     step("simulating")
    ...     step("writing")
    """
    stream = sys.stderr if stream is None else stream
    if not (hasattr(stream, "isatty") and stream.isatty()):
        yield lambda description: None
        return
    from tqdm import tqdm   # only on a terminal

    with tqdm(total=total, file=stream, leave=False, unit="step", mininterval=0) as bar:
        started = []

        def step(description):
            if started:
                bar.update(1)
            started.append(description)
            bar.set_description(description)
        yield step
        bar.update(total - bar.n)


def parser():
    """The command line's parser: ``ddmr run [ROBOT.toml] --out DIR``."""
    top = argparse.ArgumentParser(
        prog="ddmr",
        description="The paper's model and controller (Mao and Dai) for your own robot.")
    commands = top.add_subparsers(dest="command", required=True, metavar="COMMAND")
    run = commands.add_parser(
        "run", help="run a robot through the paper's loop and write its report",
        description="Run the robot of ROBOT.toml (Table I and Sec. V's scenario for anything it "
                    "leaves out, and for everything with no file) through the paper's "
                    "closed loop, and write its key numbers, Figs 3-9 and a report with "
                    "verdicts into DIR.",
        epilog="A bad file or DIR gets one line and exit status 2, and nothing is written.")
    run.add_argument("robot", nargs="?", metavar="ROBOT.toml",
                     help="the robot file (TOML: [robot], [gains], [reference], [start]); "
                          "default: Table I's robot in Sec. V's scenario")
    run.add_argument("--out", required=True, metavar="DIR",
                     help="the folder for the report: new, empty, or a previous report of this "
                          "command (never inside a checkout's figures/)")
    return top


#: What a run without a robot file is called in its report.
NO_FILE = "Table I in Sec. V's scenario (no robot file)"


def write_report(folder, report):
    """Write a ddmr.report.Report into a folder output_folder() accepted: MARKER, the key
    numbers, report.md and report.html (write_files), then Figs 3-9 as SVG and PNG
    (ddmr.plotting.save_figure, atomic too).

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    from .plotting import save_figure

    written = write_files(folder, {
        "key_numbers.json": lambda path: path.write_text(report.key_numbers_json()),
        "report.md": lambda path: path.write_text(report.markdown(folder) + "\n"),
        "report.html": lambda path: path.write_text(report.html(folder))})
    for stem, fig in report.figures.items():
        written += save_figure(fig, stem, folder)
    return written


def main(argv=None):
    """Run the command line; return its exit status: 0; EXIT_BAD_INPUT for a bad file, --out or
    command line; 1 for a run that blew up (ddmr.layout.SimulationError); 130 if interrupted.
    Each failure is one line on stderr, and then nothing is written.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program's name; default sys.argv[1:].
    """
    from .robot_file import RobotFileError, read_robot_file, robot_from_tables

    args = parser().parse_args(argv)
    try:
        robot = read_robot_file(args.robot) if args.robot else robot_from_tables({}, NO_FILE)
        folder = output_folder(args.out)
    except (RobotFileError, OutputFolderError) as error:
        print(f"ddmr run: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    from .layout import SimulationError
    from .report import STEPS, make_report

    try:
        with progress(len(STEPS)) as step:
            report = make_report(robot, step)
            write_report(folder, report)
    except SimulationError as error:
        print(f"ddmr run: {robot.name}: the run failed: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("ddmr run: interrupted; every file in DIR is whole (the old one or the new one)",
              file=sys.stderr)
        return 130
    print(f"ddmr run: the report of {robot.name} is in {folder} (report.md, report.html)")
    return 0
