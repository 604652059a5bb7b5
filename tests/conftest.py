from pathlib import Path

import pytest

from sphsplat.resources import inputs_dir

REPO = Path(__file__).resolve().parents[1]
INPUTS = inputs_dir()


@pytest.fixture
def case_path():
    def get(name: str) -> Path:
        return INPUTS / f"{name}.yaml"

    return get


@pytest.fixture(scope="session")
def verify_reference():
    """The verification tolerances and their sources (tests/reference/verify.yaml)."""
    from sphsplat.verify import reference

    return reference.load(REPO / "tests" / "reference" / "verify.yaml")
