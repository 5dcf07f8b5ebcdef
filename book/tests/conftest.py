"""The book in a real browser: Playwright (PyPI) driving the system's Chromium (Debian's package).

`make test-book` builds the site and runs these tests.  BOOK_HTML names another built site (a
copy broken on purpose, say); BOOK_CHROMIUM another Chromium.  Every page is opened once, from
the file system as a reader opens it, and what the checks need is recorded.
"""
from __future__ import annotations

import dataclasses
import os
import pathlib
import re
import shutil
import urllib.parse

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
SITE = pathlib.Path(os.environ.get("BOOK_HTML", REPO / "_build" / "html")).resolve()
CHROMIUM = os.environ.get("BOOK_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
# Headless, and none of Chromium's own traffic at start (updates, sync, field trials).
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync", "--no-first-run"]
VIEWPORT = {"width": 1280, "height": 900}
#: URL schemes that never leave the machine.
LOCAL_SCHEMES = ("file:", "data:", "blob:", "about:")


def pytest_sessionstart(session):
    """Stop at once, with what is missing, when the browser or the site is not there."""
    if not pathlib.Path(CHROMIUM).exists():
        pytest.exit(f"the book's browser tests need Chromium, not found at {CHROMIUM}: install "
                    "Debian's package 'chromium' (apt-get install -y chromium)", returncode=3)
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        pytest.exit("the book's browser tests need the PyPI package 'playwright' "
                    "(pinned in environment.txt): make .venv/.installed", returncode=3)
    if not (SITE / "README.html").is_file():
        pytest.exit(f"no built book at {SITE}: run `make book` first", returncode=3)


def site_pages():
    """Every HTML page of the site, relative to it, in name order (the assets excluded)."""
    return sorted(p.relative_to(SITE).as_posix() for p in SITE.rglob("*.html")
                  if p.relative_to(SITE).parts[0] not in ("_static", "_downloads", "_images"))


@dataclasses.dataclass
class PageRecord:
    """What one page did and showed, once loaded and typeset."""

    name: str
    requests: list
    outside: list
    failed: list
    errors: list
    text: str
    formulas: int
    math_errors: list
    untypeset: int
    images: list
    links: list
    ids: set


_COLLECT = """() => {
  const main = document.querySelector('main') || document.body;
  const copy = main.cloneNode(true);
  copy.querySelectorAll('.cell_input, script, style').forEach(e => e.remove());
  const errors = [...document.querySelectorAll('mjx-merror, [data-mjx-error]')]
      .map(e => e.getAttribute('data-mjx-error') || e.textContent);
  const undefinedMacros = [...document.querySelectorAll('mjx-container [style*="color: red"], '
      + 'mjx-container [mathcolor="red"]')].map(e => e.textContent);
  return {
    text: copy.innerText,
    formulas: main.querySelectorAll('mjx-container').length,
    math_errors: errors.concat(undefinedMacros),
    untypeset: [...main.querySelectorAll('div.math, span.math')]
        .filter(e => !e.querySelector('mjx-container')).length,
    images: [...document.images].map(i => ({src: i.currentSrc || i.src, width: i.naturalWidth,
        height: i.naturalHeight, shown: main.contains(i) ? i.getBoundingClientRect().width : null})),
    links: [...document.querySelectorAll('a[href]')].map(a => a.href),
    ids: [...document.querySelectorAll('[id]')].map(e => e.id)
        .concat([...document.querySelectorAll('a[name]')].map(e => e.name)),
  };
}"""


_REFRESH = re.compile(r'<meta http-equiv="refresh" content="0; url=([^"]+)">')


def open_page(page, url, timeout_ms=30_000):
    """Go to `url` and wait until MathJax (where the page loads it) has typeset and fonts are in.
    A page that redirects (index.html) is followed to where it sends the browser."""
    page.goto(url, wait_until="load", timeout=timeout_ms)
    path = pathlib.Path(urllib.parse.unquote(urllib.parse.urlsplit(url).path))
    redirect = _REFRESH.search(path.read_text(encoding="utf-8")) if path.suffix == ".html" else None
    if redirect:
        page.wait_for_url(urllib.parse.urljoin(url, redirect.group(1)), timeout=timeout_ms)
        page.wait_for_load_state("load", timeout=timeout_ms)
    if page.evaluate("() => !!document.querySelector('script[src*=\"mathjax\"]')"):
        page.wait_for_function("() => window.MathJax && MathJax.startup && MathJax.startup.promise",
                               timeout=timeout_ms)
        page.evaluate("() => MathJax.startup.promise")
    page.evaluate("() => document.fonts.ready.then(() => true)")
    # Late requests (fonts, MathJax components) are recorded too.  Playwright reports network
    # idle for file:// pages only when the context routes requests, as every context here does.
    page.wait_for_load_state("networkidle", timeout=timeout_ms)


@pytest.fixture(scope="session")
def browser():
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        chromium = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS, headless=True)
        yield chromium
        chromium.close()


@pytest.fixture
def page(browser):
    context = browser.new_context(viewport=VIEWPORT)
    # Nothing may leave the machine: anything but a local URL is refused (and recorded).
    context.route(lambda url: not url.startswith(LOCAL_SCHEMES), lambda route: route.abort())
    yield context.new_page()
    context.close()


@pytest.fixture(scope="session")
def records(browser):
    """Every page of the site, opened once: {relative path: PageRecord}."""
    out = {}
    context = browser.new_context(viewport=VIEWPORT)
    context.route(lambda url: not url.startswith(LOCAL_SCHEMES), lambda route: route.abort())
    for name in site_pages():
        page = context.new_page()  # a fresh page each time: its listeners go with it
        requests, failed, errors = [], [], []
        page.on("request", lambda r, log=requests: log.append(r.url))
        page.on("requestfailed", lambda r, log=failed: log.append(f"{r.url}: {r.failure}"))
        page.on("pageerror", lambda e, log=errors: log.append(f"uncaught: {e}"))
        page.on("console", lambda m, log=errors: log.append(f"console.error: {m.text}")
                if m.type == "error" else None)
        open_page(page, (SITE / name).as_uri())
        data = page.evaluate(_COLLECT)
        page.close()
        out[name] = PageRecord(
            name=name, requests=requests,
            outside=[u for u in requests if not u.startswith(LOCAL_SCHEMES)], failed=failed,
            errors=errors, text=data["text"], formulas=data["formulas"],
            math_errors=data["math_errors"], untypeset=data["untypeset"], images=data["images"],
            links=data["links"], ids=set(data["ids"]))
    context.close()
    return out
