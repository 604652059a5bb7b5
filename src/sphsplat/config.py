"""Case files: load a YAML case, validate every field, fill defaults.

A case is data (one YAML file in ``inputs/``); everything derived from it lives in
:mod:`sphsplat.physics`.  Validation happens here, before LAMMPS starts, and every
error names the field, the value given and what is expected.
"""

from __future__ import annotations

import copy
import math
import re
from pathlib import Path
from typing import Any

import yaml


class CaseError(ValueError):
    """A case file is malformed; the message names field, value and expectation."""


class _Loader(yaml.SafeLoader):
    """PyYAML follows YAML 1.1, where 5e-5 (no dot) is a string; YAML 1.2 and every user read
    it as a number.  This loader resolves such exponent forms as floats too."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+
                |[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
                |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
                |[-+]?\.(?:inf|Inf|INF)
                |\.(?:nan|NaN|NAN))$""", re.X),
    list("-+0123456789."))


#: Defaults for every optional field.  A case file overrides any of them.
DEFAULTS: dict[str, Any] = {
    "description": "",
    "dimension": 2,
    "gravity_m_s2": 9.81,
    "fluid": {
        "density_kg_m3": 6980.0,  # molten tin; without surface tension the dynamics do not depend on it
        "kinematic_viscosity_m2_s": None,  # either this or numbers.Re
    },
    "droplet": {
        "radius_m": 1.0e-3,
        "velocity_m_s": None,  # impact speed; either this or numbers.Fr
        "oxide_layer": False,
        "oxide_thickness_over_spacing": 1.0,
        "center_x_m": 0.0,
        # false: one droplet onto the substrate.  true (2D): two droplets side by side, mirrored
        # about center_x_m, their closest particles one spacing apart and their lowest a radius
        # above the wall's standoff, moving towards each other along x at the impact speed
        # (head-on collision; with gravity_m_s2: 0 they meet in free space)
        "collision": False,
    },
    "numbers": {
        "Re": None,
        "Fr": None,
        # the length in the paper's Re = V0 L / nu and Fr = g L / V0^2: h (the paper's
        # nomenclature, literally), R (droplet radius) or D (droplet diameter)
        "reference_length": "R",
    },
    "resolution": {
        "spacing_m": 5.0e-5,
        "smoothing_length_over_spacing": 1.3,  # the paper: 1.0; 1.3 is needed for stability (docs/physics.md)
    },
    "sph": {
        # wcsph: the plugin's sph/wcsph; stock: the SPH package's sph/taitwater/morris (Lucy);
        # stock-av: sph/taitwater with Monaghan viscosity standing in for the physical one
        "style": "wcsph",
        "kernel": "cubic",  # wcsph: cubic (the paper's B-spline, eq. 10), lucy or wendland (C2); all support 2h
        "eos": "linear",  # wcsph: linear p = c^2 (rho - rho0) or tait
        "viscosity": "morris",  # wcsph: morris (laminar) or tensor (the paper's eqs. 8-9)
        "density": "continuity",  # wcsph: continuity (eq. 1) or summation (eq. 7)
        "delta": 0.1,  # wcsph: delta-SPH density diffusion coefficient (0: off)
        "alpha": 0.0,  # wcsph: Monaghan artificial viscosity coefficient (0: off)
        "tensile_correction": 0.0,  # wcsph: Monaghan (2000) epsilon, e.g. 0.2 (0: off)
        "pressure_floor_Pa": None,  # wcsph: p = max(p, floor); 0 removes tension; null: none
        # wcsph: the liquid cavitates at this pressure: p = max(p, P) and rho = max(rho, rho(P)),
        # so a particle whose neighbours recede opens a void instead of stretching; null: none
        "cavitation_pressure_Pa": None,
        # wcsph: particle shifting (the plugin's fix sph/shift) with D = shifting h U dt;
        # 4 is delta+-SPH's CFL Ma (2h)^2 (Sun et al. 2017); 0: off
        "shifting": 0.0,
        "kernel_support_over_h": 2.0,  # stock styles: Lucy support radius / h
        "sound_speed_m_s": "auto",  # auto: eq. 4 of the paper with density_variation_target
        "density_variation_target": 0.02,
    },
    "substrate": {
        "kind": "smooth",  # smooth | rough
        "profile": None,  # rough: square | sine | triangle
        "Ra_m": None,
        "wavelength_m": None,
    },
    "wall": {
        # free: the paper's wall, repulsion only (free slip); no-slip: the substrate particles
        # also drag the liquid towards rest through the viscous term (sph/wcsph only)
        "slip": "free",
        "D_m2_s2": "auto",  # eq. 13's D; auto: (c/2)^2, see physics.derive
        "r0_over_spacing": 1.0,
        "particle_spacing_over_spacing": 0.5,
        "thickness_over_spacing": 1.0,
    },
    "time": {
        "end_s": 0.030,
        "dt_s": "auto",
        "force_dt": False,
        # with dt auto: fix dt/reset shortens the step while a particle would move more than
        # max_move_over_h smoothing lengths in one; never above the static limit
        "adapt_dt": True,
        "max_move_over_h": 0.1,
        "output_every_s": 5.0e-4,
        "snapshot_ms": [0.5, 7.0, 12.0, 30.0],
    },
    "domain": {
        "half_width_m": 6.0e-3,
        "height_m": 3.0e-3,
    },
    "limits": {
        "max_density_variation": 0.10,  # the watchdog stops the run beyond this
    },
    "paper": {},
    # solidification (paper cases 3, 4, 6); absent or null: none
    "thermal": None,
    # droplets inserted during the run (paper case 4), each like `droplet`:
    # {center_x_m, release_s, bottom_height_m (its lowest particle above the substrate's top)}
    "more_droplets": [],
}

#: Fields of a `thermal` section (all required unless a default is given here).
THERMAL_DEFAULTS: dict[str, Any] = {
    "mode": "front",  # front: the paper's eq. 6 capture; enthalpy: conduction with latent heat
    "material": "",  # what the numbers are for (the paper names none)
    "T_melt_K": None,
    "latent_J_kg": None,
    "cp_J_kgK": None,
    "k_liquid_W_mK": None,
    "k_solid_W_mK": None,
    "T_initial_K": None,  # the droplet's temperature at release
    "T_substrate_K": None,
    "substrate": "fixed",  # fixed: held at T_substrate_K; conducting: heats up (enthalpy mode)
    "k_substrate_W_mK": None,
    "substrate_cp_J_kgK": None,
    "stop_when_solid": True,  # end the run once no liquid is left
}

REFERENCE_LENGTHS = ("h", "R", "D")
STYLES = ("wcsph", "stock", "stock-av")
KERNELS = ("cubic", "lucy", "wendland")
EOS = ("linear", "tait")
VISCOSITIES = ("morris", "tensor")
DENSITIES = ("continuity", "summation")
PROFILES = ("square", "sine", "triangle")


#: Top-level fields whose content is free-form (not merged against DEFAULTS).
FREE_FORM = ("name", "paper", "thermal", "more_droplets")


def _merge(base: dict, over: dict, path: str = "") -> dict:
    """Overlay ``over`` on ``base``; a key unknown to ``base`` is an error naming it."""
    out = copy.deepcopy(base)
    for key, val in over.items():
        where = f"{path}{key}"
        if path == "" and key in FREE_FORM:
            out[key] = val
        elif key not in base:
            raise CaseError(f"unknown field '{where}' (known here: {', '.join(sorted(base))})")
        elif isinstance(base[key], dict):
            if not isinstance(val, dict):
                raise CaseError(f"field '{where}' = {val!r}: expected a mapping of sub-fields")
            out[key] = _merge(base[key], val, where + ".")
        else:
            out[key] = val
    return out


def _num(case: dict, dotted: str, *, positive: bool = True, allow_zero: bool = False,
         allow_none: bool = False, allow_auto: bool = False) -> None:
    node = case
    *parents, leaf = dotted.split(".")
    for p in parents:
        node = node[p]
    val = node[leaf]
    if val is None and allow_none:
        return
    if isinstance(val, str) and allow_auto and val == "auto":
        return
    expect = "a number"
    if positive:
        expect = "a number >= 0" if allow_zero else "a positive number"
    if allow_auto:
        expect += " or 'auto'"
    if isinstance(val, bool) or not isinstance(val, (int, float)) or not math.isfinite(val):
        raise CaseError(f"field '{dotted}' = {val!r}: expected {expect}")
    if positive and (val < 0 or (val == 0 and not allow_zero)):
        raise CaseError(f"field '{dotted}' = {val!r}: expected {expect}")
    node[leaf] = float(val)


def validate(case: dict) -> dict:
    """Return a validated, default-filled copy of a raw case mapping."""
    if not isinstance(case, dict):
        raise CaseError(f"case = {case!r}: expected a mapping of fields")
    if "name" not in case:
        raise CaseError("field 'name' is missing: expected a short case name such as 'case1'")
    name = case["name"]
    if not isinstance(name, str) or not name or any(c in name for c in "/\\ "):
        raise CaseError(f"field 'name' = {name!r}: expected a non-empty name without spaces or slashes")
    c = _merge(DEFAULTS, case)
    c["name"] = name

    if c["dimension"] not in (2, 3) or isinstance(c["dimension"], bool):
        raise CaseError(f"field 'dimension' = {c['dimension']!r}: expected 2 or 3")
    _num(c, "gravity_m_s2", allow_zero=True)
    _num(c, "fluid.density_kg_m3")
    _num(c, "fluid.kinematic_viscosity_m2_s", allow_none=True)
    _num(c, "droplet.radius_m")
    _num(c, "droplet.velocity_m_s", allow_none=True, allow_zero=True)
    _num(c, "droplet.oxide_thickness_over_spacing")
    _num(c, "droplet.center_x_m", positive=False)
    if not isinstance(c["droplet"]["oxide_layer"], bool):
        raise CaseError(f"field 'droplet.oxide_layer' = {c['droplet']['oxide_layer']!r}: expected true or false")
    if not isinstance(c["droplet"]["collision"], bool):
        raise CaseError(f"field 'droplet.collision' = {c['droplet']['collision']!r}: expected true (two droplets "
                        "colliding head-on) or false (one droplet onto the substrate)")
    _num(c, "numbers.Re", allow_none=True)
    _num(c, "numbers.Fr", allow_none=True)
    if c["numbers"]["reference_length"] not in REFERENCE_LENGTHS:
        raise CaseError(f"field 'numbers.reference_length' = {c['numbers']['reference_length']!r}: "
                        f"expected one of {', '.join(REFERENCE_LENGTHS)}")
    # impact speed: exactly one of droplet.velocity_m_s and numbers.Fr
    v_given = c["droplet"]["velocity_m_s"] is not None
    fr_given = c["numbers"]["Fr"] is not None
    if v_given == fr_given:
        raise CaseError("fields 'droplet.velocity_m_s' and 'numbers.Fr': expected exactly one of them "
                        f"(got velocity={c['droplet']['velocity_m_s']!r}, Fr={c['numbers']['Fr']!r})")
    nu_given = c["fluid"]["kinematic_viscosity_m2_s"] is not None
    re_given = c["numbers"]["Re"] is not None
    if nu_given == re_given:
        raise CaseError("fields 'fluid.kinematic_viscosity_m2_s' and 'numbers.Re': expected exactly one of them "
                        f"(got viscosity={c['fluid']['kinematic_viscosity_m2_s']!r}, Re={c['numbers']['Re']!r})")
    if fr_given and c["gravity_m_s2"] == 0:
        raise CaseError("field 'numbers.Fr' given with 'gravity_m_s2' = 0: Fr = g L / V0^2 needs gravity; "
                        "give droplet.velocity_m_s instead")

    _num(c, "resolution.spacing_m")
    _num(c, "resolution.smoothing_length_over_spacing")
    r, dx = c["droplet"]["radius_m"], c["resolution"]["spacing_m"]
    if r / dx < 4:
        raise CaseError(f"field 'resolution.spacing_m' = {dx!r}: expected at most a quarter of the droplet "
                        f"radius ({r / 4:g} m) so the droplet has at least 4 particles across its radius")
    if (r / dx) ** c["dimension"] * math.pi > 5e6:
        raise CaseError(f"field 'resolution.spacing_m' = {dx!r}: more than 5 million droplet particles; "
                        "expected a coarser spacing for this machine")

    if c["sph"]["style"] not in STYLES:
        raise CaseError(f"field 'sph.style' = {c['sph']['style']!r}: expected one of {', '.join(STYLES)}")
    if c["sph"]["kernel"] not in KERNELS:
        raise CaseError(f"field 'sph.kernel' = {c['sph']['kernel']!r}: expected one of {', '.join(KERNELS)}")
    if c["sph"]["eos"] not in EOS:
        raise CaseError(f"field 'sph.eos' = {c['sph']['eos']!r}: expected one of {', '.join(EOS)}")
    for key, allowed in (("viscosity", VISCOSITIES), ("density", DENSITIES)):
        if c["sph"][key] not in allowed:
            raise CaseError(f"field 'sph.{key}' = {c['sph'][key]!r}: expected one of {', '.join(allowed)}")
    _num(c, "sph.delta", allow_zero=True)
    _num(c, "sph.alpha", allow_zero=True)
    _num(c, "sph.pressure_floor_Pa", positive=False, allow_none=True)
    _num(c, "sph.cavitation_pressure_Pa", positive=False, allow_none=True)
    if c["sph"]["cavitation_pressure_Pa"] is not None and c["sph"]["pressure_floor_Pa"] is not None:
        raise CaseError(f"field 'sph.cavitation_pressure_Pa' = {c['sph']['cavitation_pressure_Pa']!r} with "
                        f"sph.pressure_floor_Pa = {c['sph']['pressure_floor_Pa']!r}: the cavitation pressure is "
                        "the pressure floor (and a density floor); expected only one of the two")
    if c["sph"]["cavitation_pressure_Pa"] is not None and c["sph"]["style"] != "wcsph":
        raise CaseError(f"field 'sph.cavitation_pressure_Pa' = {c['sph']['cavitation_pressure_Pa']!r} with sph.style "
                        f"{c['sph']['style']!r}: cavitation is the plugin's sph/wcsph keyword; expected null with the "
                        "stock styles")
    _num(c, "sph.tensile_correction", allow_zero=True)
    _num(c, "sph.shifting", allow_zero=True)
    if c["sph"]["shifting"] > 0 and c["sph"]["style"] != "wcsph":
        raise CaseError(f"field 'sph.shifting' = {c['sph']['shifting']!r} with sph.style "
                        f"{c['sph']['style']!r}: particle shifting is the plugin's fix sph/shift, which needs "
                        "sph.style: wcsph; expected 0 (off) with the stock styles")
    _num(c, "sph.kernel_support_over_h")
    _num(c, "sph.sound_speed_m_s", allow_auto=True)
    _num(c, "sph.density_variation_target")
    if not 0 < c["sph"]["density_variation_target"] < 0.2:
        raise CaseError(f"field 'sph.density_variation_target' = {c['sph']['density_variation_target']!r}: "
                        "expected a fraction between 0 and 0.2 (weakly compressible SPH)")

    sub = c["substrate"]
    if sub["kind"] not in ("smooth", "rough"):
        raise CaseError(f"field 'substrate.kind' = {sub['kind']!r}: expected smooth or rough")
    if sub["kind"] == "rough":
        if sub["profile"] not in PROFILES:
            raise CaseError(f"field 'substrate.profile' = {sub['profile']!r}: expected one of {', '.join(PROFILES)} "
                            "for a rough substrate")
        _num(c, "substrate.Ra_m")
        _num(c, "substrate.wavelength_m")
        if sub["wavelength_m"] < 4 * dx:
            raise CaseError(f"field 'substrate.wavelength_m' = {sub['wavelength_m']!r}: expected at least "
                            f"4 particle spacings ({4 * dx:g} m) so the profile is resolved")
    else:
        for key in ("profile", "Ra_m", "wavelength_m"):
            if sub[key] is not None:
                raise CaseError(f"field 'substrate.{key}' = {sub[key]!r}: only a rough substrate takes it "
                                "(set substrate.kind: rough, or remove the field)")

    if c["dimension"] == 3:
        if sub["kind"] != "smooth":
            raise CaseError(f"field 'substrate.kind' = {sub['kind']!r} with dimension 3: expected smooth "
                            "(rough substrates are 2D profiles)")
        if c["more_droplets"]:
            raise CaseError("field 'more_droplets' with dimension 3: several droplets are 2D only")
        if c["droplet"]["collision"]:
            raise CaseError("field 'droplet.collision' = True with dimension 3: expected false (the colliding "
                            "pair is 2D only)")
    if c["droplet"]["collision"] and c["more_droplets"]:
        raise CaseError("field 'droplet.collision' = True with more_droplets: expected one of them (a colliding "
                        "pair, or droplets inserted during the run)")

    if c["wall"]["slip"] not in ("free", "no-slip"):
        raise CaseError(f"field 'wall.slip' = {c['wall']['slip']!r}: expected free or no-slip")
    if c["wall"]["slip"] == "no-slip" and c["sph"]["style"] != "wcsph":
        raise CaseError(f"field 'wall.slip' = 'no-slip' with sph.style = {c['sph']['style']!r}: "
                        "a no-slip substrate needs sph.style: wcsph")
    _num(c, "wall.D_m2_s2", allow_auto=True)
    _num(c, "wall.r0_over_spacing")
    _num(c, "wall.particle_spacing_over_spacing")
    _num(c, "wall.thickness_over_spacing")
    if c["wall"]["particle_spacing_over_spacing"] > c["wall"]["r0_over_spacing"]:
        raise CaseError(f"field 'wall.particle_spacing_over_spacing' = {c['wall']['particle_spacing_over_spacing']!r}: "
                        "expected at most wall.r0_over_spacing, or liquid slips between wall particles")

    _num(c, "time.end_s")
    _num(c, "time.dt_s", allow_auto=True)
    _num(c, "time.output_every_s")
    if not isinstance(c["time"]["adapt_dt"], bool):
        raise CaseError(f"field 'time.adapt_dt' = {c['time']['adapt_dt']!r}: expected true or false")
    _num(c, "time.max_move_over_h")
    if not isinstance(c["time"]["force_dt"], bool):
        raise CaseError(f"field 'time.force_dt' = {c['time']['force_dt']!r}: expected true or false")
    snaps = c["time"]["snapshot_ms"]
    # times past time.end_s are allowed (a shortened run keeps its case's list); figures skip them
    if not isinstance(snaps, list) or not snaps or not all(
            isinstance(s, (int, float)) and not isinstance(s, bool) and s >= 0 for s in snaps):
        raise CaseError(f"field 'time.snapshot_ms' = {snaps!r}: expected a non-empty list of times in ms (>= 0)")
    c["time"]["snapshot_ms"] = [float(s) for s in snaps]
    if c["time"]["output_every_s"] > c["time"]["end_s"]:
        raise CaseError(f"field 'time.output_every_s' = {c['time']['output_every_s']!r}: expected at most "
                        f"time.end_s ({c['time']['end_s']!r})")

    _num(c, "domain.half_width_m")
    _num(c, "domain.height_m")
    if c["droplet"]["collision"]:
        # the pair's outer edges are 2R + dx/2 from its centre: keep half a radius beyond them
        reach = 2.5 * r + 0.5 * dx + abs(c["droplet"]["center_x_m"])
        if c["domain"]["half_width_m"] < reach:
            raise CaseError(f"field 'domain.half_width_m' = {c['domain']['half_width_m']!r} with droplet.collision: "
                            f"expected at least half a droplet radius beyond the outer edges of the two droplets "
                            f"({reach:g} m)")
        need = 3 * r + (c["wall"]["r0_over_spacing"] + 2) * dx
        if c["domain"]["height_m"] < need:
            raise CaseError(f"field 'domain.height_m' = {c['domain']['height_m']!r} with droplet.collision: expected "
                            f"at least {need:g} m (the droplets start a radius above the wall's standoff, and their "
                            "top needs 2 spacings of room)")
    if c["domain"]["half_width_m"] < 1.5 * r + abs(c["droplet"]["center_x_m"]):
        raise CaseError(f"field 'domain.half_width_m' = {c['domain']['half_width_m']!r}: expected at least "
                        f"1.5 droplet radii beyond the impact point ({1.5 * r + abs(c['droplet']['center_x_m']):g} m)")
    if c["domain"]["height_m"] < 2.2 * r:
        raise CaseError(f"field 'domain.height_m' = {c['domain']['height_m']!r}: expected at least 2.2 droplet "
                        f"radii ({2.2 * r:g} m) to hold the droplet")
    _num(c, "limits.max_density_variation")
    if c["thermal"] is not None:
        c["thermal"] = validate_thermal(c["thermal"], c)
    c["more_droplets"] = validate_more_droplets(c["more_droplets"], c)
    if not isinstance(c["paper"], dict):
        raise CaseError(f"field 'paper' = {c['paper']!r}: expected a mapping of reference values")
    return c


def validate_thermal(raw: Any, case: dict) -> dict:
    if not isinstance(raw, dict):
        raise CaseError(f"field 'thermal' = {raw!r}: expected a mapping of thermal fields, or null")
    t = _merge(THERMAL_DEFAULTS, raw, "thermal.")
    if t["mode"] not in ("front", "enthalpy"):
        raise CaseError(f"field 'thermal.mode' = {t['mode']!r}: expected front or enthalpy")
    if t["substrate"] not in ("fixed", "conducting"):
        raise CaseError(f"field 'thermal.substrate' = {t['substrate']!r}: expected fixed or conducting")
    if t["substrate"] == "conducting" and t["mode"] != "enthalpy":
        raise CaseError("field 'thermal.substrate' = 'conducting' with thermal.mode = 'front': the paper's "
                        "front capture has no heat conduction; use thermal.mode: enthalpy")
    holder = {"thermal": t}
    for key in ("T_melt_K", "latent_J_kg", "cp_J_kgK", "k_liquid_W_mK", "k_solid_W_mK", "T_initial_K",
                "T_substrate_K"):
        if t[key] is None:
            raise CaseError(f"field 'thermal.{key}' is missing: expected a positive number")
        _num(holder, f"thermal.{key}")
    for key, fallback in (("k_substrate_W_mK", "k_solid_W_mK"), ("substrate_cp_J_kgK", "cp_J_kgK")):
        if t[key] is None:
            t[key] = t[fallback]
        _num(holder, f"thermal.{key}")
    if t["T_substrate_K"] >= t["T_melt_K"]:
        raise CaseError(f"field 'thermal.T_substrate_K' = {t['T_substrate_K']!r}: expected below "
                        f"thermal.T_melt_K ({t['T_melt_K']!r}) or nothing solidifies")
    if t["T_initial_K"] < t["T_melt_K"]:
        raise CaseError(f"field 'thermal.T_initial_K' = {t['T_initial_K']!r}: expected at least thermal.T_melt_K "
                        f"({t['T_melt_K']!r}): the droplet arrives molten")
    if case["wall"]["slip"] != "no-slip":
        raise CaseError("field 'wall.slip' = 'free' with a thermal section: solidifying cases need wall.slip: no-slip "
                        "(the solid is substrate to the liquid)")
    if case["sph"]["style"] != "wcsph":
        raise CaseError(f"field 'sph.style' = {case['sph']['style']!r} with a thermal section: solidification "
                        "needs sph.style: wcsph (the plugin)")
    if not isinstance(t["stop_when_solid"], bool):
        raise CaseError(f"field 'thermal.stop_when_solid' = {t['stop_when_solid']!r}: expected true or false")
    return t


def validate_more_droplets(raw: Any, case: dict) -> list[dict]:
    if not isinstance(raw, list):
        raise CaseError(f"field 'more_droplets' = {raw!r}: expected a list of droplets")
    out, last = [], 0.0
    R, W = case["droplet"]["radius_m"], case["domain"]["half_width_m"]
    for k, d in enumerate(raw):
        where = f"more_droplets[{k}]"
        if not isinstance(d, dict) or set(d) - {"center_x_m", "release_s", "bottom_height_m"}:
            raise CaseError(f"field '{where}' = {d!r}: expected a mapping of center_x_m, release_s, bottom_height_m")
        holder = {"d": {"center_x_m": d.get("center_x_m", 0.0), "release_s": d.get("release_s"),
                        "bottom_height_m": d.get("bottom_height_m")}}
        _num(holder, "d.center_x_m", positive=False)
        _num(holder, "d.release_s")
        _num(holder, "d.bottom_height_m")
        e = holder["d"]
        if e["release_s"] < last:
            raise CaseError(f"field '{where}.release_s' = {e['release_s']!r}: expected at least the previous "
                            f"droplet's release ({last!r} s)")
        if e["release_s"] >= case["time"]["end_s"]:
            raise CaseError(f"field '{where}.release_s' = {e['release_s']!r}: expected before time.end_s "
                            f"({case['time']['end_s']!r})")
        if abs(e["center_x_m"]) + 1.5 * R > W:
            raise CaseError(f"field '{where}.center_x_m' = {e['center_x_m']!r}: expected within domain.half_width_m "
                            f"less 1.5 radii ({W - 1.5 * R:g} m)")
        if e["bottom_height_m"] + 2 * R + 2 * case["resolution"]["spacing_m"] > case["domain"]["height_m"]:
            raise CaseError(f"field '{where}.bottom_height_m' = {e['bottom_height_m']!r}: the droplet does not fit "
                            f"under domain.height_m ({case['domain']['height_m']!r})")
        last = e["release_s"]
        out.append(e)
    return out


def set_override(raw: dict, assignment: str) -> None:
    """Apply a ``dotted.key=value`` override (value parsed as YAML) to a raw case mapping."""
    if "=" not in assignment:
        raise CaseError(f"override {assignment!r}: expected the form field.sub=value")
    key, text = assignment.split("=", 1)
    try:
        value = yaml.load(text, Loader=_Loader)
    except yaml.YAMLError as exc:
        raise CaseError(f"override {assignment!r}: the value is not valid YAML ({exc})") from None
    node = raw
    parts = key.strip().split(".")
    for p in parts[:-1]:
        node = node.setdefault(p, {})
        if not isinstance(node, dict):
            raise CaseError(f"override {assignment!r}: '{p}' is not a mapping")
    node[parts[-1]] = value


def load(path: str | Path, overrides: list[str] | None = None) -> dict:
    """Load, override and validate a case file."""
    path = Path(path)
    if not path.is_file():
        raise CaseError(f"case file {str(path)!r} does not exist: expected a YAML file such as inputs/case1.yaml")
    try:
        raw = yaml.load(path.read_text(), Loader=_Loader)
    except yaml.YAMLError as exc:
        raise CaseError(f"case file {str(path)!r} is not valid YAML: {exc}") from None
    if not isinstance(raw, dict):
        raise CaseError(f"case file {str(path)!r}: expected a mapping of fields at the top level")
    for ov in overrides or []:
        set_override(raw, ov)
    return validate(raw)
