"""The one table of episode metrics (playground/metrics.py) against everything that lists them: what
``Episode.metrics()`` returns, the sweep's CSV columns, the README's ``--json`` key list and the table of
docs/method.md §10.1 (names in order, units, definitions)."""

from __future__ import annotations

import os
import re
from pathlib import Path

from playground import Simulator, load_scene
from playground.batch.results import COLUMNS, FLOAT_COLUMNS, INT_COLUMNS, METRIC_COLUMNS, TIMING_COLUMNS
from playground.metrics import METRIC_NAMES, METRICS

ROOT = Path(__file__).resolve().parent.parent
CELL_SEP = re.compile(r"(?<!\\)\|")  # a table cell ends at an unescaped "|"


def readme_json_keys() -> list[str]:
    """The keys of the README's "``--json`` prints one JSON object (...)" bullet; ``a_median|mean|max``
    stands for ``a_median``, ``a_mean``, ``a_max``."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    found = re.search(r"`--json` prints one JSON object \(([^()]*)\)", text)
    assert found, "README.md: the `--json` bullet is gone"
    keys = []
    for token in re.findall(r"`([^`]+)`", found.group(1)):
        first, *others = token.split("|")
        keys.append(first)
        stem = first.rsplit("_", 1)[0]
        keys += [f"{stem}_{other}" for other in others]
    return keys


def method_metric_rows() -> list[tuple[list[str], str, str]]:
    """docs/method.md §10.1's table: (keys, unit, definition) per row."""
    text = (ROOT / "docs" / "method.md").read_text(encoding="utf-8")
    section = re.search(r"^### 10\.1 .*?$(.*?)^### 10\.2 ", text, re.S | re.M)
    assert section, "docs/method.md: §10.1 is gone"
    rows = []
    for line in section.group(1).splitlines():
        if not line.startswith("| `"):
            continue
        cells = [c.strip() for c in CELL_SEP.split(line.strip())[1:-1]]
        keys = re.findall(r"`([^`]+)`", cells[0])
        rows.append((keys, cells[1], cells[2].replace("\\|", "|")))
    return rows


def test_readme_json_keys_are_the_table() -> None:
    assert readme_json_keys() == list(METRIC_NAMES)


def test_method_md_section_10_is_the_table() -> None:
    rows = method_metric_rows()
    assert [k for keys, _, _ in rows for k in keys] == list(METRIC_NAMES)
    by_name = {m.name: m for m in METRICS}
    for keys, unit, definition in rows:
        for k in keys:
            assert by_name[k].unit == unit, (k, unit)
        if len(keys) == 1:
            assert by_name[keys[0]].definition == definition, keys[0]
        else:  # one row for several keys ("median, mean and maximum wall time of ..."): the same "wall time of ..."
            tail = os.path.commonprefix([by_name[k].definition[::-1] for k in keys])[::-1]
            assert len(tail) > 20 and definition.endswith(tail), (keys, tail)


def test_episode_metrics_and_sweep_columns_follow_the_table() -> None:
    scene = load_scene("paper_situation_c", overrides=["sim.max_time=0.5"])
    metrics = Simulator(scene).run().metrics()
    assert list(metrics) == list(METRIC_NAMES)
    for m in METRICS:
        value = metrics[m.name]
        assert value is None or isinstance(value, m.kind), (m.name, value)
    # a sweep row: its key and info columns, then every metric (the scene's name is an info column)
    assert COLUMNS[-len(METRIC_COLUMNS) :] == METRIC_COLUMNS
    assert set(METRIC_NAMES) <= set(COLUMNS)
    assert [c for c in METRIC_NAMES if c in METRIC_COLUMNS] == list(METRIC_COLUMNS)
    assert TIMING_COLUMNS == {"wall_time_s", "controller_ms_median", "controller_ms_mean", "controller_ms_max"}
    assert {m.name for m in METRICS if m.kind in (int, float)} <= FLOAT_COLUMNS | INT_COLUMNS
