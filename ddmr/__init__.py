"""ddmr: the model, controller and simulation of Mao and Dai's two-wheeled robot.

The entry points and the records they take are importable from ddmr itself, each
loaded on first use (a derivation that needs only the symbolic model does not
import SciPy, and nothing but the MuJoCo closed loop needs MuJoCo):

>>> import ddmr
>>> sim = ddmr.simulate()        # Sec. V's main scenario, Table I
>>> round(ddmr.key_numbers(sim)["tau_L_0"]["value"], 3)
6.726
>>> printed = ddmr.simulate(loop=ddmr.LoopConfig(law="printed"))

  simulate, simulate_sampled,    one closed loop (ddmr.simulation), with options
  evaluate, Simulation,          of solve_ivp (Solver) and of the sampled law
  Solver, Sampling               (Sampling)
  simulate_batch, BatchResult,   many closed loops at once (ddmr.batch), with the
  FixedStep, Torques             steps (FixedStep) and the torques' limit (Torques)
  Start                          where a run starts: poses, speed (ddmr.scenario)
  LoopConfig                     the law, error pose, plant point (ddmr.codegen)
  SimulationError                a run that blew up or was given up (ddmr.layout)
  key_numbers                    the numbers Sec. V is compared on (ddmr.summary)
  settle_time                    when a run settles (ddmr.metrics)
  closed_loop_run                the closed loop in MuJoCo (ddmr.contact_model)
  TABLE_I, RobotParameters       the robot and its gains (ddmr.parameters)

Every formula and number the notebooks use lives here once.  The modules, ground
floor first (each imports only modules above it in this list):

files             atomic file writes: a temporary file, renamed onto the target
checks            input checks (ValueError naming the argument, TypeError a type)
formatting        numbers rounded to significant figures, as printed and published
layout            the loop's state, reference values, generated code's arguments
parameters        Table I (TABLE_I), RobotParameters, the one robot check
symbols           the SymPy symbols shared by every derivation
scenario          Sec. V's reference and start (Start), stated once
expressions       a reference given by expressions of t, read by a whitelist grammar
paper             the numbers and shapes Sec. V quotes, typed once as printed
kinematics        positions, constraints Lambda (4), velocity maps S (6), A or C
dynamics          Lagrange's equations (8)-(9), reduced model (10), torque law (11)
control           error pose (14)-(15), backstepping law (16)-(29)
point_a_control   a law under which the paper's point A tracks (beyond the paper)
display           derivations shown as LaTeX; where two expressions differ
calculus          identities modulo sin^2 + cos^2 = 1, derivatives along (15)
tableaus          Runge-Kutta tableaus (DOP853, RK4), their sources, the one step
codegen           the loop's configurations and generated code, and its hash
generated         the loop's generated functions, written by codegen (never edited)
numeric           the one numeric layer: the model and the law as fast functions
kernel            the compiled batch: the generated kernel compiled by Numba (optional)
coulomb           the wheels' regularised Coulomb friction, implicit over a step
simulation        one closed-loop run: simulate(), simulate_sampled(), evaluate()
robot_file        the reader's robot file (TOML): robot, gains, reference, start
stability         the loop near e = 0: its monodromy matrix, Floquet multipliers
region            the strict Lyapunov function near e = 0 and the region it proves
metrics           run metrics: extremes, settling times
batch             many closed loops at once, as numpy arrays
summary           the key numbers of a run: units, definitions, the paper's values
reproduction      the comparison with Sec. V: readings, verdicts, tables
plotting          one figure style, deterministic SVG/PNG saving, where files go
figures           Figs 3-9 and the comparison figures (imports matplotlib)
animation         the robot to scale, moving: a byte-stable GIF (matplotlib)
schematic         the robot from ddmr's geometry: the lost Fig. 1 (matplotlib)
mjcf              the robot on a floor for MuJoCo, without MuJoCo
study             many runs in chunks, each reduced to a study's numbers (Dask optional)
contact_model     the robot in MuJoCo (imports mujoco; import it explicitly)
verdicts          a robot's verdicts: stability hypotheses, torques, friction, settling
report            a robot's report: its run, key numbers, figures and verdicts
explorer          sliders over a robot's gains, heading error and mu (ipywidgets)
cli               the command line: ddmr run [ROBOT.toml] --out DIR
__main__          python -m ddmr: the command line
"""
import importlib
import pathlib


def _source_stats():
    """{file name: (size, modification time)} of ddmr's modules, as they are on disk now."""
    return {path.name: (info.st_size, info.st_mtime_ns)
            for path in pathlib.Path(__file__).parent.glob("*.py") for info in [path.stat()]}


#: ddmr's modules as this process imported them (every submodule is imported after this
#: package): ddmr.codegen trusts ddmr/generated.py, and writes it, only while they are unchanged.
_IMPORTED_SOURCES = _source_stats()

from .parameters import TABLE_I, RobotParameters  # noqa: E402

#: The entry points re-exported here: name -> the module that defines it (loaded on first use).
ENTRY_POINTS = {
    "simulate": "simulation", "simulate_sampled": "simulation", "evaluate": "simulation",
    "Simulation": "simulation", "Solver": "simulation", "Sampling": "simulation",
    "simulate_batch": "batch", "BatchResult": "batch", "FixedStep": "batch", "Torques": "batch",
    "Start": "scenario", "LoopConfig": "codegen", "SimulationError": "layout",
    "key_numbers": "summary", "settle_time": "metrics", "closed_loop_run": "contact_model",
}

__all__ = ["TABLE_I", "RobotParameters", *ENTRY_POINTS]


def __getattr__(name):
    # Entry points and submodules load on first use (`ddmr.simulate()`, `ddmr.batch`, or
    # `from ddmr import simulate_batch`).  No submodule is named like an entry point, so importing
    # one never rebinds an entry point's name to a module.
    if name in ENTRY_POINTS:
        return getattr(importlib.import_module(f"{__name__}.{ENTRY_POINTS[name]}"), name)
    if name == "__version__":  # pyproject.toml's, as installed (read on first use)
        return importlib.import_module("importlib.metadata").version(__name__)
    if not name.startswith("_") and (pathlib.Path(__file__).parent / f"{name}.py").is_file():
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))
