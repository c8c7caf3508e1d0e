"""A step that fails leaves the Mapper as it was; bad durations are refused (review defects)."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.solvers import Solver
from synergy_kin.solvers.solver import Solved


class _Exploding(Solver):
    """A solver whose joint velocity is NaN from its third call on."""

    name = "exploding"

    def __init__(self) -> None:
        self.calls = 0

    def matrix(self, J: np.ndarray, rank: int | None = None) -> np.ndarray:
        return np.linalg.pinv(J)

    def problem(self, J, e, rank=None, damping=None, box=None):  # noqa: ANN001
        self.calls += 1
        out = self.matrix(J) @ e
        return Solved(out * np.nan if self.calls >= 3 else out)


@pytest.fixture(scope="module")
def hands() -> tuple[sk.Hand, sk.Hand]:
    return sk.load_hand("paradigmatic"), sk.load_hand("modular")


def _snapshot(mapper: sk.Mapper) -> dict:
    st = mapper.state()
    return {
        "q_h": mapper.q_h.copy(), "q_r": mapper.q_r.copy(), "z": mapper.z.copy(),
        "time": mapper.time, "center_r": st.object_r.center.copy(), "p_r": st.p_r.copy(),
    }  # fmt: skip


def test_a_non_finite_step_leaves_the_mapper_as_before_it(hands):
    human, robot = hands
    mapper = sk.Mapper(human, robot, "ellipsoid", _Exploding())
    zdot = np.zeros(mapper.nz)
    zdot[:2] = [1.0, 0.5]
    mapper.step(zdot, 0.01)
    mapper.step(zdot, 0.01)
    before = _snapshot(mapper)
    with pytest.raises(sk.ConfigurationError, match="non-finite"):
        mapper.step(zdot, 0.01)
    after = _snapshot(mapper)
    for key, value in before.items():
        np.testing.assert_array_equal(after[key], value, err_msg=key)
    assert np.all(np.isfinite(mapper.q_r))
    # and the mapper goes on from there (the next steps feed finite values to the kernels)
    mapper.solver.calls = -10
    q = mapper.step(zdot, 0.01)
    assert np.all(np.isfinite(q)) and mapper.time == pytest.approx(before["time"] + 0.01)


def test_a_solver_error_leaves_the_mapper_as_before_it(hands):
    human, robot = hands
    mapper = sk.Mapper(human, robot, "ellipsoid", "dls")
    zdot = np.zeros(mapper.nz)
    zdot[0] = 1.0
    mapper.step(zdot, 0.01)
    before = _snapshot(mapper)
    with pytest.raises(sk.MappingError):
        mapper.step(np.full(mapper.nz, np.nan), 0.01)
    after = _snapshot(mapper)
    for key, value in before.items():
        np.testing.assert_array_equal(after[key], value, err_msg=key)


@pytest.mark.parametrize("duration", [-0.1, 0.0, float("nan"), float("inf")])
def test_run_with_a_series_checks_the_duration(hands, duration):
    human, robot = hands
    mapper = sk.Mapper(human, robot, "ellipsoid", "dls")
    series = np.zeros((10, mapper.nz))
    with pytest.raises(sk.MappingError, match="duration"):
        mapper.run(series, duration=duration, dt=0.01)
    assert mapper.time == 0.0
