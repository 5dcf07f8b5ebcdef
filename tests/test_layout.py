"""ddmr.layout: the closed loop's names stated once, and read by name everywhere else.

An AST scan of ddmr finds no positional unpacking (starred or not), indexing or slicing of the
state, the argument vector or a reference's values outside ddmr/layout.py; a reference that
returns a mapping (or anything but 4 finite numbers) gets one clear error in every entry point.
"""
import ast
import math
import pathlib
import re

import numpy as np
import pytest

from ddmr import layout

DDMR = pathlib.Path(layout.__file__).parent

#: The names of the state, the reference's values and the generated functions' arguments, and the
#: short forms ddmr has used for them (ph for phi, vv for v, om for omega, xr for x_r, ...): an
#: unpacking that binds two of these reads the layout by position.
VOCABULARY = {"x", "y", "phi", "v", "omega", "theta_R", "theta_L", "x_r", "y_r", "phi_r", "v_r",
              "omega_r", "v_r_dot", "omega_r_dot", "ph", "vv", "om", "xx", "yy", "xr", "yr", "phr",
              "om_r", "om_r_dot", "vr", "wr", "vrd", "wrd", "thR", "thL"}
#: What holds a state, an argument vector or a reference's values in ddmr's code (and did before
#: the layout was named): indexed or sliced by a constant, it is read by position.
CARRIERS = {"s", "s0", "state", "states", "robot", "ref", "kinematics", "law_outputs", "rates",
            "pose0", "velocity0", "reference_pose0"}
#: Names of ordered tuples of the layout (ddmr.layout's, and the ones they replaced).
LAYOUT_TUPLES = set(layout.__all__) | {"ARGS", "_NU_ARGS", "CONTROL_LAW_ARGS",
                                       "CONTROL_LAW_OUTPUTS"}


def _bare(name):
    return name.rstrip("_")


def _is_symbol_creation(value):
    """sp.symbols("x y") and dynamicsymbols("x y") make symbols named by their string."""
    return isinstance(value, ast.Call) and (getattr(value.func, "attr", None) or getattr(value.func, "id", None)) \
        in ("symbols", "dynamicsymbols")


def _names(target):
    for node in ast.walk(target):
        if isinstance(node, ast.Name):
            yield node.id


def _reads_a_reference(node):
    func = node.func if isinstance(node, ast.Call) else None
    name = getattr(func, "attr", None) or getattr(func, "id", None) or ""
    return "reference" in name


def findings(folder=DDMR, exempt=("layout",)):
    """['module:line: code'] for every positional reading of the layout in folder's modules."""
    found = []
    for path in sorted(pathlib.Path(folder).glob("*.py")):
        if path.stem in exempt:
            continue
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            targets, value = [], None
            if isinstance(node, ast.Assign):
                targets, value = node.targets, node.value
            elif isinstance(node, (ast.For, ast.comprehension)):
                targets, value = [node.target], node.iter
            for target in targets:
                if isinstance(target, (ast.Tuple, ast.List)) and not _is_symbol_creation(value) \
                        and not isinstance(value, (ast.Tuple, ast.List)):
                    bound = [n for n in _names(target) if _bare(n) in VOCABULARY]
                    if len(bound) >= 2 or (bound and _reads_a_reference(value)) \
                            or getattr(value, "id", None) in CARRIERS:
                        found.append(f"{path.stem}:{getattr(node, 'lineno', target.lineno)}: "
                                     f"{ast.unparse(target)} = {ast.unparse(value)}")
            if isinstance(node, ast.Subscript):
                index = node.slice
                constant = (isinstance(index, ast.Constant) and isinstance(index.value, int)) or (
                    isinstance(index, ast.Slice) and all(
                        part is None or isinstance(part, ast.Constant)
                        or (isinstance(part, ast.UnaryOp) and isinstance(part.operand, ast.Constant))
                        for part in (index.lower, index.upper)))
                holder = node.value
                name = getattr(holder, "id", None) or getattr(holder, "attr", None)
                if constant and (_reads_a_reference(holder) or name in CARRIERS
                                 or name in LAYOUT_TUPLES):
                    found.append(f"{path.stem}:{node.lineno}: {ast.unparse(node)}")
            if isinstance(node, (ast.Tuple, ast.List)):
                starred = [e.value for e in node.elts if isinstance(e, ast.Starred)]
                if any(getattr(v, "id", None) in CARRIERS or (isinstance(v, ast.Call) and getattr(
                        v.func, "id", getattr(v.func, "attr", None)) == "perturbed") for v in starred):
                    found.append(f"{path.stem}:{node.lineno}: {ast.unparse(node)}")
    return found


def test_no_module_reads_the_state_the_arguments_or_a_reference_by_position():
    found = findings()
    assert not found, ("read by position outside ddmr/layout.py (use ddmr.layout's names, "
                       "positions(), picker(), arguments()):\n  " + "\n  ".join(found))


def test_the_scan_finds_each_kind_of_positional_reading(tmp_path):
    (tmp_path / "sample.py").write_text(
        "x, y, ph, vv, om, _, _, xr, yr, phr = s\n"        # the state unpacked
        "v_r, om_r = reference_at(reference, t, s)[:2]\n"  # a reference's values sliced
        "a = ARGS[3]\n"                                     # the argument vector indexed
        "b = robot[:5]\n"                                   # a state block sliced
        "s0 = (*perturbed(pose0), 0.0)\n"                   # the state built by position
        "*head, phi_r = states\n")                          # starred
    assert len(findings(tmp_path)) == 7
    (tmp_path / "sample.py").write_text(
        "x_e, y_e, phi_e = (out[i] for i in pose_indices)\n"   # not the layout's names
        "x, y = a.x, a.y\n"                                    # parallel assignment by name
        "x, y, phi = dynamicsymbols('x y phi')\n"              # symbols named by their string
        "low, high = TOLERANCE_RANGE\n")
    assert findings(tmp_path) == []


def test_the_names_derive_from_one_statement():
    assert layout.STATE_NAMES == layout.ROBOT_STATE + layout.REFERENCE_POSE
    assert set(layout.ARGUMENTS) == (set(layout.STATE_NAMES) - set(layout.WHEEL_ANGLES)
                                     | set(layout.REFERENCE_VALUES))
    assert layout.ReferenceValues._fields == layout.REFERENCE_VALUES
    assert [layout.STAGE_OUTPUTS[i] for i in range(len(layout.STAGE_OUTPUTS))[layout.LAW]] == list(
        layout.LAW_OUTPUTS)
    # the generated functions take the layout's arguments first, by these very names
    import inspect

    from ddmr import numeric
    for backend in ("math", "numpy"):
        stage = numeric.loop_functions(backend=backend).stage
        assert tuple(inspect.signature(stage).parameters)[:12] == layout.ARGUMENTS


# --- a reference's values -------------------------------------------------------------------------

def _mapping(t):
    return {"v_r": 2.0, "omega_r": 2.0 + math.sin(t), "v_r_dot": 0.0, "omega_r_dot": math.cos(t)}


def _by_index(t):  # what the batch used to read by its keys: final x_r 0, phi_r -0.5
    return {0: 2.0, 1: 2.0, 2: 0.0, 3: 1.0}


def _entry_points():
    from ddmr.batch import simulate_batch
    from ddmr.simulation import simulate, simulate_sampled
    return {"simulate": simulate, "simulate_sampled": simulate_sampled,
            "simulate_batch": simulate_batch}


@pytest.mark.parametrize("entry", list(_entry_points()))
@pytest.mark.parametrize("reference", [_mapping, _by_index])
def test_a_reference_that_returns_a_mapping_is_refused_by_every_entry_point(entry, reference):
    # before: simulate_batch read {0: ..., 3: ...} by its keys (x_r 0 where a tuple gives 0.135),
    # simulate raised UnboundLocalError and simulate_sampled "unhashable type: 'slice'"
    with pytest.raises(ValueError, match=r"^reference must return 4 finite numbers \(v_r, omega_r, "
                                         r"v_r', omega_r'\), in that order, got a mapping"):
        _entry_points()[entry](reference=reference, t_final=0.5)


@pytest.mark.parametrize("entry", ["simulate", "simulate_sampled"])
def test_a_reference_that_turns_into_a_mapping_stops_the_run_naming_it(entry):
    def later(t):
        return (2.0, 2.0, 0.0, 1.0) if t < 0.25 else _mapping(t)
    with pytest.raises(layout.SimulationError, match=r"at t = 0\.25.*the reference returned a mapping"):
        _entry_points()[entry](reference=later, t_final=0.5)


def test_the_batch_refuses_a_reference_that_turns_into_a_mapping():
    def later(t):
        return (2.0, 2.0, 0.0, 1.0) if t < 0.25 else _mapping(t)
    with pytest.raises(ValueError, match=r"got a mapping .*at t = 0\.2[5-9]"):
        _entry_points()["simulate_batch"](reference=later, t_final=0.5)


@pytest.mark.parametrize("value, what", [
    ({2.0, 1.0, 0.0, 3.0}, "not a sequence"), ("2.0 2.0 0 1", "not a sequence"), (2.0, "not a sequence"),
    ((2.0, 2.0, 0.0), "3 values"), ((True, 2.0, 0.0, 1.0), "not a finite number"),
    (np.ones((2, 2)), "not a sequence"), ((2.0, math.inf, 0.0, 1.0), "not a finite number"),
])
def test_other_wrong_values_are_named(value, what):
    with pytest.raises(ValueError, match=re.escape(what)):
        layout.check_reference(lambda t: value)


@pytest.mark.parametrize("value", [(2, 2, 0, 1), [2.0, 2.0, 0.0, 1.0], np.array([2.0, 2.0, 0.0, 1.0]),
                                   layout.ReferenceValues(2.0, 2.0, 0.0, 1.0)])
def test_a_reference_may_return_any_sequence_of_four_numbers(value):
    values = layout.check_reference(lambda t: value)
    assert values == (2.0, 2.0, 0.0, 1.0) and values.omega_r_dot == 1.0
    assert layout.reference_at(lambda t: value, 0.0, [0.0] * 10).v_r == 2.0


# --- what ddmr reads from its environment ---------------------------------------------------------

def test_ddmr_reads_no_environment_variable_but_the_figures_folder():
    # before: ddmr.checks read DDMR_PERTURB_INITIAL_STATE (a test setting) at every integrator's
    # start, and ddmr.source_cache DDMR_CACHE, DDMR_CACHE_DIR and XDG_CACHE_HOME
    reads = []
    for path in sorted(DDMR.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Attribute) and node.attr in ("environ", "getenv", "putenv"):
                reads.append(f"{path.stem}: {ast.unparse(node)}")
    assert reads == ["plotting: os.environ"], reads
    assert "os.environ.get(OUTPUT_VARIABLE" in (DDMR / "plotting.py").read_text()


def test_a_start_beyond_the_state_limit_names_its_largest_entry():
    with pytest.raises(ValueError, match=r"initial state exceeds state_limit = 10: x_r = -20"):
        layout.check_start([0.0] * 7 + [-20.0, 0.0, 0.0], 10.0)
    with pytest.raises(ValueError, match=r"run 1 starts beyond state_limit = 10: v = 11"):
        layout.check_start(np.array([[0.0] * 10, [0.0] * 3 + [11.0] + [0.0] * 6]).T, 10.0)
    assert layout.describe(1.5, [0.0] * 9 + [math.nan], "why").endswith("(largest state phi_r = nan)")
