"""The widget of extensions/08_your_robot.ipynb: each slider re-runs the loop and redraws."""
import numpy as np
import pytest

from ddmr.explorer import explorer, with_settings
from ddmr.report import run_robot
from ddmr.robot_file import robot_from_tables
from ddmr.verdicts import friction_need

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def widget():
    return explorer(robot_from_tables({"start": {"t_final": 2.0, "mu": 0.8}}))


def _lines(widget):
    return [line.get_xydata().copy() for ax in widget.figure.axes for line in ax.lines]


@pytest.mark.parametrize("slider, value", [("k1", 2.0), ("k4", 25.0), ("heading_error", 0.4)])
def test_a_slider_redraws_the_path_and_the_torques(widget, slider, value):
    before, image = _lines(widget), bytes(widget.image.value)
    widget.sliders[slider].value = value
    after = _lines(widget)
    assert not np.allclose(before[1], after[1])      # the robot's path
    assert not np.allclose(before[2], after[2])      # tau_R
    assert bytes(widget.image.value) != image and bytes(widget.image.value).startswith(b"\x89PNG")


def test_the_heading_slider_turns_the_robot_not_the_reference(widget):
    widget.sliders["heading_error"].value = 1.5
    start = widget.robot.start
    assert start["phi_r"] - start["phi"] == pytest.approx(1.5) and start["phi_r"] == -1.0


def test_the_mu_slider_moves_the_friction_verdict():
    fresh = explorer(robot_from_tables({"start": {"t_final": 1.0}}))
    need = friction_need(run_robot(fresh.robot)).largest        # 4.24 for Table I (E48)
    fresh.sliders["mu"].value = need + 0.1
    assert "Friction: keeps rolling" in fresh.verdicts.value
    fresh.sliders["mu"].value = need - 0.1
    assert "Friction: slips" in fresh.verdicts.value


def test_with_settings_changes_only_what_it_is_given():
    robot = robot_from_tables({"gains": {"k2": 4.0}, "start": {"mu": 0.7}})
    same = with_settings(robot)
    assert same.params == robot.params and dict(same.start) == dict(robot.start)
    assert same.mu == 0.7
