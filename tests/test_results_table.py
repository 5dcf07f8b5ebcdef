"""The book's results page shows the generated tables verbatim and links the figures."""
import pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent


def _results():
    # verbatim, not included, so that the page reads the same on GitHub as in the book
    return (ROOT / "book" / "results.md").read_text()


def test_readme_contains_the_tables():
    for name in ("paper_vs_reproduction.md", "readings_vs_quotes.md"):
        table = (ROOT / "figures" / name).read_text()
        assert table.strip() in _results(), f"copy figures/{name} into book/results.md"


def test_table_has_a_row_per_quote_and_shape():
    from ddmr.paper import PAPER_QUOTES, QUOTE_TITLES, SHAPES
    table = (ROOT / "figures" / "paper_vs_reproduction.md").read_text()
    rows = [line for line in table.splitlines() if line.startswith("| ") and "---" not in line][1:]
    assert [row.split(" | ")[0][2:] for row in rows] == [QUOTE_TITLES[q] for q in [*PAPER_QUOTES, *SHAPES]]


def test_readme_links_the_figures():
    results = _results()
    for n, name in enumerate(("path", "coordinates", "linear_velocity", "angular_velocity",
                              "control_input", "wheel_torques", "tracking_errors"), start=3):
        assert f"../figures/fig{n}_{name}.svg" in results
