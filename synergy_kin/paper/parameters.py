"""The parameters of the grasp-quality evaluation: :class:`QualityParameters`.

Grasp parameters are SynGrasp's, not tuned: ``mu = 0.8``, ``fmin = 1 N``, ``fmax = 30 N``,
``k = 0.01 N``, no external wrench, and SynGrasp's unit stiffnesses in its millimetre units
expressed in SI: ``Ks = 1e3 N/m``, ``Kq = Kz = 1e-3 N m/rad`` (see :mod:`synergy_kin.grasp`). The
mapping's inverse ``J_r^#`` is the paper's pseudo-inverse by default (``solver = "pinv"``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

from synergy_kin.errors import MappingError
from synergy_kin.solvers import make_solver

__all__ = ["PARAMETER_DOC", "QualityParameters"]

#: What each field of :class:`QualityParameters` is, in the report's parameter list (the
#: ellipsoid's pad is said with its value: :meth:`QualityParameters.describe`).
PARAMETER_DOC = {
    "mu": "friction coefficient",
    "fmin": "minimum normal contact force [N]",
    "fmax": "maximum contact force [N]",
    "k": "SGVcost penalty margin [N]",
    "Ks": "contact stiffness [N/m] (SynGrasp's 1 N/mm)",
    "Kq": "joint stiffness [N m/rad] (SynGrasp's 1 N mm/rad)",
    "Kz": "synergy stiffness [N m/unit] (SynGrasp's 1 N mm/unit)",
    "solver": "inverse J_r^# of the mapping",
    "ik_solver": "solver placing the contacts on the objects",
    "ik_tol": "placement tolerance [m]",
    "ik_max_iter": "placement iteration cap",
    "face_margin": "cube contacts kept this fraction of the half side inside the face edges",
    "move_object": "placement also solves for the object's pose (not its size)",
    "length_scale": "placement: object translation [m] weighing like 1 rad of joint motion",
}


@dataclass(frozen=True)
class QualityParameters:
    """Every parameter of the grasp-quality evaluation (SI units).

    Attributes
    ----------
    mu : float
        Friction coefficient (SynGrasp's 0.8).
    fmin, fmax : float
        Minimum normal and maximum contact force [N] (SynGrasp's 1 and 30).
    k : float
        Penalty margin of SGVcost [N] (SynGrasp's 0.01).
    Ks : float
        Contact stiffness [N/m]: SynGrasp's unit stiffness in mm, 1 N/mm = 1e3 N/m.
    Kq : float
        Joint stiffness [N m/rad]: SynGrasp's 1 N mm/rad = 1e-3 N m/rad.
    Kz : float
        Synergy stiffness [N m per synergy unit], as ``Kq``.
    solver : str
        Solver of the mapping's ``J_r^#`` (``pinv``, the paper's pseudo-inverse; ``dls``; ``qp``,
        whose synergy matrix is the DLS one).
    ik_solver : str
        Solver that places the contacts on the objects (``dls`` or ``pinv``).
    ik_tol : float
        Placement tolerance [m] on ``max |p* - p|``.
    ik_max_iter : int
        Placement iteration cap.
    face_margin : float
        Cube contacts are kept this fraction of the half side inside the face edges.
    move_object : bool
        Placement solves for the object's pose with the joints (the grasp nearest the start).
    length_scale : float
        Placement: object translation [m] that weighs like one radian of joint motion.
    ellipsoid_pad : float
        The virtual ellipsoid's ``pad`` (:mod:`synergy_kin.mapping.object_mapping`; 0, the
        paper's strains as they are).
    """

    mu: float = 0.8
    fmin: float = 1.0
    fmax: float = 30.0
    k: float = 0.01
    Ks: float = 1e3
    Kq: float = 1e-3
    Kz: float = 1e-3
    solver: str = "pinv"
    ik_solver: str = "dls"
    ik_tol: float = 1e-9
    ik_max_iter: int = 500
    face_margin: float = 0.1
    move_object: bool = True
    length_scale: float = 0.05
    ellipsoid_pad: float = 0.0

    def __post_init__(self) -> None:
        for name in ("mu", "fmin", "fmax", "k", "Ks", "Kq", "Kz", "ik_tol", "length_scale"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise MappingError(f"quality parameter {name} must be a number > 0, got {value!r}")
        if self.fmax <= self.fmin:
            raise MappingError(f"fmax = {self.fmax:g} must exceed fmin = {self.fmin:g}")
        if not 0.0 <= self.face_margin < 1.0:
            raise MappingError(f"face_margin must be in [0, 1), got {self.face_margin!r}")
        # the solver registry knows the names: an unknown one raises its SolverError, which
        # lists them, here rather than at the first mapping
        make_solver(self.solver)
        if self.ik_solver not in ("dls", "pinv"):
            raise MappingError(f"ik_solver must be 'dls' or 'pinv', got {self.ik_solver!r}")
        if not (isinstance(self.ellipsoid_pad, int | float) and self.ellipsoid_pad >= 0.0):
            raise MappingError(f"ellipsoid_pad must be a number >= 0, got {self.ellipsoid_pad!r}")
        if int(self.ik_max_iter) < 1:
            raise MappingError(f"ik_max_iter must be >= 1, got {self.ik_max_iter!r}")

    def grasp_kwargs(self) -> dict[str, float]:
        """Keyword arguments of :func:`synergy_kin.grasp.analyse_grasp`."""
        return {
            "Ks": self.Ks,
            "Kq": self.Kq,
            "Kz": self.Kz,
            "mu": self.mu,
            "fmin": self.fmin,
            "fmax": self.fmax,
            "k": self.k,
        }

    def method_options(self, method: str) -> dict[str, Any]:
        """The mapping method's options of these parameters (the ellipsoid's ``pad``)."""
        return {"pad": self.ellipsoid_pad} if method == "ellipsoid" and self.ellipsoid_pad else {}

    def describe(self) -> list[str]:
        """One line per parameter, ``- name = value: what it means``, as the report lists them."""
        values = self.as_dict().items()
        return [f"- {key} = {value!r}: {self._meaning(key)}" for key, value in values]

    def _meaning(self, key: str) -> str:
        if key != "ellipsoid_pad":
            return PARAMETER_DOC[key]
        if self.ellipsoid_pad == 0.0:
            return "virtual-ellipsoid strain pad: none, the paper's set-up (each strain as it is)"
        return (
            "virtual-ellipsoid strain pad: each strain passed on as the rate of its semi-axis "
            f"padded by {self.ellipsoid_pad:g} times the largest (the paper's set-up: none)"
        )

    def as_dict(self) -> dict[str, Any]:
        """The parameters as a JSON-ready dictionary."""
        return {f.name: getattr(self, f.name) for f in fields(self)}
