"""One case from a checked case dict to a postprocessed run folder: the steps the command
line and the studies share (render, run under MPI, postprocess).  Nothing here parses
arguments; the command line (:mod:`sphsplat.cli`) sits on top and nothing imports it.

Exit codes of the command line and the studies: 0 success, 2 bad input (nothing was
started), 3 the simulation failed numerically or LAMMPS stopped with an error, 128 + N the
run was stopped by signal N (130: Ctrl-C, 143: SIGTERM; its output is kept).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from . import plugin, rundir, runner

EXIT_INPUT, EXIT_RUN = 2, 3
#: a run stopped by signal N (SIGINT: Ctrl-C, SIGTERM) exits with 128 + N
EXIT_SIGNAL_BASE = 128


def plugin_library(case: dict) -> Path | None:
    """The built plugin when the case's pair style needs it (built here if out of date)."""
    return plugin.build() if case["sph"]["style"] == "wcsph" else None


def run_case(
    case: dict, case_file: str, runs_dir: Path, np_: int, post: bool = True, progress: bool = True
) -> tuple[Path, dict]:
    """Render, run and postprocess one case; returns (run folder, metrics).

    Everything is computed and checked before the run folder is made; ``last`` points at the
    new folder from the start, ``latest`` only once the run (and its analysis) ended ok."""
    p = runner.plan(case, case_file, plugin_library(case))
    run_dir = rundir.new_run_dir(runs_dir, case["name"])
    rundir.point_last(run_dir)
    try:
        resolved = runner.write(p, run_dir)
    except BaseException as exc:
        rundir.write_status(run_dir, f"failed: not started ({type(exc).__name__})")
        raise
    info = runner.run_lammps(run_dir, np_, runner.run_facts(resolved), progress=progress)
    metrics = dict(info)
    if post and info["status"] != rundir.INTERRUPTED:
        metrics = analyze(run_dir, info, np_)
    if info["status"] == rundir.OK and metrics.get("status") == rundir.OK:
        rundir.point_latest(run_dir)
    return run_dir, metrics


def analyze(run_dir: Path, info: dict, np_: int) -> dict:
    """Postprocess a run folder: in this process, or with several ranks under the venv's mpirun
    (frames split across them, the same metrics; sphsplat.postproc.parallel)."""
    if np_ > 1:
        cmd = [
            str(runner.venv_bin() / "mpirun"),
            "-np",
            str(np_),
            sys.executable,
            "-m",
            "sphsplat.postproc.analyze",
            str(run_dir),
            "--out",
            str(run_dir),
        ]
        proc = subprocess.run(
            cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=dict(os.environ, OMP_NUM_THREADS="1")
        )
        metrics_file = run_dir / rundir.FILES["metrics"]
        if proc.returncode == 0 and metrics_file.exists():
            return json.loads(metrics_file.read_text())
        print(
            f"sphsplat: parallel postprocessing failed ({' '.join(cmd)}):\n{proc.stdout[-2000:]}\n"
            "sphsplat: postprocessing again on one rank",
            file=sys.stderr,
        )
    from .postproc.analyze import analyze_run

    return analyze_run(run_dir, info)
