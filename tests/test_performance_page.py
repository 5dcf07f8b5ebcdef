"""The performance page's table is `make bench`'s output: every figure in its "today" column is
benchmarks/results.json's at the precision shown, every target is the one `make bench` judged by,
every verdict follows from the two, and the paragraph above it names the run (date, commit,
machine, versions, load, length) that results.json records."""
import json
import operator
import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
PAGE = ROOT / "book" / "performance.md"
NUMBER = re.compile(r"[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?")
COMPARISONS = {"<=": operator.le, ">=": operator.ge, "<": operator.lt, ">": operator.gt}

#: The rows whose first cell names no key of results.json, by the words it starts with.
UNNAMED_ROWS = {
    "agreement of the compiled batch": ("compiled_batch", "agreement_with_numpy"),
    "the same from Numba's cache": ("compile", "warm_cpu_seconds"),
    "the same built in memory": ("symbolic_build_cold_seconds",),
}


def results():
    return json.loads((ROOT / "benchmarks" / "results.json").read_text())


def page_rows():
    """(first cell, today, target, verdict) of each row of the page's first table."""
    text = PAGE.read_text()
    lines = text[text.index("| figure |"):].split("\n\n")[0].splitlines()
    return [tuple(cell.strip() for cell in line.strip().strip("|").split("|")) for line in lines[2:]]


def figures(first_cell, measured):
    """The figures a row quotes, in its order (a key in backticks, or UNNAMED_ROWS' path), and
    the key its target is stored under: an object's last entry, as "..._mib_1000000"."""
    named = re.match(r"`(\w+)`", first_cell)
    if named:
        key = named.group(1)
        value = measured[key]
        if isinstance(value, dict):
            return list(value.values()), f"{key}_{list(value)[-1]}"
        return [value], key
    for words, path in UNNAMED_ROWS.items():
        if first_cell.startswith(words):
            value = measured
            for key in path:
                value = value[key]
            return [value], None
    raise AssertionError(f"book/performance.md: a row names no figure of results.json: "
                         f"{first_cell[:60]!r}")


def shows(text, value):
    """Whether `text` (as "186 s", "2.3e-12" or "4.96") is `value` rounded to the digits shown."""
    mantissa, _, exponent = text.partition("e")
    decimals = len(mantissa.partition(".")[2])
    half = 0.5 * 10.0 ** (int(exponent or 0) - decimals)
    return abs(float(text) - value) <= half * (1 + 1e-9)


def test_the_page_has_the_table():
    rows = page_rows()
    assert len(rows) >= 10 and all(len(row) == 4 for row in rows), rows


@pytest.mark.parametrize("row", page_rows(), ids=lambda row: row[0].split(":")[0][:40])
def test_each_figure_is_make_bench_s_and_each_verdict_follows(row):
    first, today, target, verdict = row
    measured = results()
    values, key = figures(first, measured)
    shown = NUMBER.findall(today)
    assert len(shown) == len(values), (first, today, values)
    for text, value in zip(shown, values):
        assert shows(text, value), f"{first[:50]}: the page shows {text}, results.json has {value}"
    stored = measured["targets"].get(key)
    if not target:
        assert stored is None and verdict == "", (first, stored, verdict)
        return
    op, bound = re.search(r"(<=|>=|<|>)\s*(" + NUMBER.pattern + ")", target).groups()
    if stored is not None:
        stored_op, stored_bound = stored.split()
        assert (op, float(bound)) == (stored_op, float(stored_bound)), (first, target, stored)
    met = COMPARISONS[op](values[-1], float(bound))
    assert verdict == ("met" if met else "missed"), (first, values[-1], target, verdict)


def test_the_paragraph_names_the_run_results_json_records():
    measured = results()
    machine = measured["machine"]
    paragraph = PAGE.read_text().split("| figure |")[0]
    date, commit = re.search(r"printed on (\d{4}-\d\d-\d\d) at commit `([0-9a-f]{7,})`",
                             paragraph).groups()
    assert date == machine["date"] and machine["git_commit"].startswith(commit)
    assert machine["git_tracked_files_modified"] is False   # the commit is what was measured
    for words in (f"{machine['cores']} cores ({machine['cpu']})", f"Python {machine['python']}",
                  f"NumPy {machine['numpy']}", f"SciPy {machine['scipy']}",
                  f"SymPy {machine['sympy']}",
                  f"load average of {machine['load_average_at_start'][0]:.1f} at its start",
                  f"took {measured['bench_seconds']:.0f} s"):
        assert words in " ".join(paragraph.split()), words
