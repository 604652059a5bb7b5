"""3D figures (Figs. 8-11, oxide histogram): PNG files, role colours, cuts; no display (every test)."""

import os
import sys
from pathlib import Path

import numpy as np
import pytest
from matplotlib.colors import to_rgb
from matplotlib.image import imread

from sphsplat.postproc import figures3d as f3
from sphsplat.postproc import metrics as m
from sphsplat.postproc.case import Case
from sphsplat.postproc.dumps import Frame
from sphsplat.postproc.figures import ROLE_STYLE

S = 1e-4  # the paper's 3D spacing (m)
LIQUID, OXIDE, SUBSTRATE, SOLID = 1, 2, 3, 4
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def make_case(types=None, dimension=3):
    types = types or {"liquid": LIQUID, "oxide": OXIDE, "substrate": SUBSTRATE}
    return Case(
        path=Path("case.json"),
        name="fig3d",
        dimension=dimension,
        spacing_m=S,
        rho0_kg_m3=6980.0,
        vertical_axis=dimension - 1,
        droplet_radius_m=0.6e-3,
        droplet_center_m=np.array([0.0, 0.0, 0.7e-3]),
        substrate_kind="smooth",
        surface_polyline_m=np.array([[-3e-3, 0.0], [3e-3, 0.0]]),
        types=types,
        masses_kg={t: 1.0 for t in types.values()},
        dt_s=1e-5,
        dump_every_steps=50,
        snapshot_ms=(0.5, 30.0),
        wall_r0_m=S,
    )


def half_offset(n):
    """Lattice offsets (spacings) at half spacings, -n + 1/2 .. n - 1/2, as the droplet lattice."""
    return np.arange(-n, n) + 0.5


def sphere(radius_cells=6, z=0.7e-3):
    """Droplet lattice (half-spacing offset in x, y) with an oxide skin one spacing thick."""
    h, v = half_offset(radius_cells + 1), np.arange(-radius_cells - 1, radius_cells + 2)
    g = np.stack(np.meshgrid(h, h, v, indexing="ij"), -1).reshape(-1, 3) * S
    r = np.linalg.norm(g, axis=1)
    keep = r <= radius_cells * S
    pos = g[keep] + [0, 0, z]
    return pos, np.where(r[keep] > (radius_cells - 1) * S, OXIDE, LIQUID)


def disc(radius_cells=15, ring_from=0.8):
    """Splat: two layers over a disc, oxide beyond ring_from * radius (the paper's ring)."""
    h = half_offset(radius_cells + 1)
    g = np.stack(np.meshgrid(h, h, indexing="ij"), -1).reshape(-1, 2)
    g = g[np.hypot(g[:, 0], g[:, 1]) <= radius_cells]
    pos = np.vstack([np.column_stack([g * S, np.full(len(g), (k + 0.5) * S)]) for k in range(2)])
    r = np.hypot(pos[:, 0], pos[:, 1])
    return pos, np.where(r > ring_from * radius_cells * S, OXIDE, LIQUID)


def substrate():
    g = np.stack(np.meshgrid(np.arange(-20, 21) * S, np.arange(-20, 21) * S, [-0.5 * S], indexing="ij"), -1)
    return g.reshape(-1, 3)


def frame(pos, types, time_s):
    sub = substrate()
    pos = np.vstack([pos, sub])
    types = np.r_[types, np.full(len(sub), SUBSTRATE)]
    n = len(pos)
    return Frame(0, time_s, np.arange(1, n + 1), types, pos, np.zeros((n, 3)), np.full(n, 6980.0))


def retyped(fr, old, new):
    return Frame(fr.step, fr.time_s, fr.ids, np.where(fr.types == old, new, fr.types), fr.pos, fr.vel, fr.rho)


def colour_pixels(image, colour, tol=0.05):
    """Pixels within ``tol`` per RGB channel (of 1) of ``colour``; 0.05 separates the role
    colours (black, grey 0.62, orange, blue), which differ by >= 0.3 in some channel."""
    return int(np.count_nonzero(np.all(np.abs(image[..., :3] - np.array(to_rgb(colour))) < tol, axis=-1)))


def is_png(path):
    return Path(path).read_bytes()[:8] == PNG_SIGNATURE


#: Modules whose import would mean a display or a GUI event loop: pyplot (picks an
#: interactive backend when one is available) and the GUI toolkits of matplotlib's backends.
BLOCKED = ("matplotlib.pyplot", "tkinter", "_tkinter", "PyQt5", "PyQt6", "PySide2", "PySide6", "gi", "wx")


@pytest.fixture(autouse=True)
def no_display(monkeypatch):
    """No display, and importing pyplot or a GUI toolkit raises ImportError (a None entry in
    sys.modules), for every test of this file; undone after each test."""
    for name in ("DISPLAY", "WAYLAND_DISPLAY"):
        monkeypatch.delenv(name, raising=False)
    for name in BLOCKED:
        monkeypatch.setitem(sys.modules, name, None)


@pytest.fixture(scope="module")
def frames():
    return [frame(*sphere(), 5e-4), frame(*disc(), 0.03)]


# -- selections ---------------------------------------------------------------


def test_quarter_cut_removes_exactly_one_quarter():
    pos, _ = disc()  # symmetric about both axes through the impact axis, no particle on them
    keep = f3.quarter_cut_mask(pos, [0.0, 0.0, 0.7e-3])
    assert 4 * (~keep).sum() == len(pos)
    assert not ((pos[~keep, 0] <= 0) | (pos[~keep, 1] <= 0)).any()  # only x > 0 and y > 0 go


def test_slab_holds_one_lattice_layer():
    pos, _ = sphere()  # x on half spacings: the layers nearest x = 0 are at -S/2 and +S/2
    slab = f3.slab_mask(pos, 0, 0.0, S)
    assert slab.any() and np.all(pos[slab, 0] == -0.5 * S)  # exactly one layer, the lower one
    assert np.array_equal(slab, pos[:, 0] == -0.5 * S)
    # Any one-spacing slab holds one layer, wherever it is centred.
    for value in (0.3 * S, 0.5 * S, 2.05 * S):
        assert np.unique(pos[f3.slab_mask(pos, 0, value, S), 0]).size == 1


# -- figures ------------------------------------------------------------------


def test_views_show_oxide_black_and_liquid_grey(tmp_path, frames):
    case = make_case()
    splat = frames[1:]  # one panel: the 30 ms splat, with liquid inside an oxide ring
    path = f3.plot_views_3d(splat, case, tmp_path / "views.png", title="case5")
    assert path == tmp_path / "views.png" and is_png(path)
    image = imread(path)
    for role, t in (("oxide", OXIDE), ("liquid", LIQUID)):
        # Control: the same figure with that role drawn as "other" (blue). Axes, text,
        # grid and anti-aliasing make dark and grey pixels in both; the role's markers
        # must add at least 500 pixels of its colour. The panel shows > 200 markers of
        # each role, >= 1.5 px in radius at 200 dpi (>= 7 px each), so 500 is a low floor.
        control = imread(f3.plot_views_3d([retyped(f, t, 99) for f in splat], case, tmp_path / "c.png", title="case5"))
        colour = ROLE_STYLE[role].color
        assert colour_pixels(image, colour) - colour_pixels(control, colour) >= 500, role


def test_liquid_and_oxide_apart(tmp_path, frames):
    path = f3.plot_liquid_oxide_apart(frames[1], make_case(), tmp_path / "apart.png")
    assert is_png(path)
    image = imread(path)
    left, right = image[:, : image.shape[1] // 2], image[:, image.shape[1] // 2 :]
    grey, black = ROLE_STYLE["liquid"].color, ROLE_STYLE["oxide"].color
    # (a) holds the liquid, (b) the oxide. The other panel still has some of that
    # colour (anti-aliased edges of black markers pass through grey; tick labels are
    # black), so the test is a ratio: 3 is far below what the markers give (> 10).
    assert colour_pixels(left, grey) > 3 * colour_pixels(right, grey)
    assert colour_pixels(right, black) > 3 * colour_pixels(left, black)


@pytest.mark.parametrize("axis", [0, 1])
def test_cross_section(tmp_path, frames, axis):
    case = make_case()
    path = f3.plot_cross_section(frames[1], case, tmp_path / f"x{axis}.png", axis=axis, value=0.0)
    assert is_png(path)
    image = imread(path)
    # One layer of the splat: 2 rows x ~30 columns of each colour's markers, 1 spacing
    # (about 20 px at this scale) wide: far more than 200 pixels of each.
    assert colour_pixels(image, ROLE_STYLE["oxide"].color) > 200
    assert colour_pixels(image, ROLE_STYLE["liquid"].color) > 200
    with pytest.raises(ValueError, match="axis"):
        f3.plot_cross_section(frames[1], case, tmp_path / "bad.png", axis=2)


def test_quarter_cut_shows_solid_black(tmp_path, frames):
    case = make_case({"liquid": LIQUID, "substrate": SUBSTRATE, "solid": SOLID})
    # Case 6 style: no oxide; the lowest layer of the splat and the sphere's bottom solid.
    cold = [retyped(f, OXIDE, LIQUID) for f in frames]
    cold = [
        Frame(
            f.step,
            f.time_s,
            f.ids,
            np.where((f.types == LIQUID) & (f.pos[:, 2] < 2.5 * S), SOLID, f.types),
            f.pos,
            f.vel,
            f.rho,
        )
        for f in cold
    ]
    path = f3.plot_quarter_cut(cold, case, tmp_path / "quarter.png", title="case6")
    assert is_png(path)
    control = imread(f3.plot_quarter_cut([retyped(f, SOLID, 99) for f in cold], case, tmp_path / "c.png"))
    black = ROLE_STYLE["solid"].color
    # The solid layer shows on the cut faces and under the sphere: >= 200 more black
    # pixels than the control (its markers are >= 7 px each, dozens of them visible).
    assert colour_pixels(imread(path), black) - colour_pixels(control, black) >= 200


def test_oxide_histogram_plot(tmp_path):
    pos, types = disc()
    R = m.spread_radius(pos, [0, 0, 0], (0, 1))
    hist = m.oxide_radial_histogram(pos, types == OXIDE, [0, 0, 0], (0, 1), R)
    assert m.oxide_ring_peak_r_over_R(hist) > 0.8
    image = imread(f3.plot_oxide_histogram(hist, tmp_path / "hist.png", title="case5 30 ms"))
    assert colour_pixels(image, "black") > 1000  # two bars of fraction ~1, a tenth of the axis wide
    assert colour_pixels(image, "tab:red") > 100  # the dashed peak line across the panel


def test_empty_and_2d_inputs(tmp_path):
    assert is_png(f3.plot_views_3d([], make_case(), tmp_path / "empty.png"))
    with pytest.raises(ValueError, match="3D"):
        f3.plot_views_3d([frame(*disc(), 0.0)], make_case(dimension=2), tmp_path / "2d.png")


def test_the_display_guard_blocks_pyplot_and_gui_toolkits():
    # Every test in this file runs under no_display (autouse): this checks the guard
    # itself, so that the figure tests passing means no figure touched a display.
    with pytest.raises(ImportError):
        import matplotlib.pyplot  # noqa: F401
    with pytest.raises(ImportError):
        import tkinter  # noqa: F401
    assert "DISPLAY" not in os.environ
    assert not any("pyplot" in name for name in vars(f3))  # no pyplot reference kept at import
