"""The paper's scenario of Sec. V, stated once: the reference and the initial conditions.

Sec. V gives the reference as v_r = 2, omega_r = 2 + sin t, with x_r' = v_r cos phi_r,
y_r' = v_r sin phi_r, phi_r' = omega_r, and "the initial pose [0, 0, 0]".  It does not say whose
pose that is, how fast the robot starts, or where the reference's heading starts (errata E39,
E44).  The main scenario of this project is the reading that reproduces every number Sec. V
quotes (reproduce/02_quoted_numbers.ipynb):

- the robot (its tracked point) at rest at the pose [0, 0, 0];
- the reference at the origin, with its heading the antiderivative of omega_r with no constant,
  phi_r(t) = 2 t - cos t, so that phi_r(0) = -1 rad while the robot starts at phi = 0.

Everything below is derived from V_R and OMEGA_R (SymPy expressions in ddmr.symbols.t); nothing
is typed twice.  A start is a Start record (the paper's by default); other readings (both poses at
[0, 0, 0], say) are other Starts, ddmr.reproduction.READINGS lists them.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import sympy as sp

from .checks import column, real
from .layout import POSE, REFERENCE_POSE, STATE_NAMES, VELOCITY, WHEEL_ANGLES, perturbed
from .symbols import t

__all__ = ["V_R", "OMEGA_R", "PHI_R", "POSE0", "VELOCITY0", "REFERENCE_POSE0", "T_FINAL",
           "Start", "paper_reference"]

#: Sec. V's reference speed v_r (m/s; the paper gives no units, erratum E39) ...
V_R = sp.Integer(2)
#: ... and its turning rate omega_r (rad/s).
OMEGA_R = 2 + sp.sin(t)
#: The reference heading: the antiderivative of omega_r, with no constant of integration.
PHI_R = sp.integrate(OMEGA_R, t)

#: The main scenario's start (Start's defaults): the robot's pose (x, y, phi) at t = 0 ...
POSE0 = (0.0, 0.0, 0.0)
#: ... its velocity (v, omega) ...
VELOCITY0 = (0.0, 0.0)
#: ... and the reference's pose (x_r, y_r, phi_r), its heading PHI_R(0) = -1 rad.
REFERENCE_POSE0 = (0.0, 0.0, float(PHI_R.subs(t, 0)))
#: Sec. V's figures run from 0 to 10 s.
T_FINAL = 10.0


@dataclasses.dataclass(frozen=True)
class Start:
    """Where a run starts at t = 0: the tracked point's pose, its velocity, the reference's pose.

    By default the paper's scenario as this project reads it (erratum E44): the robot at rest at
    [0, 0, 0], the reference at the origin with the heading phi_r(0) = -1 rad (POSE0, VELOCITY0,
    REFERENCE_POSE0).  The wheel angles start at 0.  Each entry is a finite number or, for
    ddmr.batch.simulate_batch, a 1-D array over runs; they are stored as tuples of floats (and
    read-only arrays).

    Attributes
    ----------
    pose : sequence of 3
        (x, y, phi) of the tracked point (m, m, rad).
    velocity : sequence of 2
        (v, omega) (m/s, rad/s).
    reference_pose : sequence of 3
        (x_r, y_r, phi_r) (m, m, rad).

    Raises
    ------
    ValueError
        Naming the field and entry, if a field has the wrong length or an entry is not finite.

    Examples
    --------
    >>> Start()
    Start(pose=(0.0, 0.0, 0.0), velocity=(0.0, 0.0), reference_pose=(0.0, 0.0, -1.0))
    >>> Start(pose=(0, 0.3, 0)).pose
    (0.0, 0.3, 0.0)
    >>> Start(velocity=(1.0, 0.0, 2.0))
    Traceback (most recent call last):
    ...
    ValueError: velocity must have 2 entries (v, omega), got (1.0, 0.0, 2.0)
    """

    pose: tuple = POSE0
    velocity: tuple = VELOCITY0
    reference_pose: tuple = REFERENCE_POSE0

    def __post_init__(self):
        for field, names in (("pose", POSE), ("velocity", VELOCITY),
                             ("reference_pose", REFERENCE_POSE)):
            object.__setattr__(self, field, _entries(field, getattr(self, field), names))

    @property
    def runs(self):
        """The number of runs the entries give: 1 when all are numbers, else the arrays' length
        (ValueError if two arrays differ in length)."""
        sizes = {np.size(e) for e in self.pose + self.velocity + self.reference_pose if np.ndim(e)}
        if len(sizes) > 1:
            raise ValueError(f"the start's arrays must all have the same number of runs, got "
                             f"{sorted(sizes)}")
        return sizes.pop() if sizes else 1

    def state(self):
        """{name: value} over STATE_NAMES (ddmr.layout) at t = 0, the wheel angles 0, each group
        passed through ddmr.layout.perturbed (the seam every integrator's start passes)."""
        values = {**dict(zip(POSE, perturbed(self.pose))),
                  **dict(zip(VELOCITY, perturbed(self.velocity))),
                  **dict.fromkeys(WHEEL_ANGLES, 0.0),
                  **dict(zip(REFERENCE_POSE, perturbed(self.reference_pose)))}
        return {name: values[name] for name in STATE_NAMES}


def _entries(field, value, names):
    """A field of Start as a tuple of finite floats or read-only 1-D arrays (ValueError)."""
    try:
        items = tuple(value)
    except TypeError:
        raise ValueError(f"{field} must be a sequence of {len(names)} numbers "
                         f"({', '.join(names)}), got {value!r}") from None
    if len(items) != len(names):
        raise ValueError(f"{field} must have {len(names)} entries ({', '.join(names)}), got {value!r}")
    entries = []
    for name, item in zip(names, items):
        entry = real(f"{field} {name}", column(f"{field} {name}", item), low=None)
        if isinstance(entry, np.ndarray):
            entry.flags.writeable = False
        entries.append(entry)
    return tuple(entries)

_SIGNALS = (V_R, OMEGA_R, sp.diff(V_R, t), sp.diff(OMEGA_R, t))
# Every constant made a Float (0 included), so the generated function returns floats.
_REFERENCE = sp.lambdify(t, tuple(sp.Float(e) if e.is_number else sp.N(e) for e in _SIGNALS),
                         modules="math")


def paper_reference(time):
    """Sec. V's reference at `time`: (v_r, omega_r, v_r', omega_r') = (2, 2 + sin t, 0, cos t).

    Generated from V_R and OMEGA_R.  Any callable t -> (v_r, omega_r, v_r', omega_r') can be
    used as a reference by ddmr.simulation (the protocol: ddmr.layout).

    Parameters
    ----------
    time : float
        The time t (s).

    Returns
    -------
    tuple of float
        (v_r, omega_r, v_r', omega_r') at t: m/s, rad/s, m/s^2, rad/s^2.

    Examples
    --------
    >>> import math
    >>> paper_reference(0.0)
    (2.0, 2.0, 0.0, 1.0)
    >>> [round(value, 3) for value in paper_reference(math.pi / 6)]
    [2.0, 2.5, 0.0, 0.866]
    """
    return _REFERENCE(time)
