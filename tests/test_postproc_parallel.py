"""Postprocessing under MPI: ``mpirun -np N python -m sphsplat.postproc.analyze`` gives the
serial metrics (frames split across ranks), on a synthetic 3D run folder (no LAMMPS)."""

import json
import os
import shutil
import subprocess
import sys
import types
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from sphsplat.postproc import parallel
from sphsplat.postproc.analyze import analyze_run, main
from sphsplat.postproc.dumps import Frame, write_dump

S = 5e-5
RHO0 = 6980.0
DT = 1e-5
EVERY = 500  # dump interval 5 ms: frame 6 is at 30 ms
LIQ, SUB, OX, SOL = 1, 2, 3, 4
MASS = {LIQ: 1.7e-5, SUB: 2.1e-5, OX: 1.6e-5, SOL: 1.7e-5}
BOX = [[-2e-3, 2e-3], [-2e-3, 2e-3], [-1e-3, 2e-3]]
BIN = Path(sys.executable).parent
MPIRUN = shutil.which("mpirun", path=str(BIN))
TIMEOUT_S = 90

mpi = pytest.mark.mpi  # the tests that launch mpirun


def case_dict(solid=True):
    """A 3D case: vertical z, smooth substrate at z = 0, oxide and (``solid``) solid types."""
    case = {
        "name": "par3d",
        "dimension": 3,
        "spacing_m": S,
        "rho0_kg_m3": RHO0,
        "vertical_axis": 2,
        "droplet": {"radius_m": 4 * S, "center_m": [S, -S, 12 * S]},
        "substrate": {"kind": "smooth", "surface_polyline_m": [[-40 * S, 0.0], [40 * S, 0.0]]},
        "types": {"liquid": LIQ, "substrate": SUB, "oxide": OX, "solid": SOL},
        "masses_kg": {str(t): v for t, v in MASS.items()},
        "dt_s": DT,
        "output": {"dump_every_steps": EVERY, "snapshot_ms": [0.5, 15, 30, 45]},
        "wall_r0_m": S,
        "thermal": {"mode": "front", "front_K_m2_s": 2.5e-8},
        "paper": {"spread_radius_30ms_mm": 0.4},
    }
    if not solid:  # no solid metrics, no front_height.png: a quicker analysis
        del case["types"]["solid"], case["masses_kg"][str(SOL)], case["thermal"]
    return case


def scene_frame(k, n_sub=12):
    """Frame k: a droplet falling (k < 2), then a disk of radius (3 + k / 2) S thinning on
    the substrate, freezing from the bottom up (k >= 4), a detached fragment (k >= 8), one
    particle below the surface (k = 9, 10); its atom count changes from frame to frame."""
    c = np.array([S, -S])
    i, j = np.meshgrid(np.arange(-n_sub, n_sub + 1), np.arange(-n_sub, n_sub + 1), indexing="ij")
    sub = np.column_stack([c[0] + i.ravel() * S, c[1] + j.ravel() * S, np.full(i.size, -0.5 * S)])
    if k < 2:  # a ball, falling
        g = np.arange(-4, 5)
        a, b, d = np.meshgrid(g, g, g, indexing="ij")
        ball = a**2 + b**2 + d**2 <= 16
        drop = np.column_stack([c[0] + a[ball] * S, c[1] + b[ball] * S, (12 - 3 * k + d[ball]) * S])
        types = np.where(a[ball] ** 2 + b[ball] ** 2 + d[ball] ** 2 > 9, OX, LIQ)
    else:
        r = 3 + k / 2
        layers = max(2, 6 - k // 2)
        g = np.arange(-int(r), int(r) + 1)
        a, b, d = np.meshgrid(g, g, np.arange(layers), indexing="ij")
        disk = a**2 + b**2 <= r * r
        drop = np.column_stack([c[0] + a[disk] * S, c[1] + b[disk] * S, (0.5 + d[disk]) * S])
        types = np.where(np.hypot(a[disk], b[disk]) > 0.8 * r, OX, LIQ)
        types[d[disk] < (k - 3) // 3] = SOL  # frozen layers from the bottom
        if k >= 8:
            drop = np.vstack([drop, [[c[0] + 30 * S, c[1], 0.5 * S], [c[0] + 31 * S, c[1], 0.5 * S]]])
            types = np.concatenate([types, [LIQ, OX]])
        if k in (9, 10):
            drop = np.vstack([drop, [[c[0], c[1] + 20 * S, -2 * S]]])
            types = np.concatenate([types, [LIQ]])
    pos = np.vstack([sub, drop])
    all_types = np.concatenate([np.full(len(sub), SUB), types])
    n = len(pos)
    rng = np.random.default_rng(k)
    vel = rng.normal(0.0, 0.1, (n, 3))
    rho = RHO0 * (1 + 0.01 * rng.random(n))
    solid = all_types == SOL
    return Frame(
        k * EVERY,
        k * EVERY * DT,
        np.arange(1, n + 1),
        all_types,
        pos,
        vel,
        rho,
        T=np.where(solid, 1000.0, 1400.0),
        fl=np.where(solid, 0.0, 1.0),
    )


def write_run(path, n_frames=12, cut_tail=0, n_sub=12, solid=True):
    """Run folder with case.json, run_info.json and a dump of ``n_frames`` frames (``cut_tail``
    characters cut off the end: an incomplete extra frame). Without ``solid`` the solid
    particles of the dump are liquid."""
    path.mkdir(parents=True)
    (path / "case.json").write_text(json.dumps(case_dict(solid)))
    (path / "run_info.json").write_text(json.dumps({"status": "ok", "np": 2, "wall_time_s": 1.5}))
    frames = [scene_frame(k, n_sub) for k in range(n_frames + (1 if cut_tail else 0))]
    if not solid:
        frames = [replace(f, types=np.where(f.types == SOL, LIQ, f.types)) for f in frames]
    write_dump(path / "dump.lammpstrj", frames, box=BOX, with_time=True)
    if cut_tail:
        with open(path / "dump.lammpstrj", "rb+") as f:
            f.truncate(f.seek(0, os.SEEK_END) - cut_tail)
    return path


def clean_env():
    """The environment without an enclosing MPI launcher's variables."""
    return {k: v for k, v in os.environ.items() if not k.startswith(("PMI_", "OMPI_", "PMIX_", "MV2_", "HYDRA_"))}


def run_mpi(run, np_):
    if MPIRUN is None:
        pytest.skip("no mpirun next to the venv's python")
    pytest.importorskip("mpi4py")
    cmd = [MPIRUN, "-np", str(np_), sys.executable, "-m", "sphsplat.postproc.analyze", str(run)]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=TIMEOUT_S, env=clean_env())
    assert done.returncode == 0, done.stderr
    assert f"({np_} MPI ranks)" in done.stdout, done.stdout  # not N serial singletons
    return json.loads((run / "metrics.json").read_text())


def without_postproc(metrics, np_, run):
    """The metrics less ``postproc`` (wall time, memory, ranks), after checking its shape;
    the run folder's path in the notes replaced by RUN."""
    metrics = dict(metrics)
    post = metrics.pop("postproc")
    assert post["np"] == np_ and post["wall_time_s"] > 0
    assert len(post["peak_rss_mb_per_rank"]) == np_ and all(v > 0 for v in post["peak_rss_mb_per_rank"])
    metrics["notes"] = [n.replace(str(run), "RUN") for n in metrics["notes"]]
    return metrics


def vtk_files(run):
    return {p.name: p.read_bytes() for p in sorted((run / "vtk").iterdir())}


@mpi
def test_mpirun_two_ranks_gives_the_serial_metrics(tmp_path):
    serial = write_run(tmp_path / "serial", cut_tail=300)  # 12 frames + an incomplete 13th
    par = tmp_path / "par"
    shutil.copytree(serial, par)

    # Serially through the same command line (in this process, not under MPI): mpi4py
    # is not needed, so not imported.
    had_mpi4py = "mpi4py" in sys.modules
    assert main([str(serial)]) == 0
    assert had_mpi4py or "mpi4py" not in sys.modules
    ref = json.loads((serial / "metrics.json").read_text())
    out = run_mpi(par, 2)

    assert without_postproc(out, 2, par) == without_postproc(ref, 1, serial)
    # the scene exercises the series, final-frame, solid metrics and a note
    assert ref["frames"] == 12 and ref["last_time_ms"] == pytest.approx(55.0)
    assert [t for t, _ in ref["spread_radius_mm"]] == pytest.approx([5.0 * k for k in range(12)])
    assert ref["spread_radius_30ms_mm"] is not None and ref["fragments"] == 2  # splat + pair
    assert [n for _, n in ref["penetrated_series"]][9:11] == [1, 1]
    assert ref["first_solid_ms"] == pytest.approx(30.0) and ref["mass_error"] != 0
    assert any("incomplete last frame" in n for n in ref["notes"])
    # run_info said ok, but the dump's last frame is cut: not a successful run
    assert ref["status"] == "failed: dump cut short" and ref["np"] == 2  # run_info kept: the LAMMPS run's np
    # each rank wrote its frames' VTU; rank 0 the .pvd; same figures from the same frames
    assert vtk_files(par) == vtk_files(serial) and len(vtk_files(par)) == 13
    for png in ("snapshots.png", "spread_radius.png", "front_height.png"):
        assert (par / png).read_bytes() == (serial / png).read_bytes(), png


@mpi
def test_more_ranks_than_frames(tmp_path):
    serial = write_run(tmp_path / "serial", n_frames=1, solid=False)
    par = tmp_path / "par"
    shutil.copytree(serial, par)
    ref = analyze_run(serial, json.loads((serial / "run_info.json").read_text()))  # in-process: serial
    out = run_mpi(par, 2)  # rank 0 holds the only frame, rank 1 none
    assert without_postproc(out, 2, par) == without_postproc(ref, 1, serial)
    assert out["frames"] == 1 and sorted(vtk_files(par)) == ["frame_0.vtu", "series.pvd"]


@mpi
def test_mpirun_without_dump(tmp_path):
    run = write_run(tmp_path / "run", n_frames=1, solid=False)
    (run / "dump.lammpstrj").unlink()
    out = run_mpi(run, 2)
    assert out["frames"] == 0 and out["spread_radius_mm"] == []
    assert "no dump.lammpstrj: dump metrics not computed" in out["notes"]
    assert (run / "vtk" / "series.pvd").exists()


@mpi
def test_error_on_one_rank_aborts_all(tmp_path):
    run = write_run(tmp_path / "run", n_frames=2, solid=False)
    with open(run / "dump.lammpstrj", "a") as f:  # a third frame with a malformed header
        f.write("ITEM: TIMESTEP\nnot-a-number\n")
    if MPIRUN is None:
        pytest.skip("no mpirun next to the venv's python")
    cmd = [MPIRUN, "-np", "2", sys.executable, "-m", "sphsplat.postproc.analyze", str(run)]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=TIMEOUT_S, env=clean_env())
    assert done.returncode != 0 and "bad ITEM: TIMESTEP value" in done.stderr
    assert not (run / "metrics.json").exists()


def test_serial_layer():
    comm = parallel.Serial()
    assert (comm.rank, comm.size) == (0, 1)
    assert comm.bcast("x") == "x" and comm.gather(3) == [3]
    assert parallel.launched_size({}) == 1
    assert parallel.launched_size({"PMI_SIZE": "4"}) == 4
    assert parallel.launched_size({"OMPI_COMM_WORLD_SIZE": "3"}) == 3
    assert parallel.peak_rss_mb() > 1


def test_world_is_serial_without_launcher_and_refuses_a_foreign_mpi(monkeypatch):
    for name in parallel.SIZE_VARIABLES:
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setitem(sys.modules, "mpi4py", None)  # any import of mpi4py would fail
    assert isinstance(parallel.world(), parallel.Serial)
    monkeypatch.setenv("PMI_SIZE", "1")
    assert isinstance(parallel.world(), parallel.Serial)
    monkeypatch.setenv("PMI_SIZE", "2")
    with pytest.raises(RuntimeError, match="mpi4py cannot be imported"):
        parallel.world()

    class Singleton:  # what mpi4py built against another MPI sees under this launcher
        def Get_rank(self):
            return 0

        def Get_size(self):
            return 1

    fake = types.ModuleType("mpi4py")
    fake.MPI = types.SimpleNamespace(COMM_WORLD=Singleton(), Get_library_version=lambda: "Open MPI v5.0\n")
    monkeypatch.setitem(sys.modules, "mpi4py", fake)
    with pytest.raises(RuntimeError, match="started 2 ranks but mpi4py's COMM_WORLD has 1.*Open MPI"):
        parallel.world()


@pytest.mark.parametrize("n, size", [(12, 2), (12, 5), (2, 3), (0, 2)])
def test_round_robin_split_covers_each_frame_once(n, size):
    class Rank:
        def __init__(self, rank):
            self.rank, self.size = rank, size

    parts = [list(parallel.my_items(n, Rank(r))) for r in range(size)]
    assert sorted(i for p in parts for i in p) == list(range(n))
    assert all(parallel.owner(i, Rank(0)) == r for r, p in enumerate(parts) for i in p)
