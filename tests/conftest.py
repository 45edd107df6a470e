"""Shared test fixtures. Reference data are read from ``../shared/data`` (never copied into the project)."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SHARED_DATA = ROOT.parent / "shared" / "data"


@pytest.fixture(scope="session")
def shared_data() -> Path:
    if not SHARED_DATA.is_dir():
        pytest.fail(f"reference data folder missing: {SHARED_DATA} (the project expects ../shared beside it)")
    return SHARED_DATA


@pytest.fixture
def rng():
    import numpy as np
    return np.random.default_rng(20261212)
