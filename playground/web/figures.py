"""The paper's figures of the episode on show, as PNG files to download (PIL; no viser in here):
Fig. 6, every run's trajectory over the world's sections (the Compare top view, larger), and Fig. 7, the yaw
of every run over time, in degrees."""

from __future__ import annotations

import io
import math

import numpy as np
from PIL import Image, ImageDraw

from .panels import run_rgb
from .snapshot import Snapshot
from .topview import top_view

WIDTH, HEIGHT, MARGIN = 900, 420, 50


def _png(img: Image.Image) -> bytes:
    buf = io.BytesIO()
    img.save(buf, format="PNG")
    return buf.getvalue()


def fig6_png(snap: Snapshot) -> bytes:
    """Fig. 6: the trails (every run in Compare) over the sections per sensor height."""
    return _png(Image.fromarray(top_view(snap, size=WIDTH)))


def _yaw_series(snap: Snapshot) -> list[tuple[str, np.ndarray, np.ndarray]]:
    if snap.runs:
        return [(r.model, np.asarray(r.yaw_t), np.degrees(np.asarray(r.yaw))) for r in snap.runs]
    return [(snap.scene.controller.model, np.asarray(snap.yaw_t), np.degrees(np.asarray(snap.yaw)))]


def fig7_png(snap: Snapshot) -> bytes:
    """Fig. 7: yaw [deg] over time [s], one line a run, with axes, ticks every 30° and a legend."""
    img = Image.new("RGB", (WIDTH, HEIGHT), (255, 255, 255))
    d = ImageDraw.Draw(img)
    series = _yaw_series(snap)
    t_max = max([float(t.max()) for _, t, _ in series if len(t)] + [1.0])
    y_lim = max(30.0, math.ceil(max([float(np.abs(y).max()) for _, _, y in series if len(y)] + [0.0]) / 30) * 30)
    x0, x1, y0, y1 = MARGIN, WIDTH - 20, 20, HEIGHT - MARGIN

    def px(t, yaw):
        return x0 + (x1 - x0) * np.asarray(t) / t_max, y0 + (y1 - y0) * (y_lim - np.asarray(yaw)) / (2 * y_lim)

    for v in np.arange(-y_lim, y_lim + 1e-9, 30.0):
        _, yy = px(0.0, v)
        d.line([(x0, float(yy)), (x1, float(yy))], fill=(150, 150, 150) if v == 0 else (225, 225, 225))
        d.text((5, float(yy) - 6), f"{v:.0f}°", fill=(60, 60, 60))
    step = 10.0 ** math.floor(math.log10(t_max)) if t_max >= 1 else 1.0
    for t in np.arange(0.0, t_max + 1e-9, step if t_max / step <= 10 else 2 * step):
        xx, _ = px(t, 0.0)
        d.line([(float(xx), y1), (float(xx), y1 + 4)], fill=(60, 60, 60))
        d.text((float(xx) - 8, y1 + 8), f"{t:g}", fill=(60, 60, 60))
    d.text((x1 - 60, y1 + 24), "time [s]", fill=(60, 60, 60))
    d.rectangle([x0, y0, x1, y1], outline=(60, 60, 60))
    for i, (name, t, yaw) in enumerate(series):
        if len(t) > 1:
            xs, ys = px(t, yaw)
            d.line(list(zip(xs.tolist(), ys.tolist())), fill=run_rgb(name), width=2)
        ly = y0 + 8 + 16 * i
        d.rectangle([x0 + 10, ly + 3, x0 + 34, ly + 9], fill=run_rgb(name))  # the legend's swatch
        d.text((x0 + 40, ly), name, fill=(40, 40, 40))
    d.text((x0 + 10, y1 - 18), f"yaw [deg], {snap.scene.name}", fill=(60, 60, 60))
    return _png(img)
