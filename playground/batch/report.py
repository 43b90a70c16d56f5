"""Paper-style figures (PNG): Fig. 6 (top views of situations A–D with robot outlines), Fig. 7 (yaw history
of B–D), a heatmap of a sweep (success rate over two swept parameters) and a sweep's success and collisions
against one swept field per value of another (e.g. against a mover's walking speed per model mode).
matplotlib is an optional extra (``pip install 'fpm-playground[batch]'``); the figures are drawn from the
core's own episodes and the robot's own part footprints (``RobotModel.posed_parts``), nothing is recomputed on the side.
"""

from __future__ import annotations

import argparse
import io
import math
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from ..fileio import atomic_write
from ..resources import bundled_scenes_dir
from ..scene import Scene, load_scene
from .results import read_rows
from .summary import group_value, sort_key

MODES = ("circle", "footprint", "by_height")  # the model modes in the paper's order (lines, tables)
PAPER = {k: bundled_scenes_dir() / f"paper_situation_{k.lower()}.yaml" for k in "ABCD"}
PART_COLOURS = {"body": "#1f3b73", "arm_left": "#3c7dd9", "arm_right": "#3c7dd9", "baggage": "#e07b00"}


def _mpl():
    try:
        import matplotlib
    except ImportError:
        raise SystemExit("error: the figures need matplotlib: pip install 'fpm-playground[batch]'") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return matplotlib, plt


def _save(fig, path: Path) -> Path:
    """Render ``fig`` as PNG and write it whole (:func:`playground.fileio.atomic_write`)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=130, bbox_inches="tight")
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(path, buf.getvalue())
    return path


def run_episode(scene: Scene):
    from ..sim import Simulator

    sim = Simulator(scene)
    ep = sim.run()
    return sim, ep


def _obstacle_footprints(sim) -> list[tuple[str, Any, float, float]]:
    """(name, footprint, z_min, z_max) for every obstacle, from the world's own solids."""
    out = []
    for solid in sim.world.solids:
        footprint = solid.slab_footprint(solid.z_min_m, solid.z_max_m)
        if footprint is not None and not footprint.is_empty:
            out.append((solid.name, footprint, solid.z_min_m, solid.z_max_m))
    return out


def _fill(ax, geom, **kw) -> None:
    for poly in getattr(geom, "geoms", [geom]):
        if poly.geom_type != "Polygon":
            continue
        x, y = poly.exterior.xy
        ax.fill(x, y, **kw)


def _outline(ax, geom, **kw) -> None:
    for poly in getattr(geom, "geoms", [geom]):
        if poly.geom_type != "Polygon":
            continue
        x, y = poly.exterior.xy
        ax.plot(x, y, **kw)


def draw_top_view(ax, sim, ep, norm, cmap, every_s: float = 2.0, title: str | None = None) -> None:
    """Obstacles coloured by their height (overhangs hatched, with their z-range), the trajectory, and the
    robot's parts at intervals."""
    for name, footprint, z0, z1 in _obstacle_footprints(sim):
        colour = cmap(norm(z1))
        _fill(
            ax,
            footprint,
            facecolor=colour,
            edgecolor="0.25",
            linewidth=0.6,
            hatch="///" if z0 > 0 else None,
            alpha=0.9,
            zorder=1,
        )
        if not name.startswith("wall") and not name.startswith("leg"):
            centre = footprint.centroid
            label = f"{z1:.2f} m" if z0 <= 0 else f"{z0:.2f}-{z1:.2f} m"
            ax.annotate(
                label,
                (centre.x, centre.y),
                ha="center",
                va="center",
                fontsize=7,
                zorder=5,
                bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.75),
            )
    traj = ep.trajectory
    dt = sim.scene.sim.dt
    step = max(1, int(round(every_s / dt)))
    idx = list(range(0, len(traj), step))
    if idx[-1] != len(traj) - 1:
        idx.append(len(traj) - 1)
    names = [p.name for p in sim.robot.parts]
    for i in idx:
        pose = tuple(traj[i, 1:4])
        last = i == len(traj) - 1
        for name, poly in zip(names, sim.robot.posed_parts(pose)):
            _outline(
                ax,
                poly,
                color=PART_COLOURS.get(name, "k"),
                linewidth=1.2 if last else 0.8,
                alpha=1.0 if last else 0.6,
                zorder=3,
            )
        # the robot's front
        x, y, yaw = pose
        ax.plot([x, x + 0.25 * math.cos(yaw)], [y, y + 0.25 * math.sin(yaw)], color="k", linewidth=0.8, zorder=4)
    ax.plot(traj[:, 1], traj[:, 2], color="#c0392b", linewidth=1.4, zorder=4, label="trajectory")
    start = sim.scene.robot.start
    gx, gy = sim.scene.robot.goal
    ax.plot([start.x_m], [start.y_m], "o", color="#2e7d32", markersize=5, zorder=6)
    ax.plot([gx], [gy], "*", color="#2e7d32", markersize=12, zorder=6)
    ax.set_aspect("equal")
    ax.grid(True, linewidth=0.3, alpha=0.5)
    if title:
        ax.set_title(title, fontsize=10, loc="left")


def _outcome_text(m: dict) -> str:
    if m["reached"]:
        return f"reached the goal in {m['time_s']:.1f} s, total |dyaw| {m['total_abs_dyaw_deg']:.0f} deg"
    if m["collided"]:
        return f"COLLIDED with {m['collided_with']} at {m['time_s']:.1f} s"
    return f"did not reach the goal ({m['time_s']:.0f} s), no collision"


def fig6(out_dir: Path, scenes: dict[str, Path] | None = None, every_s: float = 2.0) -> Path:
    """Top views of situations A–D: obstacles by height, trajectories and robot outlines at intervals."""
    matplotlib, plt = _mpl()
    scenes = scenes or PAPER
    runs = {k: run_episode(load_scene(p)) for k, p in scenes.items()}
    zmax = max(s.z_max_m for sim, _ in runs.values() for s in sim.world.solids)
    norm = matplotlib.colors.Normalize(0.0, zmax)
    cmap = matplotlib.colormaps["viridis"]
    fig, axes = plt.subplots(
        len(runs), 1, figsize=(11, 2.1 * len(runs) + 0.9), sharex=True, squeeze=False, layout="constrained"
    )
    for ax, (k, (sim, ep)) in zip(axes[:, 0], runs.items()):
        sc = sim.scene
        draw_top_view(
            ax,
            sim,
            ep,
            norm,
            cmap,
            every_s,
            f"({k.lower()}) {sc.name}: model {sc.controller.model} — {_outcome_text(ep.metrics())}",
        )
        ax.set_ylabel("y (m)")
        ax.set_ylim(-1.5, 1.5)
    axes[-1, 0].set_xlabel("x (m)")
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
    cb = fig.colorbar(
        sm, ax=axes[:, 0].tolist(), orientation="horizontal", fraction=0.04, pad=0.01, aspect=60, shrink=0.6
    )
    cb.set_label("obstacle height (m): the colour of a solid is its top; hatched: an overhang (z_min > 0)")
    fig.suptitle(
        f"Fig. 6 — trajectories (red) and the robot's parts every {every_s:g} s: body dark blue, arms "
        "light blue, baggage orange, front as a black tick",
        fontsize=10,
        x=0.01,
        ha="left",
    )
    path = _save(fig, out_dir / "fig6_trajectories.png")
    plt.close(fig)
    return path


def top_views(
    paths: list[Path], out_dir: Path, every_s: float = 2.0, name: str | None = None, overrides: list[str] | None = None
) -> Path:
    """Top views of any scenes (one panel each), drawn like Fig. 6."""
    matplotlib, plt = _mpl()
    runs = [run_episode(load_scene(p, overrides=overrides)) for p in paths]
    zmax = max(s.z_max_m for sim, _ in runs for s in sim.world.solids)
    norm = matplotlib.colors.Normalize(0.0, zmax)
    cmap = matplotlib.colormaps["viridis"]
    spans = []
    for sim, _ in runs:
        x0, y0, x1, y1 = sim.world.bounds
        spans.append((x1 - x0, y1 - y0))
    widest = max(sx for sx, _ in spans)
    figsize = (min(14, 1.0 * widest + 2), sum(min(4, 0.9 * sy + 0.8) for _, sy in spans))
    fig, axes = plt.subplots(len(runs), 1, figsize=figsize, squeeze=False, layout="constrained")
    for ax, (sim, ep) in zip(axes[:, 0], runs):
        sc = sim.scene
        draw_top_view(
            ax,
            sim,
            ep,
            norm,
            cmap,
            every_s,
            f"{sc.name}: model {sc.controller.model}, expect {sc.expect or '-'} — {_outcome_text(ep.metrics())}",
        )
        ax.set_ylabel("y (m)")
    axes[-1, 0].set_xlabel("x (m)")
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
    cb = fig.colorbar(
        sm, ax=axes[:, 0].tolist(), orientation="horizontal", fraction=0.05, pad=0.01, aspect=60, shrink=0.6
    )
    cb.set_label("obstacle height (m); hatched: an overhang (z_min > 0)")
    path = _save(fig, out_dir / (name or f"topview_{Path(paths[0]).stem}.png"))
    plt.close(fig)
    return path


def fig7(out_dir: Path, scenes: dict[str, Path] | None = None) -> Path:
    """Yaw history of situations B–D: against time (as in the paper) and against x with the obstacles."""
    matplotlib, plt = _mpl()
    scenes = scenes or {k: PAPER[k] for k in "BCD"}
    colours = {"B": "#c0392b", "C": "#1f77b4", "D": "#2ca02c"}
    styles = {
        "B": dict(linewidth=3.2, alpha=0.75, zorder=2),
        "C": dict(linewidth=1.5, linestyle="--", zorder=3),
        "D": dict(linewidth=1.5, zorder=3),
    }
    fig, (by_time, by_x) = plt.subplots(2, 1, figsize=(9, 6.2))
    obstacles = None
    for k, p in scenes.items():
        sim, ep = run_episode(load_scene(p))
        traj = ep.trajectory
        yaw = np.degrees(np.unwrap(traj[:, 3]))
        label = f"{k}: {sim.scene.controller.model}, {sim.scene.name}"
        style = styles.get(k, dict(linewidth=1.5))
        by_time.plot(traj[:, 0], yaw, color=colours.get(k), label=label, **style)
        by_x.plot(traj[:, 1], yaw, color=colours.get(k), label=label, **style)
        if obstacles is None:
            obstacles = [
                (s.name, s.slab_footprint(s.z_min_m, s.z_max_m), s.z_max_m)
                for s in sim.world.solids
                if not s.name.startswith("wall")
            ]
    for name, footprint, z1 in obstacles or []:
        x0, _, x1, _ = footprint.bounds
        by_x.axvspan(x0, x1, color="0.85", zorder=0)
        by_x.annotate(
            f"{name}\n{z1:.2f} m tall",
            ((x0 + x1) / 2, 0.98),
            xycoords=("data", "axes fraction"),
            ha="center",
            va="top",
            fontsize=8,
        )
    by_time.set_xlabel("time (s)")
    by_x.set_xlabel("x (m)")
    for ax in (by_time, by_x):
        ax.set_ylabel("yaw (deg)")
        ax.axhline(0.0, color="0.4", linewidth=0.6)
        ax.grid(True, linewidth=0.3, alpha=0.5)
    by_time.legend(fontsize=8, loc="lower right")
    by_time.set_title("Fig. 7 — time history of the yaw angle in situations B-D", fontsize=10, loc="left")
    by_x.set_title(
        "the same against x: B turns at both obstacles, C at obstacle 1 only, D never", fontsize=10, loc="left"
    )
    fig.tight_layout()
    path = _save(fig, out_dir / "fig7_yaw.png")
    plt.close(fig)
    return path


def heatmap(
    csv_path: str | Path, x: str, y: str, out_dir: Path, value: str = "success_rate", name: str | None = None
) -> Path:
    """A sweep's ``value`` (success_rate, mean_rotation_deg, mean_time_s, collision_rate) over two swept
    fields, averaged over everything else in the CSV (scenes, seeds, other fields)."""
    matplotlib, plt = _mpl()
    rows = read_rows(csv_path)
    if not rows:
        raise SystemExit(f"error: {csv_path}: no rows")
    cells: dict[tuple[str, str], list] = defaultdict(list)
    for r in rows:
        cells[(group_value(r, x), group_value(r, y))].append(r)
    xs = sorted({k[0] for k in cells}, key=sort_key)
    ys = sorted({k[1] for k in cells}, key=sort_key)

    def val(rs: list) -> float:
        if value == "success_rate":
            return sum(1 for r in rs if r["reached"]) / len(rs)
        if value == "collision_rate":
            return sum(1 for r in rs if r["collided"]) / len(rs)
        if value == "mean_rotation_deg":
            return float(np.mean([r["total_abs_dyaw_deg"] for r in rs]))
        if value == "mean_time_s":
            times = [r["time_s"] for r in rs if r["reached"]]
            return float(np.mean(times)) if times else math.nan
        raise SystemExit(
            f"error: unknown --value {value!r} (success_rate, collision_rate, mean_rotation_deg, mean_time_s)"
        )

    grid = np.full((len(ys), len(xs)), np.nan)
    counts = np.zeros((len(ys), len(xs)), dtype=int)
    for (xv, yv), rs in cells.items():
        grid[ys.index(yv), xs.index(xv)] = val(rs)
        counts[ys.index(yv), xs.index(xv)] = len(rs)
    rate = value.endswith("_rate")
    row_h = 0.8 if len(ys) <= 10 else 0.36
    label_w = max(len(v) for v in ys) * 0.07
    fig, ax = plt.subplots(figsize=(1.3 * len(xs) + 2.5 + label_w, row_h * len(ys) + 1.8))
    im = ax.imshow(
        grid,
        cmap="RdYlGn" if value == "success_rate" else "viridis",
        origin="lower",
        aspect="auto",
        vmin=0 if rate else None,
        vmax=1 if rate else None,
    )
    for i in range(len(ys)):
        for j in range(len(xs)):
            if not math.isnan(grid[i, j]):
                txt = f"{100 * grid[i, j]:.0f}%" if rate else f"{grid[i, j]:.1f}"
                r, g, b, _ = im.cmap(im.norm(grid[i, j]))
                dark = 0.299 * r + 0.587 * g + 0.114 * b < 0.5
                cell = f"{txt}\nn={counts[i, j]}" if row_h > 0.5 else f"{txt} (n={counts[i, j]})"
                ax.text(j, i, cell, ha="center", va="center", fontsize=8, color="white" if dark else "black")
    ax.set_xticks(range(len(xs)), xs)
    ax.set_yticks(range(len(ys)), ys)
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    cb = fig.colorbar(im, ax=ax)
    cb.set_label(value.replace("_", " "))
    ax.set_title(
        f"{value.replace('_', ' ')} over {x} and {y} ({len(rows)} episodes, {Path(csv_path).name})",
        fontsize=9,
        loc="left",
    )
    fig.tight_layout()
    fname = name or f"heatmap_{value}_{x.split('.')[-1]}_{y.split('.')[-1]}.png"
    path = _save(fig, out_dir / fname)
    plt.close(fig)
    return path


def _rate_groups(rows: list[dict], x: str, by: str) -> tuple[list[str], list[str], dict[tuple[str, str], list]]:
    cells: dict[tuple[str, str], list] = defaultdict(list)
    for r in rows:
        cells[(group_value(r, by), group_value(r, x))].append(r)
    groups = sorted({k[0] for k in cells}, key=lambda g: (MODES.index(g), "") if g in MODES else (99, g))
    xs = sorted({k[1] for k in cells}, key=sort_key)
    return groups, xs, cells


def _truthy(v: Any) -> bool:
    return v is True or str(v).strip().lower() in ("true", "1")


def rates_table(csv_path: str | Path, x: str, by: str) -> str:
    """A markdown table of a sweep: per value of ``x`` (rows) and of ``by`` (columns) the success rate and the
    collisions, with how many of them were a mover's doing (``collided_by_mover``), over everything else in
    the CSV (scenes, seeds, other fields)."""
    rows = read_rows(csv_path)
    groups, xs, cells = _rate_groups(rows, x, by)
    head = f"| {x} | " + " | ".join(f"{g}: success / collisions (by mover)" for g in groups) + " |"
    lines = [head, "|---|" + "---|" * len(groups)]
    for xv in xs:
        out = []
        for g in groups:
            rs = cells.get((g, xv), [])
            if not rs:
                out.append("—")
                continue
            ok = sum(1 for r in rs if _truthy(r["reached"]))
            hit = sum(1 for r in rs if _truthy(r["collided"]))
            mover = sum(1 for r in rs if _truthy(r["collided"]) and _truthy(r.get("collided_by_mover")))
            out.append(f"{ok}/{len(rs)} / {hit} ({mover})")
        lines.append(f"| {xv} | " + " | ".join(out) + " |")
    return "\n".join(lines)


def rate_curves(csv_path: str | Path, x: str, by: str, out_dir: Path, name: str | None = None) -> Path:
    """A sweep's success rate and collision rate against a swept field ``x`` (e.g. ``movers.0.speed``), one
    line per value of ``by`` (e.g. ``controller.model``), over everything else in the CSV. The collisions that
    were a mover's doing (``collided_by_mover``: it walked into the robot) are drawn dashed beside all."""
    matplotlib, plt = _mpl()
    rows = read_rows(csv_path)
    if not rows:
        raise SystemExit(f"error: {csv_path}: no rows")
    groups, xs, cells = _rate_groups(rows, x, by)
    numeric = all(sort_key(v)[0] == 0 for v in xs)
    pos = [float(v) for v in xs] if numeric else list(range(len(xs)))
    colours = {"circle": "#c2185b", "footprint": "#00897b", "by_height": "#8d5524"}
    fig, (ax_ok, ax_hit) = plt.subplots(1, 2, figsize=(11, 4.0), sharex=True)
    for k, g in enumerate(groups):
        c = colours.get(g, f"C{k}")
        ok, hit, mover, n = [], [], [], []
        for xv in xs:
            rs = cells.get((g, xv), [])
            n.append(len(rs))
            ok.append(100 * sum(_truthy(r["reached"]) for r in rs) / len(rs) if rs else math.nan)
            hit.append(100 * sum(_truthy(r["collided"]) for r in rs) / len(rs) if rs else math.nan)
            mover.append(
                100 * sum(_truthy(r["collided"]) and _truthy(r.get("collided_by_mover")) for r in rs) / len(rs)
                if rs
                else math.nan
            )
        dx = (k - (len(groups) - 1) / 2) * 0.012 * (max(pos) - min(pos) if len(pos) > 1 else 1)  # no overdraw
        px = [p + dx for p in pos]
        ax_ok.plot(px, ok, "o-", color=c, label=f"{by}={g}", linewidth=1.6)
        ax_hit.plot(px, hit, "o-", color=c, label=f"{g}: all collisions", linewidth=1.6)
        ax_hit.plot(px, mover, "x--", color=c, label=f"{g}: a mover walked into it", linewidth=1.0)
    counts = sorted({len(v) for v in cells.values()})
    per = f"{counts[0]}" if len(counts) == 1 else f"{counts[0]}-{counts[-1]}"
    for ax, what in ((ax_ok, "success (reached the goal), %"), (ax_hit, "collisions, %")):
        ax.set_ylim(-4, 104)
        ax.set_xlabel(x)
        ax.set_ylabel(what)
        ax.grid(True, linewidth=0.3, alpha=0.5)
        if not numeric:
            ax.set_xticks(pos, xs)
    ax_ok.legend(fontsize=8, loc="best")
    ax_hit.legend(fontsize=7, loc="best")
    scenes = len({r["scene_file"] for r in rows})
    fig.suptitle(
        f"success and collisions per {by} against {x}: {len(rows)} episodes, {scenes} scene(s), {per} "
        f"per point ({Path(csv_path).name})",
        fontsize=9,
        x=0.01,
        ha="left",
    )
    fig.tight_layout()
    fname = name or f"rates_{x.split('.')[-1]}_by_{by.split('.')[-1]}.png"
    path = _save(fig, out_dir / fname)
    plt.close(fig)
    return path


# ----------------------------------------------------------------------------------------------
# CLI: playground report


def add_parser(sub: Any) -> None:
    rp = sub.add_parser(
        "report",
        help="write the paper's Fig. 6 and Fig. 7 (and a sweep heatmap) as PNG",
        description="Example: playground report --sweep results.csv --x controller.d_s --y controller.d_r",
    )
    rp.add_argument("--out", default="docs/figures", help="output folder (default: docs/figures)")
    rp.add_argument("--sweep", help="a sweep CSV: also draw a heatmap over --x and --y")
    rp.add_argument("--x", help="swept field on the heatmap's x axis (e.g. controller.d_s)")
    rp.add_argument("--y", help="swept field on the heatmap's y axis (e.g. controller.model)")
    rp.add_argument(
        "--by",
        help="with --sweep and --x: success and collisions against --x, one line per value of "
        "this field (e.g. --x movers.0.speed --by controller.model), and their table printed",
    )
    rp.add_argument("--name", help="file name of the sweep's figure (default: from the fields)")
    rp.add_argument(
        "--value",
        default="success_rate",
        help="heatmap value: success_rate (default), collision_rate, mean_rotation_deg, mean_time_s",
    )
    rp.add_argument("--no-paper", action="store_true", help="skip Fig. 6 and Fig. 7")
    rp.add_argument(
        "--scene",
        action="append",
        default=[],
        metavar="SCENE",
        help="also draw top views of these scenes (repeatable; one figure, one panel each)",
    )
    rp.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="override for the --scene top views, e.g. controller.model=footprint",
    )
    rp.add_argument("--every", type=float, default=2.0, help="seconds between robot outlines in Fig. 6")
    rp.set_defaults(func=cmd_report)


def cmd_report(args: argparse.Namespace) -> int:
    out = Path(args.out)
    written = []
    if not args.no_paper:
        written += [fig6(out, every_s=args.every), fig7(out)]
    if args.scene:
        written.append(top_views([Path(p) for p in args.scene], out, args.every, overrides=args.set))
    if args.sweep:
        if not (args.x and (args.y or args.by)):
            raise SystemExit("error: --sweep needs --x FIELD and --y FIELD (a heatmap) or --by FIELD (lines)")
        if args.y:
            written.append(heatmap(args.sweep, args.x, args.y, out, args.value, None if args.by else args.name))
        if args.by:
            written.append(rate_curves(args.sweep, args.x, args.by, out, args.name))
            print(rates_table(args.sweep, args.x, args.by))
    for p in written:
        print(f"wrote {p}")
    return 0
