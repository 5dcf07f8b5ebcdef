"""`ddmr run` end to end: the paper's numbers with no file, another robot's against an
independent simulation, the files of a report, and the verdicts moved across their lines."""
import json
import math
import pathlib
import re

import numpy as np
import pytest

from _independent_loop import Loop
from ddmr import cli, summary
from ddmr.cli import MARKER
from ddmr.formatting import round_significant
from ddmr.report import Report, make_report, robot_key_numbers, run_robot
from ddmr.robot_file import read_robot_file, robot_from_tables
from ddmr.verdicts import friction_need, friction_verdict, torque_verdict

pytestmark = pytest.mark.slow

ROOT = pathlib.Path(__file__).resolve().parent.parent
FIGURES = ("fig3_path", "fig4_coordinates", "fig5_linear_velocity", "fig6_angular_velocity",
           "fig7_control_input", "fig8_wheel_torques", "fig9_tracking_errors")

#: A robot other than Table I's: heavier, larger wheels, other gains, its own periodic reference
#: and start.
HEAVY = """\
[robot]
m_a = 18.0
m_w = 0.9
I_a = 0.9
I_m = 0.003
I_w = 0.004
L = 0.15
d = 0.06
R = 0.05

[gains]
k1 = 3.0
k2 = 6.0
k3 = 8.0
k4 = 7.0

[reference]
v_r = "1.5 + 0.3*cos(t)"
omega_r = "1 + 0.5*sin(2*t)"

[start]
x = -0.2
phi = 0.3
t_final = 12
"""
HEAVY_ROBOT = dict(m_a=18.0, m_w=0.9, I_a=0.9, I_m=0.003, I_w=0.004, L=0.15, d=0.06, R=0.05,
                   k1=3.0, k2=6.0, k3=8.0, k4=7.0)


def heavy_reference(t):
    """HEAVY's reference with its rates typed by hand (not derived)."""
    t = np.asarray(t, dtype=float)
    return 1.5 + 0.3 * np.cos(t), 1 + 0.5 * np.sin(2 * t), -0.3 * np.sin(t), np.cos(2 * t)


def _run(argv, capsys):
    status = cli.main(argv)
    out, err = capsys.readouterr()
    assert err == "" and status == 0, err
    return out


@pytest.fixture(scope="module")
def paper_report(tmp_path_factory):
    folder = tmp_path_factory.mktemp("paper") / "report"
    assert cli.main(["run", "--out", str(folder)]) == 0
    return folder


def test_no_file_gives_the_published_key_numbers(paper_report):
    written = json.loads((paper_report / "key_numbers.json").read_text())
    published = json.loads((ROOT / "figures" / "key_numbers.json").read_text())
    assert set(published) <= set(written)
    for key, entry in published.items():
        assert written[key] == entry, key        # value, unit, definition and paper value
    extra = set(written) - set(published)
    assert extra == {"max_abs_tau_R", "max_abs_tau_R_time", "max_abs_tau_L",
                     "max_abs_tau_L_time"}
    # Fig. 8's left torque starts at its peak; the right one's is the published early peak
    assert written["max_abs_tau_L"]["value"] == published["tau_L_0"]["value"]
    assert written["max_abs_tau_R"]["value"] == published["tau_R_peak"]["value"]


def test_a_report_has_its_files_and_its_figures(paper_report):
    names = {p.name for p in paper_report.iterdir()}
    assert names == {MARKER, "key_numbers.json", "report.md", "report.html",
                     *(f"{stem}.{kind}" for stem in FIGURES for kind in ("svg", "png"))}
    text = (paper_report / "report.md").read_text()
    for verdict in ("Torques: no limit given", "Friction: no mu given", "Settling: settles",
                    "Stability (A1): met", "Stability (A2): met",
                    "Stability: Floquet: exponentially stable", "Stability: the start: outside the region"):
        assert f"### {verdict}" in text, verdict
    assert "derivations/07_stability_proof.ipynb" in text and "Table I |" in text
    svg = (paper_report / "fig8_wheel_torques.svg").read_text()
    assert "Sec. V" not in svg          # no quote marks, and titled for the robot, not "Fig. 8"


def test_the_html_opens_offline(paper_report):
    page = (paper_report / "report.html").read_text()
    assert page.startswith("<!DOCTYPE html>") and "<table>" in page
    assert not re.search(r"(src|href)=\"(https?:)?//", page)     # nothing fetched
    assert "<script" not in page
    images = re.findall(r"<img src=\"([^\"]+)\"", page)
    assert len(images) == len(FIGURES) and all((paper_report / src).is_file() for src in images)


def test_a_second_run_replaces_the_report_byte_for_byte(paper_report, capsys):
    before = {p.name: p.read_bytes() for p in paper_report.iterdir()}
    (paper_report / "my notes.txt").write_text("kept")
    _run(["run", "--out", str(paper_report)], capsys)
    after = {p.name: p.read_bytes() for p in paper_report.iterdir()}
    assert after.pop("my notes.txt") == b"kept"
    assert after == before


def test_another_robot_agrees_with_an_independent_simulation(tmp_path, capsys):
    robot_file = tmp_path / "heavy.toml"
    robot_file.write_text(HEAVY)
    out = tmp_path / "report"
    _run(["run", str(robot_file), "--out", str(out)], capsys)
    written = json.loads((out / "key_numbers.json").read_text())

    loop = Loop(HEAVY_ROBOT, heavy_reference)
    independent = loop.run((-0.2, 0.0, 0.3, 0.0, 0.0, 0.0, 0.0, -1.0), 12.0).key_numbers()
    independent["floquet_spectral_radius"], independent["floquet_slowest_exponent"] = \
        loop.floquet(2 * math.pi)
    # Every key the independent loop computes is written; the others (the proof's constants and
    # radii, defined for Sec. V's reference) are null here, each with its reason.
    assert set(independent) <= set(written)
    for key in set(written) - set(independent):
        assert written[key]["value"] is None and "(null: " in written[key]["definition"], key
    for key, expected in independent.items():
        value = written[key]["value"]
        assert written[key]["paper_value"] is None
        if key.startswith("settle_time"):
            assert abs(value - expected) <= 1e-3, key          # to the output grid
        elif key.startswith("floquet_"):
            continue                                           # 4 figures: below, unrounded
        else:
            assert abs(value - expected) <= max(1e-4 * abs(expected), 1e-9), (key, value, expected)
    # The Floquet numbers are published at 4 significant figures; unrounded they agree to 1e-4,
    # and the file holds them rounded.
    robot = read_robot_file(robot_file)
    numbers = robot_key_numbers(robot, run_robot(robot), make_report_floquet(robot))
    for key in ("floquet_spectral_radius", "floquet_slowest_exponent"):
        assert numbers[key]["value"] == pytest.approx(independent[key], rel=1e-4, abs=0)
        assert written[key]["value"] == round_significant(numbers[key]["value"],
                                                          summary.FLOQUET_DIGITS)


def make_report_floquet(robot):
    from ddmr.stability import monodromy
    return monodromy(robot.params, robot.reference, period=2 * math.pi)


# --- the verdicts moved across their lines ----------------------------------------------------------

@pytest.fixture(scope="module")
def short_run():
    robot = robot_from_tables({"start": {"t_final": 1.0}})
    return robot, run_robot(robot)


def test_a_torque_limit_just_below_and_above_the_peak(short_run):
    robot, sim = short_run
    from ddmr.metrics import signed_extreme
    peaks = {wheel: signed_extreme(sim, wheel) for wheel in ("tau_R", "tau_L")}
    peak = max(abs(value) for _, value in peaks.values())
    assert torque_verdict(peaks, peak * (1 + 1e-9)).verdict == "within the limit"
    assert torque_verdict(peaks, peak * (1 - 1e-9)).verdict == "exceeds the limit"


def test_a_report_s_figure_is_drawn_once_per_file_with_the_bytes_of_save_figure(short_run, tmp_path,
                                                                                monkeypatch):
    """write_report saves each figure through save_figure, which lays it out with no drawing:
    two draws (the SVG, the PNG), and the bytes of the figure saved alone; Fig. 3, of equal
    aspect, is the one whose limits the layout moves."""
    import matplotlib.figure
    from ddmr.figures import MAIN_FIGURES
    from ddmr.plotting import close, save_figure
    robot, sim = short_run
    figures = [MAIN_FIGURES["fig3_path"](sim, robot="Table I") for _ in range(2)]
    alone = save_figure(figures[0], "fig3_path", tmp_path / "alone")
    calls, draw = [], matplotlib.figure.Figure.draw
    monkeypatch.setattr(matplotlib.figure.Figure, "draw",
                        lambda fig, renderer: calls.append(fig) or draw(fig, renderer))
    report = Report(robot, sim, {}, [], {"fig3_path": figures[1]})
    written = cli.write_report(tmp_path / "report", report)
    assert len(calls) == 2
    assert [p.read_bytes() for p in written[-2:]] == [p.read_bytes() for p in alone]
    for fig in figures:
        close(fig)


def test_the_report_runs_the_saturated_batch_only_past_the_limit():
    over = make_report(robot_from_tables({"start": {"t_final": 3.0, "torque_limit": 1.08}}))
    torques = over.verdicts[0]
    assert torques.verdict == "exceeds the limit"
    # erratum E48: clipped at mu m g R / 2 = 1.08 N m, the loop settles at 1.78 s, 0.445 m
    assert "clipped at the limit: settles at 1.779 s, largest position error 0.4449 m" in \
        torques.numbers
    within = make_report(robot_from_tables({"start": {"t_final": 1.0, "torque_limit": 7.0}}))
    assert within.verdicts[0].verdict == "within the limit"
    assert "clipped" not in within.verdicts[0].numbers


def test_mu_just_below_and_above_the_need(short_run):
    robot, sim = short_run
    need = friction_need(sim)
    assert friction_verdict(need, need.largest * (1 + 1e-9)).verdict == "keeps rolling"
    slips = friction_verdict(need, need.largest * (1 - 1e-9))
    assert slips.verdict == "slips" and "from t = 0 s" in slips.why
    # the need is the model's constraint force over the load of LOAD_ASSUMPTION; E48's bound,
    # all the weight on the left wheel, is the printed 2.119
    assert round(need.bound, 3) == 2.119 and need.largest > 2 * need.bound


def test_a_reference_at_rest_breaks_a2_and_a_constant_turn_still_converges(tmp_path, capsys):
    verdicts = {}
    for name, omega_r in (("rest", 0), ("turn", 2)):
        robot_file = tmp_path / f"{name}.toml"
        robot_file.write_text(f"[reference]\nv_r = 0\nomega_r = {omega_r}\n"
                              f"[start]\ny = 0.3\nphi_r = 0\nt_final = 6\n")
        report = make_report(read_robot_file(robot_file))
        verdicts[name] = {v.topic: v for v in report.verdicts}
    for name in ("rest", "turn"):
        assert verdicts[name]["Stability (A2)"].verdict == "broken"
    assert verdicts["turn"]["Stability: the theorem"].verdict == "converges all the same"
    assert "settles at" in verdicts["turn"]["Stability: the theorem"].numbers
    assert verdicts["rest"]["Stability: the theorem"].verdict == "does not converge"
    assert "does not settle" in verdicts["rest"]["Stability: the theorem"].numbers


# --- the five-line example of the README and the book ------------------------------------------------

def _example(text):
    """(robot file, ddmr's arguments) of the five-line example in a Markdown text, or None."""
    match = re.search(r"```\n\$ cat (\S+)\n(.*?)\$ ddmr (run [^#\n]*?)\s*(#[^\n]*)?\n```", text,
                      re.S)
    if match is None:
        return None
    return match.group(1), match.group(2), match.group(3).split()


def _run_example(example, tmp_path, monkeypatch, capsys):
    """Write the example's file into tmp_path and run its command there."""
    name, text, argv = example
    (tmp_path / name).write_text(text)
    monkeypatch.chdir(tmp_path)
    assert cli.main(argv) == 0
    capsys.readouterr()
    folder = tmp_path / argv[argv.index("--out") + 1]
    return read_robot_file(tmp_path / name), (folder / "report.md").read_text(), folder


def test_the_book_s_five_line_example_runs(tmp_path, monkeypatch, capsys):
    example = _example((ROOT / "book" / "your_robot.md").read_text())
    assert example is not None and len(example[1].splitlines()) + 2 == 5
    robot, report, folder = _run_example(example, tmp_path, monkeypatch, capsys)
    assert (robot.params.m_a, robot.params.R) == (18.0, 0.05)
    assert "| `m_a` | 18 | kg | file |" in report and "| `m_w` | 0.5 | kg | Table I |" in report
    assert (folder / "key_numbers.json").is_file() and (folder / "fig3_path.svg").is_file()


def test_the_readme_s_example_is_the_book_s():
    readme = (ROOT / "README.md").read_text()
    assert "ddmr run" in readme, "the README has no 'your own robot' example"
    assert _example(readme) == _example((ROOT / "book" / "your_robot.md").read_text())


# --- keys that do not apply, a run that fails ------------------------------------------------------

def test_a_reference_that_is_not_periodic_has_null_floquet_numbers_with_the_reason():
    robot = robot_from_tables({"reference": {"v_r": "1 + 0.05*t", "omega_r": "0.5"},
                               "start": {"t_final": 0.05}})
    numbers = robot_key_numbers(robot, run_robot(robot))
    for key in ("floquet_spectral_radius", "floquet_slowest_exponent"):
        assert numbers[key]["value"] is None and "not periodic" in numbers[key]["definition"]
    # and a run shorter than 0.1 s has no torque at 0.1 s, and says why
    assert numbers["tau_R_0p1"]["value"] is None
    assert "before 0.1 s" in numbers["tau_R_0p1"]["definition"]


def test_a_constant_reference_s_slowest_exponent_is_its_matrix_s_slowest_eigenvalue():
    # for a constant reference A is constant: log(radius of exp(A T)) / T = max Re eig(A)
    from ddmr.stability import linearised_matrix, monodromy
    robot = robot_from_tables({"reference": {"v_r": 1.0, "omega_r": 0.5}})
    floquet = monodromy(robot.params, robot.reference, period=2 * math.pi)
    numbers = robot_key_numbers(robot, run_robot(robot), floquet)
    eigenvalues = np.linalg.eigvals(linearised_matrix(0.0, robot.params, robot.reference))
    assert numbers["floquet_slowest_exponent"]["value"] == pytest.approx(
        max(eigenvalues.real), rel=1e-6, abs=0)
    assert "constant" in numbers["floquet_spectral_radius"]["definition"]


def test_a_run_that_blows_up_gets_one_line_exit_1_and_nothing_written(tmp_path, capsys):
    robot_file = tmp_path / "fast.toml"
    robot_file.write_text("[reference]\nv_r = 1e8\nomega_r = 0\n")   # the reference leaves
    out = tmp_path / "report"
    assert cli.main(["run", str(robot_file), "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "the run failed" in err and "state_limit" in err
    assert not out.exists()
