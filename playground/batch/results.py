"""A sweep's results CSV: its columns, the row of one episode, the append-only file that makes a sweep
resumable, and reading the rows back typed.

A row is the job's key (scene file, overrides, seed), a few columns about the scene and the outcome, then
every episode metric of :data:`playground.metrics.METRICS` in its order (docs/method.md §10). Each row is
written and fsynced as its episode finishes: Ctrl-C or a kill keeps every finished row, and the next run
with the same ``--out`` skips the keys already in the file.
"""

from __future__ import annotations

import csv
import math
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..metrics import METRICS
from ..specs import Scene, SceneError

if TYPE_CHECKING:
    from .jobs import Job

OVERRIDE_SEP = ";"  # between the overrides in a row's ``overrides`` cell

KEY_COLUMNS = ("scene_file", "overrides", "seed")
INFO_COLUMNS = ("scene", "model", "expect", "outcome", "expect_met")
#: every episode metric but ``scene`` (the scene's name is already among the info columns)
METRIC_COLUMNS = tuple(m.name for m in METRICS if m.name not in INFO_COLUMNS)
COLUMNS = KEY_COLUMNS + INFO_COLUMNS + METRIC_COLUMNS
#: wall-clock measurements: the only columns that differ between two runs of the same job
TIMING_COLUMNS = frozenset(m.name for m in METRICS if not m.deterministic)
FLOAT_COLUMNS = frozenset(m.name for m in METRICS if m.kind is float)
INT_COLUMNS = frozenset({"seed"} | {m.name for m in METRICS if m.kind is int})
BOOL_COLUMNS = frozenset({"expect_met"} | {m.name for m in METRICS if m.kind is bool})


def outcome_of(metrics: dict[str, Any]) -> str:
    """``reached``, ``collided`` or ``not_reached``: the words of a scene's ``expect:``."""
    return "reached" if metrics["reached"] else ("collided" if metrics["collided"] else "not_reached")


def episode_row(job: Job, scene: Scene, metrics: dict[str, Any]) -> dict[str, Any]:
    """The CSV row (a dict over :data:`COLUMNS`) of a job's episode on ``scene``."""
    outcome = outcome_of(metrics)
    row: dict[str, Any] = {
        "scene_file": job.scene_file,
        "overrides": job.overrides_text,
        "seed": scene.sim.seed,
        "scene": scene.name,
        "model": scene.controller.model,
        "expect": scene.expect or "",
        "outcome": outcome,
        "expect_met": "" if scene.expect is None else (outcome == scene.expect),
    }
    for column in METRIC_COLUMNS:
        row[column] = metrics.get(column, "")
    return row


def row_key(row: dict[str, Any]) -> tuple[str, str, str]:
    """A row's key as the file holds it (the seed as text)."""
    return (row["scene_file"], row["overrides"], str(row["seed"]))


def overrides_dict(text: str) -> dict[str, str]:
    """A row's ``overrides`` cell as ``{field path: value}``."""
    return dict(item.split("=", 1) for item in text.split(OVERRIDE_SEP) if item) if text else {}


def csv_cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        if math.isfinite(value):
            return repr(value)
        return "inf" if value > 0 else ("-inf" if value < 0 else "nan")
    return str(value)


def parse_row(row: dict[str, str]) -> dict[str, Any]:
    """A CSV row with its numbers and booleans typed again."""
    out: dict[str, Any] = {}
    for column, text in row.items():
        if column in FLOAT_COLUMNS:
            out[column] = float(text) if text != "" else math.nan
        elif column in INT_COLUMNS:
            out[column] = int(text) if text != "" else None
        elif column in BOOL_COLUMNS:
            out[column] = {"True": True, "False": False}.get(text)
        else:
            out[column] = text
    return out


def read_rows(path: str | Path) -> list[dict[str, Any]]:
    """Every complete row of a sweep CSV, typed."""
    path = Path(path)
    if not path.exists():
        return []
    with path.open(newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        return [parse_row(r) for r in reader if None not in r.values() and None not in r]


class ResultsFile:
    """Append-only CSV of rows, one flushed line per finished episode. Opening an existing file checks its
    header, drops a last line cut short (a kill in the middle of a write) and reads the keys already done."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.done: set[tuple[str, str, str]] = set()
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if self.path.exists() and self.path.stat().st_size > 0:
            self._drop_cut_line()
            with self.path.open(newline="", encoding="utf-8") as f:
                reader = csv.reader(f)
                header = next(reader, None)
                if header is not None and tuple(header) != COLUMNS:
                    raise SceneError(
                        self.path,
                        "",
                        "expected a sweep CSV with the columns "
                        f"{', '.join(COLUMNS)}; this file has other columns (use another --out)",
                    )
                for cells in reader:
                    if len(cells) == len(COLUMNS):
                        self.done.add((cells[0], cells[1], cells[2]))
            self._file = self.path.open("a", newline="", encoding="utf-8")
            self._writer = csv.writer(self._file)
        else:
            self._file = self.path.open("w", newline="", encoding="utf-8")
            self._writer = csv.writer(self._file)
            self._writer.writerow(COLUMNS)
            self._flush()

    def _drop_cut_line(self) -> None:
        data = self.path.read_bytes()
        if not data.endswith(b"\n"):
            with self.path.open("r+b") as f:
                f.truncate(data.rfind(b"\n") + 1)

    def _flush(self) -> None:
        self._file.flush()
        os.fsync(self._file.fileno())

    def append(self, row: dict[str, Any]) -> None:
        self._writer.writerow([csv_cell(row.get(c)) for c in COLUMNS])
        self._flush()
        self.done.add(row_key(row))

    def close(self) -> None:
        self._file.close()
