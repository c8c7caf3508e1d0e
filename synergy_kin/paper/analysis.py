"""One hand's grasp of a set-up analysed with a synergy matrix: :func:`analyse_hand_grasp`."""

from __future__ import annotations

from collections.abc import Sequence

from numpy.typing import ArrayLike

from synergy_kin.grasp import GraspAnalysis, analyse_grasp, contact_jacobian
from synergy_kin.hands import Hand
from synergy_kin.paper.parameters import QualityParameters
from synergy_kin.paper.setups import HandGrasp

__all__ = ["analyse_hand_grasp"]


def analyse_hand_grasp(
    grasp: HandGrasp,
    hand: Hand,
    S: ArrayLike,
    synergies: Sequence[int] | None = None,
    params: QualityParameters | None = None,
    contacts: Sequence[int] | None = None,
) -> GraspAnalysis:
    """:func:`synergy_kin.grasp.analyse_grasp` of one hand's grasp with a synergy matrix.

    Parameters
    ----------
    grasp : HandGrasp
    hand : Hand
        The same hand, reference points = ``grasp.points``.
    S : array_like, shape (nq, nz)
        Synergy matrix of this hand (its own, or mapped).
    synergies : sequence of int, optional
        0-based columns of ``S`` to actuate; default all.
    params : QualityParameters, optional
    contacts : sequence of int, optional
        Subset of the grasp's contacts (0-based); default all.

    Returns
    -------
    GraspAnalysis
    """
    params = params or QualityParameters()
    idx = list(range(len(grasp.points))) if contacts is None else [int(i) for i in contacts]
    p, jac = hand.kinematics(grasp.q)
    J = contact_jacobian(jac, idx)
    return analyse_grasp(
        J,
        p[idx],
        grasp.object.center,
        grasp.normals[idx],
        S,
        synergies,
        **params.grasp_kwargs(),
    )
