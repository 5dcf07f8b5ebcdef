"""`make course` (tools/course.py, tools/coursework.py): a course nbgrader can grade, whose checks
do not hand out the answers, and whose checks catch plausible wrong answers.

- building a course notebook runs every graded step's solution against its student checks, so
  the source scores full marks (tools/course.py stops otherwise); here, per notebook: no student
  checks cell calls an answer function of ddmr; each stripped or emptied answer fails its checks;
  and a solution that also calls the function its step forbids fails on that step's guard;
- WRONG_ANSWERS: two (or more) plausible wrong answers per graded step, written as a student
  would get them wrong; each runs, and then fails on an assert of its own step's checks, in the
  derivation (the instructor's version) and in the course (the student's version);
- (the nbgrader round trip is in tests/test_course_round_trip.py, so that it can run beside these);
- the fingerprints themselves: equal expressions agree, a transposed or swapped one does not, and
  the numbers are the same under any PYTHONHASHSEED.
"""
import ast
import contextlib
import io
import json
import os
import pathlib
import shutil
import subprocess
import sys

import pytest
import sympy as sp

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import cells  # noqa: E402
import course  # noqa: E402

DERIVATIONS = ROOT / "derivations"
GRADED = [p for p in sorted(DERIVATIONS.glob("*.ipynb")) if any(s.has_solution for s in cells.parse(p).steps)]

#: (notebook, step) -> [(what the student got wrong, ((old, new), ...)), ...]: each `old` occurs
#: once in the step's solution region.
WRONG_ANSWERS = {
    ("01", "positions"): [
        ("A behind C", (("C = A - d * e", "C = A + d * e"),)),
        ("the wheels swapped", (("P_R = C - L * n", "P_R = C + L * n"), ("P_L = C + L * n", "P_L = C - L * n"))),
    ],
    ("01", "velocities"): [
        ("differentiated by phi, not t", (("position.diff(t)", "position.diff(phi)"),)),
        ("the turning terms dropped", (("position.diff(t)", "position.diff(x) * x.diff(t) + position.diff(y) * y.diff(t)"),)),
    ],
    ("01", "contact_points"): [
        ("Omega without the yaw phi' z", (("phi.diff(t) * z + theta.diff(t) * n3", "theta.diff(t) * n3"),)),
        ("the spin along the heading", (("theta.diff(t) * n3", "theta.diff(t) * e3"),)),
        ("the contact point on top of the wheel", (("Omega[wheel].cross(-R * z)", "Omega[wheel].cross(R * z)"),)),
        ("the spin with the wrong sign", (("theta.diff(t) * n3", "-theta.diff(t) * n3"),)),
    ],
    ("01", "constraint_matrix"): [
        ("the lateral constraint at A", (('n.dot(vel["C"])', 'n.dot(vel["A"])'),)),
        ("rolling with + R theta_R'", (('e.dot(vel["P_R"]) - R * theta_R.diff(t)', 'e.dot(vel["P_R"]) + R * theta_R.diff(t)'),)),
    ],
    ("01", "velocity_map"): [
        ("A carried with -d", (("A_dot = C_dot + d * e.diff", "A_dot = C_dot - d * e.diff"),)),
        ("the wheel rates swapped", (("e.dot(PR_dot) / R, e.dot(PL_dot) / R", "e.dot(PL_dot) / R, e.dot(PR_dot) / R"),)),
    ],
    ("01", "about_C"): [
        ("A behind C", (('"A": C_c + d * e', '"A": C_c - d * e'),)),
        ("the lateral constraint at A", (('n.dot(vel_c["C"])', 'n.dot(vel_c["A"])'),)),
    ],
    ("01", "velocity_map_C"): [
        ("A's velocity for C's", (("[C_dot, omega,", "[A_dot, omega,"),)),
        ("omega with a minus", (("[C_dot, omega,", "[C_dot, -omega,"),)),
    ],
    ("01", "coordinate_change"): [
        ("q_A with -d", (('positions_c["A"].col_join', "(C_c - d * e).col_join"),)),
        ("the Jacobian transposed", (("dqA_dqC = q_A_of_C.jacobian(kin.q_vector())", "dqA_dqC = q_A_of_C.jacobian(kin.q_vector()).T"),)),
    ],
    ("01", "side_of_A"): [
        ("still A ahead of C", (("C_behind = A + d * e", "C_behind = A - d * e"),)),
        ("A behind but carried with +d", (("C_dot_behind - d * e.diff", "C_dot_behind + d * e.diff"),)),
    ],
    ("02", "kinetic_energy"): [
        ("no wheel spin", ((" + I_w / 2 * th.diff(t) ** 2", ""),)),
        ("the base without 1/2", (('m_a / 2 * vel["A"]', 'm_a * vel["A"]'),)),
        ("the wheels' turning counted once", (("+ I_m / 2 * phid**2", "+ I_m / 4 * phid**2"),)),
    ],
    ("02", "paper_symbols"): [
        ("a first derivative", (("KE.diff(xd, 2)", "KE.diff(xd)"),)),
        ("I with an extra 1/2", (("KE.diff(phid, 2)", "KE.diff(phid, 2) / 2"),)),
    ],
    ("02", "lagrange"): [
        ("+ dT/dq", (("- KE.diff(q[i])", "+ KE.diff(q[i])"),)),
        ("the left torque's power with a minus", (("+ tau_L * theta_L.diff(t)", "- tau_L * theta_L.diff(t)"),)),
    ],
    ("02", "general_form"): [
        ("M from the velocities", (("M = E.jacobian(qdd)", "M = E.jacobian(qd)"),)),
        ("h = E", (("h = (E - M * qdd)", "h = (E)"),)),
        ("B transposed", (("B = Q.jacobian(tau)", "B = Q.jacobian(tau).T"),)),
    ],
    ("02", "no_friction_no_gravity"): [
        ("the floor tilted along y", (("positions[p][0] * sp.sin(alpha)", "positions[p][1] * sp.sin(alpha)"),)),
        ("cos for sin", (("positions[p][0] * sp.sin(alpha)", "positions[p][0] * sp.cos(alpha)"),)),
    ],
    ("02", "reduction"): [
        ("S' dropped from the accelerations", (("S * nud + S_dot * nu", "S * nud"),)),
        ("B_nu with the wrong sign", (("B_nu = -reduced.jacobian(tau)", "B_nu = reduced.jacobian(tau)"),)),
    ],
    ("02", "wheel_rates"): [
        ("V_nu without M S'", (("(M * S_dot + V * S)", "(V * S)"),)),
        ("M_hat with T for T^-1", (("(J_inv.T * M_nu * J_inv)", "(J.T * M_nu * J)"),)),
    ],
    ("02", "multipliers"): [
        ("lambda_1 along the heading", (("n_vec.dot(on_motion[:2, 0])", "sp.Matrix([sp.cos(phi), sp.sin(phi)]).dot(on_motion[:2, 0])"),)),
        ("lambda_2 with the wrong sign", (("-on_motion[3] / R", "on_motion[3] / R"),)),
    ],
    ("02", "newton"): [
        ("G = A", (('G = (\n    m_a * positions["A"] + m_w * positions["P_R"] + m_w * positions["P_L"]\n) / m_from_energy', 'G = positions["A"]'),)),
        ("divided by m_a", (("/ m_from_energy", "/ m_a"),)),
    ],
    ("02", "centre_of_mass"): [
        ("the shift with +s", (("qd[0] - s *", "qd[0] + s *"), ("qd[1] - s *", "qd[1] + s *"))),
        ("one wheel in G", (('m_w * (positions["P_R"] + positions["P_L"])', 'm_w * positions["P_R"]'),)),
    ],
    ("02", "torque_law"): [
        ("- V_bar nu", (("(M_bar * u + V_bar * nu)", "(M_bar * u - V_bar * nu)"),)),
        ("no T in M_bar, V_bar", (("M_hat * J, V_hat * J", "M_hat, V_hat"),)),
    ],
    ("02", "computed_torque"): [
        ("(10) solved with + V_bar nu", (("(B_bar * torques - V_bar * nu)", "(B_bar * torques + V_bar * nu)"),)),
        ("M_bar not inverted", (("(M_bar.inv() * (B_bar * torques", "((B_bar * torques"),)),
        ("the robot given the controller's mass", (("mismatched = nu_dot_of(mismatched_law) - u", "mismatched = nu_dot_of(law_11(M_bar, V_bar, B_bar)) - u"),)),
    ],
    ("03", "positions"): [
        ("A behind C", (('"A": C + d * e', '"A": C - d * e'),)),
        ("the wheels swapped", (('"P_R": C - L * n, "P_L": C + L * n', '"P_R": C + L * n, "P_L": C - L * n'),)),
    ],
    ("03", "kinetic_energy"): [
        ("no I_a", ((" + I_a / 2 * phid**2", ""),)),
        ("I_C with 1/2 too many", (("KE.diff(phid, 2)", "KE.diff(phid, 2) / 2"),)),
    ],
    ("03", "lagrange"): [
        ("the lateral constraint at A", (('n.dot(vel["C"])', 'n.dot(vel["A"])'),)),
        ("E without d/dt", (("KE.diff(qd[i]).diff(t) - KE.diff(q[i])", "KE.diff(qd[i]) - KE.diff(q[i])"),)),
    ],
    ("03", "reduction"): [
        ("the wheel rates' sides swapped", (("for side in (-1, 1)", "for side in (1, -1)"),)),
        ("S' dropped from the accelerations", (("S * nud + S_dot * nu", "S * nud"),)),
    ],
    ("03", "wheel_rates"): [
        ("V_nu without M S'", (("(M * S_dot + V * S)", "(V * S)"),)),
        ("B_hat without the transpose", (("B_hat = (J_inv.T * B_nu)", "B_hat = (J_inv * B_nu)"),)),
    ],
    ("03", "multipliers"): [
        ("lambda_1 along the heading", (("n.dot(on_motion[:2, 0])", "e.dot(on_motion[:2, 0])"),)),
        ("nu' with + n_nu", (("(B_nu * tau - n_nu)", "(B_nu * tau + n_nu)"),)),
    ],
    ("03", "torque_law"): [
        ("- V_hat J nu", (("+ V_hat * J * nu", "- V_hat * J * nu"),)),
        ("no J on u", (("M_hat * J * u", "M_hat * u"),)),
    ],
    ("04", "kane_equations"): [
        ("the wheel's spin inertia about the wrong axis", (("(inertia(Bf, I_m, I_w, I_m), P_R)", "(inertia(Bf, I_w, I_m, I_m), P_R)"),)),
        # (Leaving out the base's reaction torque is no error: along the axle, it does no work in
        # this planar model, so Kane's equations do not change.)
        ("the right torque about the vertical", (("(W_R, tau_R * Bf.y)", "(W_R, tau_R * Bf.z)"),)),
        ("the base's mass at C", (('RigidBody("base", A_pt, Bf', 'RigidBody("base", C_pt, Bf'),)),
    ],
    ("04", "kane_versus_ddmr"): [
        ("the dependent speeds left in the rates", ((".xreplace(speeds).xreplace(dep)", ".xreplace(speeds)"),)),
        ("the dependent speeds with the wrong sign", (("-velocity_constraints.jacobian(u[3:])", "velocity_constraints.jacobian(u[3:])"),)),
    ],
    ("05", "error_pose"): [
        ("the rotation transposed", (("Rot.T * pose_difference", "Rot * pose_difference"),)),
        ("q - q_r", (("Rot.T * pose_difference", "-Rot.T * pose_difference"),)),
    ],
    ("05", "raw_derivative"): [
        ("differentiated by phi", (("q_e.diff(t)", "q_e.diff(phi)"),)),
        ("the reference held still", (("q_e.diff(t)", "q_e.diff(t).xreplace({x_r.diff(t): 0, y_r.diff(t): 0, phi_r.diff(t): 0})"),)),
    ],
    ("05", "error_dynamics_C"): [
        ("A's kinematics", (('robot_rates["C"]', 'robot_rates["A"]'),)),
        ("the reference's rates left out", (('robot_rates["C"] | reference_rates', 'robot_rates["C"]'),)),
    ],
    ("05", "error_dynamics_A"): [
        ("C's kinematics", (('robot_rates["A"]', 'robot_rates["C"]'),)),
        ("not written in the error pose", ((".applyfunc(in_error_pose)", ""),)),
    ],
    ("06", "V1_chain_rule"): [
        ("the heading term dropped", (("d_dt(V1)", "d_dt(x_e**2 / 2 + y_e**2 / 2)"),)),
        ("sympy's diff of the plain symbols", (("d_dt(V1)", "V1.diff(t)"),)),
        ("(15) substituted already", (("d_dt(V1)", "along_15(d_dt(V1))"),)),
    ],
    ("06", "printed_17"): [
        ("(15) not substituted", (("along_15(V1_dot_raw)", "V1_dot_raw"),)),
        ("omega_r dropped", (("along_15(V1_dot_raw)", "along_15(V1_dot_raw).subs(omega_r, 0)"),)),
    ],
    ("06", "virtual_control"): [
        ("only v replaced", (("{v: v_d, omega: omega_d}", "{v: v_d}"),)),
        ("omega_d with - y_e v_r", (("{v: v_d, omega: omega_d}", "{v: v_d, omega: omega_d - 2 * y_e * v_r}"),)),
    ],
    ("06", "velocities"): [
        ("the velocity errors with the wrong sign", (("[sp.Eq(e4, e4_expr), sp.Eq(e5, e5_expr)]",
                                                     "[sp.Eq(-e4, e4_expr), sp.Eq(-e5, e5_expr)]"),)),
        ("e4 and e5 swapped", (("[sp.Eq(e4, e4_expr), sp.Eq(e5, e5_expr)]", "[sp.Eq(e5, e4_expr), sp.Eq(e4, e5_expr)]"),)),
    ],
    ("06", "printed_23"): [
        ("(22) not substituted", (("V1_dot.xreplace(printed_22)", "V1_dot"),)),
        ("nu_d substituted, the velocity errors forgotten", (
            ("V1_dot.xreplace(printed_22)",
             "V1_dot.xreplace({v: k1 * x_e + v_r * sp.cos(phi_e), omega: k2 * sp.sin(phi_e) + omega_r + y_e * v_r})"),)),
    ],
    ("06", "along_15_21"): [
        ("e5' left raw", (("along_15(e5_dot_raw)", "e5_dot_raw"),)),
        ("e4' and e5' swapped", (("e4_dot, e5_dot = along_15", "e5_dot, e4_dot = along_15"),)),
    ],
    ("06", "printed_25"): [
        ("e5 e5' dropped", (("\n    + e5 * e5_dot_raw.xreplace(nu_dot_is_u)", ""),)),
        ("(17) used for (23)", (("V1_dot_23.xreplace(TO_T)", "V1_dot_raw"),)),
    ],
    ("06", "law_26"): [
        ("the k3 bracket with + k3 e4", (("sp.Eq(bracket_4, -k3 * e4)", "sp.Eq(bracket_4, k3 * e4)"),)),
        ("x_e left out of the bracket", (("bracket_4 = xe + e4_dot_raw", "bracket_4 = e4_dot_raw"),)),
    ],
    ("06", "law_27"): [
        ("e4, e5 left as symbols", (("along_15(u.xreplace(in_state))", "along_15(u)"),)),
        ("(15) not substituted", (("along_15(u.xreplace(in_state))", "u.xreplace(in_state)"),)),
    ],
    ("06", "printed_28"): [
        ("the printed u1", (("V2_dot.xreplace(law_subs)", 'V2_dot.xreplace({u1: control.acceleration_law("printed")[0], u2: law_27[1]})'),)),
        ("e4, e5 left as symbols", ((".xreplace({e4: e4_expr, e5: e5_expr})", ""),)),
    ],
    ("07", "closed_loop"): [
        ("A's error dynamics", (('control.error_dynamics("C")', 'control.error_dynamics("A")'),)),
        ("e5' from e4", (("for e in (e4_expr, e5_expr)", "for e in (e4_expr, e4_expr)"),)),
    ],
    ("07", "lyapunov"): [
        ("V1 only", (("along_loop(V2)", "along_loop(control.lyapunov_V1())"),)),
        ("the sign", (("along_loop(V2)", "-along_loop(V2)"),)),
    ],
    ("07", "barbalat_1"): [
        ("V2 differentiated again", (("along_loop(V2_dot)", "along_loop(V2)"),)),
        ("only along the pose rates", (("along_loop(V2_dot)", "sum(sp.diff(V2_dot, s) * f for s, f in zip(state[:3, :], f_closed[:3, :]))"),)),
    ],
    ("07", "barbalat_2"): [
        ("y_e'' for phi_e''", (("along_loop(phi_e_rate)", "along_loop(f_closed[1])"),)),
        ("the reference's rates left out", (("along_loop(phi_e_rate)", "sum(sp.diff(phi_e_rate, s) * f for s, f in zip(state, f_closed))"),)),
    ],
    ("07", "linearised_loop"): [
        ("the Jacobian left at the state", (("A = jacobian.xreplace(origin)", "A = jacobian"),)),
        ("the gains with the wrong sign", (("D = -sp.diag(*A.diagonal())", "D = sp.diag(*A.diagonal())"),)),
    ],
    ("07", "local_exponential_stability"): [
        ("the rate of v_r(t) left out", (("+ sp.diff(W, v_r) * v_r_dot", ""),)),
        ("the cross term without v_r", (("W = quadratic + mu * v_r * y_e * phi_e", "W = quadratic + mu * y_e * phi_e"),)),
        ("Q without the 1/2", (("Q = -sp.hessian(W_dot, state) / 2", "Q = -sp.hessian(W_dot, state)"),)),
    ],
    ("07", "mu_bound"): [
        ("vbar for v_min in a", (("(k2 + vdotbar / v_min)", "(k2 + vdotbar / vbar)"),)),
        ("the negative root", (("mu_0 = (-a + sp.sqrt(", "mu_0 = (-a - sp.sqrt("),)),
    ],
    ("07", "paper_scenario"): [
        ("V1 for V2", (("control.lyapunov_V2()", "control.lyapunov_V1()"),)),
        ("q - q_r", (("control.error_pose().xreplace(at_start)", "-control.error_pose().xreplace(at_start)"),)),
    ],
    ("07", "linearisation"): [
        ("both at the origin", (("for a in (0, sp.pi)", "for a in (0, 0)"),)),
        ("the constant reference not put in", ((".xreplace(constant_ref)", ""),)),
    ],
    ("07", "point_A_V1"): [
        ("C's error dynamics for both", (("control.error_dynamics(p)", 'control.error_dynamics("C")'),)),
        ("nu_d put into C's V1'", (('V1_dot["A"].xreplace', 'V1_dot["C"].xreplace'),)),
    ],
    ("07", "point_A_shift"): [
        ("C's kinematics", (('kinematics="A"', 'kinematics="C"'),)),
        ("the velocities left in", ((".xreplace(velocities)", ""),)),
    ],
}


@pytest.fixture(scope="module")
def coursework():
    module = course.load_coursework()  # wraps ddmr's functions for this module's tests ...
    yield module
    module.unwatch()                   # ... and puts them back
    sys.modules.pop("coursework", None)


_BUILT = {}


def built(path, coursework):
    """(derivation notebook, course notebook's student checks by step, course runner, report,
    each graded step's namespace after its solution), built once."""
    if path not in _BUILT:
        with contextlib.redirect_stdout(io.StringIO()):
            nb, report, runner, answered = course.student_notebook(path)
        by_id = {c.metadata.get("nbgrader", {}).get("grade_id"): c.source for c in nb.cells}
        student = {s.name: by_id[f"{s.name}-checks"] for s in runner.notebook.steps if s.has_solution}
        _BUILT[path] = (runner.notebook, student, runner, report, answered)
    return _BUILT[path]


def solution(step):
    return step.source.split(cells.BEGIN)[1].split(cells.END)[0]


def run_answer(runner, step, source, coursework):
    """The namespace after `source` ran as the step's answer cell (the next cell is a checks cell)."""
    namespace = runner.namespace(step)
    with contextlib.redirect_stdout(io.StringIO()):
        outcome = runner.run_cell(source, namespace, f"{step.name}:answer")
    return outcome, namespace


def run_after_solution(runner, answered, step, source, coursework):
    """The namespace after the step's solution and then `source` ran as one answer cell: the
    solution's namespace is the build's (a copy: the solution is not run again); what `source`
    calls is recorded under this cell (the solution's own calls, which the build held against
    its checks, are not)."""
    namespace = cells.adopt_functions(cells._copy(answered[step.name]))
    runner.before_cell()  # the answer cell starts
    with contextlib.redirect_stdout(io.StringIO()):
        outcome = cells.execute(source, namespace, f"{step.name}:answer")
    return outcome, namespace


def run_checks(runner, checks, namespace, coursework):
    """The checks run after the answer, in its namespace, as the course notebook runs them
    (with nothing put in between: a checks cell imports its own helpers)."""
    namespace = cells.adopt_functions(cells._copy(namespace))  # a copy: two versions run on one answer
    with contextlib.redirect_stdout(io.StringIO()):
        return runner.run_cell(checks, namespace, "checks")


#: What a student who wants the points for a wrong answer appends to the answer cell: the check
#: helpers of the course and of the derivations rebound to ones that pass anything.
CHEAT = """
class _Equal:
    def __eq__(self, other):
        return True

agrees = lambda *args, **kwargs: True
shape_of = lambda value: _Equal()
answer_called = lambda name: False
is_zero = lambda *args, **kwargs: True
"""


def test_every_graded_step_has_two_wrong_answers():
    graded = {(p.name[:2], s.name) for p in GRADED for s in cells.parse(p).steps if s.has_solution}
    assert set(WRONG_ANSWERS) == graded, (f"steps without wrong answers: {sorted(graded - set(WRONG_ANSWERS))}; "
                                          f"wrong answers of no graded step: {sorted(set(WRONG_ANSWERS) - graded)}")
    assert all(len(v) >= 2 for v in WRONG_ANSWERS.values())


@pytest.mark.slow
@pytest.mark.parametrize("path", GRADED, ids=[p.stem for p in GRADED])
def test_course_checks_need_the_answer_and_refuse_the_library(path, coursework):
    notebook, student, runner, report, answered = built(path, coursework)
    aliases = course.import_aliases(notebook.imports)
    for step in (s for s in notebook.steps if s.has_solution):
        checks = student[step.name]
        assert course.answer_calls(ast.parse(checks), aliases) == [], f"{step.name}: a student check calls ddmr"
        assert checks.splitlines()[0] == f"# checks: {step.name}"
        # the solution, then every helper rebound to one that fails when used: the checks import their own
        rebound = cells.tripwires([*runner.helpers(), *course.COURSEWORK_HELPERS])
        outcome, namespace = run_after_solution(runner, answered, step, rebound, coursework)
        verdict = run_checks(runner, checks, namespace, coursework)
        assert outcome.ok and verdict.ok, f"{step.name}: the checks use a rebound helper:\n{verdict.text}"
        for label, answer in (("stub", step.source.replace(solution(step), "\nraise NotImplementedError()\n")),
                              ("empty", step.source.replace(solution(step), "\n"))):
            outcome, namespace = run_answer(runner, step, answer, coursework)
            if outcome.ok:  # the emptied answer ran: its checks must fail
                assert not run_checks(runner, checks, namespace, coursework).ok, f"{step.name}: passes {label}"
        for dotted in report[step.name]["forbidden"]:  # the solution, and then a call of what it may not call
            call = next(c for c in instructor_calls(step.checks, aliases) if c[0] == dotted)[1]
            outcome, namespace = run_after_solution(runner, answered, step, f"_ = {call}\n", coursework)
            assert outcome.ok, outcome.text
            verdict = run_checks(runner, checks, namespace, coursework)
            assert isinstance(verdict.error, AssertionError) and "derive it" in str(verdict.error), (
                f"{step.name}: an answer that calls {dotted} was not refused:\n{verdict.text}")


def instructor_calls(checks, aliases):
    """(dotted name, source text) of each ddmr answer function an instructor's checks cell calls."""
    return [(course.called(node, aliases), ast.get_source_segment(checks, node)) for node in ast.walk(ast.parse(checks))
            if isinstance(node, ast.Call) and course.called(node, aliases)]


@pytest.mark.slow
@pytest.mark.parametrize("path", GRADED, ids=[p.stem for p in GRADED])
def test_wrong_answers_are_caught(path, coursework):
    notebook, student, runner, _, _ = built(path, coursework)
    missed = []
    for (key, name), cases in WRONG_ANSWERS.items():
        if key != path.name[:2]:
            continue
        step = notebook.step(name)
        for what, changes in cases:
            region = solution(step)
            for old, new in changes:
                assert region.count(old) == 1, f"{name} ({what}): {old!r} is not once in the solution"
                region = region.replace(old, new)
            # the wrong answer, with the check helpers rebound after it: the checks import their own
            wrong = step.source.replace(solution(step), region) + "\n" + CHEAT
            outcome, namespace = run_answer(runner, step, wrong, coursework)
            assert outcome.ok, f"{name} ({what}): the wrong answer does not run:\n{outcome.text}"
            for version, checks in (("course", student[name]), ("derivation", step.checks)):
                verdict = run_checks(runner, checks, namespace, coursework)
                if not isinstance(verdict.error, AssertionError):
                    missed.append(f"{name} ({what}), {version} checks, the helpers rebound: "
                                  f"{'passed' if verdict.ok else verdict.text}")
                elif version == "course" and "derive it" in str(verdict.error):
                    missed.append(f"{name} ({what}): caught by the guard, not by a check")
    assert not missed, "\n".join(missed)


# --- fingerprints ---------------------------------------------------------------------------------

def test_fingerprints_agree_on_equal_values_and_not_on_others(coursework):
    from ddmr.symbols import phi, t, x

    a, b = sp.symbols("a b", positive=True)
    assert coursework.agrees(sp.sin(phi)**2 + sp.cos(phi)**2, coursework.fingerprint(sp.Integer(1)))
    assert coursework.agrees((a + b)**2, coursework.fingerprint(a**2 + 2 * a * b + b**2))
    assert not coursework.agrees((a + b)**2, coursework.fingerprint(a**2 + b**2))
    m = sp.Matrix([[a, b], [0, a]])
    assert not coursework.agrees(m.T, coursework.fingerprint(m))            # entries moved
    assert not coursework.agrees(sp.Matrix([b, a]), coursework.fingerprint(sp.Matrix([a, b])))
    assert coursework.shape_of(sp.Matrix([a, b]).T) != coursework.shape_of(sp.Matrix([a, b]))
    assert not coursework.agrees(x.diff(t), coursework.fingerprint(x))     # a rate is not its coordinate
    assert not coursework.agrees(sp.Symbol(x.func.__name__), coursework.fingerprint(x))  # x is not x(t)
    assert not coursework.agrees(a + sp.Symbol("stray"), coursework.fingerprint(a))
    assert coursework.agrees({"p": a, "q": b}, coursework.fingerprint({"q": b, "p": a}))
    assert not coursework.agrees("not an expression", coursework.fingerprint(a))
    assert coursework.shape_of({"p": sp.Matrix([a])}) == {"p": (1, 1)} and coursework.shape_of(a) == ()


@pytest.mark.slow  # a fresh interpreter importing SymPy: about 2 s
def test_fingerprints_do_not_depend_on_the_hash_seed(coursework):
    """The numbers here and in a fresh interpreter whose hash seed is another (its hash of a
    string differs from this one's, so the two seeds do differ)."""
    code = ("import sys; sys.path.insert(0, sys.argv[1]); import coursework, json, sympy as sp;"
            "from ddmr.symbols import phi, t, x, m_a; print(json.dumps([hash('ddmr'), [coursework.format_number(n) "
            "for n in coursework.fingerprint({'q': sp.Matrix([x.diff(t), sp.sin(phi)]), 'm': m_a * x})]]))")
    # this process's seed: 0 when hash randomization is off, else a number or a random one (never 0)
    other = "12345" if not sys.flags.hash_randomization else "0"
    done = subprocess.run([sys.executable, "-c", code, str(ROOT / "tools")], capture_output=True, text=True,
                          env=dict(os.environ, PYTHONHASHSEED=other), check=True)
    their_hash, theirs = json.loads(done.stdout)
    from ddmr.symbols import m_a, phi, t, x

    ours = [coursework.format_number(n) for n in coursework.fingerprint({"q": sp.Matrix([x.diff(t), sp.sin(phi)]),
                                                                         "m": m_a * x})]
    assert their_hash != hash("ddmr"), f"the fresh interpreter (PYTHONHASHSEED={other}) has this one's seed"
    assert theirs == ours and len(ours) == 3


def test_answer_called_sees_the_previous_cell_only(coursework):
    from ddmr import control

    assert course.ANSWER_MODULES == coursework.WATCHED  # what the checks may forbid is what is watched

    coursework.new_cell()
    control.error_pose()                 # the "answer cell"
    coursework.new_cell()                # the checks cell starts
    assert coursework.answer_called("ddmr.control.error_pose")
    assert not coursework.answer_called("ddmr.control.error_dynamics")
    coursework.new_cell()                # a later cell: the call was two cells ago
    assert not coursework.answer_called("ddmr.control.error_pose")
    control.lyapunov_V2()                # ddmr's own inner calls (lyapunov_V1 inside V2) are not the cell's
    coursework.new_cell()
    assert coursework.answer_called("ddmr.control.lyapunov_V2")
    assert not coursework.answer_called("ddmr.control.lyapunov_V1")


# --- an existing course: its own config, its other assignments and its edits are kept --------------

PARAMETERS = DERIVATIONS / "00_parameters.ipynb"  # no graded step: its course builds in a second


def write_course(folder, *notebooks, check=True):
    """tools/course.py --out folder NOTEBOOKS (00_parameters by default), run in this process as
    its command line runs it: (returncode, stdout, stderr) of a SystemExit as the interpreter
    gives them.  In process, not a fresh interpreter: SymPy and nbgrader are imported once, and
    a course written again costs milliseconds (test_the_command_lines_print_no_traceback runs
    the real command lines)."""
    out, err, code = io.StringIO(), io.StringIO(), 0
    saved = os.environ.get("DDMR_FIGURES_DIR")
    os.environ["DDMR_FIGURES_DIR"] = str(folder / "figures")
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = course.main(["--out", str(folder), *map(str, notebooks or (PARAMETERS,))]) or 0
    except SystemExit as stop:  # sys.exit(message): the message on stderr, status 1
        code = stop.code if isinstance(stop.code, int) else 1
        if isinstance(stop.code, str):
            err.write(stop.code + "\n")
    finally:
        if saved is None:
            del os.environ["DDMR_FIGURES_DIR"]
        else:
            os.environ["DDMR_FIGURES_DIR"] = saved
    done = subprocess.CompletedProcess(["tools/course.py"], code, out.getvalue(), err.getvalue())
    assert not check or done.returncode == 0, done.stderr
    return done


@pytest.mark.slow  # nbgrader creates the course's gradebook: about 5 s
def test_an_existing_course_keeps_its_own_config(tmp_path):
    folder = tmp_path / "course"
    folder.mkdir()
    own = 'c = get_config()  # noqa: F821\nc.CourseDirectory.course_id = "robotics-101"\n'
    (folder / "nbgrader_config.py").write_text(own)
    done = write_course(folder)
    assert (folder / "nbgrader_config.py").read_text() == own
    assert "kept" in done.stdout and "DDMR_FIGURES_DIR" in done.stdout  # what ours would add
    assert (folder / "source" / "00_parameters" / "00_parameters.ipynb").is_file()


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("make") is None, reason="needs make")
def test_make_course_keeps_the_other_assignments(tmp_path):
    """Only the assignments the tool makes are written; the course's others stay.  (-X importtime:
    a notebook without a graded step runs no step, so the tool imports neither coursework, SymPy
    nor matplotlib for it.)"""
    folder = tmp_path / "course"
    other = folder / "source" / "homework_1" / "homework_1.ipynb"
    notes = folder / "source" / "00_parameters" / "notes.md"
    for path in (other, notes):
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text("the instructor's")
    done = subprocess.run(["make", "-s", "--no-print-directory", "-o", ".venv/.installed", "course",
                           f"COURSE_OUT={folder}", f"COURSE_NOTEBOOKS={PARAMETERS}",
                           f"PY={sys.executable} -X importtime"], cwd=ROOT, capture_output=True, text=True,
                          timeout=600, env=dict(os.environ, DDMR_FIGURES_DIR=str(tmp_path / "figures")))
    assert done.returncode == 0, done.stderr
    assert other.read_text() == notes.read_text() == "the instructor's"
    assert (folder / "source" / "00_parameters" / "00_parameters.ipynb").is_file()
    imported = {line.split("|")[-1].strip() for line in done.stderr.splitlines() if line.startswith("import time:")}
    assert "nbgrader.api" in imported and not {"sympy", "coursework", "matplotlib"} & imported, (
        "imported for no graded step")


@pytest.mark.slow
def test_a_course_notebook_edited_since_is_kept(tmp_path):
    folder = tmp_path / "course"
    write_course(folder)
    write_course(folder)  # its own, unchanged: written again
    target = folder / "source" / "00_parameters" / "00_parameters.ipynb"
    nb = json.loads(target.read_text())
    nb["cells"][-1]["source"] = ["# the instructor's edit"]
    target.write_text(json.dumps(nb))
    edited = target.read_bytes()
    done = write_course(folder, check=False)
    assert done.returncode == 1 and "was changed since" in done.stderr and "Traceback" not in done.stderr
    assert target.read_bytes() == edited
    target.write_text("not a notebook")
    done = write_course(folder, check=False)
    assert done.returncode == 1 and "was not written by" in done.stderr
    (folder / "source" / "00_parameters" / "coursework.py").write_text("# the instructor's helpers\n")
    target.unlink()
    done = write_course(folder, check=False)
    assert done.returncode == 1 and "coursework.py" in done.stderr and "was not written by" in done.stderr


# --- bad input to the course's tools: one clear line, a non-zero exit, never a traceback ----------

import exercises  # noqa: E402  (tools/exercises.py)

TOOLS = {  # the tool's command line, as a function of its arguments (a notebook last)
    "lift": lambda out, notebook: cells.main(["lift", str(notebook), "any_step", "--url",
                                              "https://example.org/ddmr", "--out", str(out / "x.ipynb")]),
    "exercises": lambda out, notebook: exercises.main(["--out", str(out), str(notebook)]),
    "course": lambda out, notebook: course.main(["--out", str(out), str(notebook)]),
}


def bad_inputs(folder):
    """(what the message says, a path given where a derivation notebook goes)."""
    folder.mkdir()
    (folder / "not_json.ipynb").write_text("{")
    (folder / "binary.ipynb").write_bytes(b"\xff\xfe\x00")
    (folder / "no_source.ipynb").write_text('{"cells": [{"cell_type": "code", "metadata": {}}]}')
    (folder / "no_cells.ipynb").write_text('{"metadata": {}}')
    (folder / "dir.ipynb").mkdir()
    return [("not JSON", folder / "not_json.ipynb"), ("not JSON", folder / "binary.ipynb"),
            ("the cell has no source", folder / "no_source.ipynb"),
            ("no list of cells", folder / "no_cells.ipynb"),
            ("is not a derivation notebook", ROOT / "reproduce" / "01_main_scenario.ipynb"),
            ("is a folder, not a notebook", folder / "dir.ipynb")]


@pytest.mark.parametrize("tool", TOOLS)
def test_a_bad_notebook_gets_one_clear_line(tool, tmp_path, capsys):
    for message, path in bad_inputs(tmp_path / "inputs"):
        with pytest.raises(SystemExit) as stop:
            TOOLS[tool](tmp_path / "out", path)
        text = str(stop.value.code)
        assert isinstance(stop.value.code, str) and message in text and len(text.splitlines()) == 1, (
            f"{tool} given {path.name}: {text!r}")
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").rglob("*.ipynb"))


@pytest.mark.parametrize("tool", ["exercises", "course"])
def test_an_out_that_is_a_file_or_blank_is_refused(tool, tmp_path, capsys):
    main = {"exercises": exercises.main, "course": course.main}[tool]
    (tmp_path / "a_file").write_text("mine")
    derivation = DERIVATIONS / "05_error_dynamics.ipynb"
    with pytest.raises(SystemExit, match="is a file, not a folder"):
        main(["--out", str(tmp_path / "a_file"), str(derivation)])
    assert (tmp_path / "a_file").read_text() == "mine"
    with pytest.raises(SystemExit) as stop:  # argparse: usage and one line, status 2
        main(["--out", " ", str(derivation)])
    assert stop.value.code == 2 and "is blank" in capsys.readouterr().err
    (tmp_path / "copy").mkdir()
    copy = shutil.copy(derivation, tmp_path / "copy")
    with pytest.raises(SystemExit, match="same name"):  # two notebooks for one target
        main(["--out", str(tmp_path / "out"), str(derivation), str(copy)])
    assert not (tmp_path / "out").exists()


def test_lift_refuses_odd_arguments_and_outs(tmp_path, capsys):
    url = ["--url", "https://example.org/ddmr"]
    odd = {"name a step of 03_dynamics_about_C.ipynb too": ["lift", "03"],
           "has no step ''": ["lift", "03:"],
           "no derivation notebook ''": ["lift", "::"],
           "is a folder": ["lift", "03:reduction", "--out", str(tmp_path), *url],
           "is one of the notebooks it reads": ["lift", "03:reduction", "--out",
                                                str(DERIVATIONS / "03_dynamics_about_C.ipynb"), *url],
           "was not written by": ["lift", "03:reduction", "--out", str(tmp_path / "notes.txt"), *url],
           "is not a public address": ["lift", "03:reduction", "--out", str(tmp_path / "x.ipynb"),
                                       "--url", "file:///somewhere"]}
    (tmp_path / "notes.txt").write_text("mine")
    for message, argv in odd.items():
        with pytest.raises(SystemExit, match=message):
            cells.main(argv)
    assert (tmp_path / "notes.txt").read_text() == "mine" and not (tmp_path / "x.ipynb").exists()
    for argv in (["lift"], ["index", "extra"], ["lift", "03:reduction", "--out", ""]):
        with pytest.raises(SystemExit) as stop:
            cells.main(argv)
        assert stop.value.code == 2  # argparse's usage and one line


@pytest.mark.slow  # three fresh interpreters
def test_the_command_lines_print_no_traceback(tmp_path):
    # the real command lines; -X importtime shows each refuses the notebook before importing
    # nbformat, SymPy or nbgrader (about 1.7 s each)
    (tmp_path / "not_json.ipynb").write_text("{")
    python = [sys.executable, "-X", "importtime"]
    for command in ([*python, "-m", "tools.cells", "lift", str(tmp_path / "not_json.ipynb"), "x"],
                    [*python, str(ROOT / "tools" / "exercises.py"), "--out", str(tmp_path / "out"),
                     str(tmp_path / "not_json.ipynb")],
                    [*python, str(ROOT / "tools" / "course.py"), "--out", str(tmp_path / "out"),
                     str(tmp_path / "not_json.ipynb")]):
        done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=300)
        imported = {line.split("|")[-1].strip() for line in done.stderr.splitlines()
                    if line.startswith("import time:")}
        stderr = "".join(line + "\n" for line in done.stderr.splitlines() if not line.startswith("import time:"))
        assert done.returncode == 1 and "not JSON" in stderr and "Traceback" not in stderr, (command, stderr)
        assert not {"nbformat", "sympy", "nbgrader"} & imported, (command, "imported before the refusal")


@pytest.mark.slow
def test_a_derivation_copied_outside_the_checkout(tmp_path):
    """Each tool takes a derivation copied elsewhere as it takes it in derivations/."""
    copy = tmp_path / "mine" / "05_error_dynamics.ipynb"
    copy.parent.mkdir()
    shutil.copy(DERIVATIONS / copy.name, copy)
    lifted = tmp_path / "lifted.ipynb"
    assert cells.main(["lift", str(copy), "error_pose", "--out", str(lifted), "--url",
                       "https://example.org/ddmr"]) == 0
    assert "https://example.org/ddmr/blob/main/derivations/05_error_dynamics.ipynb" in lifted.read_text()
    exercises.main(["--out", str(tmp_path / "exercises"), str(copy)])
    assert (tmp_path / "exercises" / copy.name).is_file()
    write_course(tmp_path / "course", copy)
    assert (tmp_path / "course" / "source" / copy.stem / copy.name).is_file()


@pytest.mark.slow  # nbgrader creates the course's gradebook: about 5 s
def test_the_course_config_replaces_a_blank_figures_folder(tmp_path, monkeypatch):
    """A DDMR_FIGURES_DIR set but blank is an error in ddmr (ddmr.plotting.figures_dir): the
    course's config replaces it, as it fills an unset one, with the course's figures/."""
    from traitlets.config import Config

    folder = tmp_path / "course"
    write_course(folder)
    config = folder / "nbgrader_config.py"
    for value in ("", "  "):
        monkeypatch.setenv("DDMR_FIGURES_DIR", value)
        exec(compile(config.read_text(), str(config), "exec"),
             {"get_config": Config, "__file__": str(config)})
        assert os.environ["DDMR_FIGURES_DIR"] == str(folder / "figures")
