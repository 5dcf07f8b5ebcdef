"""A check that gives a relative tolerance also gives the absolute one.

np.allclose(a, b, rtol=r) keeps numpy's default atol=1e-8, which decides every value below
1e-8 / r: rtol=1e-12 on a torque of 7 N m is then a check to 1e-9 of it, not 1e-12.
pytest.approx(x, rel=r) keeps abs=1e-12 the same way.  So each states its atol (abs): 0 where
the relative tolerance is the intent, or a number with the reason (a value that is zero).
math.isclose and np.testing.assert_allclose default to an absolute tolerance of 0 and are left out.
"""
import ast
import json
import pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted(p for folder in ("derivations", "reproduce", "extensions")
                   for p in (ROOT / folder).glob("*.ipynb"))
#: the call, the relative keyword it may be given, and the absolute one it must then be given
RULES = {"allclose": ("rtol", "atol"), "isclose": ("rtol", "atol"), "approx": ("rel", "abs")}


def findings(source: str, where: str) -> list[str]:
    """The calls in `source` given a relative tolerance and no absolute one."""
    found = []
    if "close(" not in source and "approx(" not in source:
        return found  # (parsing every cell and test file: 0.4 s)
    for node in ast.walk(ast.parse(source)):
        if not isinstance(node, ast.Call) or not isinstance(node.func, ast.Attribute):
            continue
        owner = node.func.value
        if node.func.attr not in RULES or (isinstance(owner, ast.Name) and owner.id == "math"):
            continue
        relative, absolute = RULES[node.func.attr]
        keywords = {k.arg for k in node.keywords}
        if relative in keywords and absolute not in keywords:
            found.append(f"{where}, line {node.lineno}: {ast.get_source_segment(source, node)}")
    return found


def test_every_relative_tolerance_comes_with_its_absolute_one():
    found = []
    for path in NOTEBOOKS:
        cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
        for cell in cells:
            if cell["cell_type"] == "code":
                where = f"{path.relative_to(ROOT)} cell {cell.get('id')}"
                found += findings("".join(cell["source"]), where)
    for path in sorted((ROOT / "tests").rglob("*.py")):
        found += findings(path.read_text(encoding="utf-8"), str(path.relative_to(ROOT)))
    assert not found, "give each its atol (abs), 0 or a number with its reason:\n" + "\n".join(found)


def test_the_scan_finds_each_kind():
    source = ("np.allclose(a, b, rtol=1e-12)\nnumpy.isclose(a, b, rtol=1e-9)\n"
              "x == pytest.approx(y, rel=1e-8)\n"
              "np.allclose(a, b, rtol=1e-12, atol=0)\nx == pytest.approx(y, rel=1e-8, abs=0)\n"
              "math.isclose(a, b, rel_tol=1e-9)\nnp.allclose(a, b)\nnp.isclose(a, b, atol=1e-9)\n")
    assert [line.split(":")[0] for line in findings(source, "here")] == [
        "here, line 1", "here, line 2", "here, line 3"]
