"""ddmr.codegen and the committed ddmr/generated.py: the module is what the generator writes from
today's sources; a process uses it only while the sources it imported are the ones hashed, else
it builds the same functions in memory; nothing but the generator writes code, and the generator
refuses to write when a source changed since its process imported ddmr.
"""
import inspect
import os
import pathlib
import shutil
import subprocess
import sys
import textwrap

import pytest

from ddmr import codegen, generated, numeric

ROOT = pathlib.Path(__file__).resolve().parent.parent
DDMR = ROOT / "ddmr"
#: An edit of the law (27): u2's sin(phi_e) doubled.  It keeps the run bounded, so that the run
#: after it gives a number, not an error: x_e(2 s) = -0.002177 instead of -0.002135.
PRISTINE = "(u2, sp.sin(phi_e) + time_derivative(e5_expr) + k4 * e5_expr)"
EDITED = "(u2, 2 * sp.sin(phi_e) + time_derivative(e5_expr) + k4 * e5_expr)"
X_E_2S = "from ddmr import simulate; print(round(float(simulate(t_final=2.0).x_e[-1]), 6))"


def _copy(tmp_path):
    """A copy of ddmr (with the committed generated.py) in tmp_path, importable from there."""
    shutil.copytree(DDMR, tmp_path / "ddmr", ignore=shutil.ignore_patterns("__pycache__"))
    return tmp_path


def _python(root, code):
    env = dict(os.environ, PYTHONPATH=str(root), PYTHONDONTWRITEBYTECODE="1")
    result = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], cwd=root, env=env,
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr[-3000:]
    return result.stdout.strip().splitlines()


def _files(root):
    return sorted(str(p.relative_to(root)) for p in root.rglob("*")
                  if "__pycache__" not in p.parts)


def test_the_committed_module_is_current_in_this_checkout():
    assert codegen.current(), "ddmr/generated.py is stale: run make generate"
    assert generated.SOURCES == codegen.sources() and generated.SOURCE_HASH == codegen.source_hash()
    assert numeric.loop_functions().stage is generated.stage_corrected_corrected_C_numpy


@pytest.mark.slow   # the symbolic build of every configuration: about 25 s
def test_the_generator_writes_the_committed_module_again():
    assert codegen.module_text() == (ROOT / "ddmr" / "generated.py").read_text(), (
        "ddmr/generated.py is not what the generator writes from today's sources: run make generate")


@pytest.mark.slow   # two configurations built from the symbolic model
@pytest.mark.parametrize("config", [codegen.LoopConfig("printed", "printed", "A"),
                                    codegen.LoopConfig("point_A")])
def test_a_build_in_memory_is_the_committed_source(config):
    # one configuration at a time, each role generated for it alone (no sharing between
    # configurations): the roles' dependencies (ROLES) name what each function depends on
    for backend in codegen.BACKENDS:
        for role in codegen.ROLES:
            source = codegen.function_source(role, config, backend)
            name = codegen.function_name(role, config, backend)
            if source is None:
                assert not hasattr(generated, name), name
                continue
            assert source.rstrip() == inspect.getsource(getattr(generated, name)).rstrip(), name


@pytest.mark.slow   # three fresh processes importing SymPy
def test_a_process_whose_sources_changed_under_it_writes_no_code_for_others(tmp_path):
    # before (the disk cache keyed by the files on disk): a process that imported an edited
    # control.py, reverted before its first simulation, cached the edited law's code under the
    # pristine files' key, and every later process got x_e(2 s) = -0.002177 instead of -0.002135
    root = _copy(tmp_path)
    control = root / "ddmr" / "control.py"
    assert PRISTINE in control.read_text()
    before = (root / "ddmr" / "generated.py").read_bytes()
    first = _python(root, f"""
        import pathlib
        control = pathlib.Path({str(control)!r})
        pristine = control.read_text()
        control.write_text(pristine.replace({PRISTINE!r}, {EDITED!r}))
        import ddmr.numeric                      # the edited sources imported
        control.write_text(pristine)             # and reverted before the first simulation
        from ddmr import codegen
        print(codegen.current())
        {X_E_2S}
        try:
            codegen.write()
        except RuntimeError as error:
            print(error)
        """)
    assert first[:2] == ["False", "-0.002177"]     # built in memory from what it imported
    assert "not written: control changed since this process imported ddmr" in first[2]
    assert (root / "ddmr" / "generated.py").read_bytes() == before
    assert _python(root, f"from ddmr import codegen; print(codegen.current())\n{X_E_2S}") == [
        "True", "-0.002135"]


@pytest.mark.slow   # a fresh process importing SymPy, and the symbolic build
def test_an_edited_ddmr_builds_its_own_functions_in_memory_and_writes_nothing(tmp_path):
    root = _copy(tmp_path)
    control = root / "ddmr" / "control.py"
    control.write_text(control.read_text().replace(PRISTINE, EDITED))
    files = _files(root)
    assert _python(root, f"from ddmr import codegen; print(codegen.current())\n{X_E_2S}") == [
        "False", "-0.002177"]
    assert _files(root) == files


@pytest.mark.slow   # a fresh process; the generator's symbolic build is replaced by a stub
def test_the_generator_refuses_a_source_edited_while_it_generates(tmp_path):
    root = _copy(tmp_path)
    before = (root / "ddmr" / "generated.py").read_bytes()
    out = _python(root, """
        import pathlib
        from ddmr import codegen

        def editing(hash_=None):            # an edit lands while the module is generated
            path = pathlib.Path(codegen.__file__).with_name("kinematics.py")
            path.write_text(path.read_text() + "\\n")
            return "text"
        codegen.module_text = editing
        try:
            codegen.write()
        except RuntimeError as error:
            print(error)
        """)
    assert "not written: kinematics changed" in out[0]
    assert (root / "ddmr" / "generated.py").read_bytes() == before
    assert not [p for p in (root / "ddmr").iterdir() if p.name.startswith(".generated")]


def test_the_command_line_says_whether_the_module_is_current(tmp_path):
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    check = subprocess.run([sys.executable, "-m", "ddmr.codegen", "--check"], cwd=ROOT, env=env,
                           capture_output=True, text=True, timeout=300)
    assert check.returncode == 0 and "is current" in check.stdout
    wrong = subprocess.run([sys.executable, "-m", "ddmr.codegen", "--write"], cwd=ROOT, env=env,
                           capture_output=True, text=True, timeout=300)
    assert wrong.returncode == 2 and "usage: python -m ddmr.codegen [--check]" in wrong.stderr


def test_the_hash_covers_every_module_the_generator_imports_and_sympy():
    assert {"codegen", "layout", "control", "dynamics", "kinematics", "point_a_control",
            "symbols"} <= set(codegen.sources())
    assert "generated" not in codegen.sources() and "simulation" not in codegen.sources()
    assert codegen.source_hash() != codegen.source_hash(("codegen",))


def test_the_kernels_stage_is_the_stage_with_cos_and_sin_of_phi_and_phi_r_given_bit_for_bit():
    import math
    import random
    rng = random.Random(3)
    for config in codegen.configurations():
        stage = getattr(generated, codegen.function_name("stage", config, "math"))
        given = getattr(generated, codegen.function_name("kernel_stage", config, "math"))
        names = list(inspect.signature(stage).parameters)
        expected = names[:]
        for angle in ("phi_r", "phi"):
            at = expected.index(angle) + 1
            expected[at:at] = [f"cos_{angle}", f"sin_{angle}"]
        assert list(inspect.signature(given).parameters) == expected, config
        for _ in range(20):
            values = {name: rng.uniform(0.1, 2.0) for name in names}
            for angle in ("phi", "phi_r"):
                values[f"cos_{angle}"] = math.cos(values[angle])
                values[f"sin_{angle}"] = math.sin(values[angle])
            assert given(**values) == stage(*(values[name] for name in names)), config
        body = inspect.getsource(given).split("\n", 1)[1]
        assert "(phi)" not in body and "(phi_r)" not in body, config
