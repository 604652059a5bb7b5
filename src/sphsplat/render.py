"""Render a case into a LAMMPS deck from ``templates/`` (one deck plus partials).

A rendered deck holds only what its scene needs: no oxide lines without oxide, no
roughness without a rough substrate.
"""

from __future__ import annotations

import itertools
import os
from pathlib import Path

import jinja2

from . import __version__

REPO_ROOT = Path(__file__).resolve().parents[2]


def templates_dir() -> Path:
    return Path(os.environ.get("SPHSPLAT_TEMPLATES", REPO_ROOT / "templates"))


def _env() -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(templates_dir())),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
    )


def sph_pair(case: dict, derived: dict, boundary_type: int | None = None) -> tuple[str, str, str]:
    """(pair style, its settings, pair_coeff arguments) of the fluid-fluid SPH interaction;
    ``boundary_type``: the substrate type of a no-slip wall, if any."""
    style = case["sph"]["style"]
    sph = case["sph"]
    if style == "wcsph":
        settings = (f"{sph['kernel']} eos {sph['eos']} viscosity {sph['viscosity']} density {sph['density']} "
                    f"delta {sph['delta']!r} alpha {sph['alpha']!r}")
        if sph["tensile_correction"] > 0:
            settings += f" tensile {sph['tensile_correction']!r} {case['resolution']['spacing_m']!r}"
        if sph["pressure_floor_Pa"] is not None:
            settings += f" pfloor {sph['pressure_floor_Pa']!r}"
        if boundary_type is not None:
            settings += f" boundary {boundary_type}"
        args = (f"{case['fluid']['density_kg_m3']!r} {derived['sound_speed_m_s']!r} "
                f"{derived['dynamic_viscosity_Pa_s']!r} {derived['smoothing_length_m']!r}")
        return "sph/wcsph", settings, args
    if style == "stock":
        args = (f"{case['fluid']['density_kg_m3']!r} {derived['sound_speed_m_s']!r} "
                f"{derived['dynamic_viscosity_Pa_s']!r} {derived['kernel_support_m']!r}")
        return "sph/taitwater/morris", "", args
    if style == "stock-av":
        # Monaghan's artificial viscosity standing in for the physical one: in 2D it acts as a
        # kinematic viscosity nu = alpha c h_s / 8 (h_s the Lucy support), so alpha = 8 nu / (c h_s).
        dim_factor = 8.0 if case["dimension"] == 2 else 10.0
        alpha = dim_factor * derived["kinematic_viscosity_m2_s"] / (derived["sound_speed_m_s"] * derived["kernel_support_m"])
        args = (f"{case['fluid']['density_kg_m3']!r} {derived['sound_speed_m_s']!r} "
                f"{alpha!r} {derived['kernel_support_m']!r}")
        return "sph/taitwater", "", args
    raise ValueError(f"sph.style {style!r} has no deck partial")


def context(case: dict, derived: dict, scene_info: dict, types: dict[str, int], files: dict[str, str],
            case_file: str, plugin_library: Path | None = None, *, boundary: str | None = None,
            body_force: tuple[float, tuple[float, float, float]] | None = None) -> dict:
    """Everything the deck template reads.  ``boundary`` (LAMMPS boundary flags) and
    ``body_force`` (magnitude, unit vector) default to a droplet scene's: fixed walls,
    gravity along -y."""
    fluid_types = [types["liquid"]] + ([types["oxide"]] if "oxide" in types else [])
    noslip = case["wall"]["slip"] == "no-slip" and "substrate" in types
    style, settings, args = sph_pair(case, derived, types["substrate"] if noslip else None)
    thermo_every = max(1, min(20, derived["dump_every_steps"] // 5))  # fine: max density variation is read from it
    return {
        "case": case,
        "d": derived,
        "scene": scene_info,
        "types": types,
        "files": files,
        "version": __version__,
        "case_file": case_file,
        "fluid_types": fluid_types,
        "fluid_pairs": list(itertools.combinations_with_replacement(fluid_types, 2)),
        "boundary": boundary or ("f f p" if case["dimension"] == 2 else "f f f"),
        "body_force": body_force or (case["gravity_m_s2"], (0.0, -1.0, 0.0)),
        "sph_pair_style": style,
        "sph_pair_settings": settings,
        "noslip": noslip,
        "plugin_path": str(plugin_library) if plugin_library else None,
        "sph_pair_args": args,
        "neighbor_skin": 0.5 * case["resolution"]["spacing_m"],
        "thermo_every": thermo_every,
        "watch_every": 10,
    }


def render_deck(ctx: dict) -> str:
    return _env().get_template("deck.lmp.j2").render(**ctx)
