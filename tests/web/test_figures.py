"""Download figures: Fig. 6 (trajectories over the sections) and Fig. 7 (yaw over time) of the episode on
show, one line a run in Compare models."""

from __future__ import annotations

import io

import numpy as np
import pytest
from PIL import Image

from playground.resources import bundled_scenes_dir
from playground.web.app import App, free_port
from playground.web.panels import RUN_RGB


@pytest.fixture
def app():
    a = App(bundled_scenes_dir() / "paper_situation_c.yaml", port=free_port(), start=False)
    yield a
    a.close()


def pixels_of(png: bytes, rgb) -> int:
    img = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))
    return int(np.all(img == np.array(rgb, dtype=np.uint8), axis=-1).sum())


class Client:
    def __init__(self):
        self.files = {}

    def send_file_download(self, name, data, save_immediately=False):
        self.files[name] = data


def test_the_figures_of_compare_models_draw_every_run(app):
    app.set_compare(True)
    for _ in range(500):  # 25 s: footprint has turned at obstacle 2 as well, by_height has not, circle waits
        app.step_once()
    client = Client()
    fig6, fig7 = app.download_figures(client)
    assert set(client.files) == {"paper_situation_c_fig6_trajectories.png", "paper_situation_c_fig7_yaw.png"}
    assert Image.open(io.BytesIO(fig6)).size[0] >= 800 and Image.open(io.BytesIO(fig7)).size == (900, 420)
    for model, rgb in RUN_RGB.items():
        assert pixels_of(fig7, rgb) > 175 + 50, model  # its legend swatch (175 pixels) and its own yaw line
        assert pixels_of(fig6, rgb) > 5, model  # a trail per run


def test_one_run_gives_its_own_line_only(app):
    for _ in range(100):
        app.step_once()
    _, fig7 = app.download_figures()
    assert pixels_of(fig7, RUN_RGB["by_height"]) > 175 + 50 and pixels_of(fig7, RUN_RGB["circle"]) == 0
