"""The jobs of a sweep: one episode each, every combination of ``--grid`` values × scenes × seeds; and
running one job, which gives exactly what ``Simulator(load_scene(path, overrides)).run().metrics()`` gives
(docs/method.md §10) turned into a CSV row (the simulator of an earlier seed of the same combination is restarted
rather than built again: :func:`job_simulator`).

A job carries the scene file's *text* (not just its path), so a cluster worker needs the package, not a copy
of the scenes (mesh assets must still resolve there). Runs are deterministic: the same job gives the same row
on any worker, except the wall-clock columns (:data:`playground.batch.results.TIMING_COLUMNS`).
"""

from __future__ import annotations

import itertools
from collections import OrderedDict
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..fileio import LARGE_TEXT, plain_mapping
from ..scene import Scene, SceneError, apply_overrides, check_scene, parse_yaml, scene_from_mapping
from .results import OVERRIDE_SEP, episode_row


@dataclass(frozen=True)
class Job:
    """One episode: a scene file (its text travels with the job), overrides in the order applied, a seed
    (``None``: the scene's own ``sim.seed``)."""

    scene_file: str  # as written in the CSV key
    path: str  # absolute path: error messages, and where relative mesh paths resolve
    text: str
    overrides: tuple[str, ...]
    seed: int | None

    @property
    def combination(self) -> tuple[str, str, tuple[str, ...]]:
        """(path, text, overrides): what the jobs of one combination share, whatever their seeds."""
        return (self.path, self.text, self.overrides)

    @property
    def overrides_text(self) -> str:
        return OVERRIDE_SEP.join(self.overrides)

    def key(self, seed: int) -> tuple[str, str, str]:
        return (self.scene_file, self.overrides_text, str(seed))


def parse_grid(items: list[str]) -> list[tuple[str, list[str]]]:
    """``["controller.d_s=0.1,0.2", ...]`` → ``[("controller.d_s", ["0.1", "0.2"]), ...]``."""
    out: list[tuple[str, list[str]]] = []
    for item in items:
        if "=" not in item:
            raise SceneError(None, f"--grid {item}", "expected --grid FIELD.PATH=V1,V2,... e.g. controller.d_s=0.1,0.2")
        field, values_text = item.split("=", 1)
        field = field.strip()
        values = [v.strip() for v in values_text.split(",")]
        if not field or any(not v for v in values):
            raise SceneError(None, f"--grid {item}", "expected a field path and a comma-separated list of values")
        if any(OVERRIDE_SEP in v for v in values):
            raise SceneError(None, f"--grid {item}", f"values may not contain {OVERRIDE_SEP!r}")
        if any(field == f for f, _ in out):
            raise SceneError(None, f"--grid {item}", f"{field} is given twice")
        out.append((field, values))
    return out


def expand_scenes(items: Iterable[str | Path]) -> list[Path]:
    """Scene files; a folder stands for the ``*.yaml`` files in it (sorted). A name that is neither a file nor a
    folder here is a bundled scene (``paper_situation_c``) or bundled folder (``suite``, ``cylinder_fields``)."""
    from ..resources import bundled_scenes_dir, find_scene

    out: list[Path] = []
    for item in items:
        path = Path(item)
        if not path.exists() and not path.is_absolute() and (bundled_scenes_dir() / path).is_dir():
            path = bundled_scenes_dir() / path
        if path.is_dir():
            found = sorted(path.glob("*.yaml")) + sorted(path.glob("*.yml"))
            if not found:
                raise SceneError(path, "", "expected scene files (*.yaml) in this folder, found none")
            out += found
        else:
            out.append(path if path.is_file() else find_scene(path))
    return out


def _scene_key(path: Path) -> str:
    """The scene file as written in the key: relative to the working folder when inside it."""
    absolute = path.resolve()
    try:
        return absolute.relative_to(Path.cwd().resolve()).as_posix()
    except ValueError:
        return absolute.as_posix()


def _read(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise SceneError(path, "", f"cannot read the file ({e})") from None


def make_jobs(
    scenes: Iterable[str | Path],
    grid: list[tuple[str, list[str]]] | None = None,
    sets: list[str] | None = None,
    seeds: int | list[int] | None = None,
    routes: list[list[str]] | None = None,
) -> list[Job]:
    """Every combination: scenes × grid values × routes × seeds. ``sets`` are fixed overrides for every
    episode; each of ``routes`` is a list of overrides of its own (``playground.mapscene.route_overrides``: one
    route edge's start and goal). Overrides are applied in field-path order, so the key does not depend on the
    order of the flags."""
    grid = grid or []
    fixed = []
    for item in sets or []:
        if "=" not in item:
            raise SceneError(None, f"--set {item}", "expected --set FIELD.PATH=VALUE")
        field, value = item.split("=", 1)
        fixed.append((field.strip(), value.strip()))
    fields = [f for f, _ in fixed] + [f for f, _ in grid]
    repeated = {f for f in fields if fields.count(f) > 1}
    if repeated:
        raise SceneError(None, ", ".join(sorted(repeated)), "is given more than once (in --set and --grid)")
    if isinstance(seeds, int):
        if seeds < 1:
            raise SceneError(None, "--seeds", f"expected at least 1, got {seeds}")
        seed_list: list[int | None] = list(range(seeds))
    elif seeds is None:
        seed_list = [None]
    else:
        seed_list = list(seeds)
    files = [(path, _read(path)) for path in expand_scenes(scenes)]
    route_pairs = [[tuple(part.strip() for part in o.split("=", 1)) for o in route] for route in routes or [[]]]
    clash = {f for route in route_pairs for f, _ in route} & set(fields)
    if clash:
        raise SceneError(None, ", ".join(sorted(clash)), "is set by --routes and by --set or --grid")
    combinations = []
    for combination in itertools.product(*[[(f, v) for v in values] for f, values in grid]):
        for route in route_pairs:
            ordered = sorted(fixed + list(combination) + route, key=lambda fv: fv[0])
            combinations.append(tuple(f"{f}={v}" for f, v in ordered))
    # seeds outermost, scenes innermost: every stretch of the run is a sample of the whole sweep, so the
    # progress bar's ETA is fair early on and an interrupted sweep has covered every scene and value
    return [
        Job(_scene_key(path), str(path.resolve()), text, overrides, seed)
        for seed in seed_list
        for overrides in combinations
        for path, text in files
    ]


# ----------------------------------------------------------------------------------------------
# Running a job (in a worker process, a Dask worker or this process)


_SCENES: dict[tuple[str, str, tuple[str, ...]], Scene] = {}


def job_scene(job: Job) -> Scene:
    """The scene of a job, as ``load_scene(path, overrides)`` would give it, from the text carried by the job
    (cached per process: the seeds of one combination share it)."""
    cache_key = job.combination
    scene = _SCENES.get(cache_key)
    if scene is None:
        path = Path(job.path)
        # a large file (an imported map) with overrides: a plain copy (errors then name fields, not lines)
        large = job.overrides and len(job.text) >= LARGE_TEXT
        raw = plain_mapping(job.text, path) if large else parse_yaml(job.text, path)
        if job.overrides:
            apply_overrides(raw, list(job.overrides), path)
        scene = scene_from_mapping(raw, path, path.parent)
        check_scene(scene)
        if len(_SCENES) > 256:
            _SCENES.clear()
        _SCENES[cache_key] = scene
    if job.seed is not None and job.seed != scene.sim.seed:
        scene = scene.with_params(sim={"seed": job.seed})
    return scene


#: per process, the simulators of the latest (scene file, overrides) combinations: the seeds of one combination
#: differ in ``sim.seed`` alone, so the world, the robot's model and the sensors built for one seed serve the next
_SIMULATORS: OrderedDict[tuple[str, str, tuple[str, ...]], Any] = OrderedDict()
_KEEP_SIMULATORS = 32  # a sweep cycles through its combinations seed after seed (make_jobs' order)
#: the kept simulators' sensor segments together at most (a simulator holds about 0.45 kB a segment: 130 MB for
#: this many; a paper scene has a few dozen segments, the Nav2 depot 7,600, a 4,000² cell map 285,000)
_KEEP_SEGMENTS = 300_000


def _segments(sim: Any) -> int:
    return len(sim.lrf_array.segments)


def job_simulator(job: Job, scene: Scene) -> Any:
    """A simulator at the start of the job's episode: the combination's simulator of an earlier seed, given the
    new seed and restarted (``Simulator.set_scene``, then ``reset``: geometry unchanged, every state of the
    episode and the controller made anew, docs/batch.md), else a new one. Either gives the same episode. The
    simulators kept are the latest ones, within :data:`_KEEP_SIMULATORS` and :data:`_KEEP_SEGMENTS` (a large
    map's, then, alone: a route sweep, whose every edge is a combination of its own, holds one at a time)."""
    from ..sim import Simulator

    key = job.combination
    sim = _SIMULATORS.pop(key, None)
    if sim is None:
        # a large one kept is let go before a new one is built, so that two are never held at once
        for k in [k for k, s in _SIMULATORS.items() if _segments(s) > _KEEP_SEGMENTS // 4]:
            del _SIMULATORS[k]
        sim = Simulator(scene)
    else:
        sim.set_scene(scene)
        sim.reset()
    _SIMULATORS[key] = sim
    total = sum(_segments(s) for s in _SIMULATORS.values())
    while len(_SIMULATORS) > 1 and (len(_SIMULATORS) > _KEEP_SIMULATORS or total > _KEEP_SEGMENTS):
        total -= _segments(_SIMULATORS.popitem(last=False)[1])
    return sim


def run_job(job: Job) -> dict[str, Any]:
    """Run one episode and return its CSV row (a dict over :data:`playground.batch.results.COLUMNS`)."""
    from ..malloc_tuning import keep_freed_memory

    keep_freed_memory()  # once per process; a Dask worker was not started by our command line
    scene = job_scene(job)
    return episode_row(job, scene, job_simulator(job, scene).run().metrics())
