"""The same droplet scene as a LAMMPS RHEO deck (the RHEO package: atom_style rheo, pair rheo,
fix rheo), for the bench: the droplet's particles, positions and velocities of a prepared
sphsplat run folder, its fluid density, sound speed and viscosity, gravity, time step and steps.

What RHEO's model makes different, and how it is matched:

- RHEO has no wall potential: its walls are solid RHEO particles (status solid) in the SPH sums.
  The substrate is ``WALL_ROWS`` rows of solid particles on the droplet's lattice spacing, the top
  row one spacing below the droplet's lowest particle (as the plugin's no-slip boundary
  particles); the kernel support (2.6 spacings) fits in 3 rows.  With fix rheo's
  ``interface/reconstruct`` the wall is no-slip and pressure balanced.  It spans ``WALL_REACH``
  droplet radii either side of the impact axis, not the whole box: the splat of a bench run (up
  to 4 ms) stays within 2 radii, and RHEO is not charged for wall particles no fluid reaches.
- One fluid type: the oxide skin of a sphsplat droplet is the same fluid in the bench (same
  pair coefficients), so liquid and oxide are both RHEO type 1.
- Kernel: RHEO's quintic spline with its cutoff at the plugin's support 2h, so every particle has
  the plugin's neighbours.  Equation of state: linear, p = c^2 (rho - rho0), as the plugin's
  ``eos linear``.  Viscosity: constant, eta = rho0 nu.  Density: continuity with RHEO's density
  diffusion ``rho/damp`` at the plugin's delta.
- Reduced units (LAMMPS ``lj``): length dx, time dx / c, mass rho0 dx^dim, so that rho0, c and a
  particle's mass are 1.  In SI (the sphsplat scene's units) RHEO lost every fluid particle within
  6 steps on the case 1 scene (the density reached 2e6 kg/m^3 after one step), the same deck in
  reduced units runs stably; the final positions are scaled back to metres for the spread radius.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import rundir

WALL_ROWS = 3
#: the wall spans this many droplet radii either side of the impact axis
WALL_REACH = 2.5
#: RHEO's data file and deck names inside a run folder
DATA, DECK = "rheo.data", "rheo.lmp"


def read_sph_data(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[tuple[float, float]]]:
    """(ids, types, positions (N, 3), box) of a sphsplat atom_style sph data file; velocities (N, 3)."""
    lines = path.read_text().splitlines()
    box = []
    for ln in lines[:12]:
        parts = ln.split()
        if len(parts) == 4 and parts[2] in ("xlo", "ylo", "zlo"):
            box.append((float(parts[0]), float(parts[1])))
    a = lines.index("Atoms # sph") + 2
    v = lines.index("Velocities") + 2
    atoms = []
    for ln in lines[a:]:
        if not ln.strip():
            break
        atoms.append([float(x) for x in ln.split()])
    vel = []
    for ln in lines[v:]:
        if not ln.strip():
            break
        vel.append([float(x) for x in ln.split()])
    atoms, vel = np.array(atoms), np.array(vel)
    return atoms[:, 1].astype(int), atoms[:, 5:8], vel[:, 1:4], box


def write_rheo_run(run_dir: Path, resolved: dict, steps: int, dt: float, plugin_style: dict) -> dict:
    """Write rheo.data and rheo.lmp into a folder runner.prepare filled (its particles.data and
    case.json); return what the deck holds (atoms, fluid atoms, wall atoms)."""
    types, pos, vel, box = read_sph_data(run_dir / rundir.FILES["data"])
    sub = resolved["types"]["substrate"]
    fluid = types != sub
    dim = resolved["dimension"]
    dx = resolved["spacing_m"]
    up = dim - 1
    fpos, fvel = pos[fluid], vel[fluid]
    # the wall: rows of solid particles on the droplet lattice's horizontal offsets, below the droplet
    top = fpos[:, up].min() - dx
    (xlo, xhi), (ylo, yhi), (zlo, zhi) = box
    # under the droplet only: WALL_REACH radii of the impact axis (the splat of a bench run stays
    # within 2 radii); the box's full width would add wall particles that no fluid reaches
    center = np.asarray(resolved["droplet"]["center_m"], dtype=float)
    reach = WALL_REACH * resolved["droplet"]["radius_m"]

    def lattice(axis: int) -> np.ndarray:
        a, b = box[axis]
        a, b = max(a, center[axis] - reach), min(b, center[axis] + reach)
        first = fpos[0, axis] - np.floor((fpos[0, axis] - a) / dx) * dx
        return np.arange(first, b, dx)

    xs = lattice(0)
    rows = [top - k * dx for k in range(WALL_ROWS)]
    if dim == 2:
        wall = np.array([[x, y, 0.0] for y in rows for x in xs])
    else:
        ys = lattice(1)
        wall = np.array([[x, y, z] for z in rows for y in ys for x in xs])
    vlo = list(box[up])
    vlo[0] = min(vlo[0], rows[-1] - dx)
    box = list(box)
    box[up] = tuple(vlo)
    rho0 = resolved["rho0_kg_m3"]
    d = resolved["derived"]
    c = d["sound_speed_m_s"]
    eta = rho0 * d["kinematic_viscosity_m2_s"]
    cut = plugin_style["kernel_support_m"]
    g = resolved["gravity_m_s2"]
    # reduced units (LAMMPS lj): length dx, time dx / c, mass rho0 dx^dim, so that a particle's
    # mass, rho0 and c are 1 (RHEO in SI loses every fluid particle in its first steps here)
    L, T, M = dx, dx / c, rho0 * dx**dim
    scale = {"L": L, "T": T, "M": M}
    n_f, n_w = len(fpos), len(wall)
    allpos = np.vstack([fpos, wall]) / L
    allvel = np.vstack([fvel, np.zeros_like(wall)]) * (T / L)
    kinds = np.concatenate([np.ones(n_f, int), np.full(n_w, 2)])
    status = np.concatenate([np.zeros(n_f, int), np.ones(n_w, int)])  # RHEO status: 0 fluid, 1 solid
    out = [
        "sphsplat scene for LAMMPS RHEO (reduced units: length dx, time dx/c, mass rho0 dx^dim)",
        "",
        f"{n_f + n_w} atoms",
        "2 atom types",
        "",
    ]
    for (a, b), name in zip(box, "xyz"):
        out.append(f"{float(a) / L!r} {float(b) / L!r} {name}lo {name}hi")
    out += ["", "Masses", "", "1 1.0", "2 1.0", "", "Atoms # rheo", ""]
    out += [
        f"{i} {t} {s} 1.0 {x!r} {y!r} {z!r}"
        for i, (t, s, (x, y, z)) in enumerate(zip(kinds, status, allpos.tolist()), start=1)
    ]
    out += ["", "Velocities", ""]
    out += [f"{i} {vx!r} {vy!r} {vz!r}" for i, (vx, vy, vz) in enumerate(allvel.tolist(), start=1)]
    (run_dir / DATA).write_text("\n".join(out) + "\n")

    nu_r = d["kinematic_viscosity_m2_s"] * T / L**2  # eta / (M L^-dim) / (L^2 / T): rho0 = 1
    g_r = g * T**2 / L
    cut_r, dt_r = cut / L, dt / T
    gvec = "0 -1 0" if dim == 2 else "0 0 -1"
    skin = resolved.get("neighbor_skin_m") or 0.5 * dx
    deck = f"""# LAMMPS RHEO deck of the sphsplat scene in {rundir.FILES["data"]} (sphsplat.studies.rheo)
# reduced units: length dx = {L!r} m, time dx/c = {T!r} s, mass rho0 dx^{dim} = {M!r} kg{"/m" if dim == 2 else ""}
units           lj
dimension       {dim}
atom_style      rheo
boundary        f f {"p" if dim == 2 else "f"}
comm_modify     vel yes
newton          off
atom_modify     map array
read_data       {DATA}
neighbor        {skin / L!r} bin
neigh_modify    every 1 delay 0 check yes
group           fluid type 1
group           wall type 2
variable        nfluid0 equal {n_f}
variable        nfluid equal count(fluid)
variable        nlost equal v_nfluid0-v_nfluid

# quintic kernel cut at the plugin's support 2h = {cut_r:.4g} dx; linear EOS p = c^2 (rho - rho0); constant
# eta = rho0 nu = {nu_r:.6g} (reduced; {eta!r} Pa s); density diffusion (rho/damp) at the plugin's delta; the
# wall reconstructed (no slip, pressure balanced); gravity {g_r:.6g} (reduced; {g!r} m/s^2)
pair_style      rheo {cut_r!r} rho/damp {resolved["sph"]["delta"]!r}
pair_coeff      * *
fix             rheo all rheo {cut_r!r} quintic 0 interface/reconstruct
fix             pressure all rheo/pressure * linear
fix             viscosity all rheo/viscosity * constant {nu_r!r}
fix             gravity fluid gravity {g_r!r} vector {gvec}
fix             still wall setforce 0.0 0.0 0.0
compute         rho all rheo/property/atom rho
compute         rhomax fluid reduce max c_rho
compute         rhomin fluid reduce min c_rho
variable        rhomax equal c_rhomax
variable        rhomin equal c_rhomin
# stop (soft: the final state is still written) on a lost fluid particle or the density leaving its band
variable        drho equal ternary(v_rhomax-1>1-v_rhomin,v_rhomax-1,1-v_rhomin)
fix             watch_lost all halt 10 v_nlost > 0 error soft
fix             watch_density all halt 10 v_drho > {resolved["limits"]["max_density_variation"]!r} error soft
timestep        {dt_r!r}
thermo_style    custom step time atoms v_nfluid v_rhomax v_rhomin ke v_nlost
thermo          {max(1, steps // 20)}
thermo_modify   lost warn norm no flush yes
run             {steps}
write_dump      all custom final.lammpstrj id type x y z vx vy vz c_rho modify colname c_rho rho time yes
print           "SPHSPLAT_END step $(step) time $(time)"
"""
    (run_dir / DECK).write_text(deck)
    return {
        "atoms": n_f + n_w,
        "fluid_atoms": n_f,
        "wall_atoms": n_w,
        "kernel_cut_m": cut,
        "viscosity_Pa_s": eta,
        "sound_speed_m_s": c,
        "units": scale,
    }
