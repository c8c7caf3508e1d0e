"""Compiled position-level tracking of a virtual object: where the human object's motion since a
calibration carries the robot's reference points, and the tracking task toward them.

An object's motion from the calibration to now, in the hands' common frame, is the map
``x -> c + M R M0^-1 (x - c0)`` that carries the calibration object (centre c0, shape matrix M0)
onto the current one (c, M): ``M = U diag(s) U^T`` of its axes U and semi-axes s, which does not
depend on the order or the signs of the axes, and ``R`` the rotation that best carries the
calibration points onto the current ones (Kabsch's; the ellipsoid's own axes are undefined when
two semi-axes are equal, the points' rotation never is). :mod:`synergy_kin.human.tracking` checks
the inputs and holds the state.
"""

from __future__ import annotations

import math

import numpy as np

from synergy_kin._kernels.jit import Examples, calls, kernel
from synergy_kin._kernels.linalg import svd_columns
from synergy_kin._kernels.samples import fingertips, generator, readonly, rotation

__all__ = ["kabsch", "shape_matrix", "carried_points", "tracking_task", "usable_points"]


@kernel
def _cross_into(a: np.ndarray, i: int, j: int, k: int) -> None:
    """Column k of ``a`` = column i x column j."""
    a[0, k] = a[1, i] * a[2, j] - a[2, i] * a[1, j]
    a[1, k] = a[2, i] * a[0, j] - a[0, i] * a[2, j]
    a[2, k] = a[0, i] * a[1, j] - a[1, i] * a[0, j]


@kernel
def _complete_second(u: np.ndarray) -> None:
    """Column 1 of ``u`` = a unit vector orthogonal to column 0 (for a zero singular value)."""
    for m in range(3):
        u[m, 1] = 0.0
    k = 0 if abs(u[0, 0]) < 0.9 else 1
    u[k, 1] = 1.0
    dot = u[k, 0]
    for m in range(3):
        u[m, 1] -= dot * u[m, 0]
    norm = math.sqrt(u[0, 1] * u[0, 1] + u[1, 1] * u[1, 1] + u[2, 1] * u[2, 1])
    for m in range(3):
        u[m, 1] /= norm


@kernel
def kabsch(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The rotation R minimising ``sum |R (p_i - p̄) - (q_i - q̄)|²`` for point sets (n, 3)
    (a flat or collinear set: the rotation about its normal or line is completed right-handed)."""
    n = p.shape[0]
    pc, qc = np.zeros(3), np.zeros(3)
    for i in range(n):
        for a in range(3):
            pc[a] += p[i, a] / n
            qc[a] += q[i, a] / n
    h = np.zeros((3, 3))
    for i in range(n):
        for a in range(3):
            for b in range(3):
                h[a, b] += (p[i, a] - pc[a]) * (q[i, b] - qc[b])
    u, s, vt = svd_columns(h)
    v = np.ascontiguousarray(vt.T)
    if s[1] <= 1e-12 * max(s[0], 1e-300):  # collinear: any turn about the line fits
        _complete_second(u)
        _complete_second(v)
    # the third singular vectors from the first two: R is a rotation, never a reflection
    _cross_into(u, 0, 1, 2)
    _cross_into(v, 0, 1, 2)
    r = np.zeros((3, 3))
    for a in range(3):
        for b in range(3):
            r[a, b] = v[a, 0] * u[b, 0] + v[a, 1] * u[b, 1] + v[a, 2] * u[b, 2]
    return r


@kernel
def shape_matrix(axes: np.ndarray, semi: np.ndarray, pad: float, inverse: bool) -> np.ndarray:
    """``U diag(s + pad) U^T`` (or its inverse) of unit axes U (columns) and semi-axes s [m]."""
    m = np.zeros((3, 3))
    for j in range(3):
        d = semi[j] + pad
        if inverse:
            d = 1.0 / d
        for a in range(3):
            for b in range(3):
                m[a, b] += axes[a, j] * d * axes[b, j]
    return m


@kernel
def usable_points(points: np.ndarray, coincident: float) -> bool:
    """Whether points (n, 3) are all finite and spread over more than ``coincident`` [m] along
    some axis (a tracker's glitch puts every point at one place)."""
    spread = 0.0
    for a in range(3):
        low, high = np.inf, -np.inf
        for i in range(points.shape[0]):
            v = points[i, a]
            if not np.isfinite(v):
                return False
            low, high = min(low, v), max(high, v)
        spread = max(spread, high - low)
    return spread >= coincident


@kernel
def carried_points(
    points: np.ndarray,
    center: np.ndarray,
    axes: np.ndarray,
    semi: np.ndarray,
    pad: float,
    calib_points: np.ndarray,
    calib_center: np.ndarray,
    calib_inverse_shape: np.ndarray,
    robot_points: np.ndarray,
    robot_center: np.ndarray,
    scale: float,
    frame: np.ndarray,
    pairs: np.ndarray,
    tip_weight: float,
) -> np.ndarray:
    """The robot's reference points (n_r, 3) [m, its base frame] carried by the human object's
    motion since the calibration, ``C0 + scale (c - c0) + M R M0^-1 (Q0_i - C0)``, plus
    ``tip_weight`` times its paired human point's own motion beyond the object's, at the robot's
    scale: ``scale (P_j - c - M R M0^-1 (P0_j - c0))`` for ``j = pairs[i]`` (none where
    ``pairs[i] < 0``).

    ``points``, ``center``, ``axes``, ``semi``: the human points and object now; ``calib_*``: at
    the calibration (``calib_inverse_shape`` = M0^-1, padded alike); ``robot_points`` (Q0) and
    ``robot_center`` (C0): the robot's then; all in the common frame. ``pad`` [m] is added to
    every semi-axis (see :mod:`synergy_kin.human.tracking`). ``frame``: rows = the common axes in
    the robot's base coordinates.
    """
    rot = kabsch(calib_points, points)
    m = shape_matrix(axes, semi, pad, False)
    f = m @ rot @ calib_inverse_shape
    n = robot_points.shape[0]
    out = np.empty((n, 3))
    common = np.empty(3)
    for i in range(n):
        j = pairs[i]
        for a in range(3):
            acc = robot_center[a] + scale * (center[a] - calib_center[a])
            for b in range(3):
                acc += f[a, b] * (robot_points[i, b] - robot_center[b])
            if j >= 0 and tip_weight != 0.0:
                own = points[j, a] - center[a]
                for b in range(3):
                    own -= f[a, b] * (calib_points[j, b] - calib_center[b])
                acc += tip_weight * scale * own
            common[a] = acc
        for b in range(3):  # to the base frame: frame^T common
            out[i, b] = frame[0, b] * common[0] + frame[1, b] * common[1] + frame[2, b] * common[2]
    return out


@kernel
def tracking_task(
    targets: np.ndarray, points: np.ndarray, J: np.ndarray, center_weight: float, gain: float
) -> tuple[np.ndarray, np.ndarray]:
    """The task ``(J_task, e)`` (3n rows) that moves the reference points (n, 3) toward
    ``targets``, favouring their shape (the points about their mean) over their mean when both
    cannot be had: its least-squares cost is ``sum_i |shape error_i|² + w² |mean error|²`` for
    ``w = center_weight`` (> 0), as rows ``J̄ + a (J_i - J̄)``, ``a = sqrt(n) / w``, so that the
    task is as well conditioned as J (a solver's singularity damping sees no weak direction
    that is only a weight). ``e`` [m] is scaled by ``gain``; ``J`` is (3n, nq)."""
    n, nq = points.shape[0], J.shape[1]
    a = math.sqrt(n) / center_weight
    mean_e = np.zeros(3)
    mean_j = np.zeros((3, nq))
    for i in range(n):
        for d in range(3):
            mean_e[d] += (targets[i, d] - points[i, d]) / n
            for c in range(nq):
                mean_j[d, c] += J[3 * i + d, c] / n
    task = np.empty((3 * n, nq))
    err = np.empty(3 * n)
    for i in range(n):
        for d in range(3):
            r = 3 * i + d
            err[r] = gain * (mean_e[d] + a * (targets[i, d] - points[i, d] - mean_e[d]))
            for c in range(nq):
                task[r, c] = mean_j[d, c] + a * (J[r, c] - mean_j[d, c])
    return task, err


# -- the calls a run makes (synergy_kin._kernels.jit.calls): a retargeting's frames
# (human/retargeter.py, human/tracking.py); points (n, 3) and matrices C-contiguous float64,
# scalars Python floats


@calls(usable_points, runs=("retargeting",))
def _usable_points_calls() -> Examples:
    """``Retargeter``: is a frame's set of human points usable."""
    return [(fingertips(5), 1e-6), (np.zeros((5, 3)), 1e-6)]


@calls(shape_matrix, runs=("retargeting",))
def _shape_matrix_calls() -> Examples:
    """``Calibration``: the inverse shape of the human object at the calibration, from its axes
    and semi-axes (a ``VirtualObject``'s, read-only)."""
    axes, semi = readonly(rotation(1)), readonly(np.array([0.06, 0.03, 0.01]))
    return [(axes, semi, 0.003, True), (axes, semi, 0.0, False)]


def _human_object(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A stand-in of the human object's centre, axes and semi-axes at ``points`` (the lean fit's
    buffer views: writable)."""
    return points.mean(axis=0), rotation(2), np.array([0.07, 0.04, 0.01])


@calls(carried_points, runs=("retargeting",))
def _carried_points_calls() -> Examples:
    """``ObjectTracker.targets``: the human points and object now, the calibration's (its
    padded inverse shape as :func:`shape_matrix` gives it), the robot's points and centre then,
    the scale, the robot's hand frame, each robot point's paired human point (int64, -1:
    none)."""
    rng = generator(7)
    out = []
    for tip_weight, n in ((0.5, 5), (0.0, 4)):
        calib = fingertips(n, 20)
        now = calib @ rotation(3).T + 0.01 + 1e-3 * rng.normal(size=(n, 3))
        center, axes, semi = _human_object(now)
        calib_center, calib_axes, calib_semi = _human_object(calib)
        inverse = calib_axes @ np.diag(1.0 / (calib_semi + 0.002)) @ calib_axes.T
        robot = fingertips(4, 21)
        pairs = np.array([0, 1, -1, n - 1], dtype=np.int64)
        out.append((now, center, axes, semi, 0.002, calib, calib_center, inverse, robot,
                    robot.mean(axis=0), 1.3, rotation(4), pairs, tip_weight))  # fmt: skip
    return out


@calls(tracking_task, runs=("retargeting",))
def _tracking_task_calls() -> Examples:
    """``ObjectTracker.step``: the targets and the robot's points (n, 3), its Jacobian (3n, nq),
    the centre weight and the gain."""
    rng = generator(8)
    points = fingertips(4, 22)
    return [(points + 0.002 * rng.normal(size=(4, 3)), points, rng.normal(size=(12, 16)), 0.3,
             1.0)]  # fmt: skip
