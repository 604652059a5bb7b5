"""Scene geometry: droplet lattice and oxide skin, substrate particles, roughness."""

import math

import numpy as np
import pytest
from scipy.spatial import cKDTree

from sphsplat import config, geometry, physics
from sphsplat.postproc.metrics import measured_Ra


def scene_of(case_path, name, *overrides):
    c = config.load(case_path(name), list(overrides))
    d = physics.derive(c)
    return c, d, geometry.build_scene(c, d)


def test_droplet_is_a_disc_of_the_right_size(case_path):
    c, d, s = scene_of(case_path, "case1")
    types = geometry.type_map(c)
    drop = s.positions[s.types != types["substrate"]]
    r = np.hypot(drop[:, 0] - s.droplet_center[0], drop[:, 1] - s.droplet_center[1])
    dx, R = 5e-5, 1e-3
    assert r.max() <= R * (1 + 1e-9)
    # lattice disc: the particle count approaches the disc area / dx^2 (Gauss circle error ~ perimeter)
    assert abs(len(drop) - math.pi * R * R / dx**2) < 2 * math.pi * R / dx
    # no particle on the mirror axis (see geometry.droplet_particles)
    assert np.min(np.abs(drop[:, 0] - s.droplet_center[0])) == pytest.approx(dx / 2)


def test_oxide_is_the_outer_layer(case_path):
    c, d, s = scene_of(case_path, "case1")
    types = geometry.type_map(c)
    rel = s.positions[:, :2] - s.droplet_center[:2]
    r = np.hypot(rel[:, 0], rel[:, 1])
    ox = s.types == types["oxide"]
    liq = s.types == types["liquid"]
    assert r[ox].min() > 1e-3 - 5e-5 and r[liq].max() <= 1e-3 - 5e-5 + 1e-12
    # one spacing thick ring: about 2 pi R / dx particles
    assert abs(ox.sum() - 2 * math.pi * 1e-3 / 5e-5) < 0.25 * 2 * math.pi * 1e-3 / 5e-5


def test_no_oxide_type_without_oxide(case_path):
    c, d, s = scene_of(case_path, "case1", "droplet.oxide_layer=false")
    assert geometry.type_map(c) == {"liquid": 1, "substrate": 2}
    assert set(np.unique(s.types)) == {1, 2}


def test_droplet_starts_touching_at_the_standoff(case_path):
    for name in ("case1", "case2"):
        c, d, s = scene_of(case_path, name)
        sub = geometry.type_map(c)["substrate"]
        lowest = s.positions[s.types != sub, 1].min()
        assert lowest == pytest.approx(s.info["substrate_top_m"] + d["wall"]["r0_m"], rel=1e-9)


@pytest.mark.parametrize("name", ["case1", "case2", "case2_ra100"])
def test_substrate_particles_do_not_overlap(case_path, name):
    c, d, s = scene_of(case_path, name)
    wall = s.positions[s.types == geometry.type_map(c)["substrate"], :2]
    dist, _ = cKDTree(wall).query(wall, k=2)
    assert dist[:, 1].min() >= 0.5 * d["wall"]["particle_spacing_m"]


@pytest.mark.parametrize("profile", ["square", "sine", "triangle"])
@pytest.mark.parametrize("ra", [6.25e-5, 1e-4])
def test_generated_roughness_has_the_requested_Ra(case_path, profile, ra):
    """Issue requirement: the particle surface's measured Ra is within 2% of the request."""
    c, d, s = scene_of(
        case_path, "case2", f"substrate.profile={profile}", f"substrate.Ra_m={ra}", "substrate.wavelength_m=4.0e-4"
    )
    assert measured_Ra(s.surface_polyline) == pytest.approx(ra, rel=0.02)
    assert s.info["measured_Ra_m"] == pytest.approx(ra, rel=0.02)


def test_profile_heights_match_amplitudes():
    x = np.linspace(-1e-3, 1e-3, 20001)
    for profile, ra in (("square", 1e-4), ("sine", 1e-4), ("triangle", 1e-4)):
        h = geometry.profile_height(profile, ra, 2.5e-4, x)
        assert np.mean(np.abs(h - h.mean())) == pytest.approx(ra, rel=5e-3)
        assert geometry.profile_height(profile, ra, 2.5e-4, np.array([0.0]))[0] == pytest.approx(h.max())


def test_data_file_round_trip(case_path, tmp_path):
    c, d, s = scene_of(case_path, "case2")
    f = tmp_path / "p.data"
    types = geometry.type_map(c)
    geometry.write_data(s, f, 6980.0, {t: 1.0 for t in types.values()}, len(types))
    text = f.read_text()
    assert f"{len(s.types)} atoms" in text and "Atoms # sph" in text and "Velocities" in text
    atoms = text.split("Atoms # sph")[1].split("Velocities")[0].split()
    cols = np.array(atoms, dtype=float).reshape(-1, 8)
    np.testing.assert_allclose(cols[:, 5:8], s.positions, rtol=0, atol=0)


def test_3d_droplet_is_a_ball_off_the_axis_falling_along_z(case_path):
    c, d, s = scene_of(case_path, "case5")
    types = geometry.type_map(c)
    fluid = s.types != types["substrate"]
    drop = s.positions[fluid]
    rel = drop - s.droplet_center
    dx, R = 1e-4, 1e-3
    assert np.linalg.norm(rel, axis=1).max() <= R * (1 + 1e-9)
    # lattice ball: the count approaches the volume / dx^3 within the surface shell (~ area / dx^2)
    assert abs(len(drop) - 4 / 3 * math.pi * R**3 / dx**3) < 4 * math.pi * R**2 / dx**2
    # no particle on the vertical axis: offset by half a spacing in both horizontal directions
    assert np.min(np.abs(rel[:, 0])) == pytest.approx(dx / 2)
    assert np.min(np.abs(rel[:, 1])) == pytest.approx(dx / 2)
    # z is vertical: the droplet moves down along z at the impact speed, and starts r0 above z = 0
    v = s.velocities[fluid]
    assert np.all(v[:, :2] == 0) and np.allclose(v[:, 2], -d["impact_velocity_m_s"])
    assert drop[:, 2].min() == pytest.approx(d["wall"]["r0_m"])
    # the oxide is the outer spacing of the ball
    r = np.linalg.norm(rel, axis=1)
    ox = s.types[fluid] == types["oxide"]
    assert r[ox].min() > R - dx and r[~ox].max() <= R - dx + 1e-12


def test_3d_substrate_is_a_disc_under_the_droplet(case_path):
    c, d, s = scene_of(case_path, "case5")
    types = geometry.type_map(c)
    wall = s.positions[s.types == types["substrate"]]
    ds, W, dx = d["wall"]["particle_spacing_m"], c["domain"]["half_width_m"], c["resolution"]["spacing_m"]
    assert wall[:, 2].max() == pytest.approx(0.0) and wall[:, 2].min() >= -d["wall"]["thickness_m"] - 1e-12
    rad = np.hypot(wall[:, 0], wall[:, 1])
    assert rad.max() <= W - dx + 1e-12
    # one layer per wall spacing, each the square lattice's points within the disc: the same
    # count in every layer, the disc's area / ds^2 within its rim (about its perimeter / ds)
    layers = np.unique(np.round(wall[:, 2] / ds).astype(int))
    per_layer = len(wall) / len(layers)
    assert all(np.count_nonzero(np.round(wall[:, 2] / ds) == k) == per_layer for k in layers)
    assert abs(per_layer - math.pi * (W - dx) ** 2 / ds**2) < 2 * math.pi * (W - dx) / ds
    # the substrate needs no more particles than the splat it carries: at most 2x the droplet's
    # at the paper's 3D spacing (100 um)
    assert dx == pytest.approx(1e-4) and len(wall) <= 2 * s.info["droplet_particles"]
    # it reaches past the splat's radius at 30 ms (1.93 mm, case 5 at 100 um) by more than a support
    assert rad.max() > 1.93e-3 + d["kernel_support_m"]
    dist, _ = cKDTree(wall).query(wall, k=2)
    assert dist[:, 1].min() == pytest.approx(ds)
    (xlo, xhi), (ylo, yhi), (zlo, zhi) = s.box
    assert (xlo, xhi) == (ylo, yhi) == (-W, W) and zlo < wall[:, 2].min() and zhi == c["domain"]["height_m"]
