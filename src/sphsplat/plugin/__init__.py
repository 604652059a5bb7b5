"""Build and locate the sphsplat LAMMPS plugin (the C++ sources beside this module, CMake).

The plugin is compiled against the headers of the installed lammps wheel with the MPI
compiler wrapper the wheel's mpich brings, into a build folder of the Python environment
(``<prefix>/share/sphsplat/plugin``, or ``SPHSPLAT_PLUGIN_BUILD_DIR``); it is rebuilt when a
source is newer than the library.  ``python -m sphsplat.plugin`` builds it and prints its path.
Building is its own step: rendering a deck never compiles anything.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from ..resources import plugin_source_dir

SOURCE_DIR = plugin_source_dir()
LIBRARY_NAME = "sphsplatplugin.so"
SOURCE_SUFFIXES = (".cpp", ".h", ".txt")


class PluginBuildError(RuntimeError):
    pass


def build_dir() -> Path:
    default = Path(sys.prefix) / "share" / "sphsplat" / "plugin"
    return Path(os.environ.get("SPHSPLAT_PLUGIN_BUILD_DIR", default)).absolute()


def library() -> Path:
    return build_dir() / LIBRARY_NAME


def lammps_include_dir() -> Path:
    import lammps  # the wheel; its headers live in lammps/include/lammps

    inc = Path(lammps.__file__).parent / "include" / "lammps"
    if not (inc / "pair.h").exists():
        raise PluginBuildError(f"the lammps package at {inc.parent.parent} ships no headers (no {inc}/pair.h)")
    return inc


_MONTHS = ("Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec")


def lammps_version() -> str:
    """The installed lammps wheel's release as LAMMPS spells it ("22 Jul 2025" for the wheel
    2025.7.22.x): the version a plugin declares, which LAMMPS compares with its own on loading."""
    from importlib.metadata import version

    v = version("lammps")
    try:
        year, month, day = (int(x) for x in v.split(".")[:3])
        return f"{day} {_MONTHS[month - 1]} {year}"
    except (ValueError, IndexError):
        raise PluginBuildError(f"the lammps wheel's version {v!r} is not YYYY.M.D[.update]") from None


def sources() -> list[Path]:
    return sorted(p for p in SOURCE_DIR.iterdir() if p.is_file() and p.suffix in SOURCE_SUFFIXES)


def _version_stamp() -> Path:
    return build_dir() / "lammps_version.txt"


def stale() -> bool:
    """Missing, older than a source, or built for another LAMMPS release than the installed one."""
    lib = library()
    if not lib.exists():
        return True
    stamp = _version_stamp()
    if not stamp.exists() or stamp.read_text().strip() != lammps_version():
        return True
    built = lib.stat().st_mtime
    return any(p.stat().st_mtime > built for p in sources())


def build(force: bool = False, quiet: bool = True, native: bool | None = None) -> Path:
    """Build the plugin if missing or out of date; return the library path.  ``native``:
    compile for this machine's CPU (default: ``SPHSPLAT_NATIVE=1`` in the environment);
    ``SPHSPLAT_SIMD_LANES`` in the environment sets sph/wcsph/opt's vector width (0: none)."""
    lib = library()
    if not force and not stale():
        return lib
    cmake = shutil.which("cmake")
    if cmake is None:
        raise PluginBuildError("cmake is not installed: install it (apt-get install cmake) to build the plugin")
    bindir = Path(sys.executable).parent
    mpicxx = bindir / "mpicxx"
    if not mpicxx.exists():
        raise PluginBuildError(f"no MPI compiler wrapper at {mpicxx}: reinstall the venv (make venv)")
    if native is None:
        native = os.environ.get("SPHSPLAT_NATIVE", "0") not in ("", "0", "OFF", "off")
    env = dict(os.environ, PATH=f"{bindir}{os.pathsep}{os.environ.get('PATH', '')}")
    out = subprocess.DEVNULL if quiet else None
    bdir = build_dir()
    steps = [
        [
            cmake,
            "-S",
            str(SOURCE_DIR),
            "-B",
            str(bdir),
            f"-DLAMMPS_INCLUDE_DIR={lammps_include_dir()}",
            f"-DMPI_CXX_COMPILER={mpicxx}",
            "-DCMAKE_BUILD_TYPE=Release",
            f"-DSPHSPLAT_NATIVE={'ON' if native else 'OFF'}",
            f"-DSPHSPLAT_LAMMPS_VERSION={lammps_version()}",
            # sph/wcsph/opt's vector lanes: SPHSPLAT_SIMD_LANES=0 builds the generic (scalar) path
            f"-DSPHSPLAT_SIMD_LANES={os.environ.get('SPHSPLAT_SIMD_LANES', '')}",
        ],
        [cmake, "--build", str(bdir), "-j", str(os.cpu_count() or 1)],
    ]
    for cmd in steps:
        proc = subprocess.run(
            cmd, env=env, stdout=subprocess.PIPE if quiet else out, stderr=subprocess.STDOUT, text=True
        )
        if proc.returncode != 0:
            raise PluginBuildError(f"plugin build failed: {' '.join(cmd)}\n{proc.stdout or ''}")
    _version_stamp().write_text(lammps_version() + "\n")
    lib.touch()
    return lib
