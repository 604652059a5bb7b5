"""Solidification metrics on synthetic particle sets with known answers."""

import numpy as np
import pytest

from sphsplat.postproc import metrics as m

S = 5e-5  # particle spacing (m)
X0 = 0.3e-3  # splat's leftmost column, off the origin so that anchoring errors show
FLAT = np.array([[-1e-2, 0.0], [1e-2, 0.0]])  # substrate surface y = 0


def columns(cols, rows, y0=0.5 * S, x0=X0):
    """Particles at x = x0 + k S for k in ``cols``, y = y0 + j S for j in ``rows`` (z = 0)."""
    k, j = np.meshgrid(np.asarray(cols, float), np.asarray(rows, float), indexing="ij")
    return np.column_stack([x0 + k.ravel() * S, y0 + j.ravel() * S, np.zeros(k.size)])


# -- columns, solid fraction ----------------------------------------------------


def test_column_index_centres_and_edges():
    x = X0 + np.array([0.0, 0.49, -0.49, 0.51, 3.0, -2.0]) * S
    assert m.column_index(x, X0, S).tolist() == [0, 0, 0, 1, 3, -2]
    with pytest.raises(ValueError, match="spacing"):
        m.column_index(x, X0, 0.0)


def test_solid_fraction_counts_liquid_oxide_solid_not_substrate():
    liquid, substrate, solid, oxide = 1, 2, 3, 4
    types = np.array([liquid, liquid, solid, solid, solid, substrate, substrate, oxide])
    assert m.solid_fraction(types, solid, (liquid, oxide, solid)) == 0.5  # 3 of 6
    assert m.solid_fraction(np.full(4, solid), solid, (liquid, solid)) == 1.0
    assert np.isnan(m.solid_fraction(np.array([substrate]), solid, (liquid, solid)))


# -- front height ---------------------------------------------------------------


def test_block_of_three_rows_has_front_height_three_spacings():
    block = columns(range(11), range(3))  # rows at 0.5, 1.5, 2.5 S: top edge at 3 S
    mean, peak = m.front_height(block, FLAT, S, 1)
    assert mean == pytest.approx(3 * S, rel=1e-12) and peak == pytest.approx(3 * S, rel=1e-12)


def test_front_height_mean_and_max_over_columns():
    # column k holds k + 1 solid rows (k = 0..4): heights 1..5 S, mean 3 S, max 5 S
    pos = np.vstack([columns([k], range(k + 1)) for k in range(5)])
    mean, peak = m.front_height(pos, FLAT, S, 1)
    assert mean == pytest.approx(3 * S, rel=1e-12) and peak == pytest.approx(5 * S, rel=1e-12)
    # Lifting the whole set by 2 S lifts the front by 2 S (the tops count, not the thickness).
    mean2, peak2 = m.front_height(pos + [0, 2 * S, 0], FLAT, S, 1)
    assert mean2 == pytest.approx(5 * S, rel=1e-12) and peak2 == pytest.approx(7 * S, rel=1e-12)
    assert all(np.isnan(m.front_height(np.zeros((0, 3)), FLAT, S, 1)))


def test_front_height_subtracts_the_local_surface():
    # Surface steps from 0 to 2 S at x = X0 + 4.5 S (a column edge). Left 5 columns:
    # 2 rows on y = 0 -> 2 S; right 5 columns: 3 rows on y = 2 S -> 3 S.
    step = X0 + 4.5 * S
    line = np.array([[-1e-2, 0.0], [step, 0.0], [step, 2 * S], [1e-2, 2 * S]])
    pos = np.vstack([columns(range(5), range(2)), columns(range(5, 10), range(3), y0=2.5 * S)])
    mean, peak = m.front_height(pos, line, S, 1)
    assert mean == pytest.approx(2.5 * S, rel=1e-12) and peak == pytest.approx(3 * S, rel=1e-12)


def test_front_height_columns_follow_the_origin():
    # Two particles 0.6 S apart in x. Default origin (the left one): columns 0 and 1,
    # heights 1 S and 3 S, mean 2 S. Origin 0.3 S to the right: column 0 spans
    # [X0 - 0.2 S, X0 + 0.8 S) and holds both: one column of height 3 S.
    pos = np.array([[X0, 0.5 * S, 0], [X0 + 0.6 * S, 2.5 * S, 0]])
    assert m.front_height(pos, FLAT, S, 1)[0] == pytest.approx(2 * S, rel=1e-12)
    assert m.front_height(pos, FLAT, S, 1, origin=[X0 + 0.3 * S])[0] == pytest.approx(3 * S, rel=1e-12)


def test_front_height_3d_uses_cells_over_x_and_y():
    # 3 x 3 cells; the centre cell holds 4 rows, the others 1: mean (8 + 4) / 9 S, max 4 S.
    pos = []
    for i in range(3):
        for j in range(3):
            for r in range(4 if (i, j) == (1, 1) else 1):
                pos.append([X0 + i * S, -1e-3 + j * S, (r + 0.5) * S])
    mean, peak = m.front_height(np.array(pos), FLAT, S, 2, horizontal_axes=(0, 1))
    assert mean == pytest.approx(12 / 9 * S, rel=1e-12) and peak == pytest.approx(4 * S, rel=1e-12)


# -- contact --------------------------------------------------------------------

N = 40  # footprint columns k = 0..39; centre columns |4k - 78| < 40: k = 10..29 (20 of them)
CENTRE = np.arange(10, 30)
EDGE = np.setdiff1d(np.arange(N), CENTRE)


def splat_with_solid(contact_cols, lifted_cols=()):
    """Liquid film (rows 1..2) over all N columns; solid at row 0 (0.5 S above the surface)
    in ``contact_cols``, solid from 2.5 S up (a gap) in ``lifted_cols``."""
    liquid = columns(range(N), [1, 2])
    solid = [columns(contact_cols, [0])] if len(contact_cols) else []
    if len(lifted_cols):
        solid.append(columns(lifted_cols, [0, 1], y0=2.5 * S))
    solid = np.vstack(solid) if solid else np.zeros((0, 3))
    pos = np.vstack([liquid, solid])
    return pos, np.arange(len(pos)) >= len(liquid)


def test_contact_half_of_the_footprint_centre_only():
    pos, is_solid = splat_with_solid(CENTRE)
    c = m.contact_fraction(pos, is_solid, FLAT, S, 1)
    assert (c.columns, c.contact_columns) == (N, 20)
    assert (c.fraction, c.centre, c.edge) == (0.5, 1.0, 0.0)


def test_contact_left_half_splits_evenly():
    pos, is_solid = splat_with_solid(np.arange(20))  # k = 0..19: 10 centre + 10 edge columns
    c = m.contact_fraction(pos, is_solid, FLAT, S, 1)
    assert (c.fraction, c.centre, c.edge) == (0.5, 0.5, 0.5)


def test_contact_poor_at_the_edge_as_in_the_paper():
    # Centre solid on the substrate, edge solid lifted 2.5 S (> 1.5 S): no contact there.
    pos, is_solid = splat_with_solid(CENTRE, lifted_cols=EDGE)
    c = m.contact_fraction(pos, is_solid, FLAT, S, 1)
    assert (c.fraction, c.centre, c.edge) == (0.5, 1.0, 0.0)
    assert m.contact_fraction(pos, np.zeros(len(pos), bool), FLAT, S, 1).fraction == 0.0
    empty = m.contact_fraction(np.zeros((0, 3)), np.zeros(0, bool), FLAT, S, 1)
    assert empty.columns == 0 and np.isnan(empty.fraction)


@pytest.mark.parametrize("height, touching", [(1.4, True), (1.6, False)])
def test_contact_threshold_is_one_and_a_half_spacings(height, touching):
    pos = columns(range(4), [0], y0=height * S)
    c = m.contact_fraction(pos, np.ones(4, bool), FLAT, S, 1)
    assert c.fraction == (1.0 if touching else 0.0)


def test_contact_uses_the_surface_under_each_particle():
    # A valley 3 S deep under columns 2..5: solid 0.5 S above its floor touches; a
    # particle at the same height above a peak (3.5 S above the surface there) does not.
    lo, hi = X0 + 1.5 * S, X0 + 5.5 * S
    line = np.array([[-1e-2, 0.0], [lo, 0.0], [lo, -3 * S], [hi, -3 * S], [hi, 0.0], [1e-2, 0.0]])
    pos = np.vstack([columns(range(8), [0], y0=0.5 * S), columns(range(2, 6), [0], y0=-2.5 * S)])
    is_solid = np.arange(len(pos)) >= 8  # only the valley particles are solid
    c = m.contact_fraction(pos, is_solid, line, S, 1)
    assert c.columns == 8 and c.contact_columns == 4
    # 8 columns: centre |4k - 14| < 8: k = 2..5, exactly the valley.
    assert (c.centre, c.edge) == (1.0, 0.0)


# -- multi-droplet: labels, boundaries, unbonded edges --------------------------


def test_droplet_labels_from_id_ranges():
    ids = np.array([1, 5, 6, 10, 11, 2000])
    assert m.droplet_labels(ids, [(1, 1, 5), (2, 6, 10)]).tolist() == [1, 1, 2, 2, 0, 0]


def test_splat_boundaries_stacked_blocks_touch_along_k_pairs():
    k = 7
    a = columns(range(10), range(3))  # droplet 1, top row at 2.5 S
    b = columns(range(3, 3 + k), range(2), y0=3.7 * S)  # droplet 2, 1.2 S above over k columns
    pos = np.vstack([a, b])
    label = np.r_[np.ones(len(a), int), np.full(len(b), 2)]
    # Vertical neighbours at 1.2 S count; the diagonals at sqrt(1 + 1.44) = 1.56 S do not.
    assert m.splat_boundaries(pos, label, S) == k
    assert m.splat_boundaries(pos, np.ones(len(pos), int), S) == 0  # one droplet: no boundary
    assert m.splat_boundaries(pos, np.r_[np.ones(len(a), int), np.zeros(len(b), int)], S) == 0


def test_splat_boundaries_side_by_side_count_diagonals():
    n = 4  # rows; blocks one spacing apart: n horizontal + 2 (n - 1) diagonal (sqrt 2 S) pairs
    a, b = columns(range(3), range(n)), columns(range(3, 6), range(n))
    label = np.r_[np.ones(len(a), int), np.full(len(b), 2)]
    assert m.splat_boundaries(np.vstack([a, b]), label, S) == n + 2 * (n - 1)
    far = np.vstack([a, b + [2 * S, 0, 0]])  # 3 S apart
    assert m.splat_boundaries(far, label, S) == 0
    assert m.splat_boundaries(np.zeros((0, 3)), np.zeros(0, int), S) == 0


def test_unbonded_edge_single_splat_with_lifted_edges():
    # 20 solid columns; the outer 3 on each side lifted 2 S (lowest at 2.5 S): 6 S unbonded.
    body = columns(range(3, 17), range(3))
    lifted = np.vstack([columns(range(3), range(3), y0=2.5 * S), columns(range(17, 20), range(3), y0=2.5 * S)])
    pos = np.vstack([body, lifted])
    one = np.ones(len(pos), int)
    assert m.unbonded_edge_length(pos, one, FLAT, S, 1) == pytest.approx(6 * S, rel=1e-12)
    # consistent with contact_fraction: 14 of the 20 solid columns touch
    assert m.contact_fraction(pos, np.ones(len(pos), bool), FLAT, S, 1).contact_columns == 14
    assert m.unbonded_edge_length(body, np.ones(len(body), int), FLAT, S, 1) == 0.0
    assert m.unbonded_edge_length(np.zeros((0, 3)), np.zeros(0, int), FLAT, S, 1) == 0.0


def test_unbonded_edge_second_splat_on_the_first():
    a = columns(range(10), range(3))  # droplet 1 on the substrate, top row at 2.5 S
    b_on_a = columns(range(2, 8), [0, 1], y0=3.5 * S)  # 1 S above a's top: bonded
    b_gap = columns(range(8, 10), [0], y0=4.5 * S)  # 2 S above a's top: unbonded (2 columns)
    b_down = columns(range(10, 13), range(4))  # beyond a, on the substrate: bonded
    b_lift = columns(range(13, 16), range(2), y0=2.5 * S)  # beyond a, 2.5 S up: unbonded (3)
    b = np.vstack([b_on_a, b_gap, b_down, b_lift])
    pos = np.vstack([a, b])
    label = np.r_[np.ones(len(a), int), np.full(len(b), 2)]
    assert m.unbonded_edge_length(pos, label, FLAT, S, 1) == pytest.approx(5 * S, rel=1e-12)
    # What lies *below* counts: droplet 1's solid above droplet 2 does not support it.
    cap = columns(range(10, 13), [0], y0=10.5 * S)
    label2 = np.r_[label, np.ones(len(cap), int)]
    # The cap itself (droplet 1, 10.5 S, above droplet 2's top at 3.5 S: gap 7 S) is unbonded.
    assert m.unbonded_edge_length(np.vstack([pos, cap]), label2, FLAT, S, 1) == pytest.approx(8 * S, rel=1e-12)


# -- solidification time --------------------------------------------------------


def test_solidification_time_first_frame_without_liquid():
    times = [0.0, 10.0, 20.0, 30.0]
    assert m.solidification_time(times, [5, 2, 0, 0]) == 20.0
    assert m.solidification_time(times, [5, 0, 3, 0], eligible=[True, False, True, True]) == 30.0
    assert np.isnan(m.solidification_time(times, [5, 2, 1, 1]))
    assert np.isnan(m.solidification_time([], []))
