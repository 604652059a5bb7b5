"""Thermo parsing of complete, interrupted and messy LAMMPS logs."""

import numpy as np
import pytest

from sphsplat.postproc.logs import read_thermo

HEADER = "   Step          Time          Atoms        v_nfluid       v_rhomax       v_rhomin        KinEng    \n"

LOG = (
    "LAMMPS (22 Jul 2025 - Update 4)\n"
    "thermo_style custom step time atoms v_nfluid v_rhomax v_rhomin ke\n"
    "Per MPI rank memory allocation (min/avg/max) = 5.2 | 5.2 | 5.2 Mbytes\n"
    + HEADER
    + "         0   0                   3000           2000           6980           6980           0.05\n"
    "        50   0.0005              3000           2000         6990.5         6975.2          0.049\n"
    "Loop time of 0.41 on 2 procs for 50 steps with 3000 atoms\n"
    "\n"
    "Performance: 1.05 ns/day\n"
    "run 100\n"
    + HEADER
    + "        50   0.0005              3000           2000         6990.5         6975.2          0.049\n"
    "WARNING: Too many neighbors (src/npair.cpp:123)\n"
    "       100   0.001               2999           1999           7100           6950          0.048\n"
    "       150   0.0015              2998           1998            nan           6900          0.047\n"
    "ERROR: Lost atoms: original 3000 current 2990 (src/thermo.cpp:487)\n"
    "Last command: run 100\n"
)


@pytest.fixture
def log_path(tmp_path):
    path = tmp_path / "log.lammps"
    path.write_text(LOG)
    return path


def test_blocks_rows_and_errors(log_path):
    log = read_thermo(log_path)
    assert len(log.runs) == 2  # the second run died before "Loop time of": kept anyway
    assert log.n_rows == 5
    np.testing.assert_array_equal(log.column("Step"), [0, 50, 50, 100, 150])
    np.testing.assert_array_equal(log.column("Atoms"), [3000, 3000, 3000, 2999, 2998])
    assert np.isnan(log.column("v_rhomax")[-1])  # "nan" is a value, not a non-data line
    assert log.errors == ["ERROR: Lost atoms: original 3000 current 2990 (src/thermo.cpp:487)"]


def test_cut_last_line_and_empty_log(tmp_path):
    path = tmp_path / "log.lammps"
    cut = LOG.index("       150")
    path.write_text(LOG[: cut + 40])  # last row cut mid-write, no newline
    log = read_thermo(path)
    np.testing.assert_array_equal(log.column("Step"), [0, 50, 50, 100])
    path.write_text("LAMMPS (22 Jul 2025)\nERROR: Unknown command: foo\n")
    log = read_thermo(path)
    assert log.runs == [] and log.n_rows == 0 and log.column("Step").size == 0
    assert log.errors == ["ERROR: Unknown command: foo"]


def test_missing_column_is_named(log_path):
    with pytest.raises(ValueError, match=r"log.lammps: thermo output has no column 'v_rhoavg'"):
        read_thermo(log_path).column("v_rhoavg")
