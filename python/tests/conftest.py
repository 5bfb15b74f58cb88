import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
# ../shared next to the checkout (CI lays a copy of shared/ beside the clone).
SHARED = pathlib.Path(os.environ.get("SHIPCARGO_SHARED", ROOT.parent / "shared"))
NLVIB = SHARED / "reference" / "nlvib"
VESSEL = ROOT / "data" / "reference-vessel"


@pytest.fixture
def nlvib_dir():
    if not NLVIB.is_dir():
        pytest.skip(f"NLvib reference data not found at {NLVIB}")
    return NLVIB


@pytest.fixture
def vessel_dir():
    return VESSEL
