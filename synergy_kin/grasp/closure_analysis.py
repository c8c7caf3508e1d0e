"""The grasp analysis of a closure's contacts: :func:`closure_jacobian` (the hand Jacobian at
the contacts) and :func:`analyse_closure` (:func:`synergy_kin.grasp.analyse_grasp` on them).

Each contact point is taken as fixed to the link that touched (SynGrasp's contact on the link):
its velocity is the link's at that point. The grasp parameters default to SynGrasp's in SI, as
the paper's tables use them (:class:`synergy_kin.paper.parameters.QualityParameters`): the
compliant synergy model and the force-closure cost over the controllable internal forces.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from synergy_kin._math import skew
from synergy_kin._text import counted
from synergy_kin.errors import GeometryError
from synergy_kin.grasp.analysis import GraspAnalysis, analyse_grasp
from synergy_kin.grasp.closing import Closure
from synergy_kin.grasp.synergy_field import synergy_matrix
from synergy_kin.hands.state import HandState

if TYPE_CHECKING:
    from synergy_kin.hands.hand import Hand

__all__ = ["SYNGRASP_PARAMETERS", "analyse_closure", "closure_jacobian"]

#: SynGrasp's grasp parameters in SI (see :mod:`synergy_kin.grasp`): mu, fmin, fmax [N], k [N],
#: Ks [N/m], Kq, Kz [N m/rad].
SYNGRASP_PARAMETERS: dict[str, float] = {
    "mu": 0.8, "fmin": 1.0, "fmax": 30.0, "k": 0.01, "Ks": 1e3, "Kq": 1e-3, "Kz": 1e-3,
}  # fmt: skip


def closure_jacobian(hand: Hand, closure: Closure) -> np.ndarray:
    """J (3n, nq): the velocities of the contact points, each fixed to its touching link, per
    joint velocity (hand joint order; rows in the hand's base frame, contact by contact)."""
    collision = hand.collision_model()
    names = collision.names
    objects = collision.geometry.geometryObjects
    state = HandState(hand, closure.q)
    model, data = hand.model, state.data
    R, p0 = hand.base_pose
    C = hand.velocity_coupling
    rows = []
    for geometry, point in zip(closure.contacts.geometries, closure.contacts.points, strict=True):
        joint = int(objects[names.index(geometry)].parentJoint)
        if joint == 0:  # the palm of a fixed base: the point does not move
            rows.append(np.zeros((3, hand.nq)))
            continue
        J6 = pin.getJointJacobian(model, data, joint, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        world = R @ point + p0
        lever = world - data.oMi[joint].translation
        # v_point = v_origin + w x (p - o) = v_origin - [p - o]x w
        rows.append(R.T @ ((J6[:3] - skew(lever) @ J6[3:]) @ C))
    return np.vstack(rows) if rows else np.zeros((0, hand.nq))


def analyse_closure(
    hand: Hand,
    closure: Closure,
    synergies: Any,
    columns: Sequence[int] | None = None,
    **parameters: float,
) -> GraspAnalysis:
    """:func:`synergy_kin.grasp.analyse_grasp` of a closure's contacts.

    Parameters
    ----------
    hand
        The hand that closed.
    closure
        Its :func:`~synergy_kin.grasp.closing.close_hand` result (at least 3 contacts, not on
        one line).
    synergies
        S (nq, k) or a :class:`~synergy_kin.SynergyBasis`: the synergies that actuate the grasp.
    columns
        0-based columns of S to actuate; default all.
    **parameters
        ``mu``, ``fmin``, ``fmax``, ``k``, ``Ks``, ``Kq``, ``Kz`` overriding
        :data:`SYNGRASP_PARAMETERS`.

    Returns
    -------
    GraspAnalysis
        With the force-closure verdict and cost, the internal-force basis ``E``.

    Raises
    ------
    GeometryError
        Fewer than 3 contacts (the analysis needs a grasp matrix of rank 6).
    """
    unknown = sorted(set(parameters) - set(SYNGRASP_PARAMETERS))
    if unknown:
        raise GeometryError(
            f"unknown grasp parameters {', '.join(unknown)}; use {', '.join(SYNGRASP_PARAMETERS)}"
        )
    if closure.contacts.n < 3:
        raise GeometryError(
            f"the closure has {counted(closure.contacts.n, 'contact')}; the grasp analysis needs "
            "at least "
            "3 (close on a larger object, or along another direction)"
        )
    S = synergy_matrix(hand, synergies)
    c = closure.contacts
    options = {**SYNGRASP_PARAMETERS, **parameters}
    J = closure_jacobian(hand, closure)
    return analyse_grasp(J, c.points, closure.object.center, c.normals, S, columns, **options)
