"""Prepare a run folder, run LAMMPS under MPI, read how the run ended, postprocess.

A run folder ``runs/<case>/<timestamp>/`` is never replaced: a second run in the same
second gets a suffix, and ``runs/<case>/latest`` points at the newest.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import time
from datetime import datetime
from pathlib import Path

from . import geometry, physics, plugin, render

FILES = {"data": "particles.data", "dump": "dump.lammpstrj", "deck": "deck.lmp", "log": "log.lammps",
         "screen": "lammps.out"}

HALT_RE = re.compile(r"Fix halt condition for fix-id (\S+) met on step (\d+) with value (\S+)")
#: fix sph/watchdog's diagnosis: key=value fields (docs/styles/fix_sph_watchdog.md)
WATCHDOG_RE = re.compile(r"^SPHSPLAT_WATCHDOG (.*)$", re.M)
#: what to do about each watchdog quantity
WATCHDOG_ADVICE = {
    "finite": "a value became NaN or infinite: the integration diverged; reduce dt",
    "lost": "particles left the domain (lost atoms): the flow is unstable or leaves the box; "
            "reduce dt or enlarge domain.half_width_m",
    "density": "the density left its allowed band: raise the sound speed or reduce dt",
    "below": "a fluid particle passed through the substrate: stiffen the wall (wall.D_m2_s2) or reduce dt",
    "energy": "the fluid gained energy no force supplies: the integration is unstable; reduce dt",
}
DIAGNOSES = {
    "watch_lost": "fluid particles left the domain (lost atoms): the flow is unstable or leaves the box; "
                  "reduce dt or enlarge domain.half_width_m",
    "watch_finite": "a value became NaN or infinite: the integration diverged; reduce dt",
    "watch_density": "the density left its allowed band: raise the sound speed or reduce dt",
    "watch_substrate": "fluid particles passed through the substrate: stiffen the wall (wall.D_m2_s2) or "
                       "reduce dt",
}


def venv_bin() -> Path:
    return Path(sys.executable).parent


def new_run_dir(root: Path, name: str) -> Path:
    base = root / name
    base.mkdir(parents=True, exist_ok=True)
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
    for k in range(1000):
        cand = base / (stamp if k == 0 else f"{stamp}-{k}")
        try:
            cand.mkdir()
        except FileExistsError:
            continue
        return cand
    raise RuntimeError(f"could not create a new run folder under {base}")


def point_latest(run_dir: Path) -> None:
    link = run_dir.parent / "latest"
    tmp = run_dir.parent / f".latest-{os.getpid()}"
    if tmp.is_symlink() or tmp.exists():
        tmp.unlink()
    tmp.symlink_to(run_dir.name)
    os.replace(tmp, link)


def prepare(case: dict, case_file: str, run_dir: Path, plugin_library: Path | None = None) -> dict:
    """Write particles.data, deck.lmp and case.json into run_dir; return the resolved case.
    ``plugin_library``: the plugin the deck loads (default: where ``sphsplat.plugin.build`` puts it)."""
    derived = physics.derive(case)
    scene = geometry.build_scene(case, derived)
    types = geometry.type_map(case)
    masses = {t: derived["particle_mass_kg"] for t in types.values()}
    masses[types["substrate"]] = derived["substrate_particle_mass_kg"]
    geometry.write_data(scene, run_dir / FILES["data"], case["fluid"]["density_kg_m3"], masses, len(types))
    stages, droplets = insertion_stages(case, derived, scene, types, masses, run_dir)
    if case["sph"]["style"] == "wcsph" and plugin_library is None:
        plugin_library = plugin.library()  # where the build step puts it; rendering builds nothing
    ctx = render.context(case, derived, scene.info, types, FILES, case_file, plugin_library, thermal=derived["thermal"],
                         stages=stages)
    (run_dir / FILES["deck"]).write_text(render.render_deck(ctx))
    resolved = {
        **case,
        "case_file": case_file,
        "derived": derived,
        "scene": scene.info,
        "types": types,
        "masses_kg": {str(t): m for t, m in masses.items()},
        "rho0_kg_m3": case["fluid"]["density_kg_m3"],
        "spacing_m": case["resolution"]["spacing_m"],
        "vertical_axis": case["dimension"] - 1,
        "dt_s": derived["dt_s"],
        "wall_r0_m": derived["wall"]["r0_m"],
        "droplet": {**case["droplet"], "center_m": scene.info["droplet_center_m"],
                    "velocity_m_s": [0.0, -derived["impact_velocity_m_s"], 0.0] if case["dimension"] == 2
                    else [0.0, 0.0, -derived["impact_velocity_m_s"]]},
        "substrate": {**case["substrate"], "surface_m": 0.0,
                      "surface_polyline_m": scene.surface_polyline.tolist()},
        "output": {"dump_every_steps": derived["dump_every_steps"], "snapshot_ms": case["time"]["snapshot_ms"]},
        "thermal": derived["thermal"],
    }
    if droplets:
        resolved["droplets"] = droplets
    (run_dir / "case.json").write_text(json.dumps(resolved, indent=2))
    return resolved


def insertion_stages(case: dict, derived: dict, scene, types: dict, masses: dict, run_dir: Path):
    """The deck's run stages: one per droplet inserted during the run (its data file written
    here), and the atom-id ranges of every droplet (LAMMPS's read_data add append numbers new
    atoms after the largest id present)."""
    dt, steps = derived["dt_s"], derived["steps"]
    n1 = scene.info["droplet_particles"]
    if not case["more_droplets"]:
        return [{"upto": steps, "insert": []}], []
    droplets = [{"id": 1, "center_m": scene.info["droplet_center_m"], "release_time_s": 0.0,
                 "first_atom_id": 1, "last_atom_id": n1}]
    stages, n_atoms, n_fluid = [], len(scene.types), n1  # stage: run up to `upto`, then insert
    top = scene.info["substrate_top_m"]
    for k, spec in enumerate(case["more_droplets"], start=2):
        drop = geometry.later_droplet(case, derived, spec, top, scene.box)
        name = f"droplet_{k}.data"
        geometry.write_data(drop, run_dir / name, case["fluid"]["density_kg_m3"], masses, len(types))
        n = len(drop.types)
        release_step = max(1, int(round(spec["release_s"] / dt)))
        if not stages or stages[-1]["upto"] != release_step:  # droplets released together share a stage
            stages.append({"upto": release_step, "after": []})
        n_fluid += n
        # at its release the deck lifts it clear of what is beneath it by then (earlier splats,
        # liquid or solid): within its radius plus the kernel support of its axis, its lowest
        # particle is bottom_height_m above the highest, as it was above the substrate
        reach = case["droplet"]["radius_m"] + derived["kernel_support_m"]
        stages[-1]["after"].append({"file": name, "group": f"droplet{k}", "nfluid0": n_fluid,
                                    "x_lo_m": spec["center_x_m"] - reach, "x_hi_m": spec["center_x_m"] + reach,
                                    "bottom_m": top + spec["bottom_height_m"], "gap_m": spec["bottom_height_m"],
                                    "ceiling_m": scene.box[1][1] - case["resolution"]["spacing_m"]})
        droplets.append({"id": k, "center_m": drop.info["droplet_center_m"], "release_time_s": release_step * dt,
                         "first_atom_id": n_atoms + 1, "last_atom_id": n_atoms + n})
        n_atoms += n
    stages.append({"upto": steps, "after": []})
    # the deck inserts a stage's droplets before running the next stage
    return ([{"upto": st["upto"], "insert": stages[i - 1]["after"] if i else []} for i, st in enumerate(stages)],
            droplets)


def lammps_command(np_: int, deck: str = FILES["deck"]) -> list[str]:
    b = venv_bin()
    mpirun = shutil.which("mpirun", path=str(b)) or "mpirun"
    lmp = shutil.which("lmp", path=str(b)) or "lmp"
    return [mpirun, "-np", str(np_), lmp, "-in", deck, "-log", FILES["log"], "-screen", "none"]


def read_ending(run_dir: Path, returncode: int) -> dict:
    """Status and diagnosis of a finished LAMMPS run, from its log."""
    log = run_dir / FILES["log"]
    text = log.read_text(errors="replace") if log.exists() else ""
    w = WATCHDOG_RE.search(text)
    if w:
        f = dict(kv.split("=", 1) for kv in w.group(1).split() if "=" in kv)
        q = f.get("quantity", "unknown")
        where = f"atom {f.get('atom')} at ({f.get('x')}, {f.get('y')}, {f.get('z')}) m"
        return {"status": f"failed: {q}",
                "diagnosis": f"step {f.get('step')}, t = {f.get('time')} s: {q} tripped by {where}, "
                             f"value {f.get('value')} (limit {f.get('limit')}); {WATCHDOG_ADVICE.get(q, '')}",
                "failed_step": int(f["step"]) if f.get("step", "").isdigit() else None,
                "watchdog": f}
    m = HALT_RE.search(text)
    if m and m.group(1) == "solidified":
        return {"status": "ok", "diagnosis": f"stopped at step {m.group(2)}: no liquid left (all solid)",
                "failed_step": None}
    if m:
        fix, step, value = m.groups()
        what = fix.removeprefix("watch_")
        return {"status": f"failed: {what}", "diagnosis": f"step {step}: {fix} tripped with value {value}; "
                f"{DIAGNOSES.get(fix, '')}", "failed_step": int(step)}
    err = re.search(r"^ERROR.*$", text, re.M)
    if returncode != 0 or err:
        line = err.group(0) if err else f"LAMMPS exited with code {returncode} (see {FILES['log']})"
        return {"status": "failed: lammps error", "diagnosis": line}
    if "SPHSPLAT_END" not in text:
        return {"status": "failed: incomplete", "diagnosis": "the log ends before the run finished"}
    return {"status": "ok", "diagnosis": ""}


NLOCAL_RE = re.compile(r"^Nlocal:\s+(\S+) ave\s+(\S+) max\s+(\S+) min", re.M)


def atoms_per_rank(log_text: str) -> dict | None:
    """Owned atoms per MPI rank at the end of the last run stage (LAMMPS's Nlocal line)."""
    found = NLOCAL_RE.findall(log_text)
    if not found:
        return None
    ave, mx, mn = (float(v) for v in found[-1])
    return {"min": int(mn), "max": int(mx), "ave": ave, "max_over_ave": mx / ave if ave > 0 else None}


def run_facts(resolved: dict) -> dict:
    """What metrics.json reports of the set-up: time step and its limits, numbers, counts."""
    d = resolved["derived"]
    return {
        "dt_s": d["dt_s"], "dt_binding": d["dt_binding"], "dt_source": d["dt_source"], "dt_limits_s": d["dt_limits_s"],
        "sound_speed_m_s": d["sound_speed_m_s"], "impact_velocity_m_s": d["impact_velocity_m_s"],
        "kinematic_viscosity_m2_s": d["kinematic_viscosity_m2_s"],
        "reference_length": resolved["numbers"]["reference_length"], "numbers": d["numbers"],
        "droplet_particles": resolved["scene"]["droplet_particles"],
        "sph_style": resolved["sph"]["style"], "wall_slip": resolved["wall"]["slip"],
    }


def run_lammps(run_dir: Path, np_: int, facts: dict | None = None) -> dict:
    env = dict(os.environ, OMP_NUM_THREADS="1")
    cmd = lammps_command(np_)
    t0 = time.perf_counter()
    with open(run_dir / FILES["screen"], "w") as out:
        proc = subprocess.run(cmd, cwd=run_dir, stdout=out, stderr=subprocess.STDOUT, env=env)
    wall = time.perf_counter() - t0
    info = {"np": np_, "wall_time_s": wall, "returncode": proc.returncode, "command": " ".join(cmd), **(facts or {})}
    info.update(read_ending(run_dir, proc.returncode))
    log = run_dir / FILES["log"]
    info["atoms_per_rank"] = atoms_per_rank(log.read_text(errors="replace")) if log.exists() else None
    (run_dir / "run_info.json").write_text(json.dumps(info, indent=2))
    return info
