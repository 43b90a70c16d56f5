"""What every browser test shares: Debian's Chromium with the flags that make WebGL render in software
(no `playwright install`: the browser comes from the `chromium` package), and waiting on the server."""

from __future__ import annotations

import time

CHROMIUM = "/usr/bin/chromium"
ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
]


def wait_for(cond, timeout=15.0, what="condition"):
    """Poll ``cond`` until it holds; fail the test, naming ``what``, after ``timeout`` seconds."""
    end = time.time() + timeout
    while time.time() < end:
        if cond():
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout:g} s waiting for {what}")


def open_page(playwright, url: str, server, viewport=(1280, 800)):
    """Debian's Chromium on ``url``, once the page's websocket has connected to the viser ``server``: (browser,
    page, the page's uncaught errors as they come)."""
    browser = playwright.chromium.launch(executable_path=CHROMIUM, args=ARGS)
    page = browser.new_page(viewport={"width": viewport[0], "height": viewport[1]})
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(url)
    wait_for(lambda: len(server.get_clients()) >= 1, 20.0, "the websocket to connect")
    return browser, page, errors
