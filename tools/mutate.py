"""Mutation testing of the derivations: `make mutate`.

Usage: python tools/mutate.py [--jobs N] [--only NAME ...] [--list]

Each mutation changes one thing, in a temporary copy: a node of `ddmr` (a sign, a factor, the
geometry about A or C, the law, the error model) or of a printed equation typed in a derivation
notebook.  The notebook of that section (a few mutations name two) is then executed top to
bottom, the way a student runs it, against the mutated copy (PYTHONPATH points at it; the run
happens in the temporary folder, so figures land there), and the mutation counts as caught only
if the first cell that fails, fails on an `assert`.  A notebook that runs green, or fails with
another exception, is reported as not caught; nbval's comparison of outputs plays no part.

Then each `# erratum En` cell is audited on its own (ERRATUM_CELLS): a mutation makes the
entry false, and the marked step, run with only the steps it names (tools/cells.py), must fail
on an assert (and pass unmutated).

Each target is found by where it lives and by its structure, never by its text
(tools/targets.py): a reformat, or a renamed local variable, moves nothing.  A row whose target
is gone, or found twice, stops the run before anything runs, naming the row.

First the unmutated notebooks run the same way, and must pass.  The tracked files are never
written; the temporary folder is removed on exit, Ctrl-C and SIGTERM included.  Exit status 1
when a mutation is not caught, 2 for a bad argument or a target not found.  About 3 minutes on
2 idle cores (6 on a loaded machine).
"""
from __future__ import annotations

import argparse
import concurrent.futures
import dataclasses
import functools
import json
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import targets  # noqa: E402 - tools/ is not a package

ROOT = pathlib.Path(__file__).resolve().parent.parent
DERIVATIONS = "derivations"
NB = {n: f"{DERIVATIONS}/{n}.ipynb" for n in (
    "00_parameters", "01_kinematics_and_constraints", "02_dynamics_about_A", "03_dynamics_about_C",
    "04_A_versus_C_and_crosscheck", "05_error_dynamics", "06_backstepping_law", "07_stability_proof")}


@dataclasses.dataclass(frozen=True)
class Mutation:
    """One row of the tables below.

    where:        "ddmr.MODULE:QUALNAME": a function, method ("Class.method") or module-level
                  assignment ("NAME") of a module of ddmr; or "NOTEBOOK:STEP": the answer and
                  checks cells of a step of derivations/NOTEBOOK.ipynb
    pattern:      code that matches exactly one node there (tools/targets.py: layout and local
                  names do not matter; `...` matches any expression)
    replacement:  the code put in its place (its `...` are what the pattern's matched)
    caught_by:    MUTATIONS: the notebooks (keys of NB) whose run must fail on an assert;
                  ERRATUM_CELLS: the marked step, run alone, that must fail on an assert
    """
    name: str
    where: str
    pattern: str
    replacement: str
    caught_by: tuple


def M(name, where, pattern, replacement, *caught_by):
    return Mutation(name, where, pattern, replacement, caught_by)


MUTATIONS = (
    # --- ddmr: geometry, kinematics ------------------------------------------------------------
    M("A behind C (coordinates of A)", "ddmr.kinematics:point_positions",
      "C = A - d * heading()", "C = A + d * heading()", "01_kinematics_and_constraints"),
    M("A behind C (coordinates of C)", "ddmr.kinematics:point_positions",
      "A = C + d * heading()", "A = C - d * heading()",
      "01_kinematics_and_constraints", "03_dynamics_about_C"),
    M("wheels swapped", "ddmr.kinematics:point_positions",
      '{"A": A, "C": C, "P_R": C - L * lateral(), "P_L": C + L * lateral()}',
      '{"A": A, "C": C, "P_R": C + L * lateral(), "P_L": C - L * lateral()}',
      "01_kinematics_and_constraints"),
    M("rolling sign", "ddmr.kinematics:constraint_velocities",
      'e.dot(vel["P_R"]) - R * theta_R.diff(t)', 'e.dot(vel["P_R"]) + R * theta_R.diff(t)',
      "01_kinematics_and_constraints"),
    M("lateral constraint on A, not C", "ddmr.kinematics:constraint_velocities",
      'n.dot(vel["C"])', 'n.dot(vel["A"])', "01_kinematics_and_constraints"),
    M("coordinate change swaps the wheels", "ddmr.kinematics:coordinate_change",
      "sp.ImmutableMatrix([pos[0], pos[1], phi, theta_R, theta_L])",
      "sp.ImmutableMatrix([pos[0], pos[1], phi, theta_L, theta_R])",
      "01_kinematics_and_constraints", "04_A_versus_C_and_crosscheck"),
    # --- ddmr: parameters, dynamics --------------------------------------------------------------
    M("I: factor 2 on the wheels dropped", "ddmr.parameters:RobotParameters.I",
      "self.I_a + 2 * self.m_w * (self.d**2 + self.L**2)",
      "self.I_a + self.m_w * (self.d**2 + self.L**2)", "00_parameters"),
    M("I_C: m_w for m_a", "ddmr.parameters:RobotParameters.I_C",
      "self.I_a + self.m_a * self.d**2", "self.I_a + self.m_w * self.d**2", "03_dynamics_about_C"),
    M("kinetic energy: I_a without 1/2", "ddmr.dynamics:kinetic_energy",
      "I_a * phid**2 / 2", "I_a * phid**2", "02_dynamics_about_A"),
    M("kinetic energy: one I_m", "ddmr.dynamics:kinetic_energy",
      "2 * I_m * phid**2 / 2", "I_m * phid**2 / 2", "02_dynamics_about_A"),
    M("Christoffel sign", "ddmr.dynamics:christoffel_matrix",
      "M[k, j].diff(q[i]) + M[k, i].diff(q[j]) - M[i, j].diff(q[k])",
      "M[k, j].diff(q[i]) + M[k, i].diff(q[j]) + M[i, j].diff(q[k])", "02_dynamics_about_A"),
    M("power of the left torque", "ddmr.dynamics:lagrange_equations",
      "tau_R * theta_R.diff(t) + tau_L * theta_L.diff(t)",
      "tau_R * theta_R.diff(t) - tau_L * theta_L.diff(t)", "02_dynamics_about_A"),
    M("reduced velocity terms", "ddmr.dynamics:reduced_model",
      "eqs.M * S_dot + eqs.V * S", "eqs.M * S_dot - eqs.V * S",
      "02_dynamics_about_A", "03_dynamics_about_C"),
    M("torque law: sign of V_bar", "ddmr.dynamics:torque_law",
      "model.M_bar * u + model.V_bar * kin.nu_vector()",
      "model.M_bar * u - model.V_bar * kin.nu_vector()", "02_dynamics_about_A"),
    M("multipliers: sign", "ddmr.dynamics:multiplier_map",
      "sp.Matrix.vstack(sp.eye(3), sp.zeros(2, 3))", "sp.Matrix.vstack(-sp.eye(3), sp.zeros(2, 3))",
      "02_dynamics_about_A"),
    # --- ddmr: error model and law -----------------------------------------------------------------
    M("rotation by -phi", "ddmr.control:rotation",
      "[[c, -s, 0], [s, c, 0], [0, 0, 1]]", "[[c, s, 0], [-s, c, 0], [0, 0, 1]]", "05_error_dynamics"),
    M("kinematics of A: sign of d", "ddmr.control:KINEMATICS",
      "v * sp.cos(phi) - d * omega * sp.sin(phi)", "v * sp.cos(phi) + d * omega * sp.sin(phi)",
      "05_error_dynamics"),
    # (A mutation that leaves the absolute pose in q_e', such as y_r' = v_r cos(phi_r), is stopped
    # by ddmr.control's own RuntimeError guard before any notebook runs, so it is not listed.)
    M("reference: sign of phi_r'", "ddmr.control:error_dynamics",
      "{x.diff(t): ..., y.diff(t): ..., phi.diff(t): ..., x_r.diff(t): ..., y_r.diff(t): ...,"
      " phi_r.diff(t): omega_r}",
      "{x.diff(t): ..., y.diff(t): ..., phi.diff(t): ..., x_r.diff(t): ..., y_r.diff(t): ...,"
      " phi_r.diff(t): -omega_r}", "05_error_dynamics"),
    M("error model: phi_r = phi - phi_e", "ddmr.control:error_dynamics",
      "phi + phi_e", "phi - phi_e", "05_error_dynamics"),
    M("virtual control: sign of y_e v_r", "ddmr.control:virtual_control",
      "k2 * sp.sin(phi_e) + omega_r + y_e * v_r", "k2 * sp.sin(phi_e) + omega_r - y_e * v_r",
      "06_backstepping_law"),
    M("law: sign of k3", "ddmr.control:_corrected_law",
      "x_e + time_derivative(e4_expr) + k3 * e4_expr", "x_e + time_derivative(e4_expr) - k3 * e4_expr",
      "06_backstepping_law", "07_stability_proof"),
    M("law: factor on sin(phi_e)", "ddmr.control:_corrected_law",
      "sp.sin(phi_e) + time_derivative(e5_expr) + k4 * e5_expr",
      "2 * sp.sin(phi_e) + time_derivative(e5_expr) + k4 * e5_expr",
      "06_backstepping_law", "07_stability_proof"),
    M("law: u1 and u2 swapped in the chain rule", "ddmr.control:time_derivative",
      "{v.diff(t): u1, omega.diff(t): u2, v_r.diff(t): v_r_dot, omega_r.diff(t): omega_r_dot}",
      "{v.diff(t): u2, omega.diff(t): u1, v_r.diff(t): v_r_dot, omega_r.diff(t): omega_r_dot}",
      "06_backstepping_law"),
    M("V1: half the heading term", "ddmr.control:lyapunov_V1",
      "x_e**2 / 2 + y_e**2 / 2 + 1 - sp.cos(phi_e)", "x_e**2 / 2 + y_e**2 / 2 + (1 - sp.cos(phi_e)) / 2",
      "06_backstepping_law", "07_stability_proof"),
    M("V2: e4 without 1/2", "ddmr.control:lyapunov_V2_errors",
      "lyapunov_V1() + e4**2 / 2 + e5**2 / 2", "lyapunov_V1() + e4**2 + e5**2 / 2",
      "06_backstepping_law", "07_stability_proof"),
    M("printed (27) made the corrected one", "ddmr.control:acceleration_law",
      "law1 = sp.expand(law1.subs(v_r_dot, v_r))", "law1 = sp.expand(law1)", "06_backstepping_law"),
    # --- printed equations typed in the notebooks -----------------------------------------------
    M("Table I's I", "00_parameters:printed_m_and_I",
      "printed_m, printed_I = 11, 0.4136", "printed_m, printed_I = 11, 0.4135", "00_parameters"),
    M("(1) printed as corrected (E4 wrong)", "01_kinematics_and_constraints:printed_1",
      "xd - d * phid * sp.sin(phi) + L * phid * sp.cos(phi)",
      "xd + d * phid * sp.sin(phi) + L * phid * sp.cos(phi)", "01_kinematics_and_constraints"),
    M("(2): sign of L", "01_kinematics_and_constraints:printed_2",
      "xd + d * phid * sp.sin(phi) - L * phid * sp.cos(phi)",
      "xd + d * phid * sp.sin(phi) + L * phid * sp.cos(phi)", "01_kinematics_and_constraints"),
    M("(4) with +d (A behind, E46)", "01_kinematics_and_constraints:printed_4",
      "[-sp.sin(phi), sp.cos(phi), -d, 0, 0]", "[-sp.sin(phi), sp.cos(phi), d, 0, 0]",
      "01_kinematics_and_constraints"),
    M("(6) with +d (A behind, E46)", "01_kinematics_and_constraints:printed_6",
      "[sp.cos(phi), -d * sp.sin(phi)]", "[sp.cos(phi), d * sp.sin(phi)]",
      "01_kinematics_and_constraints"),
    M("wheel rows of S swapped (E7)", "01_kinematics_and_constraints:wheel_rows",
      "corrected_wheel_rows = sp.Matrix([[1 / R, L / R], [1 / R, -L / R]])",
      "corrected_wheel_rows = sp.Matrix([[1 / R, -L / R], [1 / R, L / R]])",
      "01_kinematics_and_constraints"),
    M("(9) row 3: coupling 2 m_w d halved", "02_dynamics_about_A:printed_9_rows_1_3",
      "I * phidd + 2 * m_w * d * xdd * sp.sin(phi)", "I * phidd + m_w * d * xdd * sp.sin(phi)",
      "02_dynamics_about_A"),
    M("(9) rows 4-5 without the square (E13 wrong)", "02_dynamics_about_A:printed_9_rows_4_5",
      "printed_9_rows_4_5 = [I_w * theta_R.diff(t, 2) ** 2 - tau_R, I_w * theta_L.diff(t, 2) ** 2 - tau_L]",
      "printed_9_rows_4_5 = [I_w * theta_R.diff(t, 2) - tau_R, I_w * theta_L.diff(t, 2) - tau_L]",
      "02_dynamics_about_A"),
    M("V_hat: m_w term doubled", "02_dynamics_about_A:printed_hat",
      "[0, m * d * R**2 * phid / (2 * L) - m_w * d * R**2 * phid / L]",
      "[0, m * d * R**2 * phid / (2 * L) - 2 * m_w * d * R**2 * phid / L]", "02_dynamics_about_A"),
    M("Delta: sign of the m_w term", "02_dynamics_about_A:printed_hat",
      "I / (4 * L**2) + m * d**2 / (4 * L**2) - m_w * d**2 / L**2",
      "I / (4 * L**2) + m * d**2 / (4 * L**2) + m_w * d**2 / L**2", "02_dynamics_about_A"),
    M("Kane: C ahead of A", "04_A_versus_C_and_crosscheck:kane_setup",
      'C_pt = A_pt.locatenew("C", -d * Bf.x)', 'C_pt = A_pt.locatenew("C", d * Bf.x)',
      "04_A_versus_C_and_crosscheck"),
    M("(14) printed as a rotation (E22 wrong)", "05_error_dynamics:printed_14",
      "[sp.sin(phi), sp.cos(phi), 0]", "[-sp.sin(phi), sp.cos(phi), 0]", "05_error_dynamics"),
    M("(15) printed with -d omega (E24 wrong)", "05_error_dynamics:printed_15",
      "-x_e * omega + v_r * sp.sin(phi_e)", "-x_e * omega - d * omega + v_r * sp.sin(phi_e)",
      "05_error_dynamics"),
    M("(17) printed with phi_e' (E25 wrong)", "06_backstepping_law:printed_17_first",
      "xe * xe.diff(t) + ye * ye.diff(t) + phie * sp.sin(phie)",
      "xe * xe.diff(t) + ye * ye.diff(t) + phie.diff(t) * sp.sin(phie)", "06_backstepping_law"),
    M("(21) printed with v_r' (E29 wrong)", "06_backstepping_law:printed_21",
      "k1 * xe.diff(t) + v_r * sp.cos(phie)", "k1 * xe.diff(t) + v_r.diff(t) * sp.cos(phie)",
      "06_backstepping_law"),
    M("(27) printed with v_r' (E33 wrong)", "06_backstepping_law:printed_27_typed",
      "... + v_r * sp.cos(phi_e) - v_r * (omega_r - omega) * sp.sin(phi_e)",
      "... + v_r_dot * sp.cos(phi_e) - v_r * (omega_r - omega) * sp.sin(phi_e)",
      "06_backstepping_law"),
    M("(28): k3 term halved", "06_backstepping_law:printed_28",
      "-k1 * x_e**2 - k2 * sp.sin(phi_e) ** 2 - k3 * e4_expr**2 - k4 * e5_expr**2",
      "-k1 * x_e**2 - k2 * sp.sin(phi_e) ** 2 - k3 * e4_expr**2 / 2 - k4 * e5_expr**2",
      "06_backstepping_law"),
    M("(28) in 07: k3 doubled", "07_stability_proof:lyapunov",
      "-k1 * x_e**2 - k2 * sp.sin(phi_e) ** 2 - k3 * e4**2 - k4 * e5**2",
      "-k1 * x_e**2 - k2 * sp.sin(phi_e) ** 2 - 2 * k3 * e4**2 - k4 * e5**2", "07_stability_proof"),
    M("uniform stability: a constant too large", "07_stability_proof:uniform_stability",
      "c_low = 2 / sp.pi**2", "c_low = 2.2 / sp.pi**2", "07_stability_proof"),
    M("07: (27) typed with the printed v_r cos(phi_e) (E33)", "07_stability_proof:paper_closed_loop",
      "x_e + k1 * (omega * y_e - v + v_r * sp.cos(phi_e)) + v_r_dot * sp.cos(phi_e)",
      "x_e + k1 * (omega * y_e - v + v_r * sp.cos(phi_e)) + v_r * sp.cos(phi_e)", "07_stability_proof"),
    M("07: (15) typed with +x_e omega in y_e'", "07_stability_proof:paper_closed_loop",
      "rate_y = -x_e * omega + v_r * sp.sin(phi_e)", "rate_y = x_e * omega + v_r * sp.sin(phi_e)",
      "07_stability_proof"),
    M("07: A with v_r doubled (still S - D, S skew)", "07_stability_proof:linearised_loop",
      "A = jacobian.xreplace(origin)", "A = jacobian.xreplace(origin).xreplace({v_r: 2 * v_r})",
      "07_stability_proof"),
    M("07: Jordan's chord too steep", "07_stability_proof:uniform_stability",
      "jordan = sp.sin(angle) - 2 * angle / sp.pi", "jordan = sp.sin(angle) - 3 * angle / sp.pi",
      "07_stability_proof"),
    M("07: the Taylor bound phi^3/5", "07_stability_proof:uniform_stability",
      "phi_e**3 / 6 - phi_e + sp.sin(phi_e)", "phi_e**3 / 5 - phi_e + sp.sin(phi_e)",
      "07_stability_proof"),
    M("07: b halved", "07_stability_proof:mu_bound",
      "b = vbar**2 * omegabar**2 / (2 * k1)", "b = vbar**2 * omegabar**2 / (4 * k1)",
      "07_stability_proof"),
    M("07: the interval box beyond the bounds", "07_stability_proof:mu_bound",
      "iv.mpf([-2, 2])", "iv.mpf([-3, 3])", "07_stability_proof"),
    M("07: the largest eigenvalue for the smallest", "07_stability_proof:paper_reference_bound",
      "np.linalg.eigvalsh(np.array(Q.xreplace(values), dtype=float)).min()",
      "np.linalg.eigvalsh(np.array(Q.xreplace(values), dtype=float)).max()", "07_stability_proof"),
    M("07: Sylvester at mu = 1", "07_stability_proof:paper_reference_bound",
      "{mu: sp.Rational(1, 10), omega_r: w}", "{mu: sp.Rational(1, 1), omega_r: w}",
      "07_stability_proof"),
    M("07: a gain set to 1, not 0", "07_stability_proof:hypotheses",
      "Q.xreplace({k: 0, v_r: speed})", "Q.xreplace({k: 1, v_r: speed})", "07_stability_proof"),
    M("07: R with 1 + mu k2", "07_stability_proof:region",
      "(1 - mu * k2) * v_r * y_e", "(1 + mu * k2) * v_r * y_e", "07_stability_proof"),
    M("07: alpha over 4 sqrt 3", "07_stability_proof:region",
      "2 * mu * vbar * sp.sqrt(k2**2 + vbar**2 + 1) / (3 * sp.sqrt(3))",
      "2 * mu * vbar * sp.sqrt(k2**2 + vbar**2 + 1) / (4 * sp.sqrt(3))", "07_stability_proof"),
    M("07: the root of alpha r + beta r^2 = c", "07_stability_proof:region",
      "c_ / (alpha_ + sp.sqrt(alpha_**2 + 2 * beta_ * c_))",
      "c_ / (alpha_ + sp.sqrt(alpha_**2 + 4 * beta_ * c_))", "07_stability_proof"),
    M("07: xi for both phi_e of the cubic terms", "07_stability_proof:certified_region",
      "cubic_xi = -mu * v_r * x_e * xi * (k2 * sigma * phi_e + v_r * y_e - e5)",
      "cubic_xi = -mu * v_r * x_e * xi * (k2 * sigma * xi + v_r * y_e - e5)", "07_stability_proof"),
    M("07: a certified radius 0.01 too far", "07_stability_proof:certified_region",
      "certified = region.certified_radius()", "certified = region.certified_radius() + 0.01",
      "07_stability_proof"),
    M("07: the witness moved inward", "07_stability_proof:measured_region",
      "witness = np.array(found.witness)", "witness = 0.99 * np.array(found.witness)",
      "07_stability_proof"),
    M("07: a radius measured for c/4", "07_stability_proof:measured_region",
      "found = region.measured_radius()", "found = region.measured_radius(kappa=c_paper / 4)",
      "07_stability_proof"),
    M("07: Liouville with half the trace", "07_stability_proof:floquet",
      "liouville = math.exp(-T * sum(gains.values()))",
      "liouville = math.exp(-T * sum(gains.values()) / 2)", "07_stability_proof"),
    M("07: half a period", "07_stability_proof:periodic_uniformity",
      "e.subs(t, t + reference_period)", "e.subs(t, t + reference_period / 2)",
      "07_stability_proof"),
)


def E(entry, where, pattern, replacement, marked):
    return Mutation(entry, where, pattern, replacement, (marked,))


#: Each erratum cell of derivations/, audited on its own: the mutation makes the entry false (the
#: printed form the corrected one, or the claimed difference absent), and the marked step, run
#: with only the steps it names (tools/cells.py), must then fail on an assert.
ERRATUM_CELLS = (
    E("E4", "01_kinematics_and_constraints:printed_1",
      "xd - d * phid * sp.sin(phi) + L * phid * sp.cos(phi)",
      "xd + d * phid * sp.sin(phi) + L * phid * sp.cos(phi)", "printed_1"),
    E("E5", "01_kinematics_and_constraints:wheel_points",
      'not is_zero((printed_1 + printed_2) / 2 - vel["C"])',
      'not is_zero((corrected_1 + printed_2) / 2 - vel["C"])', "wheel_points"),
    E("E5", "01_kinematics_and_constraints:contact_points",
      "phi.diff(t) * z + theta.diff(t) * n3", "theta.diff(t) * n3", "contact_points"),
    E("E7", "01_kinematics_and_constraints:wheel_rows",
      "base_only = printed_4[:, :3] * printed_6", "base_only = printed_4 * S_A", "wheel_rows"),
    E("E46", "01_kinematics_and_constraints:side_of_A",
      "C_behind = A + d * e", "C_behind = A - d * e", "side_of_A"),
    E("E11", "02_dynamics_about_A:printed_I",
      "printed_I = 0.4136", "printed_I = 0.4", "printed_I"),
    E("E13", "02_dynamics_about_A:printed_9_rows_4_5",
      "I_w * theta_R.diff(t, 2) ** 2 - tau_R", "I_w * theta_R.diff(t, 2) - tau_R",
      "printed_9_rows_4_5"),
    E("E9", "02_dynamics_about_A:no_friction_no_gravity",
      "printed = sp.Matrix([p.xreplace(paper_symbols) for p in printed_9_rows_1_3])",
      "printed = sp.Matrix([p.xreplace(paper_symbols) for p in printed_9_rows_1_3]) + G_tilted[:3, :]",
      "no_friction_no_gravity"),
    E("E14", "02_dynamics_about_A:beta_and_J",
      '(("beta = J nu", J), ("beta = J^-1 nu", J_inv))',
      '(("beta = J nu", J_inv), ("beta = J^-1 nu", J))', "beta_and_J"),
    E("E15", "02_dynamics_about_A:M_bar_not_symmetric",
      "printed_M_bar = as_derived(printed_M_hat) * J",
      "printed_M_bar = J.T * as_derived(printed_M_hat) * J", "M_bar_not_symmetric"),
    E("E17", "02_dynamics_about_A:printed_11",
      "as_derived(printed_M_hat) * J * u", "as_derived(printed_M_hat) * u", "printed_11"),
    E("E17", "02_dynamics_about_A:computed_torque",
      "return B_c.inv() * (M_c * u + V_c * nu)", "return B_c.inv() * (M_c * u)", "computed_torque"),
    E("E45", "02_dynamics_about_A:centre_of_mass",
      "G = moment / m_from_energy", 'G = positions["A"]', "centre_of_mass"),
    E("E1", "04_A_versus_C_and_crosscheck:definitely_different",
      'not is_zero(eqs["A"].M - eqs["C"].M)', 'not is_zero(eqs["A"].M - eqs["A"].M)',
      "definitely_different"),
    E("E22", "05_error_dynamics:printed_14",
      "[sp.sin(phi), sp.cos(phi), 0]", "[-sp.sin(phi), sp.cos(phi), 0]", "printed_14"),
    E("E24", "05_error_dynamics:point_A_gap",
      "gap = (q_e_dot_A - printed_15).expand()", "gap = (q_e_dot_C - printed_15).expand()",
      "point_A_gap"),
    E("E34", "06_backstepping_law:V1",
      "V1.subs(...) == 0", "(x_e**2 / 2 + y_e**2 / 2 + phi_e**2 / 2).subs(...) == 0", "V1"),
    E("E25", "06_backstepping_law:printed_17_first",
      "xe * xe.diff(t) + ye * ye.diff(t) + phie * sp.sin(phie)",
      "xe * xe.diff(t) + ye * ye.diff(t) + phie.diff(t) * sp.sin(phie)", "printed_17_first"),
    E("E27", "06_backstepping_law:semi_definite",
      "on_the_line = {x_e: 0, phi_e: 0}",
      "on_the_line = {x_e: 0, phi_e: 0}\nV1_dot_under_vd = V1_dot_under_vd - y_e**2", "semi_definite"),
    E("E29", "06_backstepping_law:printed_21",
      "k1 * xe.diff(t) + v_r * sp.cos(phie)", "k1 * xe.diff(t) + v_r.diff(t) * sp.cos(phie)",
      "slip_v_r"),
    E("E30", "06_backstepping_law:printed_21",
      "k2 * phie * sp.cos(phie) + omega_r.diff(t)",
      "k2 * phie.diff(t) * sp.cos(phie) + omega_r.diff(t)", "slip_phi_e"),
    E("E32", "06_backstepping_law:printed_25_first",
      "printed_25_first = V1.xreplace(TO_T) + e4_t * e4_t.diff(t) + e5_t * e5_t.diff(t)",
      "printed_25_first = V1.xreplace(TO_T) + e4_t**2 / 2 + e5_t**2 / 2", "printed_25_first"),
    E("E33", "06_backstepping_law:printed_27_typed",
      "... + v_r * sp.cos(phi_e) - v_r * (omega_r - omega) * sp.sin(phi_e)",
      "... + v_r_dot * sp.cos(phi_e) - v_r * (omega_r - omega) * sp.sin(phi_e)", "printed_27"),
    E("E33", "06_backstepping_law:printed_u1_consequences",
      "V2_dot.xreplace({u1: printed_law[0], u2: printed_law[1]})",
      "V2_dot.xreplace({u1: law_27[0], u2: printed_law[1]})", "printed_u1_consequences"),
    E("E38", "06_backstepping_law:no_finite_difference",
      "control.acceleration_law()", "[a + v.diff(t) for a in control.acceleration_law()]",
      "no_finite_difference"),
    E("E28", "06_backstepping_law:hidden_weights",
      "term_units(V1) == ...", "term_units(x_e**2 / 2 + y_e**2 / 2) == ...", "hidden_weights"),
    E("E28", "06_backstepping_law:weighted_law",
      "unit_weights = {c_y: 1, w_4: 1, w_5: 1}", "unit_weights = {c_y: 2, w_4: 1, w_5: 1}",
      "weighted_law"),
    E("E37", "06_backstepping_law:gain_units",
      "UNIT[u1] / unit_of(e4_expr)", "UNIT[u1] / unit_of(x_e)", "gain_units"),
    E("E34", "07_stability_proof:semi_definite",
      "assert not V2_dot.has(y_e), ...", "V2_dot = V2_dot - y_e**2\nassert not V2_dot.has(y_e), ...",
      "semi_definite"),
    E("E34", "07_stability_proof:equilibria_pi",
      "(sp.pi, -sp.pi)", "(sp.pi / 2,)", "equilibria_pi"),
    E("E34", "07_stability_proof:local_exponential_stability",
      "W = quadratic + mu * v_r * y_e * phi_e", "W = quadratic + 0 * mu * v_r * y_e * phi_e",
      "local_exponential_stability"),
    # two periods of 2 + sin t: a true period, but not the one whose multipliers are published
    E("E34", "07_stability_proof:floquet",
      "variational = stability.monodromy()",
      "variational = stability.monodromy()\nvariational = stability.monodromy(period=4 * math.pi)",
      "floquet"),
    E("E24", "07_stability_proof:point_A_V1",
      "control.error_dynamics(p)", 'control.error_dynamics("C")', "point_A_V1"),
    E("E24", "07_stability_proof:point_A_exact",
      'velocity_A = sp.Matrix(control.KINEMATICS["A"][:2])',
      'velocity_A = sp.Matrix(control.KINEMATICS["C"][:2])', "point_A_exact"),
    E("E24", "07_stability_proof:point_A_error_shift",
      "q_e_A = q_e_C.xreplace(...)", "q_e_A = q_e_C or q_e_C.xreplace(...)", "point_A_error_shift"),
)


# --- locating and applying a row --------------------------------------------------------------

def _row(mutation: Mutation) -> str:
    return f"mutation {mutation.name!r} ({mutation.where}, pattern `{mutation.pattern}`)"


def module_path(root: pathlib.Path, module: str) -> pathlib.Path:
    """The source file of a dotted module name under root (a module or a package)."""
    base = root.joinpath(*module.split("."))
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if path.is_file():
            return path
    raise targets.TargetError(f"no module {module} (looked for {base.relative_to(root)}.py)")


def _step_cells(root: pathlib.Path, key: str, step_name: str) -> tuple[dict, list[int]]:
    """The notebook (its JSON) and the indices of a step's answer and checks cells."""
    path = root / NB[key]
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        text = None   # _parsed's cells.read_cells says what is wrong
    try:
        step = _parsed(path, text).step(step_name)
    except KeyError as error:
        raise targets.TargetError(str(error).strip('"')) from None
    return json.loads(text), [i for i in (step.index, step.checks_index) if i is not None]


@functools.lru_cache(maxsize=64)
def _parsed(path: pathlib.Path, text: str | None):
    """cells.parse of the notebook at path, once per text of it: reading, checking and parsing a
    derivation takes about 50 ms, and each of a notebook's rows asks for it again (the tests ask
    hundreds of times, over some fifty texts).  A notebook that cannot be read or does not parse
    is not kept: it raises TargetError each time."""
    import cells  # tools/cells.py: the layout of the derivation notebooks
    try:
        cells.read_cells(path)
    except (OSError, cells.StructureError) as error:   # missing, not JSON, no list of cells
        raise targets.TargetError(f"its file cannot be read ({error})") from None
    try:
        return cells.parse(path)
    except cells.StructureError as error:
        raise targets.TargetError(str(error).strip('"')) from None


def mutated_files(root: pathlib.Path, mutation: Mutation) -> dict:
    """{path under root: its mutated text}, or TargetError naming the row and what was looked for."""
    place, _, scope = mutation.where.partition(":")
    try:
        if place in NB:
            nb, indices = _step_cells(root, place, scope)
            sources = {i: "".join(nb["cells"][i]["source"]) for i in indices}
            found = {i: targets.matches(s, None, mutation.pattern) for i, s in sources.items()}
            holding = [i for i in indices if found[i]]
            every = [m for i in indices for m in found[i]]
            if len(every) != 1:
                raise targets.TargetError(targets.not_one(every, mutation.pattern, f"step {scope}'s cells"))
            (index,) = holding
            nb["cells"][index]["source"] = targets.replace(sources[index], None, mutation.pattern,
                                                           mutation.replacement)
            return {root / NB[place]: json.dumps(nb)}
        if not place.startswith("ddmr") or not scope:
            raise targets.TargetError("`where` must be 'ddmr.MODULE:QUALNAME' or 'NOTEBOOK:STEP' "
                                      f"(NOTEBOOK one of {', '.join(NB)})")
        path = module_path(root, place)
        return {path: targets.replace(path.read_text(), scope, mutation.pattern, mutation.replacement)}
    except targets.TargetError as error:
        raise targets.TargetError(f"{_row(mutation)}: {error}") from None
    except (OSError, ValueError) as error:   # a file that cannot be read, a notebook not JSON
        raise targets.TargetError(f"{_row(mutation)}: its file cannot be read "
                                  f"({type(error).__name__}: {str(error).splitlines()[0]})") from None


def check_targets(root: pathlib.Path, rows) -> list[str]:
    """One line per row whose target is not found exactly once (or cannot be replaced)."""
    problems = []
    for row in rows:
        try:
            mutated_files(root, row)
        except targets.TargetError as error:
            problems.append(str(error))
    return problems


def _prepare(folder: pathlib.Path, mutation: Mutation | None):
    """A copy of ddmr and of the notebooks in `folder`, with the mutation applied."""
    shutil.copytree(ROOT / "ddmr", folder / "ddmr", ignore=shutil.ignore_patterns("__pycache__"))
    # the notebooks' figures land in the copy's figures/ (_run sets DDMR_FIGURES_DIR)
    (folder / "figures").mkdir()
    (folder / DERIVATIONS).mkdir()
    for rel in NB.values():
        shutil.copy(ROOT / rel, folder / rel)
    if mutation is not None:
        for path, text in mutated_files(folder, mutation).items():
            path.write_text(text)


# --- running one notebook (in a subprocess, against a copy) -----------------------------------

RUNNER = r'''
import json, pathlib, sys, traceback
import matplotlib
matplotlib.use("Agg")
import ddmr
root = pathlib.Path(sys.argv[2]).resolve()
if not pathlib.Path(ddmr.__file__).resolve().is_relative_to(root):
    print(json.dumps({"status": "setup", "detail": f"ddmr imported from {ddmr.__file__}"})); sys.exit(0)
nb = json.loads(pathlib.Path(sys.argv[1]).read_text())
namespace = {"__name__": "__main__"}
for index, cell in enumerate(nb["cells"]):
    if cell["cell_type"] != "code":
        continue
    source = "".join(cell["source"])
    try:
        exec(compile(source, f"cell {index}", "exec"), namespace)
    except Exception as error:
        frame = traceback.extract_tb(error.__traceback__)[-1]
        in_cell = [f for f in traceback.extract_tb(error.__traceback__) if f.filename == f"cell {index}"]
        line = source.splitlines()[in_cell[-1].lineno - 1].strip() if in_cell else frame.line
        print(json.dumps({"status": "failed", "cell": index, "step": source.splitlines()[0],
                          "error": type(error).__name__, "line": line}))
        sys.exit(0)
print(json.dumps({"status": "passed"}))
'''


#: Runs the steps named after the notebook, each with only the steps it names; one line each.
STEP_RUNNER = r'''
import json, sys, traceback
import matplotlib
matplotlib.use("Agg")
sys.path.insert(0, sys.argv[2])
import cells
notebook = cells.parse(sys.argv[1])
runner = cells.StepRunner(notebook)
for name in sys.argv[3:]:
    step = notebook.step(name)
    outcome = runner.run(step)
    line = ""
    if outcome.error is not None and outcome.error.__traceback__ is not None:
        sources = {":" + step.name: step.source, ":" + step.name + ":checks": step.checks}
        frames = [(f, sources[k]) for f in traceback.extract_tb(outcome.error.__traceback__)
                  for k in sources if f.filename.endswith(k)]
        if frames:
            frame, source = frames[-1]
            line = source.splitlines()[frame.lineno - 1].strip()
    print(json.dumps({"status": "passed" if outcome.ok else "failed", "cell": name, "step": name,
                      "error": type(outcome.error).__name__, "line": line}), flush=True)
'''

_RUNNING = set()   # the notebook runs under way, ended on Ctrl-C
_STOPPING = False
TIMEOUT = 300      # seconds for one notebook's run (about 60 on a loaded machine)


def _died(process, stderr: str) -> dict:
    if process.returncode < 0:
        try:
            how = signal.Signals(-process.returncode).name
        except ValueError:
            how = f"signal {-process.returncode}"
        return {"status": "died", "detail": f"killed by {how}"}
    last = next((line.strip() for line in reversed(stderr.splitlines()) if line.strip()), "")
    said = f": {last[:200]}" if last else " (nothing on stderr)"
    return {"status": "died", "detail": f"exit status {process.returncode}{said}"}


def _run(folder: pathlib.Path, key: str, steps=(), timeout=TIMEOUT) -> list[dict]:
    """The outcome of running notebook `key` in the copy (or of each of its `steps`)."""
    # the mutated ddmr differs from the sources of its generated module, so it builds its
    # functions in memory; whatever a notebook writes lands in the copy, never in the user's
    # DDMR_FIGURES_DIR (ddmr.plotting.figures_dir)
    env = dict(os.environ, PYTHONPATH=str(folder), MPLBACKEND="Agg", PYTHONDONTWRITEBYTECODE="1",
               DDMR_FIGURES_DIR=str(folder / "figures"))
    command = ([sys.executable, "-c", RUNNER, str(folder / NB[key]), str(folder)] if not steps else
               [sys.executable, "-c", STEP_RUNNER, str(folder / NB[key]), str(ROOT / "tools"), *steps])
    count = max(len(steps), 1)
    if _STOPPING:
        return [{"status": "interrupted"}] * count
    process = subprocess.Popen(command, cwd=folder / DERIVATIONS, env=env, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    _RUNNING.add(process)
    if _STOPPING:   # the interrupt came as the run started, perhaps after its kill of _RUNNING
        process.kill()
    try:
        stdout, stderr = process.communicate(timeout=timeout * count)
    except subprocess.TimeoutExpired:
        process.kill()
        process.communicate()
        return [{"status": "timeout", "detail": f"after {timeout * count} s"}] * count
    finally:
        _RUNNING.discard(process)
    found = [json.loads(line) for line in stdout.splitlines() if line.startswith('{"status"')]
    if len(found) < count:   # the run ended early: say how, for each step it did not report
        found += [_died(process, stderr)] * (count - len(found))
    return found


def _job(base: pathlib.Path, index: int, mutation: Mutation | None, key: str, steps=()) -> list[dict]:
    if _STOPPING:
        return [{"status": "interrupted"}] * max(len(steps), 1)
    folder = base / f"m{index:02d}-{key[:2]}"
    folder.mkdir()
    try:
        _prepare(folder, mutation)
        start = time.perf_counter()
        outcomes = _run(folder, key, steps)
        for outcome in outcomes:
            outcome["seconds"] = time.perf_counter() - start
        return outcomes
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def _caught(outcome: dict) -> bool:
    return outcome["status"] == "failed" and outcome["error"] == "AssertionError"


_HOW = {"died": "the run died", "timeout": "the run timed out", "interrupted": "the run was interrupted",
        "setup": "the run could not start"}


def _how(outcome: dict) -> str:
    """What a run that was not caught did, in one line."""
    if outcome["status"] == "failed":
        step = outcome["step"].removeprefix("# step: ").removeprefix("# checks: ").split(" |")[0]
        return f"{outcome['error']} in cell {outcome['cell']} ({step}): {outcome['line']}"
    if outcome["status"] == "passed":
        return "the run passes"
    detail = outcome.get("detail")
    return _HOW.get(outcome["status"], outcome["status"]) + (f": {detail}" if detail else "")


def _verdict(outcome: dict) -> str:
    """What catches a mutation, or NOT CAUGHT and what the run did, in one line."""
    if _caught(outcome):
        step = outcome["step"].removeprefix("# step: ").removeprefix("# checks: ").split(" |")[0]
        return f"cell {outcome['cell']} ({step}): {outcome['line']}"
    if outcome["status"] == "failed":
        return f"NOT CAUGHT by an assert: {_how(outcome)}"
    return f"NOT CAUGHT: {_how(outcome)}"


class _Parser(argparse.ArgumentParser):
    def error(self, message):   # one line, not argparse's usage block
        self.exit(2, f"mutate: {message} (python tools/mutate.py --help)\n")


def _jobs(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number of workers, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def _selected(only, rows):
    return [r for r in rows if not only or any(o in r.name or o in r.where for o in only)]


def _refuse(message: str) -> int:
    print("\n".join(f"mutate: {line}" for line in message.splitlines()), file=sys.stderr)
    return 2


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def _run_all(args, mutations, audits):
    """Run the unmutated notebooks, the mutations and the audits; print the tables; exit status."""
    started = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="ddmr-mutate-") as tmp:
        base = pathlib.Path(tmp)
        keys = sorted({k for m in mutations for k in m.caught_by})
        jobs = [(None, k) for k in keys] + [(m, k) for m in mutations for k in m.caught_by]
        marked = {}   # notebook -> the marked steps of its audits, each also run unmutated once
        for m in audits:
            steps = marked.setdefault(m.where.split(":")[0], [])
            steps += [s for s in m.caught_by if s not in steps]
        with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
            futures = [pool.submit(_job, base, i, m, k) for i, (m, k) in enumerate(jobs)]
            futures += [pool.submit(_job, base, len(futures) + i, None, k, tuple(steps))
                        for i, (k, steps) in enumerate(sorted(marked.items()))]
            futures += [pool.submit(_job, base, len(futures) + i, m, m.where.split(":")[0], m.caught_by)
                        for i, m in enumerate(audits)]
            try:
                outcomes = [f.result() for f in futures]
            except KeyboardInterrupt:
                global _STOPPING
                _STOPPING = True
                pool.shutdown(wait=False, cancel_futures=True)
                for process in list(_RUNNING):
                    process.kill()
                raise
    runs, rest = outcomes[:len(jobs)], outcomes[len(jobs):]
    baselines, audit_runs = rest[:len(marked)], rest[len(marked):]
    failures = 0
    if keys:
        print("| notebook | unmutated run |\n| --- | --- |")
    for (m, key), (outcome,) in zip(jobs, runs):
        if m is None:
            ok = outcome["status"] == "passed"
            failures += not ok
            text = "passes" if ok else f"FAILS: {_how(outcome)}"
            print(f"| {key} | {text.replace('|', '/')} ({outcome.get('seconds', 0):.0f} s) |")
    missed = 0
    if mutations:
        print("\n| mutation | target | notebook | caught by |\n| --- | --- | --- | --- |")
    for (m, key), (outcome,) in zip(jobs, runs):
        if m is not None:
            missed += not _caught(outcome)
            print(f"| {m.name} | `{m.where}` | {key} | {_verdict(outcome).replace('|', '/')} |")
    total = len(jobs) - len(keys)
    if mutations:
        print(f"\n{total - missed} of {total} mutation runs caught by an assert in their own section's "
              f"notebook.")
    for (key, steps), outcomes_ in zip(sorted(marked.items()), baselines):
        for step, outcome in zip(steps, outcomes_):
            if outcome["status"] != "passed":
                failures += 1
                print(f"\nunmutated, the marked step {key}:{step} FAILS: {_how(outcome)}")
    audit_missed = 0
    if audits:
        print("\n| erratum | mutated step | mutation | marked step | caught by |\n| --- | --- | --- | --- | --- |")
        for m, (outcome,) in zip(audits, audit_runs):
            audit_missed += not _caught(outcome)
            text = outcome["line"] if _caught(outcome) else _verdict(outcome)
            change = f"`{m.pattern.strip()}` -> `{m.replacement.strip()}`".replace("|", "/").replace("\n", "; ")
            print(f"| {m.name} | {m.where} | {change} | {m.caught_by[0]} | {text.replace('|', '/')} |")
        print(f"\n{len(audits) - audit_missed} of {len(audits)} erratum cells fail on an assert when "
              f"their entry is made false.")
    print(f"{time.perf_counter() - started:.0f} s on {args.jobs} workers.")
    return 0 if not failures and not missed and not audit_missed else 1


def main(argv):
    parser = _Parser(prog="mutate", description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=_jobs, default=os.cpu_count() or 2,
                        help="notebooks run at once (default: the number of cores)")
    parser.add_argument("--only", nargs="+", metavar="NAME",
                        help="run only the rows whose name or place holds one of these strings "
                             "(an erratum, such as E24, selects its erratum cells)")
    parser.add_argument("--list", action="store_true", help="list the mutations and exit")
    args = parser.parse_args(argv)
    mutations, audits = _selected(args.only, MUTATIONS), _selected(args.only, ERRATUM_CELLS)
    if not mutations and not audits:
        return _refuse(f"--only {' '.join(args.only)}: no mutation's name or place holds it "
                       f"(--list shows them)")
    if args.list:
        for m in mutations + audits:
            print(f"{m.name}: {m.where}: `{m.pattern}` -> `{m.replacement}`  [{', '.join(m.caught_by)}]")
        return 0
    problems = check_targets(ROOT, mutations + audits)   # before anything runs
    if problems:
        return _refuse("\n".join(problems))
    signal.signal(signal.SIGTERM, _interrupt)
    try:
        return _run_all(args, mutations, audits)
    except OSError as error:
        return _refuse(f"the temporary copies could not be written ({error})")


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except KeyboardInterrupt:
        print("mutate: interrupted; the temporary copies are removed", file=sys.stderr)
        sys.exit(130)
    except BrokenPipeError:   # `--list | head`: the reader left
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        sys.exit(1)
