"""Read the fields of a resolved ``case.json`` that the postprocessing uses.

Only what postprocessing needs is validated here; any problem raises
ValueError naming the file, the field and the offending value.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Case:
    """The resolved case, SI units (see ``case.json``)."""

    path: Path
    name: str
    dimension: int
    spacing_m: float
    rho0_kg_m3: float
    vertical_axis: int
    droplet_radius_m: float
    droplet_center_m: np.ndarray  # (3,)
    substrate_kind: str  # "smooth" | "rough"
    surface_polyline_m: np.ndarray  # (M, 2): x, height; x non-decreasing
    types: dict[str, int]  # role -> LAMMPS type ("liquid", "substrate", maybe "oxide")
    masses_kg: dict[int, float]  # LAMMPS type -> particle mass
    dt_s: float
    dump_every_steps: int
    snapshot_ms: tuple[float, ...]
    wall_r0_m: float
    paper: dict[str, Any] = field(default_factory=dict)

    @property
    def fluid_types(self) -> tuple[int, ...]:
        """Types of the fluid: liquid, and oxide when the case has it."""
        return tuple(self.types[r] for r in ("liquid", "oxide") if r in self.types)

    @property
    def oxide_type(self) -> int | None:
        return self.types.get("oxide")

    @property
    def horizontal_axes(self) -> tuple[int, ...]:
        """Coordinate indices spanning the substrate plane (x in 2D; x, y in 3D)."""
        return tuple(a for a in range(self.dimension) if a != self.vertical_axis)

    @property
    def dump_interval_s(self) -> float:
        return self.dump_every_steps * self.dt_s


def _get(data: dict, dotted: str, path: Path) -> Any:
    node: Any = data
    for key in dotted.split("."):
        if not isinstance(node, dict) or key not in node:
            raise ValueError(f"{path}: missing field {dotted!r}")
        node = node[key]
    return node


def _positive(data: dict, dotted: str, path: Path) -> float:
    value = _get(data, dotted, path)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
        raise ValueError(f"{path}: field {dotted!r} must be a positive number, got {value!r}")
    return float(value)


def _polyline(value: Any, path: Path) -> np.ndarray:
    name = "substrate.surface_polyline_m"
    try:
        line = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{path}: field {name!r} is not a list of [x, height] pairs") from exc
    if line.ndim != 2 or line.shape[1] != 2 or line.shape[0] < 2:
        raise ValueError(
            f"{path}: field {name!r} must be at least two [x, height] pairs, got shape {line.shape}"
        )
    if not np.all(np.isfinite(line)):
        raise ValueError(f"{path}: field {name!r} has non-finite values")
    # x must not decrease; a decrease within float round-off of the extent
    # (e.g. k * wavelength computed two ways) is clamped instead of refused.
    x = line[:, 0]
    tol = 1e-9 * (x.max() - x.min())
    back = np.flatnonzero(np.diff(x) < -tol)
    if back.size:
        i = int(back[0])
        raise ValueError(
            f"{path}: field {name!r} x must be ascending, but x[{i + 1}]={float(x[i + 1])!r} "
            f"< x[{i}]={float(x[i])!r}"
        )
    line[:, 0] = np.maximum.accumulate(x)
    return line


def load_case(path: str | Path) -> Case:
    """Load and validate ``case.json`` at ``path``."""
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise FileNotFoundError(f"case file not found: {path}") from None
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not valid JSON ({exc})") from exc

    dimension = _get(data, "dimension", path)
    if dimension not in (2, 3):
        raise ValueError(f"{path}: field 'dimension' must be 2 or 3, got {dimension!r}")
    vertical = _get(data, "vertical_axis", path)
    if vertical not in range(dimension):
        raise ValueError(
            f"{path}: field 'vertical_axis' must be in 0..{dimension - 1}, got {vertical!r}"
        )
    center = np.asarray(_get(data, "droplet.center_m", path), dtype=float)
    if center.shape != (3,):
        raise ValueError(f"{path}: field 'droplet.center_m' must have 3 components, got {center}")
    kind = _get(data, "substrate.kind", path)
    if kind not in ("smooth", "rough"):
        raise ValueError(f"{path}: field 'substrate.kind' must be smooth or rough, got {kind!r}")

    types_raw = _get(data, "types", path)
    for role in ("liquid", "substrate"):
        _get(data, f"types.{role}", path)
    types = {}
    for role, t in types_raw.items():
        if isinstance(t, bool) or not isinstance(t, int) or t < 1:
            raise ValueError(f"{path}: field 'types.{role}' must be a positive integer, got {t!r}")
        types[role] = t
    masses = {t: _positive(data, f"masses_kg.{t}", path) for t in types.values()}

    snapshot_ms = _get(data, "output.snapshot_ms", path)
    if not isinstance(snapshot_ms, list) or not all(
        isinstance(t, (int, float)) and not isinstance(t, bool) for t in snapshot_ms
    ):
        raise ValueError(f"{path}: field 'output.snapshot_ms' must be a list of numbers")
    every = _get(data, "output.dump_every_steps", path)
    if isinstance(every, bool) or not isinstance(every, int) or every < 1:
        raise ValueError(
            f"{path}: field 'output.dump_every_steps' must be a positive integer, got {every!r}"
        )
    paper = data.get("paper") or {}
    if not isinstance(paper, dict):
        raise ValueError(f"{path}: field 'paper' must be an object, got {paper!r}")

    return Case(
        path=path,
        name=str(_get(data, "name", path)),
        dimension=dimension,
        spacing_m=_positive(data, "spacing_m", path),
        rho0_kg_m3=_positive(data, "rho0_kg_m3", path),
        vertical_axis=vertical,
        droplet_radius_m=_positive(data, "droplet.radius_m", path),
        droplet_center_m=center,
        substrate_kind=kind,
        surface_polyline_m=_polyline(_get(data, "substrate.surface_polyline_m", path), path),
        types=types,
        masses_kg=masses,
        dt_s=_positive(data, "dt_s", path),
        dump_every_steps=every,
        snapshot_ms=tuple(float(t) for t in snapshot_ms),
        wall_r0_m=_positive(data, "wall_r0_m", path),
        paper=paper,
    )
