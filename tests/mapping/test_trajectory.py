"""Runs of a mapping and the trajectories they record (synergy_kin.mapping.recorder, trajectory):
consistent samples, every input form, continuous axes, a QP run that stays inside the limits."""

from __future__ import annotations

import numpy as np
import pytest
from mapping_cases import random_synergies

import synergy_kin as sk
from synergy_kin.mapping import Mapper

# the `human` fixture (mapping_cases.py)
pytest_plugins = ["mapping_cases"]


def test_run_records_consistent_trajectory(human, tmp_path):
    robot = sk.load_hand("modular")
    mapper = Mapper(human, robot, "ellipsoid", "dls", random_synergies(human.nq, 2))
    traj = mapper.run([0.5, 0.0], duration=0.2, dt=0.01)
    assert len(traj) == 21
    assert np.allclose(traj.t, np.arange(21) * 0.01)
    assert np.allclose(traj.z[-1], [0.1, 0.0])
    assert np.allclose(traj.q_h[-1], mapper.human_q0 + mapper.S_h @ np.array([0.1, 0.0]))
    assert np.allclose(traj.p_r[-1], robot.positions(traj.q_r[-1]))
    assert np.allclose(np.diff(traj.q_r, axis=0), traj.qdot_r[:-1] * 0.01)
    path = tmp_path / "t.npz"
    traj.save_npz(path)
    back = sk.Trajectory.load_npz(path)
    assert np.array_equal(back.q_r, traj.q_r) and back.robot_joints == robot.joint_names


def test_run_with_series_and_function_inputs(human):
    robot = sk.load_hand("modular")
    S = random_synergies(human.nq, 2)
    series = np.tile([0.3, 0.1], (10, 1))
    a = Mapper(human, robot, "sphere", "dls", S).run(series, dt=0.01)
    b = Mapper(human, robot, "sphere", "dls", S).run(lambda t: np.array([0.3, 0.1]), 0.1, 0.01)
    c = Mapper(human, robot, "sphere", "dls", S).run([0.3, 0.1], 0.1, 0.01)
    assert np.allclose(a.q_r, c.q_r) and np.allclose(b.q_r, c.q_r)


def test_ellipsoid_axes_stay_continuous_along_a_run(human):
    robot = sk.load_hand("allegro_right")
    traj = Mapper(human, robot, "ellipsoid", "dls", random_synergies(human.nq, 2)).run(
        [1.0, 0.5], duration=0.5, dt=0.01
    )
    for axes in (traj.axes_h, traj.axes_r):
        dots = np.einsum("tij,tij->tj", axes[1:], axes[:-1])
        assert dots.min() > 0.9


@pytest.mark.parametrize("backend", ["daqp", "proxqp"])
def test_qp_run_into_limits_never_leaves_them(human, backend):
    robot = sk.load_hand("allegro_right")
    mapper = Mapper(
        human,
        robot,
        "ellipsoid",
        "qp",
        random_synergies(human.nq, 2),
        human_q0=human.start,
        backend=backend,
    )
    traj = mapper.run([3.0, 1.5], duration=2.0, dt=0.01)
    q = traj.q_r
    assert np.all(q >= robot.lower) and np.all(q <= robot.upper)  # exactly, no tolerance
    at_limit = np.isclose(q, robot.lower, atol=1e-12) | np.isclose(q, robot.upper, atol=1e-12)
    assert at_limit[-1].any(), "the run should have driven some joint into its limit"
    assert np.all(np.abs(traj.qdot_r) <= robot.velocity_limit)


def test_summary_of_a_mapping_run(human):
    robot = sk.load_hand("modular")
    traj = Mapper(human, robot, "ellipsoid", "dls", random_synergies(human.nq, 2)).run(
        [0.5, 0.2], duration=0.1, dt=0.01
    )
    summary = traj.summary()
    assert list(summary) == ["samples", "duration", "q_r_end", "q_h_end", "center_travel_h",
                             "center_travel_r"]  # fmt: skip
    assert summary["samples"] == 11 and summary["duration"] == pytest.approx(0.1)
    assert summary["q_h_end"] == traj.q_h[-1].tolist()
    step = np.linalg.norm(np.diff(traj.center_r, axis=0), axis=1).sum()
    assert summary["center_travel_r"] == pytest.approx(step) and step > 0


@pytest.mark.parametrize("route", ["object", "synergies"])
def test_summary_of_a_retargeting_run_leaves_out_what_it_does_not_hold(route):
    """The object route records no human joints; held frames have no objects (NaN)."""
    import json

    from synergy_kin.human import synthetic_recording

    keypoints, _ = synthetic_recording("pinch", seconds=0.4, dropped=0.0)
    frames = keypoints.frames.copy()
    frames[[3, 4]] = np.nan  # the tracker lost the hand: held frames
    traj = sk.Retargeter("modular", route=route).run(frames, fps=30)
    summary = traj.summary()
    assert ("q_h_end" in summary) == (route == "synergies")
    assert summary["frames_held"] == 2 and summary["samples"] == len(frames)
    assert np.isfinite(summary["center_travel_h"]) and summary["center_travel_h"] > 0
    assert summary["q_r_end"] == traj.q_r[-1].tolist()
    json.loads(json.dumps(summary), parse_constant=lambda c: pytest.fail(f"{c} in the summary"))
