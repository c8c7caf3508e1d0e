"""Placing a hand's contacts on an object: :func:`place_points_on_object`, its :class:`Placement`.

From the start configuration and the initial object, Gauss-Newton steps solved by a library
solver drive every contact onto its surface target, the joints clipped to their limits; the
object's pose may be solved for with the joints (the grasp of that object nearest to the start).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from synergy_kin.grasp.objects import GraspObject
from synergy_kin.grasp.surface import surface_targets
from synergy_kin.hands import Hand
from synergy_kin.hands.state import HandState
from synergy_kin.solvers import Solver, make_solver

__all__ = ["Placement", "place_points_on_object"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Placement:
    """Result of :func:`place_points_on_object`.

    Attributes
    ----------
    q : ndarray, (nq,)
        Configuration reached [rad], within the joint limits.
    object : GraspObject
        The object at its final pose (moved only with ``move_object``).
    residual : float
        ``max_i |p*_i - p_i|`` at ``q`` [m].
    iterations : int
        Solver steps taken.
    """

    q: FloatArray
    object: GraspObject
    residual: float
    iterations: int


def place_points_on_object(
    hand: Hand,
    q0: ArrayLike,
    obj: GraspObject,
    faces: Sequence[int] | None = None,
    *,
    margin: float = 0.0,
    solver: str | Solver = "dls",
    tol: float = 1e-9,
    max_iter: int = 500,
    move_object: bool = True,
    length_scale: float = 0.05,
) -> Placement:
    """Drive the hand's reference points onto the object's surface with a library solver.

    Gauss-Newton on the residuals ``e_i = p*_i - p_i`` (``p*_i`` the surface target of point i,
    :func:`synergy_kin.grasp.surface.surface_targets`, recomputed at every step): each step solves
    ``[de/dq, de/dpose] dx = -e`` with the solver (damped least squares by default, rank-aware)
    and clips ``q`` to the joint limits. With ``move_object`` the object's pose (translation, and
    rotation for a box; never its size) is solved for together with the joints, translations
    measured in units of ``length_scale`` so that moving the object by that length weighs like
    one radian of joint motion: the grasp of the object nearest to the start. Without it only the
    joints move.

    Parameters
    ----------
    hand : Hand
        The hand; its reference points are the contacts.
    q0 : array_like, shape (nq,)
        Start configuration [rad] (clipped to the limits).
    obj : GraspObject
        A sphere or a box at its initial pose.
    faces : sequence of int, optional
        Box face of each point; default the nearest face at each step.
    margin : float
        Fraction of the half side that box contacts keep inside the face edges, in [0, 1).
    solver : str or Solver
        A :mod:`synergy_kin.solvers` solver (default DLS).
    tol : float
        Stop when ``max_i |p*_i - p_i| <= tol`` [m].
    max_iter : int
        Iteration cap.
    move_object : bool
        Solve for the object's pose too (default).
    length_scale : float
        Translation unit of the object's pose [m].

    Returns
    -------
    Placement
    """
    slv = make_solver(solver)
    q = hand.clip(hand.as_configuration(np.asarray(q0, dtype=float), what="placement start"))
    nq, n = hand.nq, hand.n_points
    n_pose = (6 if obj.kind == "box" else 3) if move_object else 0
    eye = np.eye(3)
    residual, it = math.inf, 0
    state = HandState(hand, q)
    for it in range(int(max_iter) + 1):
        state.update(q)
        p, J = state.points, state.jacobian
        tgt, d_pt, d_c, d_w = surface_targets(obj, p, faces, margin)
        err = tgt - p
        residual = float(np.linalg.norm(err, axis=1).max())
        if residual <= tol or it == max_iter:
            break
        jac = np.zeros((3 * n, nq + n_pose))
        for i in range(n):
            rows = slice(3 * i, 3 * i + 3)
            jac[rows, :nq] = (d_pt[i] - eye) @ J[rows]
            if n_pose:
                jac[rows, nq : nq + 3] = length_scale * d_c[i]
            if n_pose == 6:
                jac[rows, nq + 3 :] = d_w[i]
        rank = int(np.linalg.matrix_rank(jac))
        # the residual is linear in the step to first order: e + jac dx = 0
        dx = slv.problem(jac, -err.reshape(-1), rank).solve()
        assert dx is not None
        q = hand.clip(q + dx[:nq])
        if n_pose:
            obj = obj.displaced(
                length_scale * dx[nq : nq + 3], dx[nq + 3 :] if n_pose == 6 else None
            )
    return Placement(q, obj, residual, it)
