"""Verification scenes: particle sets with exact answers, run through the same deck
template as the droplet cases (``templates/deck.lmp.j2``).

A verification scene is built in code, not from a case file: it fixes its own fluid,
boundaries and body force.  :func:`base_case` gives the template every field it reads
(the case defaults), :func:`run_scene` writes particles, deck and case.json into a new
run folder and runs LAMMPS.
"""

from __future__ import annotations

import copy
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import config, geometry, physics, render, rundir, runner, workflow


@dataclass
class VerifyScene:
    name: str
    dimension: int
    spacing: float
    positions: np.ndarray  # (N, 3)
    types: np.ndarray  # (N,)
    velocities: np.ndarray  # (N, 3)
    box: tuple
    boundary: str
    types_of: dict[str, int]
    rho0: float
    sound_speed: float
    kinematic_viscosity: float
    h: float
    dt: float
    steps: int
    dump_every: int
    body_force: tuple[float, tuple[float, float, float]] = (0.0, (0.0, -1.0, 0.0))
    sph: dict = field(default_factory=dict)
    extra_deck: str = ""  # lines appended before the run (extra dumps for a problem)
    limits: dict = field(default_factory=dict)
    wall_r0_over_spacing: float = 1.0  # the 12-4 repulsion's range, for scenes with walls
    thermal: dict | None = None  # a solidifying scene (see render.context)
    esph: np.ndarray | None = None
    cv: np.ndarray | None = None
    # surface tension and wetting: {"surface_tension_N_m": sigma, "contact_angle_deg": theta or None}
    capillary: dict | None = None
    #: per-particle initial density (a scene that starts under pressure); None: rho0 everywhere
    density: np.ndarray | None = None


def base_case(name: str, dimension: int, spacing: float, rho0: float, sph: dict) -> dict:
    """The case defaults with what a verification scene sets itself."""
    c = copy.deepcopy(config.DEFAULTS)
    c["name"] = name
    c["description"] = f"verification scene {name}"
    c["dimension"] = dimension
    c["fluid"]["density_kg_m3"] = rho0
    c["resolution"]["spacing_m"] = spacing
    c["sph"].update(sph)
    c["wall"]["slip"] = "no-slip"
    return c


def derived_for(s: VerifyScene) -> dict:
    """The derived numbers the deck reads, for a scene that fixes its own c, nu, dt."""
    wall_ds = s.spacing
    m = s.rho0 * s.spacing**s.dimension
    D = physics.wall_D_auto(s.sound_speed)
    r0 = s.wall_r0_over_spacing * s.spacing
    eps, sigma = physics.mie_from_paper(D, r0, m)
    return {
        "steps": s.steps,
        "dt_s": s.dt,
        "dump_every_steps": s.dump_every,
        "dt_limits_s": {"given": s.dt},
        "dt_binding": "given",
        "dt_source": "verification scene",
        "smoothing_length_m": s.h,
        "kernel_support_m": 2.0 * s.h,
        "sound_speed_m_s": s.sound_speed,
        "kinematic_viscosity_m2_s": s.kinematic_viscosity,
        "dynamic_viscosity_Pa_s": s.rho0 * s.kinematic_viscosity,
        "particle_mass_kg": m,
        "wall": {
            "D_m2_s2": D,
            "r0_m": r0,
            "mie_epsilon_J": eps,
            "mie_sigma_m": sigma,
            "particle_spacing_m": wall_ds,
            "thickness_m": 3 * wall_ds,
        },
    }


def run_scene(s: VerifyScene, runs_root: Path, np_: int = 1) -> tuple[Path, dict]:
    """Write and run one verification scene; returns (run folder, run info)."""
    run_dir = rundir.new_run_dir(runs_root, s.name)
    case = base_case(s.name, s.dimension, s.spacing, s.rho0, s.sph)
    case["limits"].update(s.limits)
    if s.capillary:
        case["fluid"]["surface_tension_N_m"] = s.capillary["surface_tension_N_m"]
        case["wall"]["contact_angle_deg"] = s.capillary.get("contact_angle_deg")
        if "solid_contact_angle_deg" in s.capillary:
            case["wall"]["solid_contact_angle_deg"] = s.capillary["solid_contact_angle_deg"]
    d = derived_for(s)
    masses = {t: d["particle_mass_kg"] for t in s.types_of.values()}
    scene = geometry.Scene(
        s.positions, s.types, s.velocities, np.zeros((2, 2)), np.zeros(3), s.box, {}, esph=s.esph, cv=s.cv
    )
    rho = s.rho0 if s.density is None else s.density
    geometry.write_data(scene, run_dir / rundir.FILES["data"], rho, masses, len(s.types_of))
    info = {
        "droplet_particles": int(np.count_nonzero(s.types != s.types_of.get("substrate", -1))),
        "liquid_particles": int(np.count_nonzero(s.types == s.types_of["liquid"])),
        "oxide_particles": 0,
        "substrate_particles": int(np.count_nonzero(s.types == s.types_of.get("substrate", -1))),
    }
    lib = workflow.plugin_library(case)
    ctx = render.context(
        case,
        d,
        info,
        s.types_of,
        rundir.FILES,
        f"sphsplat.verify ({s.name})",
        lib,
        boundary=s.boundary,
        body_force=s.body_force,
        thermal=s.thermal,
    )
    deck = render.render_deck(ctx)
    if s.extra_deck:
        deck = deck.replace("\nrun ", "\n" + s.extra_deck.rstrip() + "\n\nrun ", 1)
    (run_dir / rundir.FILES["deck"]).write_text(deck)
    (run_dir / rundir.FILES["case"]).write_text(
        json.dumps({**case, "derived": d, "scene": info, "types": s.types_of, "dt_s": s.dt}, indent=2)
    )
    return run_dir, runner.run_lammps(run_dir, np_, progress=False)  # verify prints one row per result


def lattice(lo: np.ndarray, hi: np.ndarray, dx: float, dimension: int) -> np.ndarray:
    """Cell-centred lattice points filling the box [lo, hi) (dimension 2: z = 0)."""
    axes = [np.arange(lo[k] + 0.5 * dx, hi[k] - 1e-12 * dx, dx) for k in range(dimension)]
    grid = np.meshgrid(*axes, indexing="ij")
    pts = np.column_stack([g.ravel() for g in grid])
    if dimension == 2:
        pts = np.column_stack([pts, np.zeros(len(pts))])
    return pts


def layer_over_wall(dx: float, h: float, height: float, top_wall: bool = False):
    """A periodic 2D layer of liquid (lattice, ``height`` deep, at least 6 h wide: two cutoffs
    and more) on rows of wall particles continuing the lattice below y = 0 (and above
    ``height`` with ``top_wall``), as deep as the kernel support.  Types: liquid 1, wall 2.
    Returns (positions, types, width, wall layers)."""
    nx = max(8, int(math.ceil(6 * h / dx)))
    width = nx * dx
    fluid = lattice(np.zeros(3), np.array([width, height, 0.0]), dx, 2)
    layers = int(math.ceil(2 * h / dx))
    xs = (np.arange(nx) + 0.5) * dx
    rows = []
    for k in range(layers):
        for y in (-(k + 0.5) * dx,) + ((height + (k + 0.5) * dx,) if top_wall else ()):
            rows.append(np.column_stack([xs, np.full(nx, y), np.zeros(nx)]))
    wall = np.vstack(rows)
    types = np.concatenate([np.ones(len(fluid), dtype=int), np.full(len(wall), 2)])
    return np.vstack([fluid, wall]), types, width, layers


def steps_for(t_end: float, dt: float) -> int:
    return int(math.ceil(t_end / dt - 1e-9))
