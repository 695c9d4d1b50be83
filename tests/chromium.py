"""The headless Chromium that the browser tests drive (the system's: playwright cannot download one offline)."""

import os
import shutil

import pytest

try:
    from playwright.sync_api import sync_playwright
except ImportError:  # launched_chromium skips and says why
    sync_playwright = None


def chromium_path() -> str:
    path = os.environ.get("SPSM_CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
    if not path:
        pytest.skip(
            "no Chromium: neither SPSM_CHROMIUM nor `chromium` on PATH (Debian: apt-get install chromium; "
            ".ci/run does this when it can)"
        )
    return path


def launched_chromium(flags):
    """A module fixture's body: one headless Chromium with ``flags``, closed after the module."""
    executable = chromium_path()
    if sync_playwright is None:
        pytest.skip("Python playwright is missing (it is in the test extra: pip install -e '.[test]')")
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=executable, headless=True, args=flags)
        try:
            yield browser
        finally:
            browser.close()
