"""Keep freed memory in the process instead of handing it back to the OS after every step.

A simulator step allocates and frees numpy temporaries of tens of kilobytes. glibc's malloc, by default,
gives the top of its heap back to the OS whenever more than 128 kB of it is free, so the next step touches
fresh pages again: about 5-7 page faults a step on the paper scenes. On this project's VMs a page fault is
costly, and most so when both cores are busy (a sweep), so the entry points that run many steps (the command
line, the sweep's workers, the benchmarks) call :func:`keep_freed_memory` once. It changes no result, only
where freed memory waits; the process keeps at most 64 MB of free heap.

The core does not call it on import: a library has no business changing its host process's allocator.
"""

from __future__ import annotations

import ctypes
import ctypes.util

M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3  # glibc's <malloc.h>
_done = False


def keep_freed_memory(trim_threshold_bytes: int = 64 << 20, mmap_threshold_bytes: int = 32 << 20) -> bool:
    """Let glibc trim its heap only when ``trim_threshold_bytes`` are free at the top (glibc's own: 128 kB), and
    take blocks up to ``mmap_threshold_bytes`` from the heap (setting the first fixes glibc's adaptive
    mmap threshold at 128 kB, so every larger array would be a fresh mapping, faulted in anew).

    Idempotent; returns whether the setting is in force (False where the C library has no ``mallopt``,
    e.g. macOS: nothing changes there)."""
    global _done
    if _done:
        return True
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        mallopt = libc.mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
    mallopt.restype = ctypes.c_int
    _done = (
        mallopt(M_TRIM_THRESHOLD, int(trim_threshold_bytes)) == 1
        and mallopt(M_MMAP_THRESHOLD, int(mmap_threshold_bytes)) == 1
    )
    return _done
