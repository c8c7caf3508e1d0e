"""The Mapper (synergy_kin.mapping.mapper): the robot synergy matrix, synergy subsets, unequal
numbers of reference points, bad inputs, a streaming step that allocates nothing large."""

from __future__ import annotations

import numpy as np
import pytest
from mapping_cases import random_synergies

import synergy_kin as sk
from synergy_kin.mapping import Mapper

# the `human` fixture (mapping_cases.py)
pytest_plugins = ["mapping_cases"]


def test_synergy_matrix_is_the_step_velocity(human):
    robot = sk.load_hand("allegro_right")
    mapper = Mapper(human, robot, "ellipsoid", "dls", random_synergies(human.nq, 4))
    zdot = np.array([0.3, -0.2, 0.1, 0.05])
    assert np.allclose(mapper.synergy_matrix() @ zdot, mapper.robot_velocity(zdot, 0.01))
    assert mapper.synergy_matrix().shape == (robot.nq, 4)


def test_synergy_subset_selects_columns(human):
    robot = sk.load_hand("dlr_hit2")
    S = random_synergies(human.nq, 5)
    full = Mapper(human, robot, "ellipsoid", "pinv", S).synergy_matrix()
    sub = Mapper(human, robot, "ellipsoid", "pinv", S, synergy_indices=[1, 3]).synergy_matrix()
    assert np.allclose(sub, full[:, [1, 3]], atol=1e-12)


def test_different_numbers_of_reference_points(human):
    """n_h != n_r: 5 human points onto 3 robot points (and a robot with 2 points)."""
    robot = sk.load_hand("dlr_hit2", reference_points=["thumb_tip", "index_tip", "middle_tip"])
    mapper = Mapper(human, robot, "ellipsoid", "pinv", random_synergies(human.nq, 2))
    st = mapper.state()
    qdot = mapper.robot_velocity([1.0, 0.0], 0.01)
    target = mapper.point_velocity_map() @ mapper.S_h @ np.array([1.0, 0.0])
    assert np.allclose(st.J_r @ qdot, target, atol=1e-10)


# ------------------------------------------------------------------------------- bad inputs


def test_bad_inputs_raise(human):
    robot = sk.load_hand("modular")
    S = random_synergies(human.nq, 2)
    with pytest.raises(sk.MappingError, match="unknown method"):
        Mapper(human, robot, "cartesian", "dls", S)
    with pytest.raises(sk.SolverError, match="unknown solver"):
        Mapper(human, robot, "ellipsoid", "lsq", S)
    with pytest.raises(sk.SynergyError, match="shape"):
        Mapper(human, robot, "ellipsoid", "dls", S[:10])
    with pytest.raises(sk.SynergyError, match="NaN"):
        Mapper(human, robot, "ellipsoid", "dls", np.full_like(S, np.nan))
    mapper = Mapper(human, robot, "ellipsoid", "dls", S)
    with pytest.raises(sk.MappingError, match="zdot has shape"):
        mapper.step([1.0, 2.0, 3.0], 0.01)
    with pytest.raises(sk.MappingError, match="NaN"):
        mapper.step([np.nan, 0.0], 0.01)
    with pytest.raises(sk.MappingError, match="positive"):
        mapper.step([0.0, 0.0], 0.0)
    with pytest.raises(sk.MappingError, match="duration"):
        mapper.run([0.0, 0.0], duration=-1.0, dt=0.01)
    with pytest.raises(sk.ConfigurationError, match="outside the joint limits"):
        Mapper(human, robot, "ellipsoid", "dls", S, robot_q0=robot.upper + 1.0)
    one = sk.load_hand("modular", reference_points=["f1_tip"])
    with pytest.raises(sk.MappingError, match="at least 2"):
        Mapper(human, one, "ellipsoid", "dls", S)


def test_streaming_step_allocates_nothing_large(human):
    """After set-up a control-loop step keeps no memory and allocates only small temporaries."""
    import tracemalloc

    robot = sk.load_hand("allegro_right")
    mapper = Mapper(human, robot, "ellipsoid", "dls", random_synergies(human.nq, 3))
    zdot = np.array([0.2, 0.1, 0.0])
    for _ in range(20):
        mapper.step(zdot, 1e-3)
    tracemalloc.start()
    before = tracemalloc.take_snapshot()
    tracemalloc.reset_peak()
    for _ in range(200):
        mapper.step(zdot, 1e-3)
    _, peak = tracemalloc.get_traced_memory()
    after = tracemalloc.take_snapshot()
    tracemalloc.stop()
    grown = sum(s.size_diff for s in after.compare_to(before, "filename"))
    assert peak < 64 * 1024, f"a step's temporaries peaked at {peak} bytes"
    assert grown < 16 * 1024, f"200 steps kept {grown} bytes"
    # the compiled kernels allocate through numba's runtime, which tracemalloc does not see:
    # every array they allocate in a step must be freed by the next
    from numba.core.runtime import _nrt_python, rtsys

    _nrt_python.memsys_enable_stats()  # what NUMBA_NRT_STATS=1 switches on at start-up
    try:
        start = rtsys.get_allocation_stats()
        for _ in range(200):
            mapper.step(zdot, 1e-3)
        end = rtsys.get_allocation_stats()
    finally:
        _nrt_python.memsys_disable_stats()
    allocated, freed = end.alloc - start.alloc, end.free - start.free
    assert allocated > 0  # the kernels ran
    assert allocated - freed <= 64, f"{allocated - freed} of {allocated} kernel arrays kept"
