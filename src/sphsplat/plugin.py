"""Build and locate the sphsplat LAMMPS plugin (src/plugin, CMake).

The plugin is compiled against the headers of the installed lammps wheel with the
MPI compiler wrapper the wheel's mpich brings; it is rebuilt when a source is newer
than the library.  ``python -m sphsplat.plugin`` builds it and prints its path.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from .render import REPO_ROOT

SOURCE_DIR = REPO_ROOT / "src" / "plugin"
BUILD_DIR = REPO_ROOT / "build" / "plugin"
LIBRARY = BUILD_DIR / "sphsplatplugin.so"


class PluginBuildError(RuntimeError):
    pass


def lammps_include_dir() -> Path:
    import lammps  # the wheel; its headers live in lammps/include/lammps

    inc = Path(lammps.__file__).parent / "include" / "lammps"
    if not (inc / "pair.h").exists():
        raise PluginBuildError(f"the lammps package at {inc.parent.parent} ships no headers (no {inc}/pair.h)")
    return inc


def stale() -> bool:
    if not LIBRARY.exists():
        return True
    built = LIBRARY.stat().st_mtime
    return any(p.stat().st_mtime > built for p in SOURCE_DIR.iterdir() if p.is_file())


def build(force: bool = False, quiet: bool = True) -> Path:
    """Build the plugin if missing or out of date; return the library path."""
    if not force and not stale():
        return LIBRARY
    cmake = shutil.which("cmake")
    if cmake is None:
        raise PluginBuildError("cmake is not installed: install it (apt-get install cmake) to build the plugin")
    bindir = Path(sys.executable).parent
    mpicxx = bindir / "mpicxx"
    if not mpicxx.exists():
        raise PluginBuildError(f"no MPI compiler wrapper at {mpicxx}: reinstall the venv (make venv)")
    env = dict(os.environ, PATH=f"{bindir}{os.pathsep}{os.environ.get('PATH', '')}")
    out = subprocess.DEVNULL if quiet else None
    steps = [
        [cmake, "-S", str(SOURCE_DIR), "-B", str(BUILD_DIR), f"-DLAMMPS_INCLUDE_DIR={lammps_include_dir()}",
         f"-DMPI_CXX_COMPILER={mpicxx}", "-DCMAKE_BUILD_TYPE=Release"],
        [cmake, "--build", str(BUILD_DIR), "-j", str(os.cpu_count() or 1)],
    ]
    for cmd in steps:
        proc = subprocess.run(cmd, env=env, stdout=subprocess.PIPE if quiet else out, stderr=subprocess.STDOUT,
                              text=True)
        if proc.returncode != 0:
            raise PluginBuildError(f"plugin build failed: {' '.join(cmd)}\n{proc.stdout or ''}")
    LIBRARY.touch()
    return LIBRARY


if __name__ == "__main__":
    print(build(force="--force" in sys.argv, quiet=False))
