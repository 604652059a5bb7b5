"""Analyze one run folder: metrics.json, snapshot and spread-radius PNGs, VTU series.

Usage: ``python -m sphsplat.postproc.analyze RUN_DIR`` re-analyzes a run, with
the driver's measurements read from ``RUN_DIR/run_info.json`` when present.

Inputs in the run folder: ``case.json`` (required), ``dump.lammpstrj`` and
``log.lammps`` (either may be missing or cut short: what is there is used, and
the metrics that need the missing part are null).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import metrics as m
from .case import Case, load_case
from .dumps import DumpTrajectory, Frame
from .figures import plot_snapshots, plot_spread_radius
from .logs import ThermoLog, read_thermo
from .vtk import VtuSeriesWriter

CASE_FILE = "case.json"
DUMP_FILE = "dump.lammpstrj"
LOG_FILE = "log.lammps"
RUN_INFO_FILE = "run_info.json"
METRICS_FILE = "metrics.json"
SNAPSHOTS_PNG = "snapshots.png"
SPREAD_PNG = "spread_radius.png"
VTK_DIR = "vtk"

#: Time at which the spread radius is compared with the paper.
REFERENCE_TIME_S = 30e-3
#: Relative slack on "within one dump interval", for float round-off of times.
_TIME_SLACK = 1e-9


def nearest_frame(times_s: Sequence[float], t_s: float, tolerance_s: float) -> int | None:
    """Index of the frame nearest ``t_s`` if it lies within ``tolerance_s`` of it, else None."""
    times = np.asarray(times_s, dtype=float)
    if times.size == 0:
        return None
    i = int(np.argmin(np.abs(times - t_s)))
    return i if abs(times[i] - t_s) <= tolerance_s * (1 + _TIME_SLACK) else None


def select_snapshot_frames(
    times_s: Sequence[float], snapshot_ms: Sequence[float], tolerance_s: float
) -> list[int]:
    """Frames for the snapshot panel, in time order, without repeats.

    For each requested time, the nearest frame if the run reached it (within
    ``tolerance_s``, one dump interval); the last frame if none was reached.
    """
    chosen = {nearest_frame(times_s, t * 1e-3, tolerance_s) for t in snapshot_ms} - {None}
    if not chosen and len(times_s):
        chosen = {len(times_s) - 1}
    return sorted(chosen)


@dataclass(frozen=True)
class FrameAnalysis:
    """Per-frame quantities of the fluid (liquid + oxide) particles."""

    time_ms: float
    fluid_pos: np.ndarray  # (n, 3) m
    fluid_types: np.ndarray  # (n,)
    pieces: m.Pieces  # pieces of the fluid; splat = pieces.largest
    spread_radius_m: float  # NaN without fluid
    penetrated: int
    fluid_mass_kg: float  # sum m_i over fluid
    fluid_volume_m3: float  # sum m_i / rho_i over fluid


def analyze_frame(frame: Frame, case: Case) -> FrameAnalysis:
    """Fluid pieces, spread radius, penetration count, fluid mass and volume of one frame."""
    fluid = m.fluid_mask(frame.types, case.fluid_types)
    pos, types, rho = frame.pos[fluid], frame.types[fluid], frame.rho[fluid]
    pieces = m.find_pieces(pos, m.LINK_FACTOR * case.spacing_m)
    mass = np.zeros(len(types))
    for t in case.fluid_types:
        mass[types == t] = case.masses_kg[t]
    return FrameAnalysis(
        time_ms=frame.time_s * 1e3,
        fluid_pos=pos,
        fluid_types=types,
        pieces=pieces,
        spread_radius_m=m.spread_radius(
            pos[pieces.largest], case.droplet_center_m, case.horizontal_axes
        ),
        penetrated=int(
            m.penetrated_mask(pos, case.surface_polyline_m, case.vertical_axis, case.spacing_m).sum()
        ),
        fluid_mass_kg=float(mass.sum()),
        fluid_volume_m3=float(np.sum(mass / rho)),
    )


def final_frame_metrics(a: FrameAnalysis, case: Case, notes: list[str]) -> dict[str, Any]:
    """Metrics of the last frame: fragments, penetrated, oxide front, pores."""
    splat = a.pieces.largest
    out: dict[str, Any] = {
        "fragments": a.pieces.count,
        "penetrated": a.penetrated,
        "oxide_front_fraction": None,
        "pore_area_fraction": None,
    }
    if case.oxide_type is not None:
        out["oxide_front_fraction"] = m.oxide_front_fraction(
            a.fluid_pos[splat], a.fluid_types[splat] == case.oxide_type,
            case.droplet_center_m, case.horizontal_axes, a.spread_radius_m,
        )
    if case.substrate_kind == "rough" and math.isfinite(a.spread_radius_m):
        if case.dimension == 2:
            xc = case.droplet_center_m[0]
            out["pore_area_fraction"] = m.pore_area_fraction(
                case.surface_polyline_m, a.fluid_pos,
                (xc - a.spread_radius_m, xc + a.spread_radius_m),
                case.spacing_m, case.wall_r0_m, case.dimension, case.vertical_axis,
            )
        else:
            notes.append("pore_area_fraction not computed: implemented for 2D only")
    return out


def log_metrics(log: ThermoLog, rho0: float) -> dict[str, Any]:
    """steps, particles, lost_particles, max_density_variation from the thermo rows.

    ``steps`` = last Step; ``particles`` = Atoms of the first row;
    ``lost_particles`` = v_nfluid of the first row - v_nfluid of the last row;
    ``max_density_variation`` = max over rows of
    ``max(v_rhomax / rho0 - 1, 1 - v_rhomin / rho0)``. None without rows.
    """
    if log.n_rows == 0:
        return dict.fromkeys(("steps", "particles", "lost_particles", "max_density_variation"))
    step, atoms, nfluid = log.column("Step"), log.column("Atoms"), log.column("v_nfluid")
    # max|rho/rho0 - 1| over {rhomax, rhomin} equals max(rhomax/rho0 - 1, 1 - rhomin/rho0)
    # whenever rhomin <= rhomax, so the array metric is reused on the extremes.
    extremes = np.concatenate([log.column("v_rhomax"), log.column("v_rhomin")])
    return {
        "steps": int(step[-1]),
        "particles": int(atoms[0]),
        "lost_particles": int(nfluid[0] - nfluid[-1]),
        "max_density_variation": m.density_variation(extremes, rho0),
    }


def _relative_change(first: float, last: float) -> float:
    return (last - first) / first if first else float("nan")


def _json_safe(value: Any) -> Any:
    """Plain JSON types; NaN/inf -> None."""
    if isinstance(value, Mapping):
        return {str(k): _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_json_safe(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    return value


def _stream_dump(
    dump_path: Path, case: Case, vtk_dir: Path, notes: list[str]
) -> tuple[dict[str, Any], list[Frame]]:
    """Single pass over the dump: per-frame series, first/last-frame metrics, VTU series.

    Returns the dump metrics (null where there is no frame, e.g. no dump file)
    and the frames kept for the snapshot panel.
    """
    out: dict[str, Any] = {
        "frames": 0, "last_time_ms": None,
        "spread_radius_mm": [], "fragments_series": [], "penetrated_series": [],
        "spread_radius_final_mm": None, "spread_radius_30ms_mm": None,
        "mass_error": None, "volume_error": None,
        "fragments": None, "penetrated": None, "oxide_front_fraction": None, "pore_area_fraction": None,
    }
    snapshots: list[Frame] = []
    with VtuSeriesWriter(vtk_dir) as vtk:
        if not dump_path.exists():
            notes.append(f"no {dump_path.name}: dump metrics not computed")
            return out, snapshots
        with DumpTrajectory(dump_path, case.dt_s) as traj:
            times = traj.times_s
            keep = set(select_snapshot_frames(times, case.snapshot_ms, case.dump_interval_s))
            first = last = None
            for index, frame in enumerate(traj):
                vtk.add(frame)
                a = analyze_frame(frame, case)
                out["spread_radius_mm"].append([a.time_ms, a.spread_radius_m * 1e3])
                out["fragments_series"].append([a.time_ms, a.pieces.count])
                out["penetrated_series"].append([a.time_ms, a.penetrated])
                if index in keep:
                    snapshots.append(frame)
                first = a if first is None else first
                last = a
    if last is None:
        return out, snapshots
    out["frames"] = len(times)
    out["last_time_ms"] = last.time_ms
    out["spread_radius_final_mm"] = last.spread_radius_m * 1e3
    ref = nearest_frame(times, REFERENCE_TIME_S, case.dump_interval_s)
    if ref is not None:
        out["spread_radius_30ms_mm"] = out["spread_radius_mm"][ref][1]
    out["mass_error"] = _relative_change(first.fluid_mass_kg, last.fluid_mass_kg)
    out["volume_error"] = _relative_change(first.fluid_volume_m3, last.fluid_volume_m3)
    out.update(final_frame_metrics(last, case, notes))
    return out, snapshots


def analyze_run(run_dir: str | Path, run_info: Mapping[str, Any]) -> dict[str, Any]:
    """Analyze ``run_dir``; write metrics.json, snapshots.png, spread_radius.png, vtk/.

    ``run_info`` (the driver's measurements: status, wall_time_s, np, returncode,
    ...) is copied into the metrics; a key that clashes with a measured metric is
    overridden by the measurement and noted in ``notes``. Returns the metrics
    dict as written (NaN written as null).
    """
    run_dir = Path(run_dir)
    case = load_case(run_dir / CASE_FILE)
    notes: list[str] = []
    measured: dict[str, Any] = {
        "case": case.name,
        "dimension": case.dimension,
        "substrate": case.substrate_kind,
        "measured_Ra_um": m.measured_Ra(case.surface_polyline_m) * 1e6
        if case.substrate_kind == "rough" else None,
    }

    log_path = run_dir / LOG_FILE
    log = read_thermo(log_path) if log_path.exists() else ThermoLog(log_path)
    if not log_path.exists():
        notes.append(f"no {LOG_FILE}: log metrics not computed")
    measured.update(log_metrics(log, case.rho0_kg_m3))
    measured["log_errors"] = log.errors

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        dump_metrics, snapshots = _stream_dump(run_dir / DUMP_FILE, case, run_dir / VTK_DIR, notes)
    measured.update(dump_metrics)
    notes.extend(str(w.message) for w in caught)

    plot_snapshots(snapshots, case, run_dir / SNAPSHOTS_PNG)
    plot_spread_radius(measured["spread_radius_mm"], run_dir / SPREAD_PNG, case.paper, title=case.name)

    measured["notes"] = notes
    metrics: dict[str, Any] = dict(run_info)
    for key in sorted(set(metrics) & set(measured)):
        notes.append(f"run_info[{key!r}]={metrics[key]!r} replaced by the measured value")
    metrics.update(measured)
    metrics = _json_safe(metrics)
    (run_dir / METRICS_FILE).write_text(json.dumps(metrics, indent=2) + "\n", encoding="utf-8")
    return metrics


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m sphsplat.postproc.analyze", description=__doc__.split("\n")[0]
    )
    parser.add_argument(
        "run_dir", type=Path, help="run folder holding case.json, dump.lammpstrj, log.lammps"
    )
    args = parser.parse_args(argv)
    info_path = args.run_dir / RUN_INFO_FILE
    run_info: dict[str, Any] = {}
    if info_path.exists():
        try:
            run_info = json.loads(info_path.read_text(encoding="utf-8"))
        except json.JSONDecodeError as exc:
            raise ValueError(f"{info_path}: not valid JSON ({exc})") from exc
        if not isinstance(run_info, dict):
            raise ValueError(f"{info_path}: expected a JSON object, got {type(run_info).__name__}")
    metrics = analyze_run(args.run_dir, run_info)
    print(f"wrote {args.run_dir / METRICS_FILE}: {metrics['frames']} frames, "
          f"spread radius {metrics.get('spread_radius_final_mm')} mm at {metrics.get('last_time_ms')} ms")
    for note in metrics["notes"]:
        print(f"note: {note}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
