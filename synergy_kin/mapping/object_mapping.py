"""The object-based mapping (paper, eq. 9-19): the virtual ellipsoid and the virtual sphere.

The human's virtual object moves and strains as ``v_h = A_h^# J_h q̇_h``; the robot's object is
asked for the same motion, its translation scaled by ``k_sc`` (``K_c``, eq. 14) and translation and
rotation turned into the robot's base frame (R), so its reference points must move as
``ṗ_r = A_r R K_c A_h^# J_h q̇_h``; the solver gives ``q̇_r`` (``J_r^#``).

The ellipsoid's ``pad`` option (default 0, the paper) imposes each strain as the retargeting's
object tracking does (:mod:`synergy_kin.human.tracking`): as the relative rate of a semi-axis
padded by ``pad`` times the largest, ``ε_j s_j / (s_j + pad s_max)``. A nearly thin axis, whose
relative strain swings with every small motion across it, then passes on almost none of it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from synergy_kin._kernels import layout
from synergy_kin._kernels import step as kernels
from synergy_kin.errors import MappingError
from synergy_kin.mapping.method import MappingMethod, register_method
from synergy_kin.objects import object_pinv, object_rates

if TYPE_CHECKING:
    from synergy_kin.hands import Hand
    from synergy_kin.mapping.state import MappingState

__all__ = ["ObjectMapping", "EllipsoidMapping", "SphereMapping"]


class ObjectMapping(MappingMethod):
    """The robot's virtual object follows the human's: ``ṗ_r = A_r R K_c A_h^# J_h q̇_h``.

    Unobservable strains (a flat point set's thickness) are dropped from ``A_h^#`` (see
    :mod:`synergy_kin.objects.matrix`).
    """

    def __init__(self, human: Hand, robot: Hand, rotation: np.ndarray, **options: Any) -> None:
        pad = options.pop("pad", 0.0)
        super().__init__(human, robot, rotation, **options)
        if not (isinstance(pad, int | float) and np.isfinite(pad) and pad >= 0.0):
            raise MappingError(f"pad must be a finite number >= 0, got {pad!r}")
        self.pad = float(pad)
        n_params = layout.SPHERE_PARAMS if self.object_kind == "sphere" else layout.ELLIPSOID_PARAMS
        # R on the translation and rotation rates, strains unchanged
        self.rotation_params = np.eye(n_params)
        t, r = (
            slice(layout.TRANSLATION, layout.TRANSLATION + 3),
            slice(layout.ROTATION, layout.ROTATION + 3),
        )
        self.rotation_params[t, t] = self.rotation_params[r, r] = rotation

    def _params_map(self, state: MappingState) -> np.ndarray:
        """R with the strains padded (see the module docstring): what the parameter rates pass
        through after K_c."""
        if self.pad == 0.0:
            return self.rotation_params
        semi = state.object_h.semi_axes
        out = self.rotation_params.copy()
        strain = np.arange(layout.STRAIN, layout.STRAIN + 3)
        out[strain, strain] = semi / (semi + self.pad * float(semi.max()))
        return out

    def _rotate_scale(self, state: MappingState, rates: np.ndarray) -> np.ndarray:
        """R K_c applied to parameter rates (a vector, or the rows of a matrix)."""
        out = np.array(rates, dtype=float)
        out[layout.TRANSLATION : layout.TRANSLATION + 3] *= state.k_sc
        return self._params_map(state) @ out

    def object_velocity_map(self, state: MappingState) -> np.ndarray:
        """``R K_c A_h^# J_h`` (n_params, nq_h): the robot object's parameter rates per unit
        human joint velocity."""
        A_pinv = object_pinv(state.A_h, state.object_h.param_mask)
        return self._rotate_scale(state, A_pinv) @ state.J_h

    def velocity_map(self, state: MappingState) -> np.ndarray:
        return state.A_r @ self.object_velocity_map(state)

    def robot_target(self, state: MappingState, qdot_h: np.ndarray) -> np.ndarray:
        # vectors only: the per-step path builds no matrix product beyond the Jacobians
        target, ok = kernels.object_target(
            state.J_h,
            qdot_h,
            state.A_h,
            state.object_h.observable,
            state.k_sc,
            self._params_map(state),
            state.A_r,
        )
        if ok:
            return target
        # singular normal equations (e.g. coincident points): the pseudo-inverse
        rates = object_rates(state.A_h, state.object_h.param_mask, state.J_h @ qdot_h)
        return state.A_r @ self._rotate_scale(state, rates)


@register_method
class EllipsoidMapping(ObjectMapping):
    """The paper's virtual ellipsoid: 9 parameters (translation, rotation, 3 strains).

    Option ``pad`` (>= 0, default 0): the strains passed on as the relative rates of semi-axes
    padded by ``pad`` times the largest (see the module docstring; retargeting uses 0.3)."""

    name = "ellipsoid"
    object_kind = "ellipsoid"
    options = ("pad",)


@register_method
class SphereMapping(ObjectMapping):
    """The virtual sphere (T-RO 2013, SynGrasp's ``mapping_A``): 7 parameters (translation,
    rotation, one radial strain)."""

    name = "sphere"
    object_kind = "sphere"
