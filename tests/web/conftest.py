"""Fixtures the browser tests share."""

from __future__ import annotations

import pytest
from playwright.sync_api import sync_playwright

from .browser import ARGS, CHROMIUM


@pytest.fixture(scope="module")
def browser():
    """Debian's Chromium with the flags of :data:`tests.web.browser.ARGS`, one per test module."""
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        yield b
        b.close()
