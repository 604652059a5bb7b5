"""Dump reading through MDAnalysis: values, ids, times, truncation, atom-count changes."""

import warnings

import numpy as np
import pytest
from MDAnalysis.coordinates.LAMMPS import DumpReader

from sphsplat.postproc.dumps import DumpTrajectory, Frame, count_frames, iter_frames, scan_dump, write_dump

# Two frames as LAMMPS writes them (dump custom, ff ff pp box with negative lower
# bounds, atoms not in id order), SI values of the size met in a real case.
LAMMPS_TEXT = """\
ITEM: TIMESTEP
0
ITEM: NUMBER OF ATOMS
3
ITEM: BOX BOUNDS ff ff pp
-3.0000000000000001e-03 3.0000000000000001e-03
-5.0000000000000001e-04 4.0000000000000001e-03
-2.5000000000000001e-05 2.5000000000000001e-05
ITEM: ATOMS id type x y z vx vy vz rho
3 3 -2.5e-03 -2.5e-05 0 0 0 0 6980
1 1 1.2345678901234e-04 1.06e-03 0 0 -0.22 0 6980.5
2 2 -7.5e-05 1.0e-03 0 1.5e-02 -0.21 0 6979.25
ITEM: TIMESTEP
50
ITEM: NUMBER OF ATOMS
3
ITEM: BOX BOUNDS ff ff pp
-3.0000000000000001e-03 3.0000000000000001e-03
-5.0000000000000001e-04 4.0000000000000001e-03
-2.5000000000000001e-05 2.5000000000000001e-05
ITEM: ATOMS id type x y z vx vy vz rho
2 2 -7.4e-05 0.9e-03 0 1.6e-02 -0.20 0 6981
3 3 -2.5e-03 -2.5e-05 0 0 0 0 6980
1 1 1.2e-04 0.95e-03 0 0 -0.21 0 6982
"""


def with_time_items(text: str, times: list[str]) -> str:
    """Insert ``ITEM: TIME`` before each ``ITEM: TIMESTEP`` (as dump_modify time yes does)."""
    parts = text.split("ITEM: TIMESTEP\n")[1:]
    return "".join(f"ITEM: TIME\n{t}\nITEM: TIMESTEP\n{p}" for t, p in zip(times, parts))


@pytest.fixture
def dump(tmp_path):
    path = tmp_path / "dump.lammpstrj"
    path.write_text(LAMMPS_TEXT)
    return path


def test_values_exact_sorted_by_id_unshifted(dump):
    with DumpTrajectory(dump, dt_s=1e-5) as traj:
        assert traj.n_frames == 2 and traj.steps == [0, 50]
        first, second = traj.frames()
    assert first.ids.tolist() == [1, 2, 3]
    assert first.types.tolist() == [1, 2, 3]
    assert first.pos.dtype == np.float64
    # Exact equality: values must be the dumped decimals parsed as float64,
    # with no float32 round-off, box shift or unit scaling.
    np.testing.assert_array_equal(first.pos[0], [1.2345678901234e-04, 1.06e-03, 0.0])
    np.testing.assert_array_equal(first.pos[2], [-2.5e-03, -2.5e-05, 0.0])
    np.testing.assert_array_equal(first.vel[1], [1.5e-02, -0.21, 0.0])
    np.testing.assert_array_equal(first.rho, [6980.5, 6979.25, 6980.0])
    np.testing.assert_array_equal(second.pos[:, 1], [0.95e-03, 0.9e-03, -2.5e-05])
    assert first.time_s == 0.0 and second.time_s == pytest.approx(50 * 1e-5, rel=1e-15)


def test_mdanalysis_reader_shifts_but_does_not_rescale(dump):
    """Why dumps.py reads x y z as additional columns: ts.positions = float32(x - xlo)."""
    reader = DumpReader(str(dump), dt=1.0)
    ts = reader[0]
    lo = np.array([-3.0000000000000001e-03, -5.0000000000000001e-04, -2.5000000000000001e-05])
    expected = np.array([[1.2345678901234e-04, 1.06e-03, 0.0], [-7.5e-05, 1.0e-03, 0.0], [-2.5e-03, -2.5e-05, 0.0]])
    assert ts.positions.dtype == np.float32
    # float32 keeps ~7 significant digits: 1e-9 m absolute is 1e-6 of the 6 mm box.
    np.testing.assert_allclose(ts.positions, expected - lo, rtol=0, atol=1e-9)
    reader.close()


def test_time_item_is_read(tmp_path):
    path = tmp_path / "timed.lammpstrj"
    # Times that are not step * dt (as after a fix dt/reset) prove ITEM: TIME is used.
    path.write_text(with_time_items(LAMMPS_TEXT, ["0", "0.00042"]))
    with pytest.raises(ValueError):  # the stock reader cannot parse this header
        DumpReader(str(path), dt=1.0)[1]
    frames = list(iter_frames(path))  # no dt needed: every frame is timed
    assert [f.time_s for f in frames] == [0.0, 0.00042]
    assert [f.step for f in frames] == [0, 50]
    np.testing.assert_array_equal(frames[1].rho, [6982.0, 6981.0, 6980.0])


def test_units_item_in_first_frame_only(tmp_path):
    path = tmp_path / "units.lammpstrj"
    path.write_text("ITEM: UNITS\nsi\n" + with_time_items(LAMMPS_TEXT, ["0", "5e-4"]))
    assert [f.step for f in iter_frames(path)] == [0, 50]
    path.write_text("ITEM: UNITS\nreal\n" + LAMMPS_TEXT)
    with pytest.raises(ValueError, match="units are 'real'"):
        DumpTrajectory(path, dt_s=1.0)


def test_subset_of_frames_in_given_order(dump):
    assert count_frames(dump) == 2
    assert [f.step for f in iter_frames(dump, 1e-5, indices=[1, 0, 1])] == [50, 0, 50]
    headers = scan_dump(dump)  # as rank 0 would scan once and broadcast
    with DumpTrajectory(dump, 1e-5, headers=headers[1:]) as traj:
        assert traj.n_frames == 1 and traj.read(0).step == 50
    with DumpTrajectory(dump, 1e-5) as traj:
        assert traj.read(-1).step == 50
        with pytest.raises(IndexError, match="out of range"):
            traj.read(2)


def test_truncated_last_frame_is_dropped(tmp_path):
    path = tmp_path / "cut.lammpstrj"
    lines = LAMMPS_TEXT.splitlines(keepends=True)
    for cut in (len(lines) - 2, len(lines) - 1):  # inside the atom lines / mid last line
        text = "".join(lines[:cut]) + lines[cut][:5]
        path.write_text(text)
        with pytest.warns(UserWarning, match="incomplete last frame"):
            frames = list(iter_frames(path, 1e-5))
        assert [f.step for f in frames] == [0]
    path.write_text(LAMMPS_TEXT[:40])  # not even one complete frame
    with pytest.warns(UserWarning):
        assert list(iter_frames(path, 1e-5)) == []


def test_atom_count_may_change_between_frames(tmp_path):
    """Atoms lost through the box (thermo_modify lost ignore) leave later frames shorter."""
    rng = np.random.default_rng(1)

    def frame(step, ids):
        n = len(ids)
        return Frame(
            step,
            step * 1e-5,
            np.asarray(ids),
            np.ones(n, int),
            rng.random((n, 3)),
            rng.random((n, 3)),
            6980 + rng.random(n),
        )

    frames = [frame(0, [1, 2, 3, 4]), frame(50, [1, 3, 4]), frame(100, [4, 1]), frame(150, [1, 2, 3, 4, 5])]
    path = tmp_path / "lost.lammpstrj"
    write_dump(path, frames, box=[[0, 1], [0, 1], [0, 1]])
    with DumpTrajectory(path, 1e-5) as traj:
        for got, want in zip(traj, frames):
            assert got.ids.tolist() == sorted(want.ids.tolist())
            order = np.argsort(want.ids)
            np.testing.assert_array_equal(got.pos, want.pos[order])
        assert traj.read(1).n_atoms == 3  # random access after the sequential pass
    with DumpTrajectory(path, 1e-5, headers=scan_dump(path)[2:]) as traj:  # a subset, from frame 2
        assert [f.ids.tolist() for f in traj] == [[1, 4], [1, 2, 3, 4, 5]]


def test_write_dump_round_trip_is_exact(tmp_path):
    rng = np.random.default_rng(2)
    n = 50
    ids = rng.permutation(n) + 1
    frames = [
        Frame(
            step,
            t,
            ids,
            rng.integers(1, 4, n),
            rng.normal(size=(n, 3)) * 1e-3,
            rng.normal(size=(n, 3)),
            6980 * (1 + 0.01 * rng.normal(size=n)),
        )
        for step, t in [(0, 0.0), (7, 7.3e-5)]
    ]
    for with_time in (False, True):
        path = tmp_path / f"rt{with_time}.lammpstrj"
        write_dump(path, frames, box=[[-1, 1], [-1, 1], [-1, 1]], with_time=with_time)
        # dt_s chosen so that step * dt_s differs from the frame times: the
        # time must come from ITEM: TIME when it is there.
        back = list(iter_frames(path, dt_s=1e-5))
        for got, want in zip(back, frames):
            order = np.argsort(want.ids)
            np.testing.assert_array_equal(got.ids, want.ids[order])
            np.testing.assert_array_equal(got.types, want.types[order])
            np.testing.assert_array_equal(got.pos, want.pos[order])
            np.testing.assert_array_equal(got.vel, want.vel[order])
            np.testing.assert_array_equal(got.rho, want.rho[order])
            assert got.time_s == (want.time_s if with_time else want.step * 1e-5)


def test_bad_input_errors_name_the_problem(dump, tmp_path):
    with pytest.raises(ValueError, match="need dt_s"):
        DumpTrajectory(dump)
    path = tmp_path / "norho.lammpstrj"
    path.write_text(LAMMPS_TEXT.replace(" rho\n", "\n"))
    with pytest.raises(ValueError, match=r"norho.lammpstrj.*lacks column\(s\) \['rho'\]"):
        DumpTrajectory(path, 1e-5)
    path.write_text("hello\n" + LAMMPS_TEXT)
    with pytest.raises(ValueError, match="expected 'ITEM: TIMESTEP'"):
        DumpTrajectory(path, 1e-5)
    path.write_text(LAMMPS_TEXT.replace("ITEM: NUMBER OF ATOMS\n3", "ITEM: NUMBER OF ATOMS\nthree"))
    with pytest.raises(ValueError, match="bad ITEM: NUMBER OF ATOMS value 'three'"):
        DumpTrajectory(path, 1e-5)


def test_no_warnings_on_clean_dump(dump):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert len(list(iter_frames(dump, 1e-5))) == 2


# -- thermal columns (T, fl) and droplets inserted later ------------------------

THERMAL_TEXT = """\
ITEM: TIMESTEP
0
ITEM: NUMBER OF ATOMS
2
ITEM: BOX BOUNDS ff ff pp
-3.0e-03 3.0e-03
-5.0e-04 4.0e-03
-2.5e-05 2.5e-05
ITEM: ATOMS id type x y z vx vy vz rho T fl
2 2 -2.5e-03 -2.5e-05 0 0 0 0 6980 300 0
1 1 1.0e-04 2.5e-05 0 0 -0.22 0 6980.5 1400.25 1
ITEM: TIMESTEP
50
ITEM: NUMBER OF ATOMS
4
ITEM: BOX BOUNDS ff ff pp
-3.0e-03 3.0e-03
-5.0e-04 4.0e-03
-2.5e-05 2.5e-05
ITEM: ATOMS id type x y z vx vy vz rho T fl
3 1 2.0e-04 1.5e-03 0 0 -0.3 0 6980 1500 1
1 3 1.0e-04 2.5e-05 0 0 0 0 6981 1290.5 0
4 1 2.5e-04 1.5e-03 0 0 -0.3 0 6980 1500 0.75
2 2 -2.5e-03 -2.5e-05 0 0 0 0 6980 300 0
"""


def test_thermal_columns_and_inserted_atoms(tmp_path):
    path = tmp_path / "thermal.lammpstrj"
    path.write_text(THERMAL_TEXT)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no "additional columns not present" warning either
        with DumpTrajectory(path, dt_s=1e-5) as traj:
            first, second = traj.frames()
            again = traj.read(0)  # random access back to the smaller frame
    np.testing.assert_array_equal(first.T, [1400.25, 300.0])
    np.testing.assert_array_equal(first.fl, [1.0, 0.0])
    # a droplet of two atoms (ids 3, 4) appears in the second frame
    assert second.ids.tolist() == [1, 2, 3, 4] and second.types.tolist() == [3, 2, 1, 1]
    np.testing.assert_array_equal(second.T, [1290.5, 300.0, 1500.0, 1500.0])
    np.testing.assert_array_equal(second.fl, [0.0, 0.0, 1.0, 0.75])
    np.testing.assert_array_equal(second.rho, [6981.0, 6980.0, 6980.0, 6980.0])
    assert again.n_atoms == 2 and again.T.tolist() == [1400.25, 300.0]
    assert first.T.dtype == np.float64


def test_dump_without_thermal_columns_gives_none(dump, tmp_path):
    frame = next(iter_frames(dump, 1e-5))
    assert frame.T is None and frame.fl is None
    # A frame without T after frames with it: no stale T from the reader's buffers.
    mixed = tmp_path / "mixed.lammpstrj"
    mixed.write_text(THERMAL_TEXT + LAMMPS_TEXT)
    frames = list(iter_frames(mixed, 1e-5))
    assert [f.T is None for f in frames] == [False, False, True, True]


def test_write_dump_round_trip_with_thermal_columns(tmp_path):
    rng = np.random.default_rng(3)

    def frame(step, ids, with_t):
        n = len(ids)
        return Frame(
            step,
            step * 1e-5,
            np.asarray(ids),
            np.ones(n, int),
            rng.random((n, 3)),
            rng.random((n, 3)),
            6980 + rng.random(n),
            T=1300 + 100 * rng.random(n) if with_t else None,
            fl=rng.random(n) if with_t else None,
        )

    # The last frame has no T but the atom count of the one before it, so the reader
    # reuses its buffers: its T must still come out None, not the earlier frame's.
    frames = [frame(0, [2, 1], True), frame(50, [1, 2, 3, 5, 4], True), frame(100, [5, 4, 3, 2, 1], False)]
    path = tmp_path / "rt.lammpstrj"
    write_dump(path, frames, box=[[0, 1], [0, 1], [0, 1]])
    assert "ITEM: ATOMS id type x y z vx vy vz rho T fl" in path.read_text()
    back = list(iter_frames(path, 1e-5))
    for got, want in zip(back, frames):
        order = np.argsort(want.ids)
        if want.T is None:
            assert got.T is None and got.fl is None
        else:
            np.testing.assert_array_equal(got.T, want.T[order])
            np.testing.assert_array_equal(got.fl, want.fl[order])
        np.testing.assert_array_equal(got.pos, want.pos[order])


def test_start_frame_is_parsed_once_and_frames_agree(tmp_path):
    """``start``: the frame MDAnalysis parses on opening (an MPI rank's first frame) is
    handed out by the first read without parsing it again, and equals a fresh read."""
    path = tmp_path / "timed.lammpstrj"
    path.write_text("ITEM: UNITS\nsi\n" + with_time_items(LAMMPS_TEXT, ["0", "5e-4"]))
    headers = scan_dump(path)
    with DumpTrajectory(path, headers=headers) as ref:
        expected = [ref.read(0), ref.read(1)]
    with DumpTrajectory(path, headers=headers, start=1) as traj:
        parsed = []
        original = traj._reader._read_frame
        traj._reader._read_frame = lambda i: parsed.append(i) or original(i)
        frames = [traj.read(1), traj.read(1), traj.read(0), traj.read(1)]
    assert parsed == [0, 1]  # frame 1 was parsed on opening: its first two reads reuse it
    for got, want in zip(frames, [expected[1], expected[1], expected[0], expected[1]]):
        assert got.step == want.step and got.time_s == want.time_s
        for name in ("ids", "types", "pos", "vel", "rho"):
            np.testing.assert_array_equal(getattr(got, name), getattr(want, name))
    with pytest.raises(IndexError, match="start frame 2 out of range"):
        DumpTrajectory(path, headers=headers, start=2)
