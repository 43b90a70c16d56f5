"""Benchmark of the web playground (not a test): real-time factor and panel update rate with one headless
Chromium tab connected and every panel on.

    python benchmarks/bench_web.py [--seconds 30] [--speed 1] [--scene paper_situation_c.yaml]

Prints: simulated time / wall time over the window (target >= 0.95 at x1), the rates at which the server
sent panel and 3-D updates, and the rate at which each uPlot chart in the browser actually received new
data (target >= 10 Hz). The browser renders with software WebGL (SwiftShader): a 3-D frame costs it
100-250 ms on 2 cores, and viser applies a batch that touches the 3-D scene only with a rendered frame, so
the browser-side panel rate depends on --scene-hz.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from playwright.sync_api import sync_playwright  # noqa: E402

from playground.resources import default_scene_path  # noqa: E402
from playground.web.app import App, free_port  # noqa: E402
from tests.web.browser import ARGS, CHROMIUM  # noqa: E402 - the browser tests' own Chromium and flags

COUNTER_JS = """([uuids]) => {
  window.__benchCounts = {}; window.__benchLast = {};
  for (const u of uuids) { window.__benchCounts[u] = 0; window.__benchLast[u] = null; }
  window.__benchTimer = setInterval(() => {
    const reg = (window.__viserTestpoints || {}).uplots || {};
    for (const u of uuids) {
      const t = reg[u]; if (!t) continue;
      const d = t.chart.data;
      if (d !== window.__benchLast[u]) { window.__benchCounts[u] += 1; window.__benchLast[u] = d; }
    }
  }, 5);
  window.__benchFrame0 = window.__viserTestpoints.rendererInfo.render.frame;
  window.__benchT0 = performance.now();
}"""

#: 3-D frames the page rendered since COUNTER_JS ran, and the milliseconds since (three.js counts its renders)
FRAMES_JS = """() => [window.__viserTestpoints.rendererInfo.render.frame - window.__benchFrame0,
                     performance.now() - window.__benchT0]"""


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=30.0)
    ap.add_argument("--speed", type=float, default=1.0)
    ap.add_argument("--scene", default=str(default_scene_path()))
    ap.add_argument(
        "--scene-hz",
        type=float,
        default=None,
        help="3-D update rate (the page's '3-D updates'; default: the app's default)",
    )
    ap.add_argument("--tabs", type=int, default=1, help="browser tabs connected at once (charts counted in the first)")
    a = ap.parse_args()
    import resource

    from playground.malloc_tuning import keep_freed_memory

    keep_freed_memory()  # as `playground serve` does
    app = App(a.scene, port=free_port())
    if a.scene_hz is not None:
        app.set_scene_hz(a.scene_hz)
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
            page = browser.new_page(viewport={"width": 1280, "height": 800})
            page.goto(app.url)
            page.get_by_text("Play", exact=True).first.wait_for(state="visible", timeout=30000)
            others = []
            for _ in range(a.tabs - 1):
                other = browser.new_page(viewport={"width": 1280, "height": 800})
                other.goto(app.url)
                other.get_by_text("Play", exact=True).first.wait_for(state="visible", timeout=60000)
                others.append(other)
            uuids = [h._impl.uuid for h in app.controls.plots.values()]
            end = time.time() + 20
            while time.time() < end and not page.evaluate(
                "(us) => us.every(u => ((window.__viserTestpoints || {}).uplots || {})[u])", uuids
            ):
                time.sleep(0.1)
            page.evaluate(COUNTER_JS, [uuids])
            app.reset()
            app.set_speed(a.speed)
            panel0, scene0 = app.panel_pushes, app.scene_pushes
            sim0 = app.play_sim_s
            t0 = time.perf_counter()
            cpu0 = resource.getrusage(resource.RUSAGE_SELF)
            app.play()
            samples = []  # (wall, sim) once a second, for the per-second ratios
            while time.perf_counter() - t0 < a.seconds and not app.sim.done:
                time.sleep(1.0)
                samples.append((time.perf_counter() - t0, app.play_sim_s - sim0))
            wall = time.perf_counter() - t0
            cpu1 = resource.getrusage(resource.RUSAGE_SELF)
            sim_s = app.play_sim_s - sim0
            app.pause()
            clients_open = len(app.server.get_clients())
            for other in others:
                other.close()
            counts = page.evaluate("() => window.__benchCounts")
            frames, frames_ms = page.evaluate(FRAMES_JS)
            browser.close()
        deadline = time.time() + 10
        while time.time() < deadline and len(app.server.get_clients()) > 0:
            time.sleep(0.2)
        clients_left = len(app.server.get_clients())
        panel_pushes, scene_pushes = app.panel_pushes - panel0, app.scene_pushes - scene0
        per_s = [(s1 - s0) / (w1 - w0) for (w0, s0), (w1, s1) in zip([(0.0, 0.0)] + samples[:-1], samples)]
        print(
            f"scene: {app.sim.scene.name}, speed x{a.speed:g}, window {wall:.1f} s wall "
            f"(episode {'ended' if app.sim.done else 'still running'}: {app.sim.status})"
        )
        print(
            f"real-time factor (sim time / wall time / speed): {sim_s / wall / a.speed:.3f}  "
            f"[{sim_s:.2f} s simulated in {wall:.2f} s]; per-second median {statistics.median(per_s) / a.speed:.3f}, "
            f"min {min(per_s) / a.speed:.3f}"
        )
        print(
            f"server: panel updates sent {panel_pushes / wall:.1f} Hz, 3-D scene updates sent "
            f"{scene_pushes / wall:.1f} Hz (3-D limit {app.scene_hz:g} Hz)"
        )
        names = list(app.controls.plots)
        for name, u in zip(names, uuids):
            print(f"browser chart updates, {name}: {counts.get(u, 0) / wall:.1f} Hz ({counts.get(u, 0)})")
        print(f"browser 3-D frames rendered: {frames / frames_ms * 1000:.1f} per second")
        cpu_s = (cpu1.ru_utime + cpu1.ru_stime) - (cpu0.ru_utime + cpu0.ru_stime)
        print(
            f"server process CPU (simulation, pushes to {a.tabs} tab(s), the test driver): {100 * cpu_s / wall:.0f} % "
            f"of one core, {100 * cpu_s / wall / a.tabs:.1f} % per tab; clients connected {clients_open}, "
            f"after closing every tab {clients_left}"
        )
        print(f"errors in the push thread: {app.last_error or 'none'}")
    finally:
        app.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
