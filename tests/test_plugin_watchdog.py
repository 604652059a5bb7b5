"""fix sph/watchdog: no trip on a well-posed scene; each quantity caught with the right atom.

The scene is 2D: a 10 x 8 block of fluid (type 1) at rest on three layers of frozen
boundary particles (type 2, sph/wcsph's `frozen`: they push back by pressure and are not
integrated) whose top is the substrate surface y = 0, under gravity, in a box periodic in x
and fixed in y.  Each trip test names one atom and checks the one-line diagnosis reports
exactly it, that the deck's commands after `run` still ran and that the deck's closing
`if ... quit 3` turned the trip into a non-zero exit code.
"""

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from sphsplat import plugin

pytestmark = pytest.mark.lammps

DX, RHO, C, MU = 1e-4, 1000.0, 10.0, 1e-3
NX, NY = 10, 8
H = 1.3 * DX
DT = 2e-6  # CFL 0.25 h / c = 3.3e-6 s
LINE_RE = re.compile(r"^SPHSPLAT_WATCHDOG (.*)$", re.M)
BIN = Path(sys.executable).parent


def _block():
    """(id, type, x, y) of the fluid block then the wall; fluid ids 1..80 row by row from the bottom."""
    rows = []
    for j in range(NY):
        for i in range(NX):
            rows.append([1, (i + 0.5) * DX, (j + 0.5) * DX])
    for layer in range(3):
        for i in range(NX):
            rows.append([2, (i + 0.5) * DX, -(layer + 0.5) * DX])
    return rows


def _run(tmp: Path, lib: Path, body: str, rows=None, vel=None, np_: int = 1, procs: str = "", steps: int = 300):
    """Write the data file and a deck with `body` (the watchdog and anything to inject) before
    `run`, then write_dump, the end marker and the exit code; run it; return (rc, log text, lines)."""
    rows = rows or _block()
    m = RHO * DX * DX
    lines = [
        "watchdog scene",
        "",
        f"{len(rows)} atoms",
        "2 atom types",
        "",
        f"0 {NX * DX!r} xlo xhi",
        f"{-3 * DX!r} {30 * DX!r} ylo yhi",
        f"{-DX / 2!r} {DX / 2!r} zlo zhi",
        "",
        "Masses",
        "",
        f"1 {m!r}",
        f"2 {m!r}",
        "",
        "Atoms # sph",
        "",
    ]
    lines += [f"{k + 1} {t} {RHO} 0.0 1.0 {x!r} {y!r} 0" for k, (t, x, y) in enumerate(rows)]
    if vel:
        lines += ["", "Velocities", ""]
        lines += [
            f"{k + 1} {vel.get(k + 1, (0.0, 0.0))[0]!r} {vel.get(k + 1, (0.0, 0.0))[1]!r} 0" for k in range(len(rows))
        ]
    (tmp / "w.data").write_text("\n".join(lines) + "\n")
    (tmp / "in.w").write_text(f"""units si
dimension 2
atom_style sph
boundary p f p
atom_modify map array
{procs}
read_data w.data
plugin load {lib}
pair_style sph/wcsph cubic frozen 2
pair_coeff * * {RHO} {C} {MU} {H!r}
neighbor {0.2 * DX!r} bin
neigh_modify every 1 delay 0 check yes
group fluid type 1
fix grav fluid gravity 9.81 vector 0 -1 0
fix int fluid sph
fix 2d all enforce2d
timestep {DT}
{body}
run {steps}
write_dump all custom final.txt id x y vx vy
print "SPHSPLAT_END step $(step) tripped $(f_wd)"
if "$(f_wd) > 0" then "quit 3"
""")
    cmd = [str(BIN / "lmp"), "-in", "in.w", "-log", "log.w", "-screen", "none"]
    if np_ > 1:
        cmd = [str(BIN / "mpirun"), "-np", str(np_)] + cmd
    proc = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True, timeout=120)
    log = (tmp / "log.w").read_text()
    return proc.returncode, log, [dict(kv.split("=", 1) for kv in m.split()) for m in LINE_RE.findall(log)]


def _ended(tmp, log, rc):
    """The deck ran on after the trip: the dump after `run` is there, the end marker printed, exit 3."""
    assert (tmp / "final.txt").exists() and "SPHSPLAT_END" in log
    assert rc == 3


WATCH = f"fix wd fluid sph/watchdog 10 density {RHO} 0.05 below y 0.0 {0.5 * DX!r} lost energy 0.05 9.81 y"


@pytest.fixture(scope="module")
def lib():
    return plugin.build()


def test_well_posed_block_runs_without_trip(tmp_path, lib):
    rc, log, lines = _run(
        tmp_path,
        lib,
        WATCH + "\nthermo_style custom step f_wd f_wd[1] f_wd[2] f_wd[3] f_wd[4]\n"
        "thermo 100\nthermo_modify format float %.6g",
    )
    assert rc == 0 and lines == [] and "SPHSPLAT_END step 300 tripped 0" in log
    # the last checked values are sensible: density near rho0 (hydrostatic g H / c^2 = 8e-5; the
    # block released at uniform rho0 rings: 7e-4 measured), nothing below the surface, nothing lost,
    # and the mechanical energy within the integration error of that ringing (+-0.3% measured)
    last = [ln.split() for ln in log.splitlines() if ln.strip().startswith("300 ")][-1]
    dmax, hmin, nlost, eratio = (float(v) for v in last[2:6])
    assert dmax < 0.005 and hmin > 0.0 and nlost == 0 and 0.99 < eratio < 1.01


def test_far_too_large_time_step_is_caught_within_100_steps(tmp_path, lib):
    # 50 good steps, then 50 times the time step from step 51 on (the first bad step)
    rc, log, lines = _run(tmp_path, lib, WATCH + "\nthermo 50\nrun 50\ntimestep 1e-4", steps=1000)
    assert len(lines) == 1, log[-3000:]
    d = lines[0]
    assert d["quantity"] in ("finite", "density", "below", "lost", "energy")
    assert 51 <= int(d["step"]) <= 150
    assert 1 <= int(d["atom"]) <= NX * NY  # an atom of the fluid group, which exists
    assert set(d) >= {"step", "time", "quantity", "atom", "x", "y", "z", "value", "limit", "fix"}
    _ended(tmp_path, log, rc)


def _below_case(tmp_path, lib, surface, np_=1):
    rows = _block()
    rows[36] = [1, 7.0 * DX, -1.0 * DX]  # atom 37: between the wall particles, one spacing below y = 0
    # the surface as a number, or as an atom-style variable (the form a rough substrate takes)
    watch = WATCH.replace("below y 0.0", f"below y {surface}")
    rc, log, lines = _run(
        tmp_path,
        lib,
        "variable surf atom 0.0*x\n" + watch,
        rows=rows,
        np_=np_,
        procs="processors 2 1 1" if np_ > 1 else "",
    )
    assert len(lines) == 1
    d = lines[0]
    # checked at the start of the run too: caught at step 0, and the run stops there
    assert d["quantity"] == "below" and d["atom"] == "37" and d["step"] == "0"
    assert float(d["x"]) == pytest.approx(7 * DX) and float(d["y"]) == pytest.approx(-DX)
    assert float(d["value"]) == pytest.approx(-DX) and float(d["limit"]) == pytest.approx(-0.5 * DX)
    assert "also" not in d
    _ended(tmp_path, log, rc)


@pytest.mark.parametrize("surface", ["0.0", "v_surf"])
def test_particle_below_the_surface_is_named(tmp_path, lib, surface):
    _below_case(tmp_path, lib, surface)


def _lost_case(tmp_path, lib, np_):
    # atom 78, taken out of the top row to y = 25 dx (alone: its density stays rho0), shot upwards
    # at 10 m/s: it leaves through the fixed face y = 30 dx after 25 steps
    rows = _block()
    rows[77][2] = 25 * DX
    rc, log, lines = _run(
        tmp_path,
        lib,
        WATCH + "\nthermo_modify lost ignore",
        rows=rows,
        vel={78: (0.0, 10.0)},
        np_=np_,
        procs="processors 2 1 1" if np_ > 1 else "",
    )
    assert len(lines) == 1, log[-3000:]
    d = lines[0]
    assert d["quantity"] == "lost" and d["atom"] == "78" and d["value"] == "1"
    assert float(d["y"]) >= 30 * DX and 20 <= int(d["step"]) <= 40
    assert float(d["time"]) == pytest.approx(int(d["step"]) * DT)
    _ended(tmp_path, log, rc)


def test_atom_leaving_a_fixed_boundary_is_lost(tmp_path, lib):
    _lost_case(tmp_path, lib, 1)


def test_nan_is_caught_with_its_atom(tmp_path, lib):
    # inf - inf is NaN (LAMMPS's variables do not guard against it): atom 45, inside the block, gets
    # fx = NaN at step 25, so v then x are NaN from step 26.  Atom 78, alone above the block at 1 m/s,
    # makes the neighbour lists be rebuilt every ~5 steps: without the watchdog the first rebuild would
    # end the run with LAMMPS's hard "Non-numeric atom coords" error, long before the check at step 50
    rows = _block()
    rows[77][2] = 25 * DX
    inject = (
        "\ngroup bad id 45\nvariable nanf equal ternary(step==25,1e308*10-1e308*10,0)"
        "\nfix inj bad setforce v_nanf NULL NULL"
    )
    (tmp_path / "bare").mkdir()
    rc, log, _ = _run(tmp_path / "bare", lib, inject, rows=rows, vel={78: (0.0, 1.0)})
    assert rc != 0 and "Non-numeric atom coords" in log  # the hard error the watchdog forestalls
    rc, log, lines = _run(
        tmp_path, lib, WATCH.replace("sph/watchdog 10", "sph/watchdog 50") + inject, rows=rows, vel={78: (0.0, 1.0)}
    )
    assert len(lines) == 1, log[-3000:]
    d = lines[0]
    assert d["quantity"] == "finite" and d["atom"] == "45" and d["value"] == "nan" and d["field"] == "x"
    # seen at the first rebuild after step 25; the position given is the one of the rebuild before
    assert 26 <= int(d["step"]) <= 35 and float(d["x"]) == pytest.approx(4.5 * DX, abs=0.1 * DX)
    assert "SPHSPLAT_END step 50 " in log
    _ended(tmp_path, log, rc)


def test_energy_from_an_unbudgeted_force_is_caught(tmp_path, lib):
    # an upward force of 100 g (not in the budget KE + sum m g y) lifts the block off the wall
    rc, log, lines = _run(tmp_path, lib, WATCH + f"\nfix push fluid addforce 0 {100 * 9.81 * RHO * DX * DX!r} 0")
    assert len(lines) == 1, log[-3000:]
    d = lines[0]
    assert d["quantity"] == "energy" and 1 <= int(d["atom"]) <= NX * NY
    assert float(d["value"]) > float(d["limit"]) > 0 and int(d["step"]) <= 50
    _ended(tmp_path, log, rc)


@pytest.mark.skipif(shutil.which("mpirun", path=str(BIN)) is None, reason="no mpirun in the venv")
@pytest.mark.parametrize("case", ["lost", "below"])
def test_mpi_two_ranks_name_the_same_atom(tmp_path, lib, case):
    # atoms 78 (x = 7.5 dx) and 37 (x = 7 dx) are owned by rank 1 of `processors 2 1 1`; rank 0 prints
    if case == "lost":
        _lost_case(tmp_path, lib, 2)
    else:
        _below_case(tmp_path, lib, "0.0", 2)
