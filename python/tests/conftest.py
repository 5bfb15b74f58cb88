import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
# The repository's own copy of the NLvib references (the Rust tests read the same files).
NLVIB = ROOT / "crates" / "hbm" / "tests" / "nlvib"
VESSEL = ROOT / "data" / "reference-vessel"


@pytest.fixture
def nlvib_dir():
    assert NLVIB.is_dir(), f"NLvib reference data missing from the repository: {NLVIB}"
    return NLVIB


@pytest.fixture
def vessel_dir():
    return VESSEL
