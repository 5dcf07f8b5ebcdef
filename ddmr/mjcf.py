"""The robot on a floor as MuJoCo needs it, built without MuJoCo: the contact settings, the
static loads and limits they imply, and the MJCF text of the model.

The model (build_mjcf), everything from the RobotParameters except what Table I does not give:

  base    a free body whose frame origin is C, the axle midpoint, at the axle height R; its
          centre of mass is A, a distance d ahead of C, at the height ContactSettings.height_A;
          mass m_a, inertia I_a about the vertical, roll_pitch_inertia() about the other two
  wheels  two hinged bodies at -L (right) and +L (left) on the axle, mass m_w, I_w about the
          axle and I_m about a diameter, each a sphere of radius R touching the floor in one
          point below its centre, as the paper's wheel does (a cylinder touches a plane along its
          rim, which MuJoCo turns into rim contacts whose scrubbing disturbs the yaw; cylinder
          and ellipsoid wheels hop under MuJoCo's own friction just as spheres do);
          motors tau_R, tau_L act between base and wheel, as the power
          tau_R theta_R' + tau_L theta_L' of ddmr.dynamics assumes
  caster  a massless, frictionless sphere on the base, caster_ahead ahead of C: A is ahead of
          C, so the robot rests on the wheels and this caster
  floor   a plane; the contacts have solref (time_constant, damping_ratio) and solimp

The wheel contacts carry MuJoCo's own friction, or none when ddmr applies Coulomb's law itself
(ContactSettings.coulomb_speed; ddmr.coulomb).  ddmr.contact_model compiles and runs the model.
"""
from __future__ import annotations

import dataclasses

from . import checks
from .parameters import robot_parameters

__all__ = ["GRAVITY", "ContactSettings", "roll_pitch_inertia", "traction_limit", "wheel_loads",
           "tip_acceleration", "build_mjcf", "WHEELS"]

#: Gravitational acceleration (m/s^2), the floor's normal load and MuJoCo's gravity.
GRAVITY = 9.81

#: The wheels' names in the model (wheel_R, theta_R, tau_R; wheel_L, ...), right first.
WHEELS = ("R", "L")


@dataclasses.dataclass(frozen=True)
class ContactSettings:
    """What the MJCF model needs beyond Table I (all SI units).

    friction        Coulomb friction coefficient of the wheel-floor contacts
    time_constant   contact time constant of solref (s); MuJoCo's default is 0.02
    damping_ratio   contact damping ratio of solref (1: critical)
    timestep        MuJoCo's step (s); time_constant must be at least 2 timestep, or MuJoCo
                    would silently raise it to that
    height_A        height of A, the base's centre of mass, above the floor (m)
    caster_ahead    distance of the caster's contact ahead of C (m)
    caster_radius   radius of the caster sphere (m)
    solimp          MuJoCo's impedance (dmin, dmax, width, midpoint, power); its default
    settle          time (s) the robot stands with zero torque before t = 0, so that the
                    contacts carry its weight when the run starts
    coulomb_speed   None: MuJoCo's own friction; a speed v_s (m/s): Coulomb's law regularized
                    at v_s, applied by ddmr (ddmr.coulomb)
    """

    friction: float = 20.0
    time_constant: float = 2e-4
    damping_ratio: float = 1.0
    timestep: float = 1e-4
    height_A: float = 0.0
    caster_ahead: float = 0.2
    caster_radius: float = 0.01
    solimp: tuple = (0.9, 0.95, 0.001, 0.5, 2.0)
    settle: float = 0.05
    coulomb_speed: float | None = None

    def __post_init__(self):
        for name in ("friction", "time_constant", "damping_ratio", "timestep", "caster_ahead",
                     "caster_radius"):
            checks.real(name, getattr(self, name), arrays=False)
        checks.real("height_A", self.height_A, strict=False, arrays=False)
        checks.real("settle", self.settle, strict=False, arrays=False)
        if self.time_constant < 2 * self.timestep * (1 - 1e-12):
            raise ValueError(f"time_constant must be >= 2 timestep = {2 * self.timestep:g} s "
                             f"(MuJoCo would raise it silently), got {self.time_constant!r}")
        if len(self.solimp) != 5:
            raise ValueError(f"solimp must be 5 numbers (dmin, dmax, width, midpoint, power), "
                             f"got {self.solimp!r}")
        for value in self.solimp:
            checks.real("solimp", value, arrays=False)
        if self.coulomb_speed is not None:
            checks.real("coulomb_speed", self.coulomb_speed, arrays=False)

    def replace(self, **changes):
        """A copy with some settings changed (validated again)."""
        return dataclasses.replace(self, **changes)


def roll_pitch_inertia(params):
    """The base's inertia about its roll and pitch axes through A: I_a / 2 each.

    Table I gives only I_a, about the vertical.  The base is taken as a flat plate, for which
    the perpendicular-axis theorem gives I_roll + I_pitch = I_a, and as square, so both halves
    are equal.
    """
    return params.I_a / 2


def traction_limit(params, friction):
    """mu m g R / 2 (N m): the torque a wheel can pass to the floor if it carries half the
    robot's weight (extensions/03_actuator_limits.ipynb)."""
    robot_parameters("params", params)
    return checks.real("friction", friction) * params.m * GRAVITY * params.R / 2


def wheel_loads(params, settings):
    """Static normal loads (N) on each driving wheel and on the caster, the robot at rest.

    Moments about the axle: the caster carries m_a g d / caster_ahead, the wheels the rest.
    """
    robot_parameters("params", params)
    caster = params.m_a * GRAVITY * params.d / settings.caster_ahead
    return (params.m * GRAVITY - caster) / 2, caster


def tip_acceleration(params, height_A):
    """The largest forward acceleration of C (m/s^2) at which the caster stays on the floor.

    Angular momentum about the line through the wheel contacts, the base level and the wheels
    rolling: (m_a h + 2 m_w R + 2 I_w / R) v' = m_a g d - caster_ahead N_caster, so N_caster >= 0
    needs v' <= m_a g d / (m_a h + 2 m_w R + 2 I_w / R), with h the height of A.  Beyond it the
    robot pitches back onto its wheels ("wheelie"), which the planar model cannot do.
    """
    robot_parameters("params", params)
    h = checks.real("height_A", height_A, strict=False)
    return params.m_a * GRAVITY * params.d / (params.m_a * h + 2 * params.m_w * params.R
                                              + 2 * params.I_w / params.R)


def _check_settings(settings):
    checks.of_type("settings", settings, ContactSettings, "such as ContactSettings(friction=0.5)")


def _fmt(*values):
    return " ".join(repr(float(v)) for v in values)


def build_mjcf(params, settings=ContactSettings()):
    """The MJCF text of the robot on its floor (see the module docstring)."""
    robot_parameters("params", params)
    _check_settings(settings)
    p, s = params, settings
    if s.caster_radius > p.R:
        raise ValueError(f"caster_radius must be <= R = {p.R!r} (the caster hangs below the "
                         f"axle), got {s.caster_radius!r}")
    i_rp = roll_pitch_inertia(p)
    solref, solimp = _fmt(s.time_constant, s.damping_ratio), _fmt(*s.solimp)
    contact = f'solref="{solref}" solimp="{solimp}"'
    wheels = ""
    for name, side in (("R", -1.0), ("L", 1.0)):
        wheels += f"""
      <body name="wheel_{name}" pos="{_fmt(0.0, side * p.L, 0.0)}">
        <joint name="theta_{name}" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="{_fmt(p.m_w)}" diaginertia="{_fmt(p.I_m, p.I_w, p.I_m)}"/>
        <geom name="wheel_{name}" type="sphere" size="{_fmt(p.R)}" contype="0" conaffinity="0"/>
      </body>"""
    mu = _fmt(s.friction, s.friction, 0.0, 0.0, 0.0)
    wheel_contact = f'condim="3" friction="{mu}"' if s.coulomb_speed is None else 'condim="1"'
    return f"""<mujoco model="ddmr">
  <option timestep="{_fmt(s.timestep)}" integrator="implicitfast" cone="elliptic"
          gravity="{_fmt(0.0, 0.0, -GRAVITY)}"/>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 1" contype="0" conaffinity="0"/>
    <body name="base" pos="{_fmt(0.0, 0.0, p.R)}">
      <freejoint name="base"/>
      <inertial pos="{_fmt(p.d, 0.0, s.height_A - p.R)}" mass="{_fmt(p.m_a)}"
                diaginertia="{_fmt(i_rp, i_rp, p.I_a)}"/>
      <geom name="caster" type="sphere" size="{_fmt(s.caster_radius)}"
            pos="{_fmt(s.caster_ahead, 0.0, s.caster_radius - p.R)}" contype="0" conaffinity="0"/>{wheels}
    </body>
  </worldbody>
  <contact>
    <pair geom1="wheel_R" geom2="floor" {wheel_contact} {contact}/>
    <pair geom1="wheel_L" geom2="floor" {wheel_contact} {contact}/>
    <pair geom1="caster" geom2="floor" condim="1" {contact}/>
  </contact>
  <actuator>
    <motor name="tau_R" joint="theta_R"/>
    <motor name="tau_L" joint="theta_L"/>
  </actuator>
</mujoco>
"""
