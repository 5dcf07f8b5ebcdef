"""extensions/08_your_robot.ipynb in a real JupyterLab, in Chromium: its sliders re-run the loop.

`make test-lab` runs this file (its name keeps it out of `make test`, which has no browser): the
test starts a JupyterLab server on 127.0.0.1 only, with a token, on a copy of the notebook and its
robot file in a temporary folder (the tree is not written), opens the notebook in Playwright's
Chromium (Debian's package; LAB_CHROMIUM names another), runs every cell, moves a slider by
typing a value into its readout, and checks that the figure and the verdicts are redrawn.  The
server is stopped at the end, whatever happened.
"""
from __future__ import annotations

import os
import pathlib
import re
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.request

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
NOTEBOOK = REPO / "extensions" / "08_your_robot.ipynb"
ROBOT_FILE = REPO / "extensions" / "your_robot.toml"
CHROMIUM = os.environ.get("LAB_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync", "--no-first-run"]
#: How long the server, the kernel and the cells may take (s) on a loaded machine.
START_TIMEOUT, RUN_TIMEOUT = 120, 420


def _free_port():
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@pytest.fixture
def lab(tmp_path):
    """(url, token) of a JupyterLab server on 127.0.0.1, started here and stopped afterwards."""
    if not pathlib.Path(CHROMIUM).exists():
        pytest.fail(f"the JupyterLab test needs Chromium, not found at {CHROMIUM}: install "
                    f"Debian's package 'chromium' (apt-get install -y chromium)")
    root = tmp_path / "lab"
    root.mkdir()
    shutil.copy(NOTEBOOK, root)
    shutil.copy(ROBOT_FILE, root)
    state = tmp_path / "state"
    env = {**os.environ, "DDMR_FIGURES_DIR": str(tmp_path / "figures"),
           "JUPYTER_CONFIG_DIR": str(state / "config"), "JUPYTER_RUNTIME_DIR": str(state / "run"),
           "JUPYTERLAB_SETTINGS_DIR": str(state / "settings"),
           "JUPYTERLAB_WORKSPACES_DIR": str(state / "workspaces"), "IPYTHONDIR": str(state / "ipython")}
    port, token = _free_port(), secrets.token_hex(16)
    server = subprocess.Popen(
        [sys.executable, "-m", "jupyterlab", "--no-browser", "--ip=127.0.0.1", f"--port={port}",
         f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={root}",
         "--ServerApp.port_retries=0", "--ServerApp.allow_root=True", "--LabApp.news_url=None",
         "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate"],
        env=env, stdout=subprocess.DEVNULL, stderr=open(tmp_path / "server.log", "w"),
        start_new_session=True)
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + START_TIMEOUT
        while True:
            try:
                with urllib.request.urlopen(f"{url}/api/status?token={token}", timeout=5):
                    break
            except OSError:
                if server.poll() is not None or time.monotonic() > deadline:
                    pytest.fail(f"JupyterLab did not start: {(tmp_path / 'server.log').read_text()}")
                time.sleep(0.5)
        yield url, token
    finally:
        os.killpg(server.pid, signal.SIGTERM)
        try:
            server.wait(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(server.pid, signal.SIGKILL)
            server.wait()


def test_a_slider_reruns_the_loop_in_jupyterlab(lab):
    from playwright.sync_api import sync_playwright

    url, token = lab
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS)
        try:
            page = browser.new_page(viewport={"width": 1400, "height": 1000})
            page.goto(f"{url}/lab/tree/{NOTEBOOK.name}?token={token}")
            page.wait_for_selector(".jp-Notebook", timeout=START_TIMEOUT * 1000)
            # "Run All Cells" before the kernel is connected runs nothing (seen: every cell left
            # at [ ] for 7 minutes): wait for the status bar's idle kernel first
            page.get_by_text(re.compile(r"\(ipykernel\) \| Idle")).wait_for(
                timeout=START_TIMEOUT * 1000)
            page.get_by_role("menuitem", name="Run", exact=True).click()
            page.get_by_role("menuitem", name="Run All Cells", exact=True).click()
            image = page.locator("img.widget-image")
            image.wait_for(timeout=RUN_TIMEOUT * 1000)
            page.wait_for_function("() => document.querySelector('img.widget-image').src",
                                   timeout=RUN_TIMEOUT * 1000)
            verdicts = page.locator(".widget-html").first
            before = (image.get_attribute("src"), verdicts.inner_text())
            assert "Settling" in before[1] and "Friction" in before[1]

            readout = page.locator(".widget-slider .widget-readout").first   # the slider of k1
            readout.click()
            page.keyboard.press("Control+A")
            page.keyboard.type("1.5")
            page.keyboard.press("Enter")
            page.wait_for_function(
                "old => document.querySelector('img.widget-image').src !== old", arg=before[0],
                timeout=RUN_TIMEOUT * 1000)
            page.wait_for_function(
                "old => document.querySelector('.widget-html').innerText !== old", arg=before[1],
                timeout=RUN_TIMEOUT * 1000)
            after = (image.get_attribute("src"), verdicts.inner_text())
            assert after[0] != before[0] and after[1] != before[1]
            assert readout.inner_text().strip() == "1.50"
        finally:
            browser.close()
