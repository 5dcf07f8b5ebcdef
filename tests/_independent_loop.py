"""The closed loop typed by hand, for any robot, gains and reference: the independent simulation
that `ddmr run`'s key numbers are held against (tests/test_cli_run.py).

It imports nothing from ddmr.  The equations are benchmarks/reference_rhs.py's (the corrected
law (27), the torque law (11), the reduced model (10) about C, the unicycle reference), with the
robot, the gains and the reference as arguments instead of Table I and Sec. V's; the reference's
rates are typed by hand by the caller, not derived.  The key numbers are computed here in their
own way: extremes refined on a local grid of the dense output, crossings by bisection, and the
Floquet multipliers from the variational equation of the error system (x_e, y_e, phi_e, v,
omega) with its Jacobian by complex steps (a route ddmr does not take: it linearises
symbolically, in the coordinates (x_e, y_e, phi_e, e4, e5); the multipliers do not depend on
the periodic change of coordinates between the two).
"""
import math

import numpy as np
from scipy.integrate import solve_ivp

RTOL, ATOL = 1e-12, 1e-14


class Loop:
    """One robot with its gains and reference.

    robot: dict of m_a m_w I_a I_m I_w L d R k1 k2 k3 k4; reference(t) -> (v_r, omega_r, v_r',
    omega_r'), written so that it accepts complex t-independent arithmetic (numpy functions).
    """

    def __init__(self, robot, reference):
        self.p = dict(robot)
        p = self.p
        self.m_v = p["m_a"] + 2 * p["m_w"] + 2 * p["I_w"] / p["R"] ** 2
        self.I_v = (p["I_a"] + p["m_a"] * p["d"] ** 2 + 2 * p["m_w"] * p["L"] ** 2
                    + 2 * p["I_m"] + 2 * p["I_w"] * p["L"] ** 2 / p["R"] ** 2)
        self.reference = reference

    def law(self, t, x_e, y_e, phi_e, v, omega):
        """(u1, u2, tau_R, tau_L) of the corrected law (27) and the torque law (11)."""
        p = self.p
        v_r, omega_r, v_r_dot, omega_r_dot = self.reference(t)
        ce, se = np.cos(phi_e), np.sin(phi_e)
        x_e_dot = omega * y_e - v + v_r * ce
        y_e_dot = -omega * x_e + v_r * se
        phi_e_dot = omega_r - omega
        e4 = p["k1"] * x_e + v_r * ce - v
        e5 = p["k2"] * se + omega_r + y_e * v_r - omega
        u1 = x_e + p["k1"] * x_e_dot + v_r_dot * ce - v_r * se * phi_e_dot + p["k3"] * e4
        u2 = (se + p["k2"] * ce * phi_e_dot + omega_r_dot + v_r * y_e_dot + v_r_dot * y_e
              + p["k4"] * e5)
        force = self.m_v * u1 - p["m_a"] * p["d"] * omega ** 2
        moment = self.I_v * u2 + p["m_a"] * p["d"] * v * omega
        return u1, u2, p["R"] / 2 * (force + moment / p["L"]), p["R"] / 2 * (force - moment / p["L"])

    def plant(self, v, omega, tau_R, tau_L):
        """(v', omega') of the reduced model (10) about C."""
        p = self.p
        v_dot = ((tau_R + tau_L) / p["R"] + p["m_a"] * p["d"] * omega ** 2) / self.m_v
        omega_dot = (p["L"] * (tau_R - tau_L) / p["R"] - p["m_a"] * p["d"] * v * omega) / self.I_v
        return v_dot, omega_dot

    @staticmethod
    def errors(s):
        x, y, phi, _, _, _, _, x_r, y_r, phi_r = s
        c, sn = np.cos(phi), np.sin(phi)
        return c * (x_r - x) + sn * (y_r - y), -sn * (x_r - x) + c * (y_r - y), phi_r - phi

    def rhs(self, t, s):
        x, y, phi, v, omega, _, _, x_r, y_r, phi_r = s
        _, _, tau_R, tau_L = self.law(t, *self.errors(s), v, omega)
        v_dot, omega_dot = self.plant(v, omega, tau_R, tau_L)
        v_r, omega_r = self.reference(t)[:2]
        L, R = self.p["L"], self.p["R"]
        return [v * np.cos(phi), v * np.sin(phi), omega, v_dot, omega_dot, (v + L * omega) / R,
                (v - L * omega) / R, v_r * np.cos(phi_r), v_r * np.sin(phi_r), omega_r]

    def run(self, start, t_final, step=1e-3):
        """Integrate from start = (x, y, phi, v, omega, x_r, y_r, phi_r); a Run."""
        x, y, phi, v, omega, x_r, y_r, phi_r = start
        s0 = [x, y, phi, v, omega, 0.0, 0.0, x_r, y_r, phi_r]
        sol = solve_ivp(self.rhs, (0.0, t_final), s0, method="DOP853", rtol=RTOL, atol=ATOL,
                        dense_output=True)
        assert sol.status == 0, sol.message
        return Run(self, sol.sol, np.linspace(0.0, t_final, round(t_final / step) + 1))

    def error_rhs(self, t, z):
        """The error system: (x_e, y_e, phi_e, v, omega)' (complex z allowed)."""
        x_e, y_e, phi_e, v, omega = z
        v_r, omega_r = self.reference(t)[:2]
        _, _, tau_R, tau_L = self.law(t, x_e, y_e, phi_e, v, omega)
        v_dot, omega_dot = self.plant(v, omega, tau_R, tau_L)
        return np.array([omega * y_e - v + v_r * np.cos(phi_e),
                         -omega * x_e + v_r * np.sin(phi_e), omega_r - omega, v_dot, omega_dot])

    def jacobian(self, t):
        """d(error_rhs)/dz at e = 0 (v = v_r, omega = omega_r), by complex steps."""
        v_r, omega_r = (float(np.real(value)) for value in self.reference(t)[:2])
        h = 1e-30
        # the five columns at once: column j is e = 0 stepped by i h along axis j
        z = np.array([0.0, 0.0, 0.0, v_r, omega_r])[:, None] + 1j * h * np.eye(5)
        return np.imag(self.error_rhs(t, z)) / h

    def floquet(self, period):
        """(spectral radius, slowest exponent log(radius) / period) of the linearised loop."""
        def variational(t, phi):
            return (self.jacobian(t) @ phi.reshape(5, 5)).ravel()
        sol = solve_ivp(variational, (0.0, period), np.eye(5).ravel(), method="DOP853",
                        rtol=1e-12, atol=1e-16)
        assert sol.status == 0, sol.message
        radius = float(max(abs(np.linalg.eigvals(sol.y[:, -1].reshape(5, 5)))))
        return radius, math.log(radius) / period


class Run:
    """A run's dense output and its key numbers, computed here."""

    def __init__(self, loop, solution, grid):
        self.loop, self.solution, self.t = loop, solution, grid

    def signals(self, times):
        times = np.atleast_1d(np.asarray(times, dtype=float))
        s = self.solution(times)
        x_e, y_e, phi_e = Loop.errors(s)
        phi_e = (phi_e + np.pi) % (2 * np.pi) - np.pi        # the heading error modulo 2 pi
        u1, u2, tau_R, tau_L = self.loop.law(times, *Loop.errors(s), s[3], s[4])
        return {"x_e": x_e, "y_e": y_e, "phi_e": phi_e, "u1": u1, "u2": u2, "tau_R": tau_R,
                "tau_L": tau_L}

    def at(self, name, time):
        return float(self.signals([time])[name][0])

    def extreme(self, name, t_max=None, largest=False):
        """(time, value) where |name| (largest: name itself) is largest: the grid's best point,
        then a grid of 2001 points across its two neighbouring intervals, twice."""
        grid = self.t[self.t <= (np.inf if t_max is None else t_max)]
        size = (lambda a: a) if largest else np.abs
        for _ in range(3):
            values = self.signals(grid)[name]
            i = int(np.argmax(size(values)))
            best = (float(grid[i]), float(values[i]))
            lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
            grid = np.linspace(lo, hi, 2001)
        return best

    def settle_time(self, position=0.02, heading=0.02):
        """The time after which the errors stay in the band, by bisection after the grid's last
        point outside it (None if the run ends outside)."""
        def margin(times):
            sig = self.signals(times)
            return np.maximum(np.hypot(sig["x_e"], sig["y_e"]) / position,
                              np.abs(sig["phi_e"]) / heading) - 1.0
        outside = np.flatnonzero(margin(self.t) >= 0)
        if outside.size == 0:
            return 0.0
        j = int(outside[-1])
        if j == len(self.t) - 1:
            return None
        lo, hi = self.t[j], self.t[j + 1]
        for _ in range(60):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if margin([mid])[0] >= 0 else (lo, mid)
        return (lo + hi) / 2

    def key_numbers(self):
        """Every key number a report of `ddmr run` has, by its key."""
        out = {}
        for name in ("tau_R", "tau_L"):
            out[f"{name}_0"] = self.at(name, 0.0)
            out[f"{name}_0p1"] = self.at(name, 0.1)
            when, value = self.extreme(name)
            out[f"max_abs_{name}"], out[f"max_abs_{name}_time"] = abs(value), when
        out["u1_0"], out["u2_0"] = self.at("u1", 0.0), self.at("u2", 0.0)
        for name in ("x_e", "y_e", "phi_e"):
            when, value = self.extreme(name)
            out[f"max_abs_{name}"], out[f"extreme_{name}"] = abs(value), value
            out[f"extreme_{name}_time"] = when
            out[f"final_abs_{name}"] = abs(self.at(name, self.t[-1]))
        out["tau_R_peak_time"], out["tau_R_peak"] = self.extreme("tau_R", t_max=0.5, largest=True)
        out["settle_time"] = self.settle_time()
        out["settle_time_1cm"] = self.settle_time(0.01, 0.01)
        out["settle_time_5mm"] = self.settle_time(0.005, 0.005)
        return out
