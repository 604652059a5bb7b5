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
