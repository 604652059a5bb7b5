"""Short real LAMMPS runs through the whole workflow (render, mpirun lmp, postprocess)."""

import json
import subprocess
import sys

import pytest

from sphsplat import cli

pytestmark = pytest.mark.lammps

COARSE = ["resolution.spacing_m=1.0e-4", "time.end_s=0.005", "time.output_every_s=5.0e-4",
          "domain.half_width_m=4.0e-3"]


def sets(items):
    return [a for kv in items for a in ("--set", kv)]


def run_cli(tmp_path, case_path, extra, np_=1):
    return cli.main(["run", str(case_path("case1")), "--np", str(np_), "--runs-dir", str(tmp_path)] + sets(extra))


def latest(tmp_path, name="case1"):
    d = tmp_path / name / "latest"
    return d, json.loads((d / "metrics.json").read_text())


def test_case1_coarse_is_stable_and_conserves_mass(tmp_path, case_path):
    assert run_cli(tmp_path, case_path, COARSE) == 0
    d, m = latest(tmp_path)
    assert m["status"] == "ok" and m["lost_particles"] == 0 and m["penetrated"] == 0
    # particle masses are constant and none may leave: the fluid mass is conserved exactly
    assert m["mass_error"] == 0.0
    # the stability band: density within 3% of rho0 at every thermo sample
    assert m["max_density_variation"] < 0.03
    # the volume sum(m/rho) follows the density: it can drift at most by the density band
    assert abs(m["volume_error"]) < 0.03
    # the droplet has started to spread within 5 ms (radius grows past R = 1 mm)
    assert m["spread_radius_mm"][-1][1] > 1.2
    for f in ("deck.lmp", "case.json", "log.lammps", "dump.lammpstrj", "snapshots.png", "spread_radius.png",
              "vtk/series.pvd"):
        assert (d / f).exists(), f
    assert m["dt_binding"] in m["dt_limits_s"] and m["numbers"]["Re_paper"]["value"] == pytest.approx(10)


def test_forced_large_dt_is_caught_and_output_kept(tmp_path, case_path):
    rc = run_cli(tmp_path, case_path, COARSE + ["time.dt_s=4.0e-5", "time.force_dt=true"])
    assert rc == cli.EXIT_RUN
    d, m = latest(tmp_path)
    assert m["status"].startswith("failed: ") and m["status"] != "failed: lammps error"
    assert "step" in m["diagnosis"]
    for f in ("log.lammps", "dump.lammpstrj", "final.lammpstrj", "metrics.json"):
        assert (d / f).exists(), f


def test_refused_dt_starts_nothing(tmp_path, case_path, capsys):
    rc = run_cli(tmp_path, case_path, COARSE + ["time.dt_s=4.0e-5"])
    assert rc == cli.EXIT_INPUT
    assert "time.dt_s" in capsys.readouterr().err
    assert not (tmp_path / "case1").exists()


def test_stock_baseline_runs(tmp_path, case_path):
    """The LAMMPS SPH package's own styles stay selectable as a baseline (no plugin loaded)."""
    rc = cli.main(["run", str(case_path("case1")), "--np", "1", "--runs-dir", str(tmp_path), "--name", "stock"]
                  + sets(COARSE + ["sph.style=stock", "wall.slip=free", "time.end_s=0.001"]))
    d, m = latest(tmp_path, "stock")
    assert "sph/taitwater/morris" in (d / "deck.lmp").read_text()
    assert "plugin" not in (d / "deck.lmp").read_text().split("# ---- interactions")[1].split("neighbor")[0]
    assert rc == 0 and m["status"] == "ok" and m["lost_particles"] == 0
