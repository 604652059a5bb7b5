"""Regenerate the force references tests/reference/forces_*.yaml (pair sph/wcsph, the reference loops).

    .venv/bin/python tests/reference/regen_forces.py [--check]

Each reference is a small scene (a few hundred atoms: a jittered liquid block with an oxide row
on three layers of no-slip boundary particles, random velocities and densities) with the exact
pair_style and pair_coeff lines, its atoms, and what sph/wcsph computes from it with the installed
LAMMPS and the plugin built from this tree: the forces, drho and desph of every atom and the
pressure at step 0 (``run 0``: fix sph sets the estimated velocities to the velocities, so every
term acts), and again after a few steps of ``fix sph``.  The tolerances
written with it (``epsilon``) are explained in the file.  tests/test_plugin_forces.py compares
both styles (sph/wcsph and sph/wcsph/opt) to it, so a drift in any force term fails in seconds.
``--check`` prints the largest deviation of each style from the stored files instead of writing.
Regenerate only when a change of the physics is intended, and say so in the commit.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
from datetime import date
from pathlib import Path

import numpy as np
import yaml

HERE = Path(__file__).resolve().parent
DX, RHO, C, MU, CV = 1e-4, 1000.0, 5.0, 1e-3, 500.0
STEPS = 4
DT = 2e-6
QUANTITIES = ("f", "drho", "desph")

#: name -> settings of the scene (the pair style's arguments, conductivity or none)
SCENES = {
    # 2D: cubic spline, heat conduction (the fused loop's scalar omp simd pass)
    "forces_2d": {"dim": 2, "n": (16, 12), "seed": 2, "kernel": "cubic", "k": 20.0},
    # 3D: Wendland C2, no conduction (the fused loop's vector-lane pass)
    "forces_3d": {"dim": 3, "n": (7, 6), "seed": 3, "kernel": "wendland", "k": None},
}

#: the tolerances, relative to the largest |value| of the quantity in the reference; the
#: rationale is written into every file
EPSILON = {"init": 1e-12, "run": 1e-12}
EPSILON_NOTE = (
    "relative to the largest |value| of each quantity (f, drho, desph; the pressure relative to "
    "itself). sph/wcsph reproduces its own reference bit for bit on the machine that wrote it; "
    "sph/wcsph/opt sums the same terms in another order, so it differs by round-off: about 1e-16 "
    "per operation, over some 30 neighbours with cancellation: measured at most 1.5e-15 at step 0 "
    "and 1.3e-15 after the steps (2026-12-18, x86-64 GCC 12, portable build; "
    "regen_forces.py --check prints it). The bounds allow about 700 times that (another compiler, FMA "
    "contraction in a native build, another vector width, the growth of the round-off over the "
    "steps). The smallest term is caught too: the Morris viscosity of sph/wcsph times 1.0001 moved "
    "f by 5e-9 to 7e-9 of its largest value at step 0, thousands of times the bound."
)


def scene_atoms(spec: dict) -> list[list]:
    """[id, type, x, y, z, vx, vy, vz, rho, esph] of every atom (type 1 liquid, 2 oxide, 3 boundary)"""
    dim, (nx, ny) = spec["dim"], spec["n"]
    rng = np.random.default_rng(spec["seed"])
    atoms = []
    side = [np.arange(nx)] * (dim - 1)
    for layer in range(3):
        for idx in np.stack(np.meshgrid(*side, indexing="ij"), -1).reshape(-1, dim - 1):
            p = [(idx[0] + 0.5) * DX, -(layer + 0.5) * DX, (idx[1] + 0.5) * DX if dim == 3 else 0.0]
            atoms.append([3, *p, 0.0, 0.0, 0.0, RHO, CV * 900.0])
    grid = np.stack(np.meshgrid(*([np.arange(nx)] * (dim - 1) + [np.arange(ny)]), indexing="ij"), -1)
    for idx in grid.reshape(-1, dim):
        p = np.zeros(3)
        p[0], p[1] = (idx[0] + 0.5) * DX, (idx[-1] + 0.5) * DX
        if dim == 3:
            p[2] = (idx[1] + 0.5) * DX
        p[:dim] += rng.uniform(-0.1, 0.1, dim) * DX
        v = np.zeros(3)
        v[:dim] = rng.uniform(-0.2, 0.2, dim)
        atoms.append(
            [
                2 if idx[-1] == ny - 1 else 1,
                *map(float, p),
                *map(float, v),
                RHO + float(rng.uniform(-20, 20)),
                CV * (1000.0 + float(rng.uniform(-50, 50))),
            ]
        )
    return [[k + 1, int(a[0]), *(float(v) for v in a[1:])] for k, a in enumerate(atoms)]


def pair_lines(spec: dict, style: str) -> list[str]:
    """the pair style and coefficients: liquid and oxide, a no-slip wall (type 3) with eq. 13's repulsion"""
    h = 1.3 * DX
    coeff = f"{RHO} {C} {MU} {h!r}" + (f" {spec['k']!r}" if spec["k"] else "")
    wall = f"wall {(0.5 * C) ** 2!r} {1.2 * DX!r}"
    return [
        f"pair_style {style} {spec['kernel']} delta 0.1 boundary 3",
        f"pair_coeff * * {coeff}",
        f"pair_coeff 1 3 {coeff} {wall}",
        f"pair_coeff 2 3 {coeff} {wall}",
    ]


def run_scene(spec: dict, atoms: list[list], pair: list[str], plugin: str, workdir: Path) -> dict:
    """LAMMPS on the scene: {"lammps_version", "init": {...}, "run": {...}} with f (n x 3), drho,
    desph (per atom, in id order) and the pressure"""
    dim, (nx, ny) = spec["dim"], spec["n"]
    m = RHO * DX**dim
    L = nx * DX
    box = [(0.0, L), (-3 * DX, (ny + 6) * DX), (0.0, L) if dim == 3 else (-DX / 2, DX / 2)]
    lines = ["force reference scene", "", f"{len(atoms)} atoms", "3 atom types", ""]
    lines += [f"{lo!r} {hi!r} {a}lo {a}hi" for (lo, hi), a in zip(box, "xyz")]
    lines += ["", "Masses", "", f"1 {m!r}", f"2 {m!r}", f"3 {m!r}", "", "Atoms # sph", ""]
    lines += [f"{a[0]} {a[1]} {a[8]!r} {a[9]!r} {CV} {a[2]!r} {a[3]!r} {a[4]!r}" for a in atoms]
    lines += ["", "Velocities", ""] + [f"{a[0]} {a[5]!r} {a[6]!r} {a[7]!r}" for a in atoms]
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "scene.data").write_text("\n".join(lines) + "\n")
    dump = "id fx fy fz c_r[1] c_r[2] modify sort id format float %.17g"
    pair_block = "\n".join(pair)
    (workdir / "in.scene").write_text(f"""units si
dimension {dim}
atom_style sph
boundary p f p
atom_modify map array
read_data scene.data
plugin load {plugin}
{pair_block}
neighbor {0.2 * DX!r} bin
neigh_modify every 1 delay 0 check yes
group fluid type 1 2
compute r all property/atom drho desph
thermo_style custom step press
thermo_modify format float %.17g
fix 1 fluid sph
{"fix 2 all enforce2d" if dim == 2 else ""}
timestep {DT!r}
run 0
write_dump all custom init.txt {dump}
run {STEPS}
write_dump all custom run.txt {dump}
""")
    lmp = Path(sys.executable).parent / "lmp"
    subprocess.run([str(lmp), "-in", "in.scene", "-log", "log.scene", "-screen", "none"], cwd=workdir, check=True)
    log = (workdir / "log.scene").read_text()
    press = [float(p) for p in re.findall(r"^\s+(?:0|%d)\s+(\S+)\s*$" % STEPS, log, re.M)]
    out = {"lammps_version": log.splitlines()[0].strip()}
    # the thermo rows: step 0 of "run 0", then steps 0 and STEPS of the run
    if len(press) != 3:
        raise RuntimeError(f"expected 3 thermo rows in {workdir / 'log.scene'}, found {len(press)}")
    for name, p in (("init", press[0]), ("run", press[-1])):
        d = np.loadtxt(workdir / f"{name}.txt", skiprows=9)
        out[name] = {"f": d[:, 1:4], "drho": d[:, 4], "desph": d[:, 5], "pressure": p}
    return out


def deviations(ref: dict, got: dict) -> dict:
    """largest |got - ref| of each quantity over the largest |ref| (the pressure over |ref|)"""
    dev = {}
    for stage in ("init", "run"):
        r, g = ref[stage], got[stage]
        for q in QUANTITIES:
            a, b = np.asarray(g[q], float), np.asarray(r[q], float)
            scale = np.max(np.abs(b))
            dev[f"{stage}.{q}"] = float(np.max(np.abs(a - b)) / scale) if scale > 0 else float(np.max(np.abs(a)))
        dev[f"{stage}.pressure"] = abs(g["pressure"] - r["pressure"]) / abs(r["pressure"])
    return dev


def load(name: str) -> dict:
    return yaml.safe_load((HERE / f"{name}.yaml").read_text())


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="compare both styles to the stored files, write nothing")
    args = ap.parse_args(argv)
    sys.path.insert(0, str(HERE.parents[1] / "src"))
    from sphsplat import plugin

    lib = str(plugin.build())
    for name, spec in SCENES.items():
        atoms = scene_atoms(spec)
        with tempfile.TemporaryDirectory() as tmp:
            if args.check:
                stored = load(name)
                for style in ("sph/wcsph", "sph/wcsph/opt"):
                    pair = [ln.replace("STYLE", style) for ln in stored["pair"]]
                    got = run_scene(spec, stored["atoms"], pair, lib, Path(tmp) / style.replace("/", "_"))
                    dev = deviations(stored, got)
                    print(name, style, " ".join(f"{k} {v:.1e}" for k, v in dev.items()))
                continue
            got = run_scene(spec, atoms, pair_lines(spec, "sph/wcsph"), lib, Path(tmp))
        doc = {
            "description": f"sph/wcsph force reference, {spec['dim']}D, {spec['kernel']} kernel, "
            f"heat conduction {'on' if spec['k'] else 'off'}, no-slip boundary with eq. 13's wall",
            "regenerate": ".venv/bin/python tests/reference/regen_forces.py",
            "date": date.today().isoformat(),
            "lammps_version": got["lammps_version"],
            "dimension": spec["dim"],
            "kernel": spec["kernel"],
            "steps": STEPS,
            "timestep_s": DT,
            "pair": pair_lines(spec, "STYLE"),
            "epsilon": dict(EPSILON),
            "epsilon_note": EPSILON_NOTE,
            "atoms_columns": "id type x y z vx vy vz rho esph",
            "atoms": atoms,
        }
        for stage in ("init", "run"):
            g = got[stage]
            doc[stage] = {
                "pressure": float(g["pressure"]),
                "f": [[float(v) for v in row] for row in g["f"]],
                "drho": [float(v) for v in g["drho"]],
                "desph": [float(v) for v in g["desph"]],
            }
        (HERE / f"{name}.yaml").write_text(
            "# written by tests/reference/regen_forces.py; do not edit by hand\n"
            + yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=200)
        )
        print(f"wrote {HERE / (name + '.yaml')}: {len(atoms)} atoms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
