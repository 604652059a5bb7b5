"""3D splat metrics (cases 5 and 6) on synthetic lattices with known answers."""

import numpy as np
import pytest

from sphsplat.postproc import metrics as m

S = 1e-4  # particle spacing (m), the paper's 3D spacing
CX, CY = 0.3e-3, -0.2e-3  # impact axis, off the origin so that centring errors show
CENTER = np.array([CX, CY, 5e-3])  # the height of the centre must not matter
AXES = (0, 1)
FLAT = np.array([[-1e-2, 0.0], [1e-2, 0.0]])  # substrate surface z = 0


def disc_cells(n, inner=-1.0):
    """Lattice cells (i, j) of a disc of radius n spacings around the impact axis.

    Offset by half a spacing as the droplet lattice of ``geometry.droplet_particles``
    (no cell on the axis): cell centres at ``(CX + (i + 1/2) S, CY + (j + 1/2) S)``
    for ``inner < |(i + 1/2, j + 1/2)| <= n``. Returns the (C, 2) offsets in spacings.
    """
    k = np.arange(-n - 1, n + 1) + 0.5
    gi, gj = np.meshgrid(k, k, indexing="ij")
    off = np.column_stack([gi.ravel(), gj.ravel()])
    r = np.hypot(off[:, 0], off[:, 1])
    return off[(r <= n) & (r > inner)]


def stack(cells, rows, z0=0.5 * S):
    """Particles above each cell (offsets in spacings) at heights z0 + row S."""
    cells = np.asarray(cells, dtype=float).reshape(-1, 2)
    out = [np.column_stack([CX + cells[:, 0] * S, CY + cells[:, 1] * S, np.full(len(cells), z0 + r * S)]) for r in rows]
    return np.vstack(out) if out else np.zeros((0, 3))


# -- oxide ring ---------------------------------------------------------------


def test_histogram_bins_known_radii_and_overflow():
    R = 1e-3
    q = np.array([0.05, 0.15, 0.15, 0.55, 0.95, 1.0, 1.2])  # r / R; 1.0 -> last bin, 1.2 -> overflow
    angle = np.linspace(0.0, 5.0, q.size)  # any direction around the axis
    pos = np.column_stack([CX + q * R * np.cos(angle), CY + q * R * np.sin(angle), np.linspace(0, 1e-3, q.size)])
    oxide = np.array([0, 1, 0, 1, 1, 1, 1], bool)
    h = m.oxide_radial_histogram(pos, oxide, CENTER, AXES, R, bins=10)
    np.testing.assert_allclose(h["bin_edges_r_over_R"], np.linspace(0, 1, 11), rtol=0, atol=1e-15)
    assert h["totals"].tolist() == [1, 2, 0, 0, 0, 1, 0, 0, 0, 2, 1]
    assert h["counts"].tolist() == [0, 1, 0, 0, 0, 1, 0, 0, 0, 2, 1]
    frac = h["oxide_fraction"]
    assert frac[[0, 1, 5, 9, 10]].tolist() == [0.0, 0.5, 1.0, 1.0, 1.0]
    assert np.isnan(frac[[2, 3, 4, 6, 7, 8]]).all()  # empty bins
    assert (h["n_oxide"], h["n_particles"], h["splat_radius_m"]) == (5, 7, R)
    # Bins 5 and 9 tie at fraction 1: the innermost wins -> centre of [0.5, 0.6).
    assert m.oxide_ring_peak_r_over_R(h, min_particles=1) == pytest.approx(0.55, abs=1e-12)
    # With the default floor of 10 particles per bin no bin qualifies.
    assert np.isnan(m.oxide_ring_peak_r_over_R(h))
    for bad in (0.0, float("nan"), -R):
        with pytest.raises(ValueError, match="splat_radius"):
            m.oxide_radial_histogram(pos, oxide, CENTER, AXES, bad)


def ring_splat(top_layer_oxide, annulus_oxide):
    """Disc splat of radius 20 spacings, 2 layers; R its spread radius, q = r / R per particle."""
    pos = stack(disc_cells(20), [0, 1])
    R = m.spread_radius(pos, CENTER, AXES)
    q = m.horizontal_distance(pos, CENTER, AXES) / R
    # No particle within float round-off of a bin edge (other than q = 1): the
    # expected bins below do not depend on how q * 10 rounds.
    assert np.min(np.abs(q * 10 - np.round(q * 10))[q < 1]) > 1e-6
    oxide = np.zeros(len(pos), bool)
    if top_layer_oxide:
        oxide |= pos[:, 2] > S
    if annulus_oxide:
        oxide |= q > 0.8
    return pos, oxide, R, q


def test_oxide_annulus_gives_the_peak_at_the_circumference():
    pos, oxide, R, q = ring_splat(top_layer_oxide=False, annulus_oxide=True)
    h = m.oxide_radial_histogram(pos, oxide, CENTER, AXES, R)
    assert h["counts"][:8].sum() == 0 and h["counts"][10] == 0  # no oxide inside, none beyond R
    assert h["counts"][8:10].tolist() == h["totals"][8:10].tolist()  # the annulus is all oxide
    assert h["n_particles"] == len(pos) and h["n_oxide"] == int(oxide.sum())
    # Fraction 1 in both annulus bins: the tie goes to the inner one, [0.8, 0.9).
    assert m.oxide_ring_peak_r_over_R(h) == pytest.approx(0.85, abs=1e-12)


def test_skin_plus_ring_peaks_at_the_ring_uniform_skin_does_not():
    # Oxide on the whole top layer (fraction 1/2 in every bin) plus a full ring beyond 0.8 R.
    pos, oxide, R, _ = ring_splat(top_layer_oxide=True, annulus_oxide=True)
    h = m.oxide_radial_histogram(pos, oxide, CENTER, AXES, R)
    np.testing.assert_array_equal(h["oxide_fraction"][:8], 0.5)  # 2 layers, top one oxide: exact
    assert m.oxide_ring_peak_r_over_R(h) == pytest.approx(0.85, abs=1e-12)
    # Uniform skin only: every bin at exactly 1/2; the counts still grow outwards
    # (annulus area), but the fraction peak falls to the first bin: no ring.
    pos, oxide, R, _ = ring_splat(top_layer_oxide=True, annulus_oxide=False)
    h = m.oxide_radial_histogram(pos, oxide, CENTER, AXES, R)
    np.testing.assert_array_equal(h["oxide_fraction"][:10], 0.5)
    assert np.argmax(h["counts"][:10]) >= 8
    assert m.oxide_ring_peak_r_over_R(h) == pytest.approx(0.05, abs=1e-12)
    no_oxide = m.oxide_radial_histogram(pos, np.zeros(len(pos), bool), CENTER, AXES, R)
    assert np.isnan(m.oxide_ring_peak_r_over_R(no_oxide))


# -- splashing ----------------------------------------------------------------


def test_detached_blob_is_splashed_attached_particle_is_not():
    splat = stack(disc_cells(10), [0])
    rim = splat[np.argmax(splat[:, 0])]  # a rim particle at the largest x
    cube = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)], float) * S
    blob = rim + [3 * S, 0, 0] + cube  # 8 particles, nearest splat particle 3 S away (> 1.5 S link)
    near = rim + [1.2 * S, 0, 0]  # 1.2 S (< 1.5 S) from the rim: part of the splat
    pos = np.vstack([blob, splat, near])  # the blob first: the splat must not depend on order
    assert m.splashed_particles(pos, S) == 8
    pieces = m.find_pieces(pos, m.LINK_FACTOR * S)
    assert m.splashed_particles(pieces) == 8 and pieces.count == 2
    assert m.splashed_particles(splat, S) == 0
    assert m.splashed_particles(np.zeros((0, 3)), S) == 0
    lone = np.vstack([splat, rim + [0, 0, 1.6 * S]])  # 1.6 S above the rim particle: its own piece
    assert m.splashed_particles(lone, S) == 1
    with pytest.raises(ValueError, match="spacing"):
        m.splashed_particles(pos)


# -- contact in 3D --------------------------------------------------------------


def contact(pos, is_solid, line=FLAT):
    return m.contact_fraction(pos, is_solid, line, S, 2, horizontal_axes=AXES)


def column_splat(cells, grounded):
    """Per cell: one solid particle and two liquid above it; grounded cells sit 0.5 S above
    the surface, the others are lifted 2 S (lowest particle 2.5 S up, > 1.5 S)."""
    parts, solid = [], []
    for lifted in (False, True):
        sel = cells[grounded != lifted]
        z0 = (2.5 if lifted else 0.5) * S
        parts += [stack(sel, [0], z0), stack(sel, [1, 2], z0)]
        solid += [np.ones(len(sel), bool), np.zeros(2 * len(sel), bool)]
    return np.vstack(parts), np.concatenate(solid)


def test_splat_half_lifted_has_contact_one_half():
    cells = disc_cells(15)
    pos, is_solid = column_splat(cells, grounded=cells[:, 0] < 0)  # x < CX on the substrate
    c = contact(pos, is_solid)
    assert c.columns == len(cells)  # one footprint cell per lattice column
    # Within one column's share of 1/2; with no cell on the line x = CX (the
    # half-spacing offset) the halves are mirror images and the share is exact.
    assert abs(c.fraction - 0.5) <= 1 / c.columns
    assert c.fraction == 0.5 and c.contact_columns == len(cells) // 2
    # The mirror x -> -x maps centre cells to centre cells: both halves split evenly.
    assert (c.centre, c.edge) == (0.5, 0.5)


def test_contact_at_the_centre_only_as_in_the_paper():
    cells = disc_cells(15)
    # Centre cells, in physical terms: closer to the axis than half of R, with R the
    # farthest cell centre plus half a spacing (the 2D definition's (K + 1) s / 2).
    d = np.hypot(cells[:, 0], cells[:, 1]) * S
    centre = d < 0.5 * (d.max() + 0.5 * S)
    pos, is_solid = column_splat(cells, grounded=centre)
    c = contact(pos, is_solid)
    assert c.contact_columns == int(centre.sum()) and c.columns == len(cells)
    assert c.fraction == pytest.approx(centre.sum() / len(cells), rel=1e-12)
    assert (c.centre, c.edge) == (1.0, 0.0)
    # About a quarter of the footprint is "centre" in 3D (inner half of the radius);
    # the lattice edge makes it 0.25 only to within a few per cent.
    assert c.fraction == pytest.approx(0.25, abs=0.03)
    assert contact(pos, np.zeros(len(pos), bool)).fraction == 0.0
    empty = contact(np.zeros((0, 3)), np.zeros(0, bool))
    assert empty.columns == 0 and np.isnan(empty.fraction)


def test_hole_inside_the_splat_is_footprint_without_contact():
    ring, full = disc_cells(15, inner=5), disc_cells(15)  # annulus 5 < r <= 15 S: a hole on the axis
    pos = stack(ring, [0])
    c = contact(pos, np.ones(len(pos), bool))
    # The hole's cells are enclosed, so they belong to the footprint (as an empty
    # column between x_min and x_max does in 2D): the footprint is the full disc.
    assert c.columns == len(full) and c.contact_columns == len(ring)
    assert c.fraction == pytest.approx(len(ring) / len(full), rel=1e-12)
    # Centre cells (physical terms, as above) reach about 7.7 S: only those beyond 5 S touch.
    d = np.hypot(full[:, 0], full[:, 1]) * S
    centre = d < 0.5 * (d.max() + 0.5 * S)
    assert c.centre == pytest.approx((centre & (d > 5 * S)).sum() / centre.sum(), rel=1e-12)
    assert c.edge == 1.0  # the whole rim touches


def test_one_cell_wide_3d_splat_matches_2d():
    # The 2D test's film: 40 columns along x, solid on the substrate in columns 10..29.
    k = np.arange(40)
    film = np.vstack(
        [
            np.column_stack([X, np.full(40, CY), np.full(40, z)])
            for X, z in [(CX + k * S, 1.5 * S), (CX + k * S, 2.5 * S)]
        ]
    )
    solid = np.column_stack([CX + k[10:30] * S, np.full(20, CY), np.full(20, 0.5 * S)])
    pos = np.vstack([film, solid])
    is_solid = np.arange(len(pos)) >= len(film)
    two = m.contact_fraction(pos[:, [0, 2, 1]], is_solid, FLAT, S, 1)  # same set, z -> y
    three = contact(pos, is_solid)
    assert (
        (three.fraction, three.centre, three.edge, three.columns, three.contact_columns)
        == (two.fraction, two.centre, two.edge, two.columns, two.contact_columns)
        == (0.5, 1.0, 0.0, 40, 20)
    )


@pytest.mark.parametrize("height, touching", [(1.4, True), (1.6, False)])
def test_contact_threshold_in_3d(height, touching):
    pos = stack(disc_cells(3), [0], z0=height * S)
    assert contact(pos, np.ones(len(pos), bool)).fraction == (1.0 if touching else 0.0)


def test_contact_3d_uses_the_surface_under_each_particle():
    # Surface 3 S lower for x < CX (a step along x, extruded along y): the left half's
    # particles at -2.5 S sit 0.5 S above their floor; the right half at 2 S is 2 S up.
    line = np.array([[-1e-2, -3 * S], [CX, -3 * S], [CX, 0.0], [1e-2, 0.0]])
    cells = disc_cells(8)
    left = cells[:, 0] < 0
    pos = np.vstack([stack(cells[left], [0], z0=-2.5 * S), stack(cells[~left], [0], z0=2.0 * S)])
    c = contact(pos, np.ones(len(pos), bool), line)
    assert c.contact_columns == int(left.sum()) and c.fraction == 0.5


def test_contact_rejects_other_axes():
    with pytest.raises(ValueError, match="horizontal_axes"):
        m.contact_fraction(np.zeros((2, 3)), np.ones(2, bool), FLAT, S, 2, horizontal_axes=(1,))


# -- front height and solid fraction in 3D ----------------------------------------


def test_front_height_3d_disc():
    cells = disc_cells(10)
    core = np.hypot(cells[:, 0], cells[:, 1]) < 4  # 3 solid rows in the core, 1 elsewhere
    pos = np.vstack([stack(cells[core], [0, 1, 2]), stack(cells[~core], [0])])
    origin = pos[:, :2].min(axis=0)
    mean, peak = m.front_height(pos, FLAT, S, 2, AXES, origin)
    # Exact up to float round-off (the heights are sums of a few multiples of S).
    assert mean == pytest.approx((3 * core.sum() + (~core).sum()) / len(cells) * S, rel=1e-12)
    assert peak == pytest.approx(3 * S, rel=1e-12)
    assert m.front_height(pos, FLAT, S, 2, AXES) == pytest.approx((mean, peak), rel=1e-12)  # default origin


def test_front_height_3d_step_surface_along_x():
    # Surface at 0 for x < CX and 2 S beyond (extruded along y). Two solid rows on the
    # surface everywhere: 2 S in every column, once the local surface is subtracted.
    line = np.array([[-1e-2, 0.0], [CX, 0.0], [CX, 2 * S], [1e-2, 2 * S]])
    cells = disc_cells(6)
    left = cells[:, 0] < 0
    pos = np.vstack([stack(cells[left], [0, 1]), stack(cells[~left], [0, 1], z0=2.5 * S)])
    mean, peak = m.front_height(pos, line, S, 2, AXES)
    assert mean == pytest.approx(2 * S, rel=1e-12) and peak == pytest.approx(2 * S, rel=1e-12)


def test_solid_fraction_3d_types():
    liquid, substrate, solid = 1, 2, 3
    types = np.r_[np.full(300, liquid), np.full(100, solid), np.full(1000, substrate)]
    assert m.solid_fraction(types, solid, (liquid, solid)) == 0.25  # substrate excluded


def test_nearest_neighbour_spacing_of_a_lattice_and_of_pairs():
    from sphsplat.postproc.metrics import nearest_neighbour_spacing

    s = 1e-4
    g = np.stack(np.meshgrid(np.arange(6), np.arange(6), np.arange(6), indexing="ij"), -1).reshape(-1, 3) * s
    assert nearest_neighbour_spacing(g, s) == {"p5": pytest.approx(1.0), "median": pytest.approx(1.0)}
    # every particle with a partner 0.3 spacings away: both statistics drop to 0.3
    paired = np.vstack([g, g + [0.3 * s, 0, 0]])
    got = nearest_neighbour_spacing(paired, s)
    assert got["p5"] == pytest.approx(0.3) and got["median"] == pytest.approx(0.3)
    assert nearest_neighbour_spacing(g[:1], s) == {"p5": None, "median": None}
