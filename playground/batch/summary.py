"""The summary of a sweep: its rows grouped (by swept fields, scene, model, ...), one line per group with
the success rate, collisions, mean time to goal, mean rotation, worst clearance and how often the scenes'
``expect:`` was met; printed as a rich table (plain lines without the optional extra)."""

from __future__ import annotations

import math
import sys
from collections import defaultdict
from typing import Any

from .results import overrides_dict


def _mean(values: list[float]) -> float:
    values = [v for v in values if v is not None and not math.isnan(v)]
    return sum(values) / len(values) if values else math.nan


def group_value(row: dict[str, Any], field: str) -> str:
    """The value of ``field`` in a row: a column, or else a field path among the row's overrides
    (``(scene)`` when the row did not override it)."""
    if field in row and field != "overrides":
        return str(row[field])
    return overrides_dict(row.get("overrides", "")).get(field, "(scene)")


def sort_key(value: str) -> tuple:
    """Numbers in numeric order, before texts in text order."""
    try:
        return (0, float(value), "")
    except ValueError:
        return (1, 0.0, value)


def summarise(rows: list[dict[str, Any]], by: list[str]) -> list[dict[str, Any]]:
    """Per group: episodes, success rate, collisions, mean time to goal (reached episodes), mean rotation
    (total |Δyaw|), worst (smallest) clearance, and how often the scene's ``expect:`` was met."""
    groups: dict[tuple, list] = defaultdict(list)
    for row in rows:
        groups[tuple(group_value(row, f) for f in by)].append(row)
    out = []
    for group, members in groups.items():
        reached = [r for r in members if r["reached"]]
        with_expect = [r for r in members if r.get("expect_met") is not None]
        out.append(
            {
                **dict(zip(by, group)),
                "episodes": len(members),
                "success_rate": len(reached) / len(members),
                "collisions": sum(1 for r in members if r["collided"]),
                "mean_time_s": _mean([r["time_s"] for r in reached]),
                "mean_rotation_deg": _mean([r["total_abs_dyaw_deg"] for r in members]),
                "mean_rotation_reached_deg": _mean([r["total_abs_dyaw_deg"] for r in reached]),
                "min_clearance_m": min((r["min_clearance_m"] for r in members), default=math.nan),
                "expect_met": (sum(1 for r in with_expect if r["expect_met"]) / len(with_expect))
                if with_expect
                else None,
            }
        )
    return out


def _or_dash(value: float, template: str) -> str:
    return "-" if math.isnan(value) else template.format(value)


def print_summary(summary: list[dict[str, Any]], by: list[str], file: Any = None) -> None:
    ordered = sorted(summary, key=lambda s: tuple(sort_key(s[f]) for f in by))
    out = file or sys.stdout
    try:
        from rich.console import Console
        from rich.table import Table
    except ImportError:  # an optional extra: plain lines
        for s in ordered:
            print(
                " ".join(f"{f}={s[f]}" for f in by),
                f"episodes={s['episodes']}",
                f"success={100 * s['success_rate']:.0f}%",
                f"collisions={s['collisions']}",
                f"mean_time_s={s['mean_time_s']:.1f}",
                f"mean_rotation_deg={s['mean_rotation_deg']:.0f}",
                f"min_clearance_m={s['min_clearance_m']:.3f}",
                file=out,
            )
        return

    table = Table(title="sweep summary", title_justify="left")
    for f in by:
        table.add_column(f)
    for name in (
        "episodes",
        "success",
        "collisions",
        "mean time to goal",
        "mean rotation",
        "rotation (reached)",
        "min clearance",
        "expect met",
    ):
        table.add_column(name, justify="right")
    for s in ordered:
        table.add_row(
            *[s[f] for f in by],
            str(s["episodes"]),
            f"{100 * s['success_rate']:.0f}%",
            str(s["collisions"]),
            _or_dash(s["mean_time_s"], "{:.1f} s"),
            f"{s['mean_rotation_deg']:.0f} deg",
            _or_dash(s["mean_rotation_reached_deg"], "{:.0f} deg"),
            f"{s['min_clearance_m']:.3f} m",
            "-" if s["expect_met"] is None else f"{100 * s['expect_met']:.0f}%",
        )
    Console(file=out, width=None if getattr(out, "isatty", lambda: False)() else 160).print(table)
