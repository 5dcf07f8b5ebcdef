"""The built book, as a reader meets it in Chromium: pages, math, images, links, anchors."""
from __future__ import annotations

import json
import pathlib
import re
import urllib.parse

import pytest
from conftest import REPO, SITE, open_page, site_pages

PAGES = site_pages()
#: The notebooks the book must show, in the order it must show them.
NOTEBOOK_FOLDERS = ("derivations", "reproduce", "extensions")
NOTEBOOKS = [p.relative_to(REPO).as_posix() for folder in NOTEBOOK_FOLDERS
             for p in sorted((REPO / folder).glob("*.ipynb"))]
#: TeX that MathJax would have consumed: seen in a page's text, a formula was left raw.
RAW_TEX = ("$$", "\\displaystyle", "\\[", "\\(", "\\begin{")


def page_of(notebook: str) -> str:
    return str(pathlib.PurePosixPath(notebook).with_suffix(".html"))


def latex_outputs(notebook: str) -> int:
    """How many outputs of the committed notebook carry LaTeX (each is one formula to typeset)."""
    cells = json.loads((REPO / notebook).read_text(encoding="utf-8"))["cells"]
    return sum("text/latex" in out.get("data", {}) for c in cells for out in c.get("outputs", []))


def test_the_site_has_the_pages_it_should():
    expected = {"README.html", "index.html", "paper_errata.html"} | {page_of(n) for n in NOTEBOOKS}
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


def test_the_front_page_shows_the_animation(records):
    sources = [urllib.parse.unquote(i["src"]) for i in records["README.html"].images]
    assert any(s.endswith(".gif") for s in sources), sources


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


def test_navigation_lists_every_notebook_in_name_order(page):
    open_page(page, (SITE / "README.html").as_uri())
    hrefs = page.eval_on_selector_all(".bd-docs-nav a.reference.internal",
                                      "links => links.map(a => a.getAttribute('href'))")
    listed = [urllib.parse.unquote(h.split("#")[0]) for h in hrefs]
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


SCREENSHOTS = {
    "derivation": ("derivations/02_dynamics_about_A.html", "mjx-container"),
    "errata_e33": ("paper_errata.html#e33", None),
    "reproduction": ("reproduce/01_main_scenario.html", "main img"),
}


@pytest.mark.parametrize("shot", SCREENSHOTS)
def test_screenshot(page, shot):
    """Screenshots for a person to look at (in _build/screenshots/), each checked not blank."""
    target, scroll_to = SCREENSHOTS[shot]
    open_page(page, (SITE / target.split("#")[0]).as_uri() + ("#" + target.split("#")[1]
                                                              if "#" in target else ""))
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
