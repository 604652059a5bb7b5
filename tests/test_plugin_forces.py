"""Both pair styles against the stored force references (tests/reference/forces_*.yaml, written by
tests/reference/regen_forces.py from sph/wcsph): the forces, drho and desph of every atom and the
pressure (the virial) at step 0 and after a few steps of a 2D and a 3D scene, within the file's
epsilon (its round-off rationale is in the file).  A drift in any force term fails here in seconds.
"""

import sys
from pathlib import Path

import pytest

from sphsplat import plugin

sys.path.insert(0, str(Path(__file__).parent / "reference"))
import regen_forces  # noqa: E402

pytestmark = pytest.mark.lammps


@pytest.mark.parametrize("style", ["sph/wcsph", "sph/wcsph/opt"])
@pytest.mark.parametrize("name", sorted(regen_forces.SCENES))
def test_style_reproduces_the_force_reference(tmp_path, name, style):
    ref = regen_forces.load(name)
    pair = [ln.replace("STYLE", style) for ln in ref["pair"]]
    got = regen_forces.run_scene(regen_forces.SCENES[name], ref["atoms"], pair, str(plugin.build()), tmp_path)
    dev = regen_forces.deviations(ref, got)
    for key, d in dev.items():
        stage = key.split(".")[0]
        assert d <= ref["epsilon"][stage], (key, d, ref["epsilon"][stage])
    # the reference is not trivial: forces, density rates and (with conduction) enthalpy rates
    for stage in ("init", "run"):
        assert max(abs(v) for row in ref[stage]["f"] for v in row) > 0.0
        assert max(abs(v) for v in ref[stage]["drho"]) > 0.0
        assert (max(abs(v) for v in ref[stage]["desph"]) > 0.0) == bool(regen_forces.SCENES[name]["k"])
