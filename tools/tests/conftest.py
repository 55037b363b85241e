"""Shared setup of the tools' tests: import paths and the data folder."""
import os
import sys
from pathlib import Path

import pytest

TOOLS = Path(__file__).resolve().parents[1]
REPO = TOOLS.parent
for sub in ("convert", "scenarios", "plot", "batch", "tests"):
    p = str(TOOLS / sub)
    if p not in sys.path:
        sys.path.insert(0, p)


def data_dir() -> Path:
    """$CORMP_DATA_DIR, else ../shared/data beside the repository."""
    env = os.environ.get("CORMP_DATA_DIR")
    return Path(env) if env else (REPO.parent / "shared" / "data")


@pytest.fixture
def us101_dir():
    d = data_dir() / "ngsim-us101-dev"
    if not d.is_dir():
        pytest.skip(f"NGSIM data folder not found: {d} (set CORMP_DATA_DIR to the folder holding ngsim-us101-dev/)")
    return d


@pytest.fixture
def peach_dir():
    d = data_dir() / "ngsim-peachtree"
    if not d.is_dir():
        pytest.skip(f"NGSIM data folder not found: {d} (set CORMP_DATA_DIR to the folder holding ngsim-peachtree/)")
    return d
