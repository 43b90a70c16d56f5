"""playground.malloc_tuning: freed numpy temporaries stay in the process instead of being faulted in again."""

from __future__ import annotations

import subprocess
import sys

import pytest

SNIPPET = r"""
import resource, sys
import numpy as np
if sys.argv[1] == "keep":
    from playground.malloc_tuning import keep_freed_memory
    assert keep_freed_memory() and keep_freed_memory()  # in force, and idempotent
for _ in range(3):
    big, small = np.ones(60_000), [np.ones(5_000) for _ in range(40)]
    del big, small
r0 = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for _ in range(200):  # like a step: one array above 128 kB and many of tens of kB, all freed again
    big, small = np.ones(60_000), [np.ones(5_000) for _ in range(40)]
    del big, small
print(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - r0)
"""


def _faults(mode: str) -> int:
    out = subprocess.run([sys.executable, "-c", SNIPPET, mode], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    return int(out.stdout)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's mallopt")
def test_freed_memory_is_reused_without_page_faults() -> None:
    default, kept = _faults("default"), _faults("keep")
    assert default > 10_000  # glibc gives the memory back and faults it in again, 200 times over
    assert kept < 1_000
