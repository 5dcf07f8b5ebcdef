"""Robot parameters and controller gains: the paper's Table I (TABLE_I), held once.

Only the primary quantities of Table I are stored.  Everything the paper derives from them (the
total mass m, the "auxiliary moment of inertia" I, the moment of inertia about C) is computed
here, never typed.
"""
from __future__ import annotations

import dataclasses
import math

from .checks import of_type, real

__all__ = ["RobotParameters", "TABLE_I", "robot_parameters"]

# Fields that must be finite and > 0 (d is the one length allowed to be 0).
_POSITIVE = ("m_a", "m_w", "I_a", "I_m", "I_w", "L", "R", "k1", "k2", "k3", "k4")
_NON_NEGATIVE = ("d",)

_UNITS = {
    "m_a": "kg", "m_w": "kg", "I_a": "kg m^2", "I_m": "kg m^2", "I_w": "kg m^2",
    "L": "m", "d": "m", "R": "m", "k1": "1/s", "k2": "1/s", "k3": "1/s", "k4": "1/s",
}


@dataclasses.dataclass(frozen=True)
class RobotParameters:
    """Physical parameters of the differential-drive robot and the four gains (SI units).

    Every field is stored as a float; m, I and I_C are derived from them.

    Attributes
    ----------
    m_a : float
        Mass of the base (without wheels), kg; its centre of mass is point A.
    m_w : float
        Mass of each driving wheel with its actuator, kg.
    I_a : float
        Moment of inertia of the base about the vertical axis through A, kg m^2.
    I_m : float
        Moment of inertia of each wheel (with actuator) about a wheel diameter, kg m^2.
    I_w : float
        Moment of inertia of each wheel (with motor) about the wheel axis, kg m^2.
    L : float
        Half the distance between the driving wheels, m.
    d : float
        Distance from C (the axle midpoint) forward to A, m; the one length that may be 0.
    R : float
        Wheel radius, m.
    k1, k2, k3, k4 : float
        Controller gains of (18) and (26), 1/s.

    Raises
    ------
    ValueError
        If a field is not one finite real number > 0 (d: >= 0; an array is refused), naming it,
        or if a derived quantity would overflow.

    Examples
    --------
    >>> import dataclasses
    >>> TABLE_I.m, round(TABLE_I.I, 4), TABLE_I.unit("I_a")
    (11.0, 0.4136, 'kg m^2')
    >>> round(dataclasses.replace(TABLE_I, d=0.0).I, 4)    # A on the axle
    0.412
    >>> dataclasses.replace(TABLE_I, R=-0.025)
    Traceback (most recent call last):
    ...
    ValueError: R must be > 0, got -0.025
    """

    m_a: float
    m_w: float
    I_a: float
    I_m: float
    I_w: float
    L: float
    d: float
    R: float
    k1: float
    k2: float
    k3: float
    k4: float

    def __post_init__(self):
        for name in _POSITIVE + _NON_NEGATIVE:
            # any real number (int, float, numpy's, Fraction) is stored as a float; one robot
            # holds no arrays (ddmr.batch takes fields over runs as a mapping of arrays)
            object.__setattr__(self, name, real(name, getattr(self, name), strict=name in _POSITIVE,
                                                arrays=False))
        for name in ("m", "I", "I_C"):   # the derived quantities the model is built from
            try:
                derived = getattr(self, name)
            except OverflowError:
                derived = math.inf
            if not math.isfinite(derived):
                raise ValueError(f"the derived {name} would overflow with these parameters "
                                 f"({self.as_dict()!r})")

    @property
    def m(self) -> float:
        """Total mass m = m_a + 2 m_w, kg (Table I: 11 kg).

        Examples
        --------
        >>> TABLE_I.m
        11.0
        """
        return self.m_a + 2 * self.m_w

    @property
    def I(self) -> float:  # noqa: E743 - the paper's symbol
        """The paper's "auxiliary moment of inertia" about the vertical through A, kg m^2.

        I = I_a + 2 m_w (d^2 + L^2) + 2 I_m: the base about A, each wheel as a point mass at
        distance sqrt(d^2 + L^2) from A, and each wheel turning about its diameter (derived in
        derivations/02_dynamics_about_A.ipynb).

        Examples
        --------
        >>> round(TABLE_I.I, 4)          # Table I prints 0.4136
        0.4136
        """
        return self.I_a + 2 * self.m_w * (self.d**2 + self.L**2) + 2 * self.I_m

    @property
    def I_C(self) -> float:
        """Moment of inertia of the robot (without wheel spin) about the vertical through C, kg m^2.

        I_C = I_a + m_a d^2 + 2 m_w L^2 + 2 I_m  (= I + m d^2 - 4 m_w d^2).

        Examples
        --------
        >>> round(TABLE_I.I_C, 4)
        0.428
        """
        return self.I_a + self.m_a * self.d**2 + 2 * self.m_w * self.L**2 + 2 * self.I_m

    def as_dict(self) -> dict:
        """The primary fields by name (what a symbolic substitution needs).

        Returns
        -------
        dict
            ``{field: float}`` for the twelve fields, in Table I's order.

        Examples
        --------
        >>> list(TABLE_I.as_dict())[:3], TABLE_I.as_dict()["R"]
        (['m_a', 'm_w', 'I_a'], 0.025)
        """
        return dataclasses.asdict(self)

    @staticmethod
    def unit(name: str) -> str:
        """The SI unit of a field (gains: the paper prints "Non"; see paper_errata.md).

        Parameters
        ----------
        name : str
            A field of RobotParameters.

        Returns
        -------
        str
            Its unit, such as ``"kg m^2"``.

        Raises
        ------
        KeyError
            If name is not a field.

        Examples
        --------
        >>> RobotParameters.unit("L"), RobotParameters.unit("k1")
        ('m', '1/s')
        """
        return _UNITS[name]


TABLE_I = RobotParameters(
    m_a=10.0, m_w=0.5, I_a=0.4, I_m=0.001, I_w=0.001,
    L=0.1, d=0.04, R=0.025,
    k1=5.0, k2=10.0, k3=10.0, k4=10.0,
)
"""Table I of the paper, primary entries only, as a RobotParameters.

The paper's derived entries, m (11 kg) and I (0.4136 kg m^2), are RobotParameters.m and .I,
computed from these; its doctests show them.
"""


def robot_parameters(name, value):
    """value, if it is a RobotParameters: the one check of a robot argument in ddmr.

    Parameters
    ----------
    name : str
        The argument, for the message.
    value : object
        The value to check.

    Returns
    -------
    RobotParameters
        value, unchanged.

    Raises
    ------
    TypeError
        Naming `name` and the value, if value is of another type (as NumPy and SciPy raise for
        an argument of the wrong type).

    Examples
    --------
    >>> robot_parameters("params", TABLE_I) is TABLE_I
    True
    >>> robot_parameters("params", {"k1": 5})
    Traceback (most recent call last):
    ...
    TypeError: params must be a RobotParameters (such as ddmr.TABLE_I, or dataclasses.replace(ddmr.TABLE_I, k1=...)), got {'k1': 5}
    """
    return of_type(name, value, RobotParameters,
                   "such as ddmr.TABLE_I, or dataclasses.replace(ddmr.TABLE_I, k1=...)")
