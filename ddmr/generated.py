"""The closed loop's generated functions: written by `python -m ddmr.codegen` (make
generate) from the sources SOURCES hash to SOURCE_HASH; do not edit.  ddmr.codegen
uses them while those sources are unchanged, else builds the same functions in
memory."""
import math
import numpy

__all__ = [
    'SOURCE_HASH',
    'SOURCES',
    'stage_corrected_corrected_C_math',
    'field_corrected_corrected_C_math',
    'fd_law_corrected_math',
    'rates_C_math',
    'torques_math',
    'nu_dot_math',
    'reference_rates_math',
    'torque_coefficients_math',
    'dynamics_coefficients_math',
    'multipliers_C_math',
    'kernel_stage_corrected_corrected_C_math',
    'stage_corrected_corrected_A_math',
    'field_corrected_corrected_A_math',
    'rates_A_math',
    'multipliers_A_math',
    'kernel_stage_corrected_corrected_A_math',
    'stage_corrected_printed_C_math',
    'field_corrected_printed_C_math',
    'kernel_stage_corrected_printed_C_math',
    'stage_corrected_printed_A_math',
    'field_corrected_printed_A_math',
    'kernel_stage_corrected_printed_A_math',
    'stage_printed_corrected_C_math',
    'field_printed_corrected_C_math',
    'fd_law_printed_math',
    'kernel_stage_printed_corrected_C_math',
    'stage_printed_corrected_A_math',
    'field_printed_corrected_A_math',
    'kernel_stage_printed_corrected_A_math',
    'stage_printed_printed_C_math',
    'field_printed_printed_C_math',
    'kernel_stage_printed_printed_C_math',
    'stage_printed_printed_A_math',
    'field_printed_printed_A_math',
    'kernel_stage_printed_printed_A_math',
    'stage_point_A_corrected_C_math',
    'kernel_stage_point_A_corrected_C_math',
    'stage_point_A_corrected_A_math',
    'kernel_stage_point_A_corrected_A_math',
    'stage_corrected_corrected_C_numpy',
    'rates_C_numpy',
    'torques_numpy',
    'nu_dot_numpy',
    'reference_rates_numpy',
    'torque_coefficients_numpy',
    'dynamics_coefficients_numpy',
    'linearised_loop_numpy',
    'multipliers_C_numpy',
    'stage_corrected_corrected_A_numpy',
    'rates_A_numpy',
    'multipliers_A_numpy',
    'stage_corrected_printed_C_numpy',
    'stage_corrected_printed_A_numpy',
    'stage_printed_corrected_C_numpy',
    'stage_printed_corrected_A_numpy',
    'stage_printed_printed_C_numpy',
    'stage_printed_printed_A_numpy',
    'stage_point_A_corrected_C_numpy',
    'stage_point_A_corrected_A_numpy',
    'kernel_corrected_corrected_C_numba',
    'kernel_corrected_corrected_A_numba',
    'kernel_corrected_printed_C_numba',
    'kernel_corrected_printed_A_numba',
    'kernel_printed_corrected_C_numba',
    'kernel_printed_corrected_A_numba',
    'kernel_printed_printed_C_numba',
    'kernel_printed_printed_A_numba',
    'kernel_point_A_corrected_C_numba',
    'kernel_point_A_corrected_A_numba',
]

#: The hash of the sources below and of SymPy's version (ddmr.codegen.source_hash).
SOURCE_HASH = 'd9711fc31ac95aeca47e9b4b226ce09b'
#: The ddmr modules the functions were generated from.
SOURCES = ('checks', 'codegen', 'control', 'dynamics', 'files', 'kinematics', 'layout', 'point_a_control', 'symbols')


def stage_corrected_corrected_C_math(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = 1/plant_R
    x3 = omega*plant_L*x2
    x4 = math.sin(phi_r)
    x5 = math.cos(phi_r)
    x6 = x0*x5 + x1*x4
    x7 = -x + x_r
    x8 = -y + y_r
    x9 = x0*x8 - x1*x7
    x10 = -x0*x4 + x1*x5
    x11 = v_r*x10
    x12 = v_r*x6
    x13 = x0*x7 + x1*x8
    x14 = k1*x13
    x15 = k1*omega*x9 - k1*v + k1*x12 - k3*v + k3*x12 + k3*x14 - omega*x11 + omega_r*x11 + v_r_dot*x6 + x13
    x16 = k2*x10
    x17 = -k2*omega*x6 + k2*omega_r*x6 - k4*omega + k4*omega_r + k4*v_r*x9 - k4*x16 - omega*v_r*x13 + omega_r_dot - v_r**2*x10 + v_r_dot*x9 - x10
    x18 = omega*v
    x19 = c_tau0*x15 + c_tau3*omega**2
    return (v*x0, v*x1, omega, v*x2 + x3, v*x2 - x3, x15, x17, x13, x9, -phi + phi_r, -v + x12 + x14, -omega + omega_r + v_r*x9 - x16, c_tau1*x17 + c_tau2*x18 + x19, c_tau4*x17 + c_tau5*x18 + x19,)


def field_corrected_corrected_C_math(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R, c_nu0, c_nu1, c_nu2, c_nu3, c_nu4):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = omega**2
    x3 = math.cos(phi_r)
    x4 = math.sin(phi_r)
    x5 = -x0*x4 + x1*x3
    x6 = -x + x_r
    x7 = -y + y_r
    x8 = x0*x7 - x1*x6
    x9 = x0*x6 + x1*x7
    x10 = x0*x3 + x1*x4
    x11 = -k2*k4*x5 - k2*omega*x10 + k2*omega_r*x10 - k4*omega + k4*omega_r + k4*v_r*x8 - omega*v_r*x9 + omega_r_dot - v_r**2*x5 + v_r_dot*x8 - x5
    x12 = omega*v
    x13 = v_r*x5
    x14 = v_r*x10
    x15 = c_tau0*(k1*k3*x9 + k1*omega*x8 - k1*v + k1*x14 - k3*v + k3*x14 - omega*x13 + omega_r*x13 + v_r_dot*x10 + x9) + c_tau3*x2
    x16 = c_tau1*x11 + c_tau2*x12 + x15
    x17 = c_tau4*x11 + c_tau5*x12 + x15
    x18 = 1/plant_R
    x19 = omega*plant_L*x18
    return (v*x0, v*x1, omega, c_nu0*x2 + c_nu1*x16 + c_nu1*x17, c_nu2*x12 + c_nu3*x16 + c_nu4*x17, v*x18 + x19, v*x18 - x19, v_r*x3, v_r*x4, omega_r,)


def fd_law_corrected_math(x_e, y_e, phi_e, xdot_e, ydot_e, phidot_e, v, omega, v_r, omega_r, v_r_dot, omega_r_dot, k1, k2, k3, k4):
    x0 = math.cos(phi_e)
    x1 = math.sin(phi_e)
    return (k1*k3*x_e + k1*xdot_e - k3*v + k3*v_r*x0 - phidot_e*v_r*x1 + v_r_dot*x0 + x_e, k2*k4*x1 + k2*phidot_e*x0 - k4*omega + k4*omega_r + k4*v_r*y_e + omega_r_dot + v_r*ydot_e + v_r_dot*y_e + x1,)


def rates_C_math(phi, v, omega, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = 1/plant_R
    x1 = omega*plant_L*x0
    return (v*math.cos(phi), v*math.sin(phi), omega, v*x0 + x1, v*x0 - x1,)


def torques_math(u1, u2, v, omega, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5):
    x0 = omega*v
    x1 = c_tau0*u1 + c_tau3*omega**2
    return (c_tau1*u2 + c_tau2*x0 + x1, c_tau4*u2 + c_tau5*x0 + x1,)


def nu_dot_math(v, omega, tau_R, tau_L, c_nu0, c_nu1, c_nu2, c_nu3, c_nu4):
    return (c_nu0*omega**2 + c_nu1*tau_L + c_nu1*tau_R, c_nu2*omega*v + c_nu3*tau_R + c_nu4*tau_L,)


def reference_rates_math(phi_r, v_r, omega_r):
    return (v_r*math.cos(phi_r), v_r*math.sin(phi_r), omega_r,)


def torque_coefficients_math(m_a, m_w, I_a, I_m, I_w, L, d, R):
    x0 = 2*I_w
    x1 = R**2
    x2 = m_a*x1
    x3 = 2*x1
    x4 = m_w*x3
    x5 = (1/2)/R
    x6 = 1/L
    x7 = L**2
    x8 = x5*x6*(I_a*x1 + I_m*x3 + d**2*x2 + x0*x7 + x4*x7)
    x9 = (1/2)*R*d*m_a
    x10 = x6*x9
    return (x5*(x0 + x2 + x4), x8, x10, -x9, -x8, -x10,)


def dynamics_coefficients_math(m_a, m_w, I_a, I_m, I_w, L, d, R):
    x0 = 2*I_w
    x1 = R**2
    x2 = m_a*x1
    x3 = 2*x1
    x4 = m_w*x3
    x5 = 1/(x0 + x2 + x4)
    x6 = d*x2
    x7 = L**2
    x8 = 1/(I_a*x1 + I_m*x3 + d**2*x2 + x0*x7 + x4*x7)
    x9 = L*R*x8
    return (x5*x6, R*x5, -x6*x8, x9, -x9,)


def multipliers_C_math(phi, v, omega, tau_R, tau_L, m_a, m_w, I_a, I_m, I_w, L, d, R):
    x0 = R**2
    x1 = I_a*x0
    x2 = 2*x0
    x3 = L**2
    x4 = 2*I_w
    x5 = x3*x4
    x6 = d**2
    x7 = m_a*x0
    x8 = x6*x7
    x9 = m_w*x2
    x10 = 1/(I_m*x2 + x1 + x3*x9 + x5 + x8)
    x11 = R*tau_R
    x12 = d*m_a
    x13 = L*x12
    x14 = R*tau_L
    x15 = omega*v
    x16 = m_a*x1
    x17 = 2*m_w
    x18 = x15*x17
    x19 = 2*I_m
    x20 = x15*x7
    x21 = I_m*m_w
    x22 = 4*x15
    x23 = x0*x22
    x24 = m_w*x3
    x25 = m_w**2*x3
    x26 = I_a*tau_R
    x27 = I_w*R
    x28 = x26*x27
    x29 = R**3
    x30 = m_a*x29
    x31 = tau_R*x29
    x32 = m_a**2
    x33 = x32*x6
    x34 = I_a*tau_L
    x35 = x27*x34
    x36 = I_m*x4
    x37 = x14*x36
    x38 = x17*x29
    x39 = x11*x36
    x40 = tau_R*x30
    x41 = 4*x31
    x42 = m_a*x27
    x43 = tau_R*x42
    x44 = x43*x6
    x45 = tau_L*x6
    x46 = x42*x45
    x47 = x17*x40
    x48 = 4*x27
    x49 = 2*I_w**2
    x50 = x13*x15*x49
    x51 = x0*x32
    x52 = L*d
    x53 = I_w*x15*x51*x52
    x54 = m_w*x20*x4*x52
    x55 = tau_L*x3
    x56 = omega**2
    x57 = I_w*x56
    x58 = d*x56*x7
    x59 = -d**3*x51*x57 - d*x16*x57 - m_w*x5*x58 - x12*x3*x49*x56 + x3*x43 - x36*x58 + x42*x55
    x60 = x10/(x4 + x7 + x9)
    x61 = tau_L*x29
    x62 = 4*x61
    x63 = x17*x30
    return (x10*(I_w*x22*x24 + m_a*x15*x5 + x1*x18 + x11*x13 - x13*x14 + x15*x16 + x18*x3*x7 + x18*x8 + x19*x20 + x21*x23 + x23*x25), x60*(tau_R*x24*x48 + x19*x40 + x21*x41 + x25*x41 + x26*x30 + x26*x38 + x28 + x3*x47 + x31*x33 - x35 - x37 + x39 + x44 - x46 + x47*x6 + x50 + x53 + x54 + x59), x60*(m_w*x48*x55 + tau_L*x19*x30 + x21*x62 + x25*x62 - x28 + x30*x34 + x33*x61 + x34*x38 + x35 + x37 - x39 - x44 + x45*x63 + x46 - x50 - x53 - x54 + x55*x63 + x59),)


def kernel_stage_corrected_corrected_C_math(x, y, phi, cos_phi, sin_phi, v, omega, x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = cos_phi
    x1 = sin_phi
    x2 = 1/plant_R
    x3 = omega*plant_L*x2
    x4 = sin_phi_r
    x5 = cos_phi_r
    x6 = x0*x5 + x1*x4
    x7 = -x + x_r
    x8 = -y + y_r
    x9 = x0*x8 - x1*x7
    x10 = -x0*x4 + x1*x5
    x11 = v_r*x10
    x12 = v_r*x6
    x13 = x0*x7 + x1*x8
    x14 = k1*x13
    x15 = k1*omega*x9 - k1*v + k1*x12 - k3*v + k3*x12 + k3*x14 - omega*x11 + omega_r*x11 + v_r_dot*x6 + x13
    x16 = k2*x10
    x17 = -k2*omega*x6 + k2*omega_r*x6 - k4*omega + k4*omega_r + k4*v_r*x9 - k4*x16 - omega*v_r*x13 + omega_r_dot - v_r**2*x10 + v_r_dot*x9 - x10
    x18 = omega*v
    x19 = c_tau0*x15 + c_tau3*omega**2
    return (v*x0, v*x1, omega, v*x2 + x3, v*x2 - x3, x15, x17, x13, x9, -phi + phi_r, -v + x12 + x14, -omega + omega_r + v_r*x9 - x16, c_tau1*x17 + c_tau2*x18 + x19, c_tau4*x17 + c_tau5*x18 + x19,)


def stage_corrected_corrected_A_math(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = omega*plant_d
    x3 = 1/plant_R
    x4 = omega*plant_L*x3
    x5 = math.sin(phi_r)
    x6 = math.cos(phi_r)
    x7 = x0*x6 + x1*x5
    x8 = -x + x_r
    x9 = -y + y_r
    x10 = x0*x9 - x1*x8
    x11 = -x0*x5 + x1*x6
    x12 = v_r*x11
    x13 = v_r*x7
    x14 = x0*x8 + x1*x9
    x15 = k1*x14
    x16 = k1*omega*x10 - k1*v + k1*x13 - k3*v + k3*x13 + k3*x15 - omega*x12 + omega_r*x12 + v_r_dot*x7 + x14
    x17 = k2*x11
    x18 = -k2*omega*x7 + k2*omega_r*x7 - k4*omega + k4*omega_r + k4*v_r*x10 - k4*x17 - omega*v_r*x14 + omega_r_dot - v_r**2*x11 + v_r_dot*x10 - x11
    x19 = omega*v
    x20 = c_tau0*x16 + c_tau3*omega**2
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, v*x3 + x4, v*x3 - x4, x16, x18, x14, x10, -phi + phi_r, -v + x13 + x15, -omega + omega_r + v_r*x10 - x17, c_tau1*x18 + c_tau2*x19 + x20, c_tau4*x18 + c_tau5*x19 + x20,)


def field_corrected_corrected_A_math(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R, c_nu0, c_nu1, c_nu2, c_nu3, c_nu4):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = omega*plant_d
    x3 = omega**2
    x4 = math.cos(phi_r)
    x5 = math.sin(phi_r)
    x6 = -x0*x5 + x1*x4
    x7 = -x + x_r
    x8 = -y + y_r
    x9 = x0*x8 - x1*x7
    x10 = x0*x7 + x1*x8
    x11 = x0*x4 + x1*x5
    x12 = -k2*k4*x6 - k2*omega*x11 + k2*omega_r*x11 - k4*omega + k4*omega_r + k4*v_r*x9 - omega*v_r*x10 + omega_r_dot - v_r**2*x6 + v_r_dot*x9 - x6
    x13 = omega*v
    x14 = v_r*x6
    x15 = v_r*x11
    x16 = c_tau0*(k1*k3*x10 + k1*omega*x9 - k1*v + k1*x15 - k3*v + k3*x15 - omega*x14 + omega_r*x14 + v_r_dot*x11 + x10) + c_tau3*x3
    x17 = c_tau1*x12 + c_tau2*x13 + x16
    x18 = c_tau4*x12 + c_tau5*x13 + x16
    x19 = 1/plant_R
    x20 = omega*plant_L*x19
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, c_nu0*x3 + c_nu1*x17 + c_nu1*x18, c_nu2*x13 + c_nu3*x17 + c_nu4*x18, v*x19 + x20, v*x19 - x20, v_r*x4, v_r*x5, omega_r,)


def rates_A_math(phi, v, omega, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = omega*plant_d
    x3 = 1/plant_R
    x4 = omega*plant_L*x3
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, v*x3 + x4, v*x3 - x4,)


def multipliers_A_math(phi, v, omega, tau_R, tau_L, m_a, m_w, I_a, I_m, I_w, L, d, R):
    x0 = R**2
    x1 = I_a*x0
    x2 = 2*x0
    x3 = L**2
    x4 = 2*I_w
    x5 = x3*x4
    x6 = d**2
    x7 = m_a*x0
    x8 = x6*x7
    x9 = m_w*x2
    x10 = 1/(I_m*x2 + x1 + x3*x9 + x5 + x8)
    x11 = R*tau_R
    x12 = d*m_a
    x13 = L*x12
    x14 = R*tau_L
    x15 = omega*v
    x16 = m_a*x1
    x17 = 2*m_w
    x18 = x15*x17
    x19 = 2*I_m
    x20 = x15*x7
    x21 = I_m*m_w
    x22 = 4*x15
    x23 = x0*x22
    x24 = m_w*x3
    x25 = m_w**2*x3
    x26 = I_a*tau_R
    x27 = I_w*R
    x28 = x26*x27
    x29 = R**3
    x30 = m_a*x29
    x31 = tau_R*x29
    x32 = m_a**2
    x33 = x32*x6
    x34 = I_a*tau_L
    x35 = x27*x34
    x36 = I_m*x4
    x37 = x14*x36
    x38 = x17*x29
    x39 = x11*x36
    x40 = tau_R*x30
    x41 = 4*x31
    x42 = m_a*x27
    x43 = tau_R*x42
    x44 = x43*x6
    x45 = tau_L*x6
    x46 = x42*x45
    x47 = x17*x40
    x48 = 4*x27
    x49 = 2*I_w**2
    x50 = x13*x15*x49
    x51 = x0*x32
    x52 = L*d
    x53 = I_w*x15*x51*x52
    x54 = m_w*x20*x4*x52
    x55 = tau_L*x3
    x56 = omega**2
    x57 = I_w*x56
    x58 = d*x56*x7
    x59 = -d**3*x51*x57 - d*x16*x57 - m_w*x5*x58 - x12*x3*x49*x56 + x3*x43 - x36*x58 + x42*x55
    x60 = x10/(x4 + x7 + x9)
    x61 = tau_L*x29
    x62 = 4*x61
    x63 = x17*x30
    return (x10*(I_w*x22*x24 + m_a*x15*x5 + x1*x18 + x11*x13 - x13*x14 + x15*x16 + x18*x3*x7 + x18*x8 + x19*x20 + x21*x23 + x23*x25), x60*(tau_R*x24*x48 + x19*x40 + x21*x41 + x25*x41 + x26*x30 + x26*x38 + x28 + x3*x47 + x31*x33 - x35 - x37 + x39 + x44 - x46 + x47*x6 + x50 + x53 + x54 + x59), x60*(m_w*x48*x55 + tau_L*x19*x30 + x21*x62 + x25*x62 - x28 + x30*x34 + x33*x61 + x34*x38 + x35 + x37 - x39 - x44 + x45*x63 + x46 - x50 - x53 - x54 + x55*x63 + x59),)


def kernel_stage_corrected_corrected_A_math(x, y, phi, cos_phi, sin_phi, v, omega, x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = cos_phi
    x1 = sin_phi
    x2 = omega*plant_d
    x3 = 1/plant_R
    x4 = omega*plant_L*x3
    x5 = sin_phi_r
    x6 = cos_phi_r
    x7 = x0*x6 + x1*x5
    x8 = -x + x_r
    x9 = -y + y_r
    x10 = x0*x9 - x1*x8
    x11 = -x0*x5 + x1*x6
    x12 = v_r*x11
    x13 = v_r*x7
    x14 = x0*x8 + x1*x9
    x15 = k1*x14
    x16 = k1*omega*x10 - k1*v + k1*x13 - k3*v + k3*x13 + k3*x15 - omega*x12 + omega_r*x12 + v_r_dot*x7 + x14
    x17 = k2*x11
    x18 = -k2*omega*x7 + k2*omega_r*x7 - k4*omega + k4*omega_r + k4*v_r*x10 - k4*x17 - omega*v_r*x14 + omega_r_dot - v_r**2*x11 + v_r_dot*x10 - x11
    x19 = omega*v
    x20 = c_tau0*x16 + c_tau3*omega**2
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, v*x3 + x4, v*x3 - x4, x16, x18, x14, x10, -phi + phi_r, -v + x13 + x15, -omega + omega_r + v_r*x10 - x17, c_tau1*x18 + c_tau2*x19 + x20, c_tau4*x18 + c_tau5*x19 + x20,)


def stage_corrected_printed_C_math(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = 1/plant_R
    x3 = omega*plant_L*x2
    x4 = math.sin(phi_r)
    x5 = math.cos(phi_r)
    x6 = x0*x5 + x1*x4
    x7 = -x + x_r
    x8 = -y + y_r
    x9 = x0*x8 + x1*x7
    x10 = -x0*x4 + x1*x5
    x11 = v_r*x10
    x12 = v_r*x6
    x13 = x0*x7 + x1*x8
    x14 = k1*x13
    x15 = k1*omega*x9 - k1*v + k1*x12 - k3*v + k3*x12 + k3*x14 - omega*x11 + omega_r*x11 + v_r_dot*x6 + x13
    x16 = k2*x10
    x17 = -k2*omega*x6 + k2*omega_r*x6 - k4*omega + k4*omega_r + k4*v_r*x9 - k4*x16 - omega*v_r*x13 + omega_r_dot - v_r**2*x10 + v_r_dot*x9 - x10
    x18 = omega*v
    x19 = c_tau0*x15 + c_tau3*omega**2
    return (v*x0, v*x1, omega, v*x2 + x3, v*x2 - x3, x15, x17, x13, x9, -phi + phi_r, -v + x12 + x14, -omega + omega_r + v_r*x9 - x16, c_tau1*x17 + c_tau2*x18 + x19, c_tau4*x17 + c_tau5*x18 + x19,)


def field_corrected_printed_C_math(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R, c_nu0, c_nu1, c_nu2, c_nu3, c_nu4):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = omega**2
    x3 = math.cos(phi_r)
    x4 = math.sin(phi_r)
    x5 = -x0*x4 + x1*x3
    x6 = -x + x_r
    x7 = -y + y_r
    x8 = x0*x7 + x1*x6
    x9 = x0*x6 + x1*x7
    x10 = x0*x3 + x1*x4
    x11 = -k2*k4*x5 - k2*omega*x10 + k2*omega_r*x10 - k4*omega + k4*omega_r + k4*v_r*x8 - omega*v_r*x9 + omega_r_dot - v_r**2*x5 + v_r_dot*x8 - x5
    x12 = omega*v
    x13 = v_r*x5
    x14 = v_r*x10
    x15 = c_tau0*(k1*k3*x9 + k1*omega*x8 - k1*v + k1*x14 - k3*v + k3*x14 - omega*x13 + omega_r*x13 + v_r_dot*x10 + x9) + c_tau3*x2
    x16 = c_tau1*x11 + c_tau2*x12 + x15
    x17 = c_tau4*x11 + c_tau5*x12 + x15
    x18 = 1/plant_R
    x19 = omega*plant_L*x18
    return (v*x0, v*x1, omega, c_nu0*x2 + c_nu1*x16 + c_nu1*x17, c_nu2*x12 + c_nu3*x16 + c_nu4*x17, v*x18 + x19, v*x18 - x19, v_r*x3, v_r*x4, omega_r,)


def kernel_stage_corrected_printed_C_math(x, y, phi, cos_phi, sin_phi, v, omega, x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = cos_phi
    x1 = sin_phi
    x2 = 1/plant_R
    x3 = omega*plant_L*x2
    x4 = sin_phi_r
    x5 = cos_phi_r
    x6 = x0*x5 + x1*x4
    x7 = -x + x_r
    x8 = -y + y_r
    x9 = x0*x8 + x1*x7
    x10 = -x0*x4 + x1*x5
    x11 = v_r*x10
    x12 = v_r*x6
    x13 = x0*x7 + x1*x8
    x14 = k1*x13
    x15 = k1*omega*x9 - k1*v + k1*x12 - k3*v + k3*x12 + k3*x14 - omega*x11 + omega_r*x11 + v_r_dot*x6 + x13
    x16 = k2*x10
    x17 = -k2*omega*x6 + k2*omega_r*x6 - k4*omega + k4*omega_r + k4*v_r*x9 - k4*x16 - omega*v_r*x13 + omega_r_dot - v_r**2*x10 + v_r_dot*x9 - x10
    x18 = omega*v
    x19 = c_tau0*x15 + c_tau3*omega**2
    return (v*x0, v*x1, omega, v*x2 + x3, v*x2 - x3, x15, x17, x13, x9, -phi + phi_r, -v + x12 + x14, -omega + omega_r + v_r*x9 - x16, c_tau1*x17 + c_tau2*x18 + x19, c_tau4*x17 + c_tau5*x18 + x19,)


def stage_corrected_printed_A_math(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = omega*plant_d
    x3 = 1/plant_R
    x4 = omega*plant_L*x3
    x5 = math.sin(phi_r)
    x6 = math.cos(phi_r)
    x7 = x0*x6 + x1*x5
    x8 = -x + x_r
    x9 = -y + y_r
    x10 = x0*x9 + x1*x8
    x11 = -x0*x5 + x1*x6
    x12 = v_r*x11
    x13 = v_r*x7
    x14 = x0*x8 + x1*x9
    x15 = k1*x14
    x16 = k1*omega*x10 - k1*v + k1*x13 - k3*v + k3*x13 + k3*x15 - omega*x12 + omega_r*x12 + v_r_dot*x7 + x14
    x17 = k2*x11
    x18 = -k2*omega*x7 + k2*omega_r*x7 - k4*omega + k4*omega_r + k4*v_r*x10 - k4*x17 - omega*v_r*x14 + omega_r_dot - v_r**2*x11 + v_r_dot*x10 - x11
    x19 = omega*v
    x20 = c_tau0*x16 + c_tau3*omega**2
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, v*x3 + x4, v*x3 - x4, x16, x18, x14, x10, -phi + phi_r, -v + x13 + x15, -omega + omega_r + v_r*x10 - x17, c_tau1*x18 + c_tau2*x19 + x20, c_tau4*x18 + c_tau5*x19 + x20,)


def field_corrected_printed_A_math(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R, c_nu0, c_nu1, c_nu2, c_nu3, c_nu4):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = omega*plant_d
    x3 = omega**2
    x4 = math.cos(phi_r)
    x5 = math.sin(phi_r)
    x6 = -x0*x5 + x1*x4
    x7 = -x + x_r
    x8 = -y + y_r
    x9 = x0*x8 + x1*x7
    x10 = x0*x7 + x1*x8
    x11 = x0*x4 + x1*x5
    x12 = -k2*k4*x6 - k2*omega*x11 + k2*omega_r*x11 - k4*omega + k4*omega_r + k4*v_r*x9 - omega*v_r*x10 + omega_r_dot - v_r**2*x6 + v_r_dot*x9 - x6
    x13 = omega*v
    x14 = v_r*x6
    x15 = v_r*x11
    x16 = c_tau0*(k1*k3*x10 + k1*omega*x9 - k1*v + k1*x15 - k3*v + k3*x15 - omega*x14 + omega_r*x14 + v_r_dot*x11 + x10) + c_tau3*x3
    x17 = c_tau1*x12 + c_tau2*x13 + x16
    x18 = c_tau4*x12 + c_tau5*x13 + x16
    x19 = 1/plant_R
    x20 = omega*plant_L*x19
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, c_nu0*x3 + c_nu1*x17 + c_nu1*x18, c_nu2*x13 + c_nu3*x17 + c_nu4*x18, v*x19 + x20, v*x19 - x20, v_r*x4, v_r*x5, omega_r,)


def kernel_stage_corrected_printed_A_math(x, y, phi, cos_phi, sin_phi, v, omega, x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = cos_phi
    x1 = sin_phi
    x2 = omega*plant_d
    x3 = 1/plant_R
    x4 = omega*plant_L*x3
    x5 = sin_phi_r
    x6 = cos_phi_r
    x7 = x0*x6 + x1*x5
    x8 = -x + x_r
    x9 = -y + y_r
    x10 = x0*x9 + x1*x8
    x11 = -x0*x5 + x1*x6
    x12 = v_r*x11
    x13 = v_r*x7
    x14 = x0*x8 + x1*x9
    x15 = k1*x14
    x16 = k1*omega*x10 - k1*v + k1*x13 - k3*v + k3*x13 + k3*x15 - omega*x12 + omega_r*x12 + v_r_dot*x7 + x14
    x17 = k2*x11
    x18 = -k2*omega*x7 + k2*omega_r*x7 - k4*omega + k4*omega_r + k4*v_r*x10 - k4*x17 - omega*v_r*x14 + omega_r_dot - v_r**2*x11 + v_r_dot*x10 - x11
    x19 = omega*v
    x20 = c_tau0*x16 + c_tau3*omega**2
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, v*x3 + x4, v*x3 - x4, x16, x18, x14, x10, -phi + phi_r, -v + x13 + x15, -omega + omega_r + v_r*x10 - x17, c_tau1*x18 + c_tau2*x19 + x20, c_tau4*x18 + c_tau5*x19 + x20,)


def stage_printed_corrected_C_math(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = 1/plant_R
    x3 = omega*plant_L*x2
    x4 = math.sin(phi_r)
    x5 = math.cos(phi_r)
    x6 = x0*x5 + x1*x4
    x7 = v_r*x6
    x8 = -x + x_r
    x9 = -y + y_r
    x10 = x0*x9 - x1*x8
    x11 = -x0*x4 + x1*x5
    x12 = v_r*x11
    x13 = x0*x8 + x1*x9
    x14 = k1*x13
    x15 = k1*omega*x10 - k1*v + k1*x7 - k3*v + k3*x14 + k3*x7 - omega*x12 + omega_r*x12 + x13 + x7
    x16 = k2*x11
    x17 = -k2*omega*x6 + k2*omega_r*x6 - k4*omega + k4*omega_r + k4*v_r*x10 - k4*x16 - omega*v_r*x13 + omega_r_dot - v_r**2*x11 + v_r_dot*x10 - x11
    x18 = omega*v
    x19 = c_tau0*x15 + c_tau3*omega**2
    return (v*x0, v*x1, omega, v*x2 + x3, v*x2 - x3, x15, x17, x13, x10, -phi + phi_r, -v + x14 + x7, -omega + omega_r + v_r*x10 - x16, c_tau1*x17 + c_tau2*x18 + x19, c_tau4*x17 + c_tau5*x18 + x19,)


def field_printed_corrected_C_math(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R, c_nu0, c_nu1, c_nu2, c_nu3, c_nu4):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = omega**2
    x3 = math.cos(phi_r)
    x4 = math.sin(phi_r)
    x5 = -x0*x4 + x1*x3
    x6 = -x + x_r
    x7 = -y + y_r
    x8 = x0*x7 - x1*x6
    x9 = x0*x6 + x1*x7
    x10 = x0*x3 + x1*x4
    x11 = -k2*k4*x5 - k2*omega*x10 + k2*omega_r*x10 - k4*omega + k4*omega_r + k4*v_r*x8 - omega*v_r*x9 + omega_r_dot - v_r**2*x5 + v_r_dot*x8 - x5
    x12 = omega*v
    x13 = v_r*x10
    x14 = v_r*x5
    x15 = c_tau0*(k1*k3*x9 + k1*omega*x8 - k1*v + k1*x13 - k3*v + k3*x13 - omega*x14 + omega_r*x14 + x13 + x9) + c_tau3*x2
    x16 = c_tau1*x11 + c_tau2*x12 + x15
    x17 = c_tau4*x11 + c_tau5*x12 + x15
    x18 = 1/plant_R
    x19 = omega*plant_L*x18
    return (v*x0, v*x1, omega, c_nu0*x2 + c_nu1*x16 + c_nu1*x17, c_nu2*x12 + c_nu3*x16 + c_nu4*x17, v*x18 + x19, v*x18 - x19, v_r*x3, v_r*x4, omega_r,)


def fd_law_printed_math(x_e, y_e, phi_e, xdot_e, ydot_e, phidot_e, v, omega, v_r, omega_r, v_r_dot, omega_r_dot, k1, k2, k3, k4):
    x0 = math.cos(phi_e)
    x1 = v_r*x0
    x2 = math.sin(phi_e)
    return (k1*k3*x_e + k1*xdot_e - k3*v + k3*x1 - phidot_e*v_r*x2 + x1 + x_e, k2*k4*x2 + k2*phidot_e*x0 - k4*omega + k4*omega_r + k4*v_r*y_e + omega_r_dot + v_r*ydot_e + v_r_dot*y_e + x2,)


def kernel_stage_printed_corrected_C_math(x, y, phi, cos_phi, sin_phi, v, omega, x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = cos_phi
    x1 = sin_phi
    x2 = 1/plant_R
    x3 = omega*plant_L*x2
    x4 = sin_phi_r
    x5 = cos_phi_r
    x6 = x0*x5 + x1*x4
    x7 = v_r*x6
    x8 = -x + x_r
    x9 = -y + y_r
    x10 = x0*x9 - x1*x8
    x11 = -x0*x4 + x1*x5
    x12 = v_r*x11
    x13 = x0*x8 + x1*x9
    x14 = k1*x13
    x15 = k1*omega*x10 - k1*v + k1*x7 - k3*v + k3*x14 + k3*x7 - omega*x12 + omega_r*x12 + x13 + x7
    x16 = k2*x11
    x17 = -k2*omega*x6 + k2*omega_r*x6 - k4*omega + k4*omega_r + k4*v_r*x10 - k4*x16 - omega*v_r*x13 + omega_r_dot - v_r**2*x11 + v_r_dot*x10 - x11
    x18 = omega*v
    x19 = c_tau0*x15 + c_tau3*omega**2
    return (v*x0, v*x1, omega, v*x2 + x3, v*x2 - x3, x15, x17, x13, x10, -phi + phi_r, -v + x14 + x7, -omega + omega_r + v_r*x10 - x16, c_tau1*x17 + c_tau2*x18 + x19, c_tau4*x17 + c_tau5*x18 + x19,)


def stage_printed_corrected_A_math(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = omega*plant_d
    x3 = 1/plant_R
    x4 = omega*plant_L*x3
    x5 = math.sin(phi_r)
    x6 = math.cos(phi_r)
    x7 = x0*x6 + x1*x5
    x8 = v_r*x7
    x9 = -x + x_r
    x10 = -y + y_r
    x11 = x0*x10 - x1*x9
    x12 = -x0*x5 + x1*x6
    x13 = v_r*x12
    x14 = x0*x9 + x1*x10
    x15 = k1*x14
    x16 = k1*omega*x11 - k1*v + k1*x8 - k3*v + k3*x15 + k3*x8 - omega*x13 + omega_r*x13 + x14 + x8
    x17 = k2*x12
    x18 = -k2*omega*x7 + k2*omega_r*x7 - k4*omega + k4*omega_r + k4*v_r*x11 - k4*x17 - omega*v_r*x14 + omega_r_dot - v_r**2*x12 + v_r_dot*x11 - x12
    x19 = omega*v
    x20 = c_tau0*x16 + c_tau3*omega**2
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, v*x3 + x4, v*x3 - x4, x16, x18, x14, x11, -phi + phi_r, -v + x15 + x8, -omega + omega_r + v_r*x11 - x17, c_tau1*x18 + c_tau2*x19 + x20, c_tau4*x18 + c_tau5*x19 + x20,)


def field_printed_corrected_A_math(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R, c_nu0, c_nu1, c_nu2, c_nu3, c_nu4):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = omega*plant_d
    x3 = omega**2
    x4 = math.cos(phi_r)
    x5 = math.sin(phi_r)
    x6 = -x0*x5 + x1*x4
    x7 = -x + x_r
    x8 = -y + y_r
    x9 = x0*x8 - x1*x7
    x10 = x0*x7 + x1*x8
    x11 = x0*x4 + x1*x5
    x12 = -k2*k4*x6 - k2*omega*x11 + k2*omega_r*x11 - k4*omega + k4*omega_r + k4*v_r*x9 - omega*v_r*x10 + omega_r_dot - v_r**2*x6 + v_r_dot*x9 - x6
    x13 = omega*v
    x14 = v_r*x11
    x15 = v_r*x6
    x16 = c_tau0*(k1*k3*x10 + k1*omega*x9 - k1*v + k1*x14 - k3*v + k3*x14 - omega*x15 + omega_r*x15 + x10 + x14) + c_tau3*x3
    x17 = c_tau1*x12 + c_tau2*x13 + x16
    x18 = c_tau4*x12 + c_tau5*x13 + x16
    x19 = 1/plant_R
    x20 = omega*plant_L*x19
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, c_nu0*x3 + c_nu1*x17 + c_nu1*x18, c_nu2*x13 + c_nu3*x17 + c_nu4*x18, v*x19 + x20, v*x19 - x20, v_r*x4, v_r*x5, omega_r,)


def kernel_stage_printed_corrected_A_math(x, y, phi, cos_phi, sin_phi, v, omega, x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = cos_phi
    x1 = sin_phi
    x2 = omega*plant_d
    x3 = 1/plant_R
    x4 = omega*plant_L*x3
    x5 = sin_phi_r
    x6 = cos_phi_r
    x7 = x0*x6 + x1*x5
    x8 = v_r*x7
    x9 = -x + x_r
    x10 = -y + y_r
    x11 = x0*x10 - x1*x9
    x12 = -x0*x5 + x1*x6
    x13 = v_r*x12
    x14 = x0*x9 + x1*x10
    x15 = k1*x14
    x16 = k1*omega*x11 - k1*v + k1*x8 - k3*v + k3*x15 + k3*x8 - omega*x13 + omega_r*x13 + x14 + x8
    x17 = k2*x12
    x18 = -k2*omega*x7 + k2*omega_r*x7 - k4*omega + k4*omega_r + k4*v_r*x11 - k4*x17 - omega*v_r*x14 + omega_r_dot - v_r**2*x12 + v_r_dot*x11 - x12
    x19 = omega*v
    x20 = c_tau0*x16 + c_tau3*omega**2
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, v*x3 + x4, v*x3 - x4, x16, x18, x14, x11, -phi + phi_r, -v + x15 + x8, -omega + omega_r + v_r*x11 - x17, c_tau1*x18 + c_tau2*x19 + x20, c_tau4*x18 + c_tau5*x19 + x20,)


def stage_printed_printed_C_math(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = 1/plant_R
    x3 = omega*plant_L*x2
    x4 = math.sin(phi_r)
    x5 = math.cos(phi_r)
    x6 = x0*x5 + x1*x4
    x7 = v_r*x6
    x8 = -x + x_r
    x9 = -y + y_r
    x10 = x0*x9 + x1*x8
    x11 = -x0*x4 + x1*x5
    x12 = v_r*x11
    x13 = x0*x8 + x1*x9
    x14 = k1*x13
    x15 = k1*omega*x10 - k1*v + k1*x7 - k3*v + k3*x14 + k3*x7 - omega*x12 + omega_r*x12 + x13 + x7
    x16 = k2*x11
    x17 = -k2*omega*x6 + k2*omega_r*x6 - k4*omega + k4*omega_r + k4*v_r*x10 - k4*x16 - omega*v_r*x13 + omega_r_dot - v_r**2*x11 + v_r_dot*x10 - x11
    x18 = omega*v
    x19 = c_tau0*x15 + c_tau3*omega**2
    return (v*x0, v*x1, omega, v*x2 + x3, v*x2 - x3, x15, x17, x13, x10, -phi + phi_r, -v + x14 + x7, -omega + omega_r + v_r*x10 - x16, c_tau1*x17 + c_tau2*x18 + x19, c_tau4*x17 + c_tau5*x18 + x19,)


def field_printed_printed_C_math(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R, c_nu0, c_nu1, c_nu2, c_nu3, c_nu4):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = omega**2
    x3 = math.cos(phi_r)
    x4 = math.sin(phi_r)
    x5 = -x0*x4 + x1*x3
    x6 = -x + x_r
    x7 = -y + y_r
    x8 = x0*x7 + x1*x6
    x9 = x0*x6 + x1*x7
    x10 = x0*x3 + x1*x4
    x11 = -k2*k4*x5 - k2*omega*x10 + k2*omega_r*x10 - k4*omega + k4*omega_r + k4*v_r*x8 - omega*v_r*x9 + omega_r_dot - v_r**2*x5 + v_r_dot*x8 - x5
    x12 = omega*v
    x13 = v_r*x10
    x14 = v_r*x5
    x15 = c_tau0*(k1*k3*x9 + k1*omega*x8 - k1*v + k1*x13 - k3*v + k3*x13 - omega*x14 + omega_r*x14 + x13 + x9) + c_tau3*x2
    x16 = c_tau1*x11 + c_tau2*x12 + x15
    x17 = c_tau4*x11 + c_tau5*x12 + x15
    x18 = 1/plant_R
    x19 = omega*plant_L*x18
    return (v*x0, v*x1, omega, c_nu0*x2 + c_nu1*x16 + c_nu1*x17, c_nu2*x12 + c_nu3*x16 + c_nu4*x17, v*x18 + x19, v*x18 - x19, v_r*x3, v_r*x4, omega_r,)


def kernel_stage_printed_printed_C_math(x, y, phi, cos_phi, sin_phi, v, omega, x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = cos_phi
    x1 = sin_phi
    x2 = 1/plant_R
    x3 = omega*plant_L*x2
    x4 = sin_phi_r
    x5 = cos_phi_r
    x6 = x0*x5 + x1*x4
    x7 = v_r*x6
    x8 = -x + x_r
    x9 = -y + y_r
    x10 = x0*x9 + x1*x8
    x11 = -x0*x4 + x1*x5
    x12 = v_r*x11
    x13 = x0*x8 + x1*x9
    x14 = k1*x13
    x15 = k1*omega*x10 - k1*v + k1*x7 - k3*v + k3*x14 + k3*x7 - omega*x12 + omega_r*x12 + x13 + x7
    x16 = k2*x11
    x17 = -k2*omega*x6 + k2*omega_r*x6 - k4*omega + k4*omega_r + k4*v_r*x10 - k4*x16 - omega*v_r*x13 + omega_r_dot - v_r**2*x11 + v_r_dot*x10 - x11
    x18 = omega*v
    x19 = c_tau0*x15 + c_tau3*omega**2
    return (v*x0, v*x1, omega, v*x2 + x3, v*x2 - x3, x15, x17, x13, x10, -phi + phi_r, -v + x14 + x7, -omega + omega_r + v_r*x10 - x16, c_tau1*x17 + c_tau2*x18 + x19, c_tau4*x17 + c_tau5*x18 + x19,)


def stage_printed_printed_A_math(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = omega*plant_d
    x3 = 1/plant_R
    x4 = omega*plant_L*x3
    x5 = math.sin(phi_r)
    x6 = math.cos(phi_r)
    x7 = x0*x6 + x1*x5
    x8 = v_r*x7
    x9 = -x + x_r
    x10 = -y + y_r
    x11 = x0*x10 + x1*x9
    x12 = -x0*x5 + x1*x6
    x13 = v_r*x12
    x14 = x0*x9 + x1*x10
    x15 = k1*x14
    x16 = k1*omega*x11 - k1*v + k1*x8 - k3*v + k3*x15 + k3*x8 - omega*x13 + omega_r*x13 + x14 + x8
    x17 = k2*x12
    x18 = -k2*omega*x7 + k2*omega_r*x7 - k4*omega + k4*omega_r + k4*v_r*x11 - k4*x17 - omega*v_r*x14 + omega_r_dot - v_r**2*x12 + v_r_dot*x11 - x12
    x19 = omega*v
    x20 = c_tau0*x16 + c_tau3*omega**2
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, v*x3 + x4, v*x3 - x4, x16, x18, x14, x11, -phi + phi_r, -v + x15 + x8, -omega + omega_r + v_r*x11 - x17, c_tau1*x18 + c_tau2*x19 + x20, c_tau4*x18 + c_tau5*x19 + x20,)


def field_printed_printed_A_math(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R, c_nu0, c_nu1, c_nu2, c_nu3, c_nu4):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = omega*plant_d
    x3 = omega**2
    x4 = math.cos(phi_r)
    x5 = math.sin(phi_r)
    x6 = -x0*x5 + x1*x4
    x7 = -x + x_r
    x8 = -y + y_r
    x9 = x0*x8 + x1*x7
    x10 = x0*x7 + x1*x8
    x11 = x0*x4 + x1*x5
    x12 = -k2*k4*x6 - k2*omega*x11 + k2*omega_r*x11 - k4*omega + k4*omega_r + k4*v_r*x9 - omega*v_r*x10 + omega_r_dot - v_r**2*x6 + v_r_dot*x9 - x6
    x13 = omega*v
    x14 = v_r*x11
    x15 = v_r*x6
    x16 = c_tau0*(k1*k3*x10 + k1*omega*x9 - k1*v + k1*x14 - k3*v + k3*x14 - omega*x15 + omega_r*x15 + x10 + x14) + c_tau3*x3
    x17 = c_tau1*x12 + c_tau2*x13 + x16
    x18 = c_tau4*x12 + c_tau5*x13 + x16
    x19 = 1/plant_R
    x20 = omega*plant_L*x19
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, c_nu0*x3 + c_nu1*x17 + c_nu1*x18, c_nu2*x13 + c_nu3*x17 + c_nu4*x18, v*x19 + x20, v*x19 - x20, v_r*x4, v_r*x5, omega_r,)


def kernel_stage_printed_printed_A_math(x, y, phi, cos_phi, sin_phi, v, omega, x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = cos_phi
    x1 = sin_phi
    x2 = omega*plant_d
    x3 = 1/plant_R
    x4 = omega*plant_L*x3
    x5 = sin_phi_r
    x6 = cos_phi_r
    x7 = x0*x6 + x1*x5
    x8 = v_r*x7
    x9 = -x + x_r
    x10 = -y + y_r
    x11 = x0*x10 + x1*x9
    x12 = -x0*x5 + x1*x6
    x13 = v_r*x12
    x14 = x0*x9 + x1*x10
    x15 = k1*x14
    x16 = k1*omega*x11 - k1*v + k1*x8 - k3*v + k3*x15 + k3*x8 - omega*x13 + omega_r*x13 + x14 + x8
    x17 = k2*x12
    x18 = -k2*omega*x7 + k2*omega_r*x7 - k4*omega + k4*omega_r + k4*v_r*x11 - k4*x17 - omega*v_r*x14 + omega_r_dot - v_r**2*x12 + v_r_dot*x11 - x12
    x19 = omega*v
    x20 = c_tau0*x16 + c_tau3*omega**2
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, v*x3 + x4, v*x3 - x4, x16, x18, x14, x11, -phi + phi_r, -v + x15 + x8, -omega + omega_r + v_r*x11 - x17, c_tau1*x18 + c_tau2*x19 + x20, c_tau4*x18 + c_tau5*x19 + x20,)


def stage_point_A_corrected_C_math(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = 1/plant_R
    x3 = omega*plant_L*x2
    x4 = x0*x_r
    x5 = x1*y_r
    x6 = x*x0
    x7 = x1*y
    x8 = math.sin(phi_r)
    x9 = x1*x8
    x10 = math.cos(phi_r)
    x11 = x0*x10
    x12 = k1*x4
    x13 = k1*x5
    x14 = k1*omega
    x15 = x1*x14
    x16 = x0*x14
    x17 = k1*x6
    x18 = k1*x7
    x19 = v_r*x9
    x20 = v_r*x11
    x21 = omega*v_r
    x22 = x0*x8
    x23 = x1*x10
    x24 = omega_r*v_r
    x25 = -k1*v + k1*x19 + k1*x20 - k3*v + k3*x12 + k3*x13 - k3*x17 - k3*x18 + k3*x19 + k3*x20 + v_r_dot*x11 + v_r_dot*x9 + x*x15 - x15*x_r - x16*y + x16*y_r + x21*x22 - x21*x23 - x22*x24 + x23*x24 + x4 + x5 - x6 - x7
    x26 = 1/d
    x27 = k1*x26
    x28 = x1*x27*x_r
    x29 = x0*x27*y
    x30 = x14*x26
    x31 = v_r*x23*x26
    x32 = omega*x26
    x33 = d*x*x1 - d*x0*y + d*x0*y_r - d*x1*x_r + k1*k4*x*x1*x26 + k1*k4*x0*x26*y_r + k1*omega*x*x0*x26 + k1*omega*x1*x26*y + k1*v_r*x0*x26*x8 - k1*x31 - k4*omega + k4*v_r*x0*x26*x8 - k4*x28 - k4*x29 - k4*x31 + omega_r*v_r*x0*x10*x26 + omega_r*v_r*x1*x26*x8 + v_r_dot*x0*x26*x8 - v_r_dot*x23*x26 - x14 - x19*x32 - x20*x32 - x30*x4 - x30*x5
    x34 = -x + x_r
    x35 = -y + y_r
    x36 = omega*v
    x37 = c_tau0*x25 + c_tau3*omega**2
    return (v*x0, v*x1, omega, v*x2 + x3, v*x2 - x3, x25, x33, x0*x34 + x1*x35, x0*x35 - x1*x34, -phi + phi_r, -v + x12 + x13 - x17 - x18 + x19 + x20, k1*x*x1*x26 + k1*x0*x26*y_r - omega + v_r*x0*x26*x8 - x28 - x29 - x31, c_tau1*x33 + c_tau2*x36 + x37, c_tau4*x33 + c_tau5*x36 + x37,)


def kernel_stage_point_A_corrected_C_math(x, y, phi, cos_phi, sin_phi, v, omega, x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = cos_phi
    x1 = sin_phi
    x2 = 1/plant_R
    x3 = omega*plant_L*x2
    x4 = x0*x_r
    x5 = x1*y_r
    x6 = x*x0
    x7 = x1*y
    x8 = sin_phi_r
    x9 = x1*x8
    x10 = cos_phi_r
    x11 = x0*x10
    x12 = k1*x4
    x13 = k1*x5
    x14 = k1*omega
    x15 = x1*x14
    x16 = x0*x14
    x17 = k1*x6
    x18 = k1*x7
    x19 = v_r*x9
    x20 = v_r*x11
    x21 = omega*v_r
    x22 = x0*x8
    x23 = x1*x10
    x24 = omega_r*v_r
    x25 = -k1*v + k1*x19 + k1*x20 - k3*v + k3*x12 + k3*x13 - k3*x17 - k3*x18 + k3*x19 + k3*x20 + v_r_dot*x11 + v_r_dot*x9 + x*x15 - x15*x_r - x16*y + x16*y_r + x21*x22 - x21*x23 - x22*x24 + x23*x24 + x4 + x5 - x6 - x7
    x26 = 1/d
    x27 = k1*x26
    x28 = x1*x27*x_r
    x29 = x0*x27*y
    x30 = x14*x26
    x31 = v_r*x23*x26
    x32 = omega*x26
    x33 = d*x*x1 - d*x0*y + d*x0*y_r - d*x1*x_r + k1*k4*x*x1*x26 + k1*k4*x0*x26*y_r + k1*omega*x*x0*x26 + k1*omega*x1*x26*y + k1*v_r*x0*x26*x8 - k1*x31 - k4*omega + k4*v_r*x0*x26*x8 - k4*x28 - k4*x29 - k4*x31 + omega_r*v_r*x0*x10*x26 + omega_r*v_r*x1*x26*x8 + v_r_dot*x0*x26*x8 - v_r_dot*x23*x26 - x14 - x19*x32 - x20*x32 - x30*x4 - x30*x5
    x34 = -x + x_r
    x35 = -y + y_r
    x36 = omega*v
    x37 = c_tau0*x25 + c_tau3*omega**2
    return (v*x0, v*x1, omega, v*x2 + x3, v*x2 - x3, x25, x33, x0*x34 + x1*x35, x0*x35 - x1*x34, -phi + phi_r, -v + x12 + x13 - x17 - x18 + x19 + x20, k1*x*x1*x26 + k1*x0*x26*y_r - omega + v_r*x0*x26*x8 - x28 - x29 - x31, c_tau1*x33 + c_tau2*x36 + x37, c_tau4*x33 + c_tau5*x36 + x37,)


def stage_point_A_corrected_A_math(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = math.cos(phi)
    x1 = math.sin(phi)
    x2 = omega*plant_d
    x3 = 1/plant_R
    x4 = omega*plant_L*x3
    x5 = x0*x_r
    x6 = x1*y_r
    x7 = x*x0
    x8 = x1*y
    x9 = math.sin(phi_r)
    x10 = x1*x9
    x11 = math.cos(phi_r)
    x12 = x0*x11
    x13 = k1*x5
    x14 = k1*x6
    x15 = k1*omega
    x16 = x1*x15
    x17 = x0*x15
    x18 = k1*x7
    x19 = k1*x8
    x20 = v_r*x10
    x21 = v_r*x12
    x22 = omega*v_r
    x23 = x0*x9
    x24 = x1*x11
    x25 = omega_r*v_r
    x26 = -k1*v + k1*x20 + k1*x21 - k3*v + k3*x13 + k3*x14 - k3*x18 - k3*x19 + k3*x20 + k3*x21 + v_r_dot*x10 + v_r_dot*x12 + x*x16 - x16*x_r - x17*y + x17*y_r + x22*x23 - x22*x24 - x23*x25 + x24*x25 + x5 + x6 - x7 - x8
    x27 = 1/d
    x28 = k1*x27
    x29 = x1*x28*x_r
    x30 = x0*x28*y
    x31 = x15*x27
    x32 = v_r*x24*x27
    x33 = omega*x27
    x34 = d*x*x1 - d*x0*y + d*x0*y_r - d*x1*x_r + k1*k4*x*x1*x27 + k1*k4*x0*x27*y_r + k1*omega*x*x0*x27 + k1*omega*x1*x27*y + k1*v_r*x0*x27*x9 - k1*x32 - k4*omega + k4*v_r*x0*x27*x9 - k4*x29 - k4*x30 - k4*x32 + omega_r*v_r*x0*x11*x27 + omega_r*v_r*x1*x27*x9 + v_r_dot*x0*x27*x9 - v_r_dot*x24*x27 - x15 - x20*x33 - x21*x33 - x31*x5 - x31*x6
    x35 = -x + x_r
    x36 = -y + y_r
    x37 = omega*v
    x38 = c_tau0*x26 + c_tau3*omega**2
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, v*x3 + x4, v*x3 - x4, x26, x34, x0*x35 + x1*x36, x0*x36 - x1*x35, -phi + phi_r, -v + x13 + x14 - x18 - x19 + x20 + x21, k1*x*x1*x27 + k1*x0*x27*y_r - omega + v_r*x0*x27*x9 - x29 - x30 - x32, c_tau1*x34 + c_tau2*x37 + x38, c_tau4*x34 + c_tau5*x37 + x38,)


def kernel_stage_point_A_corrected_A_math(x, y, phi, cos_phi, sin_phi, v, omega, x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = cos_phi
    x1 = sin_phi
    x2 = omega*plant_d
    x3 = 1/plant_R
    x4 = omega*plant_L*x3
    x5 = x0*x_r
    x6 = x1*y_r
    x7 = x*x0
    x8 = x1*y
    x9 = sin_phi_r
    x10 = x1*x9
    x11 = cos_phi_r
    x12 = x0*x11
    x13 = k1*x5
    x14 = k1*x6
    x15 = k1*omega
    x16 = x1*x15
    x17 = x0*x15
    x18 = k1*x7
    x19 = k1*x8
    x20 = v_r*x10
    x21 = v_r*x12
    x22 = omega*v_r
    x23 = x0*x9
    x24 = x1*x11
    x25 = omega_r*v_r
    x26 = -k1*v + k1*x20 + k1*x21 - k3*v + k3*x13 + k3*x14 - k3*x18 - k3*x19 + k3*x20 + k3*x21 + v_r_dot*x10 + v_r_dot*x12 + x*x16 - x16*x_r - x17*y + x17*y_r + x22*x23 - x22*x24 - x23*x25 + x24*x25 + x5 + x6 - x7 - x8
    x27 = 1/d
    x28 = k1*x27
    x29 = x1*x28*x_r
    x30 = x0*x28*y
    x31 = x15*x27
    x32 = v_r*x24*x27
    x33 = omega*x27
    x34 = d*x*x1 - d*x0*y + d*x0*y_r - d*x1*x_r + k1*k4*x*x1*x27 + k1*k4*x0*x27*y_r + k1*omega*x*x0*x27 + k1*omega*x1*x27*y + k1*v_r*x0*x27*x9 - k1*x32 - k4*omega + k4*v_r*x0*x27*x9 - k4*x29 - k4*x30 - k4*x32 + omega_r*v_r*x0*x11*x27 + omega_r*v_r*x1*x27*x9 + v_r_dot*x0*x27*x9 - v_r_dot*x24*x27 - x15 - x20*x33 - x21*x33 - x31*x5 - x31*x6
    x35 = -x + x_r
    x36 = -y + y_r
    x37 = omega*v
    x38 = c_tau0*x26 + c_tau3*omega**2
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, v*x3 + x4, v*x3 - x4, x26, x34, x0*x35 + x1*x36, x0*x36 - x1*x35, -phi + phi_r, -v + x13 + x14 - x18 - x19 + x20 + x21, k1*x*x1*x27 + k1*x0*x27*y_r - omega + v_r*x0*x27*x9 - x29 - x30 - x32, c_tau1*x34 + c_tau2*x37 + x38, c_tau4*x34 + c_tau5*x37 + x38,)


def stage_corrected_corrected_C_numpy(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = numpy.cos(phi)
    x1 = numpy.sin(phi)
    x2 = plant_R**(-1.0)
    x3 = omega*plant_L*x2
    x4 = numpy.sin(phi_r)
    x5 = numpy.cos(phi_r)
    x6 = x0*x5 + x1*x4
    x7 = -x + x_r
    x8 = -y + y_r
    x9 = x0*x8 - x1*x7
    x10 = -x0*x4 + x1*x5
    x11 = v_r*x10
    x12 = v_r*x6
    x13 = x0*x7 + x1*x8
    x14 = k1*x13
    x15 = k1*omega*x9 - k1*v + k1*x12 - k3*v + k3*x12 + k3*x14 - omega*x11 + omega_r*x11 + v_r_dot*x6 + x13
    x16 = k2*x10
    x17 = -k2*omega*x6 + k2*omega_r*x6 - k4*omega + k4*omega_r + k4*v_r*x9 - k4*x16 - omega*v_r*x13 + omega_r_dot - v_r**2*x10 + v_r_dot*x9 - x10
    x18 = omega*v
    x19 = c_tau0*x15 + c_tau3*omega**2
    return (v*x0, v*x1, omega, v*x2 + x3, v*x2 - x3, x15, x17, x13, x9, -phi + phi_r, -v + x12 + x14, -omega + omega_r + v_r*x9 - x16, c_tau1*x17 + c_tau2*x18 + x19, c_tau4*x17 + c_tau5*x18 + x19,)


def rates_C_numpy(phi, v, omega, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = plant_R**(-1.0)
    x1 = omega*plant_L*x0
    return (v*numpy.cos(phi), v*numpy.sin(phi), omega, v*x0 + x1, v*x0 - x1,)


def torques_numpy(u1, u2, v, omega, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5):
    x0 = omega*v
    x1 = c_tau0*u1 + c_tau3*omega**2
    return (c_tau1*u2 + c_tau2*x0 + x1, c_tau4*u2 + c_tau5*x0 + x1,)


def nu_dot_numpy(v, omega, tau_R, tau_L, c_nu0, c_nu1, c_nu2, c_nu3, c_nu4):
    return (c_nu0*omega**2 + c_nu1*tau_L + c_nu1*tau_R, c_nu2*omega*v + c_nu3*tau_R + c_nu4*tau_L,)


def reference_rates_numpy(phi_r, v_r, omega_r):
    return (v_r*numpy.cos(phi_r), v_r*numpy.sin(phi_r), omega_r,)


def torque_coefficients_numpy(m_a, m_w, I_a, I_m, I_w, L, d, R):
    x0 = 2*I_w
    x1 = R**2
    x2 = m_a*x1
    x3 = 2*x1
    x4 = m_w*x3
    x5 = (1/2)/R
    x6 = L**(-1.0)
    x7 = L**2
    x8 = x5*x6*(I_a*x1 + I_m*x3 + d**2*x2 + x0*x7 + x4*x7)
    x9 = (1/2)*R*d*m_a
    x10 = x6*x9
    return (x5*(x0 + x2 + x4), x8, x10, -x9, -x8, -x10,)


def dynamics_coefficients_numpy(m_a, m_w, I_a, I_m, I_w, L, d, R):
    x0 = 2*I_w
    x1 = R**2
    x2 = m_a*x1
    x3 = 2*x1
    x4 = m_w*x3
    x5 = (x0 + x2 + x4)**(-1.0)
    x6 = d*x2
    x7 = L**2
    x8 = (I_a*x1 + I_m*x3 + d**2*x2 + x0*x7 + x4*x7)**(-1.0)
    x9 = L*R*x8
    return (x5*x6, R*x5, -x6*x8, x9, -x9,)


def linearised_loop_numpy(v_r, omega_r, k1, k2, k3, k4):
    return numpy.array([[-k1, omega_r, 0, 1, 0], [-omega_r, 0, v_r, 0, 0], [0, -v_r, -k2, 0, 1], [-1, 0, 0, -k3, 0], [0, 0, -1, 0, -k4]])


def multipliers_C_numpy(phi, v, omega, tau_R, tau_L, m_a, m_w, I_a, I_m, I_w, L, d, R):
    x0 = R**2
    x1 = I_a*x0
    x2 = 2*x0
    x3 = L**2
    x4 = 2*I_w
    x5 = x3*x4
    x6 = d**2
    x7 = m_a*x0
    x8 = x6*x7
    x9 = m_w*x2
    x10 = (I_m*x2 + x1 + x3*x9 + x5 + x8)**(-1.0)
    x11 = R*tau_R
    x12 = d*m_a
    x13 = L*x12
    x14 = R*tau_L
    x15 = omega*v
    x16 = m_a*x1
    x17 = 2*m_w
    x18 = x15*x17
    x19 = 2*I_m
    x20 = x15*x7
    x21 = I_m*m_w
    x22 = 4*x15
    x23 = x0*x22
    x24 = m_w*x3
    x25 = m_w**2*x3
    x26 = I_a*tau_R
    x27 = I_w*R
    x28 = x26*x27
    x29 = R**3
    x30 = m_a*x29
    x31 = tau_R*x29
    x32 = m_a**2
    x33 = x32*x6
    x34 = I_a*tau_L
    x35 = x27*x34
    x36 = I_m*x4
    x37 = x14*x36
    x38 = x17*x29
    x39 = x11*x36
    x40 = tau_R*x30
    x41 = 4*x31
    x42 = m_a*x27
    x43 = tau_R*x42
    x44 = x43*x6
    x45 = tau_L*x6
    x46 = x42*x45
    x47 = x17*x40
    x48 = 4*x27
    x49 = 2*I_w**2
    x50 = x13*x15*x49
    x51 = x0*x32
    x52 = L*d
    x53 = I_w*x15*x51*x52
    x54 = m_w*x20*x4*x52
    x55 = tau_L*x3
    x56 = omega**2
    x57 = I_w*x56
    x58 = d*x56*x7
    x59 = -d**3*x51*x57 - d*x16*x57 - m_w*x5*x58 - x12*x3*x49*x56 + x3*x43 - x36*x58 + x42*x55
    x60 = x10/(x4 + x7 + x9)
    x61 = tau_L*x29
    x62 = 4*x61
    x63 = x17*x30
    return (x10*(I_w*x22*x24 + m_a*x15*x5 + x1*x18 + x11*x13 - x13*x14 + x15*x16 + x18*x3*x7 + x18*x8 + x19*x20 + x21*x23 + x23*x25), x60*(tau_R*x24*x48 + x19*x40 + x21*x41 + x25*x41 + x26*x30 + x26*x38 + x28 + x3*x47 + x31*x33 - x35 - x37 + x39 + x44 - x46 + x47*x6 + x50 + x53 + x54 + x59), x60*(m_w*x48*x55 + tau_L*x19*x30 + x21*x62 + x25*x62 - x28 + x30*x34 + x33*x61 + x34*x38 + x35 + x37 - x39 - x44 + x45*x63 + x46 - x50 - x53 - x54 + x55*x63 + x59),)


def stage_corrected_corrected_A_numpy(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = numpy.cos(phi)
    x1 = numpy.sin(phi)
    x2 = omega*plant_d
    x3 = plant_R**(-1.0)
    x4 = omega*plant_L*x3
    x5 = numpy.sin(phi_r)
    x6 = numpy.cos(phi_r)
    x7 = x0*x6 + x1*x5
    x8 = -x + x_r
    x9 = -y + y_r
    x10 = x0*x9 - x1*x8
    x11 = -x0*x5 + x1*x6
    x12 = v_r*x11
    x13 = v_r*x7
    x14 = x0*x8 + x1*x9
    x15 = k1*x14
    x16 = k1*omega*x10 - k1*v + k1*x13 - k3*v + k3*x13 + k3*x15 - omega*x12 + omega_r*x12 + v_r_dot*x7 + x14
    x17 = k2*x11
    x18 = -k2*omega*x7 + k2*omega_r*x7 - k4*omega + k4*omega_r + k4*v_r*x10 - k4*x17 - omega*v_r*x14 + omega_r_dot - v_r**2*x11 + v_r_dot*x10 - x11
    x19 = omega*v
    x20 = c_tau0*x16 + c_tau3*omega**2
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, v*x3 + x4, v*x3 - x4, x16, x18, x14, x10, -phi + phi_r, -v + x13 + x15, -omega + omega_r + v_r*x10 - x17, c_tau1*x18 + c_tau2*x19 + x20, c_tau4*x18 + c_tau5*x19 + x20,)


def rates_A_numpy(phi, v, omega, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = numpy.cos(phi)
    x1 = numpy.sin(phi)
    x2 = omega*plant_d
    x3 = plant_R**(-1.0)
    x4 = omega*plant_L*x3
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, v*x3 + x4, v*x3 - x4,)


def multipliers_A_numpy(phi, v, omega, tau_R, tau_L, m_a, m_w, I_a, I_m, I_w, L, d, R):
    x0 = R**2
    x1 = I_a*x0
    x2 = 2*x0
    x3 = L**2
    x4 = 2*I_w
    x5 = x3*x4
    x6 = d**2
    x7 = m_a*x0
    x8 = x6*x7
    x9 = m_w*x2
    x10 = (I_m*x2 + x1 + x3*x9 + x5 + x8)**(-1.0)
    x11 = R*tau_R
    x12 = d*m_a
    x13 = L*x12
    x14 = R*tau_L
    x15 = omega*v
    x16 = m_a*x1
    x17 = 2*m_w
    x18 = x15*x17
    x19 = 2*I_m
    x20 = x15*x7
    x21 = I_m*m_w
    x22 = 4*x15
    x23 = x0*x22
    x24 = m_w*x3
    x25 = m_w**2*x3
    x26 = I_a*tau_R
    x27 = I_w*R
    x28 = x26*x27
    x29 = R**3
    x30 = m_a*x29
    x31 = tau_R*x29
    x32 = m_a**2
    x33 = x32*x6
    x34 = I_a*tau_L
    x35 = x27*x34
    x36 = I_m*x4
    x37 = x14*x36
    x38 = x17*x29
    x39 = x11*x36
    x40 = tau_R*x30
    x41 = 4*x31
    x42 = m_a*x27
    x43 = tau_R*x42
    x44 = x43*x6
    x45 = tau_L*x6
    x46 = x42*x45
    x47 = x17*x40
    x48 = 4*x27
    x49 = 2*I_w**2
    x50 = x13*x15*x49
    x51 = x0*x32
    x52 = L*d
    x53 = I_w*x15*x51*x52
    x54 = m_w*x20*x4*x52
    x55 = tau_L*x3
    x56 = omega**2
    x57 = I_w*x56
    x58 = d*x56*x7
    x59 = -d**3*x51*x57 - d*x16*x57 - m_w*x5*x58 - x12*x3*x49*x56 + x3*x43 - x36*x58 + x42*x55
    x60 = x10/(x4 + x7 + x9)
    x61 = tau_L*x29
    x62 = 4*x61
    x63 = x17*x30
    return (x10*(I_w*x22*x24 + m_a*x15*x5 + x1*x18 + x11*x13 - x13*x14 + x15*x16 + x18*x3*x7 + x18*x8 + x19*x20 + x21*x23 + x23*x25), x60*(tau_R*x24*x48 + x19*x40 + x21*x41 + x25*x41 + x26*x30 + x26*x38 + x28 + x3*x47 + x31*x33 - x35 - x37 + x39 + x44 - x46 + x47*x6 + x50 + x53 + x54 + x59), x60*(m_w*x48*x55 + tau_L*x19*x30 + x21*x62 + x25*x62 - x28 + x30*x34 + x33*x61 + x34*x38 + x35 + x37 - x39 - x44 + x45*x63 + x46 - x50 - x53 - x54 + x55*x63 + x59),)


def stage_corrected_printed_C_numpy(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = numpy.cos(phi)
    x1 = numpy.sin(phi)
    x2 = plant_R**(-1.0)
    x3 = omega*plant_L*x2
    x4 = numpy.sin(phi_r)
    x5 = numpy.cos(phi_r)
    x6 = x0*x5 + x1*x4
    x7 = -x + x_r
    x8 = -y + y_r
    x9 = x0*x8 + x1*x7
    x10 = -x0*x4 + x1*x5
    x11 = v_r*x10
    x12 = v_r*x6
    x13 = x0*x7 + x1*x8
    x14 = k1*x13
    x15 = k1*omega*x9 - k1*v + k1*x12 - k3*v + k3*x12 + k3*x14 - omega*x11 + omega_r*x11 + v_r_dot*x6 + x13
    x16 = k2*x10
    x17 = -k2*omega*x6 + k2*omega_r*x6 - k4*omega + k4*omega_r + k4*v_r*x9 - k4*x16 - omega*v_r*x13 + omega_r_dot - v_r**2*x10 + v_r_dot*x9 - x10
    x18 = omega*v
    x19 = c_tau0*x15 + c_tau3*omega**2
    return (v*x0, v*x1, omega, v*x2 + x3, v*x2 - x3, x15, x17, x13, x9, -phi + phi_r, -v + x12 + x14, -omega + omega_r + v_r*x9 - x16, c_tau1*x17 + c_tau2*x18 + x19, c_tau4*x17 + c_tau5*x18 + x19,)


def stage_corrected_printed_A_numpy(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = numpy.cos(phi)
    x1 = numpy.sin(phi)
    x2 = omega*plant_d
    x3 = plant_R**(-1.0)
    x4 = omega*plant_L*x3
    x5 = numpy.sin(phi_r)
    x6 = numpy.cos(phi_r)
    x7 = x0*x6 + x1*x5
    x8 = -x + x_r
    x9 = -y + y_r
    x10 = x0*x9 + x1*x8
    x11 = -x0*x5 + x1*x6
    x12 = v_r*x11
    x13 = v_r*x7
    x14 = x0*x8 + x1*x9
    x15 = k1*x14
    x16 = k1*omega*x10 - k1*v + k1*x13 - k3*v + k3*x13 + k3*x15 - omega*x12 + omega_r*x12 + v_r_dot*x7 + x14
    x17 = k2*x11
    x18 = -k2*omega*x7 + k2*omega_r*x7 - k4*omega + k4*omega_r + k4*v_r*x10 - k4*x17 - omega*v_r*x14 + omega_r_dot - v_r**2*x11 + v_r_dot*x10 - x11
    x19 = omega*v
    x20 = c_tau0*x16 + c_tau3*omega**2
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, v*x3 + x4, v*x3 - x4, x16, x18, x14, x10, -phi + phi_r, -v + x13 + x15, -omega + omega_r + v_r*x10 - x17, c_tau1*x18 + c_tau2*x19 + x20, c_tau4*x18 + c_tau5*x19 + x20,)


def stage_printed_corrected_C_numpy(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = numpy.cos(phi)
    x1 = numpy.sin(phi)
    x2 = plant_R**(-1.0)
    x3 = omega*plant_L*x2
    x4 = numpy.sin(phi_r)
    x5 = numpy.cos(phi_r)
    x6 = x0*x5 + x1*x4
    x7 = v_r*x6
    x8 = -x + x_r
    x9 = -y + y_r
    x10 = x0*x9 - x1*x8
    x11 = -x0*x4 + x1*x5
    x12 = v_r*x11
    x13 = x0*x8 + x1*x9
    x14 = k1*x13
    x15 = k1*omega*x10 - k1*v + k1*x7 - k3*v + k3*x14 + k3*x7 - omega*x12 + omega_r*x12 + x13 + x7
    x16 = k2*x11
    x17 = -k2*omega*x6 + k2*omega_r*x6 - k4*omega + k4*omega_r + k4*v_r*x10 - k4*x16 - omega*v_r*x13 + omega_r_dot - v_r**2*x11 + v_r_dot*x10 - x11
    x18 = omega*v
    x19 = c_tau0*x15 + c_tau3*omega**2
    return (v*x0, v*x1, omega, v*x2 + x3, v*x2 - x3, x15, x17, x13, x10, -phi + phi_r, -v + x14 + x7, -omega + omega_r + v_r*x10 - x16, c_tau1*x17 + c_tau2*x18 + x19, c_tau4*x17 + c_tau5*x18 + x19,)


def stage_printed_corrected_A_numpy(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = numpy.cos(phi)
    x1 = numpy.sin(phi)
    x2 = omega*plant_d
    x3 = plant_R**(-1.0)
    x4 = omega*plant_L*x3
    x5 = numpy.sin(phi_r)
    x6 = numpy.cos(phi_r)
    x7 = x0*x6 + x1*x5
    x8 = v_r*x7
    x9 = -x + x_r
    x10 = -y + y_r
    x11 = x0*x10 - x1*x9
    x12 = -x0*x5 + x1*x6
    x13 = v_r*x12
    x14 = x0*x9 + x1*x10
    x15 = k1*x14
    x16 = k1*omega*x11 - k1*v + k1*x8 - k3*v + k3*x15 + k3*x8 - omega*x13 + omega_r*x13 + x14 + x8
    x17 = k2*x12
    x18 = -k2*omega*x7 + k2*omega_r*x7 - k4*omega + k4*omega_r + k4*v_r*x11 - k4*x17 - omega*v_r*x14 + omega_r_dot - v_r**2*x12 + v_r_dot*x11 - x12
    x19 = omega*v
    x20 = c_tau0*x16 + c_tau3*omega**2
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, v*x3 + x4, v*x3 - x4, x16, x18, x14, x11, -phi + phi_r, -v + x15 + x8, -omega + omega_r + v_r*x11 - x17, c_tau1*x18 + c_tau2*x19 + x20, c_tau4*x18 + c_tau5*x19 + x20,)


def stage_printed_printed_C_numpy(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = numpy.cos(phi)
    x1 = numpy.sin(phi)
    x2 = plant_R**(-1.0)
    x3 = omega*plant_L*x2
    x4 = numpy.sin(phi_r)
    x5 = numpy.cos(phi_r)
    x6 = x0*x5 + x1*x4
    x7 = v_r*x6
    x8 = -x + x_r
    x9 = -y + y_r
    x10 = x0*x9 + x1*x8
    x11 = -x0*x4 + x1*x5
    x12 = v_r*x11
    x13 = x0*x8 + x1*x9
    x14 = k1*x13
    x15 = k1*omega*x10 - k1*v + k1*x7 - k3*v + k3*x14 + k3*x7 - omega*x12 + omega_r*x12 + x13 + x7
    x16 = k2*x11
    x17 = -k2*omega*x6 + k2*omega_r*x6 - k4*omega + k4*omega_r + k4*v_r*x10 - k4*x16 - omega*v_r*x13 + omega_r_dot - v_r**2*x11 + v_r_dot*x10 - x11
    x18 = omega*v
    x19 = c_tau0*x15 + c_tau3*omega**2
    return (v*x0, v*x1, omega, v*x2 + x3, v*x2 - x3, x15, x17, x13, x10, -phi + phi_r, -v + x14 + x7, -omega + omega_r + v_r*x10 - x16, c_tau1*x17 + c_tau2*x18 + x19, c_tau4*x17 + c_tau5*x18 + x19,)


def stage_printed_printed_A_numpy(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = numpy.cos(phi)
    x1 = numpy.sin(phi)
    x2 = omega*plant_d
    x3 = plant_R**(-1.0)
    x4 = omega*plant_L*x3
    x5 = numpy.sin(phi_r)
    x6 = numpy.cos(phi_r)
    x7 = x0*x6 + x1*x5
    x8 = v_r*x7
    x9 = -x + x_r
    x10 = -y + y_r
    x11 = x0*x10 + x1*x9
    x12 = -x0*x5 + x1*x6
    x13 = v_r*x12
    x14 = x0*x9 + x1*x10
    x15 = k1*x14
    x16 = k1*omega*x11 - k1*v + k1*x8 - k3*v + k3*x15 + k3*x8 - omega*x13 + omega_r*x13 + x14 + x8
    x17 = k2*x12
    x18 = -k2*omega*x7 + k2*omega_r*x7 - k4*omega + k4*omega_r + k4*v_r*x11 - k4*x17 - omega*v_r*x14 + omega_r_dot - v_r**2*x12 + v_r_dot*x11 - x12
    x19 = omega*v
    x20 = c_tau0*x16 + c_tau3*omega**2
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, v*x3 + x4, v*x3 - x4, x16, x18, x14, x11, -phi + phi_r, -v + x15 + x8, -omega + omega_r + v_r*x11 - x17, c_tau1*x18 + c_tau2*x19 + x20, c_tau4*x18 + c_tau5*x19 + x20,)


def stage_point_A_corrected_C_numpy(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = numpy.cos(phi)
    x1 = numpy.sin(phi)
    x2 = plant_R**(-1.0)
    x3 = omega*plant_L*x2
    x4 = x0*x_r
    x5 = x1*y_r
    x6 = x*x0
    x7 = x1*y
    x8 = numpy.sin(phi_r)
    x9 = x1*x8
    x10 = numpy.cos(phi_r)
    x11 = x0*x10
    x12 = k1*x4
    x13 = k1*x5
    x14 = k1*omega
    x15 = x1*x14
    x16 = x0*x14
    x17 = k1*x6
    x18 = k1*x7
    x19 = v_r*x9
    x20 = v_r*x11
    x21 = omega*v_r
    x22 = x0*x8
    x23 = x1*x10
    x24 = omega_r*v_r
    x25 = -k1*v + k1*x19 + k1*x20 - k3*v + k3*x12 + k3*x13 - k3*x17 - k3*x18 + k3*x19 + k3*x20 + v_r_dot*x11 + v_r_dot*x9 + x*x15 - x15*x_r - x16*y + x16*y_r + x21*x22 - x21*x23 - x22*x24 + x23*x24 + x4 + x5 - x6 - x7
    x26 = d**(-1.0)
    x27 = k1*x26
    x28 = x1*x27*x_r
    x29 = x0*x27*y
    x30 = x14*x26
    x31 = v_r*x23*x26
    x32 = omega*x26
    x33 = d*x*x1 - d*x0*y + d*x0*y_r - d*x1*x_r + k1*k4*x*x1*x26 + k1*k4*x0*x26*y_r + k1*omega*x*x0*x26 + k1*omega*x1*x26*y + k1*v_r*x0*x26*x8 - k1*x31 - k4*omega + k4*v_r*x0*x26*x8 - k4*x28 - k4*x29 - k4*x31 + omega_r*v_r*x0*x10*x26 + omega_r*v_r*x1*x26*x8 + v_r_dot*x0*x26*x8 - v_r_dot*x23*x26 - x14 - x19*x32 - x20*x32 - x30*x4 - x30*x5
    x34 = -x + x_r
    x35 = -y + y_r
    x36 = omega*v
    x37 = c_tau0*x25 + c_tau3*omega**2
    return (v*x0, v*x1, omega, v*x2 + x3, v*x2 - x3, x25, x33, x0*x34 + x1*x35, x0*x35 - x1*x34, -phi + phi_r, -v + x12 + x13 - x17 - x18 + x19 + x20, k1*x*x1*x26 + k1*x0*x26*y_r - omega + v_r*x0*x26*x8 - x28 - x29 - x31, c_tau1*x33 + c_tau2*x36 + x37, c_tau4*x33 + c_tau5*x36 + x37,)


def stage_point_A_corrected_A_numpy(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot, m_a, m_w, I_a, I_m, I_w, L, d, R, k1, k2, k3, k4, c_tau0, c_tau1, c_tau2, c_tau3, c_tau4, c_tau5, plant_m_a, plant_m_w, plant_I_a, plant_I_m, plant_I_w, plant_L, plant_d, plant_R):
    x0 = numpy.cos(phi)
    x1 = numpy.sin(phi)
    x2 = omega*plant_d
    x3 = plant_R**(-1.0)
    x4 = omega*plant_L*x3
    x5 = x0*x_r
    x6 = x1*y_r
    x7 = x*x0
    x8 = x1*y
    x9 = numpy.sin(phi_r)
    x10 = x1*x9
    x11 = numpy.cos(phi_r)
    x12 = x0*x11
    x13 = k1*x5
    x14 = k1*x6
    x15 = k1*omega
    x16 = x1*x15
    x17 = x0*x15
    x18 = k1*x7
    x19 = k1*x8
    x20 = v_r*x10
    x21 = v_r*x12
    x22 = omega*v_r
    x23 = x0*x9
    x24 = x1*x11
    x25 = omega_r*v_r
    x26 = -k1*v + k1*x20 + k1*x21 - k3*v + k3*x13 + k3*x14 - k3*x18 - k3*x19 + k3*x20 + k3*x21 + v_r_dot*x10 + v_r_dot*x12 + x*x16 - x16*x_r - x17*y + x17*y_r + x22*x23 - x22*x24 - x23*x25 + x24*x25 + x5 + x6 - x7 - x8
    x27 = d**(-1.0)
    x28 = k1*x27
    x29 = x1*x28*x_r
    x30 = x0*x28*y
    x31 = x15*x27
    x32 = v_r*x24*x27
    x33 = omega*x27
    x34 = d*x*x1 - d*x0*y + d*x0*y_r - d*x1*x_r + k1*k4*x*x1*x27 + k1*k4*x0*x27*y_r + k1*omega*x*x0*x27 + k1*omega*x1*x27*y + k1*v_r*x0*x27*x9 - k1*x32 - k4*omega + k4*v_r*x0*x27*x9 - k4*x29 - k4*x30 - k4*x32 + omega_r*v_r*x0*x11*x27 + omega_r*v_r*x1*x27*x9 + v_r_dot*x0*x27*x9 - v_r_dot*x24*x27 - x15 - x20*x33 - x21*x33 - x31*x5 - x31*x6
    x35 = -x + x_r
    x36 = -y + y_r
    x37 = omega*v
    x38 = c_tau0*x26 + c_tau3*omega**2
    return (v*x0 - x1*x2, v*x1 + x0*x2, omega, v*x3 + x4, v*x3 - x4, x26, x34, x0*x35 + x1*x36, x0*x36 - x1*x35, -phi + phi_r, -v + x13 + x14 - x18 - x19 + x20 + x21, k1*x*x1*x27 + k1*x0*x27*y_r - omega + v_r*x0*x27*x9 - x29 - x30 - x32, c_tau1*x34 + c_tau2*x37 + x38, c_tau4*x34 + c_tau5*x37 + x38,)


def kernel_corrected_corrected_C_numba(lo, hi, robot0, ref0, P, Q, values, hA, nonzero, hb, h, k, limit, state_limit,
        check_ref, codes, rec, final, peaks, t_diverged):
    n_steps = values.shape[0] - 1
    n_stages = hb.shape[0]
    table = numpy.empty((n_steps + 1, n_stages, 3 + 2))
    start = numpy.empty(3)
    sr = numpy.empty(3)
    zr = numpy.empty(3)
    accr = numpy.empty(3)
    Kr = numpy.empty((n_stages, 3))
    filled = False
    S = numpy.empty((7, 16))
    Z = numpy.empty((7, 16))
    D = numpy.empty((7, 16))
    K = numpy.empty((n_stages, 7, 16))
    PB = numpy.empty((26, 16))
    QB = numpy.empty((5, 16))
    LIM = numpy.empty(16)
    CS = numpy.empty((2, 16))
    OUT = numpy.empty((16, 16))
    alive = numpy.empty(16, dtype=numpy.bool_)
    peak = numpy.empty(16)
    peak_cmd = numpy.empty(16)
    sig = numpy.empty(21)
    i = lo
    while i < hi:
        same = filled
        for r in range(3):
            same = same and ref0[r, i] == start[r] and (
                math.copysign(1.0, ref0[r, i]) == math.copysign(1.0, start[r]))
        if not same:
            for r in range(3):
                start[r] = ref0[r, i]
                sr[r] = ref0[r, i]
            for step in range(n_steps + 1):
                for j in range(1 if step == n_steps else n_stages):
                    if j == 0:
                        for r in range(3):
                            zr[r] = sr[r]
                    else:
                        for r in range(3):
                            accr[r] = 0.0
                        for c in range(nonzero[j, 0]):
                            l = nonzero[j, 1 + c]
                            a = hA[j, l]
                            for r in range(3):
                                accr[r] += a * Kr[l, r]
                        for r in range(3):
                            zr[r] = sr[r] + accr[r]
                    for r in range(3):
                        table[step, j, r] = zr[r]
                    table[step, j, 3] = math.cos(zr[2])
                    table[step, j, 3 + 1] = math.sin(zr[2])
                    (x_r_dot, y_r_dot, phi_r_dot) = reference_rates_math(zr[2], values[step, j, 0],
                        values[step, j, 1])
                    Kr[j, 0] = x_r_dot
                    Kr[j, 1] = y_r_dot
                    Kr[j, 2] = phi_r_dot
                if step == n_steps:
                    break
                for r in range(3):
                    accr[r] = 0.0
                for c in range(nonzero[n_stages, 0]):
                    l = nonzero[n_stages, 1 + c]
                    a = hb[l]
                    for r in range(3):
                        accr[r] += a * Kr[l, r]
                for r in range(3):
                    sr[r] = sr[r] + accr[r]
            filled = True
        # a block: run i and the runs after it that share its reference start, at most 16
        nb = 1
        while nb < 16 and i + nb < hi:
            same = True
            for r in range(3):
                same = same and ref0[r, i + nb] == start[r] and (
                    math.copysign(1.0, ref0[r, i + nb]) == math.copysign(1.0, start[r]))
            if not same:
                break
            nb += 1
        for b in range(nb):
            S[0, b] = robot0[0, i + b]
            S[1, b] = robot0[1, i + b]
            S[2, b] = robot0[2, i + b]
            S[3, b] = robot0[3, i + b]
            S[4, b] = robot0[4, i + b]
            S[5, b] = robot0[5, i + b]
            S[6, b] = robot0[6, i + b]
            PB[0, b] = P[0, i + b]
            PB[1, b] = P[1, i + b]
            PB[2, b] = P[2, i + b]
            PB[3, b] = P[3, i + b]
            PB[4, b] = P[4, i + b]
            PB[5, b] = P[5, i + b]
            PB[6, b] = P[6, i + b]
            PB[7, b] = P[7, i + b]
            PB[8, b] = P[8, i + b]
            PB[9, b] = P[9, i + b]
            PB[10, b] = P[10, i + b]
            PB[11, b] = P[11, i + b]
            PB[12, b] = P[12, i + b]
            PB[13, b] = P[13, i + b]
            PB[14, b] = P[14, i + b]
            PB[15, b] = P[15, i + b]
            PB[16, b] = P[16, i + b]
            PB[17, b] = P[17, i + b]
            PB[18, b] = P[18, i + b]
            PB[19, b] = P[19, i + b]
            PB[20, b] = P[20, i + b]
            PB[21, b] = P[21, i + b]
            PB[22, b] = P[22, i + b]
            PB[23, b] = P[23, i + b]
            PB[24, b] = P[24, i + b]
            PB[25, b] = P[25, i + b]
            QB[0, b] = Q[0, i + b]
            QB[1, b] = Q[1, i + b]
            QB[2, b] = Q[2, i + b]
            QB[3, b] = Q[3, i + b]
            QB[4, b] = Q[4, i + b]
            LIM[b] = limit[i + b]
            alive[b] = True
            peak[b] = 0.0
            peak_cmd[b] = 0.0
        for step in range(n_steps + 1):
            for j in range(1 if step == n_steps else n_stages):
                if j == 0:
                    for b in range(nb):
                        Z[0, b] = S[0, b]
                        Z[1, b] = S[1, b]
                        Z[2, b] = S[2, b]
                        Z[3, b] = S[3, b]
                        Z[4, b] = S[4, b]
                        Z[5, b] = S[5, b]
                        Z[6, b] = S[6, b]
                else:
                    for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
                    for c in range(nonzero[j, 0]):
                        l = nonzero[j, 1 + c]
                        a = hA[j, l]
                        for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
                    for b in range(nb):
                        Z[0, b] = S[0, b] + D[0, b]
                        Z[1, b] = S[1, b] + D[1, b]
                        Z[2, b] = S[2, b] + D[2, b]
                        Z[3, b] = S[3, b] + D[3, b]
                        Z[4, b] = S[4, b] + D[4, b]
                        Z[5, b] = S[5, b] + D[5, b]
                        Z[6, b] = S[6, b] + D[6, b]
                for b in range(nb):
                    CS[0, b] = math.cos(Z[2, b])
                    CS[1, b] = math.sin(Z[2, b])
                x_r = table[step, j, 0]
                y_r = table[step, j, 1]
                phi_r = table[step, j, 2]
                cos_phi_r = table[step, j, 3]
                sin_phi_r = table[step, j, 4]
                v_r = values[step, j, 0]
                omega_r = values[step, j, 1]
                v_r_dot = values[step, j, 2]
                omega_r_dot = values[step, j, 3]
                for b in range(nb):
                    lim = LIM[b]
                    (x_dot, y_dot, phi_dot, theta_R_dot, theta_L_dot, u1, u2, x_e, y_e, phi_e, e4, e5, tau_R_cmd, tau_L_cmd) = kernel_stage_corrected_corrected_C_math(Z[0, b], Z[1, b], Z[2, b], CS[0, b], CS[1, b], Z[3, b], Z[4, b], x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot,
                        PB[0, b], PB[1, b], PB[2, b], PB[3, b], PB[4, b], PB[5, b], PB[6, b], PB[7, b], PB[8, b], PB[9, b], PB[10, b], PB[11, b], PB[12, b], PB[13, b], PB[14, b], PB[15, b], PB[16, b], PB[17, b], PB[18, b], PB[19, b], PB[20, b], PB[21, b], PB[22, b], PB[23, b], PB[24, b], PB[25, b])
                    tau_R = min(max(tau_R_cmd, -lim), lim) if tau_R_cmd == tau_R_cmd else tau_R_cmd
                    tau_L = min(max(tau_L_cmd, -lim), lim) if tau_L_cmd == tau_L_cmd else tau_L_cmd
                    (v_dot, omega_dot) = nu_dot_math(Z[3, b], Z[4, b], tau_R, tau_L, QB[0, b], QB[1, b], QB[2, b], QB[3, b], QB[4, b])
                    K[j, 0, b] = x_dot
                    K[j, 1, b] = y_dot
                    K[j, 2, b] = phi_dot
                    K[j, 3, b] = v_dot
                    K[j, 4, b] = omega_dot
                    K[j, 5, b] = theta_R_dot
                    K[j, 6, b] = theta_L_dot
                    OUT[0, b] = x_dot
                    OUT[1, b] = y_dot
                    OUT[2, b] = phi_dot
                    OUT[3, b] = theta_R_dot
                    OUT[4, b] = theta_L_dot
                    OUT[5, b] = u1
                    OUT[6, b] = u2
                    OUT[7, b] = x_e
                    OUT[8, b] = y_e
                    OUT[9, b] = phi_e
                    OUT[10, b] = e4
                    OUT[11, b] = e5
                    OUT[12, b] = tau_R_cmd
                    OUT[13, b] = tau_L_cmd
                    OUT[14, b] = tau_R
                    OUT[15, b] = tau_L
                if j == 0:
                    for b in range(nb):
                        a, e = abs(OUT[14, b]), abs(OUT[15, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak[b] = peak[b] if m != m else max(peak[b], m)
                        a, e = abs(OUT[12, b]), abs(OUT[13, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak_cmd[b] = peak_cmd[b] if m != m else max(peak_cmd[b], m)
                    if step % k == 0 and codes.shape[0]:
                        for b in range(nb):
                            sig[0] = Z[0, b]
                            sig[1] = Z[1, b]
                            sig[2] = Z[2, b]
                            sig[3] = Z[3, b]
                            sig[4] = Z[4, b]
                            sig[5] = Z[5, b]
                            sig[6] = Z[6, b]
                            sig[7] = table[step, 0, 0]
                            sig[8] = table[step, 0, 1]
                            sig[9] = table[step, 0, 2]
                            sig[10] = OUT[5, b]
                            sig[11] = OUT[6, b]
                            sig[12] = OUT[7, b]
                            sig[13] = OUT[8, b]
                            sig[14] = (OUT[9, b] + math.pi) % (2 * math.pi) - math.pi
                            sig[15] = OUT[10, b]
                            sig[16] = OUT[11, b]
                            sig[17] = OUT[12, b]
                            sig[18] = OUT[13, b]
                            sig[19] = OUT[14, b]
                            sig[20] = OUT[15, b]
                            for c in range(codes.shape[0]):
                                rec[c, i + b, step // k] = sig[codes[c]]
            if step == n_steps:
                break
            for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
            for c in range(nonzero[n_stages, 0]):
                l = nonzero[n_stages, 1 + c]
                a = hb[l]
                for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
            reference_ok = True
            if check_ref:
                for r in range(3):
                    if not abs(table[step + 1, 0, r]) <= state_limit:
                        reference_ok = False
            for b in range(nb):
                if alive[b]:
                    n0 = S[0, b] + D[0, b]
                    n1 = S[1, b] + D[1, b]
                    n2 = S[2, b] + D[2, b]
                    n3 = S[3, b] + D[3, b]
                    n4 = S[4, b] + D[4, b]
                    n5 = S[5, b] + D[5, b]
                    n6 = S[6, b] + D[6, b]
                    if reference_ok and abs(n0) <= state_limit and abs(n1) <= state_limit and abs(n2) <= state_limit and abs(n3) <= state_limit and abs(n4) <= state_limit and abs(n5) <= state_limit and abs(n6) <= state_limit:
                        S[0, b] = n0
                        S[1, b] = n1
                        S[2, b] = n2
                        S[3, b] = n3
                        S[4, b] = n4
                        S[5, b] = n5
                        S[6, b] = n6
                    else:
                        alive[b] = False
                        t_diverged[i + b] = step * h + h
        for b in range(nb):
            final[0, i + b] = S[0, b]
            final[1, i + b] = S[1, b]
            final[2, i + b] = S[2, b]
            final[3, i + b] = S[3, b]
            final[4, i + b] = S[4, b]
            final[5, i + b] = S[5, b]
            final[6, i + b] = S[6, b]
            for r in range(3):
                final[7 + r, i + b] = table[n_steps, 0, r]
            peaks[0, i + b] = peak[b]
            peaks[1, i + b] = peak_cmd[b]
        i += nb


def kernel_corrected_corrected_A_numba(lo, hi, robot0, ref0, P, Q, values, hA, nonzero, hb, h, k, limit, state_limit,
        check_ref, codes, rec, final, peaks, t_diverged):
    n_steps = values.shape[0] - 1
    n_stages = hb.shape[0]
    table = numpy.empty((n_steps + 1, n_stages, 3 + 2))
    start = numpy.empty(3)
    sr = numpy.empty(3)
    zr = numpy.empty(3)
    accr = numpy.empty(3)
    Kr = numpy.empty((n_stages, 3))
    filled = False
    S = numpy.empty((7, 16))
    Z = numpy.empty((7, 16))
    D = numpy.empty((7, 16))
    K = numpy.empty((n_stages, 7, 16))
    PB = numpy.empty((26, 16))
    QB = numpy.empty((5, 16))
    LIM = numpy.empty(16)
    CS = numpy.empty((2, 16))
    OUT = numpy.empty((16, 16))
    alive = numpy.empty(16, dtype=numpy.bool_)
    peak = numpy.empty(16)
    peak_cmd = numpy.empty(16)
    sig = numpy.empty(21)
    i = lo
    while i < hi:
        same = filled
        for r in range(3):
            same = same and ref0[r, i] == start[r] and (
                math.copysign(1.0, ref0[r, i]) == math.copysign(1.0, start[r]))
        if not same:
            for r in range(3):
                start[r] = ref0[r, i]
                sr[r] = ref0[r, i]
            for step in range(n_steps + 1):
                for j in range(1 if step == n_steps else n_stages):
                    if j == 0:
                        for r in range(3):
                            zr[r] = sr[r]
                    else:
                        for r in range(3):
                            accr[r] = 0.0
                        for c in range(nonzero[j, 0]):
                            l = nonzero[j, 1 + c]
                            a = hA[j, l]
                            for r in range(3):
                                accr[r] += a * Kr[l, r]
                        for r in range(3):
                            zr[r] = sr[r] + accr[r]
                    for r in range(3):
                        table[step, j, r] = zr[r]
                    table[step, j, 3] = math.cos(zr[2])
                    table[step, j, 3 + 1] = math.sin(zr[2])
                    (x_r_dot, y_r_dot, phi_r_dot) = reference_rates_math(zr[2], values[step, j, 0],
                        values[step, j, 1])
                    Kr[j, 0] = x_r_dot
                    Kr[j, 1] = y_r_dot
                    Kr[j, 2] = phi_r_dot
                if step == n_steps:
                    break
                for r in range(3):
                    accr[r] = 0.0
                for c in range(nonzero[n_stages, 0]):
                    l = nonzero[n_stages, 1 + c]
                    a = hb[l]
                    for r in range(3):
                        accr[r] += a * Kr[l, r]
                for r in range(3):
                    sr[r] = sr[r] + accr[r]
            filled = True
        # a block: run i and the runs after it that share its reference start, at most 16
        nb = 1
        while nb < 16 and i + nb < hi:
            same = True
            for r in range(3):
                same = same and ref0[r, i + nb] == start[r] and (
                    math.copysign(1.0, ref0[r, i + nb]) == math.copysign(1.0, start[r]))
            if not same:
                break
            nb += 1
        for b in range(nb):
            S[0, b] = robot0[0, i + b]
            S[1, b] = robot0[1, i + b]
            S[2, b] = robot0[2, i + b]
            S[3, b] = robot0[3, i + b]
            S[4, b] = robot0[4, i + b]
            S[5, b] = robot0[5, i + b]
            S[6, b] = robot0[6, i + b]
            PB[0, b] = P[0, i + b]
            PB[1, b] = P[1, i + b]
            PB[2, b] = P[2, i + b]
            PB[3, b] = P[3, i + b]
            PB[4, b] = P[4, i + b]
            PB[5, b] = P[5, i + b]
            PB[6, b] = P[6, i + b]
            PB[7, b] = P[7, i + b]
            PB[8, b] = P[8, i + b]
            PB[9, b] = P[9, i + b]
            PB[10, b] = P[10, i + b]
            PB[11, b] = P[11, i + b]
            PB[12, b] = P[12, i + b]
            PB[13, b] = P[13, i + b]
            PB[14, b] = P[14, i + b]
            PB[15, b] = P[15, i + b]
            PB[16, b] = P[16, i + b]
            PB[17, b] = P[17, i + b]
            PB[18, b] = P[18, i + b]
            PB[19, b] = P[19, i + b]
            PB[20, b] = P[20, i + b]
            PB[21, b] = P[21, i + b]
            PB[22, b] = P[22, i + b]
            PB[23, b] = P[23, i + b]
            PB[24, b] = P[24, i + b]
            PB[25, b] = P[25, i + b]
            QB[0, b] = Q[0, i + b]
            QB[1, b] = Q[1, i + b]
            QB[2, b] = Q[2, i + b]
            QB[3, b] = Q[3, i + b]
            QB[4, b] = Q[4, i + b]
            LIM[b] = limit[i + b]
            alive[b] = True
            peak[b] = 0.0
            peak_cmd[b] = 0.0
        for step in range(n_steps + 1):
            for j in range(1 if step == n_steps else n_stages):
                if j == 0:
                    for b in range(nb):
                        Z[0, b] = S[0, b]
                        Z[1, b] = S[1, b]
                        Z[2, b] = S[2, b]
                        Z[3, b] = S[3, b]
                        Z[4, b] = S[4, b]
                        Z[5, b] = S[5, b]
                        Z[6, b] = S[6, b]
                else:
                    for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
                    for c in range(nonzero[j, 0]):
                        l = nonzero[j, 1 + c]
                        a = hA[j, l]
                        for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
                    for b in range(nb):
                        Z[0, b] = S[0, b] + D[0, b]
                        Z[1, b] = S[1, b] + D[1, b]
                        Z[2, b] = S[2, b] + D[2, b]
                        Z[3, b] = S[3, b] + D[3, b]
                        Z[4, b] = S[4, b] + D[4, b]
                        Z[5, b] = S[5, b] + D[5, b]
                        Z[6, b] = S[6, b] + D[6, b]
                for b in range(nb):
                    CS[0, b] = math.cos(Z[2, b])
                    CS[1, b] = math.sin(Z[2, b])
                x_r = table[step, j, 0]
                y_r = table[step, j, 1]
                phi_r = table[step, j, 2]
                cos_phi_r = table[step, j, 3]
                sin_phi_r = table[step, j, 4]
                v_r = values[step, j, 0]
                omega_r = values[step, j, 1]
                v_r_dot = values[step, j, 2]
                omega_r_dot = values[step, j, 3]
                for b in range(nb):
                    lim = LIM[b]
                    (x_dot, y_dot, phi_dot, theta_R_dot, theta_L_dot, u1, u2, x_e, y_e, phi_e, e4, e5, tau_R_cmd, tau_L_cmd) = kernel_stage_corrected_corrected_A_math(Z[0, b], Z[1, b], Z[2, b], CS[0, b], CS[1, b], Z[3, b], Z[4, b], x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot,
                        PB[0, b], PB[1, b], PB[2, b], PB[3, b], PB[4, b], PB[5, b], PB[6, b], PB[7, b], PB[8, b], PB[9, b], PB[10, b], PB[11, b], PB[12, b], PB[13, b], PB[14, b], PB[15, b], PB[16, b], PB[17, b], PB[18, b], PB[19, b], PB[20, b], PB[21, b], PB[22, b], PB[23, b], PB[24, b], PB[25, b])
                    tau_R = min(max(tau_R_cmd, -lim), lim) if tau_R_cmd == tau_R_cmd else tau_R_cmd
                    tau_L = min(max(tau_L_cmd, -lim), lim) if tau_L_cmd == tau_L_cmd else tau_L_cmd
                    (v_dot, omega_dot) = nu_dot_math(Z[3, b], Z[4, b], tau_R, tau_L, QB[0, b], QB[1, b], QB[2, b], QB[3, b], QB[4, b])
                    K[j, 0, b] = x_dot
                    K[j, 1, b] = y_dot
                    K[j, 2, b] = phi_dot
                    K[j, 3, b] = v_dot
                    K[j, 4, b] = omega_dot
                    K[j, 5, b] = theta_R_dot
                    K[j, 6, b] = theta_L_dot
                    OUT[0, b] = x_dot
                    OUT[1, b] = y_dot
                    OUT[2, b] = phi_dot
                    OUT[3, b] = theta_R_dot
                    OUT[4, b] = theta_L_dot
                    OUT[5, b] = u1
                    OUT[6, b] = u2
                    OUT[7, b] = x_e
                    OUT[8, b] = y_e
                    OUT[9, b] = phi_e
                    OUT[10, b] = e4
                    OUT[11, b] = e5
                    OUT[12, b] = tau_R_cmd
                    OUT[13, b] = tau_L_cmd
                    OUT[14, b] = tau_R
                    OUT[15, b] = tau_L
                if j == 0:
                    for b in range(nb):
                        a, e = abs(OUT[14, b]), abs(OUT[15, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak[b] = peak[b] if m != m else max(peak[b], m)
                        a, e = abs(OUT[12, b]), abs(OUT[13, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak_cmd[b] = peak_cmd[b] if m != m else max(peak_cmd[b], m)
                    if step % k == 0 and codes.shape[0]:
                        for b in range(nb):
                            sig[0] = Z[0, b]
                            sig[1] = Z[1, b]
                            sig[2] = Z[2, b]
                            sig[3] = Z[3, b]
                            sig[4] = Z[4, b]
                            sig[5] = Z[5, b]
                            sig[6] = Z[6, b]
                            sig[7] = table[step, 0, 0]
                            sig[8] = table[step, 0, 1]
                            sig[9] = table[step, 0, 2]
                            sig[10] = OUT[5, b]
                            sig[11] = OUT[6, b]
                            sig[12] = OUT[7, b]
                            sig[13] = OUT[8, b]
                            sig[14] = (OUT[9, b] + math.pi) % (2 * math.pi) - math.pi
                            sig[15] = OUT[10, b]
                            sig[16] = OUT[11, b]
                            sig[17] = OUT[12, b]
                            sig[18] = OUT[13, b]
                            sig[19] = OUT[14, b]
                            sig[20] = OUT[15, b]
                            for c in range(codes.shape[0]):
                                rec[c, i + b, step // k] = sig[codes[c]]
            if step == n_steps:
                break
            for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
            for c in range(nonzero[n_stages, 0]):
                l = nonzero[n_stages, 1 + c]
                a = hb[l]
                for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
            reference_ok = True
            if check_ref:
                for r in range(3):
                    if not abs(table[step + 1, 0, r]) <= state_limit:
                        reference_ok = False
            for b in range(nb):
                if alive[b]:
                    n0 = S[0, b] + D[0, b]
                    n1 = S[1, b] + D[1, b]
                    n2 = S[2, b] + D[2, b]
                    n3 = S[3, b] + D[3, b]
                    n4 = S[4, b] + D[4, b]
                    n5 = S[5, b] + D[5, b]
                    n6 = S[6, b] + D[6, b]
                    if reference_ok and abs(n0) <= state_limit and abs(n1) <= state_limit and abs(n2) <= state_limit and abs(n3) <= state_limit and abs(n4) <= state_limit and abs(n5) <= state_limit and abs(n6) <= state_limit:
                        S[0, b] = n0
                        S[1, b] = n1
                        S[2, b] = n2
                        S[3, b] = n3
                        S[4, b] = n4
                        S[5, b] = n5
                        S[6, b] = n6
                    else:
                        alive[b] = False
                        t_diverged[i + b] = step * h + h
        for b in range(nb):
            final[0, i + b] = S[0, b]
            final[1, i + b] = S[1, b]
            final[2, i + b] = S[2, b]
            final[3, i + b] = S[3, b]
            final[4, i + b] = S[4, b]
            final[5, i + b] = S[5, b]
            final[6, i + b] = S[6, b]
            for r in range(3):
                final[7 + r, i + b] = table[n_steps, 0, r]
            peaks[0, i + b] = peak[b]
            peaks[1, i + b] = peak_cmd[b]
        i += nb


def kernel_corrected_printed_C_numba(lo, hi, robot0, ref0, P, Q, values, hA, nonzero, hb, h, k, limit, state_limit,
        check_ref, codes, rec, final, peaks, t_diverged):
    n_steps = values.shape[0] - 1
    n_stages = hb.shape[0]
    table = numpy.empty((n_steps + 1, n_stages, 3 + 2))
    start = numpy.empty(3)
    sr = numpy.empty(3)
    zr = numpy.empty(3)
    accr = numpy.empty(3)
    Kr = numpy.empty((n_stages, 3))
    filled = False
    S = numpy.empty((7, 16))
    Z = numpy.empty((7, 16))
    D = numpy.empty((7, 16))
    K = numpy.empty((n_stages, 7, 16))
    PB = numpy.empty((26, 16))
    QB = numpy.empty((5, 16))
    LIM = numpy.empty(16)
    CS = numpy.empty((2, 16))
    OUT = numpy.empty((16, 16))
    alive = numpy.empty(16, dtype=numpy.bool_)
    peak = numpy.empty(16)
    peak_cmd = numpy.empty(16)
    sig = numpy.empty(21)
    i = lo
    while i < hi:
        same = filled
        for r in range(3):
            same = same and ref0[r, i] == start[r] and (
                math.copysign(1.0, ref0[r, i]) == math.copysign(1.0, start[r]))
        if not same:
            for r in range(3):
                start[r] = ref0[r, i]
                sr[r] = ref0[r, i]
            for step in range(n_steps + 1):
                for j in range(1 if step == n_steps else n_stages):
                    if j == 0:
                        for r in range(3):
                            zr[r] = sr[r]
                    else:
                        for r in range(3):
                            accr[r] = 0.0
                        for c in range(nonzero[j, 0]):
                            l = nonzero[j, 1 + c]
                            a = hA[j, l]
                            for r in range(3):
                                accr[r] += a * Kr[l, r]
                        for r in range(3):
                            zr[r] = sr[r] + accr[r]
                    for r in range(3):
                        table[step, j, r] = zr[r]
                    table[step, j, 3] = math.cos(zr[2])
                    table[step, j, 3 + 1] = math.sin(zr[2])
                    (x_r_dot, y_r_dot, phi_r_dot) = reference_rates_math(zr[2], values[step, j, 0],
                        values[step, j, 1])
                    Kr[j, 0] = x_r_dot
                    Kr[j, 1] = y_r_dot
                    Kr[j, 2] = phi_r_dot
                if step == n_steps:
                    break
                for r in range(3):
                    accr[r] = 0.0
                for c in range(nonzero[n_stages, 0]):
                    l = nonzero[n_stages, 1 + c]
                    a = hb[l]
                    for r in range(3):
                        accr[r] += a * Kr[l, r]
                for r in range(3):
                    sr[r] = sr[r] + accr[r]
            filled = True
        # a block: run i and the runs after it that share its reference start, at most 16
        nb = 1
        while nb < 16 and i + nb < hi:
            same = True
            for r in range(3):
                same = same and ref0[r, i + nb] == start[r] and (
                    math.copysign(1.0, ref0[r, i + nb]) == math.copysign(1.0, start[r]))
            if not same:
                break
            nb += 1
        for b in range(nb):
            S[0, b] = robot0[0, i + b]
            S[1, b] = robot0[1, i + b]
            S[2, b] = robot0[2, i + b]
            S[3, b] = robot0[3, i + b]
            S[4, b] = robot0[4, i + b]
            S[5, b] = robot0[5, i + b]
            S[6, b] = robot0[6, i + b]
            PB[0, b] = P[0, i + b]
            PB[1, b] = P[1, i + b]
            PB[2, b] = P[2, i + b]
            PB[3, b] = P[3, i + b]
            PB[4, b] = P[4, i + b]
            PB[5, b] = P[5, i + b]
            PB[6, b] = P[6, i + b]
            PB[7, b] = P[7, i + b]
            PB[8, b] = P[8, i + b]
            PB[9, b] = P[9, i + b]
            PB[10, b] = P[10, i + b]
            PB[11, b] = P[11, i + b]
            PB[12, b] = P[12, i + b]
            PB[13, b] = P[13, i + b]
            PB[14, b] = P[14, i + b]
            PB[15, b] = P[15, i + b]
            PB[16, b] = P[16, i + b]
            PB[17, b] = P[17, i + b]
            PB[18, b] = P[18, i + b]
            PB[19, b] = P[19, i + b]
            PB[20, b] = P[20, i + b]
            PB[21, b] = P[21, i + b]
            PB[22, b] = P[22, i + b]
            PB[23, b] = P[23, i + b]
            PB[24, b] = P[24, i + b]
            PB[25, b] = P[25, i + b]
            QB[0, b] = Q[0, i + b]
            QB[1, b] = Q[1, i + b]
            QB[2, b] = Q[2, i + b]
            QB[3, b] = Q[3, i + b]
            QB[4, b] = Q[4, i + b]
            LIM[b] = limit[i + b]
            alive[b] = True
            peak[b] = 0.0
            peak_cmd[b] = 0.0
        for step in range(n_steps + 1):
            for j in range(1 if step == n_steps else n_stages):
                if j == 0:
                    for b in range(nb):
                        Z[0, b] = S[0, b]
                        Z[1, b] = S[1, b]
                        Z[2, b] = S[2, b]
                        Z[3, b] = S[3, b]
                        Z[4, b] = S[4, b]
                        Z[5, b] = S[5, b]
                        Z[6, b] = S[6, b]
                else:
                    for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
                    for c in range(nonzero[j, 0]):
                        l = nonzero[j, 1 + c]
                        a = hA[j, l]
                        for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
                    for b in range(nb):
                        Z[0, b] = S[0, b] + D[0, b]
                        Z[1, b] = S[1, b] + D[1, b]
                        Z[2, b] = S[2, b] + D[2, b]
                        Z[3, b] = S[3, b] + D[3, b]
                        Z[4, b] = S[4, b] + D[4, b]
                        Z[5, b] = S[5, b] + D[5, b]
                        Z[6, b] = S[6, b] + D[6, b]
                for b in range(nb):
                    CS[0, b] = math.cos(Z[2, b])
                    CS[1, b] = math.sin(Z[2, b])
                x_r = table[step, j, 0]
                y_r = table[step, j, 1]
                phi_r = table[step, j, 2]
                cos_phi_r = table[step, j, 3]
                sin_phi_r = table[step, j, 4]
                v_r = values[step, j, 0]
                omega_r = values[step, j, 1]
                v_r_dot = values[step, j, 2]
                omega_r_dot = values[step, j, 3]
                for b in range(nb):
                    lim = LIM[b]
                    (x_dot, y_dot, phi_dot, theta_R_dot, theta_L_dot, u1, u2, x_e, y_e, phi_e, e4, e5, tau_R_cmd, tau_L_cmd) = kernel_stage_corrected_printed_C_math(Z[0, b], Z[1, b], Z[2, b], CS[0, b], CS[1, b], Z[3, b], Z[4, b], x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot,
                        PB[0, b], PB[1, b], PB[2, b], PB[3, b], PB[4, b], PB[5, b], PB[6, b], PB[7, b], PB[8, b], PB[9, b], PB[10, b], PB[11, b], PB[12, b], PB[13, b], PB[14, b], PB[15, b], PB[16, b], PB[17, b], PB[18, b], PB[19, b], PB[20, b], PB[21, b], PB[22, b], PB[23, b], PB[24, b], PB[25, b])
                    tau_R = min(max(tau_R_cmd, -lim), lim) if tau_R_cmd == tau_R_cmd else tau_R_cmd
                    tau_L = min(max(tau_L_cmd, -lim), lim) if tau_L_cmd == tau_L_cmd else tau_L_cmd
                    (v_dot, omega_dot) = nu_dot_math(Z[3, b], Z[4, b], tau_R, tau_L, QB[0, b], QB[1, b], QB[2, b], QB[3, b], QB[4, b])
                    K[j, 0, b] = x_dot
                    K[j, 1, b] = y_dot
                    K[j, 2, b] = phi_dot
                    K[j, 3, b] = v_dot
                    K[j, 4, b] = omega_dot
                    K[j, 5, b] = theta_R_dot
                    K[j, 6, b] = theta_L_dot
                    OUT[0, b] = x_dot
                    OUT[1, b] = y_dot
                    OUT[2, b] = phi_dot
                    OUT[3, b] = theta_R_dot
                    OUT[4, b] = theta_L_dot
                    OUT[5, b] = u1
                    OUT[6, b] = u2
                    OUT[7, b] = x_e
                    OUT[8, b] = y_e
                    OUT[9, b] = phi_e
                    OUT[10, b] = e4
                    OUT[11, b] = e5
                    OUT[12, b] = tau_R_cmd
                    OUT[13, b] = tau_L_cmd
                    OUT[14, b] = tau_R
                    OUT[15, b] = tau_L
                if j == 0:
                    for b in range(nb):
                        a, e = abs(OUT[14, b]), abs(OUT[15, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak[b] = peak[b] if m != m else max(peak[b], m)
                        a, e = abs(OUT[12, b]), abs(OUT[13, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak_cmd[b] = peak_cmd[b] if m != m else max(peak_cmd[b], m)
                    if step % k == 0 and codes.shape[0]:
                        for b in range(nb):
                            sig[0] = Z[0, b]
                            sig[1] = Z[1, b]
                            sig[2] = Z[2, b]
                            sig[3] = Z[3, b]
                            sig[4] = Z[4, b]
                            sig[5] = Z[5, b]
                            sig[6] = Z[6, b]
                            sig[7] = table[step, 0, 0]
                            sig[8] = table[step, 0, 1]
                            sig[9] = table[step, 0, 2]
                            sig[10] = OUT[5, b]
                            sig[11] = OUT[6, b]
                            sig[12] = OUT[7, b]
                            sig[13] = OUT[8, b]
                            sig[14] = (OUT[9, b] + math.pi) % (2 * math.pi) - math.pi
                            sig[15] = OUT[10, b]
                            sig[16] = OUT[11, b]
                            sig[17] = OUT[12, b]
                            sig[18] = OUT[13, b]
                            sig[19] = OUT[14, b]
                            sig[20] = OUT[15, b]
                            for c in range(codes.shape[0]):
                                rec[c, i + b, step // k] = sig[codes[c]]
            if step == n_steps:
                break
            for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
            for c in range(nonzero[n_stages, 0]):
                l = nonzero[n_stages, 1 + c]
                a = hb[l]
                for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
            reference_ok = True
            if check_ref:
                for r in range(3):
                    if not abs(table[step + 1, 0, r]) <= state_limit:
                        reference_ok = False
            for b in range(nb):
                if alive[b]:
                    n0 = S[0, b] + D[0, b]
                    n1 = S[1, b] + D[1, b]
                    n2 = S[2, b] + D[2, b]
                    n3 = S[3, b] + D[3, b]
                    n4 = S[4, b] + D[4, b]
                    n5 = S[5, b] + D[5, b]
                    n6 = S[6, b] + D[6, b]
                    if reference_ok and abs(n0) <= state_limit and abs(n1) <= state_limit and abs(n2) <= state_limit and abs(n3) <= state_limit and abs(n4) <= state_limit and abs(n5) <= state_limit and abs(n6) <= state_limit:
                        S[0, b] = n0
                        S[1, b] = n1
                        S[2, b] = n2
                        S[3, b] = n3
                        S[4, b] = n4
                        S[5, b] = n5
                        S[6, b] = n6
                    else:
                        alive[b] = False
                        t_diverged[i + b] = step * h + h
        for b in range(nb):
            final[0, i + b] = S[0, b]
            final[1, i + b] = S[1, b]
            final[2, i + b] = S[2, b]
            final[3, i + b] = S[3, b]
            final[4, i + b] = S[4, b]
            final[5, i + b] = S[5, b]
            final[6, i + b] = S[6, b]
            for r in range(3):
                final[7 + r, i + b] = table[n_steps, 0, r]
            peaks[0, i + b] = peak[b]
            peaks[1, i + b] = peak_cmd[b]
        i += nb


def kernel_corrected_printed_A_numba(lo, hi, robot0, ref0, P, Q, values, hA, nonzero, hb, h, k, limit, state_limit,
        check_ref, codes, rec, final, peaks, t_diverged):
    n_steps = values.shape[0] - 1
    n_stages = hb.shape[0]
    table = numpy.empty((n_steps + 1, n_stages, 3 + 2))
    start = numpy.empty(3)
    sr = numpy.empty(3)
    zr = numpy.empty(3)
    accr = numpy.empty(3)
    Kr = numpy.empty((n_stages, 3))
    filled = False
    S = numpy.empty((7, 16))
    Z = numpy.empty((7, 16))
    D = numpy.empty((7, 16))
    K = numpy.empty((n_stages, 7, 16))
    PB = numpy.empty((26, 16))
    QB = numpy.empty((5, 16))
    LIM = numpy.empty(16)
    CS = numpy.empty((2, 16))
    OUT = numpy.empty((16, 16))
    alive = numpy.empty(16, dtype=numpy.bool_)
    peak = numpy.empty(16)
    peak_cmd = numpy.empty(16)
    sig = numpy.empty(21)
    i = lo
    while i < hi:
        same = filled
        for r in range(3):
            same = same and ref0[r, i] == start[r] and (
                math.copysign(1.0, ref0[r, i]) == math.copysign(1.0, start[r]))
        if not same:
            for r in range(3):
                start[r] = ref0[r, i]
                sr[r] = ref0[r, i]
            for step in range(n_steps + 1):
                for j in range(1 if step == n_steps else n_stages):
                    if j == 0:
                        for r in range(3):
                            zr[r] = sr[r]
                    else:
                        for r in range(3):
                            accr[r] = 0.0
                        for c in range(nonzero[j, 0]):
                            l = nonzero[j, 1 + c]
                            a = hA[j, l]
                            for r in range(3):
                                accr[r] += a * Kr[l, r]
                        for r in range(3):
                            zr[r] = sr[r] + accr[r]
                    for r in range(3):
                        table[step, j, r] = zr[r]
                    table[step, j, 3] = math.cos(zr[2])
                    table[step, j, 3 + 1] = math.sin(zr[2])
                    (x_r_dot, y_r_dot, phi_r_dot) = reference_rates_math(zr[2], values[step, j, 0],
                        values[step, j, 1])
                    Kr[j, 0] = x_r_dot
                    Kr[j, 1] = y_r_dot
                    Kr[j, 2] = phi_r_dot
                if step == n_steps:
                    break
                for r in range(3):
                    accr[r] = 0.0
                for c in range(nonzero[n_stages, 0]):
                    l = nonzero[n_stages, 1 + c]
                    a = hb[l]
                    for r in range(3):
                        accr[r] += a * Kr[l, r]
                for r in range(3):
                    sr[r] = sr[r] + accr[r]
            filled = True
        # a block: run i and the runs after it that share its reference start, at most 16
        nb = 1
        while nb < 16 and i + nb < hi:
            same = True
            for r in range(3):
                same = same and ref0[r, i + nb] == start[r] and (
                    math.copysign(1.0, ref0[r, i + nb]) == math.copysign(1.0, start[r]))
            if not same:
                break
            nb += 1
        for b in range(nb):
            S[0, b] = robot0[0, i + b]
            S[1, b] = robot0[1, i + b]
            S[2, b] = robot0[2, i + b]
            S[3, b] = robot0[3, i + b]
            S[4, b] = robot0[4, i + b]
            S[5, b] = robot0[5, i + b]
            S[6, b] = robot0[6, i + b]
            PB[0, b] = P[0, i + b]
            PB[1, b] = P[1, i + b]
            PB[2, b] = P[2, i + b]
            PB[3, b] = P[3, i + b]
            PB[4, b] = P[4, i + b]
            PB[5, b] = P[5, i + b]
            PB[6, b] = P[6, i + b]
            PB[7, b] = P[7, i + b]
            PB[8, b] = P[8, i + b]
            PB[9, b] = P[9, i + b]
            PB[10, b] = P[10, i + b]
            PB[11, b] = P[11, i + b]
            PB[12, b] = P[12, i + b]
            PB[13, b] = P[13, i + b]
            PB[14, b] = P[14, i + b]
            PB[15, b] = P[15, i + b]
            PB[16, b] = P[16, i + b]
            PB[17, b] = P[17, i + b]
            PB[18, b] = P[18, i + b]
            PB[19, b] = P[19, i + b]
            PB[20, b] = P[20, i + b]
            PB[21, b] = P[21, i + b]
            PB[22, b] = P[22, i + b]
            PB[23, b] = P[23, i + b]
            PB[24, b] = P[24, i + b]
            PB[25, b] = P[25, i + b]
            QB[0, b] = Q[0, i + b]
            QB[1, b] = Q[1, i + b]
            QB[2, b] = Q[2, i + b]
            QB[3, b] = Q[3, i + b]
            QB[4, b] = Q[4, i + b]
            LIM[b] = limit[i + b]
            alive[b] = True
            peak[b] = 0.0
            peak_cmd[b] = 0.0
        for step in range(n_steps + 1):
            for j in range(1 if step == n_steps else n_stages):
                if j == 0:
                    for b in range(nb):
                        Z[0, b] = S[0, b]
                        Z[1, b] = S[1, b]
                        Z[2, b] = S[2, b]
                        Z[3, b] = S[3, b]
                        Z[4, b] = S[4, b]
                        Z[5, b] = S[5, b]
                        Z[6, b] = S[6, b]
                else:
                    for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
                    for c in range(nonzero[j, 0]):
                        l = nonzero[j, 1 + c]
                        a = hA[j, l]
                        for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
                    for b in range(nb):
                        Z[0, b] = S[0, b] + D[0, b]
                        Z[1, b] = S[1, b] + D[1, b]
                        Z[2, b] = S[2, b] + D[2, b]
                        Z[3, b] = S[3, b] + D[3, b]
                        Z[4, b] = S[4, b] + D[4, b]
                        Z[5, b] = S[5, b] + D[5, b]
                        Z[6, b] = S[6, b] + D[6, b]
                for b in range(nb):
                    CS[0, b] = math.cos(Z[2, b])
                    CS[1, b] = math.sin(Z[2, b])
                x_r = table[step, j, 0]
                y_r = table[step, j, 1]
                phi_r = table[step, j, 2]
                cos_phi_r = table[step, j, 3]
                sin_phi_r = table[step, j, 4]
                v_r = values[step, j, 0]
                omega_r = values[step, j, 1]
                v_r_dot = values[step, j, 2]
                omega_r_dot = values[step, j, 3]
                for b in range(nb):
                    lim = LIM[b]
                    (x_dot, y_dot, phi_dot, theta_R_dot, theta_L_dot, u1, u2, x_e, y_e, phi_e, e4, e5, tau_R_cmd, tau_L_cmd) = kernel_stage_corrected_printed_A_math(Z[0, b], Z[1, b], Z[2, b], CS[0, b], CS[1, b], Z[3, b], Z[4, b], x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot,
                        PB[0, b], PB[1, b], PB[2, b], PB[3, b], PB[4, b], PB[5, b], PB[6, b], PB[7, b], PB[8, b], PB[9, b], PB[10, b], PB[11, b], PB[12, b], PB[13, b], PB[14, b], PB[15, b], PB[16, b], PB[17, b], PB[18, b], PB[19, b], PB[20, b], PB[21, b], PB[22, b], PB[23, b], PB[24, b], PB[25, b])
                    tau_R = min(max(tau_R_cmd, -lim), lim) if tau_R_cmd == tau_R_cmd else tau_R_cmd
                    tau_L = min(max(tau_L_cmd, -lim), lim) if tau_L_cmd == tau_L_cmd else tau_L_cmd
                    (v_dot, omega_dot) = nu_dot_math(Z[3, b], Z[4, b], tau_R, tau_L, QB[0, b], QB[1, b], QB[2, b], QB[3, b], QB[4, b])
                    K[j, 0, b] = x_dot
                    K[j, 1, b] = y_dot
                    K[j, 2, b] = phi_dot
                    K[j, 3, b] = v_dot
                    K[j, 4, b] = omega_dot
                    K[j, 5, b] = theta_R_dot
                    K[j, 6, b] = theta_L_dot
                    OUT[0, b] = x_dot
                    OUT[1, b] = y_dot
                    OUT[2, b] = phi_dot
                    OUT[3, b] = theta_R_dot
                    OUT[4, b] = theta_L_dot
                    OUT[5, b] = u1
                    OUT[6, b] = u2
                    OUT[7, b] = x_e
                    OUT[8, b] = y_e
                    OUT[9, b] = phi_e
                    OUT[10, b] = e4
                    OUT[11, b] = e5
                    OUT[12, b] = tau_R_cmd
                    OUT[13, b] = tau_L_cmd
                    OUT[14, b] = tau_R
                    OUT[15, b] = tau_L
                if j == 0:
                    for b in range(nb):
                        a, e = abs(OUT[14, b]), abs(OUT[15, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak[b] = peak[b] if m != m else max(peak[b], m)
                        a, e = abs(OUT[12, b]), abs(OUT[13, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak_cmd[b] = peak_cmd[b] if m != m else max(peak_cmd[b], m)
                    if step % k == 0 and codes.shape[0]:
                        for b in range(nb):
                            sig[0] = Z[0, b]
                            sig[1] = Z[1, b]
                            sig[2] = Z[2, b]
                            sig[3] = Z[3, b]
                            sig[4] = Z[4, b]
                            sig[5] = Z[5, b]
                            sig[6] = Z[6, b]
                            sig[7] = table[step, 0, 0]
                            sig[8] = table[step, 0, 1]
                            sig[9] = table[step, 0, 2]
                            sig[10] = OUT[5, b]
                            sig[11] = OUT[6, b]
                            sig[12] = OUT[7, b]
                            sig[13] = OUT[8, b]
                            sig[14] = (OUT[9, b] + math.pi) % (2 * math.pi) - math.pi
                            sig[15] = OUT[10, b]
                            sig[16] = OUT[11, b]
                            sig[17] = OUT[12, b]
                            sig[18] = OUT[13, b]
                            sig[19] = OUT[14, b]
                            sig[20] = OUT[15, b]
                            for c in range(codes.shape[0]):
                                rec[c, i + b, step // k] = sig[codes[c]]
            if step == n_steps:
                break
            for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
            for c in range(nonzero[n_stages, 0]):
                l = nonzero[n_stages, 1 + c]
                a = hb[l]
                for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
            reference_ok = True
            if check_ref:
                for r in range(3):
                    if not abs(table[step + 1, 0, r]) <= state_limit:
                        reference_ok = False
            for b in range(nb):
                if alive[b]:
                    n0 = S[0, b] + D[0, b]
                    n1 = S[1, b] + D[1, b]
                    n2 = S[2, b] + D[2, b]
                    n3 = S[3, b] + D[3, b]
                    n4 = S[4, b] + D[4, b]
                    n5 = S[5, b] + D[5, b]
                    n6 = S[6, b] + D[6, b]
                    if reference_ok and abs(n0) <= state_limit and abs(n1) <= state_limit and abs(n2) <= state_limit and abs(n3) <= state_limit and abs(n4) <= state_limit and abs(n5) <= state_limit and abs(n6) <= state_limit:
                        S[0, b] = n0
                        S[1, b] = n1
                        S[2, b] = n2
                        S[3, b] = n3
                        S[4, b] = n4
                        S[5, b] = n5
                        S[6, b] = n6
                    else:
                        alive[b] = False
                        t_diverged[i + b] = step * h + h
        for b in range(nb):
            final[0, i + b] = S[0, b]
            final[1, i + b] = S[1, b]
            final[2, i + b] = S[2, b]
            final[3, i + b] = S[3, b]
            final[4, i + b] = S[4, b]
            final[5, i + b] = S[5, b]
            final[6, i + b] = S[6, b]
            for r in range(3):
                final[7 + r, i + b] = table[n_steps, 0, r]
            peaks[0, i + b] = peak[b]
            peaks[1, i + b] = peak_cmd[b]
        i += nb


def kernel_printed_corrected_C_numba(lo, hi, robot0, ref0, P, Q, values, hA, nonzero, hb, h, k, limit, state_limit,
        check_ref, codes, rec, final, peaks, t_diverged):
    n_steps = values.shape[0] - 1
    n_stages = hb.shape[0]
    table = numpy.empty((n_steps + 1, n_stages, 3 + 2))
    start = numpy.empty(3)
    sr = numpy.empty(3)
    zr = numpy.empty(3)
    accr = numpy.empty(3)
    Kr = numpy.empty((n_stages, 3))
    filled = False
    S = numpy.empty((7, 16))
    Z = numpy.empty((7, 16))
    D = numpy.empty((7, 16))
    K = numpy.empty((n_stages, 7, 16))
    PB = numpy.empty((26, 16))
    QB = numpy.empty((5, 16))
    LIM = numpy.empty(16)
    CS = numpy.empty((2, 16))
    OUT = numpy.empty((16, 16))
    alive = numpy.empty(16, dtype=numpy.bool_)
    peak = numpy.empty(16)
    peak_cmd = numpy.empty(16)
    sig = numpy.empty(21)
    i = lo
    while i < hi:
        same = filled
        for r in range(3):
            same = same and ref0[r, i] == start[r] and (
                math.copysign(1.0, ref0[r, i]) == math.copysign(1.0, start[r]))
        if not same:
            for r in range(3):
                start[r] = ref0[r, i]
                sr[r] = ref0[r, i]
            for step in range(n_steps + 1):
                for j in range(1 if step == n_steps else n_stages):
                    if j == 0:
                        for r in range(3):
                            zr[r] = sr[r]
                    else:
                        for r in range(3):
                            accr[r] = 0.0
                        for c in range(nonzero[j, 0]):
                            l = nonzero[j, 1 + c]
                            a = hA[j, l]
                            for r in range(3):
                                accr[r] += a * Kr[l, r]
                        for r in range(3):
                            zr[r] = sr[r] + accr[r]
                    for r in range(3):
                        table[step, j, r] = zr[r]
                    table[step, j, 3] = math.cos(zr[2])
                    table[step, j, 3 + 1] = math.sin(zr[2])
                    (x_r_dot, y_r_dot, phi_r_dot) = reference_rates_math(zr[2], values[step, j, 0],
                        values[step, j, 1])
                    Kr[j, 0] = x_r_dot
                    Kr[j, 1] = y_r_dot
                    Kr[j, 2] = phi_r_dot
                if step == n_steps:
                    break
                for r in range(3):
                    accr[r] = 0.0
                for c in range(nonzero[n_stages, 0]):
                    l = nonzero[n_stages, 1 + c]
                    a = hb[l]
                    for r in range(3):
                        accr[r] += a * Kr[l, r]
                for r in range(3):
                    sr[r] = sr[r] + accr[r]
            filled = True
        # a block: run i and the runs after it that share its reference start, at most 16
        nb = 1
        while nb < 16 and i + nb < hi:
            same = True
            for r in range(3):
                same = same and ref0[r, i + nb] == start[r] and (
                    math.copysign(1.0, ref0[r, i + nb]) == math.copysign(1.0, start[r]))
            if not same:
                break
            nb += 1
        for b in range(nb):
            S[0, b] = robot0[0, i + b]
            S[1, b] = robot0[1, i + b]
            S[2, b] = robot0[2, i + b]
            S[3, b] = robot0[3, i + b]
            S[4, b] = robot0[4, i + b]
            S[5, b] = robot0[5, i + b]
            S[6, b] = robot0[6, i + b]
            PB[0, b] = P[0, i + b]
            PB[1, b] = P[1, i + b]
            PB[2, b] = P[2, i + b]
            PB[3, b] = P[3, i + b]
            PB[4, b] = P[4, i + b]
            PB[5, b] = P[5, i + b]
            PB[6, b] = P[6, i + b]
            PB[7, b] = P[7, i + b]
            PB[8, b] = P[8, i + b]
            PB[9, b] = P[9, i + b]
            PB[10, b] = P[10, i + b]
            PB[11, b] = P[11, i + b]
            PB[12, b] = P[12, i + b]
            PB[13, b] = P[13, i + b]
            PB[14, b] = P[14, i + b]
            PB[15, b] = P[15, i + b]
            PB[16, b] = P[16, i + b]
            PB[17, b] = P[17, i + b]
            PB[18, b] = P[18, i + b]
            PB[19, b] = P[19, i + b]
            PB[20, b] = P[20, i + b]
            PB[21, b] = P[21, i + b]
            PB[22, b] = P[22, i + b]
            PB[23, b] = P[23, i + b]
            PB[24, b] = P[24, i + b]
            PB[25, b] = P[25, i + b]
            QB[0, b] = Q[0, i + b]
            QB[1, b] = Q[1, i + b]
            QB[2, b] = Q[2, i + b]
            QB[3, b] = Q[3, i + b]
            QB[4, b] = Q[4, i + b]
            LIM[b] = limit[i + b]
            alive[b] = True
            peak[b] = 0.0
            peak_cmd[b] = 0.0
        for step in range(n_steps + 1):
            for j in range(1 if step == n_steps else n_stages):
                if j == 0:
                    for b in range(nb):
                        Z[0, b] = S[0, b]
                        Z[1, b] = S[1, b]
                        Z[2, b] = S[2, b]
                        Z[3, b] = S[3, b]
                        Z[4, b] = S[4, b]
                        Z[5, b] = S[5, b]
                        Z[6, b] = S[6, b]
                else:
                    for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
                    for c in range(nonzero[j, 0]):
                        l = nonzero[j, 1 + c]
                        a = hA[j, l]
                        for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
                    for b in range(nb):
                        Z[0, b] = S[0, b] + D[0, b]
                        Z[1, b] = S[1, b] + D[1, b]
                        Z[2, b] = S[2, b] + D[2, b]
                        Z[3, b] = S[3, b] + D[3, b]
                        Z[4, b] = S[4, b] + D[4, b]
                        Z[5, b] = S[5, b] + D[5, b]
                        Z[6, b] = S[6, b] + D[6, b]
                for b in range(nb):
                    CS[0, b] = math.cos(Z[2, b])
                    CS[1, b] = math.sin(Z[2, b])
                x_r = table[step, j, 0]
                y_r = table[step, j, 1]
                phi_r = table[step, j, 2]
                cos_phi_r = table[step, j, 3]
                sin_phi_r = table[step, j, 4]
                v_r = values[step, j, 0]
                omega_r = values[step, j, 1]
                v_r_dot = values[step, j, 2]
                omega_r_dot = values[step, j, 3]
                for b in range(nb):
                    lim = LIM[b]
                    (x_dot, y_dot, phi_dot, theta_R_dot, theta_L_dot, u1, u2, x_e, y_e, phi_e, e4, e5, tau_R_cmd, tau_L_cmd) = kernel_stage_printed_corrected_C_math(Z[0, b], Z[1, b], Z[2, b], CS[0, b], CS[1, b], Z[3, b], Z[4, b], x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot,
                        PB[0, b], PB[1, b], PB[2, b], PB[3, b], PB[4, b], PB[5, b], PB[6, b], PB[7, b], PB[8, b], PB[9, b], PB[10, b], PB[11, b], PB[12, b], PB[13, b], PB[14, b], PB[15, b], PB[16, b], PB[17, b], PB[18, b], PB[19, b], PB[20, b], PB[21, b], PB[22, b], PB[23, b], PB[24, b], PB[25, b])
                    tau_R = min(max(tau_R_cmd, -lim), lim) if tau_R_cmd == tau_R_cmd else tau_R_cmd
                    tau_L = min(max(tau_L_cmd, -lim), lim) if tau_L_cmd == tau_L_cmd else tau_L_cmd
                    (v_dot, omega_dot) = nu_dot_math(Z[3, b], Z[4, b], tau_R, tau_L, QB[0, b], QB[1, b], QB[2, b], QB[3, b], QB[4, b])
                    K[j, 0, b] = x_dot
                    K[j, 1, b] = y_dot
                    K[j, 2, b] = phi_dot
                    K[j, 3, b] = v_dot
                    K[j, 4, b] = omega_dot
                    K[j, 5, b] = theta_R_dot
                    K[j, 6, b] = theta_L_dot
                    OUT[0, b] = x_dot
                    OUT[1, b] = y_dot
                    OUT[2, b] = phi_dot
                    OUT[3, b] = theta_R_dot
                    OUT[4, b] = theta_L_dot
                    OUT[5, b] = u1
                    OUT[6, b] = u2
                    OUT[7, b] = x_e
                    OUT[8, b] = y_e
                    OUT[9, b] = phi_e
                    OUT[10, b] = e4
                    OUT[11, b] = e5
                    OUT[12, b] = tau_R_cmd
                    OUT[13, b] = tau_L_cmd
                    OUT[14, b] = tau_R
                    OUT[15, b] = tau_L
                if j == 0:
                    for b in range(nb):
                        a, e = abs(OUT[14, b]), abs(OUT[15, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak[b] = peak[b] if m != m else max(peak[b], m)
                        a, e = abs(OUT[12, b]), abs(OUT[13, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak_cmd[b] = peak_cmd[b] if m != m else max(peak_cmd[b], m)
                    if step % k == 0 and codes.shape[0]:
                        for b in range(nb):
                            sig[0] = Z[0, b]
                            sig[1] = Z[1, b]
                            sig[2] = Z[2, b]
                            sig[3] = Z[3, b]
                            sig[4] = Z[4, b]
                            sig[5] = Z[5, b]
                            sig[6] = Z[6, b]
                            sig[7] = table[step, 0, 0]
                            sig[8] = table[step, 0, 1]
                            sig[9] = table[step, 0, 2]
                            sig[10] = OUT[5, b]
                            sig[11] = OUT[6, b]
                            sig[12] = OUT[7, b]
                            sig[13] = OUT[8, b]
                            sig[14] = (OUT[9, b] + math.pi) % (2 * math.pi) - math.pi
                            sig[15] = OUT[10, b]
                            sig[16] = OUT[11, b]
                            sig[17] = OUT[12, b]
                            sig[18] = OUT[13, b]
                            sig[19] = OUT[14, b]
                            sig[20] = OUT[15, b]
                            for c in range(codes.shape[0]):
                                rec[c, i + b, step // k] = sig[codes[c]]
            if step == n_steps:
                break
            for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
            for c in range(nonzero[n_stages, 0]):
                l = nonzero[n_stages, 1 + c]
                a = hb[l]
                for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
            reference_ok = True
            if check_ref:
                for r in range(3):
                    if not abs(table[step + 1, 0, r]) <= state_limit:
                        reference_ok = False
            for b in range(nb):
                if alive[b]:
                    n0 = S[0, b] + D[0, b]
                    n1 = S[1, b] + D[1, b]
                    n2 = S[2, b] + D[2, b]
                    n3 = S[3, b] + D[3, b]
                    n4 = S[4, b] + D[4, b]
                    n5 = S[5, b] + D[5, b]
                    n6 = S[6, b] + D[6, b]
                    if reference_ok and abs(n0) <= state_limit and abs(n1) <= state_limit and abs(n2) <= state_limit and abs(n3) <= state_limit and abs(n4) <= state_limit and abs(n5) <= state_limit and abs(n6) <= state_limit:
                        S[0, b] = n0
                        S[1, b] = n1
                        S[2, b] = n2
                        S[3, b] = n3
                        S[4, b] = n4
                        S[5, b] = n5
                        S[6, b] = n6
                    else:
                        alive[b] = False
                        t_diverged[i + b] = step * h + h
        for b in range(nb):
            final[0, i + b] = S[0, b]
            final[1, i + b] = S[1, b]
            final[2, i + b] = S[2, b]
            final[3, i + b] = S[3, b]
            final[4, i + b] = S[4, b]
            final[5, i + b] = S[5, b]
            final[6, i + b] = S[6, b]
            for r in range(3):
                final[7 + r, i + b] = table[n_steps, 0, r]
            peaks[0, i + b] = peak[b]
            peaks[1, i + b] = peak_cmd[b]
        i += nb


def kernel_printed_corrected_A_numba(lo, hi, robot0, ref0, P, Q, values, hA, nonzero, hb, h, k, limit, state_limit,
        check_ref, codes, rec, final, peaks, t_diverged):
    n_steps = values.shape[0] - 1
    n_stages = hb.shape[0]
    table = numpy.empty((n_steps + 1, n_stages, 3 + 2))
    start = numpy.empty(3)
    sr = numpy.empty(3)
    zr = numpy.empty(3)
    accr = numpy.empty(3)
    Kr = numpy.empty((n_stages, 3))
    filled = False
    S = numpy.empty((7, 16))
    Z = numpy.empty((7, 16))
    D = numpy.empty((7, 16))
    K = numpy.empty((n_stages, 7, 16))
    PB = numpy.empty((26, 16))
    QB = numpy.empty((5, 16))
    LIM = numpy.empty(16)
    CS = numpy.empty((2, 16))
    OUT = numpy.empty((16, 16))
    alive = numpy.empty(16, dtype=numpy.bool_)
    peak = numpy.empty(16)
    peak_cmd = numpy.empty(16)
    sig = numpy.empty(21)
    i = lo
    while i < hi:
        same = filled
        for r in range(3):
            same = same and ref0[r, i] == start[r] and (
                math.copysign(1.0, ref0[r, i]) == math.copysign(1.0, start[r]))
        if not same:
            for r in range(3):
                start[r] = ref0[r, i]
                sr[r] = ref0[r, i]
            for step in range(n_steps + 1):
                for j in range(1 if step == n_steps else n_stages):
                    if j == 0:
                        for r in range(3):
                            zr[r] = sr[r]
                    else:
                        for r in range(3):
                            accr[r] = 0.0
                        for c in range(nonzero[j, 0]):
                            l = nonzero[j, 1 + c]
                            a = hA[j, l]
                            for r in range(3):
                                accr[r] += a * Kr[l, r]
                        for r in range(3):
                            zr[r] = sr[r] + accr[r]
                    for r in range(3):
                        table[step, j, r] = zr[r]
                    table[step, j, 3] = math.cos(zr[2])
                    table[step, j, 3 + 1] = math.sin(zr[2])
                    (x_r_dot, y_r_dot, phi_r_dot) = reference_rates_math(zr[2], values[step, j, 0],
                        values[step, j, 1])
                    Kr[j, 0] = x_r_dot
                    Kr[j, 1] = y_r_dot
                    Kr[j, 2] = phi_r_dot
                if step == n_steps:
                    break
                for r in range(3):
                    accr[r] = 0.0
                for c in range(nonzero[n_stages, 0]):
                    l = nonzero[n_stages, 1 + c]
                    a = hb[l]
                    for r in range(3):
                        accr[r] += a * Kr[l, r]
                for r in range(3):
                    sr[r] = sr[r] + accr[r]
            filled = True
        # a block: run i and the runs after it that share its reference start, at most 16
        nb = 1
        while nb < 16 and i + nb < hi:
            same = True
            for r in range(3):
                same = same and ref0[r, i + nb] == start[r] and (
                    math.copysign(1.0, ref0[r, i + nb]) == math.copysign(1.0, start[r]))
            if not same:
                break
            nb += 1
        for b in range(nb):
            S[0, b] = robot0[0, i + b]
            S[1, b] = robot0[1, i + b]
            S[2, b] = robot0[2, i + b]
            S[3, b] = robot0[3, i + b]
            S[4, b] = robot0[4, i + b]
            S[5, b] = robot0[5, i + b]
            S[6, b] = robot0[6, i + b]
            PB[0, b] = P[0, i + b]
            PB[1, b] = P[1, i + b]
            PB[2, b] = P[2, i + b]
            PB[3, b] = P[3, i + b]
            PB[4, b] = P[4, i + b]
            PB[5, b] = P[5, i + b]
            PB[6, b] = P[6, i + b]
            PB[7, b] = P[7, i + b]
            PB[8, b] = P[8, i + b]
            PB[9, b] = P[9, i + b]
            PB[10, b] = P[10, i + b]
            PB[11, b] = P[11, i + b]
            PB[12, b] = P[12, i + b]
            PB[13, b] = P[13, i + b]
            PB[14, b] = P[14, i + b]
            PB[15, b] = P[15, i + b]
            PB[16, b] = P[16, i + b]
            PB[17, b] = P[17, i + b]
            PB[18, b] = P[18, i + b]
            PB[19, b] = P[19, i + b]
            PB[20, b] = P[20, i + b]
            PB[21, b] = P[21, i + b]
            PB[22, b] = P[22, i + b]
            PB[23, b] = P[23, i + b]
            PB[24, b] = P[24, i + b]
            PB[25, b] = P[25, i + b]
            QB[0, b] = Q[0, i + b]
            QB[1, b] = Q[1, i + b]
            QB[2, b] = Q[2, i + b]
            QB[3, b] = Q[3, i + b]
            QB[4, b] = Q[4, i + b]
            LIM[b] = limit[i + b]
            alive[b] = True
            peak[b] = 0.0
            peak_cmd[b] = 0.0
        for step in range(n_steps + 1):
            for j in range(1 if step == n_steps else n_stages):
                if j == 0:
                    for b in range(nb):
                        Z[0, b] = S[0, b]
                        Z[1, b] = S[1, b]
                        Z[2, b] = S[2, b]
                        Z[3, b] = S[3, b]
                        Z[4, b] = S[4, b]
                        Z[5, b] = S[5, b]
                        Z[6, b] = S[6, b]
                else:
                    for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
                    for c in range(nonzero[j, 0]):
                        l = nonzero[j, 1 + c]
                        a = hA[j, l]
                        for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
                    for b in range(nb):
                        Z[0, b] = S[0, b] + D[0, b]
                        Z[1, b] = S[1, b] + D[1, b]
                        Z[2, b] = S[2, b] + D[2, b]
                        Z[3, b] = S[3, b] + D[3, b]
                        Z[4, b] = S[4, b] + D[4, b]
                        Z[5, b] = S[5, b] + D[5, b]
                        Z[6, b] = S[6, b] + D[6, b]
                for b in range(nb):
                    CS[0, b] = math.cos(Z[2, b])
                    CS[1, b] = math.sin(Z[2, b])
                x_r = table[step, j, 0]
                y_r = table[step, j, 1]
                phi_r = table[step, j, 2]
                cos_phi_r = table[step, j, 3]
                sin_phi_r = table[step, j, 4]
                v_r = values[step, j, 0]
                omega_r = values[step, j, 1]
                v_r_dot = values[step, j, 2]
                omega_r_dot = values[step, j, 3]
                for b in range(nb):
                    lim = LIM[b]
                    (x_dot, y_dot, phi_dot, theta_R_dot, theta_L_dot, u1, u2, x_e, y_e, phi_e, e4, e5, tau_R_cmd, tau_L_cmd) = kernel_stage_printed_corrected_A_math(Z[0, b], Z[1, b], Z[2, b], CS[0, b], CS[1, b], Z[3, b], Z[4, b], x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot,
                        PB[0, b], PB[1, b], PB[2, b], PB[3, b], PB[4, b], PB[5, b], PB[6, b], PB[7, b], PB[8, b], PB[9, b], PB[10, b], PB[11, b], PB[12, b], PB[13, b], PB[14, b], PB[15, b], PB[16, b], PB[17, b], PB[18, b], PB[19, b], PB[20, b], PB[21, b], PB[22, b], PB[23, b], PB[24, b], PB[25, b])
                    tau_R = min(max(tau_R_cmd, -lim), lim) if tau_R_cmd == tau_R_cmd else tau_R_cmd
                    tau_L = min(max(tau_L_cmd, -lim), lim) if tau_L_cmd == tau_L_cmd else tau_L_cmd
                    (v_dot, omega_dot) = nu_dot_math(Z[3, b], Z[4, b], tau_R, tau_L, QB[0, b], QB[1, b], QB[2, b], QB[3, b], QB[4, b])
                    K[j, 0, b] = x_dot
                    K[j, 1, b] = y_dot
                    K[j, 2, b] = phi_dot
                    K[j, 3, b] = v_dot
                    K[j, 4, b] = omega_dot
                    K[j, 5, b] = theta_R_dot
                    K[j, 6, b] = theta_L_dot
                    OUT[0, b] = x_dot
                    OUT[1, b] = y_dot
                    OUT[2, b] = phi_dot
                    OUT[3, b] = theta_R_dot
                    OUT[4, b] = theta_L_dot
                    OUT[5, b] = u1
                    OUT[6, b] = u2
                    OUT[7, b] = x_e
                    OUT[8, b] = y_e
                    OUT[9, b] = phi_e
                    OUT[10, b] = e4
                    OUT[11, b] = e5
                    OUT[12, b] = tau_R_cmd
                    OUT[13, b] = tau_L_cmd
                    OUT[14, b] = tau_R
                    OUT[15, b] = tau_L
                if j == 0:
                    for b in range(nb):
                        a, e = abs(OUT[14, b]), abs(OUT[15, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak[b] = peak[b] if m != m else max(peak[b], m)
                        a, e = abs(OUT[12, b]), abs(OUT[13, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak_cmd[b] = peak_cmd[b] if m != m else max(peak_cmd[b], m)
                    if step % k == 0 and codes.shape[0]:
                        for b in range(nb):
                            sig[0] = Z[0, b]
                            sig[1] = Z[1, b]
                            sig[2] = Z[2, b]
                            sig[3] = Z[3, b]
                            sig[4] = Z[4, b]
                            sig[5] = Z[5, b]
                            sig[6] = Z[6, b]
                            sig[7] = table[step, 0, 0]
                            sig[8] = table[step, 0, 1]
                            sig[9] = table[step, 0, 2]
                            sig[10] = OUT[5, b]
                            sig[11] = OUT[6, b]
                            sig[12] = OUT[7, b]
                            sig[13] = OUT[8, b]
                            sig[14] = (OUT[9, b] + math.pi) % (2 * math.pi) - math.pi
                            sig[15] = OUT[10, b]
                            sig[16] = OUT[11, b]
                            sig[17] = OUT[12, b]
                            sig[18] = OUT[13, b]
                            sig[19] = OUT[14, b]
                            sig[20] = OUT[15, b]
                            for c in range(codes.shape[0]):
                                rec[c, i + b, step // k] = sig[codes[c]]
            if step == n_steps:
                break
            for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
            for c in range(nonzero[n_stages, 0]):
                l = nonzero[n_stages, 1 + c]
                a = hb[l]
                for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
            reference_ok = True
            if check_ref:
                for r in range(3):
                    if not abs(table[step + 1, 0, r]) <= state_limit:
                        reference_ok = False
            for b in range(nb):
                if alive[b]:
                    n0 = S[0, b] + D[0, b]
                    n1 = S[1, b] + D[1, b]
                    n2 = S[2, b] + D[2, b]
                    n3 = S[3, b] + D[3, b]
                    n4 = S[4, b] + D[4, b]
                    n5 = S[5, b] + D[5, b]
                    n6 = S[6, b] + D[6, b]
                    if reference_ok and abs(n0) <= state_limit and abs(n1) <= state_limit and abs(n2) <= state_limit and abs(n3) <= state_limit and abs(n4) <= state_limit and abs(n5) <= state_limit and abs(n6) <= state_limit:
                        S[0, b] = n0
                        S[1, b] = n1
                        S[2, b] = n2
                        S[3, b] = n3
                        S[4, b] = n4
                        S[5, b] = n5
                        S[6, b] = n6
                    else:
                        alive[b] = False
                        t_diverged[i + b] = step * h + h
        for b in range(nb):
            final[0, i + b] = S[0, b]
            final[1, i + b] = S[1, b]
            final[2, i + b] = S[2, b]
            final[3, i + b] = S[3, b]
            final[4, i + b] = S[4, b]
            final[5, i + b] = S[5, b]
            final[6, i + b] = S[6, b]
            for r in range(3):
                final[7 + r, i + b] = table[n_steps, 0, r]
            peaks[0, i + b] = peak[b]
            peaks[1, i + b] = peak_cmd[b]
        i += nb


def kernel_printed_printed_C_numba(lo, hi, robot0, ref0, P, Q, values, hA, nonzero, hb, h, k, limit, state_limit,
        check_ref, codes, rec, final, peaks, t_diverged):
    n_steps = values.shape[0] - 1
    n_stages = hb.shape[0]
    table = numpy.empty((n_steps + 1, n_stages, 3 + 2))
    start = numpy.empty(3)
    sr = numpy.empty(3)
    zr = numpy.empty(3)
    accr = numpy.empty(3)
    Kr = numpy.empty((n_stages, 3))
    filled = False
    S = numpy.empty((7, 16))
    Z = numpy.empty((7, 16))
    D = numpy.empty((7, 16))
    K = numpy.empty((n_stages, 7, 16))
    PB = numpy.empty((26, 16))
    QB = numpy.empty((5, 16))
    LIM = numpy.empty(16)
    CS = numpy.empty((2, 16))
    OUT = numpy.empty((16, 16))
    alive = numpy.empty(16, dtype=numpy.bool_)
    peak = numpy.empty(16)
    peak_cmd = numpy.empty(16)
    sig = numpy.empty(21)
    i = lo
    while i < hi:
        same = filled
        for r in range(3):
            same = same and ref0[r, i] == start[r] and (
                math.copysign(1.0, ref0[r, i]) == math.copysign(1.0, start[r]))
        if not same:
            for r in range(3):
                start[r] = ref0[r, i]
                sr[r] = ref0[r, i]
            for step in range(n_steps + 1):
                for j in range(1 if step == n_steps else n_stages):
                    if j == 0:
                        for r in range(3):
                            zr[r] = sr[r]
                    else:
                        for r in range(3):
                            accr[r] = 0.0
                        for c in range(nonzero[j, 0]):
                            l = nonzero[j, 1 + c]
                            a = hA[j, l]
                            for r in range(3):
                                accr[r] += a * Kr[l, r]
                        for r in range(3):
                            zr[r] = sr[r] + accr[r]
                    for r in range(3):
                        table[step, j, r] = zr[r]
                    table[step, j, 3] = math.cos(zr[2])
                    table[step, j, 3 + 1] = math.sin(zr[2])
                    (x_r_dot, y_r_dot, phi_r_dot) = reference_rates_math(zr[2], values[step, j, 0],
                        values[step, j, 1])
                    Kr[j, 0] = x_r_dot
                    Kr[j, 1] = y_r_dot
                    Kr[j, 2] = phi_r_dot
                if step == n_steps:
                    break
                for r in range(3):
                    accr[r] = 0.0
                for c in range(nonzero[n_stages, 0]):
                    l = nonzero[n_stages, 1 + c]
                    a = hb[l]
                    for r in range(3):
                        accr[r] += a * Kr[l, r]
                for r in range(3):
                    sr[r] = sr[r] + accr[r]
            filled = True
        # a block: run i and the runs after it that share its reference start, at most 16
        nb = 1
        while nb < 16 and i + nb < hi:
            same = True
            for r in range(3):
                same = same and ref0[r, i + nb] == start[r] and (
                    math.copysign(1.0, ref0[r, i + nb]) == math.copysign(1.0, start[r]))
            if not same:
                break
            nb += 1
        for b in range(nb):
            S[0, b] = robot0[0, i + b]
            S[1, b] = robot0[1, i + b]
            S[2, b] = robot0[2, i + b]
            S[3, b] = robot0[3, i + b]
            S[4, b] = robot0[4, i + b]
            S[5, b] = robot0[5, i + b]
            S[6, b] = robot0[6, i + b]
            PB[0, b] = P[0, i + b]
            PB[1, b] = P[1, i + b]
            PB[2, b] = P[2, i + b]
            PB[3, b] = P[3, i + b]
            PB[4, b] = P[4, i + b]
            PB[5, b] = P[5, i + b]
            PB[6, b] = P[6, i + b]
            PB[7, b] = P[7, i + b]
            PB[8, b] = P[8, i + b]
            PB[9, b] = P[9, i + b]
            PB[10, b] = P[10, i + b]
            PB[11, b] = P[11, i + b]
            PB[12, b] = P[12, i + b]
            PB[13, b] = P[13, i + b]
            PB[14, b] = P[14, i + b]
            PB[15, b] = P[15, i + b]
            PB[16, b] = P[16, i + b]
            PB[17, b] = P[17, i + b]
            PB[18, b] = P[18, i + b]
            PB[19, b] = P[19, i + b]
            PB[20, b] = P[20, i + b]
            PB[21, b] = P[21, i + b]
            PB[22, b] = P[22, i + b]
            PB[23, b] = P[23, i + b]
            PB[24, b] = P[24, i + b]
            PB[25, b] = P[25, i + b]
            QB[0, b] = Q[0, i + b]
            QB[1, b] = Q[1, i + b]
            QB[2, b] = Q[2, i + b]
            QB[3, b] = Q[3, i + b]
            QB[4, b] = Q[4, i + b]
            LIM[b] = limit[i + b]
            alive[b] = True
            peak[b] = 0.0
            peak_cmd[b] = 0.0
        for step in range(n_steps + 1):
            for j in range(1 if step == n_steps else n_stages):
                if j == 0:
                    for b in range(nb):
                        Z[0, b] = S[0, b]
                        Z[1, b] = S[1, b]
                        Z[2, b] = S[2, b]
                        Z[3, b] = S[3, b]
                        Z[4, b] = S[4, b]
                        Z[5, b] = S[5, b]
                        Z[6, b] = S[6, b]
                else:
                    for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
                    for c in range(nonzero[j, 0]):
                        l = nonzero[j, 1 + c]
                        a = hA[j, l]
                        for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
                    for b in range(nb):
                        Z[0, b] = S[0, b] + D[0, b]
                        Z[1, b] = S[1, b] + D[1, b]
                        Z[2, b] = S[2, b] + D[2, b]
                        Z[3, b] = S[3, b] + D[3, b]
                        Z[4, b] = S[4, b] + D[4, b]
                        Z[5, b] = S[5, b] + D[5, b]
                        Z[6, b] = S[6, b] + D[6, b]
                for b in range(nb):
                    CS[0, b] = math.cos(Z[2, b])
                    CS[1, b] = math.sin(Z[2, b])
                x_r = table[step, j, 0]
                y_r = table[step, j, 1]
                phi_r = table[step, j, 2]
                cos_phi_r = table[step, j, 3]
                sin_phi_r = table[step, j, 4]
                v_r = values[step, j, 0]
                omega_r = values[step, j, 1]
                v_r_dot = values[step, j, 2]
                omega_r_dot = values[step, j, 3]
                for b in range(nb):
                    lim = LIM[b]
                    (x_dot, y_dot, phi_dot, theta_R_dot, theta_L_dot, u1, u2, x_e, y_e, phi_e, e4, e5, tau_R_cmd, tau_L_cmd) = kernel_stage_printed_printed_C_math(Z[0, b], Z[1, b], Z[2, b], CS[0, b], CS[1, b], Z[3, b], Z[4, b], x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot,
                        PB[0, b], PB[1, b], PB[2, b], PB[3, b], PB[4, b], PB[5, b], PB[6, b], PB[7, b], PB[8, b], PB[9, b], PB[10, b], PB[11, b], PB[12, b], PB[13, b], PB[14, b], PB[15, b], PB[16, b], PB[17, b], PB[18, b], PB[19, b], PB[20, b], PB[21, b], PB[22, b], PB[23, b], PB[24, b], PB[25, b])
                    tau_R = min(max(tau_R_cmd, -lim), lim) if tau_R_cmd == tau_R_cmd else tau_R_cmd
                    tau_L = min(max(tau_L_cmd, -lim), lim) if tau_L_cmd == tau_L_cmd else tau_L_cmd
                    (v_dot, omega_dot) = nu_dot_math(Z[3, b], Z[4, b], tau_R, tau_L, QB[0, b], QB[1, b], QB[2, b], QB[3, b], QB[4, b])
                    K[j, 0, b] = x_dot
                    K[j, 1, b] = y_dot
                    K[j, 2, b] = phi_dot
                    K[j, 3, b] = v_dot
                    K[j, 4, b] = omega_dot
                    K[j, 5, b] = theta_R_dot
                    K[j, 6, b] = theta_L_dot
                    OUT[0, b] = x_dot
                    OUT[1, b] = y_dot
                    OUT[2, b] = phi_dot
                    OUT[3, b] = theta_R_dot
                    OUT[4, b] = theta_L_dot
                    OUT[5, b] = u1
                    OUT[6, b] = u2
                    OUT[7, b] = x_e
                    OUT[8, b] = y_e
                    OUT[9, b] = phi_e
                    OUT[10, b] = e4
                    OUT[11, b] = e5
                    OUT[12, b] = tau_R_cmd
                    OUT[13, b] = tau_L_cmd
                    OUT[14, b] = tau_R
                    OUT[15, b] = tau_L
                if j == 0:
                    for b in range(nb):
                        a, e = abs(OUT[14, b]), abs(OUT[15, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak[b] = peak[b] if m != m else max(peak[b], m)
                        a, e = abs(OUT[12, b]), abs(OUT[13, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak_cmd[b] = peak_cmd[b] if m != m else max(peak_cmd[b], m)
                    if step % k == 0 and codes.shape[0]:
                        for b in range(nb):
                            sig[0] = Z[0, b]
                            sig[1] = Z[1, b]
                            sig[2] = Z[2, b]
                            sig[3] = Z[3, b]
                            sig[4] = Z[4, b]
                            sig[5] = Z[5, b]
                            sig[6] = Z[6, b]
                            sig[7] = table[step, 0, 0]
                            sig[8] = table[step, 0, 1]
                            sig[9] = table[step, 0, 2]
                            sig[10] = OUT[5, b]
                            sig[11] = OUT[6, b]
                            sig[12] = OUT[7, b]
                            sig[13] = OUT[8, b]
                            sig[14] = (OUT[9, b] + math.pi) % (2 * math.pi) - math.pi
                            sig[15] = OUT[10, b]
                            sig[16] = OUT[11, b]
                            sig[17] = OUT[12, b]
                            sig[18] = OUT[13, b]
                            sig[19] = OUT[14, b]
                            sig[20] = OUT[15, b]
                            for c in range(codes.shape[0]):
                                rec[c, i + b, step // k] = sig[codes[c]]
            if step == n_steps:
                break
            for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
            for c in range(nonzero[n_stages, 0]):
                l = nonzero[n_stages, 1 + c]
                a = hb[l]
                for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
            reference_ok = True
            if check_ref:
                for r in range(3):
                    if not abs(table[step + 1, 0, r]) <= state_limit:
                        reference_ok = False
            for b in range(nb):
                if alive[b]:
                    n0 = S[0, b] + D[0, b]
                    n1 = S[1, b] + D[1, b]
                    n2 = S[2, b] + D[2, b]
                    n3 = S[3, b] + D[3, b]
                    n4 = S[4, b] + D[4, b]
                    n5 = S[5, b] + D[5, b]
                    n6 = S[6, b] + D[6, b]
                    if reference_ok and abs(n0) <= state_limit and abs(n1) <= state_limit and abs(n2) <= state_limit and abs(n3) <= state_limit and abs(n4) <= state_limit and abs(n5) <= state_limit and abs(n6) <= state_limit:
                        S[0, b] = n0
                        S[1, b] = n1
                        S[2, b] = n2
                        S[3, b] = n3
                        S[4, b] = n4
                        S[5, b] = n5
                        S[6, b] = n6
                    else:
                        alive[b] = False
                        t_diverged[i + b] = step * h + h
        for b in range(nb):
            final[0, i + b] = S[0, b]
            final[1, i + b] = S[1, b]
            final[2, i + b] = S[2, b]
            final[3, i + b] = S[3, b]
            final[4, i + b] = S[4, b]
            final[5, i + b] = S[5, b]
            final[6, i + b] = S[6, b]
            for r in range(3):
                final[7 + r, i + b] = table[n_steps, 0, r]
            peaks[0, i + b] = peak[b]
            peaks[1, i + b] = peak_cmd[b]
        i += nb


def kernel_printed_printed_A_numba(lo, hi, robot0, ref0, P, Q, values, hA, nonzero, hb, h, k, limit, state_limit,
        check_ref, codes, rec, final, peaks, t_diverged):
    n_steps = values.shape[0] - 1
    n_stages = hb.shape[0]
    table = numpy.empty((n_steps + 1, n_stages, 3 + 2))
    start = numpy.empty(3)
    sr = numpy.empty(3)
    zr = numpy.empty(3)
    accr = numpy.empty(3)
    Kr = numpy.empty((n_stages, 3))
    filled = False
    S = numpy.empty((7, 16))
    Z = numpy.empty((7, 16))
    D = numpy.empty((7, 16))
    K = numpy.empty((n_stages, 7, 16))
    PB = numpy.empty((26, 16))
    QB = numpy.empty((5, 16))
    LIM = numpy.empty(16)
    CS = numpy.empty((2, 16))
    OUT = numpy.empty((16, 16))
    alive = numpy.empty(16, dtype=numpy.bool_)
    peak = numpy.empty(16)
    peak_cmd = numpy.empty(16)
    sig = numpy.empty(21)
    i = lo
    while i < hi:
        same = filled
        for r in range(3):
            same = same and ref0[r, i] == start[r] and (
                math.copysign(1.0, ref0[r, i]) == math.copysign(1.0, start[r]))
        if not same:
            for r in range(3):
                start[r] = ref0[r, i]
                sr[r] = ref0[r, i]
            for step in range(n_steps + 1):
                for j in range(1 if step == n_steps else n_stages):
                    if j == 0:
                        for r in range(3):
                            zr[r] = sr[r]
                    else:
                        for r in range(3):
                            accr[r] = 0.0
                        for c in range(nonzero[j, 0]):
                            l = nonzero[j, 1 + c]
                            a = hA[j, l]
                            for r in range(3):
                                accr[r] += a * Kr[l, r]
                        for r in range(3):
                            zr[r] = sr[r] + accr[r]
                    for r in range(3):
                        table[step, j, r] = zr[r]
                    table[step, j, 3] = math.cos(zr[2])
                    table[step, j, 3 + 1] = math.sin(zr[2])
                    (x_r_dot, y_r_dot, phi_r_dot) = reference_rates_math(zr[2], values[step, j, 0],
                        values[step, j, 1])
                    Kr[j, 0] = x_r_dot
                    Kr[j, 1] = y_r_dot
                    Kr[j, 2] = phi_r_dot
                if step == n_steps:
                    break
                for r in range(3):
                    accr[r] = 0.0
                for c in range(nonzero[n_stages, 0]):
                    l = nonzero[n_stages, 1 + c]
                    a = hb[l]
                    for r in range(3):
                        accr[r] += a * Kr[l, r]
                for r in range(3):
                    sr[r] = sr[r] + accr[r]
            filled = True
        # a block: run i and the runs after it that share its reference start, at most 16
        nb = 1
        while nb < 16 and i + nb < hi:
            same = True
            for r in range(3):
                same = same and ref0[r, i + nb] == start[r] and (
                    math.copysign(1.0, ref0[r, i + nb]) == math.copysign(1.0, start[r]))
            if not same:
                break
            nb += 1
        for b in range(nb):
            S[0, b] = robot0[0, i + b]
            S[1, b] = robot0[1, i + b]
            S[2, b] = robot0[2, i + b]
            S[3, b] = robot0[3, i + b]
            S[4, b] = robot0[4, i + b]
            S[5, b] = robot0[5, i + b]
            S[6, b] = robot0[6, i + b]
            PB[0, b] = P[0, i + b]
            PB[1, b] = P[1, i + b]
            PB[2, b] = P[2, i + b]
            PB[3, b] = P[3, i + b]
            PB[4, b] = P[4, i + b]
            PB[5, b] = P[5, i + b]
            PB[6, b] = P[6, i + b]
            PB[7, b] = P[7, i + b]
            PB[8, b] = P[8, i + b]
            PB[9, b] = P[9, i + b]
            PB[10, b] = P[10, i + b]
            PB[11, b] = P[11, i + b]
            PB[12, b] = P[12, i + b]
            PB[13, b] = P[13, i + b]
            PB[14, b] = P[14, i + b]
            PB[15, b] = P[15, i + b]
            PB[16, b] = P[16, i + b]
            PB[17, b] = P[17, i + b]
            PB[18, b] = P[18, i + b]
            PB[19, b] = P[19, i + b]
            PB[20, b] = P[20, i + b]
            PB[21, b] = P[21, i + b]
            PB[22, b] = P[22, i + b]
            PB[23, b] = P[23, i + b]
            PB[24, b] = P[24, i + b]
            PB[25, b] = P[25, i + b]
            QB[0, b] = Q[0, i + b]
            QB[1, b] = Q[1, i + b]
            QB[2, b] = Q[2, i + b]
            QB[3, b] = Q[3, i + b]
            QB[4, b] = Q[4, i + b]
            LIM[b] = limit[i + b]
            alive[b] = True
            peak[b] = 0.0
            peak_cmd[b] = 0.0
        for step in range(n_steps + 1):
            for j in range(1 if step == n_steps else n_stages):
                if j == 0:
                    for b in range(nb):
                        Z[0, b] = S[0, b]
                        Z[1, b] = S[1, b]
                        Z[2, b] = S[2, b]
                        Z[3, b] = S[3, b]
                        Z[4, b] = S[4, b]
                        Z[5, b] = S[5, b]
                        Z[6, b] = S[6, b]
                else:
                    for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
                    for c in range(nonzero[j, 0]):
                        l = nonzero[j, 1 + c]
                        a = hA[j, l]
                        for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
                    for b in range(nb):
                        Z[0, b] = S[0, b] + D[0, b]
                        Z[1, b] = S[1, b] + D[1, b]
                        Z[2, b] = S[2, b] + D[2, b]
                        Z[3, b] = S[3, b] + D[3, b]
                        Z[4, b] = S[4, b] + D[4, b]
                        Z[5, b] = S[5, b] + D[5, b]
                        Z[6, b] = S[6, b] + D[6, b]
                for b in range(nb):
                    CS[0, b] = math.cos(Z[2, b])
                    CS[1, b] = math.sin(Z[2, b])
                x_r = table[step, j, 0]
                y_r = table[step, j, 1]
                phi_r = table[step, j, 2]
                cos_phi_r = table[step, j, 3]
                sin_phi_r = table[step, j, 4]
                v_r = values[step, j, 0]
                omega_r = values[step, j, 1]
                v_r_dot = values[step, j, 2]
                omega_r_dot = values[step, j, 3]
                for b in range(nb):
                    lim = LIM[b]
                    (x_dot, y_dot, phi_dot, theta_R_dot, theta_L_dot, u1, u2, x_e, y_e, phi_e, e4, e5, tau_R_cmd, tau_L_cmd) = kernel_stage_printed_printed_A_math(Z[0, b], Z[1, b], Z[2, b], CS[0, b], CS[1, b], Z[3, b], Z[4, b], x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot,
                        PB[0, b], PB[1, b], PB[2, b], PB[3, b], PB[4, b], PB[5, b], PB[6, b], PB[7, b], PB[8, b], PB[9, b], PB[10, b], PB[11, b], PB[12, b], PB[13, b], PB[14, b], PB[15, b], PB[16, b], PB[17, b], PB[18, b], PB[19, b], PB[20, b], PB[21, b], PB[22, b], PB[23, b], PB[24, b], PB[25, b])
                    tau_R = min(max(tau_R_cmd, -lim), lim) if tau_R_cmd == tau_R_cmd else tau_R_cmd
                    tau_L = min(max(tau_L_cmd, -lim), lim) if tau_L_cmd == tau_L_cmd else tau_L_cmd
                    (v_dot, omega_dot) = nu_dot_math(Z[3, b], Z[4, b], tau_R, tau_L, QB[0, b], QB[1, b], QB[2, b], QB[3, b], QB[4, b])
                    K[j, 0, b] = x_dot
                    K[j, 1, b] = y_dot
                    K[j, 2, b] = phi_dot
                    K[j, 3, b] = v_dot
                    K[j, 4, b] = omega_dot
                    K[j, 5, b] = theta_R_dot
                    K[j, 6, b] = theta_L_dot
                    OUT[0, b] = x_dot
                    OUT[1, b] = y_dot
                    OUT[2, b] = phi_dot
                    OUT[3, b] = theta_R_dot
                    OUT[4, b] = theta_L_dot
                    OUT[5, b] = u1
                    OUT[6, b] = u2
                    OUT[7, b] = x_e
                    OUT[8, b] = y_e
                    OUT[9, b] = phi_e
                    OUT[10, b] = e4
                    OUT[11, b] = e5
                    OUT[12, b] = tau_R_cmd
                    OUT[13, b] = tau_L_cmd
                    OUT[14, b] = tau_R
                    OUT[15, b] = tau_L
                if j == 0:
                    for b in range(nb):
                        a, e = abs(OUT[14, b]), abs(OUT[15, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak[b] = peak[b] if m != m else max(peak[b], m)
                        a, e = abs(OUT[12, b]), abs(OUT[13, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak_cmd[b] = peak_cmd[b] if m != m else max(peak_cmd[b], m)
                    if step % k == 0 and codes.shape[0]:
                        for b in range(nb):
                            sig[0] = Z[0, b]
                            sig[1] = Z[1, b]
                            sig[2] = Z[2, b]
                            sig[3] = Z[3, b]
                            sig[4] = Z[4, b]
                            sig[5] = Z[5, b]
                            sig[6] = Z[6, b]
                            sig[7] = table[step, 0, 0]
                            sig[8] = table[step, 0, 1]
                            sig[9] = table[step, 0, 2]
                            sig[10] = OUT[5, b]
                            sig[11] = OUT[6, b]
                            sig[12] = OUT[7, b]
                            sig[13] = OUT[8, b]
                            sig[14] = (OUT[9, b] + math.pi) % (2 * math.pi) - math.pi
                            sig[15] = OUT[10, b]
                            sig[16] = OUT[11, b]
                            sig[17] = OUT[12, b]
                            sig[18] = OUT[13, b]
                            sig[19] = OUT[14, b]
                            sig[20] = OUT[15, b]
                            for c in range(codes.shape[0]):
                                rec[c, i + b, step // k] = sig[codes[c]]
            if step == n_steps:
                break
            for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
            for c in range(nonzero[n_stages, 0]):
                l = nonzero[n_stages, 1 + c]
                a = hb[l]
                for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
            reference_ok = True
            if check_ref:
                for r in range(3):
                    if not abs(table[step + 1, 0, r]) <= state_limit:
                        reference_ok = False
            for b in range(nb):
                if alive[b]:
                    n0 = S[0, b] + D[0, b]
                    n1 = S[1, b] + D[1, b]
                    n2 = S[2, b] + D[2, b]
                    n3 = S[3, b] + D[3, b]
                    n4 = S[4, b] + D[4, b]
                    n5 = S[5, b] + D[5, b]
                    n6 = S[6, b] + D[6, b]
                    if reference_ok and abs(n0) <= state_limit and abs(n1) <= state_limit and abs(n2) <= state_limit and abs(n3) <= state_limit and abs(n4) <= state_limit and abs(n5) <= state_limit and abs(n6) <= state_limit:
                        S[0, b] = n0
                        S[1, b] = n1
                        S[2, b] = n2
                        S[3, b] = n3
                        S[4, b] = n4
                        S[5, b] = n5
                        S[6, b] = n6
                    else:
                        alive[b] = False
                        t_diverged[i + b] = step * h + h
        for b in range(nb):
            final[0, i + b] = S[0, b]
            final[1, i + b] = S[1, b]
            final[2, i + b] = S[2, b]
            final[3, i + b] = S[3, b]
            final[4, i + b] = S[4, b]
            final[5, i + b] = S[5, b]
            final[6, i + b] = S[6, b]
            for r in range(3):
                final[7 + r, i + b] = table[n_steps, 0, r]
            peaks[0, i + b] = peak[b]
            peaks[1, i + b] = peak_cmd[b]
        i += nb


def kernel_point_A_corrected_C_numba(lo, hi, robot0, ref0, P, Q, values, hA, nonzero, hb, h, k, limit, state_limit,
        check_ref, codes, rec, final, peaks, t_diverged):
    n_steps = values.shape[0] - 1
    n_stages = hb.shape[0]
    table = numpy.empty((n_steps + 1, n_stages, 3 + 2))
    start = numpy.empty(3)
    sr = numpy.empty(3)
    zr = numpy.empty(3)
    accr = numpy.empty(3)
    Kr = numpy.empty((n_stages, 3))
    filled = False
    S = numpy.empty((7, 16))
    Z = numpy.empty((7, 16))
    D = numpy.empty((7, 16))
    K = numpy.empty((n_stages, 7, 16))
    PB = numpy.empty((26, 16))
    QB = numpy.empty((5, 16))
    LIM = numpy.empty(16)
    CS = numpy.empty((2, 16))
    OUT = numpy.empty((16, 16))
    alive = numpy.empty(16, dtype=numpy.bool_)
    peak = numpy.empty(16)
    peak_cmd = numpy.empty(16)
    sig = numpy.empty(21)
    i = lo
    while i < hi:
        same = filled
        for r in range(3):
            same = same and ref0[r, i] == start[r] and (
                math.copysign(1.0, ref0[r, i]) == math.copysign(1.0, start[r]))
        if not same:
            for r in range(3):
                start[r] = ref0[r, i]
                sr[r] = ref0[r, i]
            for step in range(n_steps + 1):
                for j in range(1 if step == n_steps else n_stages):
                    if j == 0:
                        for r in range(3):
                            zr[r] = sr[r]
                    else:
                        for r in range(3):
                            accr[r] = 0.0
                        for c in range(nonzero[j, 0]):
                            l = nonzero[j, 1 + c]
                            a = hA[j, l]
                            for r in range(3):
                                accr[r] += a * Kr[l, r]
                        for r in range(3):
                            zr[r] = sr[r] + accr[r]
                    for r in range(3):
                        table[step, j, r] = zr[r]
                    table[step, j, 3] = math.cos(zr[2])
                    table[step, j, 3 + 1] = math.sin(zr[2])
                    (x_r_dot, y_r_dot, phi_r_dot) = reference_rates_math(zr[2], values[step, j, 0],
                        values[step, j, 1])
                    Kr[j, 0] = x_r_dot
                    Kr[j, 1] = y_r_dot
                    Kr[j, 2] = phi_r_dot
                if step == n_steps:
                    break
                for r in range(3):
                    accr[r] = 0.0
                for c in range(nonzero[n_stages, 0]):
                    l = nonzero[n_stages, 1 + c]
                    a = hb[l]
                    for r in range(3):
                        accr[r] += a * Kr[l, r]
                for r in range(3):
                    sr[r] = sr[r] + accr[r]
            filled = True
        # a block: run i and the runs after it that share its reference start, at most 16
        nb = 1
        while nb < 16 and i + nb < hi:
            same = True
            for r in range(3):
                same = same and ref0[r, i + nb] == start[r] and (
                    math.copysign(1.0, ref0[r, i + nb]) == math.copysign(1.0, start[r]))
            if not same:
                break
            nb += 1
        for b in range(nb):
            S[0, b] = robot0[0, i + b]
            S[1, b] = robot0[1, i + b]
            S[2, b] = robot0[2, i + b]
            S[3, b] = robot0[3, i + b]
            S[4, b] = robot0[4, i + b]
            S[5, b] = robot0[5, i + b]
            S[6, b] = robot0[6, i + b]
            PB[0, b] = P[0, i + b]
            PB[1, b] = P[1, i + b]
            PB[2, b] = P[2, i + b]
            PB[3, b] = P[3, i + b]
            PB[4, b] = P[4, i + b]
            PB[5, b] = P[5, i + b]
            PB[6, b] = P[6, i + b]
            PB[7, b] = P[7, i + b]
            PB[8, b] = P[8, i + b]
            PB[9, b] = P[9, i + b]
            PB[10, b] = P[10, i + b]
            PB[11, b] = P[11, i + b]
            PB[12, b] = P[12, i + b]
            PB[13, b] = P[13, i + b]
            PB[14, b] = P[14, i + b]
            PB[15, b] = P[15, i + b]
            PB[16, b] = P[16, i + b]
            PB[17, b] = P[17, i + b]
            PB[18, b] = P[18, i + b]
            PB[19, b] = P[19, i + b]
            PB[20, b] = P[20, i + b]
            PB[21, b] = P[21, i + b]
            PB[22, b] = P[22, i + b]
            PB[23, b] = P[23, i + b]
            PB[24, b] = P[24, i + b]
            PB[25, b] = P[25, i + b]
            QB[0, b] = Q[0, i + b]
            QB[1, b] = Q[1, i + b]
            QB[2, b] = Q[2, i + b]
            QB[3, b] = Q[3, i + b]
            QB[4, b] = Q[4, i + b]
            LIM[b] = limit[i + b]
            alive[b] = True
            peak[b] = 0.0
            peak_cmd[b] = 0.0
        for step in range(n_steps + 1):
            for j in range(1 if step == n_steps else n_stages):
                if j == 0:
                    for b in range(nb):
                        Z[0, b] = S[0, b]
                        Z[1, b] = S[1, b]
                        Z[2, b] = S[2, b]
                        Z[3, b] = S[3, b]
                        Z[4, b] = S[4, b]
                        Z[5, b] = S[5, b]
                        Z[6, b] = S[6, b]
                else:
                    for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
                    for c in range(nonzero[j, 0]):
                        l = nonzero[j, 1 + c]
                        a = hA[j, l]
                        for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
                    for b in range(nb):
                        Z[0, b] = S[0, b] + D[0, b]
                        Z[1, b] = S[1, b] + D[1, b]
                        Z[2, b] = S[2, b] + D[2, b]
                        Z[3, b] = S[3, b] + D[3, b]
                        Z[4, b] = S[4, b] + D[4, b]
                        Z[5, b] = S[5, b] + D[5, b]
                        Z[6, b] = S[6, b] + D[6, b]
                for b in range(nb):
                    CS[0, b] = math.cos(Z[2, b])
                    CS[1, b] = math.sin(Z[2, b])
                x_r = table[step, j, 0]
                y_r = table[step, j, 1]
                phi_r = table[step, j, 2]
                cos_phi_r = table[step, j, 3]
                sin_phi_r = table[step, j, 4]
                v_r = values[step, j, 0]
                omega_r = values[step, j, 1]
                v_r_dot = values[step, j, 2]
                omega_r_dot = values[step, j, 3]
                for b in range(nb):
                    lim = LIM[b]
                    (x_dot, y_dot, phi_dot, theta_R_dot, theta_L_dot, u1, u2, x_e, y_e, phi_e, e4, e5, tau_R_cmd, tau_L_cmd) = kernel_stage_point_A_corrected_C_math(Z[0, b], Z[1, b], Z[2, b], CS[0, b], CS[1, b], Z[3, b], Z[4, b], x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot,
                        PB[0, b], PB[1, b], PB[2, b], PB[3, b], PB[4, b], PB[5, b], PB[6, b], PB[7, b], PB[8, b], PB[9, b], PB[10, b], PB[11, b], PB[12, b], PB[13, b], PB[14, b], PB[15, b], PB[16, b], PB[17, b], PB[18, b], PB[19, b], PB[20, b], PB[21, b], PB[22, b], PB[23, b], PB[24, b], PB[25, b])
                    tau_R = min(max(tau_R_cmd, -lim), lim) if tau_R_cmd == tau_R_cmd else tau_R_cmd
                    tau_L = min(max(tau_L_cmd, -lim), lim) if tau_L_cmd == tau_L_cmd else tau_L_cmd
                    (v_dot, omega_dot) = nu_dot_math(Z[3, b], Z[4, b], tau_R, tau_L, QB[0, b], QB[1, b], QB[2, b], QB[3, b], QB[4, b])
                    K[j, 0, b] = x_dot
                    K[j, 1, b] = y_dot
                    K[j, 2, b] = phi_dot
                    K[j, 3, b] = v_dot
                    K[j, 4, b] = omega_dot
                    K[j, 5, b] = theta_R_dot
                    K[j, 6, b] = theta_L_dot
                    OUT[0, b] = x_dot
                    OUT[1, b] = y_dot
                    OUT[2, b] = phi_dot
                    OUT[3, b] = theta_R_dot
                    OUT[4, b] = theta_L_dot
                    OUT[5, b] = u1
                    OUT[6, b] = u2
                    OUT[7, b] = x_e
                    OUT[8, b] = y_e
                    OUT[9, b] = phi_e
                    OUT[10, b] = e4
                    OUT[11, b] = e5
                    OUT[12, b] = tau_R_cmd
                    OUT[13, b] = tau_L_cmd
                    OUT[14, b] = tau_R
                    OUT[15, b] = tau_L
                if j == 0:
                    for b in range(nb):
                        a, e = abs(OUT[14, b]), abs(OUT[15, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak[b] = peak[b] if m != m else max(peak[b], m)
                        a, e = abs(OUT[12, b]), abs(OUT[13, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak_cmd[b] = peak_cmd[b] if m != m else max(peak_cmd[b], m)
                    if step % k == 0 and codes.shape[0]:
                        for b in range(nb):
                            sig[0] = Z[0, b]
                            sig[1] = Z[1, b]
                            sig[2] = Z[2, b]
                            sig[3] = Z[3, b]
                            sig[4] = Z[4, b]
                            sig[5] = Z[5, b]
                            sig[6] = Z[6, b]
                            sig[7] = table[step, 0, 0]
                            sig[8] = table[step, 0, 1]
                            sig[9] = table[step, 0, 2]
                            sig[10] = OUT[5, b]
                            sig[11] = OUT[6, b]
                            sig[12] = OUT[7, b]
                            sig[13] = OUT[8, b]
                            sig[14] = (OUT[9, b] + math.pi) % (2 * math.pi) - math.pi
                            sig[15] = OUT[10, b]
                            sig[16] = OUT[11, b]
                            sig[17] = OUT[12, b]
                            sig[18] = OUT[13, b]
                            sig[19] = OUT[14, b]
                            sig[20] = OUT[15, b]
                            for c in range(codes.shape[0]):
                                rec[c, i + b, step // k] = sig[codes[c]]
            if step == n_steps:
                break
            for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
            for c in range(nonzero[n_stages, 0]):
                l = nonzero[n_stages, 1 + c]
                a = hb[l]
                for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
            reference_ok = True
            if check_ref:
                for r in range(3):
                    if not abs(table[step + 1, 0, r]) <= state_limit:
                        reference_ok = False
            for b in range(nb):
                if alive[b]:
                    n0 = S[0, b] + D[0, b]
                    n1 = S[1, b] + D[1, b]
                    n2 = S[2, b] + D[2, b]
                    n3 = S[3, b] + D[3, b]
                    n4 = S[4, b] + D[4, b]
                    n5 = S[5, b] + D[5, b]
                    n6 = S[6, b] + D[6, b]
                    if reference_ok and abs(n0) <= state_limit and abs(n1) <= state_limit and abs(n2) <= state_limit and abs(n3) <= state_limit and abs(n4) <= state_limit and abs(n5) <= state_limit and abs(n6) <= state_limit:
                        S[0, b] = n0
                        S[1, b] = n1
                        S[2, b] = n2
                        S[3, b] = n3
                        S[4, b] = n4
                        S[5, b] = n5
                        S[6, b] = n6
                    else:
                        alive[b] = False
                        t_diverged[i + b] = step * h + h
        for b in range(nb):
            final[0, i + b] = S[0, b]
            final[1, i + b] = S[1, b]
            final[2, i + b] = S[2, b]
            final[3, i + b] = S[3, b]
            final[4, i + b] = S[4, b]
            final[5, i + b] = S[5, b]
            final[6, i + b] = S[6, b]
            for r in range(3):
                final[7 + r, i + b] = table[n_steps, 0, r]
            peaks[0, i + b] = peak[b]
            peaks[1, i + b] = peak_cmd[b]
        i += nb


def kernel_point_A_corrected_A_numba(lo, hi, robot0, ref0, P, Q, values, hA, nonzero, hb, h, k, limit, state_limit,
        check_ref, codes, rec, final, peaks, t_diverged):
    n_steps = values.shape[0] - 1
    n_stages = hb.shape[0]
    table = numpy.empty((n_steps + 1, n_stages, 3 + 2))
    start = numpy.empty(3)
    sr = numpy.empty(3)
    zr = numpy.empty(3)
    accr = numpy.empty(3)
    Kr = numpy.empty((n_stages, 3))
    filled = False
    S = numpy.empty((7, 16))
    Z = numpy.empty((7, 16))
    D = numpy.empty((7, 16))
    K = numpy.empty((n_stages, 7, 16))
    PB = numpy.empty((26, 16))
    QB = numpy.empty((5, 16))
    LIM = numpy.empty(16)
    CS = numpy.empty((2, 16))
    OUT = numpy.empty((16, 16))
    alive = numpy.empty(16, dtype=numpy.bool_)
    peak = numpy.empty(16)
    peak_cmd = numpy.empty(16)
    sig = numpy.empty(21)
    i = lo
    while i < hi:
        same = filled
        for r in range(3):
            same = same and ref0[r, i] == start[r] and (
                math.copysign(1.0, ref0[r, i]) == math.copysign(1.0, start[r]))
        if not same:
            for r in range(3):
                start[r] = ref0[r, i]
                sr[r] = ref0[r, i]
            for step in range(n_steps + 1):
                for j in range(1 if step == n_steps else n_stages):
                    if j == 0:
                        for r in range(3):
                            zr[r] = sr[r]
                    else:
                        for r in range(3):
                            accr[r] = 0.0
                        for c in range(nonzero[j, 0]):
                            l = nonzero[j, 1 + c]
                            a = hA[j, l]
                            for r in range(3):
                                accr[r] += a * Kr[l, r]
                        for r in range(3):
                            zr[r] = sr[r] + accr[r]
                    for r in range(3):
                        table[step, j, r] = zr[r]
                    table[step, j, 3] = math.cos(zr[2])
                    table[step, j, 3 + 1] = math.sin(zr[2])
                    (x_r_dot, y_r_dot, phi_r_dot) = reference_rates_math(zr[2], values[step, j, 0],
                        values[step, j, 1])
                    Kr[j, 0] = x_r_dot
                    Kr[j, 1] = y_r_dot
                    Kr[j, 2] = phi_r_dot
                if step == n_steps:
                    break
                for r in range(3):
                    accr[r] = 0.0
                for c in range(nonzero[n_stages, 0]):
                    l = nonzero[n_stages, 1 + c]
                    a = hb[l]
                    for r in range(3):
                        accr[r] += a * Kr[l, r]
                for r in range(3):
                    sr[r] = sr[r] + accr[r]
            filled = True
        # a block: run i and the runs after it that share its reference start, at most 16
        nb = 1
        while nb < 16 and i + nb < hi:
            same = True
            for r in range(3):
                same = same and ref0[r, i + nb] == start[r] and (
                    math.copysign(1.0, ref0[r, i + nb]) == math.copysign(1.0, start[r]))
            if not same:
                break
            nb += 1
        for b in range(nb):
            S[0, b] = robot0[0, i + b]
            S[1, b] = robot0[1, i + b]
            S[2, b] = robot0[2, i + b]
            S[3, b] = robot0[3, i + b]
            S[4, b] = robot0[4, i + b]
            S[5, b] = robot0[5, i + b]
            S[6, b] = robot0[6, i + b]
            PB[0, b] = P[0, i + b]
            PB[1, b] = P[1, i + b]
            PB[2, b] = P[2, i + b]
            PB[3, b] = P[3, i + b]
            PB[4, b] = P[4, i + b]
            PB[5, b] = P[5, i + b]
            PB[6, b] = P[6, i + b]
            PB[7, b] = P[7, i + b]
            PB[8, b] = P[8, i + b]
            PB[9, b] = P[9, i + b]
            PB[10, b] = P[10, i + b]
            PB[11, b] = P[11, i + b]
            PB[12, b] = P[12, i + b]
            PB[13, b] = P[13, i + b]
            PB[14, b] = P[14, i + b]
            PB[15, b] = P[15, i + b]
            PB[16, b] = P[16, i + b]
            PB[17, b] = P[17, i + b]
            PB[18, b] = P[18, i + b]
            PB[19, b] = P[19, i + b]
            PB[20, b] = P[20, i + b]
            PB[21, b] = P[21, i + b]
            PB[22, b] = P[22, i + b]
            PB[23, b] = P[23, i + b]
            PB[24, b] = P[24, i + b]
            PB[25, b] = P[25, i + b]
            QB[0, b] = Q[0, i + b]
            QB[1, b] = Q[1, i + b]
            QB[2, b] = Q[2, i + b]
            QB[3, b] = Q[3, i + b]
            QB[4, b] = Q[4, i + b]
            LIM[b] = limit[i + b]
            alive[b] = True
            peak[b] = 0.0
            peak_cmd[b] = 0.0
        for step in range(n_steps + 1):
            for j in range(1 if step == n_steps else n_stages):
                if j == 0:
                    for b in range(nb):
                        Z[0, b] = S[0, b]
                        Z[1, b] = S[1, b]
                        Z[2, b] = S[2, b]
                        Z[3, b] = S[3, b]
                        Z[4, b] = S[4, b]
                        Z[5, b] = S[5, b]
                        Z[6, b] = S[6, b]
                else:
                    for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
                    for c in range(nonzero[j, 0]):
                        l = nonzero[j, 1 + c]
                        a = hA[j, l]
                        for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
                    for b in range(nb):
                        Z[0, b] = S[0, b] + D[0, b]
                        Z[1, b] = S[1, b] + D[1, b]
                        Z[2, b] = S[2, b] + D[2, b]
                        Z[3, b] = S[3, b] + D[3, b]
                        Z[4, b] = S[4, b] + D[4, b]
                        Z[5, b] = S[5, b] + D[5, b]
                        Z[6, b] = S[6, b] + D[6, b]
                for b in range(nb):
                    CS[0, b] = math.cos(Z[2, b])
                    CS[1, b] = math.sin(Z[2, b])
                x_r = table[step, j, 0]
                y_r = table[step, j, 1]
                phi_r = table[step, j, 2]
                cos_phi_r = table[step, j, 3]
                sin_phi_r = table[step, j, 4]
                v_r = values[step, j, 0]
                omega_r = values[step, j, 1]
                v_r_dot = values[step, j, 2]
                omega_r_dot = values[step, j, 3]
                for b in range(nb):
                    lim = LIM[b]
                    (x_dot, y_dot, phi_dot, theta_R_dot, theta_L_dot, u1, u2, x_e, y_e, phi_e, e4, e5, tau_R_cmd, tau_L_cmd) = kernel_stage_point_A_corrected_A_math(Z[0, b], Z[1, b], Z[2, b], CS[0, b], CS[1, b], Z[3, b], Z[4, b], x_r, y_r, phi_r, cos_phi_r, sin_phi_r, v_r, omega_r, v_r_dot, omega_r_dot,
                        PB[0, b], PB[1, b], PB[2, b], PB[3, b], PB[4, b], PB[5, b], PB[6, b], PB[7, b], PB[8, b], PB[9, b], PB[10, b], PB[11, b], PB[12, b], PB[13, b], PB[14, b], PB[15, b], PB[16, b], PB[17, b], PB[18, b], PB[19, b], PB[20, b], PB[21, b], PB[22, b], PB[23, b], PB[24, b], PB[25, b])
                    tau_R = min(max(tau_R_cmd, -lim), lim) if tau_R_cmd == tau_R_cmd else tau_R_cmd
                    tau_L = min(max(tau_L_cmd, -lim), lim) if tau_L_cmd == tau_L_cmd else tau_L_cmd
                    (v_dot, omega_dot) = nu_dot_math(Z[3, b], Z[4, b], tau_R, tau_L, QB[0, b], QB[1, b], QB[2, b], QB[3, b], QB[4, b])
                    K[j, 0, b] = x_dot
                    K[j, 1, b] = y_dot
                    K[j, 2, b] = phi_dot
                    K[j, 3, b] = v_dot
                    K[j, 4, b] = omega_dot
                    K[j, 5, b] = theta_R_dot
                    K[j, 6, b] = theta_L_dot
                    OUT[0, b] = x_dot
                    OUT[1, b] = y_dot
                    OUT[2, b] = phi_dot
                    OUT[3, b] = theta_R_dot
                    OUT[4, b] = theta_L_dot
                    OUT[5, b] = u1
                    OUT[6, b] = u2
                    OUT[7, b] = x_e
                    OUT[8, b] = y_e
                    OUT[9, b] = phi_e
                    OUT[10, b] = e4
                    OUT[11, b] = e5
                    OUT[12, b] = tau_R_cmd
                    OUT[13, b] = tau_L_cmd
                    OUT[14, b] = tau_R
                    OUT[15, b] = tau_L
                if j == 0:
                    for b in range(nb):
                        a, e = abs(OUT[14, b]), abs(OUT[15, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak[b] = peak[b] if m != m else max(peak[b], m)
                        a, e = abs(OUT[12, b]), abs(OUT[13, b])
                        m = e if a != a else (a if e != e else max(a, e))
                        peak_cmd[b] = peak_cmd[b] if m != m else max(peak_cmd[b], m)
                    if step % k == 0 and codes.shape[0]:
                        for b in range(nb):
                            sig[0] = Z[0, b]
                            sig[1] = Z[1, b]
                            sig[2] = Z[2, b]
                            sig[3] = Z[3, b]
                            sig[4] = Z[4, b]
                            sig[5] = Z[5, b]
                            sig[6] = Z[6, b]
                            sig[7] = table[step, 0, 0]
                            sig[8] = table[step, 0, 1]
                            sig[9] = table[step, 0, 2]
                            sig[10] = OUT[5, b]
                            sig[11] = OUT[6, b]
                            sig[12] = OUT[7, b]
                            sig[13] = OUT[8, b]
                            sig[14] = (OUT[9, b] + math.pi) % (2 * math.pi) - math.pi
                            sig[15] = OUT[10, b]
                            sig[16] = OUT[11, b]
                            sig[17] = OUT[12, b]
                            sig[18] = OUT[13, b]
                            sig[19] = OUT[14, b]
                            sig[20] = OUT[15, b]
                            for c in range(codes.shape[0]):
                                rec[c, i + b, step // k] = sig[codes[c]]
            if step == n_steps:
                break
            for b in range(nb):
                        D[0, b] = 0.0
                        D[1, b] = 0.0
                        D[2, b] = 0.0
                        D[3, b] = 0.0
                        D[4, b] = 0.0
                        D[5, b] = 0.0
                        D[6, b] = 0.0
            for c in range(nonzero[n_stages, 0]):
                l = nonzero[n_stages, 1 + c]
                a = hb[l]
                for b in range(nb):
                            D[0, b] += a * K[l, 0, b]
                            D[1, b] += a * K[l, 1, b]
                            D[2, b] += a * K[l, 2, b]
                            D[3, b] += a * K[l, 3, b]
                            D[4, b] += a * K[l, 4, b]
                            D[5, b] += a * K[l, 5, b]
                            D[6, b] += a * K[l, 6, b]
            reference_ok = True
            if check_ref:
                for r in range(3):
                    if not abs(table[step + 1, 0, r]) <= state_limit:
                        reference_ok = False
            for b in range(nb):
                if alive[b]:
                    n0 = S[0, b] + D[0, b]
                    n1 = S[1, b] + D[1, b]
                    n2 = S[2, b] + D[2, b]
                    n3 = S[3, b] + D[3, b]
                    n4 = S[4, b] + D[4, b]
                    n5 = S[5, b] + D[5, b]
                    n6 = S[6, b] + D[6, b]
                    if reference_ok and abs(n0) <= state_limit and abs(n1) <= state_limit and abs(n2) <= state_limit and abs(n3) <= state_limit and abs(n4) <= state_limit and abs(n5) <= state_limit and abs(n6) <= state_limit:
                        S[0, b] = n0
                        S[1, b] = n1
                        S[2, b] = n2
                        S[3, b] = n3
                        S[4, b] = n4
                        S[5, b] = n5
                        S[6, b] = n6
                    else:
                        alive[b] = False
                        t_diverged[i + b] = step * h + h
        for b in range(nb):
            final[0, i + b] = S[0, b]
            final[1, i + b] = S[1, b]
            final[2, i + b] = S[2, b]
            final[3, i + b] = S[3, b]
            final[4, i + b] = S[4, b]
            final[5, i + b] = S[5, b]
            final[6, i + b] = S[6, b]
            for r in range(3):
                final[7 + r, i + b] = table[n_steps, 0, r]
            peaks[0, i + b] = peak[b]
            peaks[1, i + b] = peak_cmd[b]
        i += nb
