"""Hand detection on the shared video (synergy_kin.human.detection): the right hand found in
nearly every frame, in metres, its wrist frame orthonormal and continuous; handedness, selfie and
mirrored images; the smoothing; the model's look-up and its errors; a missing video extra."""

from __future__ import annotations

import sys
import warnings
import zipfile

import numpy as np
import pytest
from video_cases import FPS, MODEL, N_FRAMES, SIZE, clip, need_video, raw_run

import synergy_kin as sk
from synergy_kin.human.alignment import hand_side
from synergy_kin.human.frames import HAND_SIZE_RANGE, hand_size
from synergy_kin.human.landmark_model import (
    MODEL_ENV,
    MODEL_URL,
    cache_path,
    check_model,
    resolve_model,
)


def _one_line(match: str, fn) -> str:
    with pytest.raises(sk.SynergyKinError, match=match) as info:
        fn()
    assert "\n" not in str(info.value)
    return str(info.value)


@pytest.fixture(scope="module")
def run():
    need_video()
    return raw_run()


def test_the_right_hand_is_found_in_nearly_every_frame(run):
    rec, stats = run
    assert len(rec) == stats.frames == N_FRAMES
    assert rec.n_detected >= 0.95 * N_FRAMES
    assert set(rec.handedness[rec.detected]) == {"right"}
    assert hand_side(rec.keypoints) == "right"  # the keypoints' own shape agrees
    assert stats.side_mismatch == 0 and stats.degenerate == 0
    np.testing.assert_allclose(rec.t, np.arange(N_FRAMES) / FPS, atol=1e-9)
    assert np.all(rec.score[rec.detected] > 0.5)


def test_the_keypoints_are_in_metres_in_the_wrist_frame(run):
    rec, _ = run
    kp = rec.keypoints[rec.detected]
    sizes = hand_size(kp)
    assert HAND_SIZE_RANGE[0] < sizes.min() and sizes.max() < HAND_SIZE_RANGE[1]
    assert 0.06 < np.median(sizes) < 0.13  # an adult hand, wrist to middle knuckle
    tips = np.linalg.norm(kp[:, 12] - kp[:, 0], axis=1)
    assert 0.12 < np.median(tips) < 0.25  # wrist to middle fingertip
    np.testing.assert_allclose(kp[:, 0], 0.0, atol=1e-12)  # the wrist at the origin
    np.testing.assert_allclose(kp[:, 9, :2], 0.0, atol=1e-12)  # the middle MCP on +z
    assert np.all(kp[:, 9, 2] > 0) and np.all(kp[:, 5, 1] > kp[:, 17, 1])  # index side +y
    px = rec.image_landmarks[rec.detected]
    assert np.all((px >= 0) & (px <= np.array(SIZE)))  # in the image [px]


def test_the_wrist_frame_is_orthonormal_and_continuous(run):
    rec, _ = run
    R = rec.wrist_rotation[rec.detected]
    np.testing.assert_allclose(
        R @ R.transpose(0, 2, 1), np.broadcast_to(np.eye(3), R.shape), atol=1e-12
    )
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-12)
    # consecutive frames: no axis flips, no jump (the largest turn between frames, in degrees)
    both = rec.detected[1:] & rec.detected[:-1]
    full = rec.wrist_rotation
    rel = np.einsum("tij,tkj->tik", full[1:][both], full[:-1][both])
    angles = np.degrees(np.arccos(np.clip((np.trace(rel, axis1=1, axis2=2) - 1) / 2, -1, 1)))
    assert angles.max() < 45.0
    dots = np.einsum("tij,tij->ti", full[1:][both], full[:-1][both])
    assert dots.min() > 0.5  # each axis stays within 60 degrees of itself
    # filmed from the palm side: the palm's normal (x) points at the camera (-z of its frame)
    assert np.median(R[:, 0, 2]) < -0.5


def test_handedness_and_selfie_name_the_persons_hand(tmp_path):
    need_video()
    from synergy_kin.human.detection import HandDetector

    images = clip(20)
    with HandDetector(MODEL, smoothing=None) as det:
        right = list(det.track(images))
        assert all(f.detected and f.handedness == "right" for _, f in right)
    with HandDetector(MODEL, smoothing=None, hand="left") as det:
        message = _one_line("no left hand", lambda: list(det.frames(images)))
        assert "a right hand was seen in 20 of them" in message and "--selfie" in message
    # a selfie camera's image of a left hand is this image: the same keypoints, named left
    with HandDetector(MODEL, smoothing=None, hand="left", selfie=True) as det:
        selfie = list(det.frames(images))
    assert all(f.detected and f.handedness == "left" for f in selfie)
    for (_, r), s in zip(right, selfie, strict=True):
        np.testing.assert_array_equal(r.keypoints, s.keypoints)


def test_a_mirrored_image_gives_the_same_right_hand_keypoints():
    need_video()
    from synergy_kin.human.detection import HandDetector
    from synergy_kin.human.sources.images import TimedImage

    images = clip(30)
    flipped = [TimedImage(i.t, np.ascontiguousarray(i.image[:, ::-1]), i.index) for i in images]
    with HandDetector(MODEL, smoothing=None) as det:
        right = list(det.frames(images))
        # the mirror image of a right hand is a left hand: MediaPipe names it so
        message = _one_line("no right hand", lambda: list(det.frames(flipped)))
        assert "a left hand was seen in 30 of them" in message
    with HandDetector(MODEL, smoothing=None, hand="left") as det:
        left = list(det.frames(flipped))
    assert all(f.detected and f.handedness == "left" for f in left)
    # mirrored back into a right hand: the original's keypoints, up to MediaPipe's own error
    err = np.array(
        [
            np.linalg.norm(r.keypoints - m.keypoints, axis=1)
            for r, m in zip(right, left, strict=True)
        ]
    )
    assert np.median(err) < 0.01 and hand_side(np.stack([m.keypoints for m in left])) == "right"
    # the image landmarks mirror too: column -> width - column
    np.testing.assert_allclose(
        left[0].image_landmarks[:, 0], SIZE[0] - right[0].image_landmarks[:, 0], atol=15.0
    )


def test_the_detectors_smoothing_is_the_one_euro_filter_on_its_raw_keypoints():
    need_video()
    from synergy_kin.human.detection import HandDetector
    from synergy_kin.human.smoothing import Smoothing, smooth_keypoints

    images = clip(40)
    with HandDetector(MODEL, smoothing=None) as det:
        raw = np.stack([f.keypoints for f in det.frames(images)])
    settings = Smoothing(min_cutoff=2.0, beta=10.0)
    with HandDetector(MODEL, smoothing=settings) as det:
        smoothed = np.stack([f.keypoints for f in det.frames(images)])
    t = np.array([i.t for i in images])
    np.testing.assert_allclose(smoothed, smooth_keypoints(raw, t, settings), atol=1e-12)
    assert not np.allclose(smoothed, raw)


def test_a_detector_on_a_second_video_starts_afresh():
    need_video()
    from synergy_kin.human.detection import HandDetector

    images = clip(15)
    with HandDetector(MODEL) as det:
        first = np.stack([f.keypoints for f in det.frames(images)])
        second = np.stack([f.keypoints for f in det.frames(images)])
        assert det.stats.frames == 15
    np.testing.assert_array_equal(first, second)


def test_the_end_of_a_source_names_the_likely_cause():
    need_video()
    from synergy_kin.human.detection import DetectionStats, HandDetector

    with HandDetector(MODEL) as det:
        det.stats = DetectionStats(frames=8, degenerate=8)
        message = _one_line("no right hand in its 8 frames", lambda: det.check("v"))
        assert "showed no palm" in message
        det.stats = DetectionStats(frames=8)
        assert "--min-score" in _one_line("no right hand", lambda: det.check("v"))
        det.stats = DetectionStats(frames=20, detected=20, side_mismatch=1)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            det.check("v")  # one frame in twenty of the other shape: not worth a warning
        with pytest.warns(sk.SynergyKinWarning, match="4 of 10 frames the keypoints look like"):
            det.stats = DetectionStats(frames=10, detected=10, side_mismatch=4)
            det.check("v")


def test_bad_images_and_options_are_one_line():
    need_video()
    from synergy_kin.human.detection import HandDetector

    _one_line("'both'", lambda: HandDetector(MODEL, hand="both"))
    _one_line("minimum score", lambda: HandDetector(MODEL, min_score=1.5))
    _one_line("max_hands", lambda: HandDetector(MODEL, max_hands=0))
    with HandDetector(MODEL) as det:
        _one_line("uint8", lambda: det.detect(np.zeros((64, 64)), 0.0))
        _one_line("uint8", lambda: det.detect(np.zeros((64, 64, 3)), 0.0))
        assert not det.detect(np.zeros((64, 64, 3), np.uint8), 0.0).detected
    _one_line("closed", lambda: det.detect(np.zeros((64, 64, 3), np.uint8), 1.0))


# --------------------------------------------------------------------------------- the model


@pytest.fixture
def no_model(monkeypatch, tmp_path):
    """No model anywhere: no environment variable, an empty cache."""
    monkeypatch.delenv(MODEL_ENV, raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    return tmp_path


def test_the_model_is_looked_up_explicitly_then_by_environment_then_in_the_cache(no_model):
    need_video()
    message = _one_line("no hand-landmark model", resolve_model)
    assert (
        MODEL_URL in message
        and str(no_model / "cache" / "synergy_kin" / "hand_landmarker.task") in message
    )
    assert cache_path() == no_model / "cache" / "synergy_kin" / "hand_landmarker.task"
    cache_path().parent.mkdir(parents=True)
    cache_path().symlink_to(MODEL)  # the shared model, not a copy
    assert resolve_model() == cache_path()
    other = no_model / "elsewhere.task"
    other.symlink_to(MODEL)
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv(MODEL_ENV, str(other))
        assert resolve_model() == other
        assert resolve_model(MODEL) == MODEL  # an explicit path first
        mp.setenv(MODEL_ENV, str(no_model / "missing.task"))
        assert MODEL_ENV in _one_line("not found", resolve_model)


def test_the_cache_is_under_home_without_xdg(monkeypatch, tmp_path):
    monkeypatch.delenv("XDG_CACHE_HOME", raising=False)
    monkeypatch.setenv("HOME", str(tmp_path))
    assert cache_path() == tmp_path / ".cache" / "synergy_kin" / "hand_landmarker.task"


def test_files_that_are_not_a_model_are_one_line(tmp_path):
    text = tmp_path / "model.task"
    text.write_text("not a model\n")
    assert MODEL_URL in _one_line("not a MediaPipe model bundle", lambda: check_model(text))
    other = tmp_path / "other.task"
    with zipfile.ZipFile(other, "w") as z:
        z.writestr("face_detector.tflite", b"x")
    _one_line("not a HandLandmarker model", lambda: check_model(other))
    if MODEL.is_file():
        data = MODEL.read_bytes()
        cut = tmp_path / "cut.task"
        cut.write_bytes(data[: len(data) // 2])  # a download cut short
        _one_line("truncated", lambda: check_model(cut))
        packed = tmp_path / "packed.task"
        with zipfile.ZipFile(MODEL) as src, zipfile.ZipFile(packed, "w", zipfile.ZIP_DEFLATED) as z:
            for name in src.namelist():
                z.writestr(name, src.read(name))
        _one_line("compressed", lambda: check_model(packed))
        corrupt = tmp_path / "corrupt.task"
        flipped = bytearray(data)
        flipped[len(data) // 2] ^= 0xFF  # one byte inside a model
        corrupt.write_bytes(bytes(flipped))
        _one_line("corrupt", lambda: check_model(corrupt))


# ------------------------------------------------------------------------ without the extra


@pytest.mark.parametrize("package", ["mediapipe", "cv2"])
def test_without_the_video_extra_the_error_names_it(monkeypatch, package):
    from synergy_kin._optional import import_cv2, import_mediapipe

    for name in list(sys.modules):
        if name == package or name.startswith(package + "."):
            monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.setitem(sys.modules, package, None)
    load = import_mediapipe if package == "mediapipe" else import_cv2
    message = _one_line("not installed", load)
    assert "pip install 'synergy-kin[video]'" in message
    if MODEL.is_file():
        from synergy_kin.human.detection import HandDetector

        assert "synergy-kin[video]" in _one_line("not installed", lambda: HandDetector(MODEL))


def test_the_video_modules_import_neither_mediapipe_nor_opencv():
    import subprocess

    code = (
        "import sys, synergy_kin, synergy_kin.human as h\n"
        "import synergy_kin.human.detection, synergy_kin.human.sources.camera\n"
        "import synergy_kin.human.sources.video, synergy_kin.outputs.overlay\n"
        "import synergy_kin.cli.parser\n"
        "h.HandDetector, h.TrackedRecording, h.Frame\n"
        "print(sorted(m for m in ('cv2', 'mediapipe') if m in sys.modules))\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and proc.stdout.strip() == "[]", proc.stderr
