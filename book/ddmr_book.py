"""A small Sphinx extension for the book: its parts, the notebooks as a reader reads them, the
errata's and references' anchors, index.html.

- The front page is book/index.md.  The book's table of contents is appended to it when Sphinx
  reads it (the file on disk is unchanged, so GitHub shows no toctree directives): one part per
  folder, every notebook of derivations/, reproduce/ and extensions/ (and the Markdown pages
  there, such as derivations/steps.md) found by glob and listed in name order, so a new page
  joins the book with no edit here.
- The notebook reader (`read_notebook`, myst-nb's `nb_custom_formats` hook for .ipynb) gives
  myst-nb each notebook as a reader should see it; the .ipynb on disk, and so JupyterLab, nbval
  and the course tools, keep everything.  See `reader_view`.
- paper_errata.md and book/references.md mark each entry with a raw-HTML anchor `<a id="X"></a>`,
  which GitHub honours but MyST does not see, so every link `paper_errata.md#eN` would warn.  The
  transform below turns each such anchor into a docutils target with that id, so MyST resolves
  the links (and still warns about a link to an id that does not exist).
- A notebook's code cells that check an erratum get the anchors its Evidence links name
  (tools/errata.py's `cell_anchors`: a step's cells, the cells marked `# erratum EN`), so that
  `derivations/05_error_dynamics.ipynb#e24` opens the page at the cell that checks E24.
- Sphinx writes the front page as book/index.html; index.html sends the browser there.
"""
from __future__ import annotations

import ast
import copy
import importlib.util
import pathlib
import re

import nbformat

from docutils import nodes
from sphinx.transforms import SphinxTransform
from sphinx.util import logging

logger = logging.getLogger(__name__)

REPO = pathlib.Path(__file__).resolve().parent.parent


def _errata_tool():
    """tools/errata.py, which names the cells an erratum's Evidence links (`cell_anchors`)."""
    spec = importlib.util.spec_from_file_location("ddmr_errata_tool", REPO / "tools" / "errata.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


ERRATA_TOOL = _errata_tool()


def release() -> tuple[str, str]:
    """(version, date) of this release: pyproject.toml's version as the installed ddmr reports
    it, and CITATION.cff's date-released (tests/test_citation.py holds the two files together)."""
    import ddmr
    import yaml

    citation = yaml.safe_load((REPO / "CITATION.cff").read_text(encoding="utf-8"))
    return ddmr.__version__, str(citation["date-released"])


VERSION, RELEASE_DATE = release()


def footer_html() -> str:
    """The line every page of the book ends with, and every page of the PDFs carries."""
    return f'<p class="ddmr-release">ddmr {VERSION}, released {RELEASE_DATE}</p>'

#: The book's parts after the front page: (caption, toctree entries).  Entries are absolute
#: docnames (the front page lives in book/); globs list their pages in name order; "Title <doc>"
#: gives a page a short title in the navigation.
PARTS = (
    ("Reading aids", ["/book/notation", "/book/references"]),
    ("Derivations: Secs. II-IV", ["/derivations/*"]),
    ("Reproduction: Sec. V", ["/book/results", "/reproduce/*"]),
    ("Beyond the paper", ["/book/beyond", "/extensions/*", "/book/contact_physics"]),
    ("Errata", ["Errata to the paper </paper_errata>"]),
    ("Using it", ["/book/your_robot", "/book/course", "/book/every_machine", "/book/performance",
                  "/book/errors_and_limits"]),
    ("For maintainers", ["The repository's README </README>", "Contributing </CONTRIBUTING>",
                         "Changelog </CHANGELOG>", "Benchmarks </benchmarks/README>"]),
    # last, so that the printed book ends with the reference (book/tests/test_pdf.py reads its
    # pages as code, as test_book.py reads the API pages)
    ("API reference", ["The library ddmr </book/api>"]),
)

# An empty anchor element, the only raw HTML this transform rewrites: <a id="e33"></a>.
_ANCHOR = re.compile(r'<a\s+id="([A-Za-z][\w.-]*)"\s*>\s*</a>')


def toctree_markdown(parts=PARTS) -> str:
    """The MyST source of the book's (hidden) toctrees, one per part."""
    blocks = []
    for caption, entries in parts:
        glob = any("*" in e for e in entries)
        options = [":hidden:", f":caption: {caption}"] + ([":glob:"] if glob else [])
        blocks.append("```{toctree}\n" + "\n".join(options) + "\n\n" + "\n".join(entries) + "\n```")
    return "\n\n" + "\n\n".join(blocks) + "\n"


def add_toctree(app, docname, source):
    """On reading the front page, append the toctrees to its text."""
    if docname == app.config.root_doc:
        source[0] += toctree_markdown()


def anchor_id(paragraph) -> str | None:
    """The id if `paragraph` holds nothing but one raw-HTML empty anchor, else None."""
    if not paragraph.children or not all(
            isinstance(c, nodes.raw) and c.get("format") == "html" for c in paragraph.children):
        return None
    match = _ANCHOR.fullmatch(paragraph.astext().strip())
    return match.group(1) if match else None


class HtmlAnchorTargets(SphinxTransform):
    """Replace each paragraph `<a id="X"></a>` with an explicit target X (docutils then puts the
    id on the section that follows, and Sphinx's std domain registers it as a label)."""

    # Before docutils' PropagateTargets (260), which moves a target's id onto the next section.
    default_priority = 250

    def apply(self, **kwargs):
        for paragraph in list(self.document.findall(nodes.paragraph)):
            ident = anchor_id(paragraph)
            if ident is None:
                continue
            if ident in self.document.ids:
                logger.warning("the anchor id %r is used twice", ident, location=paragraph)
                continue
            target = nodes.target("", "", ids=[ident], names=[ident])
            self.document.note_explicit_target(target, target)
            paragraph.replace_self(target)


class CellAnchors(SphinxTransform):
    """Give each notebook cell the anchors the reader put in its metadata (ANCHORS_KEY): the ids
    on the cell's container, and a label for each, named `docname#id` so that a step name or an
    erratum checked in several notebooks stays one label per page (MyST resolves a link
    `notebook.ipynb#id` by the label's id in that page)."""

    default_priority = 250

    def apply(self, **kwargs):
        for node in list(self.document.findall(nodes.container)):
            for ident in node.get("cell_metadata", {}).get(ANCHORS_KEY, []):
                if ident in self.document.ids:
                    logger.warning("the anchor id %r is used twice", ident, location=node)
                    continue
                name = f"{self.env.docname}#{ident}"
                node["ids"].append(ident)
                node["names"].append(name)
                self.document.ids[ident] = node
                self.document.nameids[name] = ident
                self.document.nametypes[name] = True


def write_index_redirect(app, exception):
    """index.html: a local redirect to the front page (the folder's usual entry point)."""
    if exception is not None or app.builder.format != "html":
        return
    front = app.builder.get_target_uri(app.config.root_doc)
    if front == "index.html":
        return
    html = ('<!DOCTYPE html>\n<html><head><meta charset="utf-8">'
            f'<meta http-equiv="refresh" content="0; url={front}">'
            f'<title>ddmr</title></head><body><a href="{front}">{front}</a></body></html>\n')
    pathlib.Path(app.outdir, "index.html").write_text(html, encoding="utf-8")


# --- the notebooks as a reader reads them ----------------------------------------------------

#: The first line of a derivation step's cells, for course authors: `# step: NAME | needs: ...`
#: and `# checks: NAME`.
STEP_HEADER = re.compile(r"# (step|checks): ")
#: nbgrader's solution markers, each on a line of its own.
SOLUTION_MARKER = re.compile(r"[ \t]*### (BEGIN|END) SOLUTION[ \t]*")
#: The tags the cell conventions give a checks cell and a figure's caption cell.
CHECKS_TAG, CAPTION_TAG = "checks", "caption"
#: The key of a cell's metadata, in the reader's view only, that carries the cell's anchors.
ANCHORS_KEY = "ddmr_anchors"
#: myst-nb's tag for an input folded behind a toggle, and the toggle's words.
FOLD_TAG = "hide-input"
FOLD_PROMPTS = {"code_prompt_show": "Show the checks", "code_prompt_hide": "Hide the checks"}
#: Outputs that myst-nb wraps in a figure when the cell carries figure metadata.
DISPLAY_OUTPUTS = ("display_data", "execute_result")

_APP = None  # the running Sphinx application, to name the page in a warning


def reader_source(source: str) -> str:
    """A code cell's source without the course's scaffolding: the first line when it is a step
    or checks header, and every solution marker line."""
    lines = source.split("\n")
    if lines and STEP_HEADER.match(lines[0]):
        lines = lines[1:]
    lines = [line for line in lines if not SOLUTION_MARKER.fullmatch(line)]
    return "\n".join(lines).strip("\n")


def only_asserts(source: str) -> bool:
    """True if the code is nothing but assert statements, and the imports they use (a checks
    cell imports its helpers itself), with comments; at least one assert."""
    try:
        body = ast.parse(source).body
    except SyntaxError:  # IPython syntax (a magic, a shell escape): not a checks cell
        return False
    asserts = [s for s in body if isinstance(s, ast.Assert)]
    return bool(asserts) and all(isinstance(s, (ast.Assert, ast.Import, ast.ImportFrom))
                                 for s in body)


def figure_images(cell) -> tuple[int, int]:
    """(display outputs, of them images) of a code cell."""
    shown = [o for o in cell.get("outputs", []) if o.get("output_type") in DISPLAY_OUTPUTS]
    images = [o for o in shown if any(k.startswith("image/") for k in o.get("data", {}))]
    return len(shown), len(images)


#: A Markdown cell that is nothing but one image, `![alt](path)`.
MARKDOWN_IMAGE = re.compile(r"\s*!\[(?P<alt>[^\]]*)\]\((?P<src>[^()\s]+)\)\s*")


def figure_directive(src: str, alt: str, caption: str) -> str:
    """MyST source of a figure with its caption (the fence longer than any backticks in it)."""
    fence = "`" * max(3, 1 + max((len(r) for r in re.findall(r"`+", caption)), default=0))
    alt = " ".join(alt.split())
    return f"{fence}{{figure}} {src}\n" + (f":alt: {alt}\n" if alt else "") \
        + f"\n{caption}\n{fence}"


def attach_caption(figure, caption: str) -> str | None:
    """Make `caption` the caption of the figure shown by the cell `figure` (the cell before the
    caption cell): a code cell that displays one image gets myst-nb's figure metadata; a
    Markdown cell that is one image becomes a figure directive.  The reason, if neither."""
    if figure is None:
        return "is the first cell"
    if figure.cell_type == "markdown":
        image = MARKDOWN_IMAGE.fullmatch(figure.source)
        if image is None:
            return "follows a Markdown cell that is not one image alone"
        figure.source = figure_directive(image["src"], image["alt"], caption)
        return None
    shown, images = figure_images(figure)
    options = figure.metadata.get("mystnb", {}).get("figure", {})
    if "caption" in options:
        return "follows a figure that has a caption already"
    if not shown == images == 1:
        return f"follows a code cell with {shown} display outputs, {images} of them images"
    figure.metadata.setdefault("mystnb", {})["figure"] = {**options, "caption": caption}
    return None


def reader_view(notebook):
    """The notebook as the book shows it, and the problems found: (new notebook, [messages]).

    - Code cells lose the step/checks header line and the solution markers (`reader_source`).
    - A code cell tagged `checks`, or whose code is only asserts (and the imports they use), is
      folded: its input behind a toggle ("Show the checks"), its outputs shown.  The rule is the
      same for every notebook, derivations, reproduce/ and extensions/ alike.
    - A code cell an erratum's Evidence can link gets its anchors (`cell_anchors`) in its
      metadata, under ANCHORS_KEY, for the transform CellAnchors.
    - A Markdown cell tagged `caption` directly after a code cell that displays one figure, or
      after a Markdown cell that is one image alone, becomes that figure's caption (so the page
      has a <figure> with a <figcaption>, its Markdown and math rendered) and is dropped as a
      paragraph.  A caption cell anywhere else is left as a paragraph and reported.
    The notebook given is not changed.
    """
    notebook = copy.deepcopy(notebook)
    problems, cells = [], []
    anchors = ERRATA_TOOL.cell_anchors(notebook.cells)
    for index, cell in enumerate(notebook.cells):
        tags = cell.get("metadata", {}).get("tags", [])
        if index in anchors:
            cell.metadata[ANCHORS_KEY] = anchors[index]
        if cell.cell_type == "code":
            cell.source = reader_source(cell.source)
            if CHECKS_TAG in tags or only_asserts(cell.source):
                cell.metadata["tags"] = [*tags, FOLD_TAG] if FOLD_TAG not in tags else tags
                cell.metadata.setdefault("mystnb", {}).update(FOLD_PROMPTS)
        elif cell.cell_type == "markdown" and CAPTION_TAG in tags:
            caption = cell.source.strip()
            reason = attach_caption(cells[-1] if cells else None, caption)
            if reason is None:
                continue
            problems.append(f"the caption cell {index + 1} ({caption[:40]!r}...) {reason}: it "
                            "stays a paragraph (a caption goes directly after the cell that "
                            "shows its one figure)")
        cells.append(cell)
    notebook.cells = cells
    return notebook, problems


def read_notebook(text: str):
    """myst-nb's reader for .ipynb (`nb_custom_formats`): the notebook as `reader_view` gives
    it; each problem is a Sphinx warning on the page (an error under -W)."""
    notebook, problems = reader_view(nbformat.reads(text, as_version=4))
    docname = _APP.env.docname if _APP is not None else None
    for problem in problems:
        logger.warning(problem, location=docname, type="ddmr_book", subtype="caption")
    return notebook


def setup(app):
    global _APP
    _APP = app
    app.connect("source-read", add_toctree)
    app.add_transform(HtmlAnchorTargets)
    app.add_transform(CellAnchors)
    app.connect("build-finished", write_index_redirect)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
