"""A small Sphinx extension for the book: its table of contents, the errata's anchors, index.html.

- The README is the front page.  Its table of contents is appended to it when Sphinx reads it
  (the README on disk is unchanged): every notebook of derivations/, reproduce/ and extensions/,
  found by glob and listed in name order, so a new notebook joins the book with no edit here.
- paper_errata.md marks each entry with a raw-HTML anchor `<a id="eN"></a>`, which GitHub
  honours but MyST does not see, so every link `paper_errata.md#eN` would warn.  The transform
  below turns each such anchor into a docutils target with that id, so MyST resolves the links
  (and still warns about a link to an id that does not exist).
- Sphinx writes the front page as README.html; index.html sends the browser there.
"""
from __future__ import annotations

import pathlib
import re

from docutils import nodes
from sphinx.transforms import SphinxTransform
from sphinx.util import logging

logger = logging.getLogger(__name__)

#: The book's parts after the front page: (caption, toctree entries), globs in name order.
PARTS = (
    ("Derivations", ["derivations/*"]),
    ("Reproduction of Sec. V", ["reproduce/*"]),
    ("Beyond the paper", ["extensions/*"]),
    ("Errata and performance", ["paper_errata", "benchmarks/README"]),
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


def setup(app):
    app.connect("source-read", add_toctree)
    app.add_transform(HtmlAnchorTargets)
    app.connect("build-finished", write_index_redirect)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
