"""Solidifying runs end to end on synthetic run folders (no LAMMPS): case.json with a solid
type, thermal block and droplets list; dumps with T and fl columns and a droplet inserted
later; the metrics, snapshot and front-height figures."""

import json

import numpy as np
import pytest
from matplotlib.colors import to_rgb
from matplotlib.image import imread

from sphsplat.postproc.analyze import analyze_run
from sphsplat.postproc.case import load_case
from sphsplat.postproc.dumps import DumpTrajectory, Frame, write_dump
from sphsplat.postproc.figures import ROLE_STYLE, WITH_SOLID_STYLE, plot_front_height, plot_snapshots

S = 5e-5
RHO0 = 6980.0
DT = 1e-5
LIQ, SUB, SOL, OX = 1, 2, 3, 4
MASS = {LIQ: 1.7e-5, SUB: 2.1e-5, SOL: 1.7e-5, OX: 1.7e-5}  # solid keeps the liquid's mass
K_FRONT = 2.5e-8  # m^2/s
BOX = [[-5e-3, 5e-3], [-1e-3, 5e-3], [-1e-4, 1e-4]]
SUBSTRATE_X = np.arange(-80, 81) * S / 2  # wall particles at half spacing on y = 0


def case_dict(**extra):
    case = {
        "name": "solid",
        "dimension": 2,
        "spacing_m": S,
        "rho0_kg_m3": RHO0,
        "vertical_axis": 1,
        "droplet": {"radius_m": 5 * S, "center_m": [0.0, 20 * S, 0.0]},
        "substrate": {"kind": "smooth", "surface_polyline_m": [[-40 * S, 0.0], [40 * S, 0.0]]},
        "types": {"liquid": LIQ, "substrate": SUB, "solid": SOL},
        "masses_kg": {str(t): MASS[t] for t in (LIQ, SUB, SOL)},
        "dt_s": DT,
        "output": {"dump_every_steps": 1000, "snapshot_ms": [0.5, 7, 12, 30, 70, 110]},
        "wall_r0_m": S,
        "thermal": {"mode": "front", "T_melt_K": 1358.0, "T_substrate_K": 300.0, "front_K_m2_s": K_FRONT},
    }
    case.update(extra)
    return case


def lattice(cols, rows, y0=0.5 * S):
    """Particles at x = k S (k in cols), y = y0 + j S (j in rows)."""
    k, j = np.meshgrid(np.asarray(cols, float), np.asarray(rows, float), indexing="ij")
    return np.column_stack([k.ravel() * S, y0 + j.ravel() * S, np.zeros(k.size)])


def make_frame(step, parts, first_id=1, substrate_id=10001):
    """Frame of (positions, types, ids or None) parts plus the substrate row; T and fl
    follow the type (solid: 1000 K, fl = 0; liquid: 1400 K, fl = 1)."""
    pos = [np.column_stack([SUBSTRATE_X, np.zeros_like(SUBSTRATE_X), np.zeros_like(SUBSTRATE_X)])]
    types = [np.full(len(SUBSTRATE_X), SUB)]
    ids = [substrate_id + np.arange(len(SUBSTRATE_X))]
    next_id = first_id
    for p, t, i in parts:
        pos.append(p)
        types.append(np.broadcast_to(t, len(p)).copy())
        if i is None:
            i = next_id + np.arange(len(p))
            next_id += len(p)
        ids.append(np.asarray(i))
    pos, types, ids = np.vstack(pos), np.concatenate(types), np.concatenate(ids)
    n = len(pos)
    solid = types == SOL
    return Frame(
        step,
        step * DT,
        ids,
        types,
        pos,
        np.zeros((n, 3)),
        np.full(n, RHO0),
        T=np.where(solid, 1000.0, np.where(types == SUB, 300.0, 1400.0)),
        fl=np.where(solid | (types == SUB), 0.0, 1.0),
    )


def write_run(tmp_path, case, frames, name="run"):
    run = tmp_path / name
    run.mkdir()
    (run / "case.json").write_text(json.dumps(case))
    write_dump(run / "dump.lammpstrj", frames, box=BOX, with_time=True)
    return run


# -- single droplet (paper case 3) ----------------------------------------------

# Final splat: 32 columns k = -16..15, three rows. Footprint centre columns
# (|4k' - 62| < 32 with k' = k + 16): k' = 8..23, i.e. k = -8..7. The outer four
# columns on each side (k' = 0..3, 28..31) are lifted 2 S: no contact there.
FINAL_COLS = np.arange(-16, 16)
LIFTED = np.r_[np.arange(-16, -12), np.arange(12, 16)]


def single_frames():
    """0 ms: liquid droplet in the air; 10 ms: first solid (bottom row, 11 columns);
    30 ms: solid 2 rows in 21 columns, 1 row in 10 more; 60 ms: all solid, edges lifted.
    Two liquid particles far out (a fragment) never solidify and are not in the splat."""
    drop = lattice(range(-5, 6), range(11), y0=6 * S)
    f0 = make_frame(0, [(drop, LIQ, None)])

    s1 = lattice(range(-10, 11), range(4))
    t1 = np.where((np.abs(np.rint(s1[:, 0] / S)) <= 5) & (s1[:, 1] < S), SOL, LIQ)
    f1 = make_frame(1000, [(s1, t1, None)])

    s2 = lattice(range(-15, 16), range(3))
    col, row = np.abs(np.rint(s2[:, 0] / S)), np.rint(s2[:, 1] / S - 0.5)
    t2 = np.where(((col <= 10) & (row <= 1)) | ((col > 10) & (row == 0)), SOL, LIQ)
    fragment = np.array([[30 * S, 0.5 * S, 0], [31 * S, 0.5 * S, 0]])
    f2 = make_frame(3000, [(s2, t2, None), (fragment, LIQ, None)])

    body = lattice(np.setdiff1d(FINAL_COLS, LIFTED), range(3))
    lifted = lattice(LIFTED, range(3), y0=2.5 * S)
    f3 = make_frame(6000, [(np.vstack([body, lifted]), SOL, None), (fragment, LIQ, None)])
    return [f0, f1, f2, f3]


def test_single_droplet_solidification_metrics(tmp_path):
    run = write_run(tmp_path, case_dict(), single_frames())
    out = analyze_run(run, {})
    t = [0.0, 10.0, 30.0, 60.0]

    np.testing.assert_allclose([v for _, v in out["solid_fraction"]], [0, 11 / 84, 52 / 95, 96 / 98], rtol=1e-12)
    np.testing.assert_allclose([x for x, _ in out["solid_fraction"]], t, rtol=1e-12)
    # front: none at 0 ms; 1 S at 10 ms; (21 * 2 + 10 * 1) / 31 S mean and 2 S max at 30 ms;
    # final: 24 columns of 3 S and 8 lifted columns of 5 S -> mean 3.5 S, max 5 S.
    mean = [v for _, v in out["front_height_mm"]]
    peak = [v for _, v in out["front_height_max_mm"]]
    assert mean[0] is None and peak[0] is None  # NaN -> null before the first solid
    np.testing.assert_allclose(mean[1:], np.array([1, 52 / 31, 3.5]) * S * 1e3, rtol=1e-12)
    np.testing.assert_allclose(peak[1:], np.array([1, 2, 5]) * S * 1e3, rtol=1e-12)

    assert out["first_solid_ms"] == pytest.approx(10.0, rel=1e-12)
    # The fragment stays liquid, but it is not in the splat: all captured at 60 ms.
    assert out["solidification_time_ms"] == pytest.approx(60.0, rel=1e-12)
    assert out["contact_fraction"] == 0.75  # 24 of 32 columns
    assert out["contact_fraction_centre"] == 1.0 and out["contact_fraction_edge"] == 0.5
    assert out["unbonded_edge_length_mm"] == pytest.approx(8 * S * 1e3, rel=1e-12)
    assert out["splat_boundaries"] is None  # single droplet

    # Spread radius keeps working with solid in the splat (solid is droplet material).
    np.testing.assert_allclose([r for _, r in out["spread_radius_mm"]], np.array([5, 10, 15, 16]) * S * 1e3, rtol=1e-12)
    assert out["spread_radius_30ms_mm"] == pytest.approx(15 * S * 1e3, rel=1e-12)
    assert out["fragments"] == 2 and out["penetrated"] == 0
    assert out["mass_error"] == pytest.approx(98 / 121 - 1, rel=1e-12)  # the construction drops particles

    for png in ("snapshots.png", "spread_radius.png", "front_height.png"):
        assert (run / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    vtu = (run / "vtk" / "frame_6000.vtu").read_text(errors="replace")
    assert 'Name="T"' in vtu and 'Name="fl"' in vtu


def test_never_fully_solid_and_no_solid_at_all(tmp_path):
    frames = single_frames()[:3]  # stops at 30 ms with liquid left
    out = analyze_run(write_run(tmp_path, case_dict(), frames), {})
    assert out["solidification_time_ms"] is None and out["first_solid_ms"] == pytest.approx(10.0)
    out = analyze_run(write_run(tmp_path, case_dict(), frames[:1], name="nosolid"), {})
    assert out["first_solid_ms"] is None and out["solidification_time_ms"] is None
    assert out["front_height_mm"] == [[0.0, None]] and out["solid_fraction"] == [[0.0, 0.0]]
    assert out["contact_fraction"] == 0.0 and out["unbonded_edge_length_mm"] == 0.0


def test_runs_without_solid_type_have_no_solid_keys(tmp_path):
    case = case_dict()
    case["types"] = {"liquid": LIQ, "substrate": SUB}
    case["masses_kg"].pop(str(SOL))
    case.pop("thermal")
    frames = [make_frame(0, [(lattice(range(-5, 6), range(3)), LIQ, None)])]
    run = write_run(tmp_path, case, frames)
    out = analyze_run(run, {})
    assert "solid_fraction" not in out and "contact_fraction" not in out
    assert not (run / "front_height.png").exists()
    assert out["spread_radius_final_mm"] == pytest.approx(5 * S * 1e3, rel=1e-12)


# -- two droplets (paper case 4) ------------------------------------------------

A_IDS, B_IDS = (1, 50), (51, 100)


def droplet_b_solid():
    """Droplet 2 after landing, 50 particles:
    on droplet 1's right half (columns 5..9), 1.2 S above its top row (4.5 S): bonded;
    beside it on the substrate (columns 10..12, from 0.5 S): bonded;
    its edge (columns 13..14) 2.5 S above the substrate: unbonded."""
    return np.vstack(
        [
            lattice(range(5, 10), range(5), y0=5.7 * S),
            lattice(range(10, 13), range(5)),
            lattice(range(13, 15), range(5), y0=2.5 * S),
        ]
    )


def multi_frames():
    """Droplet 1 (ids 1..50) lands and solidifies as a 10 x 5 block (columns 0..9);
    droplet 2 (ids 51..100) is inserted at 20 ms, in the air, and lands solid by 40 ms."""
    a_liq = lattice(range(10), range(5), y0=8 * S)
    a_sol = lattice(range(10), range(5))
    b_air = lattice(range(10), range(5), y0=20 * S)
    a_ids, b_ids = np.arange(A_IDS[0], A_IDS[1] + 1), np.arange(B_IDS[0], B_IDS[1] + 1)
    return [
        make_frame(0, [(a_liq, LIQ, a_ids)]),
        make_frame(1000, [(a_sol, SOL, a_ids)]),  # all solid, but droplet 2 is still to come
        make_frame(2000, [(a_sol, SOL, a_ids), (b_air, LIQ, b_ids)]),  # droplet 2 inserted
        make_frame(4000, [(a_sol, SOL, a_ids), (droplet_b_solid(), SOL, b_ids)]),
    ]


def multi_case():
    case = case_dict()
    case.pop("droplet")
    case["droplets"] = [
        {
            "id": 1,
            "center_m": [4.5 * S, 10 * S, 0.0],
            "release_time_s": 0.0,
            "first_atom_id": A_IDS[0],
            "last_atom_id": A_IDS[1],
        },
        {
            "id": 2,
            "center_m": [4.5 * S, 22 * S, 0.0],
            "release_time_s": 0.02,
            "first_atom_id": B_IDS[0],
            "last_atom_id": B_IDS[1],
        },
    ]
    case["output"]["snapshot_ms"] = [0, 10, 20, 40]
    return case


def test_two_droplets_boundaries_unbonded_edges_and_insertion(tmp_path):
    run = write_run(tmp_path, multi_case(), multi_frames())
    with DumpTrajectory(run / "dump.lammpstrj", DT) as traj:
        assert [f.n_atoms - len(SUBSTRATE_X) for f in traj] == [50, 50, 100, 100]  # the count grows
    out = analyze_run(run, {})

    # 5 vertical pairs at 1.2 S over columns 5..9 (their diagonals are 1.56 S: not
    # bonded) + droplet 2's column 10 beside droplet 1's column 9, rows 0..4 one
    # spacing apart: 5 horizontal + 2 * 4 diagonal pairs.
    assert out["splat_boundaries"] == 5 + 5 + 2 * 4
    assert out["unbonded_edge_length_mm"] == pytest.approx(2 * S * 1e3, rel=1e-12)
    # Footprint columns 0..14 (15); contact in 0..12. Centre |4k - 28| < 15: k = 4..10.
    assert out["contact_fraction"] == pytest.approx(13 / 15, rel=1e-12)
    assert out["contact_fraction_centre"] == 1.0 and out["contact_fraction_edge"] == 0.75
    # Not at 10 ms (droplet 2 not released yet), not at 20 ms (it is liquid): at 40 ms.
    assert out["solidification_time_ms"] == pytest.approx(40.0, rel=1e-12)
    assert out["first_solid_ms"] == pytest.approx(10.0, rel=1e-12)
    np.testing.assert_allclose([v for _, v in out["solid_fraction"]], [0, 1, 0.5, 1], rtol=1e-12)
    # Deposit front: droplet 2 in the air is not part of it at 20 ms. At 40 ms: columns
    # 0..4 at 5 S, 5..9 at 9.7 + 0.5 S, 10..12 at 5 S, 13..14 at 7 S: mean 105 / 15 S = 7 S.
    mean = [v for _, v in out["front_height_mm"]]
    np.testing.assert_allclose(mean[1:], np.array([5, 5, 7]) * S * 1e3, rtol=1e-12)
    assert out["front_height_max_mm"][-1][1] == pytest.approx(10.2 * S * 1e3, rel=1e-12)
    # Inserting droplet 2 is not a mass gain: each droplet against its first frame.
    assert out["mass_error"] == 0.0 and out["volume_error"] == 0.0
    # The impact axis is the first droplet's centre (case.json has no "droplet" block).
    assert out["spread_radius_final_mm"] == pytest.approx(9.5 * S * 1e3, rel=1e-12)
    assert (run / "front_height.png").exists() and (run / "snapshots.png").exists()


# -- case.json ------------------------------------------------------------------


def test_case_reads_solid_thermal_and_droplets(tmp_path):
    path = tmp_path / "case.json"
    path.write_text(json.dumps(multi_case()))
    case = load_case(path)
    assert case.solid_type == SOL and case.droplet_types == (LIQ, SOL) and case.fluid_types == (LIQ,)
    assert case.multi_droplet and [d.id for d in case.droplets] == [1, 2]
    assert case.droplets[1].release_time_s == 0.02 and case.droplets[1].first_atom_id == 51
    np.testing.assert_array_equal(case.droplet_center_m, [4.5 * S, 10 * S, 0.0])
    assert case.front_K_m2_s == K_FRONT and case.thermal["mode"] == "front"
    path.write_text(json.dumps(case_dict()))
    single = load_case(path)
    assert not single.multi_droplet and single.droplets == ()


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda c: c["droplets"][1].update(first_atom_id=50), "ranges of droplets 1 and 2 overlap"),
        (lambda c: c["droplets"][1].update(id=1), "ids .* are not unique"),
        (lambda c: c["droplets"][0].pop("last_atom_id"), r"missing field 'droplets\[0\].last_atom_id'"),
        (lambda c: c["droplets"][0].update(last_atom_id=0), r"'droplets\[0\].last_atom_id' must be a positive"),
        (lambda c: c["droplets"][1].update(release_time_s=-1), r"'droplets\[1\].release_time_s' must be"),
        (lambda c: c["thermal"].update(mode="latent"), "'thermal.mode' must be one of"),
        (lambda c: c["thermal"].update(front_K_m2_s=-1.0), "'thermal.front_K_m2_s' must be a positive"),
        (lambda c: c["types"].update(solid=LIQ), "two roles the same type"),
    ],
)
def test_bad_solid_case_fields_are_named(tmp_path, edit, message):
    case = multi_case()
    edit(case)
    (tmp_path / "case.json").write_text(json.dumps(case))
    with pytest.raises(ValueError, match=message):
        load_case(tmp_path / "case.json")


# -- figures --------------------------------------------------------------------


def colour_pixels(image, colour, tol=0.05):
    rgb = image[..., :3]
    return int(np.count_nonzero(np.all(np.abs(rgb - np.array(to_rgb(colour))) < tol, axis=-1)))


def test_snapshots_draw_solid_black_and_oxide_apart(tmp_path):
    case_json = case_dict()
    case_json["types"]["oxide"] = OX
    case_json["masses_kg"][str(OX)] = MASS[OX]
    (tmp_path / "case.json").write_text(json.dumps(case_json))
    case = load_case(tmp_path / "case.json")
    splat = lattice(range(-15, 16), range(4))
    row = np.rint(splat[:, 1] / S - 0.5)
    types = np.where(row <= 1, SOL, np.where(row == 3, OX, LIQ))
    frames = [make_frame(s, [(splat, types, None)]) for s in (50, 700)]
    image = imread(plot_snapshots(frames, case, tmp_path / "snap.png"))
    as_liquid = [make_frame(s, [(splat, np.where(types == SOL, LIQ, types), None)]) for s in (50, 700)]
    control = imread(plot_snapshots(as_liquid, case, tmp_path / "control.png"))
    # 62 solid markers per panel, each several pixels across at 200 dpi.
    assert colour_pixels(image, ROLE_STYLE["solid"].color) - colour_pixels(control, "black") >= 1000
    assert colour_pixels(image, WITH_SOLID_STYLE["oxide"].color) >= 500  # oxide orange, not black
    assert colour_pixels(image, ROLE_STYLE["oxide"].color) - colour_pixels(control, "black") >= 1000


def test_front_height_plot_draws_the_analytic_front(tmp_path):
    t = np.arange(0, 60.0, 5.0)
    s_mm = np.where(t >= 10, np.sqrt(2 * K_FRONT * np.clip(t - 10, 0, None) / 1e3) * 1e3, np.nan)
    mean = np.column_stack([t, s_mm]).tolist()
    peak = np.column_stack([t, 1.3 * s_mm]).tolist()
    frac = np.column_stack([t, np.clip((t - 10) / 50, 0, 1)]).tolist()
    with_k = imread(plot_front_height(mean, peak, frac, tmp_path / "f.png", K_FRONT, 10.0, title="case3"))
    without = imread(plot_front_height(mean, peak, frac, tmp_path / "g.png"))
    assert colour_pixels(with_k, "tab:red") > 100 and colour_pixels(without, "tab:red") == 0
    assert colour_pixels(without, ROLE_STYLE["substrate"].color) > 100  # the simulated curves
    empty = imread(plot_front_height([], [], [], tmp_path / "e.png", K_FRONT, None))
    assert empty.shape[2] in (3, 4)


def test_3d_solid_run_front_and_contact_in_cells(tmp_path):
    case = case_dict(dimension=3, vertical_axis=2)
    case["droplet"]["center_m"] = [0.0, 0.0, 20 * S]
    i, j, k = np.meshgrid(np.arange(-3, 4), np.arange(-3, 4), np.arange(3), indexing="ij")
    pos = np.column_stack([i.ravel() * S, j.ravel() * S, (k.ravel() + 0.5) * S])
    types = np.where(k.ravel() <= 1, SOL, LIQ)  # two solid layers under a liquid one
    n = len(pos)
    frame = Frame(0, 0.0, np.arange(1, n + 1), types, pos, np.zeros((n, 3)), np.full(n, RHO0))
    run = write_run(tmp_path, case, [frame])
    out = analyze_run(run, {})
    assert out["front_height_mm"] == [[0.0, pytest.approx(2 * S * 1e3, rel=1e-12)]]
    assert out["solid_fraction"][0][1] == pytest.approx(2 / 3, rel=1e-12)
    # the lowest solid layer sits half a spacing above the substrate in every cell of the 7 x 7
    # footprint: full contact, centre and edge alike
    assert out["contact_fraction"] == 1.0
    assert out["contact_fraction_centre"] == 1.0 and out["contact_fraction_edge"] == 1.0
    assert out["unbonded_edge_length_mm"] is None
    assert "unbonded_edge_length not computed: implemented for 2D only" in out["notes"]
