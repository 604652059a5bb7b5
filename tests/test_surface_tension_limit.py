"""fix sph/surface/tension's curvature limit (keyword kmax k, the case field sph.curvature_limit;
off by default): the force takes at most |kappa| = k (d - 1) / h; at k = 1 the largest curvature
the kernel resolves (a surface bent at a radius below h turns its normal by more than a right
angle within the support of radius 2h).

A fragment of seven particles (a hexagon and its centre, every one a surface particle) carries an
estimated curvature above 1/h: the force must take the limit there.  A drop of radius 10 spacings
(curvature 0.13/h) must feel no change at all: the limit acts only beyond the resolution.
No tolerance from physics is needed: the force is F_i = 2 sigma kappa_i g_i V_i (the fix's
definition), and the test recovers the curvature the force took from the fix's own per-atom
output (h |g_i|, F_i), to round-off (1e-9 relative)."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from sphsplat import plugin

DX = 1e-6
H = 1.3 * DX
RHO, SIGMA = 1000.0, 0.07
ROUND_OFF = 1e-9


def _run(tmp_path, xy: np.ndarray, extra: str) -> np.ndarray:
    """One set-up force evaluation of the fix on the particles xy: rows id, kappa~, h|g|, Fx, Fy."""
    lib = plugin.build()
    L = 40 * DX
    lines = ["fragment", "", f"{len(xy)} atoms", "1 atom types", ""]
    lines += [f"{-L!r} {L!r} xlo xhi", f"{-L!r} {L!r} ylo yhi", f"{-DX / 2!r} {DX / 2!r} zlo zhi", ""]
    lines += ["Masses", "", f"1 {RHO * DX * DX!r}", "", "Atoms # sph", ""]
    lines += [f"{i + 1} 1 {RHO} 0 1 {x!r} {y!r} 0" for i, (x, y) in enumerate(xy.tolist())]
    (tmp_path / "f.data").write_text("\n".join(lines) + "\n")
    (tmp_path / "in.f").write_text(f"""units si
dimension 2
atom_style sph
boundary f f p
read_data f.data
plugin load {lib}
pair_style sph/wcsph cubic
pair_coeff 1 1 {RHO} 10.0 1e-3 {H!r}
neighbor {0.3 * DX!r} bin
fix 1 all sph
fix 2 all enforce2d
fix st all sph/surface/tension cubic {H!r} {SIGMA} {extra}
timestep 1e-12
run 0
write_dump all custom out.txt id f_st[2] f_st[3] f_st[4] f_st[5] modify format float %.17g
""")
    lmp = Path(sys.executable).parent / "lmp"
    out = subprocess.run(
        [str(lmp), "-in", "in.f", "-log", "log.f", "-screen", "none"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stdout + out.stderr
    rows = [ln.split() for ln in (tmp_path / "out.txt").read_text().splitlines()[9:]]
    return np.array(sorted(rows, key=lambda r: int(r[0])), dtype=float)


def _kappa_taken(a: np.ndarray) -> np.ndarray:
    """|kappa| the force took: |F| = 2 sigma |kappa| |g| V (no wall), V = dx^2 in 2D."""
    g = a[:, 2] / H
    F = np.hypot(a[:, 3], a[:, 4])
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(g > 0, F / (2 * SIGMA * g * DX * DX), 0.0)


def _hexagon() -> np.ndarray:
    ang = np.arange(6) * math.pi / 3
    return np.vstack([[0.0, 0.0], np.c_[np.cos(ang), np.sin(ang)] * DX])


def _disc(radius: float) -> np.ndarray:
    n = int(radius / DX) + 1
    g = (np.arange(-n, n + 1) + 0.5) * DX
    X, Y = np.meshgrid(g, g)
    keep = X**2 + Y**2 <= radius**2
    return np.c_[X[keep], Y[keep]]


@pytest.mark.lammps
def test_fragment_force_takes_the_resolved_curvature(tmp_path):
    limited = _run(tmp_path, _hexagon(), "kmax 1")
    raw = _run(tmp_path, _hexagon(), "")
    ks = np.abs(limited[:, 1])
    assert np.array_equal(ks, np.abs(raw[:, 1]))  # the estimate itself is not changed
    surface = limited[:, 2] > 0.0
    over = surface & (ks > 1.0 / H)
    assert over.sum() >= 6, f"the fragment's estimated curvature is not above 1/h: {ks * H}"
    took, took_raw = _kappa_taken(limited), _kappa_taken(raw)
    # with the limit: exactly 1/h where the estimate is above it; without it: the estimate
    np.testing.assert_allclose(took[over] * H, 1.0, rtol=ROUND_OFF)
    np.testing.assert_allclose(took_raw[over], ks[over], rtol=ROUND_OFF)
    assert np.all(took[surface] * H <= 1.0 + ROUND_OFF)


@pytest.mark.lammps
def test_resolved_drop_feels_no_limit(tmp_path):
    xy = _disc(10 * DX)
    limited = _run(tmp_path, xy, "kmax 1")
    raw = _run(tmp_path, xy, "")
    assert np.max(np.abs(limited[:, 1])) * H < 1.0  # every estimate within the resolved range
    assert np.array_equal(limited[:, 3:], raw[:, 3:])


def test_the_limit_is_in_the_deck_only_when_asked(case_path, tmp_path):
    """sph.curvature_limit renders as kmax on the fix's line; at its default (0) the line is as before."""
    from sphsplat import config, physics, runner

    def line(sets):
        case = config.load(case_path("case1_capillary"), sets)
        physics.derive(case)
        out = tmp_path / str(len(sets))
        out.mkdir()
        runner.prepare(case, "x.yaml", out, Path("/plugin.so"))
        return [
            ln
            for ln in (out / "deck.lmp").read_text().splitlines()
            if ln.startswith("fix") and "sph/surface/tension" in ln
        ][0]

    plain, limited = line([]), line(["sph.curvature_limit=1.0"])
    assert "kmax" not in plain
    assert limited == plain + " kmax 1.0"


def test_bad_curvature_limit_is_named(case_path):
    from sphsplat import config

    with pytest.raises(config.CaseError, match="sph.curvature_limit"):
        config.load(case_path("case1_capillary"), ["sph.curvature_limit=-1"])
