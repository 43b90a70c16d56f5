"""The compiled hot path (docs/method.md §13): numba kernels for the LRF cast, the obstacle PMF, L_a, the turning
limit and the 3-D ground truth.

The numpy functions in :mod:`playground.fpm`, :mod:`playground.sensors` and :mod:`playground.world` stay the
readable statement of each equation and the reference: every kernel here computes the same floating-point
operations in the same order (tests/test_kernels.py checks them against each other on random inputs and whole
scenes). The transcendental functions a step needs in bulk (the notches' β and w) are left to numpy on the
arrays a kernel returns, so both paths take them from the same implementation.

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
from contextlib import contextmanager
from pathlib import Path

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


def _announce() -> None:
    print(
        f"fpm-playground: compiling the numba kernels (once, some seconds; cached in {cache_dir()})",
        file=sys.stderr,
        flush=True,
    )


__all__ = ["MODES", "cache_dir", "enabled", "get", "mode", "set_mode", "using"]
