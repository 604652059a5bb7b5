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

#: Values accepted for ``thermal.mode``.
THERMAL_MODES = ("front", "enthalpy")


@dataclass(frozen=True)
class Droplet:
    """One droplet of a multi-droplet run (``case.json`` ``droplets`` entry).

    Atoms with ``first_atom_id <= id <= last_atom_id`` came from this droplet
    (they keep their id when they turn solid).
    """

    id: int
    center_m: np.ndarray  # (3,) m, centre at release
    release_time_s: float
    first_atom_id: int
    last_atom_id: int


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
    types: dict[str, int]  # role -> LAMMPS type ("liquid", "substrate", maybe "oxide", "solid")
    masses_kg: dict[int, float]  # LAMMPS type -> particle mass
    dt_s: float
    dump_every_steps: int
    snapshot_ms: tuple[float, ...]
    wall_r0_m: float
    paper: dict[str, Any] = field(default_factory=dict)
    droplets: tuple[Droplet, ...] = ()  # multi-droplet runs only; () for a single droplet
    thermal: dict[str, Any] = field(default_factory=dict)  # case.json "thermal", {} without

    @property
    def fluid_types(self) -> tuple[int, ...]:
        """Types of the fluid: liquid, and oxide when the case has it."""
        return tuple(self.types[r] for r in ("liquid", "oxide") if r in self.types)

    @property
    def droplet_types(self) -> tuple[int, ...]:
        """Types of the droplet material: liquid, oxide and solid, those the case has.

        The splat is made of these (not of the substrate); without a solid type
        this equals :attr:`fluid_types`.
        """
        return tuple(self.types[r] for r in ("liquid", "oxide", "solid") if r in self.types)

    @property
    def oxide_type(self) -> int | None:
        return self.types.get("oxide")

    @property
    def solid_type(self) -> int | None:
        """Type of solidified droplet particles; None for a run without solidification."""
        return self.types.get("solid")

    @property
    def multi_droplet(self) -> bool:
        return len(self.droplets) > 0

    @property
    def front_K_m2_s(self) -> float | None:
        """K of the analytic front s(t) = sqrt(2 K t) (``thermal.front_K_m2_s``), or None."""
        value = self.thermal.get("front_K_m2_s")
        return None if value is None else float(value)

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
        raise ValueError(f"{path}: field {name!r} must be at least two [x, height] pairs, got shape {line.shape}")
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
            f"{path}: field {name!r} x must be ascending, but x[{i + 1}]={float(x[i + 1])!r} < x[{i}]={float(x[i])!r}"
        )
    line[:, 0] = np.maximum.accumulate(x)
    return line


def _droplets(data: dict, path: Path) -> tuple[Droplet, ...]:
    raw = data.get("droplets")
    if raw is None:
        return ()
    if not isinstance(raw, list) or not raw:
        raise ValueError(f"{path}: field 'droplets' must be a non-empty list of droplets, got {raw!r}")
    out = []
    for i, d in enumerate(raw):
        name = f"droplets[{i}]"
        if not isinstance(d, dict):
            raise ValueError(f"{path}: field {name!r} must be an object, got {d!r}")
        for key in ("id", "center_m", "release_time_s", "first_atom_id", "last_atom_id"):
            if key not in d:
                raise ValueError(f"{path}: missing field '{name}.{key}'")
        ints = {}
        for key in ("id", "first_atom_id", "last_atom_id"):
            v = d[key]
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise ValueError(f"{path}: field '{name}.{key}' must be a positive integer, got {v!r}")
            ints[key] = v
        if ints["last_atom_id"] < ints["first_atom_id"]:
            raise ValueError(
                f"{path}: field '{name}': last_atom_id {ints['last_atom_id']} < first_atom_id {ints['first_atom_id']}"
            )
        center = np.asarray(d["center_m"], dtype=float)
        if center.shape != (3,):
            raise ValueError(f"{path}: field '{name}.center_m' must have 3 components, got {d['center_m']!r}")
        t = d["release_time_s"]
        if isinstance(t, bool) or not isinstance(t, (int, float)) or not t >= 0:
            raise ValueError(f"{path}: field '{name}.release_time_s' must be a number >= 0, got {t!r}")
        out.append(Droplet(ints["id"], center, float(t), ints["first_atom_id"], ints["last_atom_id"]))
    if len({d.id for d in out}) != len(out):
        raise ValueError(f"{path}: field 'droplets': ids {[d.id for d in out]} are not unique")
    ranges = sorted((d.first_atom_id, d.last_atom_id, d.id) for d in out)
    for (_, hi, a), (lo, _, b) in zip(ranges, ranges[1:]):
        if lo <= hi:
            raise ValueError(f"{path}: field 'droplets': atom id ranges of droplets {a} and {b} overlap")
    return tuple(out)


def _thermal(data: dict, path: Path) -> dict[str, Any]:
    thermal = data.get("thermal") or {}
    if not isinstance(thermal, dict):
        raise ValueError(f"{path}: field 'thermal' must be an object, got {thermal!r}")
    mode = thermal.get("mode")
    if mode is not None and mode not in THERMAL_MODES:
        raise ValueError(f"{path}: field 'thermal.mode' must be one of {THERMAL_MODES}, got {mode!r}")
    if thermal.get("front_K_m2_s") is not None:
        _positive(data, "thermal.front_K_m2_s", path)
    return thermal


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
        raise ValueError(f"{path}: field 'vertical_axis' must be in 0..{dimension - 1}, got {vertical!r}")
    droplets = _droplets(data, path)
    if droplets and "droplet" not in data:
        # Multi-droplet run without a "droplet" block: the first droplet stands in
        # (its centre is the impact axis of spread_radius).
        center = droplets[0].center_m
        radius = float(data["droplets"][0].get("radius_m", float("nan")))
    else:
        center = np.asarray(_get(data, "droplet.center_m", path), dtype=float)
        if center.shape != (3,):
            raise ValueError(f"{path}: field 'droplet.center_m' must have 3 components, got {center}")
        radius = _positive(data, "droplet.radius_m", path)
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
    if len(set(types.values())) != len(types):
        raise ValueError(f"{path}: field 'types' gives two roles the same type: {types}")

    snapshot_ms = _get(data, "output.snapshot_ms", path)
    if not isinstance(snapshot_ms, list) or not all(
        isinstance(t, (int, float)) and not isinstance(t, bool) for t in snapshot_ms
    ):
        raise ValueError(f"{path}: field 'output.snapshot_ms' must be a list of numbers")
    every = _get(data, "output.dump_every_steps", path)
    if isinstance(every, bool) or not isinstance(every, int) or every < 1:
        raise ValueError(f"{path}: field 'output.dump_every_steps' must be a positive integer, got {every!r}")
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
        droplet_radius_m=radius,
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
        droplets=droplets,
        thermal=_thermal(data, path),
    )
