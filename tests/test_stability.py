"""ddmr.stability and the closed loop of ddmr.control in the error coordinates: the linearised
loop, its monodromy matrix two ways, the region certificate of derivations/07 and the numbers
figures/key_numbers.json publishes from it, each held against a route of its own here, and the
refusals (derivations/07 holds the proof)."""
import json
import math
import pathlib
import re

import numpy as np
import pytest
import scipy.linalg
import sympy as sp

from ddmr import TABLE_I, control, layout, numeric, region, stability
from mpmath import iv

from ddmr.scenario import Start
from ddmr.simulation import simulate
from ddmr.summary import (FLOQUET_DEFINITIONS, FLOQUET_DIGITS, STABILITY_DEFINITIONS,
                          STABILITY_DIGITS, floquet_key_numbers, stability_key_numbers)
from ddmr.formatting import round_significant
from ddmr.symbols import k1, k2, k3, k4

ROOT = pathlib.Path(__file__).resolve().parent.parent

GAINS = (TABLE_I.k1, TABLE_I.k2, TABLE_I.k3, TABLE_I.k4)


def constant(v_r, omega_r):
    return lambda time: (v_r, omega_r, 0.0, 0.0)


def test_closed_loop_has_the_designed_velocity_errors_and_rests_at_the_origin():
    f = control.closed_loop()
    e4, e5 = control.e4, control.e5
    assert sp.expand(f[3] - (-control.x_e - k3 * e4)) == 0
    assert sp.expand(f[4] - (-sp.sin(control.phi_e) - k4 * e5)) == 0
    assert f.xreplace(dict.fromkeys(control.ERROR_STATE, 0)) == sp.zeros(5, 1)
    assert not f.has(control.v_r_dot, control.omega_r_dot)


def test_linearised_loop_is_a_skew_part_minus_the_gains():
    A = sp.Matrix(control.linearised_loop())
    D = sp.diag(k1, 0, k2, k3, k4)
    S = A + D
    assert S + S.T == sp.zeros(5, 5)
    assert S[0, 1] == control.omega_r and S[1, 2] == control.v_r and S[0, 3] == 1 and S[2, 4] == 1


def test_the_numeric_linearised_loop_is_the_symbolic_one():
    values = {control.v_r: 1.5, control.omega_r: -0.7, k1: 2.0, k2: 3.0, k3: 4.0, k4: 5.0}
    expected = np.array(control.linearised_loop().xreplace(values), dtype=float)
    assert np.array_equal(numeric.linearised_loop_function()(1.5, -0.7, 2.0, 3.0, 4.0, 5.0), expected)
    assert np.array_equal(stability.linearised_matrix(0.0, TABLE_I, constant(1.5, -0.7))[1],
                          [0.7, 0.0, 1.5, 0.0, 0.0])


def test_error_state_function_refuses_anything_but_the_errors():
    V1 = numeric.error_state_function(control.lyapunov_V1())
    assert V1(0.0, 2.0, math.pi, 9.0, 9.0) == pytest.approx(4.0)
    with pytest.raises(ValueError, match=r"depend on x_e, y_e, phi_e, e_4, e_5 and the parameters only, "
                                         r"got k1, k2, omega\(t\), omega_r\(t\), v\(t\), v_r\(t\) "):
        numeric.error_state_function(control.lyapunov_V2())   # holds v, omega and the reference
    V2 = numeric.error_state_function(control.lyapunov_V2_errors())   # (24): V1 + e4^2/2 + e5^2/2
    assert V2(0.0, 0.0, 0.0, 3.0, 4.0) == pytest.approx(12.5)
    assert V2(0.0, 2.0, math.pi, 0.0, 0.0) == pytest.approx(4.0)


def test_the_period_of_the_paper_reference_is_two_pi():
    assert stability.REFERENCE_PERIOD == pytest.approx(2 * math.pi, rel=1e-13, abs=0)


def test_monodromy_of_a_constant_reference_is_the_matrix_exponential():
    reference, period = constant(2.0, 2.0), 1.3
    A = stability.linearised_matrix(0.0, TABLE_I, reference)
    found = stability.monodromy(TABLE_I, reference, period, atol=1e-20).matrix
    assert np.allclose(found, scipy.linalg.expm(A * period), rtol=1e-9, atol=1e-18)


def test_monodromy_of_a_varying_reference_obeys_liouville():
    # det Phi(T) = exp(integral of tr A) = exp(-T (k1 + k2 + k3 + k4)), over a period short
    # enough that every multiplier is resolved
    period = 0.5

    def reference(time):
        return (2.0 + math.cos(4 * math.pi * time), 2.0 + math.sin(4 * math.pi * time), 0.0, 0.0)
    floquet = stability.monodromy(TABLE_I, reference, period)
    # abs=0: the determinant is 2.5e-8, and approx's default abs=1e-12 would be 4e-5 of it
    assert np.linalg.det(floquet.matrix) == pytest.approx(math.exp(-period * sum(GAINS)), rel=1e-8,
                                                          abs=0)
    liouville = stability.liouville_determinant(TABLE_I, reference, period)
    assert liouville == pytest.approx(np.prod(floquet.multipliers).real, rel=1e-8, abs=0)


def test_the_module_quotes_the_product_of_the_multipliers_only_as_computed():
    # a product of all five multipliers typed into the text (once 2.7e-96) must be Liouville's
    text = pathlib.Path(stability.__file__).read_text()
    typed = re.findall(r"(\d\.\d+)e-(9\d)\b", text)
    computed = stability.liouville_determinant()
    assert typed, "the module should show the product of the multipliers (its example)"
    for mantissa, power in typed:
        assert f"{float(mantissa) * 10.0 ** -int(power):.{len(mantissa) - 2}e}" == (
            f"{computed:.{len(mantissa) - 2}e}"), (mantissa, power, computed)


def test_the_paper_reference_multipliers_do_not_depend_on_the_start_of_the_period():
    one, other = stability.monodromy(), stability.monodromy(t0=2.0)
    assert np.allclose(one.multipliers[:2], other.multipliers[:2], rtol=1e-7, atol=0)
    assert one.spectral_radius < 1e-4 and one.slowest_exponent == pytest.approx(
        math.log(one.spectral_radius) / (2 * math.pi))


@pytest.mark.slow
def test_the_nonlinear_flow_gives_the_same_largest_multiplier():
    variational, differences = stability.monodromy(), stability.monodromy_by_differences()
    assert differences.method == "differences" and variational.method == "variational"
    assert differences.spectral_radius == pytest.approx(variational.spectral_radius, rel=1e-5, abs=0)


def test_a_perturbed_start_changes_the_radius_by_no_more_than_its_size():
    plain = stability.monodromy().spectral_radius
    layout.perturb_starts(1e-12)
    try:
        # it moves by 2e-12 of itself; abs=0, as the radius is 2e-5 (approx's default abs=1e-12)
        assert stability.monodromy().spectral_radius == pytest.approx(plain, rel=1e-9, abs=0)
    finally:
        layout.perturb_starts(0)


def test_error_start_gives_the_errors_asked_for():
    errors = (0.1, -0.2, 0.3, 0.05, -0.04)
    pose0, velocity0 = stability.error_start(errors)
    run = simulate(start=Start(pose0, velocity0), t_final=0.01)
    found = [run.x_e[0], run.y_e[0], run.phi_e[0], run.e4[0], run.e5[0]]
    assert np.allclose(found, errors, atol=1e-12)


@pytest.mark.parametrize("call, message", [
    (lambda: stability.monodromy(period=3.0), "must have the period 3 s"),
    (lambda: stability.monodromy(period=-1.0), "period must be > 0, got -1.0"),
    (lambda: stability.monodromy(rtol=1e-20), "rtol must lie in"),
    (lambda: stability.monodromy(t0=math.nan), "t0 must be finite, got nan"),
    (lambda: stability.monodromy(t0=True), "t0 must be a real number, got True"),
    (lambda: stability.monodromy(reference=lambda time: (1.0, 2.0)), "reference must return 4"),
    (lambda: stability.monodromy_by_differences(step=0.0), "step must be > 0, got 0.0"),
    (lambda: stability.error_start((0.0, 0.0, 0.0)), "errors must be a sequence of 5"),
])
def test_bad_input_is_refused_by_name(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_a_robot_of_the_wrong_type_is_a_type_error():
    with pytest.raises(TypeError, match="params must be a RobotParameters"):
        stability.monodromy(params="Table I")


def test_floquet_key_numbers_have_the_form_of_the_key_numbers():
    numbers = floquet_key_numbers()
    assert list(numbers) == list(FLOQUET_DEFINITIONS)
    radius, exponent = (numbers[k]["value"] for k in FLOQUET_DEFINITIONS)
    assert 0 < radius < 1 and exponent == pytest.approx(math.log(radius) / (2 * math.pi))
    assert {e["unit"] for e in numbers.values()} == {"1", "1/s"}
    assert all(e["paper_value"] is None and e["definition"] for e in numbers.values())


# --- the published numbers, against routes of their own -------------------------------------

def published():
    return json.loads((ROOT / "figures" / "key_numbers.json").read_text())


def typed_A(time, gains=GAINS):
    """A(t) of Sec. V's reference as derivations/07 prints it: S(t) - diag(k1, 0, k2, k3, k4)."""
    g1, g2, g3, g4 = gains
    v, w = 2.0, 2.0 + math.sin(time)
    return np.array([[-g1, w, 0, 1, 0], [-w, 0, v, 0, 0], [0, -v, -g2, 0, 1], [-1, 0, 0, -g3, 0],
                     [0, 0, -1, 0, -g4]])


def magnus_monodromy(steps=1000, period=2 * math.pi):
    """Phi(2 pi, 0) as a product of exponentials: the 4th-order Magnus method (two Gauss nodes)."""
    h, node = period / steps, math.sqrt(3) / 6
    Phi = np.eye(5)
    for i in range(steps):
        a1, a2 = typed_A((i + 0.5 - node) * h), typed_A((i + 0.5 + node) * h)
        omega = h / 2 * (a1 + a2) + math.sqrt(3) / 12 * h**2 * (a2 @ a1 - a1 @ a2)
        Phi = scipy.linalg.expm(omega) @ Phi
    return Phi


@pytest.mark.slow
def test_the_published_floquet_numbers_are_those_of_a_magnus_product():
    # not DOP853 on ddmr's generated A(t): exponentials of the printed A(t); a halved step
    # changes the radius by less than 1e-8 of itself, far below the 4 figures published
    radius = np.abs(np.linalg.eigvals(magnus_monodromy())).max()
    file = published()
    assert round_significant(radius, FLOQUET_DIGITS) == file["floquet_spectral_radius"]["value"]
    exponent = math.log(radius) / (2 * math.pi)
    assert round_significant(exponent, FLOQUET_DIGITS) == file["floquet_slowest_exponent"]["value"]


def W_dot_function(mu, v_r=2.0):
    """W' along the closed loop for a reference of constant speed v_r, derived here from
    ddmr.control's loop and W = |eps|^2/2 + mu v_r y_e phi_e as 07 prints it: f(eps..., omega_r)."""
    state = sp.Matrix(control.ERROR_STATE)
    W = (state.T * state)[0] / 2 + mu * control.v_r * control.y_e * control.phi_e
    rate = (sp.Matrix([W]).jacobian(state) * sp.Matrix(control.closed_loop()))[0]
    w = sp.Symbol("w")
    values = {control.v_r: v_r, control.omega_r: w, k1: GAINS[0], k2: GAINS[1], k3: GAINS[2],
              k4: GAINS[3]}
    return sp.lambdify([*state, w], sp.expand(rate.xreplace(values)), "numpy")


def ball(radius, n, seed):
    """n points spread over the ball |eps| <= radius (uniform in direction, the radius
    weighted to the surface, where the inequality is tightest)."""
    rng = np.random.default_rng(seed)
    u = rng.standard_normal((n, 5))
    u /= np.linalg.norm(u, axis=1)[:, None]
    return (u * radius * rng.uniform(0, 1, n)[:, None] ** 0.2).T


@pytest.mark.slow
def test_the_published_stability_numbers_do_what_they_claim():
    file = {k: published()[k]["value"] for k in STABILITY_DEFINITIONS}
    mu, c, rate = file["stability_mu_star"], file["stability_c"], file["stability_rate_bound"]
    assert rate == pytest.approx(2 * c / 3, rel=1e-5, abs=0)
    # Q(t) >= c at mu*: Q of the printed W' along the linearised loop, over omega_r in [1, 3]
    for w in np.linspace(1, 3, 201):
        Q = np.array([[5, 0, mu * 2 * w / 2, 0, 0], [0, mu * 4, 10 * mu * 2 / 2, 0, -mu * 2 / 2],
                      [mu * 2 * w / 2, 10 * mu * 2 / 2, 10 - mu * 4, 0, 0], [0, 0, 0, 10, 0],
                      [0, -mu * 2 / 2, 0, 0, 10]])
        assert np.linalg.eigvalsh(Q).min() >= c * (1 - 1e-5), w
    # W' <= -(c/2) |eps|^2 inside each proved radius, at points spread over the ball
    W_dot = W_dot_function(mu)
    for key in ("stability_radius_proved", "stability_radius_certified"):
        eps = ball(file[key], 20000, seed=1)
        for w in (1.0, 3.0):   # W' is affine in omega_r
            assert np.all(W_dot(*eps, w) <= -(c / 2) * (1 - 1e-6) * np.sum(eps**2, axis=0)), key
    # ... and not just beyond the measured one: the witness of a second search
    found = region.measured_radius(samples=3000, seed=7)
    assert found.radius == pytest.approx(file["stability_radius_measured"], abs=0.005)
    beyond = 1.001 * np.array(found.witness)
    assert W_dot(*beyond, found.omega_r) > -(c / 2) * np.sum(beyond**2)
    assert file["stability_radius_ratio"] == pytest.approx(
        file["stability_radius_certified"] / file["stability_radius_measured"], rel=2e-3, abs=0)


@pytest.mark.slow
def test_key_numbers_json_holds_the_stability_numbers_ddmr_computes():
    computed = stability_key_numbers()
    file = published()
    for key, entry in computed.items():
        assert file[key]["value"] == round_significant(entry["value"], STABILITY_DIGITS[key]), key
        assert file[key]["unit"] == entry["unit"] and file[key]["definition"] == entry["definition"]


def test_stability_key_numbers_have_the_form_of_the_key_numbers():
    numbers = stability_key_numbers()
    assert list(numbers) == list(STABILITY_DEFINITIONS) == list(STABILITY_DIGITS)
    assert all(e["paper_value"] is None and e["definition"] and e["unit"] for e in numbers.values())
    values = {k: e["value"] for k, e in numbers.items()}
    assert 0 < values["stability_radius_proved"] < values["stability_radius_certified"] < (
        values["stability_radius_measured"]), values


# --- the region certificate -------------------------------------------------------------------

def test_the_general_certificate_holds_at_points_of_another_box():
    # references with |v_r| in [0.5, 3], omega_r in [-4, 4], |v_r'| <= 2: Q >= c on the box's
    # corners and inside, and W' <= -(c/2)|eps|^2 on |eps| <= r at sampled references
    bounds = region.ReferenceBounds(0.5, 3.0, -4.0, 4.0, 2.0)
    cert = region.certificate(bounds)
    W_rate, Q = region.lyapunov_rates()
    args = [*control.ERROR_STATE, control.v_r, control.omega_r, control.v_r_dot, region.MU,
            k1, k2, k3, k4]
    rate = sp.lambdify(args, W_rate, "numpy")
    Q_of = sp.lambdify(args[5:], Q, "numpy")
    rng = np.random.default_rng(3)
    for _ in range(200):
        v = rng.choice([-1, 1]) * rng.uniform(0.5, 3.0)
        w, a = rng.uniform(-4, 4), rng.uniform(-2, 2)
        Q_here = np.array(Q_of(v, w, a, cert.mu, *GAINS), dtype=float)
        assert np.linalg.eigvalsh(Q_here).min() >= cert.c
        eps = ball(cert.radius, 200, seed=int(rng.integers(1000)))
        decrease = -(cert.c / 2) * np.sum(eps**2, axis=0)
        assert np.all(rate(*eps, v, w, a, cert.mu, *GAINS) <= decrease)


def test_the_vertex_matrix_is_W_dot_at_xi_phi_and_sigma_sinc():
    M = region.vertex_matrix()
    W_rate = region.lyapunov_rates()[0].xreplace({control.v_r_dot: 0})
    state = sp.Matrix(control.ERROR_STATE)
    form = (state.T * M * state)[0].xreplace(
        {region.XI: control.phi_e, region.SIGMA: sp.sin(control.phi_e) / control.phi_e})
    assert sp.simplify(sp.expand(form + W_rate)) == 0
    for s in (region.XI, region.SIGMA, control.omega_r):   # affine in each
        assert sp.diff(M, s, 2) == sp.zeros(5, 5), s


def test_the_interval_test_of_positive_definiteness():
    exact = [[iv.mpf(2), iv.mpf(-1)], [iv.mpf(-1), iv.mpf(2)]]
    assert region._positive_definite(exact)
    assert not region._positive_definite([[iv.mpf(1), iv.mpf(2)], [iv.mpf(2), iv.mpf(1)]])
    # positive definite, but by less than the 53 bits hold: nothing is proved
    tiny = iv.mpf(1) + iv.mpf("1e-30")
    assert not region._positive_definite([[iv.mpf(1), iv.mpf(1)], [iv.mpf(1), tiny]])


@pytest.mark.slow
def test_the_certified_radius_is_proved_and_the_next_is_not():
    radius = region.certified_radius()
    assert region.region_holds(radius) and not region.region_holds(radius + 0.01)
    assert not region.region_holds(3.1)   # beyond the measured radius: must not be "proved"


@pytest.mark.slow
def test_two_searches_measure_the_same_radius():
    one, other = region.measured_radius(), region.measured_radius(samples=4000, seed=11)
    assert one.radius == pytest.approx(other.radius, rel=1e-4, abs=0)


@pytest.mark.parametrize("call, message", [
    (lambda: region.ReferenceBounds(0.0, 2.0, 1.0, 3.0, 0.0), "v_min must be > 0, got 0.0"),
    (lambda: region.ReferenceBounds(3.0, 2.0, 1.0, 3.0, 0.0), "v_min must be <= v_max"),
    (lambda: region.ReferenceBounds(2.0, 2.0, 3.0, 1.0, 0.0), "omega_min must be <= omega_max"),
    (lambda: region.ReferenceBounds(2.0, 2.0, 1.0, 3.0, -1.0), "v_dot_max must be >= 0"),
    (lambda: region.certificate(bounds=(2, 2, 1, 3, 0)), "bounds must be a ReferenceBounds"),
    (lambda: region.certified_radius(region.ReferenceBounds(1.0, 2.0, 1.0, 3.0, 0.0)),
     "a reference of constant speed"),
    (lambda: region.region_holds(4.0), "radius must lie in"),
    (lambda: region.measured_radius(samples=5), "samples must be an integer in"),
    (lambda: region.certified_radius(kappa=-1.0), "kappa must be > 0"),
    (lambda: region.interval_function([], sp.tan(sp.Symbol("s"))), "sin, cos, exp, sqrt, abs"),
])
def test_bad_certificate_input_is_refused_by_name(call, message):
    with pytest.raises(ValueError, match=message):
        call()


# --- the stability result in words: exactly as strong as 07 proves it --------------------------

NOTEBOOK = ROOT / "derivations" / "07_stability_proof.ipynb"


def markdown_07():
    cells = json.loads(NOTEBOOK.read_text())["cells"]
    return {c["id"]: " ".join("".join(c["source"]).split())
            for c in cells if c["cell_type"] == "markdown"}


def e34_text():
    import importlib.util
    spec = importlib.util.spec_from_file_location("errata", ROOT / "tools" / "errata.py")
    errata = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(errata)
    entry = next(e for e in errata.parse() if e["id"] == "E34")
    return " ".join(" ".join(entry[k] for k in ("summary", "Corrected", "Impact")).split())


#: Wording that says more or less than 07 proves, and why.
MISSTATED = [
    ("no rate uniform in the initial time and state",
     "reads as if a non-uniformity were proved: the argument only gives no uniform rate"),
    ("not proved: any region of attraction",
     "07 proves that {V2 < 2, |phi_e| < pi} lies in the region of attraction, and regions of "
     "uniform exponential convergence"),
    ("what stays unproved is any region of attraction", "as above"),
    ("only a simulation can say", "other arguments could; none of 07's covers that start"),
    ("autonomous systems only", "LaSalle's principle has a version for periodic systems"),
    ("holds only under a condition on the reference",
     "(A2) is sufficient, not necessary (a reference turning on the spot is tracked)"),
]


@pytest.mark.parametrize("phrase, why", MISSTATED, ids=[p for p, _ in MISSTATED])
def test_07_and_e34_say_what_is_proved(phrase, why):
    texts = {"07": " ".join(markdown_07().values()), "E34": e34_text()}
    for where, text in texts.items():
        assert phrase not in text.lower(), f"{where}: {phrase!r}: {why}"


def test_07_quotes_the_published_numbers_as_the_file_holds_them():
    file = {k: v["value"] for k, v in published().items()}
    text = markdown_07()
    results, opening = text["md-67"], text["md-0"]
    mantissa, power = f"{file['floquet_spectral_radius']:.3e}".split("e")
    assert f"spectral radius ${mantissa}\\times10^{{{int(power)}}}$" in results
    assert f"slowest exponent ${file['floquet_slowest_exponent']:g}$" in results
    mu, c = file["stability_mu_star"], file["stability_c"]
    assert f"$\\mu^* = {mu:.4f}$, $c = {c:.4f}$" in results
    assert f"$2c/3 = {file['stability_rate_bound']:.4f}$" in results
    proved, certified = file["stability_radius_proved"], file["stability_radius_certified"]
    measured, ratio = file["stability_radius_measured"], file["stability_radius_ratio"]
    assert (f"**proved** {proved:.4f} by the general bound and {certified:.2f} by the interval "
            f"certificate") in results
    assert f"**measured** {measured:.3g}" in results and f"proved/measured {ratio:.3g}" in results
    assert f"the general bound's {proved / measured:.2g})" in results
    assert (f"gives $r = {proved:.4f}$; an interval-arithmetic certificate for that reference "
            f"proves {certified:.2f}") in opening
    assert f"fail at $|\\varepsilon| = {measured:.3g}$ (measured" in opening


@pytest.mark.slow  # 300,000 evaluations: about 3 s
def test_monodromy_bounds_its_work(monkeypatch):
    """A period of a million seconds (the reference repeats after it) is refused after MAX_RHS
    evaluations, naming the bound, not integrated for minutes.  The bound is lowered here (the
    default's 300000 evaluations took 3 s), so the refusal is reached by the same count sooner."""
    def steady(time):
        return (2.0, 1.0, 0.0, 0.0)
    assert stability.MAX_RHS == 300_000
    monkeypatch.setattr(stability, "MAX_RHS", 3000)
    with pytest.raises(RuntimeError, match="more than MAX_RHS = 3000 evaluations"):
        stability.monodromy(TABLE_I, steady, 1e6, rtol=1e-12, atol=1e-14)
