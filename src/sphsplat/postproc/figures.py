"""Headless matplotlib figures of a run: snapshot panel, spread radius, solidification front.

Figures are built on :class:`matplotlib.figure.Figure` directly (Agg
rendering, no pyplot state), so this works without a display and from threads.
Particle roles use one style everywhere (:data:`ROLE_STYLE`).
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from .case import Case
from .dumps import Frame

FIG_WIDTH_IN = 7.0
DPI = 200
MM = 1e3  # m -> mm
MS = 1e3  # s -> ms


@dataclass(frozen=True)
class ParticleStyle:
    color: str
    diameter: float  # marker diameter, in particle spacings
    zorder: int


#: Style per particle role: substrate dark, liquid small grey, oxide larger black,
#: solid large black (the paper's Figs. 3-7).
ROLE_STYLE: dict[str, ParticleStyle] = {
    "substrate": ParticleStyle("#2b3550", 0.85, 1),
    "liquid": ParticleStyle("0.62", 0.45, 2),
    "oxide": ParticleStyle("black", 0.9, 3),
    "solid": ParticleStyle("black", 0.9, 3),
    "other": ParticleStyle("tab:blue", 0.6, 2),
}

#: Replaces a role's style when the case also has a solid type: the paper draws
#: solid black, so oxide (black in Figs. 3-5) turns orange to stay apart from it.
WITH_SOLID_STYLE: dict[str, ParticleStyle] = {
    "oxide": ParticleStyle("#d95f02", 0.7, 4),
}


def role_style(role: str, types: Mapping[str, int]) -> ParticleStyle:
    """Style of ``role`` in a case with these roles (:data:`ROLE_STYLE`, :data:`WITH_SOLID_STYLE`)."""
    if "solid" in types and role in WITH_SOLID_STYLE:
        return WITH_SOLID_STYLE[role]
    return ROLE_STYLE[role]


def _new_figure(width_in: float, height_in: float) -> Figure:
    return Figure(figsize=(width_in, height_in), dpi=DPI, layout="constrained")


def _save(fig: Figure, path: str | Path) -> Path:
    path = Path(path)
    fig.savefig(path, dpi=DPI)
    return path


def _roles(frame: Frame, types: Mapping[str, int]) -> dict[str, np.ndarray]:
    """Masks of each role present in ``frame`` (types not named in ``types`` -> "other")."""
    masks = {role: frame.types == t for role, t in types.items() if role in ROLE_STYLE}
    known = np.zeros(frame.n_atoms, dtype=bool)
    for mask in masks.values():
        known |= mask
    masks["other"] = ~known
    return {role: m for role, m in masks.items() if m.any()}


def _plane(frame: Frame, case: Case) -> tuple[np.ndarray, np.ndarray]:
    """(mask, (n, 2) coordinates in mm) of the particles drawn in the x-vertical plane.

    2D: all particles. 3D: the slab within one spacing of the impact axis, across
    the second horizontal axis (a cross-section through the droplet centre).
    """
    keep = np.ones(frame.n_atoms, dtype=bool)
    for axis in case.horizontal_axes[1:]:
        keep &= np.abs(frame.pos[:, axis] - case.droplet_center_m[axis]) <= case.spacing_m
    xy = frame.pos[:, [case.horizontal_axes[0], case.vertical_axis]] * MM
    return keep, xy


def _draw_particles(ax, frame: Frame, case: Case, marker_pt: float) -> None:
    """Scatter the frame's particles by role; ``marker_pt`` = one spacing in points."""
    keep, xy = _plane(frame, case)
    for role, mask in _roles(frame, case.types).items():
        style = role_style(role, case.types)
        sel = mask & keep
        ax.scatter(
            xy[sel, 0],
            xy[sel, 1],
            s=(style.diameter * marker_pt) ** 2,
            c=style.color,
            marker="o",
            linewidths=0,
            zorder=style.zorder,
            rasterized=True,
        )


def _no_data(ax, message: str) -> None:
    ax.text(0.5, 0.5, message, transform=ax.transAxes, ha="center", va="center")


def _snapshot_limits(frames: Sequence[Frame], case: Case) -> tuple[np.ndarray, np.ndarray]:
    """Common (lower, upper) plot corners in mm: the droplet material's (liquid,
    oxide, solid) horizontal extent over all frames, padded by 10 spacings or
    10 % of that extent, and heights of everything drawn inside that window,
    padded by 2 spacings."""
    planes = [_plane(f, case) for f in frames]
    every = np.concatenate([xy[keep] for keep, xy in planes])
    fluid = np.concatenate([xy[keep & np.isin(f.types, case.droplet_types)] for f, (keep, xy) in zip(frames, planes)])
    ref = fluid if len(fluid) else every
    spacing = case.spacing_m * MM
    pad = max(10 * spacing, 0.1 * np.ptp(ref[:, 0]))
    x_lo, x_hi = ref[:, 0].min() - pad, ref[:, 0].max() + pad
    window = every[(every[:, 0] >= x_lo) & (every[:, 0] <= x_hi), 1]
    return (np.array([x_lo, window.min() - 2 * spacing]), np.array([x_hi, window.max() + 2 * spacing]))


def plot_snapshots(frames: Sequence[Frame], case: Case, path: str | Path) -> Path:
    """Snapshot panel in the style of the paper's Figs. 3-7; returns the PNG path.

    Particles by role (:func:`role_style`: solid large black, liquid small grey,
    substrate dark). One row per frame (in the given order), common limits around the fluid
    (:func:`_snapshot_limits`), equal aspect, axes in mm, title = frame time in ms.
    """
    if not frames:
        fig = _new_figure(FIG_WIDTH_IN, 2.0)
        _no_data(fig.add_subplot(), "no frames in the dump")
        return _save(fig, path)
    lo, hi = _snapshot_limits(frames, case)
    span = hi - lo
    plot_w = 0.85 * FIG_WIDTH_IN  # approximate axes width (in) after labels
    panel_h = min(max(plot_w * span[1] / span[0], 0.6), 4.0) + 0.55
    fig = _new_figure(FIG_WIDTH_IN, panel_h * len(frames))
    axes = fig.subplots(len(frames), 1, squeeze=False)[:, 0]
    marker_pt = case.spacing_m * MM / span[0] * plot_w * 72.0
    for ax, frame in zip(axes, frames):
        _draw_particles(ax, frame, case, marker_pt)
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal")
        ax.set_title(f"t = {frame.time_s * MS:.3g} ms")
        ax.set_ylabel("height (mm)")
    axes[-1].set_xlabel("x (mm)")
    return _save(fig, path)


_PAPER_SPREAD = re.compile(r"^spread_radius_(\d+(?:\.\d+)?)ms_mm$")


def paper_spread_points(paper: Mapping[str, object]) -> list[tuple[float, float]]:
    """(t_ms, r_mm) reference points from ``paper`` keys ``spread_radius_<T>ms_mm``."""
    points = []
    for key, value in paper.items():
        match = _PAPER_SPREAD.match(key)
        if match and isinstance(value, (int, float)) and not isinstance(value, bool):
            points.append((float(match.group(1)), float(value)))
    return sorted(points)


def plot_spread_radius(
    series: Sequence[Sequence[float]],
    path: str | Path,
    paper: Mapping[str, object] | None = None,
    title: str = "",
) -> Path:
    """Spread radius (mm) against time (ms); ``series`` is [[t_ms, r_mm], ...].

    Reference values from ``paper`` (see :func:`paper_spread_points`) are drawn
    as a star with a dashed guide line. Returns the PNG path.
    """
    fig = _new_figure(FIG_WIDTH_IN * 0.8, 3.6)
    ax = fig.add_subplot()
    data = np.asarray(series, dtype=float).reshape(-1, 2)
    if len(data):
        ax.plot(
            data[:, 0],
            data[:, 1],
            "-o",
            color=ROLE_STYLE["substrate"].color,
            markersize=2.5,
            linewidth=1.2,
            label="simulation",
        )
    else:
        _no_data(ax, "no frames in the dump")
    for t_ms, r_mm in paper_spread_points(paper or {}):
        ax.axhline(r_mm, color="tab:red", linestyle="--", linewidth=0.8)
        ax.plot([t_ms], [r_mm], "*", color="tab:red", markersize=10, label=f"paper: {r_mm:g} mm at {t_ms:g} ms")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("spread radius (mm)")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    if title:
        ax.set_title(title)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="lower right")
    return _save(fig, path)


def plot_front_height(
    front_mean_mm: Sequence[Sequence[float]],
    front_max_mm: Sequence[Sequence[float]],
    solid_fraction: Sequence[Sequence[float]],
    path: str | Path,
    front_K_m2_s: float | None = None,
    contact_ms: float | None = None,
    title: str = "",
) -> Path:
    """Solidification front height and solid fraction against time (two panels).

    Top: front height, mean and max over the columns (``[[t_ms, h_mm], ...]``,
    NaN before any solid), with the analytic front ``s(t) = sqrt(2 K (t - t_c))``
    (dashed red) when ``front_K_m2_s`` (K) and ``contact_ms`` (t_c, first frame
    with a solid particle) are given. Bottom: solid fraction. Returns the PNG path.
    """
    fig = _new_figure(FIG_WIDTH_IN * 0.8, 5.6)
    ax_h, ax_f = fig.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    mean = np.asarray(front_mean_mm, dtype=float).reshape(-1, 2)
    peak = np.asarray(front_max_mm, dtype=float).reshape(-1, 2)
    frac = np.asarray(solid_fraction, dtype=float).reshape(-1, 2)
    dark = ROLE_STYLE["substrate"].color
    if np.isfinite(mean[:, 1]).any():
        ax_h.plot(
            mean[:, 0],
            mean[:, 1],
            "-o",
            color=dark,
            markersize=2.5,
            linewidth=1.2,
            label="front height, mean over columns",
        )
        ax_h.plot(peak[:, 0], peak[:, 1], "-", color="0.55", linewidth=1.0, label="front height, max")
    else:
        _no_data(ax_h, "no solid particle in the dump")
    if front_K_m2_s is not None and contact_ms is not None and len(mean):
        t = np.linspace(contact_ms, float(np.nanmax(mean[:, 0])), 200)
        s_mm = np.sqrt(2.0 * front_K_m2_s * (t - contact_ms) / MS) * MM
        ax_h.plot(
            t,
            s_mm,
            "--",
            color="tab:red",
            linewidth=1.2,
            label=f"s = sqrt(2 K (t - t$_c$)), K = {front_K_m2_s:.3g} m$^2$/s, "
            f"t$_c$ = {contact_ms:.3g} ms (first solid)",
        )
    ax_h.set_ylabel("front height (mm)")
    ax_h.set_ylim(bottom=0)
    ax_h.grid(alpha=0.3)
    if ax_h.get_legend_handles_labels()[0]:
        ax_h.legend(loc="upper left", fontsize="small")
    if title:
        ax_h.set_title(title)
    if len(frac):
        ax_f.plot(frac[:, 0], frac[:, 1], "-", color=dark, linewidth=1.2)
    else:
        _no_data(ax_f, "no frames in the dump")
    ax_f.set_ylabel("solid fraction")
    ax_f.set_ylim(0, 1.05)
    ax_f.set_xlabel("time (ms)")
    ax_f.set_xlim(left=0)
    ax_f.grid(alpha=0.3)
    return _save(fig, path)
