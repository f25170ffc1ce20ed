"""Shared fixtures and the tolerances of the test suite (kept in one place)."""

import numpy as np
import pytest

from hpmodel.params import Parameters

#: relative tolerance for thesis table values (issue #2: within 0.5 %)
TABLE_REL = 0.005
#: relative agreement between generated CasADi code and direct sympy evaluation
CODEGEN_REL = 1e-10
#: absolute power-balance tolerance [W] at forces of order 1e4 N and velocities of order 1 m/s
POWER_ABS = 1e-6

CONFIGS = ("UC", "UC-RB", "IC-I", "IC-II", "IC-IIa")
MODELS = ("derived", "published")


@pytest.fixture
def params():
    return Parameters()


@pytest.fixture
def rng():
    return np.random.default_rng(20181)


#: Debian's Chromium, which the browser tests drive (``.ci/run`` installs it; Playwright never fetches its own)
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


@pytest.fixture
def open_report():
    """A function that opens an HTML report in headless Chromium with JavaScript off (the page must read
    without it), saves a screenshot of its first screen as ``report.png`` beside it, and returns what the
    page showed: ``errors`` (page errors, console errors, failed requests), ``requests`` that left the
    file (anything but the page itself and data URIs), ``images`` (each figure's natural width, alt),
    ``headline`` (the text of the headline and whether it lies in the first screen), ``scripts``.
    Skipped, saying why, where Chromium is not installed."""
    import os

    if not os.path.exists(CHROMIUM):
        pytest.skip(f"no Chromium at {CHROMIUM} (apt-get install chromium; .ci/run installs it)")
    from playwright.sync_api import sync_playwright

    def run(path):
        seen = {"errors": [], "requests": []}
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS)
            try:
                context = browser.new_context(java_script_enabled=False, viewport={"width": 1280, "height": 900})
                page = context.new_page()
                page.on("pageerror", lambda e: seen["errors"].append(f"page error: {e}"))
                page.on("console", lambda m: m.type == "error" and seen["errors"].append(f"console: {m.text}"))
                page.on("requestfailed", lambda r: seen["errors"].append(f"failed: {r.url[:80]}"))
                page.on(
                    "request", lambda r: r.url.startswith(("data:", path.as_uri())) or seen["requests"].append(r.url)
                )
                page.goto(path.as_uri(), wait_until="load")
                seen["images"] = page.evaluate("[...document.images].map(i => [i.complete && i.naturalWidth, i.alt])")
                headline = page.locator(".headline")
                box = headline.bounding_box()
                seen["headline"] = (headline.inner_text(), box is not None and box["y"] + box["height"] <= 900)
                seen["scripts"] = page.evaluate("document.scripts.length")
                page.screenshot(path=path.with_name("report.png"))
            finally:
                browser.close()
        return seen

    return run
