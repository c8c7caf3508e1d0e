"""Fixtures on the SynGrasp grasp case (grasp_case.py) for the tests of synergy_kin.grasp.

Test modules load them with ``pytest_plugins = ["grasp_fixtures"]`` and never import this module
(pytest rewrites its asserts only when it imports it first). They are not in a conftest.py here:
a second conftest.py would replace the root one in ``sys.modules`` and break
``from conftest import ...``.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SYNGRASP, syngrasp_json
from grasp_case import CASE_FILE, TIPS

import synergy_kin as sk
from synergy_kin import grasp as gr


@pytest.fixture(scope="module")
def ref() -> dict:
    return syngrasp_json(CASE_FILE)


@pytest.fixture(scope="module")
def case(ref) -> dict:
    return ref["case"]


@pytest.fixture(scope="module")
def params(ref) -> dict:
    p = ref["meta"]["parameters"]
    assert p["kq"] == p["kc"] == p["kz"] == 1 and not any(p["w"])
    return {"mu": p["mu"], "fmin": p["fmin"], "fmax": p["fmax"], "k": p["k"]}


@pytest.fixture(scope="module")
def santello() -> np.ndarray:
    path = SYNGRASP / "santello_synergies.csv"
    if not path.is_file():
        pytest.skip(f"Santello synergies not found at {path}")
    s = np.loadtxt(path, delimiter=",", comments="#")
    assert s.shape == (20, 15)
    return s


@pytest.fixture(scope="module")
def hand_grasp(case):
    """Fingertip positions [m] and contact Jacobian [m/rad] of the paradigmatic hand at q."""
    assert case["contact_fingers"] == [1, 2, 3, 4]
    hand = sk.load_hand("paradigmatic", reference_points=TIPS)
    pos, jst = hand.kinematics(np.asarray(case["q"]))
    return pos, gr.contact_jacobian(jst)


