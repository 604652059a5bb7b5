"""analyze_run end to end on a tiny synthetic run folder (no LAMMPS)."""

import json

import numpy as np
import pytest

from sphsplat.postproc.analyze import analyze_run, main, nearest_frame, select_snapshot_frames
from sphsplat.postproc.case import load_case
from sphsplat.postproc.dumps import Frame, write_dump

S = 5e-5
RHO0 = 6980.0
A = 1.25 * S  # roughness amplitude: Ra of a square wave = A = 62.5 um
LAM = 8 * S  # valleys on (k LAM, k LAM + 4 S), peaks on (k LAM + 4 S, (k+1) LAM)
MASS = {1: 1.7e-5, 2: 2.1e-5, 3: 1.0e-5}
LIQ, OX, SUB = 1, 2, 3
DT = 1e-5


def square_polyline(x0, periods):
    pts = []
    for k in range(periods):
        a = x0 + k * LAM
        pts += [[a, -A], [a + LAM / 2, -A], [a + LAM / 2, A], [a + LAM, A]]
        if k < periods - 1:
            pts.append([a + LAM, -A])
    return pts


POLYLINE = square_polyline(-48 * S, 12)  # x from -48 S to 48 S; a peak on (-4 S, 0)


def case_dict():
    return {
        "name": "tiny",
        "dimension": 2,
        "spacing_m": S,
        "rho0_kg_m3": RHO0,
        "vertical_axis": 1,
        "droplet": {"radius_m": 5 * S, "center_m": [0.0, 20 * S, 0.0], "velocity_m_s": [0, -0.22, 0]},
        "substrate": {
            "kind": "rough",
            "surface_m": 0.0,
            "profile": "square",
            "Ra_m": A,
            "wavelength_m": LAM,
            "surface_polyline_m": POLYLINE,
        },
        "types": {"liquid": LIQ, "oxide": OX, "substrate": SUB},
        "masses_kg": {str(t): v for t, v in MASS.items()},
        "dt_s": DT,
        "output": {"dump_every_steps": 1000, "snapshot_ms": [0.5, 15, 30, 60]},
        "wall_r0_m": S,
        "paper": {"spread_radius_30ms_mm": 0.8},
    }


def block(nx, ny, y0):
    """nx * ny lattice centred on x = 0, rows from y0 up; returns (positions, column index)."""
    i, j = np.meshgrid(np.arange(nx) - (nx - 1) // 2, np.arange(ny), indexing="ij")
    pos = np.column_stack([i.ravel() * S, y0 + j.ravel() * S, np.zeros(i.size)])
    return pos, i.ravel()


SUBSTRATE = np.array([[x, h, 0.0] for x, h in POLYLINE])  # wall particles at the polyline vertices


def make_frame(step, fluid_pos, fluid_types, rho):
    n_sub = len(SUBSTRATE)
    pos = np.vstack([SUBSTRATE, fluid_pos])
    types = np.concatenate([np.full(n_sub, SUB), fluid_types])
    n = len(pos)
    rho_all = np.concatenate([np.full(n_sub, RHO0), np.full(len(fluid_pos), rho)])
    return Frame(step, step * DT, np.arange(1, n + 1), types, pos, np.zeros((n, 3)), rho_all)


def frames():
    """t = 0, 10, 30 ms: droplet block (r = 5 S), spreading (10 S), splat (15 S) + debris.

    (The 20 ms frame is left out, so that a run cut after 10 ms is more than one
    dump interval short of 30 ms.)
    """
    top = A + S  # rest on the peak tops at the wall standoff: valleys stay empty
    p0, _ = block(11, 11, top + 5 * S)
    t0 = np.full(len(p0), LIQ)
    t0[:4] = OX
    p1, _ = block(21, 4, top)
    t1 = np.full(len(p1), LIQ)
    t1[:4] = OX
    splat, col = block(31, 2, top)
    t2 = np.where(np.abs(col) >= 13, OX, LIQ)  # front beyond 0.8 * 15 S = 12 S: |col| >= 13
    t2[np.flatnonzero(col == 0)[0]] = OX  # one oxide particle in the middle: fraction 12/13
    fragment = np.array([[30 * S, top, 0], [31 * S, top, 0]])  # detached: excluded from the splat
    through = np.array([[-2 * S, A - 2 * S, 0]])  # inside a peak (-4S, 0): penetrated
    p2 = np.vstack([splat, fragment, through])
    t2 = np.concatenate([t2, [OX, LIQ, LIQ]])
    return [make_frame(0, p0, t0, RHO0), make_frame(1000, p1, t1, RHO0), make_frame(3000, p2, t2, 1.02 * RHO0)]


HEADER = "   Step          Time          Atoms        v_nfluid       v_rhomax       v_rhomin        KinEng\n"
LOG = (
    "LAMMPS (22 Jul 2025 - Update 4)\n"
    + HEADER
    + "0 0 500 121 6980 6980 1e-3\n1000 0.01 500 121 7050 6960 1e-3\nLoop time of 1 on 2 procs\n"
    + HEADER
    + "1000 0.01 500 121 7050 6960 1e-3\n3000 0.03 495 116 7000 6900 1e-3\n"
    + "ERROR: Lost atoms: original 500 current 495 (src/thermo.cpp:487)\n"
)
RUN_INFO = {"status": "ok", "wall_time_s": 12.5, "np": 2, "returncode": 0, "steps": 999, "host": "x"}


def make_run(tmp_path, n_frames=3, cut_tail=0):
    run = tmp_path / "run"
    run.mkdir()
    (run / "case.json").write_text(json.dumps(case_dict()))
    (run / "log.lammps").write_text(LOG)
    write_dump(
        run / "dump.lammpstrj", frames()[:n_frames], box=[[-3e-3, 3e-3], [-1e-3, 3e-3], [-1e-4, 1e-4]], with_time=True
    )
    if cut_tail:
        text = (run / "dump.lammpstrj").read_text()
        (run / "dump.lammpstrj").write_text(text[:-cut_tail])
    return run


def fluid_mass(frame):
    return sum(MASS[t] for t in frame.types if t != SUB)


def test_analyze_run_end_to_end(tmp_path):
    run = make_run(tmp_path)
    out = analyze_run(run, RUN_INFO)
    assert json.loads((run / "metrics.json").read_text()) == out

    for key in ("status", "wall_time_s", "np", "returncode", "host"):
        assert out[key] == RUN_INFO[key]
    assert out["steps"] == 3000  # measured, not run_info's 999
    assert any("run_info['steps']" in note for note in out["notes"])

    # Lattice coordinates are exact multiples of S: 1e-12 relative covers round-off.
    times_ms = [0.0, 10.0, 30.0]
    np.testing.assert_allclose(
        out["spread_radius_mm"], np.column_stack([times_ms, [5e3 * S, 10e3 * S, 15e3 * S]]), rtol=1e-12
    )
    assert out["spread_radius_30ms_mm"] == pytest.approx(15 * S * 1e3, rel=1e-12)
    assert out["spread_radius_final_mm"] == out["spread_radius_30ms_mm"]
    assert out["frames"] == 3 and out["last_time_ms"] == pytest.approx(30.0, rel=1e-12)
    for key, counts in (("fragments_series", [1, 1, 3]), ("penetrated_series", [0, 0, 1])):
        np.testing.assert_allclose([t for t, _ in out[key]], times_ms, rtol=1e-12)
        assert [n for _, n in out[key]] == counts
    assert out["fragments"] == 3 and out["penetrated"] == 1
    assert out["oxide_front_fraction"] == pytest.approx(12 / 13, rel=1e-12)
    assert out["pore_area_fraction"] == 1.0  # the splat rests on the peaks
    assert out["measured_Ra_um"] == pytest.approx(62.5, rel=1e-12)

    assert out["particles"] == 500 and out["lost_particles"] == 5
    assert out["max_density_variation"] == pytest.approx(80 / 6980, rel=1e-12)
    assert out["log_errors"] == ["ERROR: Lost atoms: original 500 current 495 (src/thermo.cpp:487)"]

    fs = frames()
    m0, m1 = fluid_mass(fs[0]), fluid_mass(fs[-1])
    assert out["mass_error"] == pytest.approx(m1 / m0 - 1, rel=1e-12)
    assert out["volume_error"] == pytest.approx((m1 / 1.02) / m0 - 1, rel=1e-12)
    assert out["mass_error"] != 0  # the construction changes the fluid mass

    for png in ("snapshots.png", "spread_radius.png"):
        assert (run / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in (run / "vtk").iterdir()) == [
        "frame_0.vtu",
        "frame_1000.vtu",
        "frame_3000.vtu",
        "series.pvd",
    ]


def test_run_that_stopped_early(tmp_path):
    run = make_run(tmp_path, cut_tail=200)  # killed while writing the 30 ms frame
    out = analyze_run(run, {"status": "failed", "returncode": 1})
    assert out["frames"] == 2 and out["last_time_ms"] == pytest.approx(10.0)
    assert out["spread_radius_30ms_mm"] is None  # 20 ms short of 30 ms: more than one 10 ms interval
    assert out["spread_radius_final_mm"] == pytest.approx(10 * S * 1e3, rel=1e-12)
    fs = frames()
    assert out["mass_error"] == pytest.approx(fluid_mass(fs[1]) / fluid_mass(fs[0]) - 1, rel=1e-12)
    assert out["fragments"] == 1 and out["penetrated"] == 0
    assert any("incomplete last frame" in note for note in out["notes"])
    assert (run / "snapshots.png").exists() and (run / "spread_radius.png").exists()


def test_run_without_dump_or_log(tmp_path):
    run = make_run(tmp_path)
    (run / "dump.lammpstrj").unlink()
    (run / "log.lammps").unlink()
    out = analyze_run(run, {"status": "failed"})
    assert out["frames"] == 0 and out["spread_radius_mm"] == [] and out["steps"] is None
    assert out["mass_error"] is None and out["spread_radius_30ms_mm"] is None
    assert out["measured_Ra_um"] == pytest.approx(62.5, rel=1e-12)  # from case.json alone
    assert len(out["notes"]) == 2
    assert (run / "snapshots.png").exists() and (run / "vtk" / "series.pvd").exists()


def test_cli_reads_run_info(tmp_path, capsys):
    run = make_run(tmp_path, n_frames=1)
    (run / "run_info.json").write_text(json.dumps({"status": "ok", "np": 1}))
    assert main([str(run)]) == 0
    out = json.loads((run / "metrics.json").read_text())
    assert out["status"] == "ok" and out["np"] == 1 and out["frames"] == 1
    assert "metrics.json" in capsys.readouterr().out


def test_snapshot_and_reference_frame_selection():
    times = [0.0, 0.5e-3, 7.0e-3, 7.5e-3]
    assert nearest_frame(times, 7.2e-3, 0.5e-3) == 2
    assert nearest_frame(times, 30e-3, 0.5e-3) is None
    assert nearest_frame(times, 8.0e-3, 0.5e-3) == 3  # exactly one interval away counts
    assert nearest_frame([], 0.0, 1.0) is None
    # 0.5 and 0.6 ms share a frame; 30 ms was not reached
    assert select_snapshot_frames(times, [0.5, 0.6, 7, 30], 0.5e-3) == [1, 2]
    assert select_snapshot_frames(times, [30], 0.5e-3) == [3]  # none reached: the last frame


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda c: c.pop("spacing_m"), "missing field 'spacing_m'"),
        (lambda c: c["droplet"].update(center_m=[0, 1]), "'droplet.center_m' must have 3 components"),
        (lambda c: c["masses_kg"].pop("2"), "missing field 'masses_kg.2'"),
        (lambda c: c["substrate"].update(surface_polyline_m=[[1, 0], [0, 0]]), "x must be ascending"),
        (lambda c: c.update(vertical_axis=2), "'vertical_axis' must be in 0..1"),
        (lambda c: c.update(dt_s=0), "'dt_s' must be a positive number"),
    ],
)
def test_bad_case_errors_name_field(tmp_path, edit, message):
    case = case_dict()
    edit(case)
    (tmp_path / "case.json").write_text(json.dumps(case))
    with pytest.raises(ValueError, match=message):
        load_case(tmp_path / "case.json")


def test_3d_run(tmp_path):
    """3D: vertical z, radius in the x-y plane; pores are not computed (2D only)."""
    case = case_dict()
    case.update(dimension=3, vertical_axis=2)
    case["droplet"]["center_m"] = [2 * S, -3 * S, 20 * S]
    run = tmp_path / "run3d"
    run.mkdir()
    (run / "case.json").write_text(json.dumps(case))
    i, j, k = np.meshgrid(np.arange(-6, 7), np.arange(-6, 7), np.arange(3), indexing="ij")
    disk = i**2 + j**2 <= 25  # farthest lattice points from the axis: (+-5, 0), (0, +-5), (3, 4)...
    pos = np.column_stack([(2 + i[disk]) * S, (-3 + j[disk]) * S, A + (1 + k[disk]) * S])
    types = np.full(len(pos), LIQ)
    types[np.hypot(i[disk], j[disk]) > 4.5] = OX  # the outer ring (distance 5 S > 0.8 * 5 S)
    frame = Frame(0, 0.0, np.arange(1, len(pos) + 1), types, pos, np.zeros_like(pos), np.full(len(pos), RHO0))
    write_dump(run / "dump.lammpstrj", [frame], box=[[-1e-3, 1e-3]] * 3)
    out = analyze_run(run, {})
    assert out["spread_radius_final_mm"] == pytest.approx(5e3 * S, rel=1e-12)
    assert out["fragments"] == 1 and out["penetrated"] == 0
    assert out["oxide_front_fraction"] == 1.0
    assert out["pore_area_fraction"] is None
    assert "pore_area_fraction not computed: implemented for 2D only" in out["notes"]
    assert out["steps"] is None  # no log in this run folder
