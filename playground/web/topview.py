"""The top view of Compare models (cf. the paper's Fig. 6): each LRF height's section of the world and every
run's trail up to the step on show, drawn as a small PNG for the panel (PIL; no viser in here)."""

from __future__ import annotations

import numpy as np
from PIL import Image, ImageDraw

from .panels import GOAL_RGB, run_rgb, sensor_rgb
from .snapshot import Snapshot

SIZE = 400  # pixels on the long side


def top_view(snap: Snapshot, size: int = SIZE) -> np.ndarray:
    """(H, W, 3) uint8: sections in their sensors' colours, trails in their runs' colours, robots as dots."""
    sim, scene = snap.sim, snap.scene
    x0, y0, x1, y1 = sim.world.bounds
    st, goal = scene.robot.start, scene.robot.goal
    xs = [x0, x1, st.x_m, goal[0]] + [float(v) for r in snap.runs for v in r.trail[:, 0]]
    ys = [y0, y1, st.y_m, goal[1]] + [float(v) for r in snap.runs for v in r.trail[:, 1]]
    lo_x, hi_x, lo_y, hi_y = min(xs) - 0.5, max(xs) + 0.5, min(ys) - 0.5, max(ys) + 0.5
    scale = (size - 1) / max(hi_x - lo_x, hi_y - lo_y)
    w, h = int((hi_x - lo_x) * scale) + 1, int((hi_y - lo_y) * scale) + 1
    img = Image.new("RGB", (w, h), (255, 255, 255))
    d = ImageDraw.Draw(img)

    def px(x, y):
        return ((x - lo_x) * scale, (hi_y - y) * scale)

    for i, sec in enumerate(sim.sections):
        for sx0, sy0, sx1, sy1 in np.asarray(sec.segments)[:4000]:
            d.line([px(sx0, sy0), px(sx1, sy1)], fill=sensor_rgb(i), width=2)
    gx, gy = px(*goal)
    d.ellipse([gx - 5, gy - 5, gx + 5, gy + 5], outline=GOAL_RGB, width=2)
    for r in snap.runs:
        rgb = run_rgb(r.model)
        pts = [px(float(a), float(b)) for a, b in r.trail[:: max(1, len(r.trail) // 400)]]
        pts.append(px(*r.trail[-1]))
        if len(pts) > 1:
            d.line(pts, fill=rgb, width=3)
        cx, cy = px(*r.pose[:2])
        d.ellipse([cx - 5, cy - 5, cx + 5, cy + 5], fill=rgb)
        d.text((cx + 7, cy - 6), r.model, fill=rgb)
    return np.asarray(img)
