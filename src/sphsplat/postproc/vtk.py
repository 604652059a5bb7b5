"""Write dump frames as a VTU time series (meshio) with a ParaView ``.pvd`` collection.

Each frame becomes ``frame_<step>.vtu``: the particles as points, one VTK
vertex cell per point (so ParaView renders them without a Glyph filter), and
point data ``id`` (int32), ``type`` (int32), ``rho`` (float64, kg/m^3) and
``velocity`` (float64 3-vector, m/s), plus ``T`` (K) and ``fl`` (liquid
fraction) for frames that carry them (thermal cases); coordinates in m. ``series.pvd`` lists
the frames with ``timestep`` = simulated time in s. ParaView opens the
``.pvd``; OVITO opens either the ``.pvd`` or the ``frame_*.vtu`` files.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np

from .dumps import Frame

PVD_NAME = "series.pvd"


def _int32(values: np.ndarray, name: str, step: int) -> np.ndarray:
    if values.size and (values.min() < np.iinfo(np.int32).min or values.max() > np.iinfo(np.int32).max):
        raise ValueError(f"frame at step {step}: {name} values do not fit in int32 for VTU output")
    return values.astype(np.int32)


def frame_mesh(frame: Frame) -> meshio.Mesh:
    """The meshio point cloud of one frame (points + vertex cells + point data)."""
    n = frame.n_atoms
    point_data = {
        "id": _int32(frame.ids, "id", frame.step),
        "type": _int32(frame.types, "type", frame.step),
        "rho": frame.rho,
        "velocity": frame.vel,
    }
    for name in ("T", "fl"):
        if getattr(frame, name) is not None:
            point_data[name] = getattr(frame, name)
    return meshio.Mesh(
        points=frame.pos,
        cells=[("vertex", np.arange(n, dtype=np.int64).reshape(n, 1))],
        point_data=point_data,
    )


def write_pvd(entries: list[tuple[float, str]], path: str | Path) -> None:
    """Write a ParaView collection: ``entries`` are (time in s, file path relative to ``path``)."""
    root = ET.Element("VTKFile", type="Collection", version="0.1", byte_order="LittleEndian")
    collection = ET.SubElement(root, "Collection")
    for time_s, file in entries:
        ET.SubElement(collection, "DataSet", timestep=repr(float(time_s)), group="", part="0", file=file)
    ET.indent(root)
    ET.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)


class VtuSeriesWriter:
    """Write frames one by one into ``out_dir``; the ``.pvd`` is written on :meth:`close`.

    On creation, ``frame_*.vtu`` files and the ``.pvd`` left in ``out_dir`` by an
    earlier analysis are removed, so the folder always holds one consistent series.
    """

    def __init__(self, out_dir: str | Path):
        self.out_dir = Path(out_dir)
        self.out_dir.mkdir(parents=True, exist_ok=True)
        for stale in [*self.out_dir.glob("frame_*.vtu"), self.out_dir / PVD_NAME]:
            stale.unlink(missing_ok=True)
        self.entries: list[tuple[float, str]] = []

    def add(self, frame: Frame) -> Path:
        """Write ``frame`` as ``frame_<step>.vtu`` and return its path."""
        name = f"frame_{frame.step}.vtu"
        path = self.out_dir / name
        meshio.write(path, frame_mesh(frame), file_format="vtu")
        self.entries.append((frame.time_s, name))
        return path

    def close(self) -> Path:
        """Write ``series.pvd`` for the frames added so far and return its path."""
        path = self.out_dir / PVD_NAME
        write_pvd(self.entries, path)
        return path

    def __enter__(self) -> VtuSeriesWriter:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
