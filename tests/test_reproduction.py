"""ddmr.paper and ddmr.reproduction: the quotes as printed, the verdict rule, the scores, the tables.

The rule is checked on values made up here (so a change of the rule fails a test), and the
scores on runs of the library (the main scenario must match every quote; a reading that changes
the start must not).
"""
import math
import re

import numpy as np
import pytest

from ddmr import paper, summary
from ddmr import reproduction as rp
from ddmr.scenario import Start
from ddmr.simulation import Solver, simulate
from ddmr.summary import key_numbers


def test_quotes_parse_as_printed():
    assert paper.printed_value("-0.097") == -0.097 and paper.printed_value("2") == 2.0
    assert [q["value"] for q in paper.PAPER_QUOTES.values()] == [1.8, 2.0, -0.097, -0.278, 1.0, 0.0,
                                                                 2.116, 6.726]
    assert not paper.PAPER_QUOTES["max_phi_error"]["signed"]
    assert paper.figure_scale(8) == 6.726
    with pytest.raises(ValueError, match="Fig. 3"):
        paper.figure_scale(3)


@pytest.mark.parametrize("quote, value, expected", [
    ("tau_L_start", 6.726 * 1.049, "reproduced"),
    ("tau_L_start", 6.726 * 0.951, "reproduced"),
    ("tau_L_start", 6.726 * 1.051, "not reproduced"),
    ("max_x_error", -0.097, "reproduced"),
    ("max_x_error", 0.098, "sign differs"),
    ("max_x_error", 0.2, "not reproduced"),
    ("max_phi_error", -1.02, "reproduced"),       # printed without a sign: compared in size
    ("max_phi_error", 0.5, "not reproduced"),
    ("tau_R_start", -0.33, "reproduced"),          # 5 % of Fig. 8's 6.726 N m = 0.3363
    ("tau_R_start", 0.34, "not reproduced"),
    ("tau_R_after_0p1", None, "not reproduced"),
])
def test_judge_numbers(quote, value, expected):
    assert rp.judge(quote, value)[0] == expected


def test_judge_times_needs_the_run():
    with pytest.raises(ValueError, match="needs the run"):
        rp.judge("pose_agreement_time", 1.8)


@pytest.fixture(scope="module")
def main():
    return simulate()


def test_a_runs_settling_time_is_searched_once_per_tolerance(monkeypatch):
    """The verdicts bisect on the tolerance from the same ends for every quote: each (run,
    tolerance) is searched once, and the repeat gives the same time."""
    searched = []
    search = rp.settle_time
    monkeypatch.setattr(rp, "settle_time", lambda *a: searched.append(a) or search(*a))
    run = simulate(t_final=3.0)
    first = rp.tolerances_for_time(run, 1.8, 0.05)
    calls = len(searched)
    assert rp.tolerances_for_time(run, 1.8, 0.05) == first and len(searched) == calls
    assert len({a[1] for a in searched}) == calls   # none searched twice in the first call
    assert rp.settling_curve(run, [0.02]).tolist() == [search(run, 0.02, 0.02)]


def test_tolerance_interval_brackets_the_time(main):
    low, high = rp.tolerances_for_time(main, 1.8, 0.05)
    inside = [rp.settling_curve(main, [low * 1.01, math.sqrt(low * high), high * 0.99])]
    assert np.all((1.71 <= inside[0]) & (inside[0] <= 1.89))
    outside = rp.settling_curve(main, [low * 0.97, high * 1.03])
    assert outside[0] > 1.89 and outside[1] < 1.71
    assert rp.tolerances_for_time(main, 20.0, 0.05) is None       # never that late


@pytest.mark.slow
def test_main_scenario_matches_everything_and_equal_headings_does_not(main):
    runs = {"main": main, "equal_headings": simulate(start=Start(reference_pose=(0.0, 0.0, 0.0)))}
    scores = rp.score_readings(runs)
    assert scores["main"].matched == scores["main"].total == 10
    assert "tau_L_start" in scores["equal_headings"].failed()
    assert scores["equal_headings"].matched < 6


def test_shapes_fail_when_the_right_torque_starts_high():
    old = simulate(t_final=1.0, start=Start(reference_pose=(0.0, 0.0, 0.0)))
    shapes = rp.torque_shapes(old)
    assert not shapes["tau_R_rises_to_peak"][0] and shapes["tau_L_falls_from_start"][0]


@pytest.mark.slow
def test_tables_have_a_row_per_quote_and_reading(main):
    scores = rp.score_readings({"main": main})
    table = rp.main_table(scores["main"])
    rows = [line for line in table.splitlines() if line.startswith("| ") and "---" not in line][1:]
    assert [r.split(" | ")[0][2:] for r in rows] == [paper.QUOTE_TITLES[q] for q in scores["main"].rows]
    assert all(r.count(" | ") == 5 for r in rows)       # no stray '|' inside a cell
    matrix = rp.matrix_table(scores)
    assert "| main scenario |" in matrix and "10/10" in matrix


def test_run_readings_rejects_unknown_names():
    with pytest.raises(ValueError, match="reading"):
        rp.run_readings(["nope"])

# --- bad input, interruptions, odd installs -----------------------------------------------------

def test_key_numbers_of_a_loose_run_say_so():
    loose = simulate(t_final=1.0, solver=Solver(rtol=1e-4, atol=1e-7))
    with pytest.warns(UserWarning, match="looser than the main scenario"):
        key_numbers(loose)


@pytest.mark.parametrize("key", list(summary.KEY_DEFINITIONS))
def test_paper_text_states_each_quoted_value_with_its_unit(key):
    # The key-numbers list of reproduce/01 prints paper_text() beside each value: it must quote
    # what Sec. V quotes (every value, with the key's unit) and nothing where Sec. V is silent.
    text, value = summary.paper_text(key), summary.paper_value(key)
    assert (text is None) == (value is None), key
    if value is None:
        return
    outside_notes = re.sub(r"\([^)]*\)", "", text)  # "(read off Fig. 8)" holds no quoted value
    numbers = [float(n) for n in re.findall(r"-?\d+(?:\.\d+)?", outside_notes)]
    quoted = value if isinstance(value, list) else [value]
    assert all(any(math.isclose(q, n) for n in numbers) for q in quoted), (key, text, quoted)
    assert summary.KEY_DEFINITIONS[key][0] in text, (key, text)
