"""Where the package's own data lives: the deck templates, the shipped case files and the
plugin's C++ sources.  All are package data, found next to this module (no repository root).
"""

from __future__ import annotations

import os
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent


def templates_dir() -> Path:
    """The deck template folder (``SPHSPLAT_TEMPLATES`` overrides it)."""
    return Path(os.environ.get("SPHSPLAT_TEMPLATES", PACKAGE_DIR / "templates"))


def inputs_dir() -> Path:
    """The shipped case files (paper cases 1-6 and their variants)."""
    return PACKAGE_DIR / "inputs"


def shipped_case(name: str) -> Path:
    """The shipped case file ``inputs/<name>.yaml``."""
    return inputs_dir() / f"{name}.yaml"


def plugin_source_dir() -> Path:
    """The LAMMPS plugin's C++ sources and CMakeLists.txt."""
    return PACKAGE_DIR / "plugin"
