"""Command line: ``sphsplat run|render|analyze ...``.

Exit codes: 0 success, 2 bad input (nothing was started), 3 the simulation failed
numerically or LAMMPS stopped with an error (the run folder keeps all output).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from . import config, physics, runner
from .workflow import EXIT_INPUT, EXIT_RUN, run_case


def _add_case_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("case", help="case file, e.g. inputs/case2.yaml")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="FIELD=VALUE",
                   help="override a case field, e.g. --set resolution.spacing_m=2.5e-5 (repeatable)")
    p.add_argument("--name", help="run under this case name (default: the case's name, with overrides noted)")
    p.add_argument("--runs-dir", default="runs", help="root folder of run folders (default: runs)")


def _load(args) -> dict:
    """Load and fully check a case (including the time-step limits) before any folder is made."""
    case = config.load(args.case, args.overrides)
    if args.name:
        case["name"] = args.name
    physics.derive(case)
    return case


def _summary(run_dir: Path, m: dict) -> str:
    keys = ["status", "particles", "steps", "dt_s", "wall_time_s", "np", "max_density_variation",
            "lost_particles", "spread_radius_30ms_mm", "oxide_front_fraction", "measured_Ra_um",
            "pore_area_fraction", "fragments"]
    lines = [f"run folder: {run_dir}"]
    for k in keys:
        if k in m and m[k] is not None:
            v = m[k]
            lines.append(f"  {k}: {v:.4g}" if isinstance(v, float) else f"  {k}: {v}")
    if m.get("diagnosis"):
        lines.append(f"  diagnosis: {m['diagnosis']}")
    return "\n".join(lines)


#: ``sphsplat study-<name> ...`` runs ``python -m sphsplat.studies.<module> ...``
STUDIES = {"study-error": "error", "study-stability": "stability", "study-length": "length",
           "study-solidification": "solidification", "bench": "bench"}


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] in STUDIES:
        import importlib
        return importlib.import_module(f".studies.{STUDIES[argv[0]]}", __package__).main(argv[1:])
    ap = argparse.ArgumentParser(prog="sphsplat", description=__doc__.splitlines()[0],
                                 epilog="Studies: " + ", ".join(f"sphsplat {k} [--help]" for k in STUDIES))
    sub = ap.add_subparsers(dest="cmd", required=True)
    p_run = sub.add_parser("run", help="render a case into a new run folder, run it with MPI, postprocess")
    _add_case_args(p_run)
    p_run.add_argument("--np", type=int, default=os.cpu_count() or 1, help="MPI ranks (default: all cores)")
    p_run.add_argument("--no-post", action="store_true", help="skip postprocessing")
    p_ren = sub.add_parser("render", help="render a case into a new run folder without running it")
    _add_case_args(p_ren)
    p_an = sub.add_parser("analyze", help="(re)compute metrics and figures of a run folder")
    p_an.add_argument("run_dir")
    args = ap.parse_args(argv)

    try:
        if args.cmd == "analyze":
            from .postproc.analyze import analyze_run
            run_dir = Path(args.run_dir)
            info_file = run_dir / "run_info.json"
            info = json.loads(info_file.read_text()) if info_file.exists() else {}
            m = analyze_run(run_dir, info)
            print(_summary(run_dir, m))
            return 0 if m.get("status", "ok") == "ok" else EXIT_RUN
        case = _load(args)
        if args.cmd == "render":
            run_dir = runner.new_run_dir(Path(args.runs_dir), case["name"])
            runner.prepare(case, args.case, run_dir)
            print(f"rendered: {run_dir / runner.FILES['deck']}")
            return 0
        if args.np < 1:
            raise config.CaseError(f"option --np = {args.np}: expected a positive number of MPI ranks")
        run_dir, m = run_case(case, args.case, Path(args.runs_dir), args.np, post=not args.no_post)
    except config.CaseError as exc:
        print(f"sphsplat: input error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    print(_summary(run_dir, m))
    if m.get("status") != "ok":
        print(f"sphsplat: the run failed ({m.get('status')}); its output is kept in {run_dir}", file=sys.stderr)
        return EXIT_RUN
    return 0


if __name__ == "__main__":
    sys.exit(main())
