"""Jitter and lag of the One-Euro filter on a tracked recording: how its defaults were chosen.

    synergy-kin track --video ../shared/video/human_hand_video.mp4 --no-smoothing --out raw.npz
    python scripts/measure_smoothing.py raw.npz [--grid]

Jitter: the RMS third difference (over consecutive detected frames) of the 20 wrist-frame
keypoints other than the wrist [mm]: a smooth motion has a small one, frame-to-frame noise a large
one; over all frames (fast moves included) and at rest (the quarter of the frames where the hand
moves slowest, by the speed of a centred 9-frame moving average of the raw keypoints). Lag: the
shift [frames] of the peak of the cross-correlation of the thumb-index tip distance, filtered
against raw (parabolic sub-frame peak; > 0: the filtered signal comes later).
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from synergy_kin.human.smoothing import Smoothing, smooth_keypoints

GRID_MIN_CUTOFF = (0.5, 1.0, 2.0, 3.0, 5.0)
GRID_BETA = (0.0, 5.0, 10.0, 20.0, 50.0, 100.0)


def jitter(keypoints: np.ndarray, frames: np.ndarray | None = None) -> float:
    """RMS third difference [mm] of landmarks 1-20 over runs of detected frames (those of the
    boolean mask ``frames``, when given)."""
    d3 = np.diff(keypoints[:, 1:], n=3, axis=0)
    ok = np.isfinite(d3).all(axis=(1, 2))
    if frames is not None:
        ok &= frames[: len(d3)]
    return float(np.sqrt(np.mean(np.sum(d3[ok] ** 2, axis=-1)))) * 1000.0


def at_rest(keypoints: np.ndarray, window: int = 9) -> np.ndarray:
    """The quarter of the frames where the hand moves slowest (a boolean mask): the mean speed of
    landmarks 1-20 from a centred moving average of ``window`` frames."""
    flat = keypoints.reshape(len(keypoints), -1)
    kernel = np.ones(window) / window
    mean = np.stack([np.convolve(c, kernel, mode="same") for c in flat.T], axis=1)
    mean = mean.reshape(keypoints.shape)
    speed = np.linalg.norm(np.diff(mean[:, 1:], axis=0), axis=-1).mean(axis=1)
    speed = np.append(speed, np.inf)
    return speed < np.nanpercentile(speed[np.isfinite(speed)], 25)


def lag(raw: np.ndarray, filtered: np.ndarray, max_lag: int = 15) -> float:
    """The cross-correlation peak [frames] of the thumb-index distance, filtered against raw."""
    a = np.linalg.norm(raw[:, 4] - raw[:, 8], axis=1)
    b = np.linalg.norm(filtered[:, 4] - filtered[:, 8], axis=1)
    ok = np.isfinite(a) & np.isfinite(b)
    a, b = a - a[ok].mean(), b - b[ok].mean()
    a[~ok] = b[~ok] = 0.0
    lags = np.arange(-max_lag, max_lag + 1)
    c = np.array(
        [
            np.dot(a[max(0, -k) : len(a) - max(0, k)], b[max(0, k) : len(b) - max(0, -k)])
            for k in lags
        ]  # fmt: skip
    )
    i = int(np.argmax(c))
    if 0 < i < len(c) - 1:  # the parabola through the peak and its neighbours
        den = c[i - 1] - 2 * c[i] + c[i + 1]
        return float(lags[i] + (0.5 * (c[i - 1] - c[i + 1]) / den if den else 0.0))
    return float(lags[i])


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("recording", help="a track recording (.npz) made with --no-smoothing")
    p.add_argument("--grid", action="store_true", help="a grid of min_cutoff x beta")
    args = p.parse_args(argv)
    with np.load(args.recording) as npz:
        kp, t = npz["keypoints"], npz["t"]
    print(f"{args.recording}: {len(kp)} frames, {int(np.isfinite(kp).all(axis=(1, 2)).sum())} "
          "detected")  # fmt: skip
    rest = at_rest(kp)
    j0, r0 = jitter(kp), jitter(kp, rest)
    print(f"raw: jitter {j0:.3f} mm, at rest {r0:.3f} mm, lag 0 frames")
    settings = (
        [Smoothing(m, b) for m in GRID_MIN_CUTOFF for b in GRID_BETA]
        if args.grid
        else [Smoothing()]
    )
    for s in settings:
        out = smooth_keypoints(kp, t, s)
        j, r = jitter(out), jitter(out, rest)
        print(
            f"min_cutoff {s.min_cutoff:g} Hz, beta {s.beta:g} /m: jitter {j:.3f} mm "
            f"({100 * (j / j0 - 1):+.0f} %), at rest {r:.3f} mm ({100 * (r / r0 - 1):+.0f} %), "
            f"lag {lag(kp, out):.2f} frames"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
