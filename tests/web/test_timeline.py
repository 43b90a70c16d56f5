"""The timeline, Compare models, the PMF rings and the exports, without a browser: what the session shows for
step k is step k of a fresh run of the core (its arrays equal), however the step was reached."""

from __future__ import annotations

import argparse
import dataclasses
import math

import numpy as np
import pytest

from playground.resources import bundled_scenes_dir
from playground.scene import load_scene
from playground.sim import Simulator
from playground.web import panels
from playground.web.export import add_parser, trajectory_csv
from playground.web.session import Session

SCENE_C = bundled_scenes_dir() / "paper_situation_c.yaml"


def fresh_records(scene, n=None):
    sim = Simulator(scene)
    recs = []
    while not sim.done and (n is None or len(recs) < n):
        recs.append(sim.step())
    return sim, recs


def assert_same_record(a, b):
    """Every field of two ControlRecords equal: arrays element for element, numbers exactly."""
    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            assert np.array_equal(x, y), f.name
        elif isinstance(x, tuple) and x and isinstance(x[0], np.ndarray):
            assert all(np.array_equal(p, q) for p, q in zip(x, y)), f.name
        else:
            assert x == y, f.name


@pytest.fixture(scope="module")
def ran():
    s = Session(SCENE_C)
    while not s.done:
        s.step_once()
    _, recs = fresh_records(load_scene(SCENE_C))
    return s, recs


@pytest.mark.parametrize("k", [1, 2, 19, 20, 21, 137, 300, 299, 301, 684])
def test_the_record_shown_for_step_k_is_step_k_of_a_fresh_run(ran, k):
    s, recs = ran
    assert s.steps == len(recs)
    s.seek(k)
    snap = s.snapshot()
    rec = recs[k - 1]  # the step that led to the state after k steps
    assert snap.step == k and not snap.live
    assert_same_record(snap.control, rec.control)
    assert snap.pose == rec.next_pose and snap.sensed_pose == rec.pose
    assert all(np.array_equal(a.ranges_m, b.ranges_m) for a, b in zip(snap.scans, rec.scans))
    assert len(snap.trail) == k + 1 and tuple(snap.trail[-1]) == rec.next_pose[:2]
    # what the panels plot is that record
    for got, want in zip(panels.translational_data(snap.control), panels.translational_data(rec.control)):
        assert np.array_equal(got, want)


def test_back_and_forward_and_the_live_end(ran):
    s, recs = ran
    s.seek(40)
    s.step_back()
    assert s.shown_step == 39
    assert_same_record(s.snapshot().control, recs[38].control)
    s.step_forward()
    s.step_forward()
    assert s.shown_step == 41
    assert_same_record(s.snapshot().control, recs[40].control)
    s.seek(s.steps)
    assert s.view_step is None and s.snapshot().live
    s.seek(0)
    snap = s.snapshot()
    assert snap.record is None and snap.pose == recs[0].pose
    assert_same_record(snap.control, recs[0].control)  # the preview at the start is step 0's own record
    with pytest.raises(ValueError):
        s.seek(s.steps + 1)


def test_an_edit_during_the_episode_is_replayed_as_it_ran():
    s = Session(SCENE_C)
    for _ in range(50):
        s.step_once()
    s.set_param("d_s", 0.3)
    for _ in range(40):
        s.step_once()
    scene = load_scene(SCENE_C)
    sim, before = fresh_records(scene, 50)
    sim.set_scene(s.sim.scene)
    after = [sim.step() for _ in range(40)]
    for k, rec in ((30, before[29]), (50, before[49]), (51, after[0]), (75, after[24])):
        s.seek(k)
        assert_same_record(s.snapshot().control, rec.control)


def test_run_from_here_goes_on_from_the_shown_step():
    s = Session(SCENE_C)
    for _ in range(260):
        s.step_once()
    s.seek(200)
    s.run_from_here()
    assert s.steps == 200 and s.sim.steps == 200 and s.view_step is None
    _, recs = fresh_records(load_scene(SCENE_C), 230)
    assert s.sim.pose == recs[199].next_pose
    for _ in range(30):
        s.step_once()
    assert_same_record(s.history.record.control, recs[229].control)


def test_a_90_s_episode_keeps_its_timeline_small():
    s = Session(SCENE_C)
    s.set_param("model", "circle")  # circle stops before obstacle 1: 90 s, 1,800 steps
    while not s.done:
        s.step_once()
    assert s.steps == 1800 and s.sim.status == "timeout"
    assert s.history.timeline.nbytes() < 20e6  # the budget is 150 MB
    assert len(s.history.timeline.checkpoints) <= 1800 // s.history.timeline.EVERY + 2


def test_compare_models_on_situation_c_shows_the_papers_outcomes():
    s = Session(SCENE_C)
    s.set_compare(True)
    assert [m for m, _, _ in s.runs] == ["by_height", "circle", "footprint"]
    while not s.done:
        s.step_once()
    by = {m: (sim, h) for m, sim, h in s.runs}
    x1, x2 = 3.0, 6.5  # obstacle 1 and obstacle 2
    circle = np.array(by["circle"][1].poses)
    assert by["circle"][0].status == "timeout" and circle[:, 0].max() < x1 - 0.5  # stops before obstacle 1
    for m in ("footprint", "by_height"):
        assert by[m][0].status == "reached"
    foot, byh = np.array(by["footprint"][1].poses), np.array(by["by_height"][1].poses)

    def max_yaw(p, lo, hi):
        sel = (p[:, 0] > lo) & (p[:, 0] < hi)
        return math.degrees(np.abs(p[sel, 2]).max())

    assert max_yaw(foot, x1 - 1, x1 + 1) > 45 and max_yaw(foot, x2 - 0.5, x2 + 1) > 45  # turns at both
    assert max_yaw(byh, x1 - 1, x1 + 1) > 45 and max_yaw(byh, x2 - 0.5, x2 + 1) < 10  # only at obstacle 1
    # the timeline scrubs all runs together; a run that ended stays where it ended
    s.seek(300)
    snap = s.snapshot()
    assert [r.step for r in snap.runs] == [300, 300, 300] and snap.runs[0].pose == snap.pose
    s.seek(s.steps)
    snap = s.snapshot()
    assert snap.steps == 1800 and [r.status for r in snap.runs] == ["reached", "timeout", "reached"]
    table = panels.compare_markdown(snap.runs)
    assert table.count("| **") == 3 and "timeout" in table
    m = snap.runs[0].metrics
    assert m["time_s"] == pytest.approx(by["by_height"][1].steps * 0.05)


def test_csv_and_the_export_subcommand(tmp_path):
    s = Session(SCENE_C)
    for _ in range(30):
        s.step_once()
    text = trajectory_csv(s.history, 0.05).splitlines()
    assert text[0].startswith("t,x,y,yaw") and len(text) == 32
    ap = argparse.ArgumentParser()
    add_parser(ap.add_subparsers(dest="command"))
    out = tmp_path / "c.csv"
    args = ap.parse_args(["export", str(SCENE_C), "--csv", str(out), "--model", "footprint"])
    assert args.func(args) == 0
    assert len(out.read_text().splitlines()) > 100
