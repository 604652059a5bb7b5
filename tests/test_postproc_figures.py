"""Figures: files are PNGs and show each particle role in its colour (2D and 3D)."""

from pathlib import Path

import numpy as np
import pytest
from matplotlib.colors import to_rgb
from matplotlib.image import imread

from sphsplat.postproc.case import Case
from sphsplat.postproc.dumps import Frame
from sphsplat.postproc.figures import ROLE_STYLE, paper_spread_points, plot_snapshots, plot_spread_radius

S = 5e-5


def make_case(dimension):
    return Case(
        path=Path("case.json"),
        name="fig",
        dimension=dimension,
        spacing_m=S,
        rho0_kg_m3=6980.0,
        vertical_axis=dimension - 1,
        droplet_radius_m=1e-3,
        droplet_center_m=np.zeros(3),
        substrate_kind="smooth",
        surface_polyline_m=np.array([[-1e-3, 0.0], [1e-3, 0.0]]),
        types={"liquid": 1, "oxide": 2, "substrate": 3},
        masses_kg={1: 1.0, 2: 1.0, 3: 1.0},
        dt_s=1e-5,
        dump_every_steps=50,
        snapshot_ms=(0.5,),
        wall_r0_m=S,
    )


def make_frame(dimension, time_s):
    """Substrate row at height 0, a liquid block above it, oxide on the block's top row."""
    v = dimension - 1
    pos, types = [], []
    for i in range(-20, 21):
        for k in [0] if dimension == 2 else [-1, 0, 1]:  # 3D: three rows across y
            p = np.zeros(3)
            p[0], p[v] = i * S, -S
            if dimension == 3:
                p[1] = k * S
            pos.append(p.copy())
            types.append(3)
            if abs(i) <= 8:
                for j in range(6):
                    p[v] = (1 + j) * S
                    pos.append(p.copy())
                    types.append(2 if j == 5 else 1)
    n = len(pos)
    return Frame(0, time_s, np.arange(1, n + 1), np.array(types), np.array(pos), np.zeros((n, 3)), np.full(n, 6980.0))


def colour_pixels(image, colour, tol=0.05):
    """Number of pixels within ``tol`` (per RGB channel, of 1) of ``colour``."""
    rgb = image[..., :3]
    return int(np.count_nonzero(np.all(np.abs(rgb - np.array(to_rgb(colour))) < tol, axis=-1)))


def retyped(frame, t):
    """The frame with type ``t`` turned into a type no role names (drawn as "other")."""
    types = np.where(frame.types == t, 99, frame.types)
    return Frame(frame.step, frame.time_s, frame.ids, types, frame.pos, frame.vel, frame.rho)


@pytest.mark.parametrize("dimension", [2, 3])
def test_snapshot_panel_shows_each_role(tmp_path, dimension):
    case = make_case(dimension)
    frames = [make_frame(dimension, 5e-4), make_frame(dimension, 7e-3)]
    image = imread(plot_snapshots(frames, case, tmp_path / "snap.png"))
    for role in ("substrate", "liquid", "oxide"):
        # Control: the same panel (same layout) with that role's particles drawn
        # as "other". Axes, text and anti-aliasing also make grey/dark pixels, so
        # the role's markers must add at least 1000 pixels of its colour (each
        # panel shows >= 17 such markers of >= 2 px radius at 200 dpi).
        # 0.05 per channel separates the role colours, which differ by >= 0.17.
        control = imread(plot_snapshots([retyped(f, case.types[role]) for f in frames], case, tmp_path / "control.png"))
        colour = ROLE_STYLE[role].color
        added = colour_pixels(image, colour) - colour_pixels(control, colour)
        assert added >= 1000, role


def test_snapshot_panel_without_frames(tmp_path):
    image = imread(plot_snapshots([], make_case(2), tmp_path / "empty.png"))
    assert colour_pixels(image, ROLE_STYLE["substrate"].color) == 0


def test_spread_plot_and_paper_points(tmp_path):
    assert paper_spread_points({"spread_radius_30ms_mm": 2.91, "other": 1, "spread_radius_7.5ms_mm": 1.2}) == [
        (7.5, 1.2),
        (30.0, 2.91),
    ]
    assert paper_spread_points({}) == []
    path = plot_spread_radius(
        [[0, 1.0], [15, 2.0], [30, 2.5]], tmp_path / "spread.png", {"spread_radius_30ms_mm": 2.91}, title="case1"
    )
    image = imread(path)
    assert colour_pixels(image, ROLE_STYLE["substrate"].color) > 100  # the simulation curve
    assert colour_pixels(image, "tab:red") > 100  # the paper mark and guide line
    assert imread(plot_spread_radius([], tmp_path / "none.png")).shape[2] in (3, 4)
