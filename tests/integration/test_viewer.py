"""The viewer page in headless Chromium (Debian's, via Playwright's executable_path)."""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest

pytestmark = pytest.mark.processes  # service workers / servers / subprocesses

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    port = _free_port()
    env = {**os.environ, "PIPECHAIN_DATA": str(tmp_path_factory.mktemp("data"))}
    proc = subprocess.Popen([sys.executable, "-m", "cli", "serve", "--port", str(port)],
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    base = f"http://127.0.0.1:{port}"
    try:
        for _ in range(200):
            try:
                if httpx.get(f"{base}/healthz", timeout=1).status_code == 200:
                    break
            except httpx.HTTPError:
                time.sleep(0.1)
        else:
            raise RuntimeError("the service did not start")
        yield base
    finally:
        proc.terminate()
        proc.wait(timeout=20)


def test_page_updates_when_the_slope_changes(server, tmp_path):
    assert Path(CHROMIUM).exists(), "make test installs Debian's chromium; it is missing"
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        page = browser.new_page(viewport={"width": 1000, "height": 1100})
        page.goto(server + "/")
        outcome = page.get_by_test_id("outcome")
        page.wait_for_function("document.querySelector('#picture svg') !== null")
        first_text = outcome.inner_text()
        first_svg = page.inner_html("#picture")
        assert first_text.split()[0] in {"exit", "returned", "corner"}
        page.fill("#slope", "5/2")
        page.wait_for_function(
            "(old) => document.querySelector('#outcome').innerText !== old", arg=first_text)
        page.wait_for_function(
            "(old) => document.querySelector('#picture').innerHTML !== old", arg=first_svg)
        assert outcome.inner_text() != first_text
        # an invalid slope shows the API's error beside the slope field
        page.fill("#slope", "tan(1)")
        page.wait_for_function(
            "document.querySelector('.error[data-for=slope]').innerText.length > 0")
        assert "transcendental" in page.inner_text(".error[data-for=slope]")
        page.fill("#slope", "5/2")
        page.wait_for_function("document.querySelector('#outcome').innerText !== 'invalid input'")
        shot = tmp_path / "viewer.png"
        page.screenshot(path=str(shot), full_page=True)
        assert shot.stat().st_size > 10_000
        if os.environ.get("PIPECHAIN_SCREENSHOT"):
            shutil.copy(shot, os.environ["PIPECHAIN_SCREENSHOT"])
        browser.close()


def test_page_draws_circular_joints_as_arcs(server):
    """Circular joints (docs/joints.md): the picture's outline has SVG arcs, the strip says
    it is not drawn, and a bad radius shows the API's error beside the joints field."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        page = browser.new_page(viewport={"width": 1000, "height": 1100})
        page.goto(server + "/")
        page.wait_for_function("document.querySelector('#picture svg') !== null")
        page.fill("#joints", "1/2, square")
        page.wait_for_function(
            "(document.querySelector('#picture path') || {getAttribute: () => ''})"
            ".getAttribute('d').includes(' A ')")
        assert "not drawn with circular joints" in page.inner_text("#strip")
        assert page.inner_text("#outcome").split()[0] in {"exit", "returned", "corner"}
        page.fill("#joints", "-1, square")
        page.wait_for_function(
            "document.querySelector('.error[data-for=joints]').innerText.length > 0")
        assert "chain.joints[0].inner_radius" in page.inner_text(".error[data-for=joints]")
        browser.close()


def test_the_exact_map_shows_a_clicked_cell_and_its_trajectory(server):
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        page = browser.new_page(viewport={"width": 1000, "height": 1400})
        page.goto(server + "/")
        page.wait_for_function("document.querySelector('#picture svg') !== null")
        page.fill("#lengths", "5, 3, 4")
        page.fill("#turns", "right, left")
        page.fill("#slopes", "1:4")
        page.click("#drawmap")
        page.wait_for_function("document.querySelectorAll('#map polygon.cell').length > 0")
        assert page.locator("#map polygon.cell").count() == 50
        assert "[4/3, 3/2]" in page.inner_text("#cell")  # the guaranteed-escape slopes
        cell = page.locator("#map polygon.cell[data-outcome=returned]").first
        want = cell.get_attribute("data-bounces")
        cell.dispatch_event("click")
        page.wait_for_function("document.querySelector('#cell').innerText.includes('itinerary')")
        assert page.inner_text("#cell").startswith(f"cell {cell.get_attribute('data-cell')}: "
                                                   "returned")
        page.wait_for_function(
            "(b) => document.querySelector('#outcome').innerText.startsWith("
            "`returned after ${b} bounces`)", arg=want)
        assert page.input_value("#slope") == cell.get_attribute("data-slope")
        page.fill("#slopes", "2:1")
        page.click("#drawmap")
        page.wait_for_function(
            "document.querySelector('.error[data-for=slopes]').innerText.length > 0")
        assert page.inner_text(".error[data-for=slopes]").startswith("slopes")
        browser.close()


def test_page_draws_a_network_preset_and_names_a_bad_field(server):
    """The network presets (docs/networks.md): a T-junction is decided and drawn, the ring's
    free start is trapped, and a bad opening shows the API's field."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        page = browser.new_page(viewport={"width": 1000, "height": 1600})
        page.goto(server + "/")
        page.wait_for_function("document.querySelector('#net-picture svg') !== null")
        assert page.inner_text("#net-outcome").startswith("exit by ")
        assert page.locator("#net-picture polyline").count() == 1
        page.select_option("#net-preset", "trapped")
        page.wait_for_function(
            "document.querySelector('#net-outcome').innerText.startsWith('trapped')")
        assert "period 10" in page.inner_text("#net-outcome")
        page.fill("#net-spec", '{"network": {"t_junction": {"bar": "5", "stem": "2"}}, '
                               '"start": {"opening": "up", "offset": "1/2", "slope": "1"}}')
        page.wait_for_function(
            "document.querySelector('.error[data-for=network]').innerText.length > 0")
        assert page.inner_text(".error[data-for=network]").startswith("start.opening: ")
        browser.close()
