"""The One-Euro filter (synergy_kin.human.smoothing) against its definition (Casiez et al., CHI
2012): a reference written from the paper, a step, a sine's lag, noise, dropped and lost frames."""

from __future__ import annotations

import math

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.human.frames import Frame
from synergy_kin.human.smoothing import (
    OneEuroFilter,
    Smoothing,
    smooth,
    smooth_keypoints,
)

DT = 1.0 / 30.0


def alpha(cutoff: float, dt: float) -> float:
    tau = 1.0 / (2.0 * math.pi * cutoff)
    return 1.0 / (1.0 + tau / dt)


def reference(x: np.ndarray, t: np.ndarray, min_cutoff: float, beta: float, d_cutoff: float):
    """The paper's filter, one scalar signal, written out plainly."""
    out = np.empty_like(x)
    x_hat, dx_hat = x[0], 0.0
    out[0] = x[0]
    for i in range(1, len(x)):
        dt = t[i] - t[i - 1]
        dx = (x[i] - x_hat) / dt
        a_d = alpha(d_cutoff, dt)
        dx_hat = a_d * dx + (1 - a_d) * dx_hat
        a = alpha(min_cutoff + beta * abs(dx_hat), dt)
        x_hat = a * x[i] + (1 - a) * x_hat
        out[i] = x_hat
    return out


def test_every_coordinate_is_the_papers_filter(rng):
    n = 200
    t = np.cumsum(rng.uniform(0.02, 0.05, size=n))  # uneven steps
    x = np.cumsum(rng.normal(scale=0.004, size=(n, 21, 3)), axis=0)
    s = Smoothing(min_cutoff=1.5, beta=15.0, d_cutoff=2.0)
    out = smooth_keypoints(x, t, s)
    for j in (0, 4, 20):
        for c in range(3):
            want = reference(x[:, j, c], t, 1.5, 15.0, 2.0)
            np.testing.assert_allclose(out[:, j, c], want, rtol=0, atol=1e-15)


def test_a_step_settles_as_a_first_order_low_pass_without_overshoot():
    n, h = 120, 0.05
    x = np.where(np.arange(n) >= 10, h, 0.0)[:, None]
    t = np.arange(n) * DT
    plain = smooth_keypoints(x, t, Smoothing(min_cutoff=1.0, beta=0.0))[:, 0]
    a = alpha(1.0, DT)
    k = np.arange(n - 10) + 1
    np.testing.assert_allclose(plain[10:], h * (1 - (1 - a) ** k), rtol=1e-12)
    fast = smooth_keypoints(x, t, Smoothing(min_cutoff=1.0, beta=20.0))[:, 0]
    assert np.all(np.diff(fast) >= 0) and fast.max() <= h  # never overshoots
    assert np.all(fast[10:] >= plain[10:])  # the speed opens the cutoff: closer at once
    settle = int(np.argmax(h - fast < 0.01 * h))
    assert 10 < settle < 10 + 0.5 * np.argmax(h - plain < 0.01 * h)  # in under half the time


def _phase_lag(signal: np.ndarray, reference_: np.ndarray, omega: float, t: np.ndarray) -> float:
    """The time [s] ``signal`` lags ``reference_`` at frequency ``omega`` [rad/s] (least squares
    of sine and cosine)."""
    basis = np.stack([np.sin(omega * t), np.cos(omega * t)], axis=1)
    (a1, b1), (a2, b2) = (np.linalg.lstsq(basis, s, rcond=None)[0] for s in (reference_, signal))
    return float(((math.atan2(b1, a1) - math.atan2(b2, a2)) % (2 * math.pi)) / omega)


@pytest.mark.parametrize("freq", [0.3, 1.0, 3.0])
def test_a_sines_lag_is_the_low_pass_formula_and_bounded_by_the_time_constant(freq):
    fc = 1.0
    t = np.arange(3000) * DT
    omega = 2 * math.pi * freq
    x = 0.02 * np.sin(omega * t)[:, None]
    keep = t > 10.0  # past the start-up
    plain = smooth_keypoints(x, t, Smoothing(min_cutoff=fc, beta=0.0))[:, 0]
    lag = _phase_lag(plain[keep], x[keep, 0], omega, t[keep])
    # the discrete first-order filter y_k = a x_k + (1 - a) y_{k-1}: its phase at omega
    a = alpha(fc, DT)
    w = omega * DT
    formula = math.atan2((1 - a) * math.sin(w), 1 - (1 - a) * math.cos(w)) / omega
    assert lag == pytest.approx(formula, rel=1e-6)
    tau = 1 / (2 * math.pi * fc)
    assert lag <= tau
    adaptive = smooth_keypoints(x, t, Smoothing(min_cutoff=fc, beta=20.0))[:, 0]
    lag_beta = _phase_lag(adaptive[keep], x[keep, 0], omega, t[keep])
    assert 0 < lag_beta < lag  # the speed raises the cutoff: less lag, never more than tau


def test_noise_is_reduced_by_the_low_pass_variance_formula(rng):
    n, sigma = 40000, 0.002
    t = np.arange(n) * DT
    noise = rng.normal(scale=sigma, size=(n, 1))
    plain = smooth_keypoints(noise, t, Smoothing(min_cutoff=1.0, beta=0.0))[1000:, 0]
    a = alpha(1.0, DT)
    want = sigma * math.sqrt(a / (2 - a))  # the variance of white noise through the filter
    assert plain.std() == pytest.approx(want, rel=0.05)
    adaptive = smooth_keypoints(noise, t, Smoothing(min_cutoff=1.0, beta=20.0))[1000:, 0]
    assert want < adaptive.std() < 0.5 * sigma


def test_a_dropped_frame_is_filtered_for_the_time_it_spans():
    f = OneEuroFilter(Smoothing(min_cutoff=2.0, beta=0.0))
    assert f(np.array([0.0]), 0.0)[0] == 0.0
    out = f(np.array([1.0]), 3 * DT)[0]  # two frames dropped: one step of 3 dt
    assert out == pytest.approx(alpha(2.0, 3 * DT))
    assert out > alpha(2.0, DT)


def test_a_lost_frame_passes_and_resets_the_filter():
    f = OneEuroFilter(Smoothing(min_cutoff=1.0, beta=0.0))
    f(np.zeros((21, 3)), 0.0)
    f(np.ones((21, 3)), DT)
    assert np.isnan(f(np.full((21, 3), np.nan), 2 * DT)).all()
    np.testing.assert_array_equal(f(np.full((21, 3), 5.0), 3 * DT), 5.0)  # starts afresh
    frames = [
        Frame(t=0.0, keypoints=np.zeros((21, 3)), detected=True, handedness="right"),
        Frame.lost(DT),
        Frame(t=2 * DT, keypoints=np.ones((21, 3)), detected=True, handedness="right"),
    ]
    out = list(smooth(frames, Smoothing()))
    assert np.isnan(out[1].keypoints).all() and not out[1].detected
    np.testing.assert_array_equal(out[2].keypoints, 1.0)  # reset by the lost frame


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"min_cutoff": 0.0}, "min_cutoff"),
        ({"min_cutoff": float("nan")}, "min_cutoff"),
        ({"beta": -1.0}, "beta"),
        ({"d_cutoff": 0.0}, "d_cutoff"),
    ],
)
def test_bad_settings_are_one_line(kwargs, match):
    with pytest.raises(sk.ConfigurationError, match=match) as info:
        Smoothing(**kwargs)
    assert "\n" not in str(info.value)


def test_times_must_increase():
    f = OneEuroFilter()
    f(np.zeros(3), 1.0)
    with pytest.raises(sk.ConfigurationError, match="strictly increasing"):
        f(np.zeros(3), 1.0)
    with pytest.raises(sk.ConfigurationError, match="one time per frame"):
        smooth_keypoints(np.zeros((3, 21, 3)), np.zeros(2))
