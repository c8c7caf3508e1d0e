"""Cases shared by the tests of :mod:`synergy_kin.paper`, each built once per session.

The tests assert invariants only (valid set-ups, consistency with analyse_grasp, the table's
shape and its "-" cells, a rigid zdot, the VE invariant, atomic output), not table values: those
depend on the synergy basis. They use the Santello synergies from ../shared when present, else a
seeded orthonormal basis (then the human starts at its configured start posture).

Plain cached builders rather than fixtures in a ``tests/paper/conftest.py``: a second conftest
module would shadow the root one that the tests import with ``from conftest import ...``. Each
test module wraps the builders it uses in module fixtures.
"""

from __future__ import annotations

import functools

import numpy as np
from conftest import SYNGRASP

from synergy_kin.paper import (
    TABLE_OBJECTS,
    ClosedGrasp,
    GraspSetup,
    PlacedGrasp,
    QualityResults,
    RigidBodyResults,
    closed_quality_tables,
    grasp_setup,
    quality_tables,
    rigid_body_experiment,
)

ROBOTS = ("modular", "dlr_hit2")
SURFACE_TOL = 1e-6  # m: contacts on the object surface


@functools.cache
def basis() -> tuple[np.ndarray, np.ndarray | None]:
    """(S, mean): Santello's when available, else a random orthonormal 20 x 15 basis."""
    s_path = SYNGRASP / "santello_synergies.csv"
    m_path = SYNGRASP / "santello_mean_posture.csv"
    if s_path.is_file() and m_path.is_file():
        S = np.loadtxt(s_path, delimiter=",", comments="#")
        return S, np.loadtxt(m_path, delimiter=",", comments="#")
    q, _ = np.linalg.qr(np.random.default_rng(11).normal(size=(20, 15)))
    return q, None


@functools.cache
def setups() -> dict[tuple[str, str], GraspSetup]:
    """The set-up of every robot and object, with :func:`basis`."""
    return {
        (robot, kind): grasp_setup(robot, kind, synergies=basis(), synergy_name="test basis")
        for robot in ROBOTS
        for kind in TABLE_OBJECTS
    }


@functools.cache
def rigid() -> RigidBodyResults:
    """A short Fig. 4 run (0.05 s) with :func:`basis`."""
    return rigid_body_experiment(synergies=basis(), synergy_name="test basis", duration=0.05)


@functools.cache
def small_results() -> QualityResults[PlacedGrasp]:
    """Table I of the modular hand only, with :func:`basis`."""
    return quality_tables(
        robots=("modular",), objects=("sphere",), synergies=basis(), synergy_name="test basis"
    )


@functools.cache
def closed_results() -> QualityResults[ClosedGrasp]:
    """The closed-grasp tables of every robot and object, with :func:`basis` and :func:`setups`."""
    return closed_quality_tables(synergies=basis(), synergy_name="test basis", setups=setups())
