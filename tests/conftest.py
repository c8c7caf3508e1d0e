"""Shared fixtures: the SynGrasp reference data in ../shared (tests using it skip without it)."""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import numpy as np
import pytest

# Helper modules of the test folders that hold asserts or are loaded as plugins: rewritten like
# test modules (they must be registered before a test imports them).
pytest.register_assert_rewrite("objects_cases", "mapping_cases")

ROOT = Path(__file__).resolve().parents[1]
SHARED = Path(os.environ.get("SYNERGY_KIN_SHARED", ROOT.parent / "shared"))
SYNGRASP = SHARED / "syngrasp"
# build-time code (the posture corpus) lives in scripts/, outside the package
sys.path.insert(0, str(ROOT / "scripts"))


def syngrasp_json(name: str) -> dict:
    """Load one SynGrasp reference file, or skip the test when ../shared is absent."""
    path = SYNGRASP / name
    if not path.is_file():
        pytest.skip(f"SynGrasp reference data not found at {path}")
    return json.loads(path.read_text())


def mm(values) -> np.ndarray:
    """SynGrasp millimetres to the project's metres (the conversion lives at the tests' edge)."""
    return np.asarray(values, dtype=float) / 1000.0


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261213)
