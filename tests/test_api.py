"""The public face: `import ddmr; ddmr.simulate()` runs the paper's scenario; the entry points
load on first use (no SciPy for `import ddmr`, no MuJoCo but for the MuJoCo closed loop); every
module declares __all__, and every name in it exists."""
import ast
import importlib
import importlib.util
import pathlib
import subprocess
import sys

import pytest

import ddmr

DDMR = pathlib.Path(ddmr.__file__).parent
MODULES = sorted(p.stem for p in DDMR.glob("*.py") if p.stem != "__init__")
#: Modules of other branches that have no __all__ yet (the lead adds it at merge).
WITHOUT_ALL: set = set()  # every module declares __all__


def test_the_entry_points_are_the_functions_not_modules():
    from ddmr import batch, contact_model, metrics, simulation, summary
    assert ddmr.simulate is simulation.simulate and ddmr.simulate_sampled is simulation.simulate_sampled
    assert ddmr.simulate_batch is batch.simulate_batch and ddmr.key_numbers is summary.key_numbers
    assert ddmr.settle_time is metrics.settle_time
    assert ddmr.closed_loop_run is contact_model.closed_loop_run
    assert set(ddmr.ENTRY_POINTS) <= set(ddmr.__all__) and set(ddmr.ENTRY_POINTS) <= set(dir(ddmr))


def test_import_ddmr_loads_neither_scipy_nor_mujoco():
    # (that ddmr.closed_loop_run then is contact_model's, MuJoCo loaded, is the test above)
    code = "import sys, ddmr; assert not {'scipy', 'sympy', 'mujoco'} & set(sys.modules)"
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


@pytest.mark.slow  # a fresh interpreter importing SymPy and SciPy: about 5 s
def test_the_batch_entry_point_loads_neither_mujoco_nor_sympy_physics():
    # sympy.physics imports its units on first use: about 0.1 s of CPU that a run has no need of
    code = ("import sys, ddmr; ddmr.simulate_batch; ddmr.simulate; import ddmr.calculus; "
            "loaded = sorted(m for m in sys.modules if m == 'mujoco' or m.startswith('sympy.physics')); "
            "assert not loaded, loaded")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'simulat'"):
        ddmr.simulat


@pytest.mark.parametrize("module", MODULES)
def test_every_module_declares_what_it_exports(module):
    tree = ast.parse((DDMR / f"{module}.py").read_text())
    declared = [n for n in tree.body if isinstance(n, ast.Assign)
                and any(isinstance(t, ast.Name) and t.id == "__all__" for t in n.targets)]
    if module in WITHOUT_ALL:
        pytest.skip(f"ddmr.{module} is another branch's (no __all__ yet)")
    assert declared, f"ddmr.{module} has no __all__"
    imported = importlib.import_module(f"ddmr.{module}")
    missing = [name for name in imported.__all__ if not hasattr(imported, name)]
    assert not missing, f"ddmr.{module}.__all__ names {missing}, which it does not define"


def test_the_book_has_an_api_page_for_every_module_in_floor_order():
    """book/api.md's toctree lists one page per module of the map (ddmr/__init__.py), in its
    order, and each page documents its own module."""
    import re

    from test_architecture import MAP

    book = DDMR.parent / "book"
    toctree = re.search(r"```\{toctree\}\n(.*?)```", (book / "api.md").read_text(), re.S).group(1)
    assert [line for line in toctree.splitlines() if line and not line.startswith(":")] == [
        f"api/{module}" for module in MAP]
    assert sorted(p.stem for p in (book / "api").glob("*.md")) == sorted(MAP)
    for module in MAP:
        text = (book / "api" / f"{module}.md").read_text()
        assert re.findall(r"automodule:: (\S+)", text) == [f"ddmr.{module}"], module


def _book_conf():
    spec = importlib.util.spec_from_file_location("book_conf", DDMR.parent / "book" / "conf.py")
    conf = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(conf)
    return conf


def test_the_api_pages_show_plain_docstrings_as_prose_and_tables_as_written():
    # before: every docstring not in numpydoc's format (each constant's #: comment, each property
    # and module docstring) was one literal block, and the constants' showed as 138 empty boxes
    conf = _book_conf()
    constant = ["The settling criterion: position error below 2 cm, |phi_e| below 0.02 rad."]
    conf._prose(None, "data", "ddmr.metrics.SETTLE", 0.02, {}, constant)
    assert constant == [r"The settling criterion: position error below 2 cm, \|phi\_e\| below "
                        r"0.02 rad.", ""]
    napoleon_made = ["", ":type: The settling criterion"]       # what napoleon does to it ...
    conf._kept(None, "data", "ddmr.metrics.SETTLE", 0.02, {}, napoleon_made)
    assert napoleon_made == constant                            # ... is undone
    module = ["Run metrics.", "", "grid_extreme(t, values)    the grid point where it is largest",
              "settle_time(run)           the time after which the run stays inside", "",
              ">>> 1 + 1", "2"]
    conf._prose(None, "module", "ddmr.metrics", None, {}, module)
    assert module == ["Run metrics.", "", ".. code-block:: text", "",
                      "    grid_extreme(t, values)    the grid point where it is largest",
                      "    settle_time(run)           the time after which the run stays inside",
                      "", ">>> 1 + 1", "2", ""]
    numpydoc = ["A run.", "", "Parameters", "----------", "t : float", "    The time."]
    kept = list(numpydoc)
    conf._prose(None, "function", "ddmr.f", None, {}, kept)
    assert kept == numpydoc                                     # napoleon's to read
