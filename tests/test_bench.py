"""The benchmark study (``python -m sphsplat.studies.bench``): schema and consistency of bench.json
on a tiny, coarse run. No timing assertions: speed is shown by the benchmark, never by a test."""

import json

import pytest

from sphsplat.cli import EXIT_RUN
from sphsplat.studies import bench

COARSE = ["resolution.spacing_m=1.0e-4", "domain.half_width_m=4.0e-3"]
ENTRY_KEYS = {"scene", "style", "np", "atoms", "fluid_atoms", "steps", "dt_s", "atom_steps_per_s_per_core",
              "fluid_atom_steps_per_s_per_core", "peak_rss_mb", "lammps_memory_mb", "timer", "repetitions",
              "status", "lammps_pair_style", "max_density_variation"}

LOG = """LAMMPS (22 Jul 2025 - Update 4)
Per MPI rank memory allocation (min/avg/max) = 5.43 | 5.491 | 5.52 Mbytes
Loop time of 1.49308 on 2 procs for 1908 steps with 2683 atoms

99.2% CPU use with 2 MPI tasks x 1 OpenMP threads

MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg| %total
---------------------------------------------------------------
Pair    | 1.3316     | 1.3316     | 1.3316     |   0.0 | 89.19
Neigh   | 0.043983   | 0.043983   | 0.043983   |   0.0 |  2.95
Comm    | 0.00087846 | 0.00087846 | 0.00087846 |   0.0 |  0.06
Output  | 0.017898   | 0.017898   | 0.017898   |   0.0 |  1.20
Modify  | 0.083166   | 0.083166   | 0.083166   |   0.0 |  5.57
Other   |            | 0.01551    |            |       |  1.04

Nlocal:           2683 ave        2683 max        2683 min
Neighbor list builds = 42
"""


def sets(items):
    return [a for kv in items for a in ("--set", kv)]


def test_parse_log_reads_loop_timer_and_memory():
    p = bench.parse_log(LOG)
    assert (p["loop_time_s"], p["log_np"], p["log_steps"], p["log_atoms"]) == (1.49308, 2, 1908, 2683)
    assert p["lammps_memory_mb"] == 5.52 and p["cpu_use_pct"] == 99.2 and p["neighbor_list_builds"] == 42
    assert p["lammps_version"] == "LAMMPS (22 Jul 2025 - Update 4)"
    assert list(p["timer"]) == list(bench.TIMER_SECTIONS)
    assert p["timer"]["Pair"] == {"min_s": 1.3316, "avg_s": 1.3316, "max_s": 1.3316, "varavg_pct": 0.0,
                                  "total_pct": 89.19}
    assert p["timer"]["Other"] == {"min_s": None, "avg_s": 0.01551, "max_s": None, "varavg_pct": None,
                                   "total_pct": 1.04}


def test_parse_log_of_a_run_that_never_looped():
    p = bench.parse_log("LAMMPS (22 Jul 2025 - Update 4)\nERROR: something\n")
    assert p["loop_time_s"] is None and p["log_steps"] is None and p["timer"] == {}


@pytest.mark.lammps
def test_bench_json_schema_and_consistency(tmp_path, monkeypatch):
    steps = 200
    monkeypatch.chdir(tmp_path)  # a relative --runs-dir, as `make bench` gives
    assert bench.main(["--steps", str(steps), "--reps", "1", "--np", "1", "--runs-dir", "runs", "--steps-3d", "20"]
                      + sets(COARSE)) == 0
    out = tmp_path / "runs" / "bench" / "latest"
    data = json.loads((out / "bench.json").read_text())
    assert (out / "report.md").exists()
    assert data["machine"]["nproc"] >= 1 and data["lammps_version"].startswith("LAMMPS")
    entries = data["entries"]
    assert [e["style"] for e in entries] == list(bench.VARIANTS)
    for e in entries:
        assert ENTRY_KEYS <= set(e), ENTRY_KEYS - set(e)
        assert e["status"] == "ok" and e["np"] == 1 and e["steps"] == steps
        assert 0 < e["fluid_atoms"] < e["atoms"]
        assert e["atom_steps_per_s_per_core"] > 0 and e["peak_rss_mb"] > 0 and e["lammps_memory_mb"] > 0
        # the peak RSS is the LAMMPS binary's, above the wrapper's own footprint
        assert e["peak_rss_mb"] > e["rss_floor_mb"] > 0
        (rep,) = e["repetitions"]
        assert rep["log_steps"] == steps and rep["log_atoms"] == e["atoms"] and rep["loop_time_s"] > 0
        # throughput = atoms x steps / loop time / np, with all atoms
        assert e["atom_steps_per_s_per_core"] == pytest.approx(e["atoms"] * steps / rep["loop_time_s"] / e["np"])
        assert e["fluid_atom_steps_per_s_per_core"] == pytest.approx(
            e["atom_steps_per_s_per_core"] * e["fluid_atoms"] / e["atoms"])
        assert set(bench.TIMER_SECTIONS) <= set(e["timer"])
        assert all(e["timer"][s]["avg_s"] >= 0 for s in bench.TIMER_SECTIONS)
        assert sum(e["timer"][s]["total_pct"] for s in bench.TIMER_SECTIONS) == pytest.approx(100, abs=1)
        assert (out / rep["run_dir"] / "log.lammps").exists() and (out / rep["run_dir"] / "lammps.out").exists()
    assert not (tmp_path / "lammps.out").exists()  # every file of a run stays in its folder
    # same particles, time step and steps for every variant; the stock support is the plugin's 2h
    assert len({(e["atoms"], e["fluid_atoms"], e["dt_s"], e["steps"], e["kernel_support_m"]) for e in entries}) == 1
    assert {e["lammps_pair_style"] for e in entries} == {"sph/wcsph/opt", "sph/taitwater/morris", "sph/taitwater"}
    for e in entries:
        if e["sph_style"] == "wcsph":
            assert set(e["speedup_vs_stock"]) == set(e["memory_ratio_vs_stock"]) == {"stock-lucy", "stock-av-lucy"}
            assert all(v > 0 for v in e["speedup_vs_stock"].values())
            assert all(v > 0 for v in e["memory_ratio_vs_stock"].values())
            assert isinstance(e["memory_goal_met"], bool)
    # the 3D case 5 scene at np 1 and 2, with the parallel efficiency per np
    s3 = data["scene_3d"]
    assert s3["steps"] == 20 and [e["np"] for e in s3["entries"]] == [1, 2]
    for e in s3["entries"]:
        assert e["status"] == "ok" and e["steps"] == 20 and e["atom_steps_per_s_per_core"] > 0
        assert 4000 < e["fluid_atoms"] < e["atoms"]
    eff = s3["parallel_efficiency"]
    assert eff["1"] == 1.0 and eff["2"] == pytest.approx(
        s3["entries"][1]["atom_steps_per_s_per_core"] / s3["entries"][0]["atom_steps_per_s_per_core"])


@pytest.mark.lammps
def test_a_watchdog_stop_is_recorded_as_a_failure_not_a_speed(tmp_path):
    rc = bench.main(["--steps", "200", "--reps", "2", "--runs-dir", str(tmp_path), "--steps-3d", "0"]
                    + sets(COARSE + ["limits.max_density_variation=0.001"]))
    assert rc == EXIT_RUN
    data = json.loads((tmp_path / "bench" / "latest" / "bench.json").read_text())
    for e in data["entries"]:
        assert e["status"] == "failed: density" and "step" in e["diagnosis"]
        assert e["atom_steps_per_s_per_core"] is None and e["timer"] is None
        assert len(e["repetitions"]) == 1  # the remaining repetition is skipped
        if e["sph_style"] == "wcsph":
            assert all(v is None for v in e["speedup_vs_stock"].values())
