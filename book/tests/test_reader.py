"""The book's notebook reader (ddmr_book.reader_view), on small synthetic notebooks.

The real notebooks gain the cell conventions' tags (step, checks, caption) as the course and
figure branches land, so the reader is tested here on notebooks made for it: as functions on
nbformat objects, and in a tiny Sphinx project built with the book's own conf.py, whose pages
are then opened in Chromium (the caption's math must be typeset).
"""
from __future__ import annotations

import base64
import io
import pathlib
import nbformat
import pytest
from bs4 import BeautifulSoup
from conftest import REPO, open_page

import ddmr_book

# sphinx-book-theme 1.4 uses an API that Sphinx 9 deprecates; not this project's to fix.
pytestmark = pytest.mark.filterwarnings("ignore:.*Check CHANGES for Sphinx API")



def _png() -> str:
    """A small PNG, base64 as in a notebook, for the figure outputs."""
    from PIL import Image

    buffer = io.BytesIO()
    Image.new("RGB", (8, 6), (30, 90, 160)).save(buffer, format="PNG")
    return base64.b64encode(buffer.getvalue()).decode()


PNG = _png()


def code(source, tags=(), outputs=()):
    cell = nbformat.v4.new_code_cell(source, outputs=list(outputs))
    if tags:
        cell.metadata["tags"] = list(tags)
    return cell


def markdown(source, tags=()):
    cell = nbformat.v4.new_markdown_cell(source)
    if tags:
        cell.metadata["tags"] = list(tags)
    return cell


def image(text="<Figure size 640x480 with 1 Axes>"):
    return nbformat.v4.new_output("display_data", data={"image/png": PNG, "text/plain": text})


def stream(text):
    return nbformat.v4.new_output("stream", name="stdout", text=text)


def notebook(*cells):
    nb = nbformat.v4.new_notebook(cells=list(cells))
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    nb.metadata["language_info"] = {"name": "python"}
    return nb


STEP = ("# step: positions | needs: parameters\n"
        "### BEGIN SOLUTION\n"
        "x = 1 + 1\n"
        "### END SOLUTION\n"
        "print(x)")
INDENTED = ("# step: helper | needs:\n"
            "def double(a):\n"
            "    ### BEGIN SOLUTION\n"
            "    return 2 * a\n"
            "    ### END SOLUTION")
# Not only asserts (a loop), so that only its tag folds it.
CHECKS = "# checks: positions\nfor value in (x,):\n    assert value == 2, 'x'\nassert x > 0"
CAPTION = ("**Fig. 1.** The reference path and the robot's; the heading error "
           r"$\varphi_e$ falls to $0$ within $2\,\mathrm{s}$.")
TABLE = "| quoted | ours |\n| --- | ---: |\n| $\\tau_R(0)$ | 6.726 |\n"


def derivation():
    return notebook(
        markdown("# 01 · Steps"),
        code(STEP, tags=["step"], outputs=[stream("2\n")]),
        code(CHECKS, tags=["checks"]),
        code("# the same, untagged\n# erratum E1\nassert x == 2\n\n# and again\nassert x == 2"),
        code("y = x\nassert y == 2"),
        code(INDENTED, tags=["step"]),
    )


def figures():
    return notebook(
        markdown("# 01 · Figures"),
        code("show('fig3')", outputs=[image(), stream("saved\n")]),
        markdown(CAPTION, tags=["caption"]),
        code("display(Markdown(table))", outputs=[nbformat.v4.new_output(
            "display_data", data={"text/markdown": TABLE, "text/plain": "<Markdown>"})]),
        code("two()", outputs=[image(), image()]),
        markdown("**Figure.** Two figures in one cell.", tags=["caption"]),
        markdown("A paragraph."),
        markdown("**Figure.** After a paragraph.", tags=["caption"]),
        markdown("![The image](../figures/small.png)"),
        markdown(r"**Figure.** An image of Markdown, $\tau_R$.", tags=["caption"]),
    )


# --- reader_view as a function --------------------------------------------------------------

def test_step_headers_and_solution_markers_are_stripped():
    view, problems = ddmr_book.reader_view(derivation())
    assert problems == []
    assert view.cells[1].source == "x = 1 + 1\nprint(x)"
    assert view.cells[2].source == "for value in (x,):\n    assert value == 2, 'x'\nassert x > 0"
    assert view.cells[5].source == "def double(a):\n    return 2 * a"


def test_a_header_only_counts_on_the_first_line():
    source = "x = 1\n# step: not a header here\n# checks: nor here"
    assert ddmr_book.reader_source(source) == source
    assert ddmr_book.reader_source("#step: x\ny = 1") == "#step: x\ny = 1"  # not the format


def test_checks_and_assert_only_cells_are_folded_and_nothing_else():
    view, _ = ddmr_book.reader_view(derivation())
    folded = [ddmr_book.FOLD_TAG in c.metadata.get("tags", []) for c in view.cells]
    assert folded == [False, False, True, True, False, False]
    assert view.cells[2].metadata["mystnb"]["code_prompt_show"] == "Show the checks"


@pytest.mark.parametrize("source, expected", [
    ("assert a\nassert b  # why", True),
    ("# only a comment", False),
    ("", False),
    ("x = 1\nassert x", False),
    ("for a in b:\n    assert a", False),
    ("%time assert a", False),
    ("from ddmr.calculus import is_zero\nimport sympy as sp\nassert is_zero(sp.S(0))", True),
    ("import sympy as sp", False),
])
def test_only_asserts(source, expected):
    assert ddmr_book.only_asserts(source) is expected


def test_a_caption_cell_becomes_the_figure_caption_of_the_cell_before_it():
    view, problems = ddmr_book.reader_view(figures())
    sources = [c.source for c in view.cells]
    assert CAPTION not in sources, "the caption is also left as a paragraph"
    assert view.cells[1].metadata["mystnb"]["figure"]["caption"] == CAPTION
    assert len(problems) == 2, problems
    assert "2 display outputs, 2 of them images" in problems[0]
    assert "not one image alone" in problems[1]


def test_a_second_caption_for_one_figure_is_reported():
    view, problems = ddmr_book.reader_view(notebook(
        code("f()", outputs=[image()]), markdown("**Fig. 1.** One.", tags=["caption"]),
        markdown("**Fig. 2.** Two.", tags=["caption"])))
    assert view.cells[0].metadata["mystnb"]["figure"]["caption"] == "**Fig. 1.** One."
    assert len(problems) == 1 and "a caption already" in problems[0]


def test_a_caption_after_a_markdown_image_makes_a_figure_directive():
    view, problems = ddmr_book.reader_view(notebook(
        markdown("![The robot,\nto scale](../figures/robot.png)\n"),
        markdown("**Figure.** The robot, with `code`:\n\n```\nx\n```", tags=["caption"]),
        markdown("![one](a.png) and text"), markdown("**Figure.** No.", tags=["caption"]),
        markdown("**Figure.** First.", tags=["caption"])))
    assert view.cells[0].source == ("````{figure} ../figures/robot.png\n:alt: The robot, to scale\n"
                                    "\n**Figure.** The robot, with `code`:\n\n```\nx\n```\n````")
    assert len(view.cells) == 4
    assert len(problems) == 2 and all("not one image alone" in p for p in problems), problems
    _, first = ddmr_book.reader_view(notebook(markdown("**Figure.** First.", tags=["caption"])))
    assert "is the first cell" in first[0]


def test_the_notebook_given_is_not_changed():
    nb = figures()
    before = nbformat.writes(nb)
    ddmr_book.reader_view(nb)
    assert nbformat.writes(nb) == before


# --- in a Sphinx build with the book's configuration ------------------------------------------

#: Links into the cells an erratum's Evidence names: a step's checks cell, a step's answer cell in
#: another page that has a step of the same name, a cell marked for an erratum.
EVIDENCE = ("[`checks`](derivations/01_steps.ipynb#positions-checks), "
            "[`again`](extensions/01_more.ipynb#step-positions), "
            "[`marked`](derivations/01_steps.ipynb#e1)")
STUBS = {"README.md": "# The README\n", "paper_errata.md": f"# Errata\n\n{EVIDENCE}\n",
         "benchmarks/README.md": "# Benchmarks\n", "book/notation.md": "# Notation\n",
         "book/references.md": "# References\n", "book/index.md": "# A tiny book\n",
         "book/api.md": "# API reference\n", "CONTRIBUTING.md": "# Contributing\n",
         "CHANGELOG.md": "# Changelog\n",
         **{f"book/{page}.md": f"# {page}\n" for page in (
             "results", "beyond", "contact_physics", "course", "every_machine", "performance",
             "errors_and_limits", "your_robot")},
         "derivations/steps.md": "# Steps\n\nThe index of steps.\n"}


@pytest.fixture(scope="module")
def tiny_book(tmp_path_factory):
    """A tiny project in the repository's layout, built with book/conf.py: (out dir, warnings,
    the notebooks' bytes before the build)."""
    from sphinx.application import Sphinx

    src = tmp_path_factory.mktemp("tiny")
    for name, text in STUBS.items():
        (src / name).parent.mkdir(parents=True, exist_ok=True)
        (src / name).write_text(text, encoding="utf-8")
    (src / "derivations/01_steps.ipynb").write_text(nbformat.writes(derivation()), "utf-8")
    (src / "reproduce").mkdir()
    (src / "reproduce/01_figures.ipynb").write_text(nbformat.writes(figures()), "utf-8")
    (src / "figures").mkdir()
    (src / "figures/small.png").write_bytes(base64.b64decode(PNG))
    (src / "extensions").mkdir()
    (src / "extensions/01_more.ipynb").write_text(
        nbformat.writes(notebook(markdown("# 01 · More"), code("# step: positions\nz = 1"))),
        "utf-8")
    before = {p: p.read_bytes() for p in src.rglob("*.ipynb")}
    out, warnings = src / "_build/html", io.StringIO()
    app = Sphinx(str(src), str(REPO / "book"), str(out), str(src / "_build/doctrees"), "html",
                 status=None, warning=warnings, freshenv=True)
    app.build()
    return out, warnings.getvalue(), before


def soup(out, page):
    return BeautifulSoup((out / page).read_text("utf-8"), "html.parser")


def test_the_build_warns_of_each_misplaced_caption_and_of_nothing_else(tiny_book):
    _, warnings, _ = tiny_book
    lines = [w for w in warnings.splitlines() if "WARNING" in w]
    assert len(lines) == 2, warnings
    assert all("reproduce/01_figures" in w and "caption cell" in w for w in lines), lines


def test_the_notebooks_on_disk_are_unchanged(tiny_book):
    _, _, before = tiny_book
    assert all(path.read_bytes() == data for path, data in before.items())


def test_the_page_has_no_scaffolding_and_folds_the_checks(tiny_book):
    out, _, _ = tiny_book
    page = soup(out, "derivations/01_steps.html")
    text = page.get_text()
    assert "x = 1 + 1" in text and "return 2 * a" in text
    for scaffolding in ("# step:", "# checks:", "BEGIN SOLUTION", "END SOLUTION"):
        assert scaffolding not in text
    cells = page.select("div.cell")
    folded = [bool(c.select_one("details.hide")) for c in cells]
    assert folded == [False, True, True, False, False]
    assert "Show the checks" in cells[1].select_one("details.hide summary").get_text()


def test_the_cells_evidence_links_name_carry_their_anchors(tiny_book):
    out, _, _ = tiny_book
    cells = soup(out, "derivations/01_steps.html").select("div.cell")
    assert [c.get("id") for c in cells] == ["step-positions", "positions-checks", "e1", None, "step-helper"]
    links = [a["href"] for a in soup(out, "paper_errata.html").select("article a.reference.internal")]
    assert links == ["derivations/01_steps.html#positions-checks",
                     "extensions/01_more.html#step-positions", "derivations/01_steps.html#e1"], links


def test_the_caption_is_a_figcaption_of_the_figure(tiny_book):
    out, _, _ = tiny_book
    page = soup(out, "reproduce/01_figures.html")
    figures = page.select("figure")
    assert len(figures) == 2
    assert all(f.select_one("img") is not None for f in figures)
    caption = figures[0].select_one("figcaption")
    assert caption.select_one("strong").get_text() == "Fig. 1."
    assert len(caption.select("span.math")) == 3
    assert figures[1].select_one("img")["alt"] == "The image"
    assert figures[1].select_one("figcaption span.math") is not None
    # the caption is not also a paragraph of the page
    assert sum("The reference path" in p.get_text() for p in page.select("p")) == 1


def test_a_markdown_output_table_is_a_table_with_math(tiny_book):
    out, _, _ = tiny_book
    table = soup(out, "reproduce/01_figures.html").select_one("div.cell_output table")
    assert table is not None, "the Markdown output is not a table"
    assert table.select_one("td span.math") is not None


def test_steps_md_joins_the_derivations_part(tiny_book):
    out, _, _ = tiny_book
    assert (out / "derivations/steps.html").is_file()
    nav = [a.get("href") for a in soup(out, "book/index.html").select(".bd-docs-nav a")]
    listed = [h for h in nav if h and "derivations/" in h]
    assert listed == ["../derivations/01_steps.html", "../derivations/steps.html"], nav


def test_in_the_browser_the_caption_math_is_typeset(tiny_book, page):
    out, _, _ = tiny_book
    open_page(page, (out / "reproduce/01_figures.html").as_uri())
    typeset = page.eval_on_selector_all("figure figcaption mjx-container", "e => e.length")
    assert typeset == 4
    cells = page.eval_on_selector_all("table mjx-container", "e => e.length")
    assert cells == 1


# --- the real notebooks: every assert folded, in every folder ---------------------------------

NOTEBOOKS = sorted(p.relative_to(REPO).as_posix() for folder in ("derivations", "reproduce", "extensions")
                   for p in (REPO / folder).glob("*.ipynb"))


def shown_asserts(notebook) -> int:
    """How many assert statements the reader leaves in view (in cells it does not fold)."""
    import ast

    view, _ = ddmr_book.reader_view(notebook)
    count = 0
    for cell in view.cells:
        if cell.cell_type != "code" or ddmr_book.FOLD_TAG in cell.metadata.get("tags", []):
            continue
        try:
            count += sum(isinstance(node, ast.Assert) for node in ast.walk(ast.parse(cell.source)))
        except SyntaxError:
            continue
    return count


def test_shown_asserts_counts_what_the_reader_leaves_in_view():
    assert shown_asserts(derivation()) == 1  # "y = x; assert y == 2": it computes, so it shows


@pytest.mark.parametrize("path", NOTEBOOKS)
def test_every_assert_is_folded(path):
    shown = shown_asserts(nbformat.read(REPO / path, as_version=4))
    assert shown == 0, (f"{path} shows {shown} asserts outside its folded checks: move them into "
                        "a checks cell (tagged `checks`) after the cell that computes")


@pytest.mark.parametrize("path", NOTEBOOKS)
def test_every_caption_follows_its_figure(path):
    # a checks cell goes after the caption of the figure its cell draws, not between them
    _, problems = ddmr_book.reader_view(nbformat.read(REPO / path, as_version=4))
    assert problems == [], f"{path}: {problems}"
