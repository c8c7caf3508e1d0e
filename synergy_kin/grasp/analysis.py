"""The whole grasp analysis of a synergy subset in one call, and its result bundle."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from numpy.typing import ArrayLike

from synergy_kin.errors import SynergyError
from synergy_kin.grasp._checks import FloatArray, as_array, as_matrix, freeze
from synergy_kin.grasp.contacts import Contacts, hard_finger_contacts
from synergy_kin.grasp.grasp_matrix import grasp_matrix
from synergy_kin.grasp.internal_forces import ForceClosureResult, optimise_internal_forces
from synergy_kin.grasp.quasistatic import QuasistaticMaps, quasistatic_maps
from synergy_kin.grasp.subspaces import (
    RANK_RTOL,
    RigidBodyMotions,
    internal_force_basis,
    rigid_body_motions,
)

__all__ = ["GraspAnalysis", "analyse_grasp"]


@dataclass(frozen=True, eq=False)
class GraspAnalysis:
    """Result of :func:`analyse_grasp`. Arrays are read-only.

    Attributes
    ----------
    contacts : Contacts
    G : ndarray, (6, 3n)
        Grasp matrix.
    J : ndarray, (3n, nq)
        Hand Jacobian at the contacts.
    synergies : tuple of int
        Columns of the full synergy matrix used (0-based).
    maps : QuasistaticMaps
    E : ndarray, (3n, h)
        Controllable internal forces (orthonormal basis of ``range(P)``).
    rigid_body : RigidBodyMotions
        Synergy changes in ``null(P)`` and the rigid motions they produce.
    optimum : ForceClosureResult
        Minimum of the force-closure cost over ``y`` (forces ``-G_K w + E y``).
    """

    contacts: Contacts
    G: FloatArray
    J: FloatArray
    synergies: tuple[int, ...]
    maps: QuasistaticMaps
    E: FloatArray
    rigid_body: RigidBodyMotions
    optimum: ForceClosureResult

    def __post_init__(self) -> None:
        freeze(self, ("G", "J", "E"))

    @property
    def force_closure(self) -> bool:
        """Whether the synergies can achieve force closure (all ``sigma < -k`` at the optimum)."""
        return self.optimum.force_closure

    @property
    def cost(self) -> float:
        """Minimum force-closure cost."""
        return self.optimum.cost


def analyse_grasp(
    J: ArrayLike,
    contacts: ArrayLike,
    center: ArrayLike | None,
    normals: ArrayLike | None,
    S: ArrayLike,
    synergies: Sequence[int] | None = None,
    *,
    Ks: ArrayLike | float = 1.0,
    Kq: ArrayLike | float = 1.0,
    Kz: ArrayLike | float = 1.0,
    mu: float = 0.8,
    fmin: float = 1.0,
    fmax: float = 30.0,
    k: float = 0.01,
    w: ArrayLike | None = None,
    rank_rtol: float = RANK_RTOL,
) -> GraspAnalysis:
    """Grasp analysis for a synergy subset: G, quasistatic maps, E, rigid motions, force closure.

    Parameters
    ----------
    J : array_like, shape (3n, nq)
        Hand Jacobian at the contacts (:func:`contact_jacobian` of ``Hand.kinematics``).
    contacts : array_like, shape (n, 3)
        Contact points, n >= 3 and not collinear.
    center, normals : array_like or None
        Object centre and inward normals; ``None`` for SynGrasp's defaults (mean of contacts,
        unit vectors towards it; see :func:`hard_finger_contacts`).
    S : array_like, shape (nq, nz_all)
        Synergy matrix.
    synergies : sequence of int, optional
        0-based columns of ``S`` to actuate (the paper's synergies {1, 2} are ``[0, 1]``);
        default all.
    Ks, Kq, Kz : float or array_like
        Stiffnesses (see :func:`quasistatic_maps`; ``Kz`` is for the chosen subset).
    mu, fmin, fmax, k : float
        Force-closure parameters (see :func:`force_closure_cost`).
    w : array_like, shape (6,), optional
        External wrench, balanced through ``G_K`` (the stiffness-weighted inverse, equal to the
        pseudo-inverse of ``G`` for isotropic ``Ks``).
    rank_rtol : float
        Rank tolerance for ``E`` and ``null(P)``.

    Returns
    -------
    GraspAnalysis
    """
    c = hard_finger_contacts(contacts, center, normals)
    g = grasp_matrix(c.points, c.center)
    j = as_matrix(J, "contact Jacobian J", rows=3 * c.n)
    s_all = as_array(S, "synergy matrix S", SynergyError)
    if s_all.ndim == 1:
        s_all = s_all.reshape(-1, 1)
    if s_all.ndim != 2:
        raise SynergyError(f"synergy matrix S must be 2-D (joints x synergies), got {s_all.shape}")
    cols = tuple(range(s_all.shape[1])) if synergies is None else tuple(int(i) for i in synergies)
    bad = [i for i in cols if not 0 <= i < s_all.shape[1]]
    if bad or not cols or len(set(cols)) != len(cols):
        raise SynergyError(
            f"synergy indices {list(cols)} must be distinct and within 0..{s_all.shape[1] - 1} "
            "(0-based columns of S)"
        )
    maps = quasistatic_maps(g, j, s_all[:, list(cols)], Ks, Kq, Kz)
    e = internal_force_basis(maps.P, rank_rtol, max_rank=3 * c.n - 6)
    rigid = rigid_body_motions(maps, rank_rtol)
    opt = optimise_internal_forces(
        e, c.normals, mu=mu, fmin=fmin, fmax=fmax, k=k, w=w, G_pinv=maps.G_K
    )
    return GraspAnalysis(c, g, j, cols, maps, e, rigid, opt)
