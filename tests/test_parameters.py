"""Table I as ddmr.TABLE_I: derived quantities and input validation."""
import dataclasses
import fractions
import math

import numpy as np
import pytest

import ddmr
from ddmr import TABLE_I
from ddmr.parameters import RobotParameters

# Table I's printed derived entries, typed here once because they are what is under test.
PRINTED_TOTAL_MASS = 11.0          # "Mass of DDMR (m)", kg
PRINTED_AUXILIARY_INERTIA = 0.4136  # "Auxiliary moment of inertial", kg m^2


def test_table_I_derived_values():
    p = ddmr.TABLE_I
    assert p.m == pytest.approx(PRINTED_TOTAL_MASS, abs=1e-12)
    # I = I_a + 2 m_w (d^2 + L^2) + 2 I_m reproduces the printed value to all its digits.
    assert p.I == pytest.approx(PRINTED_AUXILIARY_INERTIA, abs=5e-5)
    assert round(p.I, 4) == PRINTED_AUXILIARY_INERTIA


def test_inertia_about_C_is_parallel_axis_shift_of_I():
    # Moving the reference from A to C: I_C = I + m d^2 - 4 m_w d^2 (base shifted by d, wheels
    # from sqrt(d^2 + L^2) to L).  Checked for a parameter set unlike Table I as well.
    for p in (ddmr.TABLE_I, dataclasses.replace(ddmr.TABLE_I, d=0.3, m_w=2.0, L=0.5)):
        assert p.I_C == pytest.approx(p.I + p.m * p.d**2 - 4 * p.m_w * p.d**2, rel=1e-13, abs=0)


def test_d_may_be_zero():
    p = dataclasses.replace(ddmr.TABLE_I, d=0.0)
    assert p.I_C == pytest.approx(p.I)


def test_table_is_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        ddmr.TABLE_I.m_w = 1.0


@pytest.mark.parametrize("field", ["m_a", "m_w", "I_a", "I_m", "I_w", "L", "R", "k1", "k2", "k3", "k4"])
@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf, -math.inf])
def test_positive_fields_reject_bad_values(field, bad):
    with pytest.raises(ValueError, match=field) as info:
        dataclasses.replace(ddmr.TABLE_I, **{field: bad})
    assert repr(bad) in str(info.value)


@pytest.mark.parametrize("bad", [-0.01, math.nan, math.inf])
def test_d_rejects_negative_and_non_finite(bad):
    with pytest.raises(ValueError, match="d must"):
        dataclasses.replace(ddmr.TABLE_I, d=bad)


def test_issue_example_negative_wheel_mass():
    with pytest.raises(ValueError, match=r"m_w must be > 0, got -1"):
        dataclasses.replace(ddmr.TABLE_I, m_w=-1)


@pytest.mark.parametrize("bad", ["0.5", None, True, [1.0]])
def test_non_numbers_rejected(bad):
    with pytest.raises(ValueError, match="m_a must be a real number"):
        dataclasses.replace(ddmr.TABLE_I, m_a=bad)


def test_every_field_has_a_unit():
    for f in dataclasses.fields(RobotParameters):
        assert RobotParameters.unit(f.name)

# --- bad input, interruptions, odd installs -----------------------------------------------------

@pytest.mark.parametrize("value", [np.float32(10.0), np.int64(10), fractions.Fraction(10)])
def test_parameters_accept_real_numbers(value):
    params = dataclasses.replace(TABLE_I, m_a=value)
    assert params.m_a == 10.0 and type(params.m_a) is float


@pytest.mark.parametrize("changes, name", [({"m_a": 1.5e308, "m_w": 1e308}, "m"), ({"L": 1e200}, "I")])
def test_parameters_whose_derived_quantities_overflow_are_refused(changes, name):
    with pytest.raises(ValueError, match=rf"\b{name}\b.*overflow"):
        dataclasses.replace(TABLE_I, **changes)
