"""The One-Euro filter on tracked keypoints (Casiez, Roussel, Vogel, CHI 2012).

Each of the 63 coordinates is a first-order low-pass filter whose cutoff rises with its speed:

    alpha(f_c, dt) = 1 / (1 + 1 / (2 pi f_c dt))
    dx_hat = alpha(d_cutoff, dt) dx + (1 - alpha) dx_hat_prev,  dx = (x - x_hat_prev) / dt
    f_c = min_cutoff + beta |dx_hat|
    x_hat = alpha(f_c, dt) x + (1 - alpha) x_hat_prev

so a still hand is smoothed at ``min_cutoff`` [Hz] and a moving one follows with little lag
(``beta`` [1/m]: Hz of cutoff per m/s of speed). ``dt`` is the frames' own time step, so dropped
frames are filtered for the time they span. A lost frame (NaN) passes through and resets the
filter: the next hand starts afresh, not from where the last one was. Only the keypoints are
filtered (the image landmarks are for drawing).

The defaults were measured on the shared video (a real right hand, 621 frames at 30 fps, all
detected; MediaPipe's world landmarks in the wrist frame), ``synergy-kin track --no-smoothing``
then ``scripts/measure_smoothing.py --grid``. Jitter: the RMS third difference of landmarks 1-20
over frames [mm], over all frames and at rest (the slowest quarter of the frames); lag: the shift
of the peak of the cross-correlation of the thumb-index tip distance, filtered against raw
[frames]. Raw: jitter 9.75 mm, at rest 2.32 mm. Defaults ``min_cutoff`` 1 Hz, ``beta`` 20 /m:
3.76 mm (-61 %), at rest 0.39 mm (-83 %), lag 0.82 frame (27 ms). Against them: a plain low pass
of the same lag (5 Hz, beta 0) leaves 0.86 mm at rest, twice as much; 1 Hz with beta 0 smooths to
1.10 mm but lags 3.6 frames; beta 50 lags 0.43 frame and leaves 0.50 mm at rest. ``d_cutoff`` is
the paper's 1 Hz.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, replace

import numpy as np

from synergy_kin.errors import ConfigurationError
from synergy_kin.human.frames import Frame

__all__ = [
    "DEFAULT_MIN_CUTOFF",
    "DEFAULT_BETA",
    "DEFAULT_D_CUTOFF",
    "Smoothing",
    "OneEuroFilter",
    "smooth",
    "smooth_keypoints",
]

#: The defaults (measured: see the module docstring): cutoff at rest [Hz], its rise with speed
#: [1/m], the cutoff of the speed's own filter [Hz].
DEFAULT_MIN_CUTOFF = 1.0
DEFAULT_BETA = 20.0
DEFAULT_D_CUTOFF = 1.0


def _alpha(cutoff: np.ndarray | float, dt: float) -> np.ndarray:
    """The smoothing factor of a first-order low pass at ``cutoff`` [Hz] over ``dt`` [s]."""
    r = 2.0 * math.pi * np.asarray(cutoff, dtype=float) * dt
    return r / (r + 1.0)


@dataclass(frozen=True)
class Smoothing:
    """One-Euro settings.

    Attributes
    ----------
    min_cutoff
        Cutoff at rest [Hz] (> 0): lower smooths a still hand more, with more lag.
    beta
        Rise of the cutoff with speed [1/m] (>= 0): higher lags less in fast moves.
    d_cutoff
        Cutoff of the speed's own low pass [Hz] (> 0).
    """

    min_cutoff: float = DEFAULT_MIN_CUTOFF
    beta: float = DEFAULT_BETA
    d_cutoff: float = DEFAULT_D_CUTOFF

    def __post_init__(self) -> None:
        for name, value, positive in (
            ("min_cutoff", self.min_cutoff, True),
            ("beta", self.beta, False),
            ("d_cutoff", self.d_cutoff, True),
        ):
            ok = isinstance(value, (int, float)) and math.isfinite(value)
            if not ok or value < 0 or (positive and value == 0):
                wanted = "> 0 [Hz]" if positive else ">= 0 [1/m]"
                raise ConfigurationError(f"smoothing {name} is {value!r}; give a number {wanted}")

    def filter(self) -> OneEuroFilter:
        """A new filter (its own state) with these settings."""
        return OneEuroFilter(self)


class OneEuroFilter:
    """The One-Euro filter's state over arrays of one shape (e.g. keypoints (21, 3)); see the
    module docstring."""

    def __init__(self, settings: Smoothing | None = None) -> None:
        self.settings = settings if settings is not None else Smoothing()
        self.reset()

    def reset(self) -> None:
        """Forget the past: the next value passes unfiltered and starts the filter."""
        self._x: np.ndarray | None = None
        self._dx: np.ndarray | None = None
        self._t = -math.inf

    def __call__(self, x: np.ndarray, t: float) -> np.ndarray:
        """The filtered value of ``x`` at time ``t`` [s] (later than the last one). A value
        with NaN resets the filter and is returned as it is."""
        x = np.asarray(x, dtype=float)
        if not np.isfinite(x).all():
            self.reset()
            return x.copy()
        if self._x is None or self._dx is None:
            self._x, self._dx, self._t = x.copy(), np.zeros_like(x), float(t)
            return x.copy()
        dt = float(t) - self._t
        if not (math.isfinite(dt) and dt > 0.0):
            raise ConfigurationError(
                f"smoothing: frame time {t} is not after the last one ({self._t}); give "
                "strictly increasing times [s]"
            )
        s = self.settings
        a_d = _alpha(s.d_cutoff, dt)
        self._dx = a_d * ((x - self._x) / dt) + (1.0 - a_d) * self._dx
        a = _alpha(s.min_cutoff + s.beta * np.abs(self._dx), dt)
        self._x = a * x + (1.0 - a) * self._x
        self._t = float(t)
        return self._x.copy()

    def frame(self, frame: Frame) -> Frame:
        """``frame`` with its keypoints filtered (a lost frame resets the filter)."""
        if not frame.detected:
            self.reset()
            return frame
        return replace(frame, keypoints=self(frame.keypoints, frame.t))


def smooth(frames: Iterable[Frame], settings: Smoothing | None = None) -> Iterator[Frame]:
    """The frames with their keypoints filtered (see the module docstring)."""
    f = OneEuroFilter(settings)
    for frame in frames:
        yield f.frame(frame)


def smooth_keypoints(
    keypoints: np.ndarray, t: np.ndarray, settings: Smoothing | None = None
) -> np.ndarray:
    """A recording's keypoints (T, ...) at times ``t`` (T,) [s], filtered; a frame with NaN
    resets the filter and stays as it is."""
    arr = np.asarray(keypoints, dtype=float)
    times = np.asarray(t, dtype=float).reshape(-1)
    if times.shape != arr.shape[:1]:
        raise ConfigurationError(
            f"smoothing: {arr.shape[0]} frames but {times.size} times; give one time per frame"
        )
    f = OneEuroFilter(settings)
    return np.stack([f(x, ti) for x, ti in zip(arr, times, strict=True)]) if len(arr) else arr
