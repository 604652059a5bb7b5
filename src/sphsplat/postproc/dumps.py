"""Stream frames of a LAMMPS text dump with MDAnalysis.

The per-atom data is parsed by MDAnalysis' ``LAMMPSDUMP`` reader
(:class:`MDAnalysis.coordinates.LAMMPS.DumpReader`); this module only indexes
the frame headers and works around three behaviours of that reader (checked
against MDAnalysis 2.11 by ``tests/test_postproc_dumps.py``):

* ``ts.positions`` is float32 and shifted so that the box lower corner sits
  at the origin (``x - xlo``). Lengths are not rescaled (the reader's units are
  ``None``), but to get the dumped values unchanged, in float64, the columns
  ``x y z vx vy vz`` (and ``id type rho``) are requested as
  ``additional_columns``, which the reader stores unshifted, as float64,
  sorted by atom id, in ``ts.data``.
* The reader assumes a fixed 9-line frame header, so ``ITEM: TIME``
  (``dump_modify time yes``) and ``ITEM: UNITS`` (``dump_modify units yes``)
  break it. The small subclass :class:`_IndexedDumpReader` skips those items,
  keeps the dumped time, and takes frame offsets from a header scan.
* The reader refuses frames whose atom count differs from the first frame;
  atoms lost through the box (``thermo_modify lost ignore``) and droplets
  inserted later in the run (multi-droplet cases) do exactly that, so the
  subclass resizes its timestep per frame.
* Optional per-atom columns (:data:`OPTIONAL_COLUMNS`: ``T`` temperature in K,
  ``fl`` liquid fraction, written by thermal cases) are requested per frame,
  only when the frame's ``ITEM: ATOMS`` line names them (the reader warns about
  requested columns that are absent).

A truncated last frame (run killed while writing) is dropped with a warning.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from MDAnalysis.coordinates.LAMMPS import DumpReader

#: Per-atom columns the dump must carry (``ITEM: ATOMS id type x y z vx vy vz rho``).
REQUIRED_COLUMNS = ("id", "type", "x", "y", "z", "vx", "vy", "vz", "rho")

#: Per-atom columns read when present (thermal cases:
#: ``ITEM: ATOMS id type x y z vx vy vz rho T fl``): ``T`` in K, ``fl`` liquid
#: fraction (1 liquid, 0 solid). Other extra columns are ignored.
OPTIONAL_COLUMNS = ("T", "fl")

#: Header items LAMMPS may write before ``ITEM: TIMESTEP``; each has one value line.
_PREFIX_ITEMS = ("ITEM: UNITS", "ITEM: TIME")


@dataclass(frozen=True)
class Frame:
    """One dump frame, atoms sorted by id, SI units.

    Attributes:
        step: LAMMPS timestep number.
        time_s: simulated time in s (``ITEM: TIME`` if dumped, else ``step * dt_s``).
        ids: (N,) int64 atom ids, ascending.
        types: (N,) int64 atom types.
        pos: (N, 3) float64 positions in m, as dumped (no box shift).
        vel: (N, 3) float64 velocities in m/s.
        rho: (N,) float64 densities in kg/m^3.
        T: (N,) float64 temperatures in K, or None when the dump has no ``T`` column.
        fl: (N,) float64 liquid fractions (1 liquid, 0 solid), or None when the
            dump has no ``fl`` column.
    """

    step: int
    time_s: float
    ids: np.ndarray
    types: np.ndarray
    pos: np.ndarray
    vel: np.ndarray
    rho: np.ndarray
    T: np.ndarray | None = None
    fl: np.ndarray | None = None

    @property
    def n_atoms(self) -> int:
        return int(self.ids.size)


@dataclass(frozen=True)
class FrameHeader:
    """Where a complete frame starts in the dump and what its header says."""

    offset: int  # text-file position of the frame's first line
    prefix_lines: int  # lines of ITEM: UNITS / ITEM: TIME before ITEM: TIMESTEP
    step: int
    time_s: float | None  # value of ITEM: TIME, None if not dumped
    n_atoms: int
    columns: tuple[str, ...] = REQUIRED_COLUMNS  # per-atom columns of ITEM: ATOMS, in order

    @property
    def optional_columns(self) -> tuple[str, ...]:
        """The :data:`OPTIONAL_COLUMNS` this frame carries."""
        return tuple(c for c in OPTIONAL_COLUMNS if c in self.columns)


class _TruncatedFrame(Exception):
    """The file ended inside a frame."""


def _readline(f) -> str:
    line = f.readline()
    if not line.endswith("\n"):  # EOF, or a last line cut mid-write
        raise _TruncatedFrame
    return line


def _expect(f, item: str, path: Path, offset: int) -> str:
    line = _readline(f)
    if not line.startswith(item):
        raise ValueError(f"{path}: frame at file position {offset}: expected {item!r}, got {line.strip()!r}")
    return line


def _number(f, kind: type, item: str, path: Path, offset: int):
    line = _readline(f)
    try:
        return kind(line)
    except ValueError:
        raise ValueError(f"{path}: frame at file position {offset}: bad {item} value {line.strip()!r}") from None


def _read_header(f, path: Path, offset: int) -> FrameHeader:
    """Read one frame header at the current position and skip its atom lines."""
    line = _readline(f)
    prefix_lines = 0
    time_s = None
    while line.strip() in _PREFIX_ITEMS:
        if line.strip() == "ITEM: TIME":
            time_s = _number(f, float, "ITEM: TIME", path, offset)
        elif (value := _readline(f).strip()).lower() != "si":
            raise ValueError(f"{path}: dump units are {value!r}; only SI dumps are supported")
        prefix_lines += 2
        line = _readline(f)
    if not line.startswith("ITEM: TIMESTEP"):
        raise ValueError(f"{path}: frame at file position {offset}: expected 'ITEM: TIMESTEP', got {line.strip()!r}")
    step = _number(f, int, "ITEM: TIMESTEP", path, offset)
    _expect(f, "ITEM: NUMBER OF ATOMS", path, offset)
    n_atoms = _number(f, int, "ITEM: NUMBER OF ATOMS", path, offset)
    _expect(f, "ITEM: BOX BOUNDS", path, offset)
    for _ in range(3):
        _readline(f)
    columns = _expect(f, "ITEM: ATOMS", path, offset).split()[2:]
    missing = [c for c in REQUIRED_COLUMNS if c not in columns]
    if missing:
        raise ValueError(
            f"{path}: frame at step {step} lacks column(s) {missing} (has {columns}; need {list(REQUIRED_COLUMNS)})"
        )
    for _ in range(n_atoms):
        _readline(f)
    return FrameHeader(offset, prefix_lines, step, time_s, n_atoms, tuple(columns))


def scan_dump(path: str | Path) -> list[FrameHeader]:
    """Index the complete frames of a LAMMPS text dump from their headers.

    Atom lines are counted, not parsed. A frame cut short by the end of the file
    is dropped with a :class:`UserWarning`; a malformed header raises ValueError.
    """
    path = Path(path)
    headers: list[FrameHeader] = []
    with open(path, encoding="utf-8") as f:
        while True:
            offset = f.tell()
            if not f.readline():
                break
            f.seek(offset)
            try:
                headers.append(_read_header(f, path, offset))
            except _TruncatedFrame:
                warnings.warn(
                    f"{path}: incomplete last frame (after {len(headers)} complete frames) ignored",
                    stacklevel=2,
                )
                break
    return headers


class _IndexedDumpReader(DumpReader):
    """DumpReader driven by :func:`scan_dump`: extra header items, varying atom count."""

    def __init__(self, filename: Path, headers: list[FrameHeader], start: int = 0):
        self._headers = headers
        self._offsets = [h.offset for h in headers]
        # MDAnalysis reads one frame on opening: frame ``start`` (a rank's first frame), not 0.
        self._start = start
        self._current_n_atoms = headers[start].n_atoms
        # dt only silences MDAnalysis' "no dt" warning: its ts.time is not used.
        super().__init__(str(filename), additional_columns=list(REQUIRED_COLUMNS), dt=1.0)

    @property
    def n_atoms(self) -> int:
        return self._current_n_atoms

    def _reopen(self):
        super()._reopen()
        self._file.seek(self._offsets[self._start])  # the headers may start past the file's first frame
        self.ts.frame = self._start - 1

    @property
    def n_frames(self) -> int:
        return len(self._headers)

    def _read_next_timestep(self):
        index = self.ts.frame + 1
        if index < len(self._headers):
            header = self._headers[index]
            for _ in range(header.prefix_lines):
                self._file.readline()
            if header.n_atoms != self.ts.n_atoms:
                self.ts = self._Timestep(header.n_atoms, **self._ts_kwargs)
                self.ts.frame = index - 1
            self._current_n_atoms = header.n_atoms
            self._additional_columns = [*REQUIRED_COLUMNS, *header.optional_columns]
        return super()._read_next_timestep()


class DumpTrajectory:
    """Random or sequential access to the frames of one LAMMPS text dump.

    Args:
        path: the dump file.
        dt_s: timestep in s, used for ``time_s = step * dt_s`` when the dump has
            no ``ITEM: TIME``; may be None only if every frame has ``ITEM: TIME``.
        headers: the result of :func:`scan_dump` for this file, if already known
            (e.g. scanned once and broadcast to MPI ranks, each reading a subset
            of frames with :meth:`frames`); scanned here otherwise.
        start: the frame parsed on opening (the MDAnalysis reader parses one
            frame when it opens), which a first :meth:`read` of that frame then
            returns without parsing it again: pass the first frame this process
            reads (e.g. an MPI rank's first frame), so that no frame is parsed
            for nothing.

    ``n_frames``, ``steps`` and ``times_s`` come from the header scan, before any
    atom data is read. Use as a context manager (or call :meth:`close`).
    """

    def __init__(
        self,
        path: str | Path,
        dt_s: float | None = None,
        headers: list[FrameHeader] | None = None,
        start: int = 0,
    ):
        self.path = Path(path)
        self.headers = scan_dump(self.path) if headers is None else list(headers)
        if self.headers and not 0 <= start < len(self.headers):
            raise IndexError(f"{self.path}: start frame {start} out of range ({len(self.headers)} frames)")
        untimed = [h.step for h in self.headers if h.time_s is None]
        if untimed and dt_s is None:
            raise ValueError(f"{self.path}: frames without ITEM: TIME (steps {untimed[:3]}...) need dt_s")
        self.dt_s = dt_s
        self._reader = _IndexedDumpReader(self.path, self.headers, start) if self.headers else None

    @property
    def n_frames(self) -> int:
        return len(self.headers)

    @property
    def steps(self) -> list[int]:
        return [h.step for h in self.headers]

    @property
    def times_s(self) -> np.ndarray:
        return np.array([self._time_s(h) for h in self.headers], dtype=float)

    def _time_s(self, header: FrameHeader) -> float:
        return header.time_s if header.time_s is not None else header.step * self.dt_s

    def read(self, index: int) -> Frame:
        """Read frame ``index`` (0-based, negative counts from the end)."""
        if not -self.n_frames <= index < self.n_frames:
            raise IndexError(f"{self.path}: frame {index} out of range ({self.n_frames} frames)")
        index %= self.n_frames
        # The reader's timestep still holds this frame (parsed on opening, or just
        # before): Frame copies its arrays, so it can be handed out again.
        ts = self._reader.ts if self._reader.ts.frame == index else self._reader[index]
        data = ts.data
        # ts.data may keep a column of an earlier frame: trust this frame's header only.
        extra = {c: np.array(data[c], dtype=np.float64) for c in self.headers[index].optional_columns}
        return Frame(
            step=int(data["step"]),
            time_s=self._time_s(self.headers[index]),
            ids=data["id"].astype(np.int64),
            types=data["type"].astype(np.int64),
            pos=np.column_stack([data["x"], data["y"], data["z"]]),
            vel=np.column_stack([data["vx"], data["vy"], data["vz"]]),
            rho=np.array(data["rho"], dtype=np.float64),
            T=extra.get("T"),
            fl=extra.get("fl"),
        )

    def frames(self, indices: Iterable[int] | None = None) -> Iterator[Frame]:
        """Yield frames (all, or the given indices in the given order), one at a time."""
        for index in range(self.n_frames) if indices is None else indices:
            yield self.read(index)

    __iter__ = frames

    def __len__(self) -> int:
        return self.n_frames

    def close(self) -> None:
        if self._reader is not None:
            self._reader.close()

    def __enter__(self) -> DumpTrajectory:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def iter_frames(path: str | Path, dt_s: float | None = None, indices: Iterable[int] | None = None) -> Iterator[Frame]:
    """Yield the frames of a dump (all, or only ``indices``), one in memory at a time."""
    with DumpTrajectory(path, dt_s) as traj:
        yield from traj.frames(indices)


def count_frames(path: str | Path) -> int:
    """Number of complete frames in a dump (header scan only)."""
    return len(scan_dump(path))


def write_dump(
    path: str | Path,
    frames: Iterable[Frame],
    box: np.ndarray,
    with_time: bool = False,
) -> None:
    """Write frames as a LAMMPS text dump, ``ITEM: ATOMS id type x y z vx vy vz rho [T] [fl]``.

    The layout is that of LAMMPS ``dump custom`` (with ``dump_modify time yes``
    when ``with_time``); values are written with 17 significant digits, so a
    round trip through :class:`DumpTrajectory` is exact. ``box`` is (3, 2):
    lower and upper bound per axis. ``T`` and ``fl`` columns are written for
    the frames that carry them. Useful for small synthetic or subset dumps.
    """
    box = np.asarray(box, dtype=float).reshape(3, 2)
    with open(path, "w", encoding="utf-8") as f:
        for frame in frames:
            if with_time:
                f.write(f"ITEM: TIME\n{frame.time_s:.17g}\n")
            f.write(f"ITEM: TIMESTEP\n{frame.step}\nITEM: NUMBER OF ATOMS\n{frame.n_atoms}\n")
            f.write("ITEM: BOX BOUNDS pp pp pp\n")
            f.writelines(f"{lo:.17g} {hi:.17g}\n" for lo, hi in box)
            extra = [getattr(frame, c) for c in OPTIONAL_COLUMNS if getattr(frame, c) is not None]
            names = [*REQUIRED_COLUMNS, *(c for c in OPTIONAL_COLUMNS if getattr(frame, c) is not None)]
            f.write("ITEM: ATOMS " + " ".join(names) + "\n")
            for i in range(frame.n_atoms):
                values = (*frame.pos[i], *frame.vel[i], frame.rho[i], *(col[i] for col in extra))
                f.write(f"{frame.ids[i]} {frame.types[i]} " + " ".join(f"{v:.17g}" for v in values) + "\n")
