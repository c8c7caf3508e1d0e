"""Human hand motion made from the paradigmatic hand itself: keypoints and joint angles.

No human recording ships with the project. These recordings are the paradigmatic hand moving
(synergy motions, one finger at a time, pinches, power grasps), seen as a hand tracker would see
it: its 21 landmarks (joint origins and tips) in the keypoint frame, scaled to a person's size,
with Gaussian noise and dropped frames (NaN); the matching joint angles come along. They serve
the benchmark (``scripts/bench_retarget.py``), the tests and the README's examples.
"""

from __future__ import annotations

import numpy as np

from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.recording import Recording

__all__ = ["MOTIONS", "motion_angles", "synthetic_recording"]

#: The motions :func:`synthetic_recording` makes.
MOTIONS: tuple[str, ...] = ("synergies", "fingers", "pinch", "power")


def _posture(hand_lower: np.ndarray, hand_upper: np.ndarray, **joints: float) -> np.ndarray:
    """A paradigmatic posture: named joint values [rad], others at the open hand (0, clipped)."""
    from synergy_kin.hands.ranges import open_configuration

    q = open_configuration(hand_lower, hand_upper)
    names = _JOINTS
    for name, value in joints.items():
        q[names.index(name)] = value
    return np.clip(q, hand_lower, hand_upper)


_JOINTS = tuple(
    f"{f}_j{k}" for f in ("thumb", "index", "middle", "ring", "little") for k in (1, 2, 3, 4)
)
_FLEX = {"j2": 1.3, "j3": 1.4, "j4": 1.0}


def motion_angles(motion: str, t: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Joint angles (len(t), 20) [rad] of a motion of the paradigmatic hand."""
    phase = 0.5 - 0.5 * np.cos(
        2.0 * np.pi * t / max(float(t[-1]), 1e-9) * 2.0
    )  # 0 -> 1 -> 0, twice
    if motion == "synergies":
        from synergy_kin.synergies import default_synergies

        basis = default_synergies()
        assert basis.mean is not None
        w = 2.0 * np.pi * t / max(float(t[-1]), 1e-9)
        z = np.column_stack([1.2 * np.sin(w), 0.8 * np.sin(2 * w + 0.7), 0.6 * np.sin(3 * w + 1.9)])
        return np.clip(basis.mean + z @ basis.S[:, :3].T, lower, upper)
    open_q = _posture(lower, upper)
    if motion == "fingers":  # each long finger flexes in turn, then the thumb
        out = np.tile(open_q, (len(t), 1))
        fingers = ("index", "middle", "ring", "little", "thumb")
        slot = np.minimum(
            (t / max(float(t[-1]), 1e-9) * len(fingers)).astype(int), len(fingers) - 1
        )
        local = (t / max(float(t[-1]), 1e-9) * len(fingers)) % 1.0
        bump = np.sin(np.pi * local) ** 2
        for i, finger in enumerate(fingers):
            for k, amount in _FLEX.items():
                j = _JOINTS.index(f"{finger}_{k}")
                out[:, j] = np.where(slot == i, open_q[j] + amount * bump, out[:, j])
        return np.clip(out, lower, upper)
    if motion == "pinch":  # thumb and index meet
        closed = _posture(lower, upper, thumb_j1=-1.0, thumb_j2=1.2, thumb_j3=0.2, thumb_j4=0.5,
                          index_j2=0.9, index_j3=0.7, index_j4=0.4)  # fmt: skip
    elif motion == "power":  # a fist around a handle
        closed = _posture(lower, upper, thumb_j1=-1.2, thumb_j2=1.4, thumb_j3=0.6, thumb_j4=0.8,
                          **{f"{f}_{k}": v for f in ("index", "middle", "ring", "little")
                             for k, v in _FLEX.items()})  # fmt: skip
    else:
        raise ValueError(f"unknown motion {motion!r}; choose one of {', '.join(MOTIONS)}")
    return np.clip(open_q + phase[:, None] * (closed - open_q), lower, upper)


def synthetic_recording(
    motion: str = "synergies",
    seconds: float = 4.0,
    fps: float = 30.0,
    noise: float = 0.002,
    dropped: float = 0.02,
    scale: float = 1.05,
    seed: int = 0,
) -> tuple[Recording, Recording]:
    """A motion of the paradigmatic hand as keypoints and as joint angles.

    Parameters
    ----------
    motion
        One of :data:`MOTIONS`.
    seconds, fps
        Duration [s] and frame rate [1/s].
    noise
        Standard deviation of the Gaussian noise on every keypoint coordinate [m].
    dropped
        Fraction of frames lost (NaN), each frame at random with this probability; when it is
        above zero, at least one frame (never the first) is lost, so that a short recording
        shows a loss too.
    scale
        The person's hand size against the paradigmatic hand's.
    seed
        Of the noise and the dropped frames.

    Returns
    -------
    (keypoints, angles) : Recording, Recording
        The same frames: keypoints (T, 21, 3) [m] in the keypoint frame, with noise and drops;
        joint angles (T, 20) [rad], exact (NaN on the dropped frames too).
    """
    fit = HandFit()
    hand = fit.hand
    t = np.arange(int(round(seconds * fps))) / fps
    angles = motion_angles(motion, t, hand.lower, hand.upper)
    rng = np.random.default_rng(seed)
    keypoints = np.array([fit.landmarks_at(q) @ fit.frame.T for q in angles]) * scale
    keypoints += rng.normal(scale=noise, size=keypoints.shape)
    lost = rng.random(len(t)) < dropped
    lost[0] = False  # the first frame calibrates
    if dropped > 0 and len(t) > 1 and not lost.any():
        # drawn after the others: a recording that already lost frames is the same as before
        lost[rng.integers(1, len(t))] = True
    keypoints[lost] = np.nan
    angles = angles.copy()
    angles[lost] = np.nan
    name = f"synthetic {motion}"
    return Recording("keypoints", keypoints, t, name), Recording("angles", angles, t, name)
