"""The PDF edition (`make test-pdf`, after `make pdf`): the errata report and the whole book.

Read back with poppler's pdftotext, pdfimages and pdftoppm (Debian's poppler-utils) and with
pypdf: every erratum is in the report, each page carries the version and the date, no raw TeX is
left in the prose, every figure of the book is in the book, the outline and the title page's
contents are links, nothing names an issue of this project or a folder outside the repository.
The pages with the most mathematics are rendered as PNG files for a person to look at.  Each
check is also run on a small PDF made with the defect it looks for, and must find it.
"""
from __future__ import annotations

import collections
import importlib.util
import os
import pathlib
import re
import shutil
import subprocess

import pytest
from conftest import REPO

PDF = pathlib.Path(os.environ.get("BOOK_PDF", REPO / "_build" / "pdf")).resolve()
HTML = REPO / "_build" / "html"
SINGLE = REPO / "_build" / "singlehtml"
ERRATA_PDF, BOOK_PDF = PDF / "errata.pdf", PDF / "book.pdf"
#: TeX a reader must not meet in the prose of a printed page (code and outputs may hold it).
RAW_TEX = re.compile(r"\$|\\frac|\\boxed|\\begin\{|\\dot\b|\\varphi")
#: An issue of this project named (an upstream one, "sympy issue 30215", is a citation).
ISSUE = re.compile(r"(?<!sympy )(?<!SymPy's )\b[Ii]ssues? \d+")
OUTSIDE = re.compile(r"\.\./shared|/work/|shared/paper")


def _errata_tool():
    spec = importlib.util.spec_from_file_location("errata", REPO / "tools" / "errata.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _release():
    import ddmr_book

    return ddmr_book.VERSION, ddmr_book.RELEASE_DATE


def pdf_pages(path: pathlib.Path) -> list[str]:
    """The text of each page (pdftotext, in reading order)."""
    if shutil.which("pdftotext") is None:
        pytest.fail("make test-pdf needs pdftotext: install Debian's package poppler-utils")
    out = subprocess.run(["pdftotext", "-enc", "UTF-8", str(path), "-"], capture_output=True,
                         text=True, check=True).stdout
    return out.split("\f")[:-1] if out.endswith("\f") else out.split("\f")


def _normal(text: str) -> str:
    return " ".join(text.split())


def code_text(html_path: pathlib.Path) -> list[str]:
    """The code and outputs of a built page (blocks and inline code), whitespace collapsed, the
    longest first: text that may hold TeX."""
    from bs4 import BeautifulSoup

    soup = BeautifulSoup(html_path.read_text("utf-8"), "html.parser")
    pieces = {_normal(e.get_text()) for e in soup.select("pre, code, kbd, samp, .highlight")}
    return sorted((p for p in pieces if p), key=len, reverse=True)


# --- the checks, each a function of the PDF's pages, so that the self-test can run it ---------

def missing_entries(pages: list[str], ids: list[str]) -> list[str]:
    text = "\n".join(pages)
    return [i for i in ids if not re.search(rf"(^|\n){i}\. ", text)]


def pages_without_release(pages: list[str], version: str, date: str) -> list[int]:
    """The numbers (from 1) of the pages whose text lacks `version V, DATE` or `page N of M`."""
    return [n for n, text in enumerate(pages, start=1)
            if f"version {version}, {date}" not in _normal(text)
            or not re.search(rf"page {n} of {len(pages)}\b", _normal(text))]


def raw_tex_in_prose(pages: list[str], code: list[str]) -> list[str]:
    """Lines with raw TeX outside code: a line that is a piece of a code block or output, or
    whose TeX sits in its inline code, is not prose."""
    blocks = "\n".join(code)
    inline = [c for c in code if RAW_TEX.search(c) and len(c) < 80]
    found = []
    for n, text in enumerate(pages, start=1):
        for line in text.splitlines():
            if not RAW_TEX.search(line) or _normal(line) in blocks:
                continue
            rest = _normal(line)
            for piece in inline:
                rest = rest.replace(piece, " ")
            if RAW_TEX.search(rest):
                found.append(f"page {n}: {line.strip()[:90]}")
    return found


def issues_or_outside_folders(pages: list[str]) -> list[str]:
    text = "\n".join(pages)
    return [m.group(0) for pattern in (ISSUE, OUTSIDE) for m in pattern.finditer(text)]


def outline(path: pathlib.Path) -> list[tuple[str, int]]:
    """(title, page index) of every item of the PDF's outline, in order."""
    from pypdf import PdfReader

    reader = PdfReader(str(path))

    def walk(items):
        for item in items:
            if isinstance(item, list):
                yield from walk(item)
            else:
                yield _normal(item.title), reader.get_destination_page_number(item)
    return list(walk(reader.outline))


def outline_titles(path: pathlib.Path) -> list[str]:
    return [title for title, _ in outline(path)]


#: The title of the API reference's first page: from it to the end the book is code (docstrings),
#: where a $ or a TeX name is a Python string's, as book/tests/test_book.py's CODE_PAGES say.
API_TITLE = "API reference"


def prose_pages(pages: list[str], path: pathlib.Path) -> list[str]:
    """The pages before the API reference (all of them if it has none)."""
    starts = [page for title, page in outline(path) if title == API_TITLE]
    return pages[:starts[0]] if starts else pages


def internal_links(path: pathlib.Path, page_index: int) -> int:
    """How many link annotations of a page jump within the document."""
    from pypdf import PdfReader

    page = PdfReader(str(path)).pages[page_index]
    count = 0
    for annotation in page.get("/Annots") or []:
        annotation = annotation.get_object()
        action = annotation.get("/A")
        if annotation.get("/Subtype") == "/Link" and (
                "/Dest" in annotation or (action and action.get_object().get("/S") == "/GoTo")):
            count += 1
    return count


# --- the errata report ------------------------------------------------------------------------

@pytest.fixture(scope="module")
def errata_pages():
    assert ERRATA_PDF.is_file(), f"no {ERRATA_PDF}: run make pdf"
    return pdf_pages(ERRATA_PDF)


@pytest.fixture(scope="module")
def book_pages():
    assert BOOK_PDF.is_file(), f"no {BOOK_PDF}: run make pdf"
    return pdf_pages(BOOK_PDF)


ENTRIES = _errata_tool().parse()


def test_the_errata_report_has_every_entry_and_its_citation_line(errata_pages):
    assert not missing_entries(errata_pages, [e["id"] for e in ENTRIES])
    text = _normal("\n".join(errata_pages))
    assert text.count("Cite as:") == len(ENTRIES) + 1  # and the title page's
    solid = re.sub(r"\s", "", text)  # a long name may wrap anywhere in its code span
    for entry in ENTRIES:  # the evidence named, though its links lead out of the report
        for item in _errata_tool().evidence_items(entry):
            assert re.sub(r"\s", "", item) in solid, (entry["id"], item)


def test_the_errata_report_opens_with_its_title_page(errata_pages):
    version, date = _release()
    first = _normal(errata_pages[0])
    for part in ("Errata to Mao and Dai", "The ddmr project contributors", f"Version {version}, {date}",
                 "Contents", "How to cite", "Summary", "Index", "Entries"):
        assert part in first, part
    assert internal_links(ERRATA_PDF, 0) >= 4, "the title page's contents are not links"


def test_the_errata_outline_and_index_lead_to_every_entry(errata_pages):
    titles = outline_titles(ERRATA_PDF)
    for entry in ENTRIES:
        assert any(t.startswith(f"{entry['id']}. ") for t in titles), entry["id"]
    start = next(n for n, text in enumerate(errata_pages) if "where: what" in text)
    end = next(n for n, text in enumerate(errata_pages) if re.search(r"(^|\n)E1\. ", text))
    assert sum(internal_links(ERRATA_PDF, n) for n in range(start, end + 1)) >= len(ENTRIES), \
        "the index's entries are not links"


@pytest.mark.parametrize("which", ["errata", "book"])
def test_every_page_carries_the_version_the_date_and_its_number(which, errata_pages, book_pages):
    pages = errata_pages if which == "errata" else book_pages
    assert len(pages) > (10 if which == "errata" else 100)
    assert not pages_without_release(pages, *_release())


@pytest.mark.parametrize("which", ["errata", "book"])
def test_no_raw_tex_in_the_prose(which, errata_pages, book_pages):
    pages, html = ((errata_pages, HTML / "paper_errata.html") if which == "errata"
                   else (prose_pages(book_pages, BOOK_PDF), SINGLE / "book" / "index.html"))
    found = raw_tex_in_prose(pages, code_text(html))
    assert not found, f"{len(found)} lines with raw TeX in prose:\n" + "\n".join(found[:10])


@pytest.mark.parametrize("which", ["errata", "book"])
def test_nothing_names_an_issue_or_a_folder_outside_the_repository(which, errata_pages, book_pages):
    found = issues_or_outside_folders(errata_pages if which == "errata" else book_pages)
    assert not found, found


# --- the book ---------------------------------------------------------------------------------

def _book_soup():
    from bs4 import BeautifulSoup

    return BeautifulSoup((SINGLE / "book" / "index.html").read_text("utf-8"), "html.parser")


def test_every_page_of_the_book_is_in_it(book_pages):
    titles = outline_titles(BOOK_PDF)
    soup = _book_soup()
    pages = [s["id"].removeprefix("document-") for s in soup.select('span[id^="document-"]')]
    assert len(pages) > 40, pages
    headings = []
    for span in soup.select('span[id^="document-"]'):
        heading = span.find_next(re.compile(r"^h[1-6]$"))  # singlehtml nests each page's title
        headings.append(_normal(heading.get_text()).rstrip("#").strip())
    missing = [h for h in headings if not any(t.startswith(h[:40]) for t in titles)]
    assert not missing, f"pages of the book not in the PDF's outline: {missing}"


def test_every_figure_of_the_book_is_in_it(book_pages):
    soup = _book_soup()
    # each caption by its longest run of words between formulas (typeset in the PDF, TeX here)
    captions = [max(re.split(r"\\\(.*?\\\)", _normal(c.get_text())), key=len)
                for c in soup.select("figure figcaption")]
    assert len(captions) > 20, len(captions)
    solid = re.sub(r"\s", "", "".join(book_pages))
    missing = [c[:60] for c in captions if re.sub(r"\s", "", c[:60]) not in solid]
    assert not missing, f"figure captions not in the PDF: {missing}"
    # as many pictures as the book has raster images, each at least 100 px wide (not the 16 px
    # icon Chromium prints for an image that did not load)
    listed = subprocess.run(["pdfimages", "-list", str(BOOK_PDF)], capture_output=True, text=True,
                            check=True).stdout.splitlines()[2:]
    pictures = [row for row in listed if int(row.split()[3]) >= 100]
    rasters = {i["src"] for i in soup.select("article img, main img")
               if not i["src"].endswith(".svg")}
    assert len(rasters) > 20 and len(pictures) >= len(rasters), (len(pictures), len(rasters))


# --- a person looks at the pages with the most mathematics ---------------------------------------

#: Characters a typeset formula prints and prose rarely does.
MATH_CHARS = re.compile(r"[\u0370-\u03ff\u2200-\u22ff\u2032\u00b7\u2061-\u2064=+−]")


def most_math(pages: list[str], n: int = 3) -> list[int]:
    counts = collections.Counter({i: len(MATH_CHARS.findall(text)) for i, text in enumerate(pages, 1)})
    return [page for page, _ in counts.most_common(n)]


@pytest.mark.parametrize("which", ["errata", "book"])
def test_the_pages_with_the_most_mathematics_are_rendered_to_look_at(which, errata_pages, book_pages):
    from PIL import Image

    pages, path = (errata_pages, ERRATA_PDF) if which == "errata" else (book_pages, BOOK_PDF)
    out = PDF / "pages"
    out.mkdir(exist_ok=True)
    for number in most_math(pages):
        stem = out / f"{which}-{number:03d}"
        subprocess.run(["pdftoppm", "-png", "-r", "90", "-f", str(number), "-l", str(number),
                        "-singlefile", str(path), str(stem)], check=True)
        colours = Image.open(f"{stem}.png").convert("RGB").getcolors(maxcolors=1 << 16)
        assert colours is None or len(colours) > 20, f"{stem}.png is blank"


# --- each check finds the defect it looks for ---------------------------------------------------

_DEFECTS = """<!DOCTYPE html><html><head><meta charset="utf-8"></head><body>
<h1>Errata</h1>
<h3>E1. Sec. 1: a thing</h3><p>Fine.</p>
<p>A formula left raw: $x_e$ and \\frac{1}{2} in prose.</p>
<pre>echo $HOME \\frac{code}</pre>
<p>In prose, inline code may hold it: write <code>$...$</code> and <code>\\boxed{}</code>.</p>
<p>As issue 7 says, see ../shared/paper/.</p>
<div style="break-before: page"><h3>E3. Sec. 3: another</h3></div>
</body></html>"""


def test_the_checks_catch_what_they_should(tmp_path):
    from playwright.sync_api import sync_playwright

    from conftest import CHROMIUM, CHROMIUM_FLAGS

    page_html = tmp_path / "defects.html"
    page_html.write_text(_DEFECTS, encoding="utf-8")
    version, date = _release()
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS, headless=True)
        page = browser.new_page()
        page.goto(page_html.as_uri())
        # one PDF with the version and the date in its footer, one without
        for name, footer in (("good", f"version {version}, {date}"), ("bad", "no version")):
            page.pdf(path=str(tmp_path / f"{name}.pdf"), display_header_footer=True,
                     header_template="<span></span>",
                     footer_template=f'<div style="font-size:8pt">{footer}, page '
                                     '<span class="pageNumber"></span> of '
                                     '<span class="totalPages"></span></div>')
        browser.close()
    pages = pdf_pages(tmp_path / "good.pdf")
    assert len(pages) == 2
    assert missing_entries(pages, ["E1", "E2", "E3"]) == ["E2"]  # an erratum removed
    assert pages_without_release(pages, version, date) == []
    assert pages_without_release(pdf_pages(tmp_path / "bad.pdf"), version, date) == [1, 2]
    raw = raw_tex_in_prose(pages, code_text(page_html))
    assert len(raw) == 1 and "$x_e$" in raw[0] and "\\frac{1}{2}" in raw[0], raw  # not the <pre>
    assert issues_or_outside_folders(pages) == ["issue 7", "../shared"]
