"""Capillary verification problems: the plugin's fix sph/surface/tension (continuum surface
force with the wall-normal contact-angle correction) against exact capillary solutions.
No gravity; SI units; 2D drops of radius R = 1 mm, rho = 1000 kg/m^3, sigma = 1 N/m.

- Laplace pressure of a resting 2D drop: p_inside = sigma / R (Young-Laplace, one curvature);
  of a 3D drop: 2 sigma / R.
- square drop relaxing to a circle: the final shape's circularity and the largest spurious
  speed left, in units of the capillary speed sigma / mu.
- oscillating 2D drop, mode n = 2 (Rayleigh 1879, Lamb 1932 s. 275 for a cylinder):
  omega^2 = (n^3 - n) sigma / (rho R^3); its amplitude decays at the rate 2 n (n - 1) nu / R^2
  of a weakly viscous cylinder (reported against the fit, not judged).
- sessile drop on a no-slip wall (three rows of particles continuing the lattice) at theta = 60, 90, 120 deg:
  the angle from the cap's height H and base half-width a of a circular segment,
  theta = 2 atan(H / a).

The resolution level of every problem is the number of particles across the drop's diameter.
The tolerances and their sources are in tests/reference/verify.yaml (rows laplace_2d, ...).
"""

from __future__ import annotations

import functools
import math
from pathlib import Path

import numpy as np

from ..postproc.dumps import iter_frames
from .scenes import VerifyScene, run_scene

CAP_R, CAP_RHO, CAP_SIGMA = 1.0e-3, 1000.0, 1.0


def _row(name: str, level: int, err, wall: float, detail: str, s: VerifyScene, information: bool = False):
    """A measured row (judged against tests/reference/verify.yaml unless ``information``), with the
    scene's run facts.  problems.py registers this module's problems, so it is imported here."""
    from .problems import _measured, _with_facts

    return _with_facts(_measured(name, level, err, wall, detail, s.spacing, information), s)


def _sph(**kw) -> dict:
    from .problems import _sph as sph

    return sph("cubic", **kw)


def _disc(n_across: int, R: float = CAP_R) -> tuple[np.ndarray, float]:
    """Lattice points (cell-centred, spacing 2R/n_across) inside the circle of radius R."""
    dx = 2.0 * R / n_across
    n = n_across // 2 + 1
    i = np.arange(-n, n) + 0.5
    gx, gy = np.meshgrid(i * dx, i * dx)
    pts = np.column_stack([gx.ravel(), gy.ravel()])
    pts = pts[np.hypot(pts[:, 0], pts[:, 1]) <= R]
    return np.column_stack([pts, np.zeros(len(pts))]), dx


def _ball(n_across: int, R: float = CAP_R) -> tuple[np.ndarray, float]:
    """Simple-cubic lattice points (cell-centred, spacing 2R/n_across) inside the sphere of radius R."""
    dx = 2.0 * R / n_across
    n = n_across // 2 + 1
    i = (np.arange(-n, n) + 0.5) * dx
    g = np.stack(np.meshgrid(i, i, i, indexing="ij"), -1).reshape(-1, 3)
    return g[np.linalg.norm(g, axis=1) <= R], dx


def _free_drop_scene(
    name: str,
    pos: np.ndarray,
    dx: float,
    vel: np.ndarray,
    c: float,
    nu: float,
    t_end: float,
    nout: int,
    dimension: int = 2,
) -> VerifyScene:
    h = 1.3 * dx
    dt = min(
        0.25 * h / c,
        0.125 * h * h / nu if nu > 0 else math.inf,
        0.25 * math.sqrt(CAP_RHO * h**3 / (2 * math.pi * CAP_SIGMA)),
    )
    per = int(math.ceil(t_end / nout / dt))
    dt = t_end / nout / per
    L = 4.0 * CAP_R if dimension == 2 else 2.0 * CAP_R
    return VerifyScene(
        name=name,
        dimension=dimension,
        spacing=dx,
        positions=pos,
        types=np.ones(len(pos), dtype=int),
        velocities=vel,
        box=((-L, L), (-L, L), (-0.5 * dx, 0.5 * dx) if dimension == 2 else (-L, L)),
        boundary="f f p" if dimension == 2 else "f f f",
        types_of={"liquid": 1},
        rho0=CAP_RHO,
        sound_speed=c,
        kinematic_viscosity=nu,
        h=h,
        dt=dt,
        steps=nout * per,
        dump_every=per,
        sph=_sph(delta=0.1),
        capillary={"surface_tension_N_m": CAP_SIGMA, "contact_angle_deg": None},
    )


def _volumes(fr, mass):
    return mass / fr.rho


# ---------------------------------------------------------------------------------------------
# Laplace pressure of a resting 2D drop
# ---------------------------------------------------------------------------------------------

#: dp / (rho c^2) = 0.25%; Oh = mu / sqrt(rho sigma D) = 0.7: the start-up waves die within
#: about R^2 / nu = 1 ms, so the last quarter of 4 ms is at rest
LAP_C, LAP_NU, LAP_T = 20.0, 1.0e-3, 0.004


def laplace(level: int, runs_root: Path, dimension: int = 2) -> list:
    """Pressure p = c^2 (rho - rho0) of the particles within R/2 of the centroid, averaged over
    the last quarter of the run, against sigma / R with R = sqrt(sum V_i / pi) (2D), or
    2 sigma / R with R = (3 sum V_i / (4 pi))^(1/3) (3D)."""
    name = f"laplace_{dimension}d"
    pos, dx = _disc(level) if dimension == 2 else _ball(level)
    s = _free_drop_scene(
        f"verify-laplace{'' if dimension == 2 else '-3d'}-{level}",
        pos,
        dx,
        np.zeros_like(pos),
        LAP_C,
        LAP_NU,
        LAP_T,
        12,
        dimension,
    )
    run_dir, info = run_scene(s, runs_root)
    frames = list(iter_frames(run_dir / "dump.lammpstrj", dt_s=s.dt))
    if info["status"] != "ok" or len(frames) < 12:
        return [_row(name, level, None, info["wall_time_s"], f"run {info['status']}", s)]
    mass = CAP_RHO * dx**dimension
    dps, radii, vmax = [], [], 0.0
    for fr in frames[-3:]:
        V = float(np.sum(_volumes(fr, mass)))
        R = math.sqrt(V / math.pi) if dimension == 2 else (3.0 * V / (4.0 * math.pi)) ** (1.0 / 3.0)
        cen = fr.pos[:, :dimension].mean(axis=0)
        inner = np.linalg.norm(fr.pos[:, :dimension] - cen, axis=1) < 0.5 * R
        dps.append(float(np.mean(LAP_C**2 * (fr.rho[inner] - CAP_RHO))))
        radii.append(R)
        vmax = max(vmax, float(np.max(np.linalg.norm(fr.vel, axis=1))))
    dp, R = float(np.mean(dps)), float(np.mean(radii))
    exact = (dimension - 1) * CAP_SIGMA / R
    err = abs(dp - exact) / exact
    mu = CAP_RHO * LAP_NU
    detail = (
        f"p inside {dp:.1f} Pa vs {'sigma' if dimension == 2 else '2 sigma'}/R = {exact:.1f} Pa "
        f"(R = {R * 1e3:.4f} mm, t = {0.75 * LAP_T:g}-{LAP_T:g} s); largest speed {vmax:.2e} m/s = "
        f"{vmax * mu / CAP_SIGMA:.2e} sigma/mu"
    )
    return [_row(name, level, err, info["wall_time_s"], detail, s)]


# ---------------------------------------------------------------------------------------------
# Square drop relaxing to a circle
# ---------------------------------------------------------------------------------------------

SQ_T = 0.01  # s: 10 visco-capillary times mu R / sigma (the shape relaxes overdamped at Oh = 0.7)


def square_drop(level: int, runs_root: Path) -> list:
    """A square of the circle's area (side sqrt(pi) R, ``level`` particles across its
    equivalent diameter) left to relax; at the end: the spread of the outer radius over 36
    angular bins in spacings (judged: at most one), and the largest speed in sigma / mu."""
    dx = 2.0 * CAP_R / level
    side = math.sqrt(math.pi) * CAP_R
    m = int(round(side / dx))
    i = (np.arange(m) - 0.5 * (m - 1)) * dx
    gx, gy = np.meshgrid(i, i)
    pos = np.column_stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)])
    s = _free_drop_scene(f"verify-square-drop-{level}", pos, dx, np.zeros_like(pos), LAP_C, LAP_NU, SQ_T, 10)
    run_dir, info = run_scene(s, runs_root)
    frames = list(iter_frames(run_dir / "dump.lammpstrj", dt_s=s.dt))
    if info["status"] != "ok" or len(frames) < 10:
        return [_row("square_drop_2d", level, None, info["wall_time_s"], f"run {info['status']}", s)]
    fr = frames[-1]
    rel = fr.pos[:, :2] - fr.pos[:, :2].mean(axis=0)
    r, ang = np.hypot(*rel.T), np.arctan2(rel[:, 1], rel[:, 0])
    bins = np.floor((ang + math.pi) / (2 * math.pi) * 36).astype(int) % 36
    rout = np.array([r[bins == b].max() for b in range(36) if np.any(bins == b)])
    spread = float(rout.max() - rout.min()) / dx
    vmax = float(np.max(np.linalg.norm(fr.vel, axis=1)))
    mu = CAP_RHO * LAP_NU
    # the square's own spread, for scale: its corners stand (sqrt(2) - 1) side / 2 beyond its sides
    detail = (
        f"outer radius over 36 bins: max - min = {spread:.2f} dx (square at start: "
        f"{(math.sqrt(2) - 1) * side / 2 / dx:.1f} dx; circularity r_min/r_max = {rout.min() / rout.max():.4f}); "
        f"largest speed at t = {SQ_T:g} s {vmax:.2e} m/s = {vmax * mu / CAP_SIGMA:.2e} sigma/mu"
    )
    return [_row("square_drop_2d", level, spread, info["wall_time_s"], detail, s)]


# ---------------------------------------------------------------------------------------------
# Oscillating 2D drop, mode n = 2
# ---------------------------------------------------------------------------------------------

OSC_N, OSC_EPS, OSC_NU, OSC_C, OSC_PERIODS = 2, 0.05, 1.0e-4, 20.0, 2.0


def osc_omega(n: int = OSC_N, R: float = CAP_R) -> float:
    return math.sqrt((n**3 - n) * CAP_SIGMA / (CAP_RHO * R**3))


def oscillating_drop(level: int, runs_root: Path) -> list:
    """Velocity potential phi = (A/2)(x^2 - y^2), A = eps omega (radial amplitude eps R);
    D(t) = <x^2> - <y^2> fitted with c0 + B exp(-gamma t) sin(omega t + phi) over two periods.
    omega R / c = 0.05: compressibility shifts omega by about (omega R / c)^2 / 8, 0.03%."""
    pos, dx = _disc(level)
    w = osc_omega()
    A = OSC_EPS * w
    vel = np.column_stack([A * pos[:, 0], -A * pos[:, 1], np.zeros(len(pos))])
    T = 2 * math.pi / w
    s = _free_drop_scene(f"verify-oscillating-drop-{level}", pos, dx, vel, OSC_C, OSC_NU, OSC_PERIODS * T, 80)
    run_dir, info = run_scene(s, runs_root)
    frames = list(iter_frames(run_dir / "dump.lammpstrj", dt_s=s.dt))
    if info["status"] != "ok" or len(frames) < 60:
        return [_row("oscillating_drop_2d", level, None, info["wall_time_s"], f"run {info['status']}", s)]
    ts, Ds = [], []
    for fr in frames:
        rel = fr.pos[:, :2] - fr.pos[:, :2].mean(axis=0)
        ts.append(fr.time_s)
        Ds.append(float(np.mean(rel[:, 0] ** 2) - np.mean(rel[:, 1] ** 2)))
    ts, Ds = np.asarray(ts), np.asarray(Ds)
    from scipy.optimize import curve_fit

    def model(t, c0, B, g, om, ph):
        return c0 + B * np.exp(-g * t) * np.sin(om * t + ph)

    B0 = 0.5 * (Ds.max() - Ds.min())
    try:
        p, _ = curve_fit(model, ts, Ds, p0=[float(Ds.mean()), B0, 0.0, w, 0.0], maxfev=20000)
    except RuntimeError as exc:
        return [_row("oscillating_drop_2d", level, None, info["wall_time_s"], f"fit failed: {exc}", s)]
    om, gam = abs(float(p[3])), float(p[2])
    gam_ex = 2 * OSC_N * (OSC_N - 1) * OSC_NU / CAP_R**2
    w_v = math.sqrt(w * w - gam_ex * gam_ex)  # the weakly damped oscillator's frequency
    err = abs(om - w_v) / w_v
    detail = (
        f"omega {om:.1f} rad/s vs sqrt(omega0^2 - gamma^2) = {w_v:.1f} rad/s (omega0 = sqrt(6 sigma/(rho R^3)) "
        f"= {w:.1f}); amplitude decay rate {gam:.1f} 1/s vs the viscous 2 n (n-1) nu / R^2 = {gam_ex:.1f} 1/s "
        "(reported)"
    )
    return [_row("oscillating_drop_2d", level, err, info["wall_time_s"], detail, s)]


# ---------------------------------------------------------------------------------------------
# Sessile drop on the substrate
# ---------------------------------------------------------------------------------------------

SES_C, SES_NU, SES_T = 20.0, 1.0e-3, 0.02
SES_ANGLES = (60.0, 90.0, 120.0)


def _sessile_scene(level: int, theta: float) -> VerifyScene:
    """A half disc of radius R (``level`` particles across its diameter) resting on rows of
    substrate particles continuing the lattice below y = 0, as deep as the kernel support."""
    pos, dx = _disc(level)
    pos = pos[pos[:, 1] > 0]
    h = 1.3 * dx
    L = 4.0 * CAP_R
    nx = int(round(2 * L / dx))
    xs = (np.arange(nx) + 0.5) * dx - L
    layers = int(math.ceil(2 * h / dx))
    wall = np.vstack([np.column_stack([xs, np.full(nx, -(k + 0.5) * dx), np.zeros(nx)]) for k in range(layers)])
    allpos = np.vstack([pos, wall])
    types = np.concatenate([np.ones(len(pos), dtype=int), np.full(len(wall), 2)])
    dt = min(0.25 * h / SES_C, 0.125 * h * h / SES_NU, 0.25 * math.sqrt(CAP_RHO * h**3 / (2 * math.pi * CAP_SIGMA)))
    nout = 8
    per = int(math.ceil(SES_T / nout / dt))
    dt = SES_T / nout / per
    return VerifyScene(
        name=f"verify-sessile-{theta:g}-{level}",
        dimension=2,
        spacing=dx,
        positions=allpos,
        types=types,
        velocities=np.zeros_like(allpos),
        box=((-L, L), (-(layers + 1) * dx, 2 * CAP_R), (-0.5 * dx, 0.5 * dx)),
        boundary="p f p",
        types_of={"liquid": 1, "substrate": 2},
        rho0=CAP_RHO,
        sound_speed=SES_C,
        kinematic_viscosity=SES_NU,
        h=h,
        dt=dt,
        steps=nout * per,
        dump_every=per,
        wall_r0_over_spacing=1.0,
        sph=_sph(delta=0.1),
        capillary={"surface_tension_N_m": CAP_SIGMA, "contact_angle_deg": theta},
    )


def sessile_angle(fr, dx: float) -> tuple[float, float, float]:
    """(theta in degrees, cap height H, base half-width a) of the liquid in a frame: H from the
    lowest particles' bottom edge (y_min - dx/2) to the top one's top edge, a from the spread of
    the lowest row (its particles within dx/2 of y_min) plus half a spacing."""
    liq = fr.types == 1
    p = fr.pos[liq, :2]
    y0 = float(p[:, 1].min())
    H = float(p[:, 1].max()) - y0 + dx
    row = p[p[:, 1] < y0 + 0.5 * dx]
    a = 0.5 * (float(row[:, 0].max()) - float(row[:, 0].min())) + 0.5 * dx
    return math.degrees(2 * math.atan2(H, a)), H, a


def sessile(level: int, runs_root: Path, angles: tuple[float, ...] = SES_ANGLES) -> list:
    out = []
    for theta in angles:
        name = f"sessile_{theta:g}deg_2d"
        s = _sessile_scene(level, theta)
        run_dir, info = run_scene(s, runs_root)
        frames = list(iter_frames(run_dir / "dump.lammpstrj", dt_s=s.dt))
        if info["status"] != "ok" or len(frames) < 8:
            out.append(_row(name, level, None, info["wall_time_s"], f"run {info['status']}", s, information=True))
            continue
        th, H, a = sessile_angle(frames[-1], s.spacing)
        th_prev = sessile_angle(frames[-3], s.spacing)[0]
        detail = (
            f"theta {th:.1f} deg from H = {H * 1e3:.3f} mm, a = {a * 1e3:.3f} mm at t = {SES_T:g} s "
            f"({th_prev:.1f} deg at t = {frames[-3].time_s:.3g} s) vs {theta:g} deg on the wall"
        )
        out.append(_row(name, level, abs(th - theta), info["wall_time_s"], detail, s, information=True))
    return out


def problems(Problem) -> dict:
    """The capillary problems as problems.PROBLEMS registers them: Problem(run, levels, quick
    levels, judged rows).  The bounds are stated at 40 particles across the diameter (3D: 20);
    the coarser levels give the convergence order (finer levels cost minutes each on a shared
    machine)."""
    return {
        "laplace_2d": Problem(laplace, (20, 28, 40), (20,), ("laplace_2d",)),
        "laplace_3d": Problem(functools.partial(laplace, dimension=3), (12, 16, 20), (12,), ("laplace_3d",)),
        "square_drop_2d": Problem(square_drop, (20, 28, 40), (20,), ("square_drop_2d",)),
        "oscillating_drop_2d": Problem(oscillating_drop, (20, 28, 40), (20,), ("oscillating_drop_2d",)),
        # the contact-angle rows are information (tests/reference/verify.yaml: sessile_contact_angle)
        "sessile_2d": Problem(sessile, (20, 28, 40), (20,), ()),
    }
