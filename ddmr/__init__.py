"""ddmr: the model, controller and simulation of Mao and Dai's two-wheeled robot.

The entry points are importable from ddmr itself, each loaded on first use (a
derivation that needs only the symbolic model does not import SciPy, and nothing
but the MuJoCo closed loop needs MuJoCo):

>>> import ddmr
>>> sim = ddmr.simulate()        # Sec. V's main scenario, Table I
>>> round(ddmr.key_numbers(sim)["tau_L_0"]["value"], 3)
6.726

  simulate, simulate_sampled,    one closed loop (ddmr.simulation)
  evaluate, Simulation
  simulate_batch, BatchResult    many closed loops at once (ddmr.batch)
  key_numbers                    the numbers Sec. V is compared on (ddmr.summary)
  settle_time                    when a run settles (ddmr.metrics)
  closed_loop_run                the closed loop in MuJoCo (ddmr.contact_model)
  TABLE_I, RobotParameters       the robot and its gains (ddmr.parameters)

Every formula and number the notebooks use lives here once.  The modules, ground
floor first (each imports only modules above it in this list):

files             atomic file writes: a temporary file, renamed onto the target
checks            input checks (ValueError naming the argument)
formatting        numbers rounded to significant figures, as printed and published
parameters        Table I (TABLE_I) and the RobotParameters dataclass
symbols           the SymPy symbols shared by every derivation
scenario          Sec. V's reference and initial conditions, stated once
expressions       a reference given by expressions of t, read by a whitelist grammar
paper             the numbers and shapes Sec. V quotes, typed once as printed
kinematics        positions, constraints Lambda (4), velocity maps S (6), A or C
dynamics          Lagrange's equations (8)-(9), reduced model (10), torque law (11)
control           error pose (14)-(15), backstepping law (16)-(29)
point_a_control   a law under which the paper's point A tracks (beyond the paper)
display           derivations shown as LaTeX; where two expressions differ
calculus          identities modulo sin^2 + cos^2 = 1, derivatives along (15)
tableaus          Runge-Kutta tableaus (DOP853, RK4), their sources, the one step
loop_expressions  the loop's expressions in plain symbols, their argument order
source_cache      the disk cache of generated source: where, whose, read, written
numeric           the one numeric layer: model and law as fast functions, cached
closed_loop       one closed-loop run: its record (Simulation), its shared checks
simulation        the loop integrated: simulate(), simulate_sampled(), evaluate()
robot_file        the reader's robot file (TOML): robot, gains, reference, start
stability         the loop near e = 0: its monodromy matrix, Floquet multipliers
metrics           run metrics: extremes, settling times
batch_inputs      simulate_batch's arguments checked: parameters, initial states
batch             many closed loops at once, as numpy arrays
summary           the key numbers of a run: units, definitions, the paper's values
reproduction      the comparison with Sec. V: readings, verdicts, tables
plotting          one figure style, deterministic SVG/PNG saving, atomic writes
figure_parts      what every figure shares: Sec. V's marks, one legend, limits
figures           Figs 3-9 and the comparison figures (imports matplotlib)
animation         the robot to scale, moving: a byte-stable GIF (matplotlib)
schematic         the robot from ddmr's geometry: the lost Fig. 1 (matplotlib)
mjcf              the robot on a floor for MuJoCo, without MuJoCo
coulomb           the wheels' regularised Coulomb friction, implicit over a step
contact_model     the robot in MuJoCo (imports mujoco; import it explicitly)
verdicts          a robot's verdicts: stability hypotheses, torques, friction, settling
report            a robot's report: its run, key numbers, figures and verdicts
cli               the command line: ddmr run [ROBOT.toml] --out DIR
__main__          python -m ddmr: the command line
"""
import importlib
import pathlib

from .parameters import TABLE_I, RobotParameters

#: The entry points re-exported here: name -> the module that defines it (loaded on first use).
ENTRY_POINTS = {
    "simulate": "simulation", "simulate_sampled": "simulation", "evaluate": "simulation",
    "Simulation": "simulation", "simulate_batch": "batch", "BatchResult": "batch",
    "key_numbers": "summary", "settle_time": "metrics", "closed_loop_run": "contact_model",
}

__all__ = ["TABLE_I", "RobotParameters", *ENTRY_POINTS]


def __getattr__(name):
    # Entry points and submodules load on first use (`ddmr.simulate()`, `ddmr.batch`, or
    # `from ddmr import simulate_batch`).  No submodule is named like an entry point, so importing
    # one never rebinds an entry point's name to a module.
    if name in ENTRY_POINTS:
        return getattr(importlib.import_module(f"{__name__}.{ENTRY_POINTS[name]}"), name)
    if not name.startswith("_") and (pathlib.Path(__file__).parent / f"{name}.py").is_file():
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))
