"""The compiled hot path (docs/method.md §13): numba kernels for the LRF cast, the memory, the whole control step
(obstacle PMF, L_a, the turning limit, the small PMFs, the acceleration limits) and the 3-D ground truth.

The numpy functions in :mod:`playground.fpm`, :mod:`playground.sensors`, :mod:`playground.memory` and
:mod:`playground.world` stay the readable statement of each equation and the reference: every kernel gives the
same numbers (tests/test_kernels.py checks them against each other on random inputs and whole scenes). Where a
kernel needs no arctangent to be exact (the notches' ends, the motion test's bearings), it guesses with a
polynomial and decides near a boundary exactly, as docs/method.md §13 explains.

``FPM_PLAYGROUND_KERNELS=numpy`` runs the numpy reference instead (``compiled``, the default, runs these). numba
is imported, and the kernels compiled (or loaded from numba's cache), on the first use, not on import of the
package. The cache lives in ``$NUMBA_CACHE_DIR`` when the user set it, else under the user's cache directory
(``~/.cache/fpm-playground/numba``), so it works when the package is installed read-only; when nothing is cached
yet, one line on stderr says that the kernels are being compiled.
"""

from __future__ import annotations

import os
import sys
import threading
from collections.abc import Sequence
from contextlib import contextmanager
from pathlib import Path

import numpy as np

MODES = ("compiled", "numpy")
_ENV = "FPM_PLAYGROUND_KERNELS"


def _mode_from_env() -> str:
    m = os.environ.get(_ENV, "compiled").strip().lower() or "compiled"
    if m not in MODES:
        raise ValueError(f"{_ENV}={m!r}: expected one of {', '.join(MODES)}")
    return m


_mode = _mode_from_env()
_lock = threading.Lock()
_k = None  # the module of compiled kernels, once loaded


def mode() -> str:
    return _mode


def enabled() -> bool:
    """Whether the compiled kernels run (else the numpy reference)."""
    return _mode == "compiled"


def set_mode(m: str) -> None:
    global _mode
    if m not in MODES:
        raise ValueError(f"kernel mode {m!r}: expected one of {', '.join(MODES)}")
    _mode = m


@contextmanager
def using(m: str):
    """Run a block with the given kernel mode (tests: the numpy reference next to the compiled path)."""
    old = _mode
    set_mode(m)
    try:
        yield
    finally:
        set_mode(old)


def cache_dir() -> Path:
    """Where numba keeps the compiled kernels: $NUMBA_CACHE_DIR if set, else the user's cache directory."""
    env = os.environ.get("NUMBA_CACHE_DIR")
    if env:
        return Path(env)
    base = (
        os.environ.get("XDG_CACHE_HOME")
        or (os.environ.get("LOCALAPPDATA") if sys.platform == "win32" else None)
        or str(Path.home() / ".cache")
    )
    return Path(base) / "fpm-playground" / "numba"


def get():
    """The compiled kernels (:mod:`playground._kernels_nb`), compiled or loaded from the cache on first use."""
    global _k
    if _k is None:
        with _lock:
            if _k is None:
                os.environ.setdefault("NUMBA_CACHE_DIR", str(cache_dir()))
                import numba.core.config as nb_config

                if not nb_config.CACHE_DIR:  # numba was imported before the variable was set
                    nb_config.CACHE_DIR = os.environ["NUMBA_CACHE_DIR"]
                from . import _kernels_nb

                _kernels_nb.warm_up(announce=_announce)
                _k = _kernels_nb
    return _k


def pack(arrays: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Arrays that stay the same from one compiled call to the next (a scene's, a model's) as three buffers, for one
    argument per kind instead of one per array: unboxing each array a compiled call takes costs 0.1–0.2 µs
    (docs/method.md §13). Returns (float64, int64, bool): each array's elements go, in C order, into the buffer of
    its kind (floats, integers, booleans), and the int64 buffer starts with a table of three entries per array, in
    the order given: where its elements start in their buffer, its rows and its columns (a 1-D array: its length
    and 1). The kernels read them back as views (``_kernels_nb._view1``, ``_view2``), by position."""
    n = len(arrays)
    table = np.zeros((n, 3), dtype=np.int64)
    parts: dict[str, list[np.ndarray]] = {"f": [], "i": [], "b": []}
    used = {"f": 0, "i": 3 * n, "b": 0}
    for j, a in enumerate(arrays):
        a = np.asarray(a)
        if a.ndim not in (1, 2):
            raise ValueError(f"kernels.pack: array {j} has {a.ndim} dimensions, expected 1 or 2")
        kind = {"f": "f", "i": "i", "u": "i", "b": "b"}.get(a.dtype.kind)
        if kind is None:
            raise ValueError(f"kernels.pack: array {j} is of dtype {a.dtype}, expected floats, integers or booleans")
        table[j] = used[kind], a.shape[0], a.shape[1] if a.ndim == 2 else 1
        parts[kind].append(a.ravel())
        used[kind] += a.size
    floats = np.concatenate([np.empty(0), *parts["f"]]).astype(np.float64)
    ints = np.concatenate([table.ravel(), *parts["i"]]).astype(np.int64)
    bools = np.concatenate([np.empty(0, dtype=bool), *parts["b"]]).astype(np.bool_)
    return floats, ints, bools


def _announce() -> None:
    print(
        f"fpm-playground: compiling the numba kernels (once, some seconds; cached in {cache_dir()})",
        file=sys.stderr,
        flush=True,
    )


__all__ = ["MODES", "cache_dir", "enabled", "get", "mode", "pack", "set_mode", "using"]
