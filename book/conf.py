"""Sphinx configuration of the book (`make book`): the repository as a static site, offline.

The source folder is the repository itself, so every relative link that works on GitHub works
here too.  The notebooks are shown with their committed outputs; nothing is executed, and
nothing is fetched from the internet when building or reading (MathJax comes from the PyPI
package sphinx-mathjax-offline; no CDN, no thebe, no widget scripts).
"""
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

project = "ddmr: Mao and Dai's differential-drive robot, rederived and reproduced"
author = "the ddmr contributors"
# The release: its version is pyproject.toml's (as the installed package reports it), its date
# CITATION.cff's date-released; the footer of every page shows both, as the PDFs do.
import ddmr_book  # noqa: E402

version = release = ddmr_book.VERSION
today = ddmr_book.RELEASE_DATE
# The readers' front page; the README stays the repository's (on GitHub), and a page of the book.
root_doc = "book/index"
extensions = ["myst_nb", "sphinx-mathjax-offline", "ddmr_book", "sphinx.ext.autodoc",
              "sphinx.ext.napoleon"]
# The API reference (book/api.md, a page per module in book/api/): the docstrings are numpydoc's
# format, read by napoleon; each module's public members in source order, each once, on the page of
# the module that defines it (a name a module re-exports in its __all__ is not shown again there).
napoleon_google_docstring = False
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "ignore-module-all": True}

# Only these sources are pages; the toctree of them is added by ddmr_book (globs, name order).
# derivations/*.md: the index of derivation steps (derivations/steps.md), when the course tools
# have written it.  book/tests/ is not a page.
include_patterns = ["book/*.md", "book/api/*.md", "README.md", "CONTRIBUTING.md", "CHANGELOG.md",
                    "paper_errata.md", "benchmarks/README.md", "derivations/*.md", "derivations/*.ipynb",
                    "reproduce/*.ipynb", "extensions/*.ipynb"]
exclude_patterns = ["_build", ".venv", "**/.ipynb_checkpoints"]

# The committed outputs are what the reader sees (nbval checks them); never re-execute.
nb_execution_mode = "off"
# No require.js or widget manager from a CDN (the notebooks have no widgets).
nb_ipywidgets_js = {}
# Each notebook is read through ddmr_book.read_notebook: the course's step headers and solution
# markers stripped, checks folded, caption cells made figure captions (the files are unchanged).
nb_custom_formats = {".ipynb": "ddmr_book.read_notebook"}
# Markdown outputs (the results tables of reproduce/02) with tables and $...$ math, as
# JupyterLab shows them: parsed by MyST with the settings below ("gfm" has tables but no math).
nb_render_markdown_format = "myst"
# $...$ and $$...$$ in Markdown cells and pages, as GitHub and JupyterLab read them; amsmath
# for a bare \begin{aligned} ... \end{aligned}.  $$ may open a display inside a paragraph.
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_dmath_double_inline = True
# Links such as README.md#performance point at headings, as on GitHub.
myst_heading_anchors = 3

html_theme = "sphinx_book_theme"
html_title = "ddmr"
html_theme_options = {"show_toc_level": 2, "extra_footer": ddmr_book.footer_html()}
# The theme's light/dark switch starts from the reader's system setting (without it the theme
# logs a console error on the first page it shows).
html_context = {"default_mode": "auto"}
# A few rules that keep formulas and code names whole and on a phone's screen (book/_static).
html_static_path = ["_static"]
html_css_files = ["ddmr.css"]
# The sources are copied, so the theme's download button gives the .md or .ipynb.
html_show_sourcelink = False


# --- the API reference --------------------------------------------------------------------------

import re  # noqa: E402

_NUMPYDOC_SECTION = re.compile(r"^(Parameters|Returns|Yields|Raises|Examples|Attributes|Warns)$")
#: A paragraph laid out in columns (a map of names, a table): two names three spaces apart, or an
#: indented first line.  Such a paragraph is shown as written, the others as prose.
_COLUMNS = re.compile(r"\S {3,}\S")
_MARKUP = re.compile(r"([\\*`|_])")


def _prose(app, what, name, obj, options, lines):
    """Show a docstring that is not in numpydoc's format (no section such as Parameters above a
    line of dashes) as prose, paragraph by paragraph: reStructuredText's inline markup
    characters escaped (the text is plain), a paragraph laid out in columns kept as a literal
    block, a doctest (>>>) as one.  Docstrings in numpydoc's format are left to napoleon, and
    so are no others: napoleon would read a constant's "what: more" as its type (_kept)."""
    numpydoc = any(_NUMPYDOC_SECTION.match(a.strip()) and set(b.strip()) == {"-"}
                   for a, b in zip(lines, lines[1:]))
    if numpydoc:
        # napoleon reads the sections; the text stays plain, so a bar (|eps|, a norm) is escaped:
        # reStructuredText would read it as a substitution.
        lines[:] = [line if line.lstrip().startswith(">>>") else line.replace("|", "\\|")
                    for line in lines]
        return
    if not any(line.strip() for line in lines):
        return
    out, paragraph = [], []
    for line in [*lines, ""]:
        if line.strip():
            paragraph.append(line.rstrip())
            continue
        if paragraph:
            if paragraph[0].lstrip().startswith(">>>"):
                out += paragraph
            elif paragraph[0].startswith(" ") or any(_COLUMNS.search(p) for p in paragraph):
                out += [".. code-block:: text", ""] + ["    " + p for p in paragraph]
            else:
                out += [_MARKUP.sub(r"\\\1", p) for p in paragraph]
            out.append("")
            paragraph = []
    lines[:] = out
    _PROSE[what, name] = list(out)


_PROSE = {}


def _kept(app, what, name, obj, options, lines):
    """The prose of _prose again, after napoleon: what napoleon made of it is dropped."""
    if (what, name) in _PROSE:
        lines[:] = _PROSE.pop((what, name))


def setup(app):
    app.connect("autodoc-process-docstring", _prose, priority=400)  # before napoleon (500)
    app.connect("autodoc-process-docstring", _kept, priority=600)   # and after it
