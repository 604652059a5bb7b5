"""Splat metrics: pure functions on particle and polyline arrays (no file I/O).

Conventions: positions are (N, 3) arrays in m (z = 0 in 2D); ``vertical_axis``
is the coordinate index opposite to gravity (1 in 2D, 2 in 3D); the
``horizontal_axes`` span the substrate plane ((0,) in 2D, (0, 1) in 3D). A
surface polyline is an (M, 2) array of ``[x, height]`` points with x
non-decreasing (a repeated x is a vertical step); it describes a profile that
varies along x only (in 3D it is extruded along y).

Solidification metrics work on *columns*: vertical strips one particle spacing
wide, centred at ``x0 + k * spacing`` (k integer), so column ``k`` holds the
particles with ``x0 + (k - 1/2) s <= x < x0 + (k + 1/2) s``
(:func:`column_index`). With ``x0`` a particle centre (the splat's leftmost
particle), a lattice of spacing ``s`` puts every particle at a column centre,
away from the edges, so float round-off cannot move a particle across one.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import binary_fill_holes
from scipy.sparse import coo_array
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from ..surface import check_polyline, measured_Ra, surface_height  # noqa: F401 (measured_Ra: re-exported)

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
#: Good thermal contact: a solid particle at most this many spacings above the
#: surface (:func:`contact_fraction`).
CONTACT_FACTOR = 1.5
#: Bonded contact between splats: solid particles of two droplets closer than
#: this many spacings (:func:`splat_boundaries`).
BOND_FACTOR = 1.5
#: Unbonded: the lowest solid layer more than this many spacings above what it
#: rests on (:func:`unbonded_edge_length`).
GAP_FACTOR = 1.5
#: Bins of :func:`oxide_radial_histogram` over 0 <= r / R_splat <= 1 (plus one overflow bin).
OXIDE_BINS = 10
#: :func:`oxide_ring_peak_r_over_R` ignores bins holding fewer splat particles than this
#: (an oxide fraction of a handful of particles is noise; 10 gives steps of 0.1).
RING_MIN_PARTICLES = 10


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


def horizontal_distance(pos: np.ndarray, center: Sequence[float], horizontal_axes: Sequence[int]) -> np.ndarray:
    """Distance of each particle from the vertical impact axis through ``center``.

    2D: ``|x - xc|``; 3D (vertical z): ``sqrt((x - xc)^2 + (y - yc)^2)``.
    """
    axes = list(horizontal_axes)
    delta = np.asarray(pos, dtype=float)[:, axes] - np.asarray(center, dtype=float)[axes]
    return np.sqrt(np.sum(delta * delta, axis=1))


def spread_radius(splat_pos: np.ndarray, center: Sequence[float], horizontal_axes: Sequence[int]) -> float:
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
    line = check_polyline(polyline)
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


# -- solidification -----------------------------------------------------------


def column_index(x: np.ndarray, x0: float, spacing: float) -> np.ndarray:
    """Column of each ``x``: ``k = floor((x - x0) / spacing + 1/2)`` (int64).

    Column ``k`` is centred at ``x0 + k * spacing`` and one spacing wide.
    """
    if not spacing > 0:
        raise ValueError(f"spacing must be positive, got {spacing!r}")
    return np.floor((np.asarray(x, dtype=float) - x0) / spacing + 0.5).astype(np.int64)


def solid_fraction(types: np.ndarray, solid_type: int, droplet_types: Sequence[int]) -> float:
    """Solidified share of the droplet material present.

    ``count(type == solid_type) / count(type in droplet_types)``, where
    ``droplet_types`` are the liquid, oxide and solid types (substrate
    excluded); particles not yet inserted are simply not present. NaN when no
    droplet particle is present.
    """
    types = np.asarray(types)
    n = int(np.count_nonzero(fluid_mask(types, droplet_types)))
    if n == 0:
        return float("nan")
    return float(np.count_nonzero(types == solid_type) / n)


def _column_keys(pos: np.ndarray, axes: Sequence[int], origin: np.ndarray, spacing: float):
    """(unique column keys (C, len(axes)), column label per particle (N,))."""
    keys = np.column_stack([column_index(pos[:, a], o, spacing) for a, o in zip(axes, origin)])
    return np.unique(keys, axis=0, return_inverse=True)


def front_height(
    solid_pos: np.ndarray,
    polyline: np.ndarray,
    spacing: float,
    vertical_axis: int,
    horizontal_axes: Sequence[int] = (0,),
    origin: Sequence[float] | None = None,
) -> tuple[float, float]:
    """Height of the solidification front above the substrate surface: (mean, max).

    Definition: the solid particles are binned into columns one ``spacing``
    wide (:func:`column_index`; 2D: strips along x; 3D: square cells over the
    horizontal axes), centred at ``origin + k * spacing`` per horizontal axis
    (``origin`` defaults to the smallest coordinate of the solid particles on
    each axis; pass the splat's, so that the columns are the splat's footprint
    columns). For each column that holds solid::

        height_k = (max vertical coordinate of its solid particles + spacing / 2)
                   - h(x_k)

    with ``h`` the surface polyline (:func:`surface_height`) at the column
    centre's x. Returns ``(mean_k height_k, max_k height_k)``; (NaN, NaN) when
    there is no solid particle. A block of n solid rows whose lowest centres
    sit half a spacing above a flat surface has height n spacings.
    """
    pos = np.asarray(solid_pos, dtype=float).reshape(-1, 3)
    if len(pos) == 0:
        return float("nan"), float("nan")
    axes = list(horizontal_axes)
    origin = pos[:, axes].min(axis=0) if origin is None else np.asarray(origin, dtype=float)
    keys, label = _column_keys(pos, axes, origin, spacing)
    top = np.full(len(keys), -np.inf)
    np.maximum.at(top, label, pos[:, vertical_axis])
    x_centre = origin[0] + keys[:, 0] * spacing  # axes[0] is x, along which the profile varies
    heights = top + 0.5 * spacing - surface_height(polyline, x_centre)
    return float(heights.mean()), float(heights.max())


@dataclass(frozen=True)
class Contact:
    """Result of :func:`contact_fraction`: shares of footprint columns in good contact."""

    fraction: float  # whole footprint
    centre: float  # inner half of the footprint radius
    edge: float  # outer half
    columns: int  # footprint columns
    contact_columns: int


def contact_fraction(
    splat_pos: np.ndarray,
    splat_is_solid: np.ndarray,
    polyline: np.ndarray,
    spacing: float,
    vertical_axis: int,
    contact: float = CONTACT_FACTOR,
    horizontal_axes: Sequence[int] = (0,),
) -> Contact:
    """Share of the splat footprint where solid sits on the substrate (columns along x; 3D: cells).

    Definition:

    * footprint: the columns ``k = 0..K`` (:func:`column_index` with
      ``x0 = x_min``), ``x_min``/``x_max`` the smallest/largest x of the splat's
      particle centres (all of them, liquid, oxide and solid) and
      ``K = column_index(x_max)``: ``K + 1`` columns, width ``(K + 1) * spacing``;
    * column k is in good contact when it holds a solid particle i with
      ``y_i - h(x_i) <= contact * spacing`` (``h`` the surface polyline at the
      particle's own x, :func:`surface_height`; default 1.5 spacings);
    * ``fraction`` = contact columns / (K + 1);
    * centre and edge: with the footprint centre ``x_m = (x_min + x_max) / 2``
      and radius ``R = (K + 1) * spacing / 2``, column k (centre
      ``x_min + k * spacing``) is a centre column when ``|x_k - x_m| < R / 2``,
      i.e. ``|4k - 2K| < K + 1`` (evaluated in integers), an edge column
      otherwise; ``centre`` and ``edge`` are the contact shares of those
      columns (NaN when there are none).

    All NaN (and 0 columns) for an empty splat; 0 when it holds no solid.

    3D (``horizontal_axes`` of two axes, e.g. ``(0, 1)``): the same definition
    on square cells one spacing wide over the horizontal plane (see
    :func:`_contact_fraction_cells`); ``columns`` then counts footprint cells.
    The 2D default ``horizontal_axes=(0,)`` is the definition above, unchanged.
    ``splat_is_solid`` selects the particles that may make contact; a run without
    solid (case 5) can pass an all-True mask to get the share of the footprint
    where the lowest droplet particle is within ``contact`` spacings of the surface.
    """
    pos = np.asarray(splat_pos, dtype=float).reshape(-1, 3)
    solid = np.asarray(splat_is_solid, dtype=bool)
    if len(pos) == 0:
        nan = float("nan")
        return Contact(nan, nan, nan, 0, 0)
    axes = tuple(horizontal_axes)
    if len(axes) == 2:
        return _contact_fraction_cells(pos, solid, polyline, spacing, vertical_axis, contact, axes)
    if axes != (0,):
        raise ValueError(f"horizontal_axes must be (0,) (2D) or two axes (3D), got {horizontal_axes!r}")
    x = pos[:, 0]
    x_min = float(x.min())
    n_cols = int(column_index(x.max(), x_min, spacing)) + 1
    k_all = np.arange(n_cols)
    is_centre = np.abs(4 * k_all - 2 * (n_cols - 1)) < n_cols
    sp = pos[solid]
    close = sp[:, vertical_axis] - surface_height(polyline, sp[:, 0]) <= contact * spacing
    touching = np.zeros(n_cols, dtype=bool)
    touching[column_index(sp[close, 0], x_min, spacing)] = True

    def share(cols: np.ndarray) -> float:
        return float(touching[cols].sum() / cols.sum()) if cols.any() else float("nan")

    return Contact(
        fraction=float(touching.sum() / n_cols),
        centre=share(is_centre),
        edge=share(~is_centre),
        columns=n_cols,
        contact_columns=int(touching.sum()),
    )


def _contact_fraction_cells(
    pos: np.ndarray,
    solid: np.ndarray,
    polyline: np.ndarray,
    spacing: float,
    vertical_axis: int,
    contact: float,
    axes: tuple[int, int],
) -> Contact:
    """3D :func:`contact_fraction`: the 2D definition on cells over the horizontal plane.

    * cells: ``(i, j) = (column_index(x, x_min), column_index(y, y_min))``, square,
      one spacing wide, centred at ``(x_min + i s, y_min + j s)``, ``x_min``/``y_min``
      the smallest coordinates of the splat's particle centres (all of them);
    * footprint: the cells holding a splat particle, plus the empty cells they
      enclose (:func:`scipy.ndimage.binary_fill_holes`, 4-connected background),
      so a hole inside the splat counts as footprint without contact, as an empty
      column between ``x_min`` and ``x_max`` does in 2D (on one axis the filled set
      is exactly the 2D columns ``0..K``);
    * cell (i, j) is in good contact when it holds a solid particle p with
      ``z_p - h(x_p) <= contact * spacing`` (``h`` the polyline at the particle's
      x, extruded along y);
    * centre and edge: with ``I``, ``J`` the largest cell indices, the footprint
      centre is the middle of the cell box, ``((I / 2) s, (J / 2) s)`` from the
      first cell; in units of ``s / 2`` a cell is at ``d = |(2i - I, 2j - J)|``
      and the footprint radius is ``R = max_footprint d + 1`` (farthest cell centre
      plus half a cell, as ``(K + 1) s / 2`` in 2D); centre cells have
      ``d < R / 2`` (evaluated as ``4 d^2 < R^2``), the inner half of the radius
      (about a quarter of the area), edge cells the rest.
    """
    origin = pos[:, list(axes)].min(axis=0)
    keys = np.column_stack([column_index(pos[:, a], o, spacing) for a, o in zip(axes, origin)])
    shape = tuple(int(v) + 1 for v in keys.max(axis=0))
    occupied = np.zeros(shape, dtype=bool)
    occupied[keys[:, 0], keys[:, 1]] = True
    footprint = binary_fill_holes(occupied)
    close = solid & (pos[:, vertical_axis] - surface_height(polyline, pos[:, axes[0]]) <= contact * spacing)
    touching = np.zeros(shape, dtype=bool)
    touching[keys[close, 0], keys[close, 1]] = True
    i, j = np.nonzero(footprint)
    d2 = (2 * i - (shape[0] - 1)) ** 2 + (2 * j - (shape[1] - 1)) ** 2
    radius = np.sqrt(float(d2.max())) + 1.0
    is_centre = 4 * d2 < radius * radius
    hit = touching[i, j]

    def share(cells: np.ndarray) -> float:
        return float(hit[cells].sum() / cells.sum()) if cells.any() else float("nan")

    return Contact(
        fraction=float(hit.sum() / hit.size),
        centre=share(is_centre),
        edge=share(~is_centre),
        columns=int(hit.size),
        contact_columns=int(hit.sum()),
    )


def droplet_labels(ids: np.ndarray, ranges: Sequence[tuple[int, int, int]]) -> np.ndarray:
    """Droplet of each atom id: ``ranges`` are ``(droplet_id, first_atom_id, last_atom_id)``.

    An atom belongs to the droplet whose inclusive id range holds it; 0 (int64)
    when none does (substrate, or atoms outside every range).
    """
    ids = np.asarray(ids, dtype=np.int64)
    out = np.zeros(ids.shape, dtype=np.int64)
    for droplet, first, last in ranges:
        out[(ids >= first) & (ids <= last)] = droplet
    return out


def splat_boundaries(
    solid_pos: np.ndarray, solid_droplet: np.ndarray, spacing: float, bond: float = BOND_FACTOR
) -> int:
    """Bonded contacts between splats: solid pairs of different droplets that touch.

    ``count of pairs {i, j}`` of solid particles with ``|r_i - r_j| < bond * spacing``
    (strictly; default 1.5 spacings, which takes in lattice neighbours at 1 and
    sqrt(2) spacings) and ``droplet_i != droplet_j``, both nonzero
    (:func:`droplet_labels`; particles of no droplet are not counted).
    """
    pos = np.asarray(solid_pos, dtype=float).reshape(-1, 3)
    label = np.asarray(solid_droplet, dtype=np.int64)
    if len(pos) < 2:
        return 0
    cutoff = bond * spacing
    pairs = cKDTree(pos).query_pairs(r=cutoff, output_type="ndarray")
    if len(pairs) == 0:
        return 0
    a, b = pairs[:, 0], pairs[:, 1]
    dist = np.linalg.norm(pos[a] - pos[b], axis=1)
    keep = (dist < cutoff) & (label[a] != label[b]) & (label[a] != 0) & (label[b] != 0)
    return int(np.count_nonzero(keep))


def unbonded_edge_length(
    solid_pos: np.ndarray,
    solid_droplet: np.ndarray,
    polyline: np.ndarray,
    spacing: float,
    vertical_axis: int,
    x0: float | None = None,
    gap: float = GAP_FACTOR,
) -> float:
    """Length of footprint (m) where a splat's lowest solid layer does not touch what it rests on (2D).

    Definition: solid particles are binned into columns along x
    (:func:`column_index`, ``x0`` defaults to the smallest solid x). In each
    column, for each droplet d with solid there (labels from
    :func:`droplet_labels`; one label for a single-droplet run), take its lowest
    solid particle L (vertical coordinate ``y_L``, x ``x_L``). What it rests on
    is the highest of the substrate surface ``h(x_L)`` (:func:`surface_height`)
    and the solid particles of *other* droplets in the same column below it
    (``y_j < y_L``). The pair (column, d) is unbonded when
    ``y_L - support > gap * spacing`` (default 1.5). Returns
    ``spacing * number of unbonded (column, droplet) pairs``; 0 without solid.
    For a single droplet this is the solid columns that are not in contact in
    the sense of :func:`contact_fraction`.
    """
    pos = np.asarray(solid_pos, dtype=float).reshape(-1, 3)
    label = np.asarray(solid_droplet, dtype=np.int64)
    if len(pos) == 0:
        return 0.0
    x, y = pos[:, 0], pos[:, vertical_axis]
    col = column_index(x, float(x.min()) if x0 is None else x0, spacing)
    unbonded = 0
    for k in np.unique(col):
        in_col = np.flatnonzero(col == k)
        for d in np.unique(label[in_col]):
            own = in_col[label[in_col] == d]
            low = own[np.argmin(y[own])]
            support = float(surface_height(polyline, [x[low]])[0])
            others = in_col[(label[in_col] != d) & (y[in_col] < y[low])]
            if len(others):
                support = max(support, float(y[others].max()))
            if y[low] - support > gap * spacing:
                unbonded += 1
    return float(unbonded * spacing)


def solidification_time(
    times: Sequence[float], liquid_left: Sequence[int], eligible: Sequence[bool] | None = None
) -> float:
    """First time at which no liquid particle remains: ``min t_i with liquid_left_i == 0``.

    ``liquid_left`` is the count of liquid-type particles in the splat per frame;
    frames with ``eligible`` False are skipped (multi-droplet runs: before every
    droplet is released and present). Same unit as ``times``; NaN if never.
    """
    times = np.asarray(times, dtype=float)
    done = np.asarray(liquid_left) == 0
    if eligible is not None:
        done &= np.asarray(eligible, dtype=bool)
    hit = np.flatnonzero(done)
    return float(times[hit[0]]) if hit.size else float("nan")


# -- 3D splat: oxide ring, splashing ------------------------------------------


def oxide_radial_histogram(
    pos: np.ndarray,
    is_oxide: np.ndarray,
    center: Sequence[float],
    horizontal_axes: Sequence[int],
    splat_radius: float,
    bins: int = OXIDE_BINS,
) -> dict[str, np.ndarray | float | int]:
    """Oxide of the splat against the normalised distance from the impact axis.

    Pass the splat's particles (all roles: ``pos`` the positions of the largest
    piece, ``is_oxide`` its oxide mask) and ``splat_radius`` R, normally
    :func:`spread_radius` of the same particles. With ``q = r / R``, ``r`` the
    horizontal distance from the impact axis (:func:`horizontal_distance`),
    particle p falls in bin ``i = floor(q * bins)`` for ``q < 1``, in the last
    regular bin ``bins - 1`` for ``q == 1`` (the outermost particle when R is its
    spread radius) and in the overflow bin ``bins`` for ``q > 1`` (empty when R is
    the spread radius of ``pos``; not when R is fixed, e.g. the paper's 3 mm, or
    ``pos`` holds splashed particles). So regular bin i holds
    ``i / bins <= q < (i + 1) / bins`` (the last one also ``q = 1``), up to float
    round-off of ``q * bins`` at the edges.

    Returns a dict of arrays, index ``bins`` being the overflow bin:

    * ``bin_edges_r_over_R``: (bins + 1,) edges ``0, 1/bins, ..., 1`` of the regular
      bins (dimensionless); the overflow bin, ``q > 1``, has no upper edge;
    * ``counts``: (bins + 1,) int, oxide particles per bin;
    * ``totals``: (bins + 1,) int, splat particles (any role) per bin;
    * ``oxide_fraction``: (bins + 1,) ``counts / totals``, NaN for an empty bin.
      A ring shows better here than in ``counts``: the counts of a uniform splat
      grow with r (annulus area), the fraction does not;
    * ``splat_radius_m``: R (m); ``n_oxide``, ``n_particles``: totals over all bins.

    Raises ValueError unless R is finite and positive, ``bins >= 1`` and
    ``is_oxide`` has one entry per particle.
    """
    pos = np.asarray(pos, dtype=float).reshape(-1, 3)
    is_oxide = np.asarray(is_oxide, dtype=bool)
    if is_oxide.shape != (len(pos),):
        raise ValueError(f"is_oxide must have one entry per particle ({len(pos)}), got shape {is_oxide.shape}")
    if isinstance(bins, bool) or not isinstance(bins, (int, np.integer)) or bins < 1:
        raise ValueError(f"bins must be a positive integer, got {bins!r}")
    radius = float(splat_radius)
    if not (np.isfinite(radius) and radius > 0):
        raise ValueError(f"splat_radius must be finite and positive, got {splat_radius!r}")
    q = horizontal_distance(pos, center, horizontal_axes) / radius
    index = np.where(q > 1.0, bins, np.minimum(np.floor(q * bins), bins - 1)).astype(np.int64)
    totals = np.bincount(index, minlength=bins + 1)
    counts = np.bincount(index[is_oxide], minlength=bins + 1)
    fraction = np.divide(counts, totals, out=np.full(bins + 1, np.nan), where=totals > 0)
    return {
        "bin_edges_r_over_R": np.linspace(0.0, 1.0, bins + 1),
        "counts": counts,
        "totals": totals,
        "oxide_fraction": fraction,
        "splat_radius_m": radius,
        "n_oxide": int(counts.sum()),
        "n_particles": int(totals.sum()),
    }


def oxide_ring_peak_r_over_R(
    hist: dict[str, np.ndarray | float | int], min_particles: int = RING_MIN_PARTICLES
) -> float:
    """Where the splat's oxide is most concentrated: centre r/R of the peak bin.

    ``hist`` is the result of :func:`oxide_radial_histogram`. Among the regular
    bins (``0 <= r/R <= 1``; the overflow bin is left out: it has no upper edge)
    holding at least ``min_particles`` splat particles (default 10), take the bin
    with the largest *oxide fraction* (ties: the innermost), and return the middle
    of its edges, ``(i + 1/2) / bins``. A value near 1 (0.95 with 10 bins) is the
    paper's case 5: the oxide piled up in a ring at the circumference.

    The fraction, not the count, because the count of a splat of uniform thickness
    and uniform oxide share still peaks at the outermost bins (annulus area grows
    with r), ring or not. With ties to the innermost bin, a splat with the same
    oxide fraction everywhere gives the first bin (0.05), i.e. no ring. The
    ``min_particles`` floor keeps a nearly empty bin (a few particles, one of them
    oxide) from winning on noise.

    NaN when the splat holds no oxide or no bin has ``min_particles`` particles.
    """
    edges = np.asarray(hist["bin_edges_r_over_R"], dtype=float)
    bins = len(edges) - 1
    fraction = np.asarray(hist["oxide_fraction"], dtype=float)[:bins]
    totals = np.asarray(hist["totals"])[:bins]
    if int(np.asarray(hist["counts"])[:bins].sum()) == 0:
        return float("nan")
    eligible = (totals >= min_particles) & np.isfinite(fraction)
    if not eligible.any():
        return float("nan")
    k = int(np.argmax(np.where(eligible, fraction, -np.inf)))  # first maximum: innermost
    return float(0.5 * (edges[k] + edges[k + 1]))


def splashed_particles(pieces: Pieces | np.ndarray, spacing: float | None = None, link: float = LINK_FACTOR) -> int:
    """Droplet particles not in the splat: ``sum of the sizes of all pieces but the largest``.

    ``pieces`` is the :class:`Pieces` of the droplet material (liquid, oxide,
    solid; :func:`find_pieces` with ``LINK_FACTOR * spacing``, as the analysis
    already computes per frame), or the (N, 3) positions of the droplet material,
    split here with link ``link * spacing`` (then ``spacing`` is required). The
    splat is the largest piece; every other piece, down to a single particle, is
    splash (the paper's "particles outside the ring"). 0 for an empty set;
    ``pieces.count - 1`` is the number of splashed pieces.
    """
    if not isinstance(pieces, Pieces):
        if spacing is None:
            raise ValueError("splashed_particles needs the spacing when given positions")
        pieces = find_pieces(pieces, link * spacing)
    return int(pieces.sizes[1:].sum())


def nearest_neighbour_spacing(pos: np.ndarray, spacing: float) -> dict[str, float | None]:
    """Nearest-neighbour distance of droplet particles over the initial particle spacing:
    its 5th percentile and median.  The initial lattice gives 1 and 1; an SPH particle
    distribution that clumps (pairing or tensile instability) drives both well below 1
    while the density field can stay smooth, so this is the check the density is not."""
    pos = np.asarray(pos, dtype=float)
    if len(pos) < 2:
        return {"p5": None, "median": None}
    dist, _ = cKDTree(pos).query(pos, k=2)
    nn = dist[:, 1] / spacing
    return {"p5": float(np.percentile(nn, 5)), "median": float(np.median(nn))}


def nearest_neighbour_each(pos: np.ndarray, spacing: float) -> np.ndarray:
    """Each particle's nearest-neighbour distance over the spacing (the distances that
    :func:`nearest_neighbour_spacing` summarises); inf for a set of one."""
    pos = np.asarray(pos, dtype=float)
    if len(pos) < 2:
        return np.full(len(pos), np.inf)
    dist, _ = cKDTree(pos).query(pos, k=2)
    return dist[:, 1] / spacing


def liquid_nn_by_solid_proximity(
    pos: np.ndarray, is_solid: np.ndarray, spacing: float, within: float
) -> dict[str, dict[str, float | int | None]]:
    """Nearest-neighbour distance (over all the given particles, as the end-state metric) of
    the liquid ones (``~is_solid``), split into those with a solid particle closer than
    ``within`` (m; the kernel support 2h: liquid whose sums see the solid) and the rest.
    Each part: ``{"count", "median", "p5"}`` (None when empty). A diagnostic of where the
    liquid is least ordered while it freezes."""
    pos = np.asarray(pos, dtype=float)
    solid = np.asarray(is_solid, dtype=bool)
    nn = nearest_neighbour_each(pos, spacing)
    near = np.zeros(len(pos), dtype=bool)
    if solid.any():
        d, _ = cKDTree(pos[solid]).query(pos, k=1)
        near = d < within
    out = {}
    for key, sel in (("near_solid", ~solid & near), ("away", ~solid & ~near)):
        v = nn[sel]
        out[key] = {
            "count": int(sel.sum()),
            "median": float(np.median(v)) if len(v) else None,
            "p5": float(np.percentile(v, 5)) if len(v) else None,
        }
    return out


def nearest_neighbour_at_freezing(
    frames, spacing: float, solid_type: int, exclude_types: Sequence[int], dimension: int
):
    """Each particle's nearest-neighbour distance over the spacing in the first frame where it
    is solid (type ``solid_type``), among the droplet matter (types not in ``exclude_types``,
    e.g. the substrate); ``frames`` an iterable of dump frames (``.ids``, ``.types``,
    ``.pos``, ``.time_s``). Front and enthalpy capture stop a particle where it is, so its
    end-state distance is the one it froze with unless liquid arrives closer later.
    Returns ``(ids, time_s, nn)`` arrays, in order of freezing."""
    seen: set[int] = set()
    ids, times, nns = [], [], []
    for f in frames:
        keep = ~np.isin(f.types, list(exclude_types))
        fid, ft = f.ids[keep], f.types[keep]
        nn = nearest_neighbour_each(f.pos[keep][:, :dimension], spacing)
        for k in np.flatnonzero(ft == solid_type):
            i = int(fid[k])
            if i not in seen:
                seen.add(i)
                ids.append(i)
                times.append(f.time_s)
                nns.append(nn[k])
    return np.array(ids, dtype=np.int64), np.array(times, dtype=float), np.array(nns, dtype=float)


def axis_column_ratio(
    splat_pos: np.ndarray,
    splat_volume: np.ndarray,
    center: Sequence[float],
    horizontal_axes: Sequence[int],
    vertical_axis: int,
    polyline: np.ndarray,
    spacing: float,
    within: float = 2.0,
) -> float | None:
    """Largest height on the impact axis over the splat's mean thickness.

    The height is the largest vertical distance above the substrate surface
    (:func:`surface_height` at the particle's x) of a splat particle centre within
    ``within`` spacings of the axis (horizontally). The mean thickness is the splat's
    volume (``sum m_i / rho_i``: an area per unit depth in 2D) over its footprint,
    ``2 r`` in 2D and ``pi r^2`` in 3D, r the spread radius (:func:`spread_radius`).
    A film of uniform thickness gives a little below 1 (centres sit half a spacing under
    the top); a column of particles standing on the axis gives well above 1. None for an
    empty splat or when no particle is near the axis.
    """
    pos = np.asarray(splat_pos, dtype=float)
    if len(pos) == 0:
        return None
    r = spread_radius(pos, center, horizontal_axes)
    dist = horizontal_distance(pos, center, horizontal_axes)
    near = dist <= within * spacing
    if not near.any() or not r > 0:
        return None
    height = pos[near, vertical_axis] - surface_height(polyline, pos[near, 0])
    footprint = 2.0 * r if len(horizontal_axes) == 1 else np.pi * r * r
    thickness = float(np.sum(splat_volume)) / footprint
    return float(height.max() / thickness) if thickness > 0 else None
