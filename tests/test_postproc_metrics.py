"""Metrics on synthetic particle sets and polylines with known answers."""

import numpy as np
import pytest

from sphsplat.postproc import metrics as m

S = 5e-5  # particle spacing (m), as in the paper's cases
XC = 0.3e-3  # impact axis x, off the origin so that centring errors show


def rectangle(nx, ny, x0=XC, y0=0.0, spacing=S):
    """Lattice of nx * ny particles centred on x0 horizontally, bottom row at y0 (z = 0)."""
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    x = x0 + (i.ravel() - (nx - 1) / 2) * spacing
    y = y0 + j.ravel() * spacing
    return np.column_stack([x, y, np.zeros(x.size)])


def square_wave(amplitude, wavelength, periods, x0=0.0):
    """Square profile +-A with vertical steps (repeated x), starting low at x0."""
    pts = []
    for k in range(periods):
        a = x0 + k * wavelength
        pts += [
            (a, -amplitude),
            (a + wavelength / 2, -amplitude),
            (a + wavelength / 2, amplitude),
            (a + wavelength, amplitude),
        ]
        if k < periods - 1:
            pts.append((a + wavelength, -amplitude))
    return np.array(pts)


# -- pieces and spread radius -------------------------------------------------


def test_rectangle_spread_radius_is_half_width():
    pos = rectangle(41, 6)
    pieces = m.find_pieces(pos, m.LINK_FACTOR * S)
    assert pieces.count == 1 and pieces.largest.all()
    # Exact up to float round-off of the lattice coordinates (~1e-19 m).
    assert m.spread_radius(pos, [XC, 0.0, 0.0], (0,)) == pytest.approx(20 * S, rel=1e-12)


def test_3d_horizontal_distance_uses_x_and_y():
    i, j, k = np.meshgrid(np.arange(5), np.arange(3), np.arange(2), indexing="ij")
    center = np.array([1e-3, -2e-3, 7e-3])  # z of the centre must not matter
    pos = np.column_stack([1e-3 + (i.ravel() - 2) * S, -2e-3 + (j.ravel() - 1) * S, k.ravel() * S])
    assert m.spread_radius(pos, center, (0, 1)) == pytest.approx(np.hypot(2 * S, 1 * S), rel=1e-12)
    assert m.horizontal_distance(pos[:1], center, (0, 1))[0] == pytest.approx(np.hypot(2 * S, S))


def test_two_blobs_splat_excludes_the_small_one():
    big = rectangle(21, 5)  # half-width 10 S
    small = rectangle(3, 3, x0=XC + 14 * S, y0=2 * S)  # nearest big column 2 S away > 1.5 S
    pos = np.vstack([small, big])  # small first: the largest piece must not depend on order
    pieces = m.find_pieces(pos, m.LINK_FACTOR * S)
    assert pieces.count == 2
    assert pieces.sizes.tolist() == [105, 9]
    splat = pieces.largest
    assert splat.sum() == 105 and not splat[:9].any()
    assert m.spread_radius(pos[splat], [XC, 0, 0], (0,)) == pytest.approx(10 * S, rel=1e-12)
    # Without excluding the fragment the radius would be 15 S: check it is not.
    assert m.spread_radius(pos, [XC, 0, 0], (0,)) == pytest.approx(15 * S, rel=1e-12)


@pytest.mark.parametrize("gap, pieces", [(1.4, 1), (1.6, 2)])
def test_link_length_is_one_and_a_half_spacings(gap, pieces):
    pos = np.array([[0, 0, 0], [gap * S, 0, 0]])
    assert m.find_pieces(pos, m.LINK_FACTOR * S).count == pieces


def test_isolated_particles_and_empty_set():
    pos = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0.0]])
    assert m.find_pieces(pos, 0.5).count == 3
    empty = m.find_pieces(np.zeros((0, 3)), S)
    assert empty.count == 0 and empty.largest.size == 0
    assert np.isnan(m.spread_radius(np.zeros((0, 3)), [0, 0, 0], (0,)))
    with pytest.raises(ValueError, match="link length"):
        m.find_pieces(pos, 0.0)


# -- oxide front --------------------------------------------------------------


def test_oxide_front_fraction():
    # Columns i = -21..21, spread radius 21 S, front beyond 0.8 r = 16.8 S (between
    # columns, so lattice round-off cannot move a column across it): |i| >= 17.
    pos = rectangle(43, 4)
    col = np.rint((pos[:, 0] - XC) / S).astype(int)
    r = m.spread_radius(pos, [XC, 0, 0], (0,))
    ring = np.abs(col) >= 17
    assert m.oxide_front_fraction(pos, ring, [XC, 0, 0], (0,), r) == 1.0
    assert m.oxide_front_fraction(pos, np.abs(col) <= 16, [XC, 0, 0], (0,), r) == 0.0
    # Oxide spread uniformly (every other row): 10 of the 43 columns are at the front.
    rows = np.rint(pos[:, 1] / S).astype(int)
    uniform = rows % 2 == 0
    assert m.oxide_front_fraction(pos, uniform, [XC, 0, 0], (0,), r) == pytest.approx(10 / 43, rel=1e-12)
    assert np.isnan(m.oxide_front_fraction(pos, np.zeros(len(pos), bool), [XC, 0, 0], (0,), r))


# -- density, fluid mask ------------------------------------------------------


def test_density_variation_and_fluid_mask():
    rho = np.array([6980.0, 7050.0, 6900.0, 6980.0])
    assert m.density_variation(rho, 6980.0) == pytest.approx(80 / 6980, rel=1e-12)
    assert np.isnan(m.density_variation(np.zeros(0), 6980.0))
    assert m.fluid_mask(np.array([1, 2, 3, 1]), (1, 2)).tolist() == [True, True, False, True]


# -- roughness ----------------------------------------------------------------

A = 6.25e-5  # amplitude (m)
LAM = 4e-4  # wavelength (m)


def test_Ra_sine():
    x = np.linspace(0, 4 * LAM, 4001)
    line = np.column_stack([x, 1e-4 + A * np.sin(2 * np.pi * x / LAM)])  # offset: mean line is fitted
    # 0.5 % as asked; the exact polyline integral is off by O((dx/lambda)^2) ~ 1e-5.
    assert m.measured_Ra(line) == pytest.approx(2 * A / np.pi, rel=5e-3)


def test_Ra_square_with_vertical_steps():
    assert m.measured_Ra(square_wave(A, LAM, 5)) == pytest.approx(A, rel=1e-12)


def test_Ra_triangle_from_vertices_only():
    # Vertices only at peaks and valleys: every segment crosses the mean line,
    # so a plain trapezoid of |h - m| would give A instead of A/2.
    x = np.arange(9) * LAM / 2
    line = np.column_stack([x, np.where(np.arange(9) % 2 == 0, -A, A)])
    assert m.measured_Ra(line) == pytest.approx(A / 2, rel=1e-12)
    fine = np.linspace(0, 4 * LAM, 801)
    tri = np.column_stack([fine, A * (2 / np.pi) * np.arcsin(np.sin(2 * np.pi * fine / LAM))])
    assert m.measured_Ra(tri) == pytest.approx(A / 2, rel=5e-3)


def test_Ra_flat_and_bad_polylines():
    assert m.measured_Ra(np.array([[0, 0.2], [1, 0.2]])) == 0.0
    with pytest.raises(ValueError, match="non-decreasing"):
        m.measured_Ra(np.array([[0, 0], [2, 0], [1, 0]]))
    with pytest.raises(ValueError, match="zero horizontal extent"):
        m.measured_Ra(np.array([[1, 0], [1, 2]]))
    with pytest.raises(ValueError, match=r"\(M>=2, 2\)"):
        m.measured_Ra(np.array([[1, 0, 0]]))


# -- penetration --------------------------------------------------------------


def test_penetration_flat_and_square():
    flat = np.array([[-1e-3, 0.0], [1e-3, 0.0]])
    pos = np.array([[0, -0.4 * S, 0], [0, -0.6 * S, 0], [0, S, 0], [5e-4, -3 * S, 0]])
    assert m.penetrated_mask(pos, flat, 1, S).tolist() == [False, True, False, True]
    line = square_wave(A, LAM, 2)  # valley on (0, LAM/2), peak on (LAM/2, LAM)
    pos = np.array(
        [
            [LAM / 4, -A + 0.2 * S, 0],  # in a valley, above its floor
            [3 * LAM / 4, A - S, 0],  # inside a peak: through the wall
            [3 * LAM / 4, A + S, 0],
        ]
    )
    assert m.penetrated_mask(pos, line, 1, S).tolist() == [False, True, False]
    # 3D: vertical axis z, profile along x
    pos3 = np.array([[LAM / 4, 9.0, -A - S], [LAM / 4, -9.0, -A + S]])
    assert m.penetrated_mask(pos3, line, 2, S).tolist() == [True, False]


# -- pores --------------------------------------------------------------------

# One square valley of width W = 20 S and depth D = 10 S between two peaks.
W, D = 20 * S, 10 * S
R0 = S  # wall_r0


def valley_line():
    return np.array([[-W, D / 2], [0, D / 2], [0, -D / 2], [W, -D / 2], [W, D / 2], [2 * W, D / 2]])


def valley_fluid(x_max):
    """Fluid lattice in the valley, kept wall_r0 from the walls, for x <= x_max."""
    xs = np.arange(R0, W - R0 + 1e-12, S)
    ys = np.arange(-D / 2 + R0, D / 2 + 1e-12, S)
    gx, gy = np.meshgrid(xs[xs <= x_max], ys, indexing="ij")
    return np.column_stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)])


def test_pore_fraction_empty_full_and_half_filled_valley():
    args = dict(footprint=(0.0, W), spacing=S, wall_r0=R0, dimension=2, vertical_axis=1)
    assert m.pore_area_fraction(valley_line(), np.zeros((0, 3)), **args) == 1.0
    assert m.pore_area_fraction(valley_line(), valley_fluid(np.inf), **args) == 0.0
    # Fluid columns x = S..W/2 fill samples up to x = W/2 + S (fill radius S).
    # Samples count from 0.5 wall_r0 = S/2 off each wall, so the unfilled share is
    # (W - S/2 - (W/2 + S)) / (W - S) = 8.5/19. Tolerance: one grid cell (S/5)
    # of the 19 S sampled width is 1 %, doubled for the two edges.
    half = m.pore_area_fraction(valley_line(), valley_fluid(W / 2), **args)
    assert half == pytest.approx(8.5 / 19, abs=0.02)


def test_pore_fraction_wide_footprint_over_a_square_profile():
    lam = 8 * S  # valleys (k lam, k lam + 4 S), depth 2A = 2.5 S
    line = square_wave(A, lam, 6)
    footprint = (4 * S, 44 * S)  # starts on a peak, spans five valleys
    # A film resting on the peak tops at the wall standoff (y = A + wall_r0)
    # reaches no valley sample (all are below y = A, i.e. >= S away): all empty.
    xs = np.arange(0, 48 * S, S)
    film = np.column_stack([xs, np.full(xs.size, A + R0), np.zeros(xs.size)])
    assert m.pore_area_fraction(line, film, footprint, S, R0, 2, 1) == 1.0
    # Filling each valley with a lattice wall_r0 off its walls leaves every
    # sample within 0.71 S (< S) of a particle: nothing empty.
    k, col, row = np.meshgrid(np.arange(6), [1, 2, 3], [1, 2], indexing="ij")
    inside = np.column_stack([(k * lam + col * S).ravel(), (-A + row * S).ravel(), np.zeros(k.size)])
    assert m.pore_area_fraction(line, np.vstack([film, inside]), footprint, S, R0, 2, 1) == 0.0


def test_pore_fraction_degenerate_and_3d():
    flat = np.array([[-1.0, 0.0], [1.0, 0.0]])
    assert np.isnan(m.pore_area_fraction(flat, np.zeros((0, 3)), (-0.1, 0.1), S, R0, 2, 1))
    assert np.isnan(m.pore_area_fraction(valley_line(), np.zeros((0, 3)), (0.1, 0.1), S, R0, 2, 1))
    with pytest.raises(ValueError, match="2D only"):
        m.pore_area_fraction(valley_line(), np.zeros((0, 3)), (0.0, W), S, R0, 3, 2)


def test_nearest_neighbour_at_freezing_and_by_solid_proximity():
    """Three frames of a 4 x 3 lattice: a bottom particle freezes in frame 1 with a partner
    moved to 0.3 s from it, a second particle freezes in frame 2 at the lattice's 1 s; the NN at
    freezing is that of the frame it first turns solid (later moves do not change it), and the
    liquid next to the solid (within 1.5 s) is told apart from the rest."""
    from types import SimpleNamespace

    base = rectangle(4, 3)
    sub = np.array([[XC, -S, 0.0]])  # a substrate particle, excluded
    ids = np.arange(1, 14)

    def frame(t, pos, types):
        return SimpleNamespace(ids=ids, types=np.array(types), pos=np.vstack([pos, sub]), time_s=t)

    p1 = base.copy()
    p1[1] = p1[0] + [0.0, 0.3 * S, 0.0]  # particle 2 (liquid) 0.3 s above particle 1
    t0 = [1] * 12 + [2]
    t1 = [3] + [1] * 11 + [2]
    t2 = [3] + [1] * 10 + [3] + [2]
    p2 = p1.copy()
    p2[1] = p2[0] + [0.0, 1.0 * S, 0.0]  # the partner moves back: the frozen one keeps its 0.3
    fid, tf, nn = m.nearest_neighbour_at_freezing(
        [frame(0.0, base, t0), frame(1.0, p1, t1), frame(2.0, p2, t2)], S, 3, [2], 2
    )
    assert list(fid) == [1, 12] and list(tf) == [1.0, 2.0]
    assert nn[0] == pytest.approx(0.3) and nn[1] == pytest.approx(1.0)
    split = m.liquid_nn_by_solid_proximity(p1, np.array(t1[:12]) == 3, S, 1.5 * S)
    # within 1.5 s of particle 1: particle 2 (0.3 s above it), 4 (1 s beside it), 5 (at sqrt 2 s)
    assert split["near_solid"]["count"] == 3
    assert split["away"]["count"] == 12 - 1 - 3
    assert split["near_solid"]["p5"] == pytest.approx(np.percentile([0.3, 1.0, 1.0], 5))
    assert split["away"]["median"] == pytest.approx(1.0)
