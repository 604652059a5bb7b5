"""Heat conduction of sph/wcsph (7th pair_coeff argument): a periodic hot/cold strip against
the exact erf solution of 1D diffusion, and conservation of sum m e."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from sphsplat import plugin
from sphsplat.postproc.logs import read_thermo

pytestmark = pytest.mark.lammps

DX, NX, NY = 1e-4, 80, 6
RHO, CV, K = 1000.0, 500.0, 50.0
T_HOT, T_COLD = 1000.0, 900.0


def exact(x, t, L):
    """Hot on (0, L/2), cold on (L/2, L), periodic: superposed erf steps (images summed)."""
    s = 2 * math.sqrt(K / (RHO * CV) * t)
    erf = np.vectorize(math.erf)
    val = np.full_like(x, T_COLD)
    for m in range(-3, 4):
        val += (T_HOT - T_COLD) * 0.5 * (erf((x - m * L) / s) - erf((x - m * L - L / 2) / s))
    return val


def test_conduction_matches_erf_and_conserves_energy(tmp_path):
    lib = plugin.build()
    h = 1.3 * DX
    alpha = K / (RHO * CV)
    L = NX * DX
    X, Y = np.meshgrid((np.arange(NX) + 0.5) * DX, (np.arange(NY) + 0.5) * DX)
    X, Y = X.ravel().tolist(), Y.ravel().tolist()
    T0 = [T_HOT if x < L / 2 else T_COLD for x in X]
    lines = [
        "heat strip",
        "",
        f"{len(X)} atoms",
        "1 atom types",
        "",
        f"0 {L!r} xlo xhi",
        f"0 {NY * DX!r} ylo yhi",
        f"{-DX / 2!r} {DX / 2!r} zlo zhi",
        "",
        "Masses",
        "",
        f"1 {RHO * DX * DX!r}",
        "",
        "Atoms # sph",
        "",
    ]
    lines += [f"{i + 1} 1 {RHO} {CV * T0[i]!r} {CV} {X[i]!r} {Y[i]!r} 0" for i in range(len(X))]
    (tmp_path / "h.data").write_text("\n".join(lines) + "\n")
    dt = 0.1 * h * h / alpha  # within the explicit diffusion limit 0.125 h^2 / alpha
    steps = int((4 * DX) ** 2 / (4 * alpha) / dt)  # until the diffusion length is 4 spacings
    (tmp_path / "in.h").write_text(f"""units si
dimension 2
atom_style sph
boundary p p p
read_data h.data
plugin load {lib}
pair_style sph/wcsph cubic
pair_coeff 1 1 {RHO} 1e-3 0 {h!r} {K}
neighbor {0.3 * DX!r} bin
fix 1 all sph
fix 2 all enforce2d
timestep {dt!r}
compute e all property/atom esph
compute etot all reduce sum c_e
thermo_style custom step c_etot
thermo_modify format float %.15g
thermo {steps}
run {steps}
write_dump all custom out.txt id x y c_e modify format float %.15g
""")
    lmp = Path(sys.executable).parent / "lmp"
    subprocess.run([str(lmp), "-in", "in.h", "-log", "log.h", "-screen", "none"], cwd=tmp_path, check=True)
    d = np.loadtxt(tmp_path / "out.txt", skiprows=9)
    T = d[:, 3] / CV
    err = np.max(np.abs(T - exact(d[:, 1], steps * dt, L))) / (T_HOT - T_COLD)
    # SPH's Laplacian is second order in h; at h = 1.3 dx with the front 4 spacings wide the
    # measured error is 0.2% of the step: 1% leaves room for round-off, not for a wrong sign or factor
    assert err < 0.01
    etot = read_thermo(tmp_path / "log.h").column("c_etot")
    assert len(etot) == 2 and etot[1] == pytest.approx(etot[0], rel=1e-12)  # equal masses: sum e conserved
