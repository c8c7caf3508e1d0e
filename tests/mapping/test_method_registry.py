"""A mapping method is a class registered by name: the Mapper and the command line take it."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.cli.parser import build_parser
from synergy_kin.mapping import MappingMethod, MappingState, method_names, register_method


@register_method
class CentroidFollow(MappingMethod):
    """A toy method: every robot point moves as k_sc times the human points' centroid."""

    name = "test_centroid_follow"
    options = ("gain",)

    def __init__(self, human, robot, rotation, gain: float = 1.0) -> None:  # noqa: ANN001
        super().__init__(human, robot, rotation)
        self.gain = float(gain)

    def velocity_map(self, state: MappingState) -> np.ndarray:
        n_h, n_r = self.human.n_points, self.robot.n_points
        mean = np.kron(np.ones((1, n_h)) / n_h, self.rotation) @ state.J_h
        return self.gain * state.k_sc * np.tile(mean, (n_r, 1))


def test_a_registered_method_runs_through_the_mapper():
    human, robot = sk.load_hand("paradigmatic"), sk.load_hand("modular")
    assert "test_centroid_follow" in method_names()
    mapper = sk.Mapper(human, robot, "test_centroid_follow", "dls", gain=2.0)
    assert isinstance(mapper.method, CentroidFollow) and mapper.method.gain == 2.0
    zdot = np.zeros(mapper.nz)
    zdot[0] = 1.0
    st = mapper.state()
    target = mapper.method.robot_target(st, mapper.S_h @ zdot).reshape(-1, 3)
    np.testing.assert_allclose(target, target[:1].repeat(len(target), axis=0))  # all alike
    S_r = mapper.synergy_matrix()
    assert S_r.shape == (robot.nq, mapper.nz) and np.all(np.isfinite(S_r))
    traj = mapper.run(zdot, duration=0.05, dt=0.01)
    assert traj.meta["method"] == "test_centroid_follow" and np.all(np.isfinite(traj.q_r))


def test_the_command_line_offers_registered_methods():
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    method = next(a for a in sub.choices["map"]._actions if a.dest == "method")
    assert "test_centroid_follow" in method.choices and "ellipsoid" in method.choices


def test_method_options_go_to_the_method_and_the_rest_to_the_solver():
    human, robot = sk.load_hand("paradigmatic"), sk.load_hand("modular")
    mapper = sk.Mapper(human, robot, "test_centroid_follow", "dls", gain=3.0, damping=0.02)
    assert mapper.method.gain == 3.0 and mapper.solver.damping.damping == 0.02
    with pytest.raises(sk.SolverError, match="bad option"):
        sk.Mapper(human, robot, "ellipsoid", "dls", gain=3.0)  # not an ellipsoid option
    with pytest.raises(sk.MappingError, match="unknown method"):
        sk.Mapper(human, robot, "no_such_method")
