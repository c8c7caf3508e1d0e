"""The rigid-body experiment of Fig. 4: a rigid-body motion of the human grasp, mapped.

The paradigmatic hand moves along a rigid-body motion of its grasp (a constant synergy rate in
the null space of the contact-force map); each mapping drives a robot hand from its grasp, and
the object-centre paths (and rotations) of the robots are compared with the human's.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from synergy_kin.errors import MappingError, SynergyError
from synergy_kin.grasp import rigid_body_motions
from synergy_kin.hands import Hand, load_hand
from synergy_kin.mapping import Mapper
from synergy_kin.objects import fit_ellipsoid
from synergy_kin.paper.analysis import analyse_hand_grasp
from synergy_kin.paper.columns import COLUMN_METHODS
from synergy_kin.paper.common import prepare
from synergy_kin.paper.parameters import QualityParameters
from synergy_kin.paper.setups import HUMAN_CONTACTS, HUMAN_HAND, GraspSetup, grasp_setup

__all__ = ["RigidBodyRun", "RigidBodyResults", "rigid_body_experiment"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class RigidBodyRun:
    """The rigid-body experiment on one robot hand.

    Attributes
    ----------
    robot : str
    setup : GraspSetup
        The sphere set-up whose grasp configurations start the motion.
    human_contacts : tuple of str
        Human contacts of the rigid-body analysis (those paired with the robot's contacts); the
        mapping's human reference points.
    synergy_indices : tuple of int
        0-based synergies used (the first ``3 n - 5`` for n contacts).
    zdot : ndarray, (nz,)
        The constant synergy rate, a basis vector of ``null(P)`` scaled as documented.
    null_dim : int
        Dimension of ``null(P)``.
    force_change : float
        ``|P zdot| / (|P| |zdot|)``: relative contact-force change rate (0 for a rigid motion).
    twist : ndarray, (6,)
        ``V zdot``: first-order human object velocity [m/s] and angular velocity [rad/s] (base).
    t : ndarray, (T,)
        Sample times [s].
    paths : dict of str to ndarray (T, 3)
        Virtual-ellipsoid centre displacement from the start in the common hand frame [m]: ``P``
        the human's, then each mapping's robot.
    rms : dict of str to float
        RMS over the samples of ``|path - paths["P"]|`` [m] per mapping.
    final_error : dict of str to float
        ``|path - paths["P"]|`` at the end [m].
    rms_own_object : dict of str to float
        RMS deviation [m] measured on each method's own virtual objects as the Mapper records
        them: the same as ``rms`` except for VS, whose robot and human *sphere* centres are
        compared (VS imposes the sphere's motion, not the ellipsoid's).
    rotation_rms : dict of str to float
        RMS over the samples of the angle [rad] between the robot's and the human's rotation
        from the start (each the best rigid fit of its reference points, Kabsch, in the common
        hand frame): the part of the rigid motion a centre path cannot show.
    human_nonrigidity : float
        Largest RMS residual [m] of the human contacts from their best rigid fit to the start
        along the run: how rigid the constant-``zdot`` motion stays (exactly rigid only at first
        order, since ``null(P)`` turns as the hand moves).
    limit_excess : dict of str to float
        Largest joint-limit violation along the robot's run [rad] (the pinv and dls solvers do
        not enforce limits); 0 when none.
    """

    robot: str
    setup: GraspSetup
    human_contacts: tuple[str, ...]
    synergy_indices: tuple[int, ...]
    zdot: FloatArray
    null_dim: int
    force_change: float
    twist: FloatArray
    t: FloatArray
    paths: dict[str, FloatArray] = field(repr=False)
    rms: dict[str, float]
    final_error: dict[str, float]
    rms_own_object: dict[str, float]
    rotation_rms: dict[str, float]
    human_nonrigidity: float
    limit_excess: dict[str, float]

    @property
    def travel(self) -> float:
        """Path length of the human object centre [m]."""
        return float(np.linalg.norm(np.diff(self.paths["P"], axis=0), axis=1).sum())


@dataclass(frozen=True, eq=False)
class RigidBodyResults:
    """Fig. 4: one run per robot hand, with the experiment's parameters.

    Attributes
    ----------
    runs : tuple of RigidBodyRun
    solver : str
    duration, dt : float
        Run length and step [s].
    tip_travel : float
        First-order displacement of the fastest human contact over the run [m] (sets |zdot|).
    k_sc : float
        Scaling factor of the mapping (1, as in the paper).
    synergy_name : str
    elapsed : float
        Computation time [s].
    """

    runs: tuple[RigidBodyRun, ...]
    solver: str
    duration: float
    dt: float
    tip_travel: float
    k_sc: float
    synergy_name: str
    elapsed: float

    def run(self, robot: str) -> RigidBodyRun:
        """The run of a robot hand."""
        for r in self.runs:
            if r.robot == robot:
                return r
        raise MappingError(f"no rigid-body run for robot {robot!r}")


def _rigid_fit(p0: FloatArray, p: FloatArray) -> tuple[FloatArray, float]:
    """Best rotation R with ``p ~ R p0 + t`` (Kabsch) and the RMS residual [m]."""
    a = p0 - p0.mean(axis=0)
    b = p - p.mean(axis=0)
    u, _, vt = np.linalg.svd(b.T @ a)
    d = np.sign(np.linalg.det(u @ vt)) or 1.0
    R = u @ np.diag([1.0, 1.0, d]) @ vt
    return R, float(np.sqrt(np.mean(np.sum((a @ R.T - b) ** 2, axis=1))))


def _angle(R: FloatArray) -> float:
    """Rotation angle of a rotation matrix [rad]."""
    return math.acos(float(np.clip(0.5 * (np.trace(R) - 1.0), -1.0, 1.0)))


def _ellipsoid_centres(points: FloatArray) -> FloatArray:
    """Virtual-ellipsoid centre of each sample of reference points (T, n, 3), warm-started."""
    out = np.empty((points.shape[0], 3))
    prev = None
    for i, p in enumerate(points):
        prev = fit_ellipsoid(p, prev)
        out[i] = prev.center
    return out


def rigid_body_experiment(
    *,
    robots: Sequence[str | Hand] = ("modular", "dlr_hit2"),
    synergies: Any = None,
    synergy_name: str | None = None,
    params: QualityParameters | None = None,
    solver: str | None = None,
    methods: Sequence[str] = ("VE", "VS", "JtJ", "F"),
    n_synergies: int | None = None,
    duration: float = 1.0,
    dt: float = 0.01,
    tip_travel: float = 0.01,
    k_sc: float = 1.0,
) -> RigidBodyResults:
    """Fig. 4: map a rigid-body motion of the paradigmatic hand's grasp onto the robots.

    For each robot: the sphere set-up (:func:`grasp_setup`) gives both grasp configurations. The
    human contacts are those paired with the robot's contacts (thumb, index, middle for the
    modular hand; thumb..ring for the DLR/HIT II hand), the synergies the first ``3 n - 5``
    (the fewest whose contact-force map ``P`` has a null space: 4 for 3 contacts, 7 for 4, as in
    the paper). ``zdot`` is the basis vector of ``null(P)`` (:func:`synergy_kin.rigid_body_motions`;
    its largest entry made positive), scaled so that the fastest human contact moves
    ``tip_travel`` over ``duration`` at first order. Every mapping runs from the grasp
    configurations with constant ``zdot`` and the fixed ``k_sc`` (:meth:`synergy_kin.Mapper.run`);
    the virtual-ellipsoid centre of each hand's reference points is recorded as a displacement
    from the start in the common hand frame (``Hand.hand_frame``).

    Parameters
    ----------
    robots : sequence of str or Hand
    synergies, synergy_name
        As :func:`quality_tables`.
    params : QualityParameters, optional
        Grasp and placement parameters (stiffnesses for ``P``; ``solver`` of the mapping).
    solver : str, optional
        Overrides ``params.solver``.
    methods : sequence of str
        Mapped columns to run.
    n_synergies : int, optional
        Synergies to use; default ``3 n - 5``.
    duration, dt : float
        Run length and step [s].
    tip_travel : float
        First-order displacement of the fastest human contact [m].
    k_sc : float
        Scaling factor of the mapping (the paper uses 1).

    Returns
    -------
    RigidBodyResults
    """
    start = time.perf_counter()
    params, human_all, S_all, mean, label = prepare(params, solver, synergies, synergy_name)
    runs = []
    for robot in robots:
        setup = grasp_setup(
            robot,
            "sphere",
            synergies=(S_all, mean),
            synergy_name=label,
            params=params,
            human=load_hand(HUMAN_HAND, reference_points=list(HUMAN_CONTACTS)),
        )
        used = sorted(set(setup.pairs))
        contacts = tuple(setup.human.points[i] for i in used)
        n = len(used)
        nz = 3 * n - 5 if n_synergies is None else int(n_synergies)
        if not 1 <= nz <= S_all.shape[1]:
            raise SynergyError(f"{nz} synergies requested, the basis has {S_all.shape[1]}")
        cols = tuple(range(nz))
        ana = analyse_hand_grasp(setup.human, setup.human_hand, S_all, cols, params, used)
        rb = rigid_body_motions(ana.maps)
        if rb.dz.shape[1] == 0:
            raise MappingError(
                f"the human grasp with {n} contacts and {nz} synergies has no rigid-body motion "
                "(null(P) is empty); use more synergies"
            )
        dz = rb.dz[:, 0].copy()
        if dz[np.argmax(np.abs(dz))] < 0:
            dz = -dz
        tip_speed = (ana.J @ (S_all[:, list(cols)] @ dz)).reshape(-1, 3)
        scale = tip_travel / (duration * float(np.linalg.norm(tip_speed, axis=1).max()))
        zdot = scale * dz
        P = ana.maps.P
        force_change = float(
            np.linalg.norm(P @ zdot) / (np.linalg.norm(P, 2) * np.linalg.norm(zdot))
        )
        twist = ana.maps.V @ zdot

        human = load_hand(HUMAN_HAND, reference_points=list(contacts))
        robot_hand = setup.robot_hand
        paths: dict[str, FloatArray] = {}
        rms: dict[str, float] = {}
        final: dict[str, float] = {}
        excess: dict[str, float] = {}
        own: dict[str, float] = {}
        rot: dict[str, float] = {}
        t = np.zeros(0)
        rot_h: list[FloatArray] = []
        nonrigid = 0.0
        for col in methods:
            mapper = Mapper(
                human,
                robot_hand,
                COLUMN_METHODS[col],
                params.solver,
                S_all[:, list(cols)],
                human_q0=setup.human.q,
                robot_q0=setup.robot.q,
                k_sc=k_sc,
                **params.method_options(COLUMN_METHODS[col]),
            )
            traj = mapper.run(zdot, duration, dt)
            t = traj.t
            if "P" not in paths:
                c_h = _ellipsoid_centres(traj.p_h)
                paths["P"] = (c_h - c_h[0]) @ human.hand_frame.T
                fits = [_rigid_fit(traj.p_h[0], p) for p in traj.p_h]
                rot_h = [human.hand_frame @ R @ human.hand_frame.T for R, _ in fits]
                nonrigid = max(res for _, res in fits)
            rot_r = [
                robot_hand.hand_frame @ _rigid_fit(traj.p_r[0], p)[0] @ robot_hand.hand_frame.T
                for p in traj.p_r
            ]
            angles = [_angle(Rr @ Rh.T) for Rr, Rh in zip(rot_r, rot_h, strict=True)]
            rot[col] = float(np.sqrt(np.mean(np.square(angles))))
            c_r = _ellipsoid_centres(traj.p_r)
            paths[col] = (c_r - c_r[0]) @ robot_hand.hand_frame.T
            dev = np.linalg.norm(paths[col] - paths["P"], axis=1)
            rms[col] = float(np.sqrt(np.mean(dev**2)))
            final[col] = float(dev[-1])
            # the method's own virtual objects (the sphere's for VS), as the Mapper records them
            own_h = (traj.center_h - traj.center_h[0]) @ human.hand_frame.T
            own_r = (traj.center_r - traj.center_r[0]) @ robot_hand.hand_frame.T
            own[col] = float(np.sqrt(np.mean(np.sum((own_r - own_h) ** 2, axis=1))))
            over = np.maximum(traj.q_r - robot_hand.upper, robot_hand.lower - traj.q_r)
            excess[col] = float(max(over.max(), 0.0))
        runs.append(
            RigidBodyRun(
                robot=setup.robot.hand,
                setup=setup,
                human_contacts=contacts,
                synergy_indices=cols,
                zdot=zdot,
                null_dim=int(rb.dz.shape[1]),
                force_change=force_change,
                twist=twist,
                t=t,
                paths=paths,
                rms=rms,
                final_error=final,
                rms_own_object=own,
                rotation_rms=rot,
                human_nonrigidity=float(nonrigid),
                limit_excess=excess,
            )
        )
    return RigidBodyResults(
        runs=tuple(runs),
        solver=params.solver,
        duration=float(duration),
        dt=float(dt),
        tip_travel=float(tip_travel),
        k_sc=float(k_sc),
        synergy_name=label,
        elapsed=time.perf_counter() - start,
    )
