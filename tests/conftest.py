from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
INPUTS = REPO / "inputs"


@pytest.fixture
def case_path():
    def get(name: str) -> Path:
        return INPUTS / f"{name}.yaml"
    return get
