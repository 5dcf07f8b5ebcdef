"""The built book, as a reader meets it in Chromium: pages, math, images, links, anchors; and on
every page what a reader must not meet (raw tables, raw TeX or ASCII mathematics in the prose,
equations and code wider than the column at 1400 px, prose wider than a 400 px screen, an
uncaptioned figure, a title that names an issue), each check tried on defects put in on purpose.

A check that fails on a page says what it found there; the pages' content is other branches' to
fix (issue 21), so these fail until it is."""
from __future__ import annotations

import json
import pathlib
import posixpath
import re
import urllib.parse

import pytest
from conftest import NARROW, REPO, SITE, WIDE, open_page, site_pages

PAGES = site_pages()
#: The notebooks the book must show, in the order it must show them.
NOTEBOOK_FOLDERS = ("derivations", "reproduce", "extensions")
NOTEBOOKS = [p.relative_to(REPO).as_posix() for folder in NOTEBOOK_FOLDERS
             for p in sorted((REPO / folder).glob("*.ipynb"))]
#: TeX that MathJax would have consumed: seen in a page's text, a formula was left raw.
RAW_TEX = ("$$", "\\displaystyle", "\\[", "\\(", "\\begin{")


#: Raw Markdown table syntax in rendered text: a delimiter row (`| --- |`, `|:-:|`; `---` may be
#: typeset as a dash), or a line of prose that starts and ends with a pipe and holds another.
TABLE_DELIMITER = re.compile(r"\|\s*:?(-{3,}|[–—]+):?\s*(\||$)")
TABLE_ROW = re.compile(r"^\s*\|.*\|.*\|\s*$")
#: TeX in prose (outside code and typeset math): a dollar, a control word or symbol, a braced
#: sub- or superscript.
PROSE_TEX = re.compile(r"\$|\\[A-Za-z]+|\\[()\[\]{}]|[_^]\{")
#: Mathematics written in ASCII in prose, as `x_e`, `omega_r`, `v_r^2` are: a short name with a
#: subscript (not a file or code name of several parts, which has more underscores or a dot or
#: slash), or a caret.  Prose mathematics is typeset (issue 21); this is what it looks like when
#: it is not.
ASCII_MATH = re.compile(r"(?<![\w/.-])[A-Za-z]{1,6}_\{?[A-Za-z0-9]{1,6}\}?(?![\w/.-])|[\w)]\^\{?[\w-]")


def page_of(notebook: str) -> str:
    return str(pathlib.PurePosixPath(notebook).with_suffix(".html"))


def latex_outputs(notebook: str) -> int:
    """How many outputs of the committed notebook carry LaTeX (each is one formula to typeset)."""
    cells = json.loads((REPO / notebook).read_text(encoding="utf-8"))["cells"]
    return sum("text/latex" in out.get("data", {}) for c in cells for out in c.get("outputs", []))


#: The readers' front page, and the pages written for the book.
FRONT = "book/index.html"
BOOK_PAGES = (FRONT, "book/notation.html", "book/references.html", "book/results.html",
              "book/beyond.html", "book/contact_physics.html", "book/course.html",
              "book/every_machine.html", "book/performance.html", "book/errors_and_limits.html")


def test_the_site_has_the_pages_it_should():
    expected = {"README.html", "CONTRIBUTING.html", "CHANGELOG.html", "index.html",
                "paper_errata.html", *BOOK_PAGES} \
        | {page_of(n) for n in NOTEBOOKS}
    missing = sorted(expected - set(PAGES))
    assert not missing, f"pages missing from the book: {missing}"


@pytest.mark.parametrize("name", PAGES)
def test_page_loads_with_no_failed_request_no_outside_request_no_js_error(records, name):
    record = records[name]
    assert record.requests, "the page made no request at all (did it load?)"
    assert not record.outside, f"requests leaving the machine: {record.outside}"
    assert not record.failed, f"failed requests: {record.failed}"
    assert not record.errors, f"JavaScript errors: {record.errors}"


@pytest.mark.parametrize("name", PAGES)
def test_no_raw_tex_and_no_mathjax_error(records, name):
    record = records[name]
    left = [s for s in RAW_TEX if s in record.text]
    assert not left, f"raw TeX in the page's text: {left}"
    assert record.untypeset == 0, f"{record.untypeset} math elements were not typeset"
    assert not record.math_errors, f"MathJax errors: {record.math_errors}"
    # The page names one MathJax entry point; its ~90 components load on demand, not as tags.
    tags = re.findall(r'<script[^>]*src="[^"]*mathjax[^"]*"', (SITE / name).read_text("utf-8"))
    assert len(tags) <= 1, f"{len(tags)} MathJax script tags: {tags[:3]}"


@pytest.mark.parametrize("notebook", NOTEBOOKS)
def test_notebook_page_typesets_every_latex_output(records, notebook):
    name = page_of(notebook)
    assert name in records, f"{notebook} has no page in the book"
    wanted = latex_outputs(notebook)
    assert records[name].formulas >= wanted, \
        f"{records[name].formulas} typeset formulas, the notebook has {wanted} LaTeX outputs"


def test_the_latex_outputs_are_counted():
    """The count above is not vacuous: the derivations carry LaTeX outputs."""
    assert latex_outputs("derivations/02_dynamics_about_A.ipynb") > 10


@pytest.mark.parametrize("name", PAGES)
def test_every_image_has_a_size(records, name):
    for image in records[name].images:
        assert image["width"] > 0 and image["height"] > 0, f"image with no size: {image['src']}"
        assert image["shown"] is None or image["shown"] > 0, f"image drawn 0 wide: {image['src']}"


def _release():
    """The version as pyproject.toml states it and the date as CITATION.cff does (read here, not
    from the book's extension, which the footer comes from)."""
    import tomllib

    import yaml

    version = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["version"]
    date = yaml.safe_load((REPO / "CITATION.cff").read_text())["date-released"]
    return version, str(date)


@pytest.mark.parametrize("name", [p for p in PAGES if p != "index.html"])
def test_every_page_shows_the_release_in_its_footer(records, name):
    version, date = _release()
    assert f"ddmr {version}, released {date}" in records[name].text


_INDEX_AT = """() => {
  const table = document.querySelector('#index table');
  const box = table.closest('.pst-scrollable-table-container') || table.parentElement;
  return {header: [...table.querySelectorAll('thead th')].map(th => th.textContent.trim()),
          width: table.scrollWidth, room: box.clientWidth,
          screen: document.documentElement.clientWidth};
}"""


def test_the_errata_index_fits_a_phone_with_the_key_column_first(page):
    page.set_viewport_size({"width": NARROW, "height": 900})
    open_page(page, (SITE / "paper_errata.html").as_uri())
    index = page.evaluate(_INDEX_AT)
    assert index["header"][0] == "key", index["header"]
    assert index["width"] <= index["room"] + 1 <= index["screen"] + 1, index


def test_the_front_page_shows_the_animation(records):
    sources = [urllib.parse.unquote(i["src"]) for i in records[FRONT].images]
    assert any(s.endswith(".gif") for s in sources), sources


def test_index_html_leads_to_the_front_page(records):
    assert records["index.html"].url == (SITE / FRONT).as_uri()


def test_the_front_page_links_every_notebook_the_notation_and_the_references(records):
    """The reading path names every page; the front page links the reading aids."""
    linked = {urllib.parse.unquote(l.split("#")[0]) for l in records[FRONT].links}
    wanted = [(SITE / page_of(n)).as_uri() for n in NOTEBOOKS] \
        + [(SITE / p).as_uri() for p in BOOK_PAGES[1:]]
    missing = [w for w in wanted if urllib.parse.unquote(w) not in linked]
    assert not missing, f"the front page does not link {missing}"


def _internal_target(link: str):
    """(file in the site, fragment) of a link into the site; None for a link elsewhere."""
    parts = urllib.parse.urlsplit(link)
    if parts.scheme != "file":
        return None
    return pathlib.Path(urllib.parse.unquote(parts.path)), urllib.parse.unquote(parts.fragment)


@pytest.mark.parametrize("name", PAGES)
def test_every_internal_link_and_its_id_exist(records, name):
    broken = []
    for link in records[name].links:
        target = _internal_target(link)
        if target is None:
            continue
        path, fragment = target
        if SITE not in path.parents:
            broken.append(f"{link} (outside the site)")
        elif not path.is_file():
            broken.append(f"{link} (no such file)")
        elif fragment:
            page = path.relative_to(SITE).as_posix()
            if page not in records:
                broken.append(f"{link} (a fragment into a file that is not a page)")
            elif fragment not in records[page].ids:
                broken.append(f"{link} (no id {fragment!r} in {page})")
    assert not broken, "broken links:\n" + "\n".join(broken)


def test_the_links_checked_include_anchors_into_the_errata(records):
    """The link check above has something to check: the notebooks cite errata entries."""
    cited = [l for l in records[page_of("derivations/06_backstepping_law.ipynb")].links
             if "paper_errata.html#e" in l]
    assert cited


def test_navigation_lists_every_notebook_in_name_order(records):
    hrefs = records[FRONT].nav_links
    here = posixpath.dirname(FRONT)
    listed = [posixpath.normpath(posixpath.join(here, urllib.parse.unquote(h.split("#")[0])))
              for h in hrefs]
    order = [listed.index(page_of(n)) if page_of(n) in listed else None for n in NOTEBOOKS]
    assert None not in order, [n for n, i in zip(NOTEBOOKS, order) if i is None]
    assert order == sorted(order), "the navigation does not list the notebooks in name order"


_E33_TOP = """() => {
  const target = document.getElementById('e33');
  if (!target) return null;
  const heading = target.matches('h1,h2,h3,h4') ? target : target.querySelector('h1,h2,h3,h4');
  const box = heading.getBoundingClientRect();
  return {top: box.top, bottom: box.bottom, text: heading.textContent, height: window.innerHeight};
}"""


def test_errata_anchor_e33_brings_the_entry_into_view(page):
    open_page(page, (SITE / "paper_errata.html").as_uri())
    before = page.evaluate(_E33_TOP)
    assert before is not None, "paper_errata.html has no element with id e33"
    assert before["top"] > before["height"], "E33 is in view without the anchor: a vacuous check"
    # A fresh load, as a reader following a citation arrives (not a jump within the page).
    page.goto("about:blank")
    open_page(page, (SITE / "paper_errata.html").as_uri() + "#e33")
    after = page.evaluate(_E33_TOP)
    assert after["text"].startswith("E33."), after["text"]
    assert 0 <= after["top"] and after["bottom"] <= after["height"], after


#: Screenshots for a person to look at: (page, element to scroll to, width).
SCREENSHOTS = {
    "front": (FRONT, None, WIDE),
    "front_phone": (FRONT, None, NARROW),
    "notation": ("book/notation.html", None, WIDE),
    # the first typeset output: a page's first formula may sit in a folded cell
    "derivation": ("derivations/02_dynamics_about_A.html", ".cell_output mjx-container", WIDE),
    "derivation_phone": ("derivations/02_dynamics_about_A.html", ".cell_output mjx-container",
                         NARROW),
    "errata_e33": ("paper_errata.html#e33", None, WIDE),
    "reproduction": ("reproduce/01_main_scenario.html", "main img", WIDE),
    "quoted_numbers": ("reproduce/02_quoted_numbers.html", "div.cell_output table", WIDE),
    "errata_index_phone": ("paper_errata.html", "#index", NARROW),
    "errata_evidence": ("paper_errata.html#e5", None, WIDE),
    "evidence_cell": ("derivations/07_stability_proof.html#paper_scenario-checks", None, WIDE),
    "readme": ("README.html", None, WIDE),
    "results": ("book/results.html", None, WIDE),
    "contact_physics": ("book/contact_physics.html", None, WIDE),
}


@pytest.mark.parametrize("shot", SCREENSHOTS)
def test_screenshot(page, shot):
    """Screenshots for a person to look at (in _build/screenshots/), each checked not blank."""
    target, scroll_to, width = SCREENSHOTS[shot]
    page.set_viewport_size({"width": width, "height": 900})
    path, _, fragment = target.partition("#")
    open_page(page, (SITE / path).as_uri() + (f"#{fragment}" if fragment else ""))
    if scroll_to:
        page.locator(scroll_to).first.scroll_into_view_if_needed()
        page.evaluate("() => window.scrollBy(0, -120)")
    out = SITE.parent / "screenshots"
    out.mkdir(exist_ok=True)
    png = page.screenshot(path=str(out / f"{shot}.png"))
    from io import BytesIO

    from PIL import Image
    colours = Image.open(BytesIO(png)).convert("RGB").getcolors(maxcolors=1 << 16)
    assert colours is None or len(colours) > 20, f"{shot}: a blank screenshot ({len(colours)} colours)"


# --- what a reader must not meet, on every page ------------------------------------------------
# Each check is a function of a page's record, so that test_the_checks_catch_what_they_should
# can run it on a page with defects put in on purpose, and on the same page without them.

def _context(text: str, match: re.Match, width: int = 30) -> str:
    return text[max(0, match.start() - width):match.end() + width].replace("\n", " ")


def raw_table_lines(record) -> list:
    """A table left as pipes: in prose (a Markdown output read as CommonMark), or a delimiter row
    in a code output (a table printed instead of displayed)."""
    return [line.strip()[:80] for line in record.prose.splitlines()
            if TABLE_ROW.match(line) or TABLE_DELIMITER.search(line)] \
        + [line.strip()[:80] for line in record.outputs.splitlines() if TABLE_DELIMITER.search(line)]


def raw_tex(record) -> list:
    """Mathematics in prose is typeset: no `$`, no TeX control word, no braced sub/superscript
    left in the text a reader reads (code, and typeset math with its assistive MathML, excluded)."""
    return [_context(record.prose, m) for m in PROSE_TEX.finditer(record.prose)]


def ascii_math(record) -> list:
    return [_context(record.prose, m, 20) for m in ASCII_MATH.finditer(record.prose)]


def wide_math(record) -> list:
    return [f"{m['width']} > {m['column']} px: {m['text']}" for m in record.wide_math]


def wide_code(record) -> list:
    return [f"{c['width']} > {c['column']} px: {c['text']}" for c in record.wide_code]


def narrow_prose(record) -> list:
    return [f"right edge {e['right']} px: {e['text']}" for e in record.narrow_prose]


def issue_in_title(record) -> list:
    return [record.title] if "issue" in record.title.lower() else []


#: An issue of this project by number (an upstream one, "sympy issue 30215", is a citation), or a
#: folder outside the repository.
OUTSIDE = re.compile(r"(?<!sympy )\b[Ii]ssues? \d+|\.\./shared|shared/paper|/work/")


def issue_or_outside_folder(record) -> list:
    return [_context(record.text, m) for m in OUTSIDE.finditer(record.text)]


def _report(found: list, what: str) -> str:
    return f"{len(found)} {what}:\n" + "\n".join(found[:8])


#: What a reader must not meet on any page: {name: (check, what it finds)}.
READER_CHECKS = {
    "raw_markdown_table": (raw_table_lines, "lines of raw Markdown table"),
    "tex_or_dollar_in_prose": (raw_tex, "raw TeX or $ in the prose"),
    "ascii_math_in_prose": (ascii_math, "pieces of mathematics in ASCII in the prose"),
    "display_math_wider_than_its_column_at_1400px": (
        wide_math, f"display equations wider than their column at {WIDE} px"),
    "code_wider_than_its_column_at_1400px": (
        wide_code, f"code blocks wider than their column at {WIDE} px"),
    "prose_wider_than_the_screen_at_400px": (
        narrow_prose, f"prose elements wider than the screen at {NARROW} px"),
    "issue_number_or_folder_outside_the_repository": (
        issue_or_outside_folder, "issue numbers of this project or folders outside the repository"),
}


#: What the book still shows that a reader must not meet: {(page, check): why it is left}.  Each
#: is an expected failure, and a strict one: the test fails once the page is fixed, until its
#: line is removed here, so the list only shrinks.
STILL_TO_FIX: dict = {
    ("genindex.html", "prose_wider_than_the_screen_at_400px"):
        "Sphinx's index sets its entries in two columns, wider than a phone",
}
#: Pages of code, generated from the docstrings (the API reference and Sphinx's indexes): names
#: such as m_a or tau_R there are Python names, and a $ is a shell variable's, so the checks for
#: mathematics in prose do not apply to them.
CODE_PAGES = {"book/api.html", "genindex.html", "py-modindex.html",
              *(name for name in PAGES if name.startswith("book/api/"))}
PROSE_MATH_CHECKS = {"tex_or_dollar_in_prose", "ascii_math_in_prose"}


@pytest.mark.parametrize("check", READER_CHECKS)
@pytest.mark.parametrize("name", PAGES)
def test_the_page_shows_no(records, name, check):
    if name in CODE_PAGES and check in PROSE_MATH_CHECKS:
        pytest.skip(f"{name} is a page of code")
    find, what = READER_CHECKS[check]
    found = find(records[name])
    if (name, check) in STILL_TO_FIX:
        assert found, f"{name} shows no {what} any more: remove it from STILL_TO_FIX"
        pytest.xfail(f"{STILL_TO_FIX[name, check]}: {_report(found, what)}")
    assert not found, _report(found, what)


def test_what_is_still_to_fix_names_real_pages_and_checks():
    unknown = [key for key in STILL_TO_FIX if key[0] not in PAGES or key[1] not in READER_CHECKS]
    unknown += [page for page in CODE_PAGES if page not in PAGES]
    assert len(CODE_PAGES) > 20, "the API reference has a page per module"
    assert not unknown, f"STILL_TO_FIX names pages or checks that do not exist: {unknown}"


@pytest.mark.parametrize("notebook", NOTEBOOKS)
def test_notebook_images_are_captioned_figures(records, notebook):
    """Every image of a notebook page sits in a <figure> with a non-empty <figcaption>."""
    bare = records[page_of(notebook)].uncaptioned
    assert not bare, _report(bare, "images without a caption")


def test_the_caption_check_sees_the_images(records):
    """Not vacuous: the notebook pages hold images, and each one is checked."""
    assert sum(len(records[page_of(n)].images) for n in NOTEBOOKS) > 10


@pytest.mark.parametrize("name", PAGES)
def test_page_title_does_not_mention_an_issue(records, name):
    assert records[name].title.strip(), "the page has no title"
    found = issue_in_title(records[name])
    assert not found, f"the page title mentions an issue: {found}"


def test_the_navigation_has_a_part_per_folder(records):
    from ddmr_book import PARTS

    assert records[FRONT].nav_captions == [caption for caption, _ in PARTS]


#: Defects put into a clean page, each of which one check must catch; and look-alikes that are
#: not defects (a $ and TeX in code, pipes in a table, pipes and a $ in typeset math, whose assistive
#: MathML holds them as text, a captioned figure).
_DEFECTS = r"""async () => {
  const article = document.querySelector('article');
  const add = html => { const d = document.createElement('div'); d.innerHTML = html;
                        article.appendChild(d); return d; };
  add('<p>| quoted | unit |\n| --- | --- |\n| pose | s |</p>');
  add('<div class="cell_output"><pre>| --- | --- |</pre></div>');
  add('<p>the heading error $\\varphi_e$ stays below \\pi</p>');
  add('<p><code>$HOME \\alpha | --- |</code> and <kbd>$</kbd></p>');
  add('<p>the errors x_e and v_r^2, <code>m_from_T</code>, fig3_path.svg, ext_batch_starts</p>');
  add('<table><tr><td>a</td><td>b</td></tr></table>');
  add('<pre>' + 'x = 1 + '.repeat(60) + '1</pre>');
  add('<p>' + 'unbreakable'.repeat(12) + '</p>');
  add('<img src="' + document.images[0].src + '">');
  add('<figure><img src="' + document.images[0].src + '"></figure>');
  add('<figure><img src="' + document.images[0].src + '"><figcaption> </figcaption></figure>');
  add('<figure><img src="' + document.images[0].src + '"><figcaption>Fig.</figcaption></figure>');
  const wide = add('<div class="math notranslate nohighlight">\\[' + 'x_e + '.repeat(80)
                   + 'x_e\\]</div>');
  const narrow = add('<div class="math notranslate nohighlight">\\[\\lvert v_r \\rvert = 2\\,\\$\\]</div>');
  const inline = add('<p>and <span class="math notranslate nohighlight">\\(' + 'y_e + '.repeat(40)
                     + 'y_e\\)</span> inline</p>');
  document.querySelector('article h1').textContent = 'A page (issue 7)';
  await MathJax.typesetPromise([wide, narrow, inline]);
  return true;
}"""


def test_the_checks_catch_what_they_should(page):
    """Each check finds nothing on a clean page (the front page: math, tables, an image), and
    exactly what was put into it on purpose, and no look-alike."""
    from conftest import measure

    open_page(page, (SITE / FRONT).as_uri())
    clean = measure(page, FRONT)
    checks = [find for find, _ in READER_CHECKS.values()] + [issue_in_title]
    assert [check(clean) for check in checks] == [[]] * len(checks)
    assert clean.formulas > 20 and clean.images, "the clean page has math and an image"
    page.evaluate(_DEFECTS)
    broken = measure(page, FRONT)
    assert len(raw_table_lines(broken)) == 4, raw_table_lines(broken)
    assert len(raw_tex(broken)) == 4, raw_tex(broken)  # $, \varphi, $ and \pi
    assert len(ascii_math(broken)) == 3, ascii_math(broken)  # the raw \varphi_e, x_e, v_r^2
    assert len(wide_math(broken)) == 1 and "x_e + x_e" in wide_math(broken)[0]
    assert len(wide_code(broken)) == 1 and "x = 1 +" in wide_code(broken)[0]
    assert [e for e in narrow_prose(broken) if "unbreakable" in e], narrow_prose(broken)
    assert [e for e in narrow_prose(broken) if "inline math: y_e + y_e" in e], narrow_prose(broken)
    assert len(broken.uncaptioned) == len(clean.uncaptioned) + 3  # bare, no or empty caption
    assert issue_in_title(broken)
    assert issue_or_outside_folder(broken) and "issue 7" in issue_or_outside_folder(broken)[0]


def test_open_page_waits_for_a_pending_request_and_names_it(page):
    """A page counts as loaded only once no request is pending: an image asked for after the load
    event (as MathJax asks for its fonts) and never answered makes open_page fail, naming it."""
    held = []
    page.route(lambda url: url.endswith("/held-by-the-test.png"), held.append)  # never answered
    page.add_init_script("window.addEventListener('load', () => setTimeout(() => {"
                         " new Image().src = 'held-by-the-test.png'; }, 100))")
    # 20 s: time for a loaded machine to load the page itself (12 s seen at a load of 10), which
    # the same bound covers
    with pytest.raises(TimeoutError, match=r"pending after 20000 ms: file:.*/held-by-the-test.png"):
        open_page(page, (SITE / FRONT).as_uri(), timeout_ms=20_000)
    assert held, "the image was not requested: the check held nothing"
