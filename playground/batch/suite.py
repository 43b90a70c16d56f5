"""The hand-picked scenario suite (``playground/scenes/suite/``, docs/batch.md): 35 scenes of the families
from fixed parameters, each with the outcome it must end with. The committed files are exactly what
:func:`write_suite` writes (``tests/test_suite.py`` checks it): change a scene here, then run
``python3 -c "from playground.batch.suite import write_suite; write_suite()"``.
"""

from __future__ import annotations

import random
from pathlib import Path

from ..resources import bundled_scenes_dir
from .blocks import SceneDraft, write_scenes
from .families import (
    clutter,
    dead_end,
    door,
    gap,
    invisible_bar,
    low_boxes,
    low_slalom,
    mesh_shelf,
    mesh_table,
    narrow,
    shelf,
    table,
)

SUITE_DIR = bundled_scenes_dir() / "suite"


def known_limit(draft: SceneDraft, expect: str, why: str) -> SceneDraft:
    """A scene whose family rule predicts another outcome than the method gives: record what the method does,
    and say why, in the file (never tune the scene to hide it)."""
    rule = draft.data["expect"]
    draft.data["expect"] = expect
    draft.data["description"] = f"KNOWN LIMIT: {why}"
    draft.comment += f"\nKNOWN LIMIT: the family rule predicts {rule}; the method gives {expect}: {why}"
    return draft


def suite_drafts() -> list[tuple[str, SceneDraft]]:
    """The suite's scenes: (file name, draft), from fixed parameters."""
    rng = random.Random(2026)  # the clutter layouts
    drafts: list[tuple[str, SceneDraft]] = [
        # corridors with a block: turn or not
        ("gap_145_right.yaml", gap(2.3, 1.45, "right", name="gap 1.45 m right (turn)")),
        ("gap_145_left.yaml", gap(2.3, 1.45, "left", name="gap 1.45 m left (turn, mirror)")),
        ("gap_160_right.yaml", gap(2.6, 1.60, "right", at=3.0, name="gap 1.60 m right (turn)")),
        ("gap_200_left.yaml", gap(2.6, 2.00, "left", name="gap 2.00 m left (no turn)")),
        ("gap_100_right.yaml", gap(2.3, 1.00, "right", name="gap 1.00 m (too narrow)")),
        (
            "gap_144_wide_block.yaml",
            known_limit(
                gap(2.75, 1.44, "left", name="gap 1.44 m beside a wide block (known limit)"),
                "not_reached",
                "a block 1.31 m across reaches to 0.07 m from the line to the goal; the 1.44 m gap beside it fits the "
                "robot turned sideways (as gap_145_left does), but the robot turns and then dithers in front of the "
                "block's corner (a local minimum of the reactive method) until max_time",
            ),
        ),
        ("gap_145_short.yaml", gap(2.3, 1.45, "right", robot="short", name="gap 1.45 m, short baggage (no turn)")),
        ("gap_145_low_block.yaml", gap(2.3, 1.45, "left", height=0.35, name="gap 1.45 m beside a low block (no turn)")),
        (
            "gap_115_low_block.yaml",
            gap(2.3, 1.15, "left", height=0.35, name="gap 1.15 m beside a low block (known limit)"),
        ),
        # corridors of several widths
        ("narrow_150.yaml", narrow(2.6, 1.50, 2.0, name="narrow 1.50 m (sideways)")),
        ("narrow_200.yaml", narrow(2.6, 2.00, 2.0, name="narrow 2.00 m (no turn)")),
        ("narrow_110.yaml", narrow(2.6, 1.10, 2.0, name="narrow 1.10 m (too narrow)")),
        ("narrow_140_short.yaml", narrow(2.6, 1.40, 2.0, robot="short", name="narrow 1.40 m, short baggage")),
        ("door_150_offset.yaml", door(2.6, 1.50, 0.3, name="door 1.50 m off-centre (turn)")),
        ("door_210.yaml", door(2.6, 2.10, 0.0, name="door 2.10 m (no turn)")),
        ("door_100.yaml", door(2.6, 1.00, 0.0, name="door 1.00 m (too narrow)")),
        # mixed heights: low boxes under the arms
        ("low_boxes_120.yaml", low_boxes(2.6, 1.20, 0.35, name="low boxes, 1.20 m at the floor")),
        ("low_boxes_140.yaml", low_boxes(2.6, 1.40, 0.4, name="low boxes, 1.40 m at the floor (no turn)")),
        ("low_slalom_170.yaml", low_slalom(2.6, 1.70, 3, name="low slalom, 1.70 m gaps")),
        ("low_boxes_090.yaml", low_boxes(2.6, 0.90, 0.35, name="low boxes, 0.90 m at the floor (too narrow)")),
        # overhangs
        ("shelf_085_left.yaml", shelf(2.3, 0.85, "left", name="shelf 0.85 m out of the left wall (turn)")),
        ("shelf_030_right.yaml", shelf(2.3, 0.30, "right", name="shelf 0.30 m out of the right wall (no turn)")),
        ("table_under_low_robot.yaml", table(2.6, 0.82, "low", legs_w=2.0, name="table: low robot drives under")),
        (
            "table_top_invisible.yaml",
            table(2.6, 0.72, "long", legs_w=2.0, name="table top at 0.72 m: invisible, collides"),
        ),
        (
            "mesh_table_across.yaml",
            mesh_table(
                2.6,
                0.0,
                90.0,
                expect="collided",
                name="mesh table across the path: its top is invisible, collides",
                how="its top is above both LRFs: the robot turns to pass between the legs (1.3 m apart) and its "
                "baggage hits the top (a real limit of two LRFs)",
            ),
        ),
        (
            "mesh_table_side.yaml",
            mesh_table(
                2.6,
                0.8,
                0.0,
                name="mesh table beside the path (overhang eats d_s)",
                how="the robot passes beside it; the top overhangs the legs by 0.10 m, so the real clearance to the "
                "top stays near 0.1 m, below d_s (the LRFs see only the legs)",
            ),
        ),
        (
            "mesh_shelf_right_200.yaml",
            mesh_shelf(
                2.0,
                "right",
                name="mesh shelf, 2.00 m corridor (turn)",
                how="1.6 m at the arms: the robot turns to pass",
            ),
        ),
        (
            "mesh_shelf_left_220.yaml",
            mesh_shelf(
                2.2,
                "left",
                name="mesh shelf, 2.20 m corridor (no turn)",
                how="1.8 m at the arms: it passes facing the goal",
            ),
        ),
        (
            "shelf_invisible.yaml",
            shelf(2.3, 0.85, "left", z_min=0.30, board=0.2, name="shelf board between the sensor heights: collides"),
        ),
        ("bar_invisible.yaml", invisible_bar(2.3, 0.32, 0.16, name="bar between the sensor heights: collides")),
        # dead ends
        ("dead_end_3m.yaml", dead_end(2.3, 3.0, name="dead end 3 m ahead")),
        ("dead_end_wide.yaml", dead_end(2.8, 2.0, robot="short", name="dead end 2 m ahead, short baggage")),
        # clutter
        ("clutter_a.yaml", clutter(rng, 5, 4.0, lane=1.9, name="clutter A")),
        ("clutter_b.yaml", clutter(rng, 6, 4.2, lane=2.0, name="clutter B")),
        ("clutter_c.yaml", clutter(rng, 7, 4.4, lane=1.9, name="clutter C")),
    ]
    return drafts


def write_suite(out_dir: Path = SUITE_DIR) -> list[Path]:
    return write_scenes(suite_drafts(), out_dir)
