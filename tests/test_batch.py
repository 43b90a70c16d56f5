"""Batch evaluation: sweeps (local processes and a real Dask LocalCluster), resume after Ctrl-C, the seeded
scene generator, the heatmap."""

from __future__ import annotations

import csv
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from playground.batch import families
from playground.batch.jobs import make_jobs, parse_grid
from playground.batch.results import COLUMNS, METRIC_COLUMNS, TIMING_COLUMNS, ResultsFile, read_rows
from playground.batch.sweep import sweep
from playground.scene import SceneError, load_scene

ROOT = Path(__file__).resolve().parent.parent

TINY = """\
name: tiny corridor
expect: reached
robot:
  start: {x: 0.0, y: 0.0}
  goal: {x: 1.5, y: 0.0}
  arms: {angle_deg: 20.0}
  baggage: {length: 1.15}
sensors:
  - {name: base, height: 0.23}
  - {name: arms, height: 0.60}
sim: {max_time: 6.0}
obstacles:
  - {name: wall_left, box: [6.0, 0.1, 1.5], x: 1.0, y: 1.2}
  - {name: wall_right, box: [6.0, 0.1, 1.5], x: 1.0, y: -1.2}
  - {name: low, box: [0.3, 0.4, 0.3], x: 0.9, y: 0.75}
"""


@pytest.fixture()
def tiny(tmp_path: Path) -> Path:
    p = tmp_path / "tiny.yaml"
    p.write_text(TINY)
    return p


def _key(r: dict) -> tuple:
    return (r["scene_file"], r["overrides"], r["seed"])


def _deterministic(rows: list[dict]) -> list[dict]:
    return sorted(({k: v for k, v in r.items() if k not in TIMING_COLUMNS} for r in rows), key=_key)


GRID = ["controller.d_s=0.15,0.25", "controller.model=circle,by_height"]


def test_sweep_gives_one_row_per_combination_with_every_metric(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "res.csv"
    jobs = make_jobs([tiny], parse_grid(GRID), seeds=2)
    assert len(jobs) == 2 * 2 * 2
    res = sweep(jobs, out, workers=2, progress=False)
    assert (res.ran, res.skipped, res.interrupted) == (8, 0, False)
    with out.open(newline="") as f:
        header = next(csv.reader(f))
    assert tuple(header) == COLUMNS
    rows = read_rows(out)
    assert len(rows) == 8
    combos = {(r["overrides"], r["seed"]) for r in rows}
    assert combos == {
        (f"controller.d_s={d};controller.model={m}", s)
        for d in ("0.15", "0.25")
        for m in ("circle", "by_height")
        for s in (0, 1)
    }
    for r in rows:
        assert r["model"] == r["overrides"].split("model=")[1]
        for c in METRIC_COLUMNS:
            assert c in r
            if c != "collided_with":
                assert r[c] is not None and r[c] != "", (c, r)
        assert r["steps"] > 0 and r["time_s"] > 0
    # the swept value reached the episode: min clearance is kept from d_s differently per model
    by = {(r["overrides"], r["seed"]): r for r in rows}
    assert by[("controller.d_s=0.15;controller.model=by_height", 0)]["reached"]
    # a seed without sensor noise re-runs the same episode
    a, b = (by[("controller.d_s=0.15;controller.model=by_height", s)] for s in (0, 1))
    assert a["time_s"] == b["time_s"] and a["path_length_m"] == b["path_length_m"]


def test_seed_matters_with_sensor_noise(tiny: Path, tmp_path: Path) -> None:
    jobs = make_jobs([tiny], [], sets=["sensors.0.noise_std=0.03", "sensors.1.noise_std=0.03"], seeds=2)
    sweep(jobs, tmp_path / "n.csv", workers=1, progress=False)
    a, b = sorted(read_rows(tmp_path / "n.csv"), key=lambda r: r["seed"])
    assert (a["seed"], b["seed"]) == (0, 1)
    assert a["path_length_m"] != b["path_length_m"]


def test_dask_local_cluster_gives_the_same_rows_as_local_processes(tiny: Path, tmp_path: Path) -> None:
    import distributed  # in the test extra: a real scheduler and worker

    jobs = make_jobs([tiny], parse_grid(GRID), seeds=1)
    sweep(jobs, tmp_path / "local.csv", workers=2, progress=False)
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, protocol="tcp", dashboard_address=None
    ) as cl:
        assert cl.scheduler_address.startswith("tcp://")
        res = sweep(jobs, tmp_path / "dask.csv", scheduler=cl.scheduler_address, progress=False)
        # the command line, from another process, against the same scheduler
        grid_flags = [a for g in GRID for a in ("--grid", g)]
        cli = subprocess.run(
            [
                sys.executable,
                "-m",
                "playground",
                "sweep",
                str(tiny),
                *grid_flags,
                "--scheduler",
                cl.scheduler_address,
                "--no-progress",
                "--out",
                str(tmp_path / "cli.csv"),
            ],
            capture_output=True,
            text=True,
            timeout=120,
        )
    assert res.ran == len(jobs) == 4
    assert cli.returncode == 0, cli.stderr
    assert "4 episodes run" in cli.stdout and "success" in cli.stdout
    local, dask, dcli = (read_rows(tmp_path / f) for f in ("local.csv", "dask.csv", "cli.csv"))
    assert len(dask) == 4
    assert _deterministic(dask) == _deterministic(local)
    assert _deterministic(dcli) == _deterministic(local)


def test_interrupted_sweep_resumes_without_duplicates(tiny: Path, tmp_path: Path) -> None:
    """Stop a sweep after 3 finished rows (as Ctrl-C does: KeyboardInterrupt in the parent while worker
    processes are busy), then run it again."""
    out = tmp_path / "res.csv"
    jobs = make_jobs([tiny], parse_grid(["controller.d_s=0.1,0.15,0.2,0.25"]), seeds=2)
    seen = []

    def stop_after_three(row: dict) -> None:
        seen.append(row)
        if len(seen) == 3:
            raise KeyboardInterrupt

    res = sweep(jobs, out, workers=2, progress=False, on_row=stop_after_three)
    assert res.interrupted and res.ran == 3
    assert len(read_rows(out)) == 3
    first = out.read_bytes()
    res2 = sweep(jobs, out, workers=2, progress=False)
    assert (res2.skipped, res2.ran, res2.interrupted) == (3, 5, False)
    rows = read_rows(out)
    assert len(rows) == 8 and len({_key(r) for r in rows}) == 8
    assert out.read_bytes().startswith(first)  # the finished rows were kept as they were
    res3 = sweep(jobs, out, workers=2, progress=False)
    assert (res3.skipped, res3.ran) == (8, 0)
    assert len(read_rows(out)) == 8


def test_ctrl_c_on_the_command_line_keeps_rows_and_resumes(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "cli.csv"
    cmd = [
        sys.executable,
        "-m",
        "playground",
        "sweep",
        str(tiny),
        "--grid",
        "controller.d_s=0.1,0.12,0.14,0.16,0.18,0.2,0.22,0.24",
        "--seeds",
        "2",
        "--workers",
        "2",
        "--no-progress",
        "--out",
        str(out),
    ]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and proc.poll() is None:
        if out.exists() and out.read_text().count("\n") >= 3:  # header + 2 rows
            break
        time.sleep(0.02)
    assert proc.poll() is None, proc.communicate()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "interrupted" in err and "resume" in err
    kept = read_rows(out)
    assert 2 <= len(kept) < 16
    assert out.read_text().endswith("\n")
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert done.returncode == 0, done.stderr
    assert f"{len(kept)} already in" in done.stdout and "16/16 done" in done.stdout
    rows = read_rows(out)
    assert len(rows) == 16 and len({_key(r) for r in rows}) == 16


def test_an_error_in_a_worker_reaches_the_caller_whole_and_keeps_the_rows(
    tiny: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The workers are forked, so a patched run_job (the function sweep() hands to its runner) runs in them:
    the third job fails there."""
    import playground.batch.sweep as sw

    real = sw.run_job

    def third_fails(job):
        if "0.2," in job.overrides_text or job.overrides_text.endswith("0.2"):
            raise SceneError("x.yaml", "obstacles[0].mesh", "file not found on this worker")
        return real(job)

    monkeypatch.setattr(sw, "run_job", third_fails)
    out = tmp_path / "err.csv"
    jobs = make_jobs([tiny], parse_grid(["controller.d_s=0.1,0.15,0.2,0.25"]))
    with pytest.raises(SceneError, match=r"x\.yaml: obstacles\[0\]\.mesh: file not found") as e:
        sweep(jobs, out, workers=2, progress=False)
    assert e.value.field_path == "obstacles[0].mesh"
    assert any("sweep worker" in n for n in getattr(e.value, "__notes__", []))
    assert 0 < len(read_rows(out)) < 4  # rows finished before the error are kept


def test_a_worker_that_dies_is_an_error_not_a_hang(tiny: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import os

    import playground.batch.sweep as sw

    monkeypatch.setattr(sw, "run_job", lambda job: os._exit(3))
    with pytest.raises(RuntimeError, match=r"worker process died \(exit code 3\)"):
        sweep(
            make_jobs([tiny], parse_grid(["controller.d_s=0.1,0.15,0.2"])),
            tmp_path / "d.csv",
            workers=2,
            progress=False,
        )


def test_a_line_cut_short_is_dropped_on_resume(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "res.csv"
    jobs = make_jobs([tiny], parse_grid(["controller.d_s=0.15,0.25"]))
    sweep(jobs, out, workers=1, progress=False)
    text = out.read_text()
    out.write_text(text[: text.rfind("\n", 0, len(text) - 1) + 1] + "tiny.yaml,controller.d_s=0.25,0,tiny")
    assert len(ResultsFile(out).done) == 1
    res = sweep(jobs, out, workers=1, progress=False)
    assert (res.skipped, res.ran) == (1, 1)
    rows = read_rows(out)
    assert len(rows) == 2 and all(len(r) == len(COLUMNS) for r in rows)


def test_sweep_errors_name_the_file_and_field(tiny: Path, tmp_path: Path) -> None:
    with pytest.raises(SceneError, match=r"tiny\.yaml.*controller\.model.*expected one of"):
        sweep(
            make_jobs([tiny], parse_grid(["controller.model=circle,bogus"])),
            tmp_path / "x.csv",
            workers=1,
            progress=False,
        )
    assert not (tmp_path / "x.csv").exists()  # validated before anything ran or was written
    other = tmp_path / "other.csv"
    other.write_text("a,b,c\n1,2,3\n")
    with pytest.raises(SceneError, match="other columns"):
        sweep(make_jobs([tiny], []), other, workers=1, progress=False)
    with pytest.raises(SceneError, match="--grid"):
        parse_grid(["controller.d_s"])
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "playground",
            "sweep",
            str(tiny),
            "--grid",
            "controller.d_s=x",
            "--out",
            str(tmp_path / "y.csv"),
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "controller.d_s" in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_generator_is_deterministic_per_seed_and_every_scene_validates(tmp_path: Path) -> None:
    a = [(n, d.text()) for n, d in families.generate(11, 27)]
    b = [(n, d.text()) for n, d in families.generate(11, 27)]
    c = [(n, d.text()) for n, d in families.generate(12, 27)]
    assert a == b
    assert [t for _, t in a] != [t for _, t in c]
    assert {n.split("_", 3)[-1][:-5] for n, _ in a} == set(families.FAMILIES)
    r = subprocess.run(
        [sys.executable, "-m", "playground", "generate", "--seed", "11", "--count", "27", "--out", str(tmp_path / "g")],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    files = sorted((tmp_path / "g").glob("*.yaml"))
    assert [f.name for f in files] == sorted(n for n, _ in a)
    texts = dict(a)
    for f in files:
        assert f.read_text() == texts[f.name]
        sc = load_scene(f)  # validates, geometry-checks start and goal
        assert sc.expect in ("reached", "not_reached", "collided")


def test_heatmap_of_a_sweep(tiny: Path, tmp_path: Path) -> None:
    from playground.batch.report import heatmap

    out = tmp_path / "res.csv"
    sweep(
        make_jobs([tiny], parse_grid(["controller.d_s=0.15,0.25", "controller.model=circle,by_height"])),
        out,
        workers=2,
        progress=False,
    )
    png = heatmap(out, "controller.d_s", "controller.model", tmp_path / "fig")
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000
    assert not list((tmp_path / "fig").glob("*.tmp*"))
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "playground",
            "report",
            "--no-paper",
            "--scene",
            str(tiny),
            "--set",
            "controller.model=footprint",
            "--out",
            str(tmp_path / "fig"),
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    top = tmp_path / "fig" / "topview_tiny.png"
    assert top.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and f"wrote {top}" in r.stdout


def test_large_scene_texts_are_parsed_once_each_when_a_sweep_interleaves_them(monkeypatch):
    """A sweep over two imported maps (or one map and two robots) alternates between their texts: each is
    parsed once, not once per job (the parse of a large file takes ruamel seconds)."""
    from playground import fileio

    calls = []
    real = fileio.parse_yaml
    monkeypatch.setattr(fileio, "parse_yaml", lambda text, file=None: calls.append(file) or real(text, file))
    monkeypatch.setattr(fileio, "_PLAIN", {})
    texts = [f"name: map {k}\nobstacles: []\n# {'x' * fileio.LARGE_TEXT}\n" for k in range(3)]
    for _ in range(4):
        for k, text in enumerate(texts):
            assert fileio.plain_mapping(text, f"map{k}.yaml")["name"] == f"map {k}"
    assert sorted(calls) == ["map0.yaml", "map1.yaml", "map2.yaml"]


def _untimed(metrics: dict) -> dict:
    """The metrics without the wall-clock ones, as text (so that nan equals nan)."""
    return {k: repr(v) for k, v in metrics.items() if k not in TIMING_COLUMNS}


def test_a_reused_simulator_gives_the_episode_a_new_one_gives(tiny: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A worker restarts the simulator of an earlier seed of the same combination (jobs.job_simulator) instead
    of building it again: every trajectory and every metric is the one of a new simulator, bit for bit, in any
    order of the jobs, also when the kept simulators are fewer than the combinations."""
    import random

    import numpy as np

    from playground.batch import jobs as jobs_mod
    from playground.sim import Simulator

    movers = ROOT / "playground" / "scenes" / "movers_doorway_crossing.yaml"
    jobs = make_jobs(
        [tiny, movers],
        parse_grid(["controller.model=circle,by_height"]),
        sets=["sensors.0.noise_std=0.03", "sim.max_time=4"],
        seeds=3,
    )
    fresh = {}
    for job in jobs:
        scene = jobs_mod.job_scene(job)
        ep = Simulator(scene).run()
        fresh[job] = (ep.trajectory, ep.metrics())
    built = []
    real_init = Simulator.__init__
    monkeypatch.setattr(Simulator, "__init__", lambda self, *a, **k: built.append(1) or real_init(self, *a, **k))
    monkeypatch.setattr(jobs_mod, "_SIMULATORS", jobs_mod.OrderedDict())
    monkeypatch.setattr(jobs_mod, "_KEEP_SIMULATORS", 3)  # four combinations: one is dropped now and then
    order = jobs * 2
    random.Random(5).shuffle(order)
    for job in order:
        scene = jobs_mod.job_scene(job)
        ep = jobs_mod.job_simulator(job, scene).run()
        traj, metrics = fresh[job]
        assert np.array_equal(ep.trajectory, traj), job
        assert _untimed(ep.metrics()) == _untimed(metrics), job
    assert 4 <= len(built) < len(order)  # simulators were reused, and dropped ones built again
    trajs = [fresh[j][0] for j in jobs if j.overrides == jobs[0].overrides and j.path == jobs[0].path]
    assert not np.array_equal(trajs[0], trajs[1])  # the seed matters here, so a stale seed would show


def test_the_kept_simulators_stay_within_their_segment_budget(tiny: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A worker keeps the latest simulators only within a budget of sensor segments (about 0.45 kB each): a
    large map's simulator is kept alone, and let go before the next large one is built."""
    from playground.batch import jobs as jobs_mod

    jobs = make_jobs([tiny], parse_grid(["controller.d_s=0.1,0.15,0.2,0.25,0.3"]), seeds=2)
    monkeypatch.setattr(jobs_mod, "_SIMULATORS", jobs_mod.OrderedDict())
    per_sim = jobs_mod._segments(jobs_mod.job_simulator(jobs[0], jobs_mod.job_scene(jobs[0])))
    assert per_sim > 0
    monkeypatch.setattr(jobs_mod, "_KEEP_SEGMENTS", 4.5 * per_sim)  # room for four of these, none of them large
    held = []
    for job in jobs:
        jobs_mod.job_simulator(job, jobs_mod.job_scene(job))
        held.append(len(jobs_mod._SIMULATORS))
    assert max(held) == 4 and sum(jobs_mod._segments(s) for s in jobs_mod._SIMULATORS.values()) <= 4.5 * per_sim
    monkeypatch.setattr(jobs_mod, "_KEEP_SEGMENTS", per_sim)  # each one large: at most one held, even while building
    built_with = []
    from playground.sim import Simulator

    real_init = Simulator.__init__

    def init(self, *a, **k):
        built_with.append(len(jobs_mod._SIMULATORS))  # how many were held as this one was built
        real_init(self, *a, **k)

    monkeypatch.setattr(Simulator, "__init__", init)
    for job in jobs:
        jobs_mod.job_simulator(job, jobs_mod.job_scene(job))
        assert len(jobs_mod._SIMULATORS) == 1
    assert built_with and max(built_with) == 0
