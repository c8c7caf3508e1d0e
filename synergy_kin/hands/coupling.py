"""Linear joint coupling (URDF ``<mimic>``), owned by the library rather than by Pinocchio.

A follower joint moves as ``q_f = multiplier q_l + offset`` of its leader. Pinocchio's own mimic
support refuses leaders declared after their followers or on another branch of the tree (the
Schunk SVH spreads), so the Pinocchio model is built with every joint independent and the coupling
is applied here: over all movable joints, ``q_all = M q + b`` from the independent joints ``q``,
so configurations, limits and Jacobians (``J_all M``) downstream see the independent joints only.

Chains (a follower of a follower) are resolved to the independent joint at their root, composing
multipliers and offsets; a cycle is an error. A tag that names a joint that does not exist (or a
fixed joint) is warned about and its joint becomes independent. A follower of a joint that a
``root_link`` cut fixes at zero stays at its offset.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from synergy_kin.errors import HandError, HandWarning

__all__ = ["Mimic", "JointCoupling", "build_coupling", "cut_limits"]


@dataclass(frozen=True)
class Mimic:
    """A follower's coupling ``q_f = multiplier q_leader + offset`` [rad or m]."""

    leader: str
    multiplier: float
    offset: float


@dataclass(frozen=True)
class JointCoupling:
    """``q_all = matrix @ q + offset``: every movable joint from the independent ones.

    Attributes
    ----------
    joints
        The movable joints, in declaration order (the rows).
    independent
        The independent joints, in declaration order (the columns): the hand's joint order.
    declared
        Each follower's coupling as the URDF declares it (its direct leader).
    resolved
        Each follower's coupling to an independent joint (chains composed); a follower of a joint
        fixed by a root-link cut has leader ``""`` and multiplier 0.
    matrix, offset
        M (n_all, nq) and b (n_all,).
    """

    joints: tuple[str, ...]
    independent: tuple[str, ...]
    declared: Mapping[str, Mimic]
    resolved: Mapping[str, Mimic]
    matrix: np.ndarray
    offset: np.ndarray

    def expand(self, q: np.ndarray) -> np.ndarray:
        """Values of every movable joint (``joints`` order) from the independent ``q``."""
        return self.matrix @ q + self.offset


def build_coupling(
    movable: Sequence[str],
    tags: Mapping[str, tuple[str, float, float]],
    fixed_at_zero: set[str],
    hand: str,
) -> JointCoupling:
    """The coupling of the movable joints ``movable`` (declaration order) from their mimic tags.

    Parameters
    ----------
    movable
        The hand's movable joints, in declaration order.
    tags
        ``{follower: (leader, multiplier, offset)}`` as the URDF declares them (only followers
        among ``movable``).
    fixed_at_zero
        Joints of the description that exist but are held at zero (cut off by a root link).
    hand
        The hand's name, for messages.
    """
    movable_set = set(movable)
    declared: dict[str, Mimic] = {}
    for follower, (leader, mult, off) in tags.items():
        if leader in movable_set or leader in fixed_at_zero:
            declared[follower] = Mimic(leader, float(mult), float(off))
        else:
            warnings.warn(
                f"{hand}: joint {follower!r} mimics {leader!r}, which is not a movable joint of "
                f"the hand; {follower!r} is made independent (fix the <mimic joint=...> tag)",
                HandWarning,
                stacklevel=3,
            )
    resolved = {f: _resolve(f, declared, fixed_at_zero, hand) for f in declared}
    independent = tuple(j for j in movable if j not in declared)
    column = {name: k for k, name in enumerate(independent)}
    M = np.zeros((len(movable), len(independent)))
    b = np.zeros(len(movable))
    for row, name in enumerate(movable):
        if name in column:
            M[row, column[name]] = 1.0
            continue
        mimic = resolved[name]
        if mimic.leader:
            M[row, column[mimic.leader]] = mimic.multiplier
        b[row] = mimic.offset
    return JointCoupling(tuple(movable), independent, declared, resolved, M, b)


def _resolve(
    follower: str, declared: Mapping[str, Mimic], fixed_at_zero: set[str], hand: str
) -> Mimic:
    """The follower's coupling to the independent joint at the root of its chain."""
    mult, off, chain, joint = 1.0, 0.0, [follower], follower
    while joint in declared:
        step = declared[joint]
        # q_joint = m q_leader + o, so q_follower = mult (m q_leader + o) + off
        mult, off = mult * step.multiplier, mult * step.offset + off
        joint = step.leader
        if joint in chain:
            cycle = " -> ".join([*chain[chain.index(joint) :], joint])
            raise HandError(
                f"{hand}: the mimic joints {cycle} form a cycle; make one of them independent "
                "(remove its <mimic> tag)"
            )
        chain.append(joint)
    if joint in fixed_at_zero:
        return Mimic("", 0.0, off)
    return Mimic(joint, mult, off)


def cut_limits(
    coupling: JointCoupling,
    lower: np.ndarray,
    upper: np.ndarray,
    velocity: np.ndarray,
    hand: str,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Limits of the independent joints, cut so that every follower stays inside its own.

    ``lower``, ``upper`` [rad] and ``velocity`` [rad/s] are per movable joint (``coupling.joints``
    order); the result is per independent joint.
    """
    row = {name: i for i, name in enumerate(coupling.joints)}
    idx = [row[name] for name in coupling.independent]
    lo, hi, vel = lower[idx].copy(), upper[idx].copy(), velocity[idx].copy()
    column = {name: k for k, name in enumerate(coupling.independent)}
    for follower, mimic in coupling.resolved.items():
        f = row[follower]
        if not mimic.leader or mimic.multiplier == 0.0:
            if not lower[f] <= mimic.offset <= upper[f]:
                raise HandError(
                    f"{hand}: joint {follower!r} is held at {mimic.offset:g}, outside its limits "
                    f"[{lower[f]:g}, {upper[f]:g}]; fix its <mimic> offset or its limits"
                )
            continue
        k, m = column[mimic.leader], mimic.multiplier
        a, c = (lower[f] - mimic.offset) / m, (upper[f] - mimic.offset) / m
        lo[k], hi[k] = max(lo[k], min(a, c)), min(hi[k], max(a, c))
        if lo[k] > hi[k]:
            raise HandError(
                f"{hand}: no position of {mimic.leader!r} keeps its follower {follower!r} "
                f"(x{m:g} {mimic.offset:+g}) inside the limits of both; fix the <mimic> tag or "
                "the limits"
            )
        if math.isfinite(velocity[f]) and velocity[f] > 0:
            vel[k] = min(vel[k], velocity[f] / abs(m))
    return lo, hi, vel
