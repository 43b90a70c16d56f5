"""`playground run`: human summary, --json, --out CSV and --set overrides, through the real command."""

import csv
import json
import subprocess
import sys

from playground.resources import bundled_scenes_dir

SCENES = bundled_scenes_dir()
KEYS = {"scene", "reached", "collided", "time_s", "path_length_m", "min_clearance_m", "max_abs_yaw_deg", "steps",
        "wall_time_s", "controller_ms_median"}


def run(*args):
    return subprocess.run([sys.executable, "-m", "playground", "run", *map(str, args)], capture_output=True,
                          text=True, timeout=120)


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
    q = run(SCENES / "paper_situation_d.yaml", "--json", "--set", "controller.model=circle",
            "--set", "sim.max_time=20")
    assert q.returncode == 0, q.stderr
    assert json.loads(q.stdout)["reached"] is False and json.loads(q.stdout)["time_s"] == 20.0


def test_run_prints_a_short_summary():
    p = run(SCENES / "paper_situation_a.yaml", "--set", "sim.max_time=15")
    assert p.returncode == 0
    assert "did not reach the goal" in p.stdout and "min clearance" in p.stdout


def test_python_dash_m_and_the_console_script_agree():
    p = subprocess.run(["playground", "run", str(SCENES / "paper_situation_d.yaml"), "--json"], capture_output=True,
                       text=True, timeout=120)
    q = run(SCENES / "paper_situation_d.yaml", "--json")
    a, b = json.loads(p.stdout), json.loads(q.stdout)
    for k in ("time_s", "path_length_m", "min_clearance_m", "steps"):
        assert a[k] == b[k]
