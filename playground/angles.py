"""Angles: the one ``TWO_PI`` and the one wrap of the package (docs/method.md §1: angles in radians,
counter-clockwise positive, wrapped to [−π, π))."""

from __future__ import annotations

import math

import numpy as np

TWO_PI = 2.0 * math.pi


def wrap(angle_rad):
    """Wrap an angle or an array of angles to [−π, π) (numpy).

    One angle (a float) is wrapped with Python's float arithmetic and an array of float64 by a compiled loop
    when the kernels are on (playground.kernels): the same IEEE operations and the same floored modulo as
    numpy's, so the same numbers, without numpy's fixed cost per call."""
    from . import kernels  # (angles is imported first of all: kernels imports nothing of the package)

    if kernels.enabled():
        t = type(angle_rad)
        if t is float or t is np.float64:
            return np.float64((angle_rad + math.pi) % TWO_PI - math.pi)
        if t is np.ndarray and angle_rad.dtype == np.float64 and angle_rad.ndim == 1 and angle_rad.flags.c_contiguous:
            return kernels.get().wrap(angle_rad)
    return (np.asarray(angle_rad) + math.pi) % TWO_PI - math.pi


def wrap_angle(angle_rad: float) -> float:
    """Wrap one angle (a Python float) to [−π, π)."""
    return (angle_rad + math.pi) % TWO_PI - math.pi
