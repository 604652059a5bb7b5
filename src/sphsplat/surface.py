"""A substrate's surface as a polyline ``[x, height]``: its height anywhere and its roughness.

Shared by the scene builder (which measures the roughness it built) and the
postprocessing (which measures penetration and pores against the same line).
"""

from __future__ import annotations

import numpy as np


def check_polyline(polyline: np.ndarray) -> np.ndarray:
    line = np.asarray(polyline, dtype=float)
    if line.ndim != 2 or line.shape[1] != 2 or len(line) < 2:
        raise ValueError(f"surface polyline must be (M>=2, 2) [x, height] points, got {line.shape}")
    if np.any(np.diff(line[:, 0]) < 0):
        raise ValueError("surface polyline x must be non-decreasing")
    return line


def surface_height(polyline: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Height of the surface polyline at ``x`` (linear interpolation, constant beyond the ends)."""
    line = check_polyline(polyline)
    return np.interp(x, line[:, 0], line[:, 1])


def measured_Ra(polyline: np.ndarray) -> float:
    """Arithmetic mean roughness of a surface polyline, in the polyline's length unit.

    With the polyline read as the piecewise-linear profile ``h(x)`` over
    ``[x0, x1]``, ``L = x1 - x0``: mean line ``m = (1/L) * integral h dx`` and
    ``Ra = (1/L) * integral |h - m| dx``. Both integrals are exact for the
    polyline (trapezoid rule; a segment crossing the mean line is split at the
    crossing); vertical steps have zero width and contribute nothing.
    Analytic values: sine of amplitude A -> 2A/pi, square wave +-A -> A,
    triangle wave +-A -> A/2.
    """
    line = check_polyline(polyline)
    x, h = line[:, 0], line[:, 1]
    dx = np.diff(x)
    length = x[-1] - x[0]
    if not length > 0:
        raise ValueError("surface polyline has zero horizontal extent")
    mean = np.sum(0.5 * (h[:-1] + h[1:]) * dx) / length
    d0, d1 = np.abs(h[:-1] - mean), np.abs(h[1:] - mean)
    crossing = (h[:-1] - mean) * (h[1:] - mean) < 0
    # |h - m| is linear on a segment without crossing; with a crossing it is two
    # triangles of total area (d0^2 + d1^2) / (2 (d0 + d1)) * dx.
    per_dx = np.where(
        crossing,
        np.divide(d0**2 + d1**2, 2.0 * (d0 + d1), out=np.zeros_like(d0), where=crossing),
        0.5 * (d0 + d1),
    )
    return float(np.sum(per_dx * dx) / length)
