"""Benchmark: the plugin's sph/wcsph against the stock LAMMPS SPH styles on the case 1 scene
(same particles, steps and time step), in atom-steps per second per core, with the LAMMPS
timer breakdown and the peak resident memory per rank.

    python -m sphsplat.studies.bench [--np N [N ...]] [--reps 3] [--steps S] [--runs-dir runs]
                                     [--set FIELD=VALUE ...] [--case inputs/case1.yaml]

writes runs/bench/<timestamp>/ (and latest) with bench.json and report.md; each repetition
runs in its own folder below it (<variant>/np<N>/rep<k>/, deck and log kept).

How it measures:

- Variants: ``wcsph-cubic`` (the plugin with its defaults: cubic B-spline, h = 1.3 dx, support
  2h), ``wcsph-lucy`` (the plugin with the Lucy kernel), ``stock-lucy`` (sph/taitwater/morris)
  and ``stock-av-lucy`` (sph/taitwater, Monaghan viscosity). All run on a free-slip wall, the
  only wall the stock styles have, so the pair sets are the same; the stock Lucy support is
  ``sph.kernel_support_over_h`` = 2.0 times the same h, the plugin's 2h, so every variant has
  the same neighbours.
- The same dt for all: the plugin's auto dt (``physics.derive``), passed as ``time.dt_s``
  (with ``time.force_dt`` only for a variant whose own limit is lower), and a fixed number of
  steps through ``time.end_s = steps dt``. Dumps are written only at the first and last step,
  so the timing is of the dynamics, not of the dump cadence. No postprocessing.
- Throughput = atoms x steps / loop time / np, from LAMMPS's "Loop time of ..." line; all atoms
  (fluid and substrate) count, and the fluid-only figure is reported beside it. The median
  over the repetitions is the result; the timer breakdown is the median repetition's.
- Repetitions run interleaved (every variant's rep 1, then every variant's rep 2, ...), so a
  slow drift of the machine hits every variant alike.
- Peak RSS per rank: ``ru_maxrss`` of ``RUSAGE_CHILDREN`` inside a small wrapper process per
  repetition, which runs ``mpirun <LAMMPS binary>``. The venv's ``lmp`` is a Python launcher
  that runs the binary as its child; the bench gives the wrapper the environment the launcher
  would set and names the binary itself, so the figure is the LAMMPS binary's (the largest
  single rank; mpirun and its proxy are far smaller). LAMMPS's own "Per MPI rank memory
  allocation" (its data structures only, no code or libraries) is reported too.
- A repetition counts only if the run ended ``ok`` (no watchdog stop, no error) after exactly
  the steps asked for; otherwise the variant records the failure instead of a speed and its
  remaining repetitions are skipped (a watchdog stop repeats identically).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import time
from datetime import datetime
from pathlib import Path

from .. import config, physics, rundir, runner
from ..render import sph_pair
from ..resources import shipped_case
from ..workflow import EXIT_INPUT, EXIT_RUN, plugin_library
from .common import markdown_table, study_dir, write_json

#: Overrides every variant shares: the stock styles' only wall, and a stock Lucy support of 2h.
COMMON = ["wall.slip=free", "sph.kernel_support_over_h=2.0"]
#: Variant name -> its overrides (applied after COMMON and the user's --set).
VARIANTS = {
    "wcsph-cubic": ["sph.style=wcsph", "sph.kernel=cubic"],
    "wcsph-lucy": ["sph.style=wcsph", "sph.kernel=lucy"],
    "stock-lucy": ["sph.style=stock"],
    "stock-av-lucy": ["sph.style=stock-av"],
}
#: The variant whose auto dt every variant runs with.
DT_FROM = "wcsph-cubic"
#: 1.3 ms of the impact at the plugin's dt (0.52 us), about 2 s per repetition of the plugin on one
#: core at 50 um. Longer runs leave the stock sph/taitwater/morris behind: on this scene its density
#: variation is 2.7% up to step 2500, 4.5% at 3000, and it trips the 10% watchdog at step 3900
#: (the plugin stays within 2.1% for 12000 steps), so it would record a failure, not a speed.
DEFAULT_STEPS = 2500
#: The memory goal: the plugin adds at most 20% to the stock styles' peak RSS.
MEMORY_GOAL_RATIO = 1.20
TIMER_SECTIONS = ("Pair", "Neigh", "Comm", "Output", "Modify", "Other")
#: The 3D scene: paper case 5 as the workflow runs it (plugin, no-slip wall, its auto dt), at
#: np = 1 and 2, for the parallel efficiency.  3000 steps: the first 3 ms, impact and spreading.
SCENE_3D = shipped_case("case5")
STEPS_3D = 3000
NP_3D = (1, 2)

LOOP_RE = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", re.M)
CPU_RE = re.compile(r"^(\S+)% CPU use with (\d+) MPI tasks x (\d+) OpenMP threads", re.M)
MEM_RE = re.compile(r"^Per MPI rank memory allocation \(min/avg/max\) = (\S+) \| (\S+) \| (\S+) Mbytes", re.M)
BUILDS_RE = re.compile(r"^Neighbor list builds = (\d+)", re.M)
TIMER_ROW_RE = re.compile(r"^(\w+)\s*\|(.*)$")


# ---------------------------------------------------------------------------------------------
# reading a LAMMPS log
# ---------------------------------------------------------------------------------------------

def _float(text: str) -> float | None:
    text = text.strip()
    return float(text) if text else None


def parse_timer_table(text: str) -> dict[str, dict]:
    """The "MPI task timing breakdown" table of a log: section -> min/avg/max time (s), %varavg, %total.

    The ``Other`` row has only the average time and the share of the total.
    """
    start = text.find("MPI task timing breakdown:")
    if start < 0:
        return {}
    table = {}
    for line in text[start:].splitlines()[3:]:  # title, column header, rule
        m = TIMER_ROW_RE.match(line)
        if not m:
            break
        cells = [_float(c) for c in m.group(2).split("|")]
        if len(cells) != 5:
            break
        table[m.group(1)] = dict(zip(("min_s", "avg_s", "max_s", "varavg_pct", "total_pct"), cells))
    return table


def parse_log(text: str) -> dict:
    """Timing facts of the (single) run of a log; a key is None when its line is missing."""
    out = {"loop_time_s": None, "log_np": None, "log_steps": None, "log_atoms": None, "cpu_use_pct": None,
           "lammps_memory_mb": None, "neighbor_list_builds": None,
           "lammps_version": text.splitlines()[0].strip() if text.startswith("LAMMPS") else None}
    if m := LOOP_RE.search(text):
        out.update(loop_time_s=float(m.group(1)), log_np=int(m.group(2)), log_steps=int(m.group(3)),
                   log_atoms=int(m.group(4)))
    if m := CPU_RE.search(text):
        out["cpu_use_pct"] = float(m.group(1))
    if m := MEM_RE.search(text):
        out["lammps_memory_mb"] = float(m.group(3))  # the largest rank
    if m := BUILDS_RE.search(text):
        out["neighbor_list_builds"] = int(m.group(1))
    out["timer"] = parse_timer_table(text)
    return out


# ---------------------------------------------------------------------------------------------
# one repetition: a wrapper process per run, so RUSAGE_CHILDREN is this run's LAMMPS alone
# ---------------------------------------------------------------------------------------------

def binary_command(np_: int) -> tuple[list[str], dict]:
    """``runner.lammps_command`` with the venv's Python launcher replaced by the LAMMPS binary it
    starts, and the environment the launcher gives that binary (LD_LIBRARY_PATH with the wheel's
    MPI, LAMMPS_PLUGIN_PATH), which importing the launcher module sets up."""
    import lammps.executable as launcher

    cmd = runner.lammps_command(np_)
    lmp = shutil.which("lmp", path=str(runner.venv_bin()))
    if lmp not in cmd:
        raise RuntimeError(f"no venv lmp launcher in the LAMMPS command {cmd}")
    cmd[cmd.index(lmp)] = str(Path(launcher.ROOT_DIR) / "lmp")
    return cmd, dict(os.environ, OMP_NUM_THREADS="1")


#: The wrapper process of one repetition: runs the command, prints its return code and the
#: children's peak RSS (Linux: kB; the largest single process below it, i.e. the largest rank).
#: Standard library only and started with -S: on Linux a child's ru_maxrss also counts the image
#: it was forked from (exec keeps the old image's high-water mark), so the wrapper's own footprint
#: (its VmHWM, reported as the floor, about 11 MB) must stay below the LAMMPS binary's (about
#: 30 MB even for a tiny scene). Its RUSAGE_SELF would not do as the floor: it carries over the
#: high-water mark of the bench process the wrapper was itself forked from.
WRAPPER = """
import json, re, resource, subprocess, sys
cwd, screen, cmd = sys.argv[1], sys.argv[2], sys.argv[3:]
with open(screen, "w") as out:
    rc = subprocess.run(cmd, cwd=cwd, stdout=out, stderr=subprocess.STDOUT).returncode
with open("/proc/self/status") as f:
    hwm = re.search(r"^VmHWM:\\s*(\\d+) kB", f.read(), re.M)
print(json.dumps({"returncode": rc, "maxrss_kb": resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss,
                  "floor_kb": int(hwm.group(1)) if hwm else None}))
"""


def flow_facts(run_dir: Path) -> dict:
    """Largest density variation and lost particles of a run, from its thermo rows: whether the
    variants were timed on comparable flows (not part of the timing)."""
    from ..postproc.analyze import log_metrics
    from ..postproc.logs import read_thermo

    log = run_dir / rundir.FILES["log"]
    if not log.exists():
        return {"max_density_variation": None, "lost_particles": None}
    rho0 = json.loads((run_dir / rundir.FILES["case"]).read_text())["rho0_kg_m3"]
    m = log_metrics(read_thermo(log), rho0)
    return {"max_density_variation": m["max_density_variation"], "lost_particles": m["lost_particles"]}


def _mb(kb: int | None) -> float | None:
    return None if kb is None else kb / 1024.0


def run_repetition(run_dir: Path, np_: int, steps: int) -> dict:
    """Run one prepared folder through the wrapper; its timing, memory and how it ended."""
    run_dir = run_dir.resolve()
    cmd, env = binary_command(np_)
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-S", "-c", WRAPPER, str(run_dir), str(run_dir / rundir.FILES["screen"]),
                           *cmd], env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    try:
        child = json.loads(proc.stdout.strip().splitlines()[-1])
    except (IndexError, json.JSONDecodeError):
        child = {"returncode": proc.returncode, "maxrss_kb": None, "floor_kb": None}
        print(f"bench: the wrapper in {run_dir} failed:\n{proc.stderr}", file=sys.stderr)
    log = run_dir / rundir.FILES["log"]
    rep = {"wall_time_s": wall, "returncode": child["returncode"], "command": " ".join(cmd),
           "peak_rss_mb": _mb(child["maxrss_kb"]), "rss_floor_mb": _mb(child["floor_kb"]),
           **runner.read_ending(run_dir, child["returncode"]),
           **parse_log(log.read_text(errors="replace") if log.exists() else "")}
    if rep["status"] == "ok" and rep["log_steps"] != steps:
        rep.update(status="failed: steps", diagnosis=f"ran {rep['log_steps']} steps, {steps} were asked for")
    if rep["status"] == "ok" and (rep["loop_time_s"] is None or rep["log_atoms"] is None):
        rep.update(status="failed: no loop time", diagnosis="the log has no 'Loop time of' line")
    if rep["peak_rss_mb"] is not None and rep["peak_rss_mb"] <= (rep["rss_floor_mb"] or 0):
        print(f"bench: warning: the peak RSS in {run_dir} is not above the wrapper's own "
              f"({rep['rss_floor_mb']:.1f} MB): it may be the wrapper's, not LAMMPS's", file=sys.stderr)
    rep.update(flow_facts(run_dir))
    if rep["status"] == "ok":
        rep["atom_steps_per_s_per_core"] = rep["log_atoms"] * steps / rep["loop_time_s"] / np_
    (run_dir / "bench_rep.json").write_text(json.dumps(rep, indent=2))
    return rep


# ---------------------------------------------------------------------------------------------
# variants: identical particles, dt and steps
# ---------------------------------------------------------------------------------------------

def variant_overrides(variant: str, user: list[str]) -> list[str]:
    return COMMON + user + VARIANTS[variant]


def shared_dt(case_file: str, user: list[str]) -> float:
    """The plugin's auto dt on this scene, which every variant runs with."""
    return physics.derive(config.load(case_file, variant_overrides(DT_FROM, user)))["dt_s"]


def load_variant(case_file: str, variant: str, user: list[str], dt: float, steps: int) -> tuple[dict, dict]:
    """The validated case of a variant, fixed to dt and steps, and its derived physics."""
    own_limit = physics.derive(config.load(case_file, variant_overrides(variant, user)))["dt_s"]
    end = steps * dt
    # '.16e' always has a decimal point and a signed exponent, so YAML reads it back as the same float
    timing = [f"time.dt_s={dt:.16e}", f"time.end_s={end:.16e}", f"time.output_every_s={end:.16e}"]
    if dt > own_limit * (1 + 1e-9):
        timing.append("time.force_dt=true")
    case = config.load(case_file, variant_overrides(variant, user) + timing)
    case["name"] = f"bench-{variant}"
    derived = physics.derive(case)
    if derived["steps"] != steps or derived["dt_s"] != dt:
        raise RuntimeError(f"variant {variant}: {derived['steps']} steps of {derived['dt_s']} s, "
                           f"expected {steps} of {dt} s")
    return case, derived


def load_3d(steps: int, user: list[str]) -> tuple[dict, dict]:
    """Case 5 for the bench: its own dt, a fixed number of steps, dumps only at both ends."""
    dt = physics.derive(config.load(SCENE_3D, user))["dt_s"]
    end = steps * dt
    case = config.load(SCENE_3D, user + [f"time.end_s={end:.16e}", f"time.output_every_s={end:.16e}"])
    case["name"] = "bench-case5-3d"
    derived = physics.derive(case)
    if derived["steps"] != steps:
        raise RuntimeError(f"3D scene: {derived['steps']} steps, expected {steps}")
    return case, derived


def parallel_efficiency(entries: list[dict]) -> dict | None:
    """Throughput per core at each np over that at np = 1 (1.0: perfect strong scaling)."""
    base = next((e for e in entries if e["np"] == 1 and e["status"] == "ok"), None)
    if base is None:
        return None
    return {str(e["np"]): (e["atom_steps_per_s_per_core"] / base["atom_steps_per_s_per_core"]
                           if e["status"] == "ok" else None) for e in entries}


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def machine_info() -> dict:
    cpu = None
    try:
        cpu = next((ln.split(":", 1)[1].strip() for ln in Path("/proc/cpuinfo").read_text().splitlines()
                    if ln.startswith("model name")), None)
    except OSError:
        pass
    return {"nproc": os.cpu_count(), "cpu_model": cpu, "platform": platform.platform(),
            "python": platform.python_version(), "hostname": platform.node()}


# ---------------------------------------------------------------------------------------------
# summary of a variant at one np
# ---------------------------------------------------------------------------------------------

def summarize(variant: str, case: dict, derived: dict, scene: str, fluid: int, np_: int, steps: int,
              reps: list[dict], reps_asked: int) -> dict:
    """One bench.json entry: median throughput over the ok repetitions, or the failure."""
    ok = [r for r in reps if r["status"] == "ok"]
    failed = [r for r in reps if r["status"] != "ok"]
    style, _, _ = sph_pair(case, derived)
    plugin = case["sph"]["style"] == "wcsph"
    entry = {
        "scene": scene, "style": variant, "sph_style": case["sph"]["style"],
        "kernel": case["sph"]["kernel"] if plugin else "lucy",  # the stock styles have only Lucy
        "lammps_pair_style": style, "np": np_,
        "atoms": None, "fluid_atoms": fluid, "steps": steps, "dt_s": derived["dt_s"],
        "dt_source": derived["dt_source"], "smoothing_length_m": derived["smoothing_length_m"],
        "kernel_support_m": 2.0 * derived["smoothing_length_m"] if plugin else derived["kernel_support_m"],
        "status": "ok" if not failed and len(ok) == reps_asked else (failed[0]["status"] if failed else "incomplete"),
        "diagnosis": failed[0]["diagnosis"] if failed else "",
        "atom_steps_per_s_per_core": None, "fluid_atom_steps_per_s_per_core": None,
        "atom_steps_per_s_per_core_min": None, "atom_steps_per_s_per_core_max": None,
        "loop_time_s": None, "timer": None, "cpu_use_pct": None, "neighbor_list_builds": None,
        "peak_rss_mb": max((r["peak_rss_mb"] for r in reps if r["peak_rss_mb"]), default=None),
        "max_density_variation": max((r["max_density_variation"] for r in reps
                                      if r["max_density_variation"] is not None), default=None),
        "rss_floor_mb": max((r["rss_floor_mb"] for r in reps if r["rss_floor_mb"]), default=None),
        "lammps_memory_mb": max((r["lammps_memory_mb"] for r in reps if r["lammps_memory_mb"]), default=None),
        "repetitions": reps,
    }
    if entry["status"] == "ok":
        speeds = sorted(r["atom_steps_per_s_per_core"] for r in ok)
        median_rep = min(ok, key=lambda r: abs(r["atom_steps_per_s_per_core"] - speeds[(len(speeds) - 1) // 2]))
        med = statistics.median(speeds)
        entry.update(atoms=median_rep["log_atoms"], atom_steps_per_s_per_core=med,
                     fluid_atom_steps_per_s_per_core=med * fluid / median_rep["log_atoms"],
                     atom_steps_per_s_per_core_min=speeds[0], atom_steps_per_s_per_core_max=speeds[-1],
                     loop_time_s=median_rep["loop_time_s"], timer=median_rep["timer"],
                     cpu_use_pct=median_rep["cpu_use_pct"], neighbor_list_builds=median_rep["neighbor_list_builds"],
                     median_rep=median_rep["rep"])
    elif reps and reps[0]["log_atoms"]:
        entry["atoms"] = reps[0]["log_atoms"]
    return entry


def compare_to_stock(entries: list[dict]) -> None:
    """Add speedup_vs_stock and memory_ratio_vs_stock (per stock style, same np) to the plugin
    entries; None where either side failed (an early stop says nothing of speed or peak memory)."""
    def ratio(a: dict, b: dict, key: str) -> float | None:
        return a[key] / b[key] if a["status"] == b["status"] == "ok" and a[key] and b[key] else None

    for e in entries:
        if e["sph_style"] != "wcsph":
            continue
        stock = [s for s in entries if s["sph_style"] != "wcsph" and s["np"] == e["np"]]
        e["speedup_vs_stock"] = {s["style"]: ratio(e, s, "atom_steps_per_s_per_core") for s in stock}
        e["memory_ratio_vs_stock"] = {s["style"]: ratio(e, s, "peak_rss_mb") for s in stock}
        ratios = [r for r in e["memory_ratio_vs_stock"].values() if r is not None]
        e["memory_goal_met"] = bool(ratios) and max(ratios) <= MEMORY_GOAL_RATIO


# ---------------------------------------------------------------------------------------------
# report
# ---------------------------------------------------------------------------------------------

def _pct(e: dict, section: str) -> float | None:
    t = e["timer"] or {}
    return t.get(section, {}).get("total_pct")


def _data_share_note(entries: list[dict]) -> list[str]:
    """A caveat when the peak RSS is mostly code: then the memory ratio barely sees the data."""
    shares = [e["lammps_memory_mb"] / e["peak_rss_mb"] for e in entries if e["lammps_memory_mb"] and e["peak_rss_mb"]]
    if not shares or max(shares) >= 0.5:
        return []
    return [f"LAMMPS's data is at most {max(shares):.0%} of the peak RSS here: the memory ratio mostly compares "
            "code and libraries, and a finer spacing (--set resolution.spacing_m=2.5e-5) weighs the data "
            "more.", ""]


def write_report(path: Path, bench: dict) -> None:
    entries = bench["entries"]
    s = bench["settings"]
    main_rows = [[e["style"], e["lammps_pair_style"], e["np"], e["atoms"], e["fluid_atoms"], e["steps"],
                  e["atom_steps_per_s_per_core"],
                  None if e["atom_steps_per_s_per_core"] is None
                  else f"{e['atom_steps_per_s_per_core_min']:.3g}-{e['atom_steps_per_s_per_core_max']:.3g}",
                  e["fluid_atom_steps_per_s_per_core"], e["loop_time_s"], e["peak_rss_mb"], e["lammps_memory_mb"],
                  e["max_density_variation"], e["status"]] for e in entries]
    timer_rows = [[e["style"], e["np"]] + [_pct(e, sec) for sec in TIMER_SECTIONS]
                  + [(e["timer"] or {}).get("Pair", {}).get("avg_s"), e["neighbor_list_builds"], e["cpu_use_pct"]]
                  for e in entries]
    cmp_rows = []
    for e in entries:
        for stock, sp in (e.get("speedup_vs_stock") or {}).items():
            ratio = e["memory_ratio_vs_stock"][stock]
            cmp_rows.append([e["style"], stock, e["np"], None if sp is None else f"{sp:.3f}",
                             None if ratio is None else f"{ratio:.3f}",
                             None if ratio is None else ("yes" if ratio <= MEMORY_GOAL_RATIO else "no")])
    m = bench["machine"]
    lines = [
        "# Benchmark: sph/wcsph (plugin) against the stock SPH styles", "",
        f"Scene: {bench['scene']} ({s['case_file']}), wall.slip = free, overrides: "
        f"{', '.join(s['overrides']) or 'none'}. {s['steps']} steps of dt = {s['dt_s']:.4g} s "
        f"(the plugin's auto dt, {s['dt_binding']}-limited) for every variant; median of {s['reps']} "
        f"repetition(s), run interleaved. Dumps only at the first and last step; no postprocessing.", "",
        "Kernel support: the plugin's kernels (cubic, Lucy) reach 2h; the stock Lucy kernel reaches "
        f"sph.kernel_support_over_h x h = {s['kernel_support_over_h']} h; h = "
        f"{s['smoothing_length_over_spacing']} dx for all, so all have the same support radius and neighbours.", "",
        "Throughput = atoms x steps / loop time / np (LAMMPS's 'Loop time' line); `atom-steps/s/core` counts "
        "all atoms (fluid and the fixed substrate particles, which are in the neighbour lists), the fluid "
        "column only the droplet's.", "",
        markdown_table(["variant", "LAMMPS pair style", "np", "atoms", "fluid atoms", "steps",
                        "atom-steps/s/core (median)", "range over reps", "fluid atom-steps/s/core",
                        "loop time (s)", "peak RSS/rank (MB)", "LAMMPS mem/rank (MB)", "max density variation",
                        "status"], main_rows), "",
        "## Plugin against stock", "",
        f"Speedup = plugin atom-steps/s/core over the stock style's (> 1: the plugin is faster). Memory ratio = "
        f"peak RSS per rank, plugin over stock; goal <= {MEMORY_GOAL_RATIO:.2f}.", "",
        markdown_table(["plugin", "stock", "np", "speedup", "memory ratio", "memory goal met"], cmp_rows), "",
        "## LAMMPS timer breakdown (median repetition, % of the loop time)", "",
        markdown_table(["variant", "np"] + [f"{sec} %" for sec in TIMER_SECTIONS]
                       + ["Pair avg (s)", "neighbour list builds", "CPU use %"], timer_rows), "",
        "Peak RSS: ru_maxrss of the LAMMPS binary (the largest rank) per repetition, the maximum over the "
        "repetitions; it includes the code and shared libraries (liblammps, MPI), which is most of it. "
        "LAMMPS mem: LAMMPS's own 'Per MPI rank memory allocation' (max rank; its data structures only).", "",
        *_data_share_note(entries),
        f"Machine: {m['nproc']} cores, {m['cpu_model']}; {bench['lammps_version']}; load average "
        f"(1/5/15 min) {'/'.join(f'{x:.2f}' for x in bench['load_average_start'])} at the start, "
        f"{'/'.join(f'{x:.2f}' for x in bench['load_average_end'])} at the end.",
    ]
    s3 = bench.get("scene_3d")
    if s3:
        rows3 = [[e["np"], e["atoms"], e["fluid_atoms"], e["steps"], e["atom_steps_per_s_per_core"],
                  e["loop_time_s"], (s3["parallel_efficiency"] or {}).get(str(e["np"])), e["peak_rss_mb"],
                  e["status"]] for e in s3["entries"]]
        lines += ["", "## 3D: paper case 5 scene, parallel efficiency", "",
                  f"{s3['case_file']} as the workflow runs it (sph/wcsph cubic, no-slip wall, fix balance), "
                  f"{s3['steps']} steps of dt = {s3['dt_s']:.4g} s from the start (impact and spreading). "
                  f"Parallel efficiency = {s3['parallel_efficiency_definition']}.", "",
                  markdown_table(["np", "atoms", "fluid atoms", "steps", "atom-steps/s/core (median)",
                                  "loop time (s)", "parallel efficiency", "peak RSS/rank (MB)", "status"], rows3)]
    failed = [e for e in entries + ((s3 or {}).get("entries") or []) if e["status"] != "ok"]
    if failed:
        lines += ["", "## Failed variants", ""]
        lines += [f"- {e['style']} (np {e['np']}): {e['status']}: {e['diagnosis']}" for e in failed]
    path.write_text("\n".join(lines) + "\n")


# ---------------------------------------------------------------------------------------------

def _positive_int(text: str) -> int:
    if not text.isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a positive integer")
    return int(text)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--np", type=_positive_int, nargs="+", default=[1],
                    help="MPI rank counts, e.g. --np 1 2 (default: 1)")
    ap.add_argument("--reps", type=_positive_int, default=3, help="repetitions per variant (default: 3)")
    ap.add_argument("--steps", type=_positive_int, default=DEFAULT_STEPS,
                    help=f"steps per run (default: {DEFAULT_STEPS})")
    ap.add_argument("--runs-dir", default="runs")
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="FIELD=VALUE",
                    help="override a case field for every variant (repeatable)")
    ap.add_argument("--case", default=str(shipped_case("case1")))
    ap.add_argument("--steps-3d", type=int, default=STEPS_3D,
                    help=f"steps of the 3D case 5 scene at np 1 and 2 (default: {STEPS_3D}; 0: skip it)")
    args = ap.parse_args(argv)
    try:
        dt = shared_dt(args.case, args.overrides)
        cases = {v: load_variant(args.case, v, args.overrides, dt, args.steps) for v in VARIANTS}
        case3d = load_3d(args.steps_3d, []) if args.steps_3d > 0 else None
    except config.CaseError as exc:
        print(f"bench: input error: {exc}", file=sys.stderr)
        return EXIT_INPUT

    out = study_dir(Path(args.runs_dir), "bench")
    load_start = os.getloadavg()
    if load_start[0] > 0.5 * (os.cpu_count() or 1):
        print(f"bench: warning: load average {load_start[0]:.2f} on {os.cpu_count()} cores; "
              "other jobs will slow the runs", file=sys.stderr)
    # every folder is prepared before any run, so the timed phase only runs LAMMPS
    keys = [(v, n) for n in dict.fromkeys(args.np) for v in VARIANTS]
    fluid, folders = {}, {}
    for v, n in keys:
        for k in range(1, args.reps + 1):
            d = out / v / f"np{n}" / f"rep{k}"
            d.mkdir(parents=True)
            fluid[v] = runner.prepare(cases[v][0], args.case, d, plugin_library(cases[v][0]))["scene"]["droplet_particles"]
            folders[v, n, k] = d
    folders3d = {}
    if case3d:
        for n in NP_3D:
            for k in range(1, args.reps + 1):
                d = out / "case5-3d" / f"np{n}" / f"rep{k}"
                d.mkdir(parents=True)
                fluid["case5-3d"] = runner.prepare(case3d[0], str(SCENE_3D), d, plugin_library(case3d[0]))["scene"]["droplet_particles"]
                folders3d[n, k] = d
    shas = {_sha256(d / rundir.FILES["data"]) for d in folders.values()}
    if len(shas) != 1:
        raise RuntimeError(f"the variants' particles differ ({len(shas)} distinct particles.data files)")

    reps = {key: [] for key in keys}
    for k in range(1, args.reps + 1):  # interleaved: every variant's rep k before any rep k + 1
        for v, n in keys:
            if any(r["status"] != "ok" for r in reps[v, n]):
                continue  # a failed variant fails again: skip its remaining repetitions
            rep = run_repetition(folders[v, n, k], n, args.steps)
            rep.update(rep=k, run_dir=str(folders[v, n, k].relative_to(out)))
            reps[v, n].append(rep)
            speed = rep.get("atom_steps_per_s_per_core")
            print(f"rep {k}/{args.reps} {v:14s} np {n}: " + (f"{speed:.4g} atom-steps/s/core, loop "
                  f"{rep['loop_time_s']:.3g} s, peak RSS {rep['peak_rss_mb']:.1f} MB" if speed else
                  f"{rep['status']} ({rep['diagnosis']})"), flush=True)

    reps3d = {n: [] for n in NP_3D} if case3d else {}
    for k in range(1, args.reps + 1):
        for n in reps3d:
            if any(r["status"] != "ok" for r in reps3d[n]):
                continue
            rep = run_repetition(folders3d[n, k], n, args.steps_3d)
            rep.update(rep=k, run_dir=str(folders3d[n, k].relative_to(out)))
            reps3d[n].append(rep)
            speed = rep.get("atom_steps_per_s_per_core")
            print(f"rep {k}/{args.reps} case5-3d       np {n}: " + (f"{speed:.4g} atom-steps/s/core, loop "
                  f"{rep['loop_time_s']:.3g} s, peak RSS {rep['peak_rss_mb']:.1f} MB" if speed else
                  f"{rep['status']} ({rep['diagnosis']})"), flush=True)
    entries3d = [summarize("wcsph-cubic", *case3d, "case5-3d", fluid["case5-3d"], n, args.steps_3d, reps3d[n],
                           args.reps) for n in reps3d]

    scene = Path(args.case).stem + (f" ({', '.join(args.overrides)})" if args.overrides else "")
    entries = [summarize(v, *cases[v], scene, fluid[v], n, args.steps, reps[v, n], args.reps) for v, n in keys]
    compare_to_stock(entries)
    logs = (out / r["run_dir"] / rundir.FILES["log"] for rs in reps.values() for r in rs)
    first_log = next((log for log in logs if log.exists()), None)
    case0, d0 = cases[DT_FROM]
    bench = {
        "created": datetime.now().isoformat(timespec="seconds"),
        "scene": scene,
        "settings": {"case_file": args.case, "overrides": args.overrides, "common_overrides": COMMON,
                     "variants": VARIANTS, "np": args.np, "reps": args.reps, "steps": args.steps,
                     "dt_s": dt, "dt_binding": d0["dt_binding"], "dt_from": DT_FROM,
                     "spacing_m": case0["resolution"]["spacing_m"],
                     "smoothing_length_over_spacing": case0["resolution"]["smoothing_length_over_spacing"],
                     "kernel_support_over_h": case0["sph"]["kernel_support_over_h"],
                     "throughput": "atoms x steps / loop time / np, atoms = all atoms (fluid + substrate)",
                     "peak_rss": "ru_maxrss (RUSAGE_CHILDREN) of a wrapper process per repetition that runs "
                                 "mpirun with the LAMMPS binary; the largest rank, max over repetitions",
                     "memory_goal_ratio": MEMORY_GOAL_RATIO},
        "machine": machine_info(),
        "lammps_version": parse_log(first_log.read_text(errors="replace"))["lammps_version"] if first_log else None,
        "load_average_start": list(load_start),
        "load_average_end": list(os.getloadavg()),
        "particles_sha256": shas.pop(),
        "entries": entries,
        "scene_3d": ({"case_file": str(SCENE_3D), "steps": args.steps_3d, "dt_s": case3d[1]["dt_s"],
                      "np": list(NP_3D), "entries": entries3d,
                      "parallel_efficiency": parallel_efficiency(entries3d),
                      "parallel_efficiency_definition": "atom-steps/s/core at np N over that at np 1"}
                     if case3d else None),
    }
    write_json(out / "bench.json", bench)
    write_report(out / "report.md", bench)
    for e in entries:
        if e["sph_style"] == "wcsph":
            print(f"{e['style']} np {e['np']}: speedup vs stock {e['speedup_vs_stock']}, "
                  f"memory ratio {e['memory_ratio_vs_stock']}")
    print(f"bench folder: {out}")
    if case3d:
        print(f"case5-3d parallel efficiency: {bench['scene_3d']['parallel_efficiency']}")
    failed = [e for e in entries + entries3d if e["status"] != "ok"]
    for e in failed:
        print(f"bench: {e['style']} np {e['np']}: {e['status']} ({e['diagnosis']})", file=sys.stderr)
    return EXIT_RUN if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
