"""The module map of ddmr/__init__.py holds: every module is listed, ground floor first, and each
imports only modules listed before it (no import circle, no arrow back up); each exports only
what it defines, and takes no private name of another.  (How large a module may be is a
guideline in CONTRIBUTING, "The library's floors", not a test.)"""
import ast
import pathlib
import re

import pytest

DDMR = pathlib.Path(__file__).resolve().parent.parent / "ddmr"
MAP = [line.split()[0] for line in (DDMR / "__init__.py").read_text().split('"""')[1].splitlines()
       if re.match(r"^[a-z_]+ {2,}\S", line)]


def _imports(module):
    tree = ast.parse((DDMR / f"{module}.py").read_text())
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            found.update([node.module.split(".")[0]] if node.module else [a.name for a in node.names])
    return found


def test_every_module_is_on_the_map():
    assert sorted(MAP) == sorted(p.stem for p in DDMR.glob("*.py") if p.stem != "__init__")


@pytest.mark.parametrize("module", MAP)
def test_imports_only_modules_below_it(module):
    below = set(MAP[:MAP.index(module)])
    assert _imports(module) <= below, f"{module} imports {sorted(_imports(module) - below)} from above it"


def _module_imports(module):
    """{name: module} of the names `module` imports from other ddmr modules (from .x import name)."""
    tree = ast.parse((DDMR / f"{module}.py").read_text())
    return {alias.asname or alias.name: node.module for node in tree.body
            if isinstance(node, ast.ImportFrom) and node.level == 1 and node.module
            for alias in node.names}


def _declared(module):
    tree = ast.parse((DDMR / f"{module}.py").read_text())
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "__all__" for t in node.targets):
            return [ast.literal_eval(e) for e in node.value.elts]
    return []


@pytest.mark.parametrize("module", MAP)
def test_a_module_exports_only_what_it_defines(module):
    # callers import a name from the module that defines it (ddmr/__init__'s entry points, loaded
    # on first use, are the one exception); before: 54 of 422 names were re-exports
    reexported = sorted(set(_declared(module)) & set(_module_imports(module)))
    assert not reexported, f"ddmr.{module} re-exports {reexported}: import them from their module"


@pytest.mark.parametrize("module", MAP)
def test_no_module_imports_another_ones_private_names(module):
    private = sorted(name for name in _module_imports(module) if name.startswith("_"))
    assert not private, f"ddmr.{module} imports the private names {private}"
