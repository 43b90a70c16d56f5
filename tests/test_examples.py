"""The numbered examples in examples/ run as a user would run them, and say what their docstrings promise."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def run_example(name: str, *args: str, cwd: Path) -> str:
    p = subprocess.run(
        [sys.executable, str(EXAMPLES / name), *args], capture_output=True, text=True, timeout=300, cwd=cwd
    )
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_every_example_is_tested():
    tested = {"01_run_a_scene.py", "02_step_and_inspect_pmfs.py", "03_custom_robot_with_circles.py", "04_sweep.py"}
    assert {p.name for p in EXAMPLES.glob("*.py")} == tested


def test_01_runs_paper_situation_c_to_the_goal(tmp_path):
    out = run_example("01_run_a_scene.py", cwd=tmp_path)
    assert out.startswith("Paper situation C: reached after")
    other = run_example("01_run_a_scene.py", "paper_situation_a", cwd=tmp_path)
    assert "timeout" in other


def test_02_stops_where_the_arms_sensor_asks_for_a_turn(tmp_path):
    lines = run_example("02_step_and_inspect_pmfs.py", cwd=tmp_path).splitlines()
    base = next(line for line in lines if "LRF at 0.23 m" in line)
    arms = next(line for line in lines if "LRF at 0.60 m" in line)
    assert base.endswith("turn: False") and arms.endswith("turn: True")  # C: only the arms' height must turn


def test_03_one_circle_cannot_pass_the_door_the_circles_can(tmp_path):
    rows = {
        line.split()[0]: line.split()[1]
        for line in run_example("03_custom_robot_with_circles.py", cwd=tmp_path).splitlines()
    }
    assert rows == {"circle": "timeout", "footprint": "reached", "by_height": "reached"}


@pytest.mark.slow
def test_04_sweeps_four_episodes_into_a_csv(tmp_path):
    out = tmp_path / "s.csv"
    lines = run_example("04_sweep.py", str(out), cwd=tmp_path).splitlines()
    assert len(lines) == 5 and out.is_file()
    assert sum("controller.model=circle" in line and "timeout" in line for line in lines) == 2
