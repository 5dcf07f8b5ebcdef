"""The README's Results section shows the paper-versus-reproduction table verbatim."""
import pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent


def test_readme_contains_the_table():
    table = (ROOT / "figures" / "paper_vs_reproduction.md").read_text()
    readme = (ROOT / "README.md").read_text()
    results = readme.split("## Results", 1)[1].split("\n## ", 1)[0]
    assert table.strip() in results, "copy figures/paper_vs_reproduction.md into README's Results"


def test_table_has_a_row_per_quote():
    from ddmr.simulate import PAPER_QUOTES, QUOTE_TITLES
    table = (ROOT / "figures" / "paper_vs_reproduction.md").read_text()
    rows = [line for line in table.splitlines() if line.startswith("| ") and "---" not in line][1:]
    assert [row.split(" | ")[0][2:] for row in rows] == [QUOTE_TITLES[q] for q in PAPER_QUOTES]
    assert all(row.count(" | ") == 7 for row in rows)   # no stray '|' inside a cell


def test_readme_links_the_figures():
    readme = (ROOT / "README.md").read_text()
    results = readme.split("## Results", 1)[1].split("\n## ", 1)[0]
    for n, name in enumerate(("path", "coordinates", "linear_velocity", "angular_velocity",
                              "control_input", "wheel_torques", "tracking_errors"), start=3):
        assert f"figures/fig{n}_{name}.svg" in results
