"""ddmr.coulomb without MuJoCo: the implicit step's forces obey the regularized law, inside the
friction discs, taking energy out.  (The law in MuJoCo, rolling and sliding: tests/test_contact_model.py.)"""
import numpy as np
import pytest

from ddmr.coulomb import coulomb_forces


def _law_residual(slip, B, loads, speed, F):
    """|F - the law at the velocities F leaves| (N), and those velocities."""
    w = (np.asarray(slip) + np.asarray(B) @ F).reshape(2, 2)
    k = np.asarray(loads)[:, None]
    law = -k * w / np.sqrt((w * w).sum(axis=1) + speed**2)[:, None]
    return np.abs(law.ravel() - F).max(), w


@pytest.mark.parametrize("scale", [1e-6, 1e-3, 1.0, 30.0])
def test_coulomb_forces_satisfy_the_law(scale):
    """The implicit step's forces obey F_j = -k_j w_j / sqrt(|w_j|^2 + v_s^2) at the velocities
    they leave, from rolling (tiny slip) to sliding (slip far above v_s), with B singular as in
    the robot (the two floor points share their sideways velocity): rows 1 and 3 of J equal."""
    rng = np.random.default_rng(7)
    J = rng.normal(size=(4, 8))
    J[3] = J[1]
    M_inv = np.diag(rng.uniform(0.5, 2.0, 8))
    B = 1e-3 * J @ M_inv @ J.T
    slip = scale * rng.normal(size=4)
    slip[3] = slip[1]
    for loads in ([35.0, 30.0], [800.0, 0.0]):
        F = np.array(coulomb_forces(slip, B, loads, 1e-3))
        residual, w = _law_residual(slip, B, loads, 1e-3, F)
        assert residual < 1e-8 * max(loads), (scale, loads, residual)
        assert np.all(np.hypot(*F.reshape(2, 2).T) <= np.asarray(loads))  # inside the discs
        assert F @ w.ravel() <= 0  # friction takes energy out
    sliding = np.array(coulomb_forces([30.0, 0.0, 0.0, 0.0], np.zeros((4, 4)), [35.0, 30.0], 1e-3))
    assert np.allclose(sliding, [-35.0, 0.0, 0.0, 0.0], rtol=1e-6, atol=1e-9)  # mu N against the slip


def _robot_like_cases():
    """Inputs shaped as the robot's: B singular (rows 1 and 3 of J equal), rolling to sliding,
    one wheel off the floor, a start far from the answer."""
    rng = np.random.default_rng(11)
    for scale in (1e-6, 1e-3, 1.0, 30.0):
        for loads in ([35.0, 30.0], [800.0, 0.0]):
            J = rng.normal(size=(4, 8))
            J[3] = J[1]
            B = 1e-3 * J @ np.diag(rng.uniform(0.5, 2.0, 8)) @ J.T
            slip = scale * rng.normal(size=4)
            slip[3] = slip[1]
            yield slip, B, loads, rng.normal(size=4)


def test_the_compiled_solve_gives_the_bits_of_the_plain_one(monkeypatch):
    """Numba compiles the same source: the same operations in the same order, so the same bits
    (a NaN or max/min rule of Numba's own, or fastmath, would show here)."""
    pytest.importorskip("numba")
    from ddmr import coulomb

    assert coulomb._compiled() is not None
    compiled = [coulomb_forces(slip, B, loads, 1e-3, start) for slip, B, loads, start in _robot_like_cases()]
    monkeypatch.setattr(coulomb, "_compiled", lambda: None)
    plain = [coulomb_forces(slip, B, loads, 1e-3, start) for slip, B, loads, start in _robot_like_cases()]
    assert np.array(compiled).tobytes() == np.array(plain).tobytes()


@pytest.mark.parametrize("plain", [False, True])
def test_a_nan_is_refused_not_returned(plain, monkeypatch):
    from ddmr import coulomb
    from ddmr.layout import SimulationError

    if plain:
        monkeypatch.setattr(coulomb, "_compiled", lambda: None)
    with pytest.raises(SimulationError, match="did not converge"):
        coulomb_forces([0.0, 0.0, np.nan, 0.0], 1e-3 * np.eye(4), [35.0, 30.0], 1e-3)  # not the first


@pytest.mark.parametrize("name, value", [("slip", np.zeros(3)), ("B", np.zeros((4, 3))),
                                         ("loads", [1.0]), ("start", np.zeros(5))])
def test_a_wrong_shape_is_named(name, value):
    arguments = {"slip": np.zeros(4), "B": np.zeros((4, 4)), "loads": [1.0, 1.0], "start": np.zeros(4)}
    arguments[name] = value
    with pytest.raises(ValueError, match=f"^{name} must have shape"):
        coulomb_forces(arguments["slip"], arguments["B"], arguments["loads"], 1e-3, arguments["start"])
