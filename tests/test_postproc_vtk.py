"""VTU series: read back with meshio, PVD collection contents."""

import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

from sphsplat.postproc.dumps import Frame
from sphsplat.postproc.vtk import VtuSeriesWriter


def make_frame(step, n, seed):
    rng = np.random.default_rng(seed)
    return Frame(
        step,
        step * 1e-5,
        np.arange(1, n + 1),
        rng.integers(1, 4, n),
        rng.normal(size=(n, 3)) * 1e-3,
        rng.normal(size=(n, 3)),
        6980 + rng.normal(size=n),
    )


def test_series_round_trip(tmp_path):
    frames = [make_frame(0, 30, 0), make_frame(50, 28, 1)]
    out = tmp_path / "vtk"
    out.mkdir()
    (out / "frame_999.vtu").write_text("stale")  # from an earlier, longer analysis
    with VtuSeriesWriter(out) as writer:
        paths = [writer.add(f) for f in frames]
    assert [p.name for p in paths] == ["frame_0.vtu", "frame_50.vtu"]
    assert not (out / "frame_999.vtu").exists()
    for frame, path in zip(frames, paths):
        mesh = meshio.read(path)
        np.testing.assert_array_equal(mesh.points, frame.pos)  # float64, unchanged (m)
        assert mesh.cells[0].type == "vertex"
        np.testing.assert_array_equal(mesh.cells[0].data.ravel(), np.arange(frame.n_atoms))
        np.testing.assert_array_equal(mesh.point_data["id"], frame.ids)
        np.testing.assert_array_equal(mesh.point_data["type"], frame.types)
        np.testing.assert_array_equal(mesh.point_data["rho"], frame.rho)
        np.testing.assert_array_equal(mesh.point_data["velocity"], frame.vel)
    root = ET.parse(out / "series.pvd").getroot()
    assert root.get("type") == "Collection"
    sets = root.findall("./Collection/DataSet")
    assert [d.get("file") for d in sets] == ["frame_0.vtu", "frame_50.vtu"]
    assert [float(d.get("timestep")) for d in sets] == [0.0, 50 * 1e-5]


def test_ids_beyond_int32_are_refused(tmp_path):
    frame = make_frame(0, 3, 2)
    frame = Frame(0, 0.0, np.array([1, 2, 2**31]), frame.types, frame.pos, frame.vel, frame.rho)
    with pytest.raises(ValueError, match="step 0: id values do not fit in int32"):
        VtuSeriesWriter(tmp_path).add(frame)


def test_thermal_columns_are_written_when_present(tmp_path):
    frame = make_frame(0, 5, 3)
    thermal = Frame(
        10,
        1e-4,
        frame.ids,
        frame.types,
        frame.pos,
        frame.vel,
        frame.rho,
        T=np.linspace(1300, 1400, 5),
        fl=np.array([1, 0.5, 0, 0, 1.0]),
    )
    with VtuSeriesWriter(tmp_path) as writer:
        plain, hot = writer.add(frame), writer.add(thermal)
    assert "T" not in meshio.read(plain).point_data
    data = meshio.read(hot).point_data
    np.testing.assert_array_equal(data["T"], thermal.T)
    np.testing.assert_array_equal(data["fl"], thermal.fl)
