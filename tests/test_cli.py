"""The command line's face: its help, its bad-input lines (exit 2, nothing written) and the rules
for the --out folder (no user file is ever lost, nothing in a checkout's figures/)."""
import os
import pathlib
import subprocess
import sys

import pytest

from ddmr import cli
from ddmr.cli import (EXIT_BAD_INPUT, MARKER, OutputFolderError, output_folder, progress,
                      published_figures, write_files)

ROOT = pathlib.Path(__file__).resolve().parent.parent


def _snapshot(folder):
    """Every file under folder with its bytes and modification time (None if folder is missing)."""
    if not folder.exists():
        return None
    return {p.relative_to(folder).as_posix(): (p.read_bytes(), p.stat().st_mtime_ns)
            for p in sorted(folder.rglob("*")) if p.is_file()}


def _run(argv, capsys):
    status = cli.main(argv)
    out, err = capsys.readouterr()
    return status, out, err


# --- help ---------------------------------------------------------------------------------------

def test_help_says_what_each_option_does(capsys):
    with pytest.raises(SystemExit) as exit_:
        cli.main(["--help"])
    assert exit_.value.code == 0
    assert "run" in capsys.readouterr().out
    with pytest.raises(SystemExit) as exit_:
        cli.main(["run", "--help"])
    text = capsys.readouterr().out
    assert exit_.value.code == 0
    assert "ROBOT.toml" in text and "--out DIR" in text and "Table I" in text
    assert "figures/" in text and "exit status 2" in text


def test_a_bad_command_line_exits_2(capsys):
    for argv in (["run"], ["walk", "--out", "x"], [], ["run", "a.toml", "b.toml", "--out", "x"]):
        with pytest.raises(SystemExit) as exit_:
            cli.main(argv)
        assert exit_.value.code == EXIT_BAD_INPUT
        assert "usage: ddmr" in capsys.readouterr().err


# --- bad files: one line, exit 2, DIR untouched ---------------------------------------------------

BAD_FILES = {
    "unknown key": ("[robot]\nm_aa = 12\n", "[robot] m_aa: unknown key; did you mean m_a?"),
    "negative mass": ("[robot]\nm_w = -0.5\n", "[robot] m_w: must be > 0, got -0.5"),
    "NaN": ("[gains]\nk1 = nan\n", "[gains] k1: must be finite, got nan"),
    "string for a number": ("[robot]\nR = '0.05'\n",
                            "[robot] R: must be a number, got the string '0.05'"),
    "gain under [robot]": ("[robot]\nk2 = 3\n", "[robot] k2: belongs in [gains], not [robot]"),
    "robot field under [gains]": ("[gains]\nL = 0.2\n", "[gains] L: belongs in [robot], not [gains]"),
    "reference not finite": ("[reference]\nv_r = '1/(t - 2)'\nomega_r = 0\n",
                             "[reference] v_r: 1/(t - 2) is not finite (or not real) at t = 2 s"),
    "not TOML": ("[robot]\nm_a == 3\n", "not a TOML file: Invalid value (at line 2, column 6)"),
    "__import__": ("[reference]\nv_r = 1\nomega_r = '__import__(\"os\")'\n",
                   "[reference] omega_r: a call of __import__ is not allowed"),
    "attribute": ("[reference]\nv_r = 't.conjugate()'\nomega_r = 0\n",
                  "[reference] v_r: an attribute (.conjugate) is not allowed"),
    "lambda": ("[reference]\nv_r = '(lambda: 1)()'\nomega_r = 0\n",
               "[reference] v_r: a call of something other than a function's name"),
    "call not on the list": ("[reference]\nv_r = 'input()'\nomega_r = 0\n",
                             "[reference] v_r: a call of input is not allowed"),
    "huge power": ("[reference]\nv_r = 1\nomega_r = '9**9**9**9'\n",
                   "[reference] omega_r: the exponent 387420489 is larger than 10 in size"),
}


@pytest.fixture(params=["missing", "previous report"])
def out_dir(request, tmp_path):
    folder = tmp_path / "report"
    if request.param == "previous report":
        write_files(folder, {"key_numbers.json": lambda p: p.write_text("{}\n"),
                             "report.md": lambda p: p.write_text("# an earlier report\n")})
    return folder


@pytest.mark.parametrize("case", BAD_FILES)
def test_a_bad_file_gets_one_line_exit_2_and_nothing_written(case, out_dir, tmp_path, capsys):
    text, message = BAD_FILES[case]
    robot = tmp_path / "robot.toml"
    robot.write_text(text)
    before = _snapshot(out_dir)
    status, out, err = _run(["run", str(robot), "--out", str(out_dir)], capsys)
    assert status == EXIT_BAD_INPUT
    assert err.count("\n") == 1 and err.startswith(f"ddmr run: {robot}: {message}"), err
    assert out == "" and "Traceback" not in err
    assert _snapshot(out_dir) == before


@pytest.mark.slow
def test_the_console_script_and_python_m_give_the_same_line(tmp_path):
    robot = tmp_path / "robot.toml"
    robot.write_text(BAD_FILES["unknown key"][0])
    out = tmp_path / "report"
    env = {**os.environ, "PYTHONDONTWRITEBYTECODE": "1"}
    lines = []
    for command in ([str(pathlib.Path(sys.executable).with_name("ddmr"))],
                    [sys.executable, "-m", "ddmr"]):
        done = subprocess.run([*command, "run", str(robot), "--out", str(out)], env=env,
                              capture_output=True, text=True, timeout=120)
        assert done.returncode == EXIT_BAD_INPUT and done.stdout == ""
        lines.append(done.stderr)
    assert lines[0] == lines[1] == f"ddmr run: {robot}: {BAD_FILES['unknown key'][1]}\n"
    assert not out.exists()


# --- the --out folder -----------------------------------------------------------------------------

def test_a_new_or_empty_folder_or_a_previous_report_is_accepted(tmp_path):
    assert output_folder(tmp_path / "a" / "b") == (tmp_path / "a" / "b").resolve()
    assert not (tmp_path / "a").exists()      # checked, not created
    (tmp_path / "empty").mkdir()
    assert output_folder(tmp_path / "empty") == (tmp_path / "empty").resolve()
    write_files(tmp_path / "old", {"report.md": lambda p: p.write_text("old\n")})
    (tmp_path / "old" / "my notes.txt").write_text("mine")
    assert output_folder(tmp_path / "old") == (tmp_path / "old").resolve()


def test_a_folder_with_someone_else_s_files_is_refused(tmp_path):
    (tmp_path / "thesis.tex").write_text("years of work")
    with pytest.raises(OutputFolderError, match="has files and is not a report of ddmr run"):
        output_folder(tmp_path)
    (tmp_path / MARKER).mkdir()                 # a folder named like the marker is not one
    with pytest.raises(OutputFolderError, match="is not a report"):
        output_folder(tmp_path)


def test_a_file_is_refused(tmp_path):
    (tmp_path / "report").write_text("")
    with pytest.raises(OutputFolderError, match="not a folder"):
        output_folder(tmp_path / "report")


def _checkout(root):
    (root / "figures").mkdir(parents=True)
    (root / "paper_errata.md").write_text("")
    return root


def test_a_folder_inside_a_checkout_s_figures_is_refused(tmp_path):
    root = _checkout(tmp_path / "clone")
    for inside in (root / "figures", root / "figures" / "mine", root / "figures" / "a" / "b"):
        with pytest.raises(OutputFolderError, match="inside the checkout's published figures"):
            output_folder(inside)
    assert output_folder(root / "my_robot") == (root / "my_robot").resolve()
    # a symbolic link that leads into figures/ is followed
    (tmp_path / "link").symlink_to(root / "figures")
    assert published_figures(tmp_path / "link" / "mine") == (root / "figures").resolve()
    with pytest.raises(OutputFolderError, match="published figures"):
        output_folder(tmp_path / "link" / "mine")
    # and a folder named figures elsewhere is anybody's
    assert published_figures(tmp_path / "figures" / "x") is None


def test_this_checkout_s_figures_is_refused(capsys):
    status, _, err = _run(["run", "--out", str(ROOT / "figures" / "mine")], capsys)
    assert status == EXIT_BAD_INPUT and "published figures" in err and err.count("\n") == 1
    assert not (ROOT / "figures" / "mine").exists()


def test_each_file_is_replaced_whole_and_an_interrupt_leaves_the_old_ones(tmp_path):
    folder = tmp_path / "report"
    write_files(folder, {"a.txt": lambda p: p.write_text("old a"),
                         "b.txt": lambda p: p.write_text("old b")})

    def interrupted(path):
        path.write_text("half of b")
        raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        write_files(folder, {"a.txt": lambda p: p.write_text("new a"), "b.txt": interrupted})
    assert (folder / "a.txt").read_text() == "new a"
    assert (folder / "b.txt").read_text() == "old b"
    assert sorted(p.name for p in folder.iterdir()) == [MARKER, "a.txt", "b.txt"]


def test_the_marker_comes_first(tmp_path):
    # a report interrupted after the marker is still recognised as one, and replaced next time
    names = [p.name for p in write_files(tmp_path / "r", {"x": lambda p: p.write_text("")})]
    assert names == [MARKER, "x"]


# --- progress -------------------------------------------------------------------------------------

class _Terminal:
    def __init__(self, tty):
        self.tty, self.text = tty, []

    def isatty(self):
        return self.tty

    def write(self, text):
        self.text.append(text)

    def flush(self):
        pass


def test_progress_shows_on_a_terminal_only():
    for tty in (True, False):
        stream = _Terminal(tty)
        with progress(3, stream) as step:
            for what in ("simulating", "figures", "writing"):
                step(what)
        shown = "".join(stream.text)
        if tty:
            assert all(f"{what}:  {done}%" in shown for what, done in
                       (("simulating", " 0"), ("figures", "33"), ("writing", "67")))
        else:
            assert shown == ""
