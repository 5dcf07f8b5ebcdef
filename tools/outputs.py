"""Compare the files a test run wrote with the working tree's figures/ (what `make reproduce` wrote).

Usage: python tools/outputs.py WRITTEN_DIR [FIGURES_DIR] [--notebook NOTEBOOK]

Under `make test` every notebook writes to a folder of its own ($DDMR_FIGURES_DIR, set by the
root conftest.py), never into the tree; afterwards the files it wrote must be the ones WRITTEN
declares for it (a notebook of derivations/, reproduce/ or extensions/ that WRITTEN does not
name writes none), and each is held against the file of the same name in figures/:

- text (.json, .md, .txt, .csv): byte for byte;
- .svg: the same elements in the same order, each number within SVG_TOLERANCE pixels, after
  renaming the ids that matplotlib derives from hashes (clip paths, markers) to their order of
  first use: a moved curve or another label fails, a last-bit change of the data does not;
- .png and each frame of a .gif: the same size, and no more than PIXEL_LIMIT pixels differing by
  more than PIXEL_LEVEL levels (of 255) in any channel: anti-aliasing that follows the last bits
  moves a level or two, a moved curve or a changed label moves hundreds of pixels by far more.

The thresholds were calibrated in tests/test_outputs.py, which also shows each kind of change
failing.
"""
from __future__ import annotations

import pathlib
import re
import sys

# numpy is imported where files are compared: a refused command line or folder is answered in
# 0.04 s, not 0.2 s (conftest.py loads this module in every test run, too).

TEXT_SUFFIXES = {".json", ".md", ".txt", ".csv"}
IMAGE_SUFFIXES = {".png", ".gif"}
#: Largest difference of a coordinate in an SVG (pixels of the figure, 1/72 inch).
SVG_TOLERANCE = 0.01
#: A pixel "differs" when a channel moves by more than PIXEL_LEVEL of 255 levels ...
PIXEL_LEVEL = 16
#: ... and an image differs when more than PIXEL_LIMIT of its pixels do.
PIXEL_LIMIT = 8

_NUMBER = re.compile(r"-?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")
_HASHED_ID = re.compile(r"(?<=[\"#(])(?:p|m|h|image|C[0-9a-f]+_[0-9a-f]+_)[0-9a-f]{10}\b")


def _svg_tokens(text: str):
    """The SVG as (words, numbers): hashed ids renamed by order of first use, numbers apart."""
    import numpy as np

    names = {}
    text = _HASHED_ID.sub(lambda m: names.setdefault(m.group(0), f"id{len(names)}"), text)
    numbers = [float(n) for n in _NUMBER.findall(text)]
    return _NUMBER.sub("#", text), np.array(numbers)


def svg_difference(a: str, b: str) -> str | None:
    import numpy as np

    words_a, numbers_a = _svg_tokens(a)
    words_b, numbers_b = _svg_tokens(b)
    if words_a != words_b or len(numbers_a) != len(numbers_b):
        line = next((i for i, (x, y) in enumerate(zip(words_a.splitlines(), words_b.splitlines()))
                     if x != y), None)
        where = f"first at line {line + 1}" if line is not None else "in its length"
        return f"its elements differ ({where})"
    if len(numbers_a):
        worst = float(np.max(np.abs(numbers_a - numbers_b)))
        if worst > SVG_TOLERANCE:
            return f"a coordinate moved by {worst:.3g} px (tolerance {SVG_TOLERANCE} px)"
    return None


def _frames(path: pathlib.Path):
    import numpy as np
    from PIL import Image, ImageSequence

    with Image.open(path) as image:
        return [np.asarray(frame.convert("RGBA"), dtype=np.int16)
                for frame in ImageSequence.Iterator(image)]


def image_difference(a: pathlib.Path, b: pathlib.Path) -> str | None:
    import numpy as np

    frames_a, frames_b = _frames(a), _frames(b)
    if len(frames_a) != len(frames_b):
        return f"{len(frames_a)} frames against {len(frames_b)}"
    for k, (x, y) in enumerate(zip(frames_a, frames_b)):
        frame = f"frame {k}: " if len(frames_a) > 1 else ""
        if x.shape != y.shape:
            return f"{frame}size {x.shape[1]}x{x.shape[0]} against {y.shape[1]}x{y.shape[0]}"
        differing = int(np.count_nonzero(np.max(np.abs(x - y), axis=-1) > PIXEL_LEVEL))
        if differing > PIXEL_LIMIT:
            return (f"{frame}{differing} pixels differ by more than {PIXEL_LEVEL} levels "
                    f"(limit {PIXEL_LIMIT})")
    return None


def file_difference(written: pathlib.Path, published: pathlib.Path) -> str | None:
    """Why `written` does not stand for `published`, or None when it does (a file that cannot be
    read as what its name says is a difference, named)."""
    if not published.is_file():
        return "it is not in figures/ (run `make reproduce` and commit what it writes)"
    try:
        return _difference(written, published)
    except (OSError, UnicodeDecodeError, SyntaxError, ValueError) as error:
        # PIL: UnidentifiedImageError (an OSError), SyntaxError or ValueError for a broken file
        which = "written" if _unreadable(written) else "figures/'s"
        return f"the {which} file cannot be read as {written.suffix or 'a file'} ({type(error).__name__})"


def _unreadable(path: pathlib.Path) -> bool:
    try:
        if path.suffix.lower() in IMAGE_SUFFIXES:
            _frames(path)
        elif path.suffix.lower() in TEXT_SUFFIXES | {".svg"}:
            path.read_text()
        else:
            path.read_bytes()
    except (OSError, UnicodeDecodeError, SyntaxError, ValueError):
        return True
    return False


def _difference(written: pathlib.Path, published: pathlib.Path) -> str | None:
    suffix = written.suffix.lower()
    if suffix in TEXT_SUFFIXES:
        if written.read_bytes() == published.read_bytes():
            return None
        new, old = written.read_text().splitlines(), published.read_text().splitlines()
        line = next((i for i, (x, y) in enumerate(zip(new, old)) if x != y), min(len(new), len(old)))
        return f"its text differs, first at line {line + 1}"
    if suffix == ".svg":
        return svg_difference(written.read_text(), published.read_text())
    if suffix in IMAGE_SUFFIXES:
        return image_difference(written, published)
    return None if written.read_bytes() == published.read_bytes() else "its bytes differ"


def _figures(*names):
    """The files ddmr.plotting.save_figure writes for each name."""
    return tuple(f"{name}.{suffix}" for name in names for suffix in ("png", "svg"))


def _with_first_two_seconds(*names):
    return tuple(n for name in names for n in (name, f"{name}_0-2s"))


#: The files each notebook writes into figures/ (at `make reproduce`; under `make test`, into
#: a folder of its own).  A notebook of NOTEBOOK_FOLDERS that is not named here writes none.
WRITTEN = {
    "derivations/01_kinematics_and_constraints.ipynb": _figures("robot_schematic"),
    "reproduce/01_main_scenario.ipynb": _figures("fig3_path", *_with_first_two_seconds(
        "fig4_coordinates", "fig5_linear_velocity", "fig6_angular_velocity", "fig7_control_input",
        "fig8_wheel_torques", "fig9_tracking_errors")) + ("key_numbers.json",),
    "reproduce/02_quoted_numbers.ipynb": ("paper_vs_reproduction.md", "readings_vs_quotes.md",
                                          *_figures("readings_settling_time")),
    "reproduce/03_readings.ipynb": _figures(
        "readings_errors", "readings_torques", "readings_error_frames",
        "readings_finite_difference_torques", "readings_finite_difference_errors"),
    "reproduce/05_robot_animation.ipynb": ("robot_animation.gif",),
    "extensions/01_batch_simulator.ipynb": _figures("ext_batch_starts"),
    "extensions/02_model_mismatch.ipynb": _figures("ext_mismatch"),
    "extensions/03_actuator_limits.ipynb": _figures("ext_actuator_limits"),
    "extensions/04_disturbances.ipynb": _figures("ext_disturbances"),
    "extensions/05_gain_sweep.ipynb": _figures("ext_gain_sweep"),
    "extensions/06_point_A_controller.ipynb": _figures("ext_point_A"),
    "extensions/07_contact_physics.ipynb": _figures(
        "ext_contact_open_loop", "ext_contact_closed_loop", "ext_contact_friction")
    + ("contact_physics.json",),
    "extensions/08_your_robot.ipynb": _figures("ext_your_robot"),
}
NOTEBOOK_FOLDERS = ("derivations", "reproduce", "extensions")


def expected_files(notebook: str) -> tuple | None:
    """The files the notebook at `notebook` (relative to the checkout) must write, or None for a
    notebook outside NOTEBOOK_FOLDERS (a copy, a student version: whatever it writes is held
    against figures/, and nothing is demanded)."""
    notebook = pathlib.PurePosixPath(notebook).as_posix()
    if notebook.split("/")[0] not in NOTEBOOK_FOLDERS:
        return None
    return WRITTEN.get(notebook, ())


class OutputsError(ValueError):
    """A folder to compare that is missing or is not a folder."""


def _folder(path, what: str) -> pathlib.Path:
    path = pathlib.Path(path)
    if not path.exists():
        raise OutputsError(f"{path}: no such folder ({what})")
    if not path.is_dir():
        raise OutputsError(f"{path}: not a folder ({what})")
    return path


def _temporary(path: pathlib.Path) -> bool:
    """A temporary file of ddmr.files.atomic_path (".NAME.RANDOM.tmp.SUFFIX"), left by a kill."""
    return path.name.startswith(".") and ".tmp" in path.name


def differences(written_dir, figures_dir, expected=None) -> list[str]:
    """One line per file under written_dir that does not stand for its namesake in figures_dir,
    and, when `expected` (file names relative to the folders) is given, per expected file not
    written and per file written that is not expected.  OutputsError for a missing folder."""
    written_dir = _folder(written_dir, "the files written")
    figures_dir = _folder(figures_dir, "the figures to compare with")
    found = []
    written = sorted(p for p in written_dir.rglob("*") if p.is_file())
    names = {p.relative_to(written_dir).as_posix() for p in written}
    for path in written:
        relative = path.relative_to(written_dir).as_posix()
        if _temporary(path):
            why = "a temporary file left by a write that was killed"
        elif expected is not None and relative not in expected:
            why = "written, but not one of the files tools/outputs.py's WRITTEN declares for it"
        else:
            why = file_difference(path, figures_dir / relative)
        if why is not None:
            found.append(f"figures/{relative}: {why}")
    for relative in sorted(set(expected or ()) - names):
        found.append(f"figures/{relative}: not written (tools/outputs.py's WRITTEN expects it)")
    return found


def main(argv):
    usage = __doc__.split("\n\n")[1]
    notebook = None
    if "--notebook" in argv:
        at = argv.index("--notebook")
        if at + 1 >= len(argv):
            print(f"outputs: --notebook needs a notebook's path\n{usage}", file=sys.stderr)
            return 2
        notebook, argv = argv[at + 1], argv[:at] + argv[at + 2:]
    if not 1 <= len(argv) <= 2 or any(a.startswith("-") for a in argv):
        print(usage, file=sys.stderr)
        return 2
    root = pathlib.Path(__file__).resolve().parent.parent
    expected = None
    if notebook is not None:
        path = pathlib.Path(notebook).resolve()
        if not path.is_relative_to(root):
            print(f"outputs: {notebook}: not a notebook of this checkout ({root})", file=sys.stderr)
            return 2
        expected = expected_files(path.relative_to(root).as_posix())
    try:
        found = differences(argv[0], argv[1] if len(argv) == 2 else root / "figures", expected)
    except OutputsError as error:
        print(f"outputs: {error}", file=sys.stderr)
        return 2
    if expected is None and not any(p.is_file() for p in pathlib.Path(argv[0]).rglob("*")):
        print(f"outputs: {argv[0]}: no file was written there, so nothing stands for figures/",
              file=sys.stderr)
        return 1
    print("\n".join(found) or "every written file stands for its namesake in figures/")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
