"""ddmr.mjcf without MuJoCo: the static loads and limits, the settings' checks, and bad input to
build_mjcf.  (That the compiled model holds the parameters is tests/test_contact_model.py's.)"""
import math

import numpy as np
import pytest

from ddmr import TABLE_I
from ddmr import mjcf


def test_traction_limit_and_loads():
    """mu m g R / 2 (extensions/03); the caster takes m_a g d / caster_ahead of the weight."""
    assert math.isclose(mjcf.traction_limit(TABLE_I, 0.8), 0.8 * 11.0 * mjcf.GRAVITY * 0.025 / 2)
    wheel, caster = mjcf.wheel_loads(TABLE_I, mjcf.ContactSettings(caster_ahead=0.2))
    assert math.isclose(caster, 10.0 * mjcf.GRAVITY * 0.04 / 0.2)
    assert math.isclose(2 * wheel + caster, TABLE_I.m * mjcf.GRAVITY)


@pytest.mark.parametrize("change, name", [
    ({"friction": -1.0}, "friction"), ({"friction": math.nan}, "friction"),
    ({"time_constant": 1e-4}, "time_constant"), ({"timestep": 0.0}, "timestep"),
    ({"height_A": -0.01}, "height_A"), ({"solimp": (0.9, 0.95)}, "solimp"),
    ({"caster_ahead": "0.2"}, "caster_ahead"), ({"coulomb_speed": 0.0}, "coulomb_speed"),
    ({"coulomb_speed": -1e-3}, "coulomb_speed"),
    # an array where one number goes: refused by name, not stored to fail in MuJoCo
    ({"friction": np.array([0.5, 0.6])}, "friction"), ({"settle": [0.05]}, "settle"),
    ({"height_A": np.array([0.1])}, "height_A"), ({"coulomb_speed": (1e-3,)}, "coulomb_speed"),
    ({"solimp": (0.9, 0.95, np.array([1e-3]), 0.5, 2.0)}, "solimp"),
])
def test_bad_settings(change, name):
    with pytest.raises(ValueError, match=name):
        mjcf.ContactSettings(**change)


def test_bad_input():
    with pytest.raises(TypeError, match="params must be a RobotParameters"):
        mjcf.build_mjcf({"m_a": 10.0})
    with pytest.raises(TypeError, match="settings must be a ContactSettings"):
        mjcf.build_mjcf(TABLE_I, {"friction": 1.0})
    with pytest.raises(ValueError, match="caster_radius"):
        mjcf.build_mjcf(TABLE_I, mjcf.ContactSettings(caster_radius=0.05))
    with pytest.raises(ValueError, match="friction"):
        mjcf.traction_limit(TABLE_I, 0.0)
