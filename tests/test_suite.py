"""The scenario suite: the files are what ``write_suite()`` writes, and every scene in scenes/suite/ ends as its
``expect:`` says, under its own settings."""

from __future__ import annotations

from pathlib import Path

from playground.batch.jobs import make_jobs
from playground.batch.results import read_rows
from playground.batch.suite import SUITE_DIR, write_suite
from playground.batch.sweep import sweep
from playground.resources import bundled_scenes_dir
from playground.scene import load_scene

SUITE = bundled_scenes_dir() / "suite"


def test_suite_has_twenty_scenes_with_expectations() -> None:
    files = sorted(SUITE.glob("*.yaml"))
    assert len(files) >= 20
    scenes = [load_scene(f) for f in files]
    assert all(s.expect in ("reached", "not_reached", "collided") for s in scenes)
    assert len({s.name for s in scenes}) == len(scenes)
    # every kind of outcome is in the suite, and so are overhangs (boxes that do not reach the floor)
    assert {s.expect for s in scenes} == {"reached", "not_reached", "collided"}
    assert any(o.z_min_m > 0 for s in scenes for o in s.obstacles)


def test_the_committed_suite_is_what_write_suite_writes(tmp_path: Path) -> None:
    written = write_suite(tmp_path)
    assert SUITE_DIR == SUITE
    assert sorted(p.name for p in written) == sorted(p.name for p in SUITE.glob("*.yaml"))
    stale = [p.name for p in written if p.read_text(encoding="utf-8") != (SUITE / p.name).read_text(encoding="utf-8")]
    assert not stale, f"regenerate the suite with playground.batch.suite.write_suite(): {stale} differ"


def test_every_suite_scene_ends_as_expected(tmp_path: Path) -> None:
    out = tmp_path / "suite.csv"
    res = sweep(make_jobs([SUITE]), out, workers=2, progress=False)
    assert not res.interrupted
    rows = read_rows(out)
    assert len(rows) == len(list(SUITE.glob("*.yaml")))
    wrong = [
        f"{r['scene_file']}: expected {r['expect']}, got {r['outcome']} ({r['status']}, "
        f"collided with {r['collided_with'] or '-'})"
        for r in rows
        if r["outcome"] != r["expect"]
    ]
    assert not wrong, "\n".join(wrong)
