"""MPI for the postprocessing: rank and size, frame split, gather; serial without MPI.

A thin layer over mpi4py so that :mod:`analyze` reads the same serially and
under ``mpirun -np N``. :func:`world` imports mpi4py only when the process was
started by an MPI launcher with more than one rank (:func:`launched_size`);
otherwise it returns :class:`Serial`, whose collectives are trivial, and mpi4py
is never imported.

mpi4py 4's wheel is built for several MPI ABIs and picks one at import from the
``libmpi`` it finds first, starting with ``<venv>/lib`` (the MPICH of the
``lammps[mpi]`` wheel, whose ``mpirun`` launches these runs); ``MPI4PY_LIBMPI``
(path of a libmpi) or ``MPI4PY_MPIABI`` override that choice.
"""

from __future__ import annotations

import os
import resource
import sys
import traceback
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, Protocol

#: Environment variables in which MPI launchers pass the number of ranks:
#: MPICH/Hydra, Intel MPI and Slurm's PMI (``PMI_SIZE``), Open MPI, MVAPICH.
SIZE_VARIABLES = ("PMI_SIZE", "OMPI_COMM_WORLD_SIZE", "MV2_COMM_WORLD_SIZE")


class Comm(Protocol):
    """What the postprocessing uses of a communicator."""

    rank: int
    size: int

    def bcast(self, obj: Any, root: int = 0) -> Any: ...
    def gather(self, obj: Any, root: int = 0) -> list[Any] | None: ...
    def barrier(self) -> None: ...
    def abort(self, code: int = 1) -> None: ...


class Serial:
    """One process: rank 0 of 1."""

    rank = 0
    size = 1

    def bcast(self, obj: Any, root: int = 0) -> Any:
        return obj

    def gather(self, obj: Any, root: int = 0) -> list[Any]:
        return [obj]

    def barrier(self) -> None:
        pass

    def abort(self, code: int = 1) -> None:
        raise SystemExit(code)


class Mpi:
    """An mpi4py communicator (pickle-based collectives: the payloads are small)."""

    def __init__(self, comm: Any):
        self.comm = comm
        self.rank = comm.Get_rank()
        self.size = comm.Get_size()

    def bcast(self, obj: Any, root: int = 0) -> Any:
        return self.comm.bcast(obj, root=root)

    def gather(self, obj: Any, root: int = 0) -> list[Any] | None:
        return self.comm.gather(obj, root=root)

    def barrier(self) -> None:
        self.comm.Barrier()

    def abort(self, code: int = 1) -> None:
        self.comm.Abort(code)


def launched_size(environ: dict[str, str] | None = None) -> int:
    """Number of ranks the MPI launcher started (1 when not started by one)."""
    environ = os.environ if environ is None else environ
    for name in SIZE_VARIABLES:
        try:
            return max(1, int(environ[name]))
        except (KeyError, ValueError):
            continue
    return 1


def world() -> Comm:
    """``MPI.COMM_WORLD`` under a launcher with more than one rank, else :class:`Serial`.

    Raises RuntimeError when the launcher started several ranks but mpi4py is
    missing or sees another number of ranks (mpi4py loaded an MPI library other
    than the launcher's: each process would be a singleton, all of them
    analyzing everything and writing the same files).
    """
    launched = launched_size()
    if launched <= 1:
        return Serial()
    try:
        from mpi4py import MPI
    except ImportError as exc:
        raise RuntimeError(
            f"started by an MPI launcher with {launched} ranks, but mpi4py cannot be imported ({exc})"
        ) from exc
    comm = Mpi(MPI.COMM_WORLD)
    if comm.size != launched:
        raise RuntimeError(
            f"the MPI launcher started {launched} ranks but mpi4py's COMM_WORLD has {comm.size}: "
            f"mpi4py uses {MPI.Get_library_version().splitlines()[0]!r}, not the launcher's MPI "
            f"(use the mpirun of that MPI, or point MPI4PY_LIBMPI at the launcher's libmpi)"
        )
    return comm


def my_items(n: int, comm: Comm) -> range:
    """The items of ``0..n-1`` this rank handles: round robin (rank, rank + size, ...).

    Round robin rather than blocks: per-frame cost grows with time (droplets
    inserted, the splat breaking up), so blocks would load the last rank most.
    """
    return range(comm.rank, n, comm.size)


def owner(index: int, comm: Comm) -> int:
    """Rank that handles item ``index`` under :func:`my_items`."""
    return index % comm.size


def peak_rss_mb() -> float:
    """Peak resident set size of this process so far, in MB (``ru_maxrss``)."""
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return peak / 2**20 if sys.platform == "darwin" else peak / 2**10  # bytes on macOS, KiB on Linux


@contextmanager
def abort_on_error(comm: Comm) -> Iterator[None]:
    """Under MPI, turn an exception on one rank into ``MPI_Abort`` of all ranks.

    Otherwise the other ranks would wait forever in the next collective. The
    traceback is printed (with the rank) before aborting; serially the
    exception propagates unchanged.
    """
    try:
        yield
    except BaseException as exc:
        if comm.size == 1 or isinstance(exc, SystemExit) and exc.code in (0, None):
            raise
        print(f"rank {comm.rank} of {comm.size}: {traceback.format_exc()}", file=sys.stderr, flush=True)
        comm.abort(1)
        raise
