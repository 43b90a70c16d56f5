"""`playground run`: human summary, --json, --out CSV and --set overrides, through the real command."""

import csv
import json
import subprocess
import sys

from playground.resources import bundled_scenes_dir

SCENES = bundled_scenes_dir()
KEYS = {
    "scene",
    "reached",
    "collided",
    "time_s",
    "path_length_m",
    "min_clearance_m",
    "max_abs_yaw_deg",
    "steps",
    "wall_time_s",
    "controller_ms_median",
}


def run(*args):
    return subprocess.run(
        [sys.executable, "-m", "playground", "run", *map(str, args)], capture_output=True, text=True, timeout=120
    )


def test_run_json_out_and_set(tmp_path):
    out = tmp_path / "traj.csv"
    p = run(SCENES / "paper_situation_d.yaml", "--json", "--out", out)
    assert p.returncode == 0, p.stderr
    m = json.loads(p.stdout)
    assert KEYS <= set(m) and m["reached"] is True and m["collided"] is False
    rows = list(csv.reader(out.open()))
    assert rows[0][:8] == ["t", "x", "y", "yaw", "v", "phi_out", "omega", "min_clearance"]
    assert len(rows) == m["steps"] + 2  # header, one row a step, the final pose
    last = [float(v) for v in rows[-1][:3]]
    assert abs(last[1] - 10.0) <= 0.1 and abs(last[0] - m["time_s"]) < 1e-6
    # --set reaches into the scene: a one-circle model cannot pass the gap
    q = run(SCENES / "paper_situation_d.yaml", "--json", "--set", "controller.model=circle", "--set", "sim.max_time=20")
    assert q.returncode == 0, q.stderr
    assert json.loads(q.stdout)["reached"] is False and json.loads(q.stdout)["time_s"] == 20.0


def test_run_prints_a_short_summary():
    p = run(SCENES / "paper_situation_a.yaml", "--set", "sim.max_time=15")
    assert p.returncode == 0
    assert "did not reach the goal" in p.stdout and "min clearance" in p.stdout


def test_python_dash_m_and_the_console_script_agree():
    p = subprocess.run(
        ["playground", "run", str(SCENES / "paper_situation_d.yaml"), "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    q = run(SCENES / "paper_situation_d.yaml", "--json")
    a, b = json.loads(p.stdout), json.loads(q.stdout)
    for k in ("time_s", "path_length_m", "min_clearance_m", "steps"):
        assert a[k] == b[k]


def scenes_cmd(*args, cwd):
    return subprocess.run(
        [sys.executable, "-m", "playground", *map(str, args)], capture_output=True, text=True, timeout=120, cwd=cwd
    )


def test_a_bundled_scene_runs_by_name_from_any_folder(tmp_path):
    p = scenes_cmd("run", "paper_situation_d", "--json", "--set", "sim.max_time=2", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["scene"] == "Paper situation D"
    q = scenes_cmd("run", "suite/door_210", "--json", "--set", "sim.max_time=1", cwd=tmp_path)
    assert q.returncode == 0, q.stderr
    bad = scenes_cmd("run", "no_such_scene", cwd=tmp_path)
    assert bad.returncode == 2
    assert "no_such_scene" in bad.stderr and "file not found" in bad.stderr and "playground scenes" in bad.stderr


def test_a_copy_in_the_working_folder_comes_before_the_bundled_scene(tmp_path):
    """``./scenes/NAME.yaml`` (where the page saves an edited bundled scene) is what NAME then means."""
    (tmp_path / "scenes").mkdir()
    text = (SCENES / "paper_situation_d.yaml").read_text()
    (tmp_path / "scenes" / "paper_situation_d.yaml").write_text(
        text.replace("name: Paper situation D", "name: My D", 1)
    )
    p = scenes_cmd("run", "paper_situation_d", "--json", "--set", "sim.max_time=1", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["scene"] == "My D"


def test_scenes_lists_and_copies_the_bundled_scenes(tmp_path):
    p = scenes_cmd("scenes", cwd=tmp_path)
    names = p.stdout.split()
    assert p.returncode == 0 and "paper_situation_c" in names and "suite/door_100" in names
    assert len(names) == len(list(SCENES.rglob("*.yaml")))
    q = scenes_cmd("scenes", "--copy", tmp_path / "mine", cwd=tmp_path)
    assert q.returncode == 0, q.stderr
    assert (tmp_path / "mine" / "suite" / "door_100.yaml").read_bytes() == (
        SCENES / "suite" / "door_100.yaml"
    ).read_bytes()
    # a second copy keeps what is there (the user's edits are never overwritten)
    (tmp_path / "mine" / "paper_situation_c.yaml").write_text("# mine\n")
    assert scenes_cmd("scenes", "--copy", tmp_path / "mine", cwd=tmp_path).returncode == 0
    assert (tmp_path / "mine" / "paper_situation_c.yaml").read_text() == "# mine\n"


def test_sweep_takes_bundled_scene_and_folder_names(tmp_path):
    p = scenes_cmd(
        "sweep",
        "paper_situation_d",
        "suite",
        "--set",
        "sim.max_time=0.5",
        "--workers",
        "1",
        "--out",
        tmp_path / "s.csv",
        cwd=tmp_path,
    )
    assert p.returncode == 0, p.stderr
    rows = (tmp_path / "s.csv").read_text().splitlines()
    assert len(rows) == 1 + 1 + len(list((SCENES / "suite").glob("*.yaml")))


def test_export_writes_a_replay_and_the_trajectory(tmp_path):
    p = scenes_cmd(
        "export", "paper_situation_d", "--html", tmp_path / "r.html", "--csv", tmp_path / "r.csv", cwd=tmp_path
    )
    assert p.returncode == 0, p.stderr
    html = (tmp_path / "r.html").read_text()
    assert html.lstrip().lower().startswith("<!doctype html") or "<html" in html[:2000].lower()
    assert len(html) > 100_000  # the viewer and the recorded scene are in the file itself
    rows = list(csv.reader((tmp_path / "r.csv").open()))
    assert rows[0][:3] == ["t", "x", "y"] and abs(float(rows[-1][1]) - 10.0) <= 0.1
