"""Tracked recordings (synergy_kin.human.sources.tracked): frames collected into arrays, written
as .npz and read back exactly, read by read_keypoints as a keypoint recording (NaN rows for lost
frames), and the errors of sources with nothing in them."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.human.frames import Frame
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.recording import read_keypoints
from synergy_kin.human.sources.tracked import RECORDING_KEYS, TrackedRecording, collect


@pytest.fixture(scope="module")
def hand() -> np.ndarray:
    fit = HandFit()
    return fit.hand.positions(fit.hand.start) @ fit.frame.T


def _frames(hand: np.ndarray, rng, n: int = 12, lost=(3, 4, 9)) -> list[Frame]:
    out = []
    for i in range(n):
        t = i / 30.0
        if i in lost:
            out.append(Frame.lost(t, index=2 * i))
        else:
            out.append(
                Frame(
                    t=t,
                    keypoints=hand + rng.normal(scale=0.002, size=(21, 3)),
                    image_landmarks=rng.uniform(0, 640, size=(21, 2)),
                    wrist_rotation=np.eye(3),
                    handedness="right",
                    score=0.9,
                    detected=True,
                    index=2 * i,
                )
            )
    return out


def test_a_recording_round_trips_through_npz(tmp_path, hand, rng):
    frames = _frames(hand, rng)
    rec = collect(frames, "clip.mp4", image_size=(640, 480), dropped=12)
    assert len(rec) == 12 and rec.n_detected == 9
    path = rec.save(tmp_path / "rec.npz")
    with np.load(path, allow_pickle=False) as npz:
        assert set(RECORDING_KEYS) <= set(npz.files)
        assert npz["handedness"].dtype.kind == "U"  # no pickled objects
    back = TrackedRecording.load(path)
    for key in RECORDING_KEYS:
        np.testing.assert_array_equal(getattr(back, key), getattr(rec, key))
    assert (back.source, back.image_size, back.dropped) == ("clip.mp4", (640, 480), 12)
    for a, b in zip(back, frames, strict=True):  # the frames again
        assert a.detected == b.detected and a.index == b.index and a.t == b.t
        np.testing.assert_array_equal(a.keypoints, b.keypoints)


def test_read_keypoints_reads_it_as_a_keypoint_recording(tmp_path, hand, rng):
    rec = collect(_frames(hand, rng), "clip.mp4")
    path = rec.save(tmp_path / "rec.npz")
    kp = read_keypoints(path)
    assert kp.kind == "keypoints" and kp.frames.shape == (12, 21, 3)
    np.testing.assert_array_equal(kp.t, rec.t)
    np.testing.assert_array_equal(kp.frames, rec.keypoints)
    assert np.isnan(kp.frames[[3, 4, 9]]).all() and np.isfinite(kp.frames[[0, 5]]).all()


def test_sources_with_nothing_are_one_line_and_write_nothing(tmp_path):
    for frames, match in (([], "gave no frame"), ([Frame.lost(0.0), Frame.lost(0.1)], "no hand")):
        with pytest.raises(sk.ConfigurationError, match=match) as info:
            collect(frames, "empty.mp4")
        assert "\n" not in str(info.value)


def test_bad_files_are_one_line(tmp_path, hand, rng):
    rec = collect(_frames(hand, rng), "clip.mp4")
    with pytest.raises(sk.OutputError, match=".npz"):
        rec.save(tmp_path / "rec.npy")
    other = tmp_path / "other.npz"
    np.savez(other, keypoints=rec.keypoints, t=rec.t)
    with pytest.raises(sk.ConfigurationError, match="not a tracked recording"):
        TrackedRecording.load(other)
    text = tmp_path / "text.npz"
    text.write_text("hello")
    with pytest.raises(sk.ConfigurationError, match="cannot read text.npz"):
        TrackedRecording.load(text)
    with pytest.raises(sk.ConfigurationError, match="strictly increasing"):
        collect(_frames(hand, rng)[:3] + _frames(hand, rng)[:3], "twice.mp4")
    assert not (tmp_path / "rec.npy").exists()
