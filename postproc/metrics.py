"""Splat metrics: pure functions on particle and polyline arrays (no file I/O).

Conventions: positions are (N, 3) arrays in m (z = 0 in 2D); ``vertical_axis``
is the coordinate index opposite to gravity (1 in 2D, 2 in 3D); the
``horizontal_axes`` span the substrate plane ((0,) in 2D, (0, 1) in 3D). A
surface polyline is an (M, 2) array of ``[x, height]`` points with x
non-decreasing (a repeated x is a vertical step); it describes a profile that
varies along x only (in 3D it is extruded along y).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_array
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

#: Default link length of :func:`find_pieces`, in units of the particle spacing.
LINK_FACTOR = 1.5
#: Oxide "front" threshold of :func:`oxide_front_fraction`, fraction of the spread radius.
FRONT_FACTOR = 0.8
#: Penetration depth threshold of :func:`penetrated_mask`, in units of the spacing.
PENETRATION_FACTOR = 0.5
#: Pore grid: sample spacing = spacing / PORE_GRID_DIVISIONS.
PORE_GRID_DIVISIONS = 5
#: Pore samples closer than this times wall_r0 to the surface are not counted.
PORE_WALL_EXCLUSION = 0.5
#: A pore sample is filled if a fluid particle is within this times the spacing.
PORE_FILL_RADIUS = 1.0


def fluid_mask(types: np.ndarray, fluid_types: Sequence[int]) -> np.ndarray:
    """Boolean mask of the particles whose type is one of ``fluid_types``."""
    return np.isin(types, np.asarray(fluid_types))


@dataclass(frozen=True)
class Pieces:
    """Connected pieces of a particle set.

    Attributes:
        labels: (N,) piece index per particle; 0 is the largest piece, then
            by decreasing size (ties: piece containing the lower particle index first).
        sizes: (K,) particle count of each piece, descending.
    """

    labels: np.ndarray
    sizes: np.ndarray

    @property
    def count(self) -> int:
        """Number of pieces (``fragments``); 0 for an empty set."""
        return int(self.sizes.size)

    @property
    def largest(self) -> np.ndarray:
        """(N,) mask of the largest piece (the splat); all False for an empty set."""
        return self.labels == 0


def find_pieces(pos: np.ndarray, link: float) -> Pieces:
    """Split particles into connected pieces.

    Two particles are linked when their distance is at most ``link`` (use
    ``LINK_FACTOR * spacing``); a piece is a connected component of that graph,
    so an isolated particle is a piece of its own.
    """
    pos = np.asarray(pos, dtype=float)
    n = len(pos)
    if not link > 0:
        raise ValueError(f"link length must be positive, got {link!r}")
    if n == 0:
        return Pieces(np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64))
    pairs = cKDTree(pos).query_pairs(r=link, output_type="ndarray")
    graph = coo_array((np.ones(len(pairs), dtype=np.int8), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, raw = connected_components(graph, directed=False)
    counts = np.bincount(raw)
    # connected_components numbers pieces by their lowest particle index, so a
    # stable sort by decreasing size breaks ties towards the lower index.
    order = np.argsort(-counts, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(order.size)
    return Pieces(labels=rank[raw], sizes=counts[order])


def horizontal_distance(
    pos: np.ndarray, center: Sequence[float], horizontal_axes: Sequence[int]
) -> np.ndarray:
    """Distance of each particle from the vertical impact axis through ``center``.

    2D: ``|x - xc|``; 3D (vertical z): ``sqrt((x - xc)^2 + (y - yc)^2)``.
    """
    axes = list(horizontal_axes)
    delta = np.asarray(pos, dtype=float)[:, axes] - np.asarray(center, dtype=float)[axes]
    return np.sqrt(np.sum(delta * delta, axis=1))


def spread_radius(
    splat_pos: np.ndarray, center: Sequence[float], horizontal_axes: Sequence[int]
) -> float:
    """Spread radius: max horizontal distance of the splat particle centres from the impact axis.

    Pass the positions of the splat only (the largest piece, see
    :func:`find_pieces`), so detached fragments do not count. No half spacing
    is added. NaN for an empty splat.
    """
    if len(splat_pos) == 0:
        return float("nan")
    return float(horizontal_distance(splat_pos, center, horizontal_axes).max())


def oxide_front_fraction(
    splat_pos: np.ndarray,
    splat_is_oxide: np.ndarray,
    center: Sequence[float],
    horizontal_axes: Sequence[int],
    radius: float,
    front: float = FRONT_FACTOR,
) -> float:
    """Share of the splat's oxide particles lying at the spreading front.

    ``count(oxide in splat with horizontal distance > front * radius) /
    count(oxide in splat)``, with ``radius`` the spread radius. NaN when the
    splat holds no oxide.
    """
    splat_is_oxide = np.asarray(splat_is_oxide, dtype=bool)
    n_oxide = int(splat_is_oxide.sum())
    if n_oxide == 0:
        return float("nan")
    dist = horizontal_distance(np.asarray(splat_pos)[splat_is_oxide], center, horizontal_axes)
    return float(np.count_nonzero(dist > front * radius) / n_oxide)


def density_variation(rho: np.ndarray, rho0: float) -> float:
    """``max |rho / rho0 - 1|`` over the given densities; NaN if there are none."""
    rho = np.asarray(rho, dtype=float)
    if rho.size == 0:
        return float("nan")
    return float(np.max(np.abs(rho / rho0 - 1.0)))


def _check_polyline(polyline: np.ndarray) -> np.ndarray:
    line = np.asarray(polyline, dtype=float)
    if line.ndim != 2 or line.shape[1] != 2 or len(line) < 2:
        raise ValueError(f"surface polyline must be (M>=2, 2) [x, height] points, got {line.shape}")
    if np.any(np.diff(line[:, 0]) < 0):
        raise ValueError("surface polyline x must be non-decreasing")
    return line


def surface_height(polyline: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Height of the surface polyline at ``x`` (linear interpolation, constant beyond the ends)."""
    line = _check_polyline(polyline)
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
    line = _check_polyline(polyline)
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


def penetrated_mask(
    fluid_pos: np.ndarray,
    polyline: np.ndarray,
    vertical_axis: int,
    spacing: float,
    depth: float = PENETRATION_FACTOR,
) -> np.ndarray:
    """Mask of fluid particles that went through the substrate.

    A particle is penetrated when its vertical coordinate is below the surface
    height at its x (:func:`surface_height`) by more than ``depth * spacing``.
    """
    fluid_pos = np.asarray(fluid_pos, dtype=float)
    floor = surface_height(polyline, fluid_pos[:, 0]) - depth * spacing
    return fluid_pos[:, vertical_axis] < floor


def _near_polyline(points: np.ndarray, line: np.ndarray, cutoff: float) -> np.ndarray:
    """Mask of ``points`` (P, 2) closer than ``cutoff`` to any segment of ``line``."""
    a, b = line[:-1], line[1:]
    # Only segments whose x range comes within the cutoff of the points matter.
    keep = (np.maximum(a[:, 0], b[:, 0]) >= points[:, 0].min() - cutoff) & (
        np.minimum(a[:, 0], b[:, 0]) <= points[:, 0].max() + cutoff
    )
    a, b = a[keep], b[keep]
    ab = b - a
    ab2 = np.sum(ab * ab, axis=1)
    near = np.zeros(len(points), dtype=bool)
    chunk = max(1, 500_000 // max(1, len(a)))  # bounds the (chunk, segments) temporaries
    for start in range(0, len(points), chunk):
        p = points[start : start + chunk, None, :]
        t = np.divide(np.sum((p - a) * ab, axis=2), ab2, out=np.zeros((len(p), len(a))), where=ab2 > 0)
        closest = a + np.clip(t, 0.0, 1.0)[..., None] * ab
        d2 = np.sum((p - closest) ** 2, axis=2)
        near[start : start + chunk] = np.any(d2 < cutoff * cutoff, axis=1)
    return near


def pore_area_fraction(
    polyline: np.ndarray,
    fluid_pos: np.ndarray,
    footprint: tuple[float, float],
    spacing: float,
    wall_r0: float,
    dimension: int,
    vertical_axis: int,
) -> float:
    """Unfilled share of the rough-substrate valleys under the splat (2D only).

    Definition, with ``h(x)`` the surface polyline (:func:`surface_height`):

    * footprint: ``x0 <= x <= x1`` (``footprint = (xc - r, xc + r)``, r the
      spread radius);
    * valley region: points of the footprint with ``h(x) < y < h_top``, where
      ``h_top`` is the highest point of the whole polyline;
    * samples: cell centres of a grid of spacing ``spacing / 5`` covering the
      footprint from the lowest surface point in it up to ``h_top``; valley
      samples closer than ``0.5 * wall_r0`` to the polyline are discarded
      (the liquid cannot sit on the wall particles themselves);
    * a valley sample is filled when a fluid particle lies closer than
      ``1.0 * spacing`` (in the x-vertical plane);
    * ``pore_area_fraction = unfilled samples / valley samples`` (NaN when the
      footprint holds no valley sample, e.g. a flat substrate).

    Raises ValueError for ``dimension != 2``.
    """
    if dimension != 2:
        raise ValueError(f"pore_area_fraction is implemented for 2D only, got dimension={dimension}")
    line = _check_polyline(polyline)
    x0, x1 = (float(v) for v in footprint)
    if not x1 > x0:
        return float("nan")
    h_top = float(line[:, 1].max())
    inside = (line[:, 0] >= x0) & (line[:, 0] <= x1)
    h_bottom = float(min(line[inside, 1].min(initial=np.inf), *surface_height(line, [x0, x1])))
    if not h_top > h_bottom:
        return float("nan")

    step = spacing / PORE_GRID_DIVISIONS
    nx = max(1, int(np.ceil((x1 - x0) / step)))
    ny = max(1, int(np.ceil((h_top - h_bottom) / step)))
    xs = x0 + (np.arange(nx) + 0.5) * (x1 - x0) / nx
    ys = h_bottom + (np.arange(ny) + 0.5) * (h_top - h_bottom) / ny
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    valley = gy > surface_height(line, gx)
    samples = np.column_stack([gx[valley], gy[valley]])
    if len(samples):
        samples = samples[~_near_polyline(samples, line, PORE_WALL_EXCLUSION * wall_r0)]
    if len(samples) == 0:
        return float("nan")

    fluid = np.asarray(fluid_pos, dtype=float)[:, [0, vertical_axis]]
    if len(fluid) == 0:
        return 1.0
    dist, _ = cKDTree(fluid).query(samples, k=1, distance_upper_bound=PORE_FILL_RADIUS * spacing)
    return float(np.count_nonzero(~np.isfinite(dist)) / len(samples))
