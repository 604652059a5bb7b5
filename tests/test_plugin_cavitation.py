"""sph/wcsph's cavitation keyword: the liquid holds no pressure below P, so a stretched
particle's density stops at rho(P) instead of falling.

The scene: a 2D square patch in uniform expansion (v = k (x - x_c), k = 20 1/s, no gravity,
no viscosity).  By continuity every particle's density falls (drho/dt = -rho div v = -2 k rho,
about 4% over the run), so without cavitation the patch ends below rho0; with cavitation at
0 Pa no particle ends below rho0 (linear EOS: rho(0) = rho0), and at -200 Pa none below
rho0 - 200 / c^2."""

import numpy as np
import pytest

from sphsplat.verify.problems import _sph
from sphsplat.verify.scenes import VerifyScene, lattice, run_scene

pytestmark = pytest.mark.lammps

DX, N, STEPS, K, C, RHO = 1.0e-3, 12, 200, 20.0, 10.0, 1000.0


def _run(tmp_path, name, **sph):
    pos = lattice(np.zeros(3), np.array([N * DX, N * DX, DX]), DX, 2)
    vel = np.zeros_like(pos)
    vel[:, :2] = K * (pos[:, :2] - 0.5 * N * DX)
    box = ((-10 * DX, (N + 10) * DX), (-10 * DX, (N + 10) * DX), (-0.5 * DX, 0.5 * DX))
    deck = (
        f"dump            cavcheck all custom {STEPS} cav.lammpstrj id c_rho\n"
        "dump_modify     cavcheck sort id format float %.15g"
    )
    s = VerifyScene(
        name=name,
        dimension=2,
        spacing=DX,
        positions=pos,
        types=np.ones(len(pos), dtype=int),
        velocities=vel,
        box=box,
        boundary="f f p",
        types_of={"liquid": 1},
        rho0=RHO,
        sound_speed=C,
        kinematic_viscosity=0.0,
        h=1.3 * DX,
        dt=1.0e-5,
        steps=STEPS,
        dump_every=STEPS,
        sph=_sph("cubic", **sph),
        extra_deck=deck,
        limits={"max_density_variation": 0.5},
    )
    run_dir, info = run_scene(s, tmp_path)
    assert info["returncode"] == 0, (run_dir / "lammps.out").read_text()[-2000:]
    text = (run_dir / "deck.lmp").read_text()
    lines = (run_dir / "cav.lammpstrj").read_text().splitlines()
    last = max(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    return np.array([float(line.split()[1]) for line in lines[last + 1 :]]), text


def test_without_cavitation_the_stretched_patch_falls_below_rho0(tmp_path):
    rho, deck = _run(tmp_path, "cav-off")
    assert "cavitation" not in deck
    # -2 k rho over 2 ms: about 4% at the centre (less at the free edge, whose sum is deficient)
    assert rho.min() < RHO * (1 - 0.01)


@pytest.mark.parametrize("p_cav", [0.0, -200.0])
def test_cavitation_stops_the_density_at_the_floor(tmp_path, p_cav):
    rho, deck = _run(tmp_path, f"cav{p_cav:g}", cavitation_pressure_Pa=p_cav)
    assert f"cavitation {p_cav!r}" in deck
    floor = RHO + p_cav / C**2  # the linear EOS's inverse at P
    # the floor is applied where the pressure is computed (mid-step); the integrator's half steps
    # after it move rho by at most one step's continuity change, 2 k rho dt (0.4 kg/m^3 here)
    assert rho.min() >= floor - 2 * K * RHO * 1.0e-5
    # the floor binds (the patch is stretched below it without the keyword)
    assert np.count_nonzero(rho < floor + 1e-6 * RHO) > 0
