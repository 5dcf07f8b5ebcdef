"""The PDF edition (`make pdf`): the errata as a standalone report, and the whole book.

Usage: python book/pdf.py [--html DIR] [--single DIR] [--out DIR]

Chromium prints the pages the book's own build made, through Playwright, once MathJax has
typeset every formula, so the PDFs show the mathematics, figures, code and outputs exactly as
the book does, offline (nothing is fetched: MathJax and the fonts are the book's own copies).

- `errata.pdf`: `paper_errata.html` of the HTML build (`--html`), with a title page (the title,
  the authors, the version and the date, how to cite it, a table of contents whose entries are
  links), then the summary, the index (each entry a link to it) and every entry.  Its links to
  the book's other pages become plain text: the evidence stays named.
- `book.pdf`: the book in one page, as Sphinx's `singlehtml` builder writes it (`--single`),
  every page in the order of the book's navigation.

Each page of both carries, in its footer, the title, the version and the release date
(pyproject.toml's version, CITATION.cff's date-released) and its number; each PDF has an
outline (bookmarks) from its headings.  `make test-pdf` checks them (book/tests/test_pdf.py).
"""
from __future__ import annotations

import argparse
import html
import pathlib
import shutil
import sys

REPO = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "book"))
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run"]
#: A page of the book typesets thousands of formulas: on a loaded machine that takes minutes.
TIMEOUT_MS = 20 * 60 * 1000
#: URL schemes that never leave the machine; anything else is refused while printing.
LOCAL = ("file:", "data:", "blob:", "about:")

#: What print needs that the screen does not: no sidebars, toggles or buttons, the folded checks
#: opened, code and outputs wrapped at the column instead of cut off, a table or a figure kept
#: whole where it fits on a page.
PRINT_CSS = """
@page { size: A4; margin: 16mm 14mm 18mm 14mm; }
.bd-header, .bd-sidebar-primary, .bd-sidebar-secondary, .bd-header-article, .bd-footer,
.bd-footer-article, .bd-footer-content, .prev-next-area, .headerlink, .search-button-field,
button, .theme-switch-button, .toggle-details__summary, details > summary,
#pst-back-to-top, .bd-toc, .skip-link, #jb-print-docs-body { display: none !important; }
details { display: block !important; }
details > *:not(summary) { display: revert !important; }
html, body, .bd-container, .bd-container__inner, .bd-main, .bd-content, .bd-article-container,
.bd-page-width { max-width: none !important; width: auto !important; margin: 0 !important;
  padding: 0 !important; display: block !important; }
.bd-article { padding: 0 !important; }
pre { white-space: pre-wrap !important; overflow-wrap: anywhere; overflow: visible !important; }
div.highlight, div.cell_output { overflow: visible !important; }
img, figure, table, mjx-container[display="true"] { break-inside: avoid; }
h1, h2, h3, h4 { break-after: avoid; }
.pst-scrollable-table-container, .table-wrapper { overflow: visible !important; }
a { color: inherit; text-decoration: none; }
a.ddmr-pdf-link { text-decoration: underline; text-decoration-color: #7a9cc6; }
.ddmr-title-page { break-after: page; padding-top: 30mm; }
.ddmr-title-page h1 { font-size: 2rem; line-height: 1.25; margin-bottom: 10mm; }
.ddmr-title-page .ddmr-release-line { font-size: 1.2rem; margin: 8mm 0; }
.ddmr-title-page ol { font-size: 1.05rem; }
.ddmr-chapter { break-before: page; }
"""


def release() -> tuple[str, str]:
    import ddmr_book

    return ddmr_book.VERSION, ddmr_book.RELEASE_DATE


def footer(title: str) -> str:
    """Chromium's footer template: the title, the version, the date and the page's number."""
    version, date = release()
    return ('<div style="font-size:7.5pt;width:100%;margin:0 14mm;color:#333;'
            'display:flex;justify-content:space-between;font-family:sans-serif">'
            f"<span>{html.escape(title)}, version {version}, {date}</span>"
            '<span>page <span class="pageNumber"></span> of <span class="totalPages"></span>'
            "</span></div>")


def open_typeset(browser, url: str):
    """A page of `browser` at `url`, print media, every formula typeset and the fonts in."""
    context = browser.new_context(viewport={"width": 1100, "height": 1400})
    context.route(lambda u: not u.startswith(LOCAL), lambda route: route.abort())
    page = context.new_page()
    page.goto(url, wait_until="load", timeout=TIMEOUT_MS)
    page.emulate_media(media="print")
    if page.evaluate("() => !!document.querySelector('script[src*=\"mathjax\"]')"):
        page.wait_for_function("() => window.MathJax && MathJax.startup && MathJax.startup.promise",
                               timeout=TIMEOUT_MS)
        page.evaluate("() => MathJax.startup.promise")
    page.evaluate("() => document.fonts.ready.then(() => true)")
    broken = page.evaluate("""() => [...document.images]
        .filter(i => !i.complete || i.naturalWidth === 0).map(i => i.getAttribute('src'))""")
    if broken:
        raise RuntimeError(f"{url}: {len(broken)} images did not load, for example {broken[:3]}")
    page.add_style_tag(content=PRINT_CSS)
    return page


#: Links that lead out of the printed document (to another page of the book, a downloaded file)
#: become their text; links within it (#id) and to the web stay links.
_UNLINK = """() => {
  for (const a of [...document.querySelectorAll('a[href]')]) {
    const href = a.getAttribute('href');
    if (href.startsWith('#') || /^https?:/.test(href)) { a.classList.add('ddmr-pdf-link'); continue; }
    const span = document.createElement('span');
    span.innerHTML = a.innerHTML;
    a.replaceWith(span);
  }
}"""

_TITLE_PAGE = """([version, date, authors]) => {
  const article = document.querySelector('article') || document.querySelector('main');
  const h1 = article.querySelector('h1');
  const page = document.createElement('section');
  page.className = 'ddmr-title-page';
  const title = h1.cloneNode(true);
  title.querySelectorAll('.headerlink').forEach(e => e.remove());
  title.style.setProperty('display', 'block', 'important');  // the theme hides a page's h1 in print
  page.appendChild(title);
  const by = document.createElement('p');
  by.textContent = authors + ', with executable checks';
  page.appendChild(by);
  const line = document.createElement('p');
  line.className = 'ddmr-release-line';
  line.textContent = 'Version ' + version + ', ' + date;
  page.appendChild(line);
  const cite = article.querySelector('#how-to-cite p');
  if (cite) {
    const how = document.createElement('p');
    how.innerHTML = '<strong>Cite as:</strong> ' + cite.innerHTML;
    page.appendChild(how);
  }
  const contents = document.createElement('h2');
  contents.textContent = 'Contents';
  page.appendChild(contents);
  const list = document.createElement('ol');
  for (const section of article.querySelectorAll('section > h2')) {
    const id = section.parentElement.id;
    const item = document.createElement('li');
    const link = document.createElement('a');
    link.href = '#' + id; link.className = 'ddmr-pdf-link';
    link.textContent = section.textContent.replace(/#$/, '').trim();
    item.appendChild(link);
    list.appendChild(item);
  }
  page.appendChild(list);
  h1.style.display = 'none';
  article.insertBefore(page, article.firstChild);
}"""


def print_pdf(page, path: pathlib.Path, title: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    from ddmr.files import atomic_path

    with atomic_path(path) as tmp:
        page.pdf(path=str(tmp), format="A4", print_background=True, outline=True, tagged=True,
                 display_header_footer=True, header_template="<span></span>",
                 footer_template=footer(title), prefer_css_page_size=True)


def errata_pdf(browser, html_dir: pathlib.Path, out: pathlib.Path) -> pathlib.Path:
    import yaml

    cff = yaml.safe_load((REPO / "CITATION.cff").read_text(encoding="utf-8"))
    authors = ", ".join(a["name"] for a in cff["preferred-citation"]["authors"])
    page = open_typeset(browser, (html_dir / "paper_errata.html").as_uri())
    page.evaluate(_TITLE_PAGE, [*release(), authors])
    page.evaluate(_UNLINK)
    path = out / "errata.pdf"
    print_pdf(page, path, "Errata to Mao and Dai")
    page.context.close()
    return path


def book_pdf(browser, single_dir: pathlib.Path, out: pathlib.Path) -> pathlib.Path:
    front = single_dir / "book" / "index.html"
    # singlehtml writes the root page below its folder (book/index.html) yet links MathJax and
    # the images as if it were at the top (_static/mathjax/..., _images/...): give those paths a
    # copy of the assets they name.
    for assets in ("_static", "_images"):
        if (single_dir / assets).is_dir() and not (single_dir / "book" / assets).exists():
            shutil.copytree(single_dir / assets, single_dir / "book" / assets)
    page = open_typeset(browser, front.as_uri())
    # each page of the book starts a new printed page
    page.evaluate("""() => document.querySelectorAll('span[id^="document-"]').forEach(s => {
        const next = s.nextElementSibling; if (next) next.classList.add('ddmr-chapter'); })""")
    page.evaluate(_UNLINK)
    path = out / "book.pdf"
    print_pdf(page, path, "ddmr, the book")
    page.context.close()
    return path


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--html", type=pathlib.Path, default=REPO / "_build" / "html")
    parser.add_argument("--single", type=pathlib.Path, default=REPO / "_build" / "singlehtml")
    parser.add_argument("--out", type=pathlib.Path, default=REPO / "_build" / "pdf")
    parser.add_argument("--only", choices=("errata", "book"), help="print only one of the two")
    args = parser.parse_args(argv)
    args.html, args.single, args.out = (p.resolve() for p in (args.html, args.single, args.out))
    for name, folder, page in (("--html", args.html, "paper_errata.html"),
                               ("--single", args.single, "book/index.html")):
        if args.only in (None, "errata" if name == "--html" else "book") and not (folder / page).is_file():
            print(f"pdf: {folder / page} is missing: build it first (make pdf does)", file=sys.stderr)
            return 1
    if not pathlib.Path(CHROMIUM).exists():
        print(f"pdf: Chromium is not at {CHROMIUM}: install Debian's package 'chromium'",
              file=sys.stderr)
        return 1
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        try:
            if args.only in (None, "errata"):
                print(f"pdf: {errata_pdf(browser, args.html, args.out)}")
            if args.only in (None, "book"):
                print(f"pdf: {book_pdf(browser, args.single, args.out)}")
        finally:
            browser.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
