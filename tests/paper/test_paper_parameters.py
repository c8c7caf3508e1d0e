"""The parameters of the evaluation: SynGrasp's defaults and their checks."""

from __future__ import annotations

import pytest

import synergy_kin as sk
from synergy_kin.paper import QualityParameters


def test_defaults_are_syngrasps_and_the_grasp_keywords_carry_them():
    params = QualityParameters()
    assert (params.mu, params.fmin, params.fmax, params.k) == (0.8, 1.0, 30.0, 0.01)
    assert params.grasp_kwargs() == {
        "Ks": 1e3,
        "Kq": 1e-3,
        "Kz": 1e-3,
        "mu": 0.8,
        "fmin": 1.0,
        "fmax": 30.0,
        "k": 0.01,
    }
    assert params.as_dict()["solver"] == "pinv"


@pytest.mark.parametrize(
    "changes, error, match",
    [
        ({"mu": 0.0}, sk.MappingError, "mu must be a number > 0"),
        ({"face_margin": 1.0}, sk.MappingError, "face_margin"),
        ({"ik_solver": "qp"}, sk.MappingError, "ik_solver"),
        ({"ik_max_iter": 0}, sk.MappingError, "ik_max_iter"),
        # the solver registry checks the name, with its own error and list of names
        ({"solver": "lsq"}, sk.SolverError, "unknown solver 'lsq'"),
    ],
)
def test_bad_parameters_raise(changes, error, match):
    with pytest.raises(error, match=match):
        QualityParameters(**changes)
