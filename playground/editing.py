"""Scene editing: edit a scene file's YAML in place, validate every edit, undo/redo, save atomically.

A :class:`SceneDocument` holds the ruamel round-trip mapping of one scene file (so the user's comments, key
order and flow style survive), the file it is saved to and the validated :class:`Scene`. Every edit is made
on a copy of the mapping and validated like a loaded file (``scene_from_mapping`` + ``check_scene``); it is
committed only if valid, otherwise a :class:`SceneError` says why and nothing changes. No viser in here.
"""

from __future__ import annotations

import copy
import math
import os
import threading
from collections import deque
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ruamel.yaml.comments import CommentedMap, CommentedSeq

from .fileio import atomic_write, dump_yaml, parse_yaml, read_scene_mapping
from .resources import SCENE_SUFFIXES, is_bundled, list_assets, save_folder_for, user_scenes_dir
from .scene import Scene, SceneError, apply_overrides, check_scene, scene_from_mapping

DECIMALS = 4
_SAVE_LOCK = threading.Lock()  # one save at a time in this process: two saves never interleave


def _num(v: Any) -> float:
    """A number as written to the file: rounded to DECIMALS places (no -0.0)."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise TypeError(f"expected a number, got {v!r}")
    r = round(float(v), DECIMALS)
    return 0.0 if r == 0 else r


def _flow_seq(values) -> CommentedSeq:
    s = CommentedSeq(_num(v) for v in values)
    s.fa.set_flow_style()
    return s


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _seq(values, flow: bool | None = None) -> CommentedSeq:
    """A (nested) list of numbers as YAML: a list of numbers in flow style (``[x, y]``), a list of lists in
    ``flow`` style (default: flow when short, like a box; block, one point a line, like an imported map)."""
    values = list(values)
    if all(_is_number(v) for v in values):
        return _flow_seq(values)
    s = CommentedSeq(_seq(v) for v in values)
    if flow if flow is not None else len(values) <= 8:
        s.fa.set_flow_style()
    else:
        s.fa.set_block_style()
    return s


_PLACEMENT = ("x", "y", "yaw_deg", "z_min", "height")


def _put(item: CommentedMap, key: str, value: Any) -> None:
    """Set one key of an obstacle: in place if it is there; a new placement key (x, y, yaw_deg, z_min, height)
    goes before a polygon's point list rather than after its hundreds of points."""
    if key in item or key not in _PLACEMENT:
        item[key] = value
        return
    keys = list(item.keys())
    for big in ("polygon", "holes"):
        if big in keys:
            item.insert(keys.index(big), key, value)
            return
    item[key] = value


def _flow_map(items: dict) -> CommentedMap:
    m = CommentedMap(items)
    m.fa.set_flow_style()
    return m


def _yaml_text(value: Any) -> str:
    """A Python value as the YAML text ``apply_overrides`` reads back."""
    if isinstance(value, str):
        return value
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(_num(value)) if isinstance(value, float) else str(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml_text(v) for v in value) + "]"
    raise SceneError(None, "", f"cannot write {value!r} as a YAML value")


def safe_scene_path(name: str, scenes_dir: Path) -> Path:
    """``name`` as a file directly in ``scenes_dir``: a plain file name ending in .yaml/.yml (".yaml" is
    appended when there is no suffix); ``..``, separators, absolute paths and hidden names are refused."""
    where = "file name"
    if not isinstance(name, str) or not name.strip():
        raise SceneError(None, where, "expected a file name such as my_scene.yaml, got nothing")
    name = name.strip()
    seps = {"/", "\\", os.sep} | ({os.altsep} if os.altsep else set())
    if any(s in name for s in seps) or "\x00" in name or Path(name).is_absolute() or Path(name).drive:
        raise SceneError(None, where, f"expected a plain file name inside scenes/ (no folders), got {name!r}")
    if name in (".", "..") or name.startswith("."):
        raise SceneError(None, where, f"expected a file name that does not start with '.', got {name!r}")
    suffix = Path(name).suffix
    if not suffix:
        name += ".yaml"
    elif suffix.lower() not in SCENE_SUFFIXES:
        raise SceneError(None, where, f"expected a name ending in .yaml or .yml, got {name!r}")
    folder = Path(scenes_dir).resolve()
    path = folder / name
    if path.parent != folder:  # belt and braces: nothing above can get out, but never write outside
        raise SceneError(None, where, f"expected a file inside {folder}, got {name!r}")
    return path


Listener = Callable[["SceneDocument", str], None]


class SceneDocument:
    """One scene being edited. Thread-safe; ``on_change`` listeners get ``(doc, what)`` after every committed
    change (``what``: the edit's name, ``undo``, ``redo``, ``load``, ``save``) so a web app can update every tab."""

    def __init__(
        self, mapping: Any, path: str | Path | None = None, scenes_dir: str | Path | None = None, history: int = 100
    ):
        #: where ``save as`` and uploads write; never inside the installed package
        self.scenes_dir = Path(scenes_dir) if scenes_dir is not None else user_scenes_dir()
        self.path = Path(path).resolve() if path is not None else None
        self.lock = threading.RLock()
        self.scene = self._validate(mapping, self.path)
        self.text = self._dump(mapping)  # the content; every edit starts from a fresh parse of it
        self.revision = 0  # bumps on every change of the content
        self.saved_revision = 0 if self.path is not None and self.path.exists() else -1
        self.on_change: list[Listener] = []
        self._undo: deque[tuple[str, Scene]] = deque(maxlen=history)
        self._redo: deque[tuple[str, Scene]] = deque(maxlen=history)

    @classmethod
    def open(cls, path: str | Path, scenes_dir: str | Path | None = None, **kw) -> SceneDocument:
        """Read a scene file (SceneError if it is not a valid scene). New files go next to it, or, for a
        bundled scene, into the same sub-folder of ``./scenes/`` in the working folder."""
        path = Path(path)
        return cls(
            read_scene_mapping(path), path, scenes_dir if scenes_dir is not None else save_folder_for(path), **kw
        )

    # ------------------------------------------------------------------ views
    @property
    def file_label(self) -> str:
        return str(self.path) if self.path is not None else "<unsaved scene>"

    @property
    def dirty(self) -> bool:
        return self.revision != self.saved_revision

    @property
    def can_undo(self) -> bool:
        return bool(self._undo)

    @property
    def can_redo(self) -> bool:
        return bool(self._redo)

    def obstacle_names(self) -> list[str]:
        return [o.name for o in self.scene.obstacles]

    def editable_obstacle_names(self) -> list[str]:
        """The obstacles written in the scene itself (not the polygons of a ``polygons: FILE`` entry)."""
        return [o.name for o in self.scene.obstacles if o.source is None]

    def mover_names(self) -> list[str]:
        return [m.name for m in self.scene.movers]

    def to_yaml(self) -> str:
        """The scene as YAML text (what ``save`` writes, what a download gets)."""
        return self.text

    @property
    def mapping(self) -> Any:
        """A fresh round-trip mapping of the content (editing it changes nothing here)."""
        return parse_yaml(self.text, self.file_label)

    @staticmethod
    def _dump(mapping: Any) -> str:
        # ruamel's dump is exact only for a freshly parsed (then edited) mapping: a deep copy of one, or a
        # second dump, can move comments. So the text is the document's state, parsed anew for each edit.
        return dump_yaml(mapping)

    # ------------------------------------------------------------------ the edit machinery
    def _validate(self, mapping: Any, path: Path | None) -> Scene:
        file = path if path is not None else "<scene>"
        base = path.parent if path is not None else self.scenes_dir
        scene = scene_from_mapping(mapping, file, base)
        check_scene(scene)
        return scene

    def _commit(self, mapping: Any, scene: Scene, what: str, path: Path | None = None) -> None:
        text = self._dump(mapping)
        self._undo.append((self.text, self.scene))
        self._redo.clear()
        self.text, self.scene = text, scene
        if path is not None:
            self.path = path
        self.revision += 1
        self._notify(what)

    def _notify(self, what: str) -> None:
        for fn in list(self.on_change):
            fn(self, what)

    def _edit(self, what: str, change: Callable[[Any], Any], field: str = "") -> Any:
        """Apply ``change`` to a copy of the mapping; commit it if the result is a valid scene."""
        with self.lock:
            new = self.mapping
            try:
                result = change(new)
            except SceneError:
                raise
            except (TypeError, ValueError) as e:  # e.g. a text where a number belongs
                raise self._fail(field or what, str(e)) from None
            scene = self._validate(new, self.path)
            self._commit(new, scene, what)
            return result

    def _fail(self, field_path: str, message: str) -> SceneError:
        return SceneError(self.file_label, field_path, message)

    def _obstacles(self, m: Any) -> CommentedSeq:
        obs = m.get("obstacles")
        if obs is None:
            obs = m["obstacles"] = CommentedSeq()
        if not isinstance(obs, list):
            raise self._fail("obstacles", "expected a list of obstacles")
        return obs

    def _find(self, m: Any, name: str) -> tuple[int, Any]:
        for i, item in enumerate(self._obstacles(m)):
            if isinstance(item, dict) and item.get("name") == name:
                return i, item
        spec = next((o for o in self.scene.obstacles if o.name == name), None)
        if spec is not None and spec.source is not None:
            raise self._fail(
                f"obstacles.{name}",
                f"{name} is one of the polygons of {spec.source}: they change with that file (re-import the map), "
                "not in the editor",
            )
        known = ", ".join(self.obstacle_names()) or "none"
        raise self._fail(f"obstacles.{name}", f"no obstacle of that name (known: {known})")

    def _movers(self, m: Any) -> CommentedSeq:
        mv = m.get("movers")
        if mv is None:
            mv = m["movers"] = CommentedSeq()
            mv.fa.set_block_style()
        if not isinstance(mv, list):
            raise self._fail("movers", "expected a list of movers")
        return mv

    def _find_mover(self, m: Any, name: str) -> tuple[int, Any]:
        for i, item in enumerate(m.get("movers") or []):
            if isinstance(item, dict) and item.get("name") == name:
                return i, item
        known = ", ".join(self.mover_names()) or "none"
        raise self._fail(f"movers.{name}", f"no mover of that name (known: {known})")

    def _unique_name(self, m: Any, base: str) -> str:
        taken = {str(o.get("name")) for o in self._obstacles(m) if isinstance(o, dict)}
        taken |= {str(o.get("name")) for o in (m.get("movers") or []) if isinstance(o, dict)}
        if base not in taken:
            return base
        stem = base.rstrip("0123456789").rstrip("_") or base
        i = 2
        while f"{stem}_{i}" in taken:
            i += 1
        return f"{stem}_{i}"

    def _free_spot(self, item: CommentedMap, at: list[tuple[float, float]], what: str) -> str:
        """Append ``item`` to the obstacles at the first of the positions ``at`` that gives a valid scene."""
        last: SceneError | None = None
        with self.lock:
            for x, y in at:
                new = self.mapping
                obs = self._obstacles(new)
                if not obs:
                    obs.fa.set_block_style()
                flow = all(getattr(o, "fa", None) is None or o.fa.flow_style() for o in obs)
                it = copy.deepcopy(item)
                _put(it, "x", _num(x))
                _put(it, "y", _num(y))
                if flow:
                    it.fa.set_flow_style()
                else:
                    it.fa.set_block_style()
                obs.append(it)
                try:
                    scene = self._validate(new, self.path)
                except SceneError as e:
                    last = e
                    continue
                self._commit(new, scene, what)
                return str(it["name"])
        assert last is not None
        raise last

    def _candidates(self, x: float | None, y: float | None) -> list[tuple[float, float]]:
        if x is not None and y is not None:
            return [(x, y)]
        st, (gx, gy) = self.scene.robot.start, self.scene.robot.goal
        mx, my = (st.x_m + gx) / 2, (st.y_m + gy) / 2
        # the middle of the way, then beside it: a place that keeps the start and the goal free
        return [(mx, my)] + [
            (mx + dx, my + dy) for d in (1.0, 2.0, 3.0) for dx, dy in ((0, d), (0, -d), (d, 0), (-d, 0))
        ]

    # ------------------------------------------------------------------ edits
    def move_obstacle(self, name: str, x: float, y: float, yaw_deg: float | None = None) -> None:
        def change(m):
            _, item = self._find(m, name)
            _put(item, "x", _num(x))
            _put(item, "y", _num(y))  # a polygon's points stay: x, y offset them
            if yaw_deg is not None:
                _put(item, "yaw_deg", _num(yaw_deg))

        self._edit(f"move {name}", change, f"obstacles.{name}")

    def set_obstacle(self, name: str, /, **fields: Any) -> None:
        """Change fields of one obstacle: ``box=[sx, sy, sz]``, ``cylinder=[radius, height]``, ``polygon=[[x, y],
        ...]``, ``holes``, ``height`` (a polygon's), ``x``, ``y``, ``yaw_deg``, ``z_min``, ``scale``, ``mesh``,
        ``name`` (a rename). ``None`` removes the field (it takes its default)."""

        def change(m):
            _, item = self._find(m, name)
            for key, value in fields.items():
                if value is None:
                    item.pop(key, None)
                elif isinstance(value, (list, tuple)):
                    vals = list(value)
                    old = item.get(key)
                    if isinstance(old, CommentedSeq) and len(old) == len(vals) and all(map(_is_number, vals)):
                        for i, v in enumerate(vals):  # in place: keeps the list's flow style
                            old[i] = _num(v)
                    else:
                        flow = old.fa.flow_style() if isinstance(old, CommentedSeq) else None
                        item[key] = _seq(vals, flow)
                elif key in ("name", "mesh"):
                    item[key] = str(value)
                else:
                    _put(item, key, _num(value) if _is_number(value) else value)

        self._edit(f"edit {name}", change, f"obstacles.{name}")

    def add_box(
        self,
        x: float | None = None,
        y: float | None = None,
        size: tuple[float, float, float] = (0.5, 0.5, 0.8),
        yaw_deg: float = 0.0,
        z_min: float | None = None,
        name: str = "box",
    ) -> str:
        """A new box obstacle; without x, y it goes to a free spot near the middle of the way. Its name."""
        item = CommentedMap(
            [("name", self._unique_name(self.mapping, name)), ("box", _flow_seq(size)), ("x", 0.0), ("y", 0.0)]
        )
        if yaw_deg:
            item["yaw_deg"] = _num(yaw_deg)
        if z_min is not None:
            item["z_min"] = _num(z_min)
        return self._free_spot(item, self._candidates(x, y), f"add {item['name']}")

    def add_cylinder(
        self,
        x: float | None = None,
        y: float | None = None,
        radius: float = 0.25,
        height: float = 1.0,
        z_min: float | None = None,
        name: str = "cylinder",
    ) -> str:
        """A new vertical cylinder; without x, y it goes to a free spot near the middle of the way. Its name."""
        item = CommentedMap(
            [
                ("name", self._unique_name(self.mapping, name)),
                ("cylinder", _flow_seq((radius, height))),
                ("x", 0.0),
                ("y", 0.0),
            ]
        )
        if z_min is not None:
            item["z_min"] = _num(z_min)
        return self._free_spot(item, self._candidates(x, y), f"add {item['name']}")

    def add_mesh(
        self,
        asset_name: str,
        x: float | None = None,
        y: float | None = None,
        yaw_deg: float = 0.0,
        scale: float | None = None,
    ) -> str:
        """A new mesh obstacle from ``assets/`` (see :func:`list_assets`). Its name."""
        assets = list_assets()
        if asset_name not in assets:
            raise self._fail(
                "obstacles.mesh", f"expected one of the meshes in assets/ ({', '.join(assets)}), got {asset_name!r}"
            )
        base = Path(asset_name).stem
        item = CommentedMap(
            [("name", self._unique_name(self.mapping, base)), ("mesh", f"assets/{asset_name}"), ("x", 0.0), ("y", 0.0)]
        )
        if yaw_deg:
            item["yaw_deg"] = _num(yaw_deg)
        if scale is not None:
            item["scale"] = _num(scale)
        return self._free_spot(item, self._candidates(x, y), f"add {item['name']}")

    def duplicate(self, name: str) -> str:
        """A copy of an obstacle beside it (the first of a few offsets that keeps the scene valid). Its name."""
        with self.lock:
            m = self.mapping
            _, item = self._find(m, name)
            # a fresh mapping with the same fields (the original's comments stay with the original)
            new = CommentedMap(
                (k, _seq(v, v.fa.flow_style()) if isinstance(v, CommentedSeq) else v) for k, v in item.items()
            )
            new["name"] = self._unique_name(m, f"{name}_copy")
            x, y = float(item.get("x", 0.0)), float(item.get("y", 0.0))  # a polygon's default 0
            offsets = [(0.5, 0.5), (0.5, -0.5), (-0.5, 0.5), (-0.5, -0.5), (1.0, 0.0), (0.0, 1.0)]
            return self._free_spot(new, [(x + dx, y + dy) for dx, dy in offsets], f"duplicate {name}")

    def delete(self, name: str) -> None:
        def change(m):
            i, _ = self._find(m, name)
            del self._obstacles(m)[i]

        self._edit(f"delete {name}", change)

    def set_start(self, x: float, y: float, yaw_deg: float | None = None) -> None:
        def change(m):
            st = m["robot"]["start"]
            st["x"], st["y"] = _num(x), _num(y)
            if yaw_deg is not None:
                st["yaw_deg"] = _num(yaw_deg)

        self._edit("move start", change, "robot.start")

    def set_goal(self, x: float, y: float) -> None:
        def change(m):
            g = m["robot"]["goal"]
            g["x"], g["y"] = _num(x), _num(y)

        self._edit("move goal", change, "robot.goal")

    def set_field(self, path: str, value: Any) -> None:
        """Set any field by its ``--set`` path (``controller.d_s``, ``obstacles.obstacle_1.x``, ``sensors.0.range``);
        a text value is read as YAML, like ``--set``."""
        text = _yaml_text(value)
        self._edit(f"set {path}", lambda m: apply_overrides(m, [f"{path}={text}"], self.file_label))

    # ------------------------------------------------------------------ movers (people who walk)
    def add_mover(
        self,
        path: list[tuple[float, float]] | None = None,
        *,
        speed: float = 1.0,
        radius: float = 0.25,
        height: float = 1.7,
        mode: str = "once",
        start_delay: float = 0.0,
        name: str = "person",
    ) -> str:
        """A new mover (docs/scene-format.md, ``movers[i]``); without ``path``, a person walking across the
        scene in front of the robot: across the line from the start to the goal, 3 m ahead of the start (or half
        way when the goal is nearer), from 2 m on the left to 2 m on the right (the first of a few such crossings
        that gives a valid scene). Its name."""
        st, (gx, gy) = self.scene.robot.start, self.scene.robot.goal
        dx, dy = gx - st.x_m, gy - st.y_m
        d = math.hypot(dx, dy)
        ux, uy = (dx / d, dy / d) if d > 1e-9 else (math.cos(st.yaw_rad), math.sin(st.yaw_rad))
        if path is not None:
            paths = [list(path)]
        else:
            ahead = min(3.0, d / 2) if d > 1e-9 else 3.0
            paths = [
                p
                for a in (ahead, 0.75 * ahead, 1.5 * ahead, 0.5 * ahead)
                if (p := self._crossing(st.x_m + a * ux, st.y_m + a * uy, -uy, ux, radius, height))
            ]
        last: SceneError | None = None
        with self.lock:
            base = self.mapping
            mover_name = self._unique_name(base, name)
            for pts in paths:
                new = self.mapping
                item = _flow_map(
                    [
                        ("name", mover_name),
                        ("path", _seq(pts, flow=True)),
                        ("speed", _num(speed)),
                        ("radius", _num(radius)),
                        ("height", _num(height)),
                    ]
                )
                if mode != "once":
                    item["mode"] = str(mode)
                if start_delay:
                    item["start_delay"] = _num(start_delay)
                self._movers(new).append(item)
                try:
                    scene = self._validate(new, self.path)
                except SceneError as e:
                    last = e
                    continue
                self._commit(new, scene, f"add {mover_name}")
                return mover_name
        assert last is not None
        raise last

    def _crossing(
        self, cx: float, cy: float, nx: float, ny: float, radius: float, height: float, reach: float = 2.0
    ) -> list[tuple[float, float]] | None:
        """A walk across (cx, cy) along (nx, ny), from up to ``reach`` on one side to up to ``reach`` on the
        other, kept off every obstacle lower parts of which a person of ``height`` would bump into (by its
        radius and 5 cm); None if (cx, cy) itself is not free or there is less than 0.5 m of room."""
        import shapely

        from .world import World

        world = World.from_scene(self.scene)
        feet = [s.slab_footprint(0.0, height) for s in world.solids]
        feet = [f for f in feet if f is not None and not f.is_empty]
        blocked = shapely.union_all(feet).buffer(radius + 0.05) if feet else shapely.Polygon()
        if blocked.contains(shapely.Point(cx, cy)):
            return None
        ends = []
        for s in (1.0, -1.0):
            far = (cx + s * reach * nx, cy + s * reach * ny)
            seg = shapely.LineString([(cx, cy), far])
            hit = seg.intersection(blocked)
            w = reach if hit.is_empty else max(0.0, shapely.Point(cx, cy).distance(hit) - 0.01)
            ends.append((cx + s * w * nx, cy + s * w * ny, w))
        if ends[0][2] + ends[1][2] < 0.5:
            return None
        return [ends[0][:2], ends[1][:2]]

    def set_mover(self, name: str, /, **fields: Any) -> None:
        """Change fields of one mover: ``speed``, ``mode``, ``start_delay``, ``radius``, ``height``, ``seed``,
        ``turn_every``, ``path=[[x, y], ...]``, ``region=[x0, y0, x1, y1]``, ``name``; ``None`` removes the field
        (it takes its default). Validated like a loaded file: a refused value changes nothing."""

        def change(m):
            _, item = self._find_mover(m, name)
            for key, value in fields.items():
                if value is None:
                    item.pop(key, None)
                elif isinstance(value, (list, tuple)):
                    old = item.get(key)
                    flow = old.fa.flow_style() if isinstance(old, CommentedSeq) else True
                    item[key] = _seq(value, flow)
                elif isinstance(value, str) or key in ("name", "mode"):
                    item[key] = str(value)
                elif key == "seed" and _is_number(value):
                    item[key] = int(value)
                else:
                    item[key] = _num(value)

        self._edit(f"edit {name}", change, f"movers.{name}")

    def move_mover_waypoint(self, name: str, index: int, x: float, y: float) -> None:
        """Move waypoint ``index`` of a mover's path to (x, y)."""

        def change(m):
            _, item = self._find_mover(m, name)
            pts = item.get("path")
            if not isinstance(pts, list) or not -len(pts) <= index < len(pts):
                n = len(pts) if isinstance(pts, list) else 0
                raise self._fail(f"movers.{name}.path", f"no waypoint {index}: the path has {n}")
            pt = pts[index]
            if isinstance(pt, CommentedSeq) and len(pt) == 2:
                pt[0], pt[1] = _num(x), _num(y)  # in place: keeps the list's style
            else:
                pts[index] = _flow_seq((x, y))

        self._edit(f"move {name} waypoint {index}", change, f"movers.{name}.path")

    def delete_mover(self, name: str) -> None:
        def change(m):
            i, _ = self._find_mover(m, name)
            del m["movers"][i]
            if not m["movers"]:
                del m["movers"]

        self._edit(f"delete {name}", change)

    # ------------------------------------------------------------------ history
    def undo(self) -> bool:
        """Back to the scene before the last change; False if there is none."""
        return self._step(self._undo, self._redo, "undo")

    def redo(self) -> bool:
        return self._step(self._redo, self._undo, "redo")

    def _step(self, source: deque, target: deque, what: str) -> bool:
        with self.lock:
            if not source:
                return False
            text, scene = source.pop()
            target.append((self.text, self.scene))
            self.text, self.scene = text, scene
            self.revision += 1
            self._notify(what)
            return True

    # ------------------------------------------------------------------ load and save
    def from_text(self, text: str, name: str) -> None:
        """Load an uploaded file's text as this document's content, to be saved as ``name`` in the scenes
        folder. An invalid upload (or name) raises SceneError and changes nothing (on disk or here)."""
        with self.lock:
            path = safe_scene_path(name, self.scenes_dir)
            mapping = parse_yaml(text, name)
            scene = self._validate(mapping, path)
            self._commit(mapping, scene, "load", path)

    def reload(self) -> None:
        """Read the file again (after another tab or program saved it); an undoable change."""
        with self.lock:
            if self.path is None:
                raise self._fail("", "no file to reload")
            mapping = read_scene_mapping(self.path)
            self._commit(mapping, self._validate(mapping, self.path), "load")
            self.saved_revision = self.revision

    def save(self) -> Path:
        """Write the scene to its file (atomically); the path written. A bundled scene is never overwritten:
        it is saved under its own name into the scenes folder (``./scenes/`` of the working folder), and the
        document goes on with that file."""
        with self.lock:
            if self.path is None:
                raise self._fail("file name", "this scene has no file yet: use save as with a name")
            if is_bundled(self.path):
                return self.save_as(self.path.name)
            return self._write(self.path)

    def save_as(self, name: str) -> Path:
        """Write the scene as ``name`` in the scenes folder (atomically) and keep editing that file."""
        with self.lock:
            path = safe_scene_path(name, self.scenes_dir)
            scene = self._validate(self.mapping, path)  # mesh paths resolve from the new folder
            self._write(path)
            self.scene = scene
            return path

    def _write(self, path: Path) -> Path:
        text = self.to_yaml()
        try:
            with _SAVE_LOCK:
                path.parent.mkdir(parents=True, exist_ok=True)
                atomic_write(path, text)
        except OSError as e:
            raise SceneError(path, "", f"could not save the file, it is unchanged ({e.strerror or e})") from None
        self.path = path
        self.saved_revision = self.revision
        self._notify("save")
        return path


def describe_obstacle(scene: Scene, name: str) -> dict[str, Any]:
    """One obstacle in the file's units (degrees) for a GUI: kind (box, cylinder, polygon, mesh), x, y,
    yaw_deg, z_min, its shape (box / cylinder / polygon and holes / mesh and scale), and for every kind but a
    mesh its ``height`` (a box's sz, a cylinder's or a polygon's height; None for a mesh)."""
    o = next((o for o in scene.obstacles if o.name == name), None)
    if o is None:
        raise SceneError(scene.source, f"obstacles.{name}", "no obstacle of that name")
    height = {
        "box": o.box[2] if o.box is not None else None,
        "cylinder": o.cylinder[1] if o.cylinder else None,
        "polygon": o.height_m,
        "mesh": None,
    }[o.kind]
    return {
        "kind": o.kind,
        "x": o.x_m,
        "y": o.y_m,
        "yaw_deg": math.degrees(o.yaw_rad),
        "z_min": o.z_min_m,
        "box": o.box,
        "cylinder": o.cylinder,
        "radius": o.cylinder[0] if o.cylinder else None,
        "height": height,
        "polygon": o.polygon,
        "holes": o.holes,
        "scale": o.scale,
        "mesh": o.mesh,
    }


def describe_mover(scene: Scene, name: str) -> dict[str, Any]:
    """One mover in the file's units for a GUI: speed, radius, height, mode, start_delay, path (waypoints) or
    region (a random walk), seed, turn_every."""
    m = next((m for m in scene.movers if m.name == name), None)
    if m is None:
        raise SceneError(scene.source, f"movers.{name}", "no mover of that name")
    return {
        "name": m.name,
        "speed": m.speed_mps,
        "radius": m.radius_m,
        "height": m.height_m,
        "mode": m.mode,
        "start_delay": m.start_delay_s,
        "path": m.path,
        "region": m.region,
        "seed": m.seed,
        "turn_every": m.turn_every_s,
    }
