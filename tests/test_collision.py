"""The colliding pair (droplet.collision): validation names field, value and expectation; the scene
has two mirrored droplets one spacing apart moving towards each other along x."""

import numpy as np
import pytest

from sphsplat import config, geometry, physics
from sphsplat.config import CaseError

PAIR = [
    "resolution.spacing_m=1.0e-4",
    "droplet.collision=true",
    "gravity_m_s2=0.0",
    "numbers.Fr=null",
    "droplet.velocity_m_s=0.25",
    "domain.height_m=1.0e-2",
]


@pytest.mark.parametrize(
    "extra, words",
    [
        (["droplet.collision=head-on"], ["droplet.collision", "'head-on'", "true", "false"]),
        (["droplet.collision=1"], ["droplet.collision", "1", "true"]),
        (["domain.half_width_m=2.0e-3"], ["domain.half_width_m", "0.002", "droplet.collision", "0.00255"]),
        (["domain.height_m=3.0e-3"], ["domain.height_m", "0.003", "droplet.collision", "0.0033"]),
        (
            ["more_droplets=[{center_x_m: 0.0, release_s: 0.001, bottom_height_m: 8.0e-4}]"],
            ["droplet.collision", "more_droplets"],
        ),
    ],
)
def test_bad_collision_is_named(case_path, extra, words):
    with pytest.raises(CaseError) as err:
        config.load(case_path("case1"), PAIR + extra)
    for w in words:
        assert w in str(err.value)


def test_collision_is_2d_only(case_path):
    with pytest.raises(CaseError, match=r"droplet.collision.*dimension 3"):
        config.load(case_path("case5"), ["droplet.collision=true"])


def test_default_is_one_droplet(case_path):
    c = config.load(case_path("case1"))
    assert c["droplet"]["collision"] is False
    s = geometry.build_scene(c, physics.derive(c))
    assert "collision" not in s.info


def test_pair_is_mirrored_one_spacing_apart_and_approaching(case_path):
    c = config.load(case_path("case1"), PAIR)
    d = physics.derive(c)
    s = geometry.build_scene(c, d)
    types = geometry.type_map(c)
    fluid = s.types != types["substrate"]
    pos, vel = s.positions[fluid], s.velocities[fluid]
    single = geometry.droplet_particles(c, np.zeros(3), types)[0]
    assert fluid.sum() == 2 * len(single) == s.info["droplet_particles"]
    left, right = pos[:, 0] < 0, pos[:, 0] > 0
    assert left.sum() == right.sum() == len(single)
    # mirror images about x = 0, on the same rows
    lp = pos[left][np.lexsort((pos[left][:, 0], pos[left][:, 1]))]
    rp = pos[right][np.lexsort((-pos[right][:, 0], pos[right][:, 1]))]
    assert np.allclose(lp[:, 0], -rp[:, 0], atol=1e-15) and np.allclose(lp[:, 1], rp[:, 1], atol=1e-15)
    # the closest particles sit at +-dx/2: one spacing apart, as in one lattice
    assert np.min(np.abs(pos[:, 0])) == pytest.approx(0.5e-4)
    # towards each other along x at the impact speed, nothing vertical
    assert np.all(vel[left, 0] == 0.25) and np.all(vel[right, 0] == -0.25) and np.all(vel[:, 1] == 0)
    # a radius above the wall's standoff: the lowest particle at r0 + R above the substrate top
    assert pos[:, 1].min() == pytest.approx(s.info["substrate_top_m"] + d["wall"]["r0_m"] + 1e-3)
    assert s.info["collision"]["velocities_m_s"] == [[0.25, 0.0, 0.0], [-0.25, 0.0, 0.0]]
    # the spread radius is measured from the meeting point, at the pair's centre height
    assert s.droplet_center[0] == 0.0
    assert s.droplet_center[1] == pytest.approx(pos[:, 1].min() - single[:, 1].min())
