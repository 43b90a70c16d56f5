"""A small parameter sweep: d_s against the model mode on the paper's situation C, one CSV row an episode.

    python examples/04_sweep.py [OUT.csv]

The same as ``playground sweep paper_situation_c --grid controller.model=... --grid controller.d_s=...``;
rows are appended as episodes finish, and running it again resumes (docs/batch.md).
"""

import sys
import tempfile
from pathlib import Path

from playground.batch.sweep import make_jobs, read_rows, sweep
from playground.resources import find_scene

out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp()) / "sweep.csv"
jobs = make_jobs(
    [find_scene("paper_situation_c")],
    grid=[("controller.model", ["circle", "by_height"]), ("controller.d_s", ["0.15", "0.25"])],
    sets=["sim.max_time=40"],
)
sweep(jobs, out, workers=1, progress=False)
for row in read_rows(out):
    print(
        f"{row['overrides']:55s} {row['status']:8s} time {float(row['time_s']):5.1f} s  "
        f"min clearance {float(row['min_clearance_m']):.3f} m"
    )
print(f"rows in {out}")
