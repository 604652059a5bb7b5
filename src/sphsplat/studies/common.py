"""Shared machinery of studies: a study folder, running variants, a table in markdown."""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

from .. import config, physics, rundir
from ..resources import shipped_case
from ..workflow import run_case


def study_args(description: str, default_case: str, argv: list[str] | None) -> argparse.Namespace:
    """The options every study takes: --np, --runs-dir, --set FIELD=VALUE (repeatable), --case."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--np", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--runs-dir", default="runs")
    ap.add_argument("--set", dest="overrides", action="append", default=[])
    ap.add_argument("--case", default=str(shipped_case(default_case.removesuffix(".yaml"))))
    return ap.parse_args(argv)


def study_dir(runs_root: Path, name: str) -> Path:
    d = rundir.new_run_dir(runs_root, name)
    rundir.point_latest(d)
    return d


def run_variant(case_file: str, overrides: list[str], name: str, runs_root: Path, np_: int) -> tuple[Path, dict]:
    """One variant of a case, run in its own run folder under runs_root/<name>."""
    case = config.load(case_file, overrides)
    case["name"] = name
    physics.derive(case)
    return run_case(case, case_file, runs_root, np_)


def markdown_table(header: list[str], rows: list[list]) -> str:
    def fmt(v):
        if v is None:
            return "n/a"
        if isinstance(v, float):
            return f"{v:.3g}"
        return str(v)

    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(fmt(v) for v in r) + " |" for r in rows]
    return "\n".join(lines)


def write_json(path: Path, data) -> None:
    path.write_text(json.dumps(data, indent=2))
