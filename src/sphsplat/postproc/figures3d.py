"""Headless matplotlib figures of 3D runs: the paper's Figs. 8-11 and the oxide ring histogram.

As :mod:`.figures`, figures are built on :class:`matplotlib.figure.Figure`
directly (Agg rendering when saved as PNG, no pyplot, no display) and use its
particle styles (:func:`.figures.role_style`: oxide black, liquid grey, solid
black; with a solid type oxide turns orange). 3D panels use
:mod:`mpl_toolkits.mplot3d`; all particles of a panel are one scatter
collection (colours and sizes per point, no per-point loop), so mplot3d sorts
them by depth together and a near particle hides a far one whatever its role.
Substrate particles are not drawn; the substrate surface is a thin light plane
(the surface polyline extruded along y) under the particles.

Which frames each figure wants (the paper's figures):

* :func:`plot_views_3d`: Fig. 8, the frames at ``case.snapshot_ms`` (case 5:
  0.5, 10, 12, 14, 16, 18, 20, 30 ms);
* :func:`plot_liquid_oxide_apart`: Fig. 9, the 30 ms frame;
* :func:`plot_cross_section`: Fig. 10, the 30 ms frame, ``axis=0``, value the
  impact axis x (0 in the paper's cases);
* :func:`plot_quarter_cut`: Fig. 11, case 6 frames at 0, 8, 12, 14, 16, 30, 50, 90 ms;
* :func:`plot_oxide_histogram`: :func:`.metrics.oxide_radial_histogram` of the
  30 ms splat.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator
from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the "3d" projection)

from . import metrics as m
from .case import Case
from .dumps import Frame
from .figures import DPI, FIG_WIDTH_IN, MM, MS, _new_figure, _no_data, _roles, _save, role_style

#: Default view (elevation, azimuth) in degrees of :func:`plot_views_3d`.
VIEW = (28.0, -60.0)
#: View of :func:`plot_quarter_cut`: from the +x, +y side, into the removed quarter.
CUT_VIEW = (25.0, 45.0)
#: :func:`_limits_3d` shows splashed particles up to this many times the splat's
#: half-width from the impact axis.
SPLASH_WINDOW = 2.0
#: Light colour of the substrate plane.
PLANE_COLOR = "0.9"
#: 3D marker diameter per role, in particle spacings (colours from :func:`.figures.role_style`).
#: Near one spacing for every role, unlike the 2D snapshots' small liquid: the
#: points are depth-sorted together, so a near particle hides a far one and the
#: droplet reads as a surface instead of a see-through lattice.
DIAMETER_3D: dict[str, float] = {"liquid": 0.9, "oxide": 1.0, "solid": 1.0, "other": 0.9}


# -- selections -----------------------------------------------------------------


def quarter_cut_mask(pos: np.ndarray, center: Sequence[float], horizontal_axes: Sequence[int] = (0, 1)) -> np.ndarray:
    """Mask of the particles kept by the Fig. 11 cut: all but ``x > cx and y > cy``.

    ``(cx, cy)`` is the impact axis (``center`` on the two horizontal axes); the
    quarter with both horizontal coordinates strictly beyond it is removed.
    """
    pos = np.asarray(pos, dtype=float).reshape(-1, 3)
    a, b = horizontal_axes
    return ~((pos[:, a] > center[a]) & (pos[:, b] > center[b]))


def slab_mask(pos: np.ndarray, axis: int, value: float, thickness: float) -> np.ndarray:
    """Mask of the slab ``value - thickness/2 <= pos[:, axis] < value + thickness/2``.

    Half-open, as the metrics' columns: with ``thickness`` one lattice spacing,
    a lattice contributes exactly one layer whatever its offset (the droplet
    lattice sits at half spacings, x = +-s/2, ..., so the open slab
    ``|x| < s/2`` would be empty at t = 0 and the closed one would hold two layers).
    """
    x = np.asarray(pos, dtype=float).reshape(-1, 3)[:, axis]
    return (x >= value - 0.5 * thickness) & (x < value + 0.5 * thickness)


# -- 3D panels ------------------------------------------------------------------


def _limits_3d(frames: Sequence[Frame], case: Case) -> tuple[np.ndarray, np.ndarray]:
    """Common (lower, upper) box corners in m, all three axes.

    Horizontal: a square centred on the impact axis. Its half-width takes in, over
    all frames, every splat particle (largest piece of the droplet material,
    :func:`.metrics.find_pieces`) and every splashed droplet particle up to
    :data:`SPLASH_WINDOW` times the splats' half-width from the axis (per axis), so
    the splash around the ring shows but a particle flung far away does not
    shrink the view; padded by max(3 spacings, 5 %). Vertical: from the lowest of
    the surface and those particles (less one spacing) to the highest plus one
    spacing. Particles outside the box are not drawn.
    """
    s = case.spacing_m
    axes = list(case.horizontal_axes)
    v = case.vertical_axis
    centre = np.asarray(case.droplet_center_m, dtype=float)
    material = [f.pos[np.isin(f.types, case.droplet_types)] for f in frames]
    material = [p for p in material if len(p)]
    if not material:  # no droplet material in any frame
        half = case.droplet_radius_m
        z_lo = float(np.min(case.surface_polyline_m[:, 1]))
        z_hi = z_lo + 2 * case.droplet_radius_m
    else:
        reach = [np.abs(p[:, axes] - centre[axes]).max(axis=1) for p in material]
        splat_half = max(float(r[m.find_pieces(p, m.LINK_FACTOR * s).largest].max()) for p, r in zip(material, reach))
        shown = np.concatenate([p[r <= SPLASH_WINDOW * splat_half] for p, r in zip(material, reach)])
        half = float(np.abs(shown[:, axes] - centre[axes]).max())
        z_lo = min(float(np.min(case.surface_polyline_m[:, 1])), float(shown[:, v].min()))
        z_hi = float(shown[:, v].max())
    half += max(3 * s, 0.05 * half)
    lo, hi = np.empty(3), np.empty(3)
    lo[axes], hi[axes] = centre[axes] - half, centre[axes] + half
    lo[v], hi[v] = z_lo - s, z_hi + s
    return lo, hi


def _marker_pt_3d(case: Case, lo: np.ndarray, hi: np.ndarray, panel_w_in: float) -> float:
    """Approximate size of one spacing in points in a 3D panel ``panel_w_in`` wide.

    mplot3d fits the box's projection into about 70 % of the axes width; the
    horizontal diagonal (sqrt 2 times the side) spans it at a general azimuth.
    """
    side = float(np.max((hi - lo)[list(case.horizontal_axes)]))
    return max(0.7 * panel_w_in * 72.0 * case.spacing_m / (np.sqrt(2.0) * side), 0.3)


def _style_arrays(frame: Frame, case: Case, draw: np.ndarray, marker_pt: float):
    """(indices, RGBA (n, 4), sizes (n,) in pt^2) of the drawn particles, by role."""
    index, colours, sizes = [], [], []
    for role, mask in _roles(frame, case.types).items():
        if role == "substrate":
            continue
        sel = np.flatnonzero(mask & draw)
        if sel.size == 0:
            continue
        style = role_style(role, case.types)
        index.append(sel)
        colours.append(np.broadcast_to(to_rgba(style.color), (sel.size, 4)))
        sizes.append(np.full(sel.size, (DIAMETER_3D.get(role, style.diameter) * marker_pt) ** 2))
    if not index:
        return np.zeros(0, dtype=np.int64), np.zeros((0, 4)), np.zeros(0)
    return np.concatenate(index), np.concatenate(colours), np.concatenate(sizes)


def _substrate_plane(ax, case: Case, lo: np.ndarray, hi: np.ndarray) -> None:
    """The surface polyline (varying along x) extruded along y over the box, light and flat."""
    line = case.surface_polyline_m
    x_axis = case.horizontal_axes[0]
    inside = (line[:, 0] > lo[x_axis]) & (line[:, 0] < hi[x_axis])
    x = np.concatenate([[lo[x_axis]], line[inside, 0], [hi[x_axis]]])
    h = np.concatenate([m.surface_height(line, [lo[x_axis]]), line[inside, 1], m.surface_height(line, [hi[x_axis]])])
    y_axis = case.horizontal_axes[1]
    X, Y = np.meshgrid(x * MM, np.array([lo[y_axis], hi[y_axis]]) * MM, indexing="ij")
    Z = np.repeat(h[:, None] * MM, 2, axis=1)
    ax.plot_surface(X, Y, Z, color=PLANE_COLOR, shade=False, linewidth=0, antialiased=False, zorder=0, alpha=0.8)


def _panel_3d(
    ax, frame: Frame, case: Case, draw: np.ndarray, lo, hi, marker_pt: float, title: str, view: tuple[float, float]
) -> int:
    """One 3D panel: the ``draw`` particles (non-substrate, inside the box); returns how many."""
    inside = np.all((frame.pos >= lo) & (frame.pos <= hi), axis=1)
    index, colours, sizes = _style_arrays(frame, case, draw & inside, marker_pt)
    _substrate_plane(ax, case, lo, hi)
    if index.size:
        p = frame.pos[index] * MM
        ax.scatter(p[:, 0], p[:, 1], p[:, 2], c=colours, s=sizes, marker="o", linewidths=0, depthshade=False, zorder=1)
    ax.set_xlim(lo[0] * MM, hi[0] * MM)
    ax.set_ylim(lo[1] * MM, hi[1] * MM)
    ax.set_zlim(lo[2] * MM, hi[2] * MM)
    ax.set_box_aspect(tuple(hi - lo))  # equal aspect: one mm is one mm on every axis
    ax.view_init(elev=view[0], azim=view[1])
    ax.set_title(title, fontsize="medium")
    ax.tick_params(labelsize="x-small", pad=0)
    span = hi - lo
    flat = span[2] < 0.2 * max(span[0], span[1])  # a flat splat's z axis is short: fewer ticks
    ax.zaxis.set_major_locator(MaxNLocator(nbins=1 if flat else 3))
    for name, axis in zip("xyz", (ax.xaxis, ax.yaxis, ax.zaxis)):
        axis.set_label_text(f"{name} (mm)", fontsize="x-small")
        axis.labelpad = -4
    return int(index.size)


def _grid_3d(
    panels: Sequence[tuple[Frame, np.ndarray, str]],
    case: Case,
    path: str | Path,
    limit_frames: Sequence[Frame],
    view: tuple[float, float],
    ncols: int,
    title: str,
) -> Path:
    """Figure of 3D panels ``(frame, draw mask, panel title)``, common limits, ``ncols`` per row."""
    if not panels:
        fig = _new_figure(FIG_WIDTH_IN, 2.0)
        _no_data(fig.add_subplot(), "no frames in the dump")
        return _save(fig, path)
    if case.dimension != 3 or case.vertical_axis != 2:
        raise ValueError(
            f"3D figures need a 3D case with z vertical, got dimension={case.dimension}, "
            f"vertical_axis={case.vertical_axis}"
        )
    lo, hi = _limits_3d(limit_frames, case)
    ncols = max(1, min(ncols, len(panels)))
    nrows = -(-len(panels) // ncols)
    panel_w = FIG_WIDTH_IN / ncols
    span = hi - lo
    aspect = span[case.vertical_axis] / float(np.max(span[list(case.horizontal_axes)]))
    panel_h = panel_w * min(max(0.45 + 0.5 * aspect, 0.55), 1.0) + 0.3
    head_in = (0.45 if title else 0.0) + 0.3  # figure title, and the first row's panel titles
    height_in = panel_h * nrows + head_in
    # A fixed grid instead of the constrained layout of the 2D figures: mplot3d keeps
    # its box and labels inside the axes cell anyway, and constrained layout would
    # measure every 3D tick label (about half the drawing time).
    fig = Figure(figsize=(FIG_WIDTH_IN, height_in), dpi=DPI)
    fig.subplots_adjust(left=0.02, right=0.96, bottom=0.02, top=1.0 - head_in / height_in, wspace=0.08, hspace=0.12)
    marker_pt = _marker_pt_3d(case, lo, hi, panel_w)
    for k, (frame, draw, panel_title) in enumerate(panels):
        ax = fig.add_subplot(nrows, ncols, k + 1, projection="3d", computed_zorder=False)
        _panel_3d(ax, frame, case, draw, lo, hi, marker_pt, panel_title, view)
    if title:
        fig.suptitle(title, y=1.0 - 0.05 / height_in, va="top")
    return _save(fig, path)


def _time_title(frame: Frame) -> str:
    return f"t = {frame.time_s * MS:.3g} ms"


def plot_views_3d(
    frames: Sequence[Frame],
    case: Case,
    path: str | Path,
    title: str = "",
    view: tuple[float, float] = VIEW,
    ncols: int = 2,
) -> Path:
    """Fig. 8: one 3D view per frame (in the given order); returns the PNG path.

    Droplet particles by role (oxide black, liquid grey; with a solid type solid
    black, oxide orange), substrate as a thin plane, equal aspect, the same
    limits in every panel (:func:`_limits_3d`), panel title the time in ms.
    ``ncols`` panels per row (2: 8 frames make 4 rows, as the paper's figure).
    """
    panels = [(f, np.ones(f.n_atoms, dtype=bool), _time_title(f)) for f in frames]
    return _grid_3d(panels, case, path, frames, view, ncols, title)


def plot_liquid_oxide_apart(
    frame: Frame, case: Case, path: str | Path, title: str = "", view: tuple[float, float] = VIEW
) -> Path:
    """Fig. 9: the frame twice, (a) liquid particles only, (b) oxide particles only.

    Same limits and view in both panels (those of the frame's splat). A case
    without oxide gets an empty panel (b). Returns the PNG path.
    """
    liquid = frame.types == case.types["liquid"]
    oxide = frame.types == case.oxide_type if case.oxide_type is not None else np.zeros(frame.n_atoms, bool)
    t = _time_title(frame)
    panels = [(frame, liquid, f"(a) liquid, {t}"), (frame, oxide, f"(b) oxide, {t}")]
    return _grid_3d(panels, case, path, [frame], view, 2, title)


def plot_quarter_cut(
    frames: Sequence[Frame],
    case: Case,
    path: str | Path,
    title: str = "",
    view: tuple[float, float] = CUT_VIEW,
    ncols: int = 2,
) -> Path:
    """Fig. 11: 3D views with the quarter ``x > cx, y > cy`` removed (:func:`quarter_cut_mask`).

    ``(cx, cy)`` is the impact axis (``case.droplet_center_m``); the default view
    looks from the +x, +y side into the cut, so the solid (black) under the
    liquid (grey) shows on the two cut faces. Limits are those of the whole
    splats (:func:`_limits_3d`), the same in every panel. Returns the PNG path.
    """
    panels = [(f, quarter_cut_mask(f.pos, case.droplet_center_m, case.horizontal_axes), _time_title(f)) for f in frames]
    return _grid_3d(panels, case, path, frames, view, ncols, title)


# -- 2D views of 3D runs ---------------------------------------------------------


def plot_cross_section(
    frame: Frame,
    case: Case,
    path: str | Path,
    axis: int = 0,
    value: float = 0.0,
    thickness: float | None = None,
    title: str = "",
) -> Path:
    """Fig. 10: the particles of the slab around ``pos[axis] = value`` (m), in the plane of
    the other horizontal axis and the vertical.

    The slab is one spacing thick by default (``thickness``, m; half-open, see
    :func:`slab_mask`). Drawn: droplet particles by role (oxide black, liquid grey,
    solid black), markers one spacing wide (times the role's diameter), and the
    substrate surface as a dark line. Equal aspect, axes in mm. For the paper's
    "cross-section at x = 0" use ``axis=0`` and ``value`` the impact axis x
    (``case.droplet_center_m[0]``, 0 in cases 5 and 6). Returns the PNG path.
    """
    if case.dimension != 3:
        raise ValueError(f"plot_cross_section needs a 3D case, got dimension={case.dimension}")
    if axis not in case.horizontal_axes:
        raise ValueError(f"axis must be a horizontal axis {case.horizontal_axes}, got {axis!r}")
    s = case.spacing_m
    across = next(a for a in case.horizontal_axes if a != axis)
    v = case.vertical_axis
    slab = slab_mask(frame.pos, axis, value, s if thickness is None else thickness)
    material = slab & np.isin(frame.types, case.droplet_types)
    line = case.surface_polyline_m

    if material.any():
        pts = frame.pos[material]
        pad = max(5 * s, 0.05 * np.ptp(pts[:, across]))
        lo = np.array([pts[:, across].min() - pad, min(pts[:, v].min(), line[:, 1].min()) - 2 * s])
        hi = np.array([pts[:, across].max() + pad, pts[:, v].max() + 2 * s])
    else:
        c = case.droplet_center_m
        lo = np.array([c[across] - case.droplet_radius_m, line[:, 1].min() - 2 * s])
        hi = np.array([c[across] + case.droplet_radius_m, line[:, 1].max() + 2 * case.droplet_radius_m])
    span = hi - lo
    plot_w = 0.85 * FIG_WIDTH_IN
    fig = _new_figure(FIG_WIDTH_IN, min(max(plot_w * span[1] / span[0], 0.8), 6.0) + 0.9)
    ax = fig.add_subplot()
    marker_pt = s / span[0] * plot_w * 72.0
    for role, mask in _roles(frame, case.types).items():
        if role == "substrate":
            continue
        sel = mask & slab
        if not sel.any():
            continue
        style = role_style(role, case.types)
        ax.scatter(
            frame.pos[sel, across] * MM,
            frame.pos[sel, v] * MM,
            s=(style.diameter * marker_pt) ** 2,
            c=style.color,
            marker="o",
            linewidths=0,
            zorder=style.zorder,
            rasterized=True,
        )
    if not material.any():
        _no_data(ax, "no droplet particle in the slab")
    # Surface under the section: the polyline varies along x, so along y (a cut at
    # fixed x) it is flat at h(value); along x (a cut at fixed y) it is the polyline.
    if across == case.horizontal_axes[0]:
        ax.plot(line[:, 0] * MM, line[:, 1] * MM, color=role_style("substrate", case.types).color, linewidth=1.0)
    else:
        ax.axhline(
            float(m.surface_height(line, [value])[0]) * MM,
            color=role_style("substrate", case.types).color,
            linewidth=1.0,
        )
    names = "xyz"
    ax.set_xlim(lo[0] * MM, hi[0] * MM)
    ax.set_ylim(lo[1] * MM, hi[1] * MM)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{names[across]} (mm)")
    ax.set_ylabel(f"{names[v]} (mm)")
    ax.set_title(title or f"cross-section {names[axis]} = {value * MM:.3g} mm, {_time_title(frame)}")
    return _save(fig, path)


def plot_oxide_histogram(hist: Mapping[str, object], path: str | Path, title: str = "") -> Path:
    """Oxide against r / R_splat (:func:`.metrics.oxide_radial_histogram`); returns the PNG path.

    Top: oxide fraction per bin (bars over [0, 1]; the overflow bin ``r > R``
    hatched just beyond 1; empty bins drawn as no bar), with the peak of
    :func:`.metrics.oxide_ring_peak_r_over_R` as a dashed red line. Bottom:
    particle counts per bin, oxide (black) and all splat particles (grey outline).
    """
    edges = np.asarray(hist["bin_edges_r_over_R"], dtype=float)
    bins = len(edges) - 1
    width = 1.0 / bins
    centres = np.r_[0.5 * (edges[:-1] + edges[1:]), 1.0 + 0.5 * width]  # overflow drawn at [1, 1 + w]
    fraction = np.nan_to_num(np.asarray(hist["oxide_fraction"], dtype=float), nan=0.0)
    counts = np.asarray(hist["counts"])
    totals = np.asarray(hist["totals"])
    fig = _new_figure(FIG_WIDTH_IN * 0.8, 4.8)
    ax_f, ax_n = fig.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    ax_f.bar(centres[:bins], fraction[:bins], width=0.9 * width, color="black")
    ax_f.bar(centres[bins:], fraction[bins:], width=0.9 * width, color="0.45", hatch="//", edgecolor="white")
    peak = m.oxide_ring_peak_r_over_R(dict(hist))
    if np.isfinite(peak):
        ax_f.axvline(peak, color="tab:red", linestyle="--", linewidth=1.0, label=f"peak at r/R = {peak:.2f}")
        ax_f.legend(loc="upper left", fontsize="small")
    ax_f.set_ylabel("oxide fraction")
    ax_f.set_ylim(0, 1.05)
    ax_f.grid(alpha=0.3, axis="y")
    if title:
        ax_f.set_title(title)
    ax_n.bar(centres, totals, width=0.9 * width, facecolor="none", edgecolor="0.5", label="all splat particles")
    ax_n.bar(centres, counts, width=0.6 * width, color="black", label="oxide")
    ax_n.set_ylabel("particles")
    ax_n.set_xlabel("r / R$_{splat}$ (last bar: r > R)")
    ax_n.set_xlim(0, 1.0 + width)
    ax_n.legend(loc="upper left", fontsize="small")
    ax_n.grid(alpha=0.3, axis="y")
    return _save(fig, path)
