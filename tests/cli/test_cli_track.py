"""``synergy-kin track``: the shared video to a tracked recording that ``read_keypoints`` reads,
its overlay, and every bad input as one line with exit code 2 and nothing written."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from cli_cases import error_lines, run
from video_cases import MODEL, N_FRAMES, VIDEO, need_video, write_video

from synergy_kin.human.landmark_model import MODEL_ENV, MODEL_URL


@pytest.fixture(scope="module")
def tracked(tmp_path_factory):
    """One run of track over the shared video, with its overlay: (code, stdout, stderr, dir)."""
    need_video()
    import contextlib
    import io

    from synergy_kin.cli import main

    out = tmp_path_factory.mktemp("track")
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        code = main(
            [
                "track",
                "--video",
                str(VIDEO),
                "--out",
                str(out / "rec.npz"),
                "--overlay",
                str(out / "overlay.mp4"),
                "--hand-model",
                str(MODEL),
            ]
        )
    return code, stdout.getvalue(), stderr.getvalue(), out


def test_track_writes_a_recording_that_read_keypoints_reads(tracked):
    from synergy_kin.human.recording import read_keypoints
    from synergy_kin.human.sources.tracked import TrackedRecording

    code, out, err, directory = tracked
    assert code == 0 and err == ""
    lines = out.splitlines()
    assert len(lines) == 1  # the one-line summary
    assert lines[0].startswith(f"{VIDEO.name}: {N_FRAMES} frames, ") and "frames/s" in lines[0]
    rec = read_keypoints(directory / "rec.npz")
    assert rec.frames.shape == (N_FRAMES, 21, 3)
    np.testing.assert_allclose(rec.t, np.arange(N_FRAMES) / 30.0, atol=1e-9)
    tracked_rec = TrackedRecording.load(directory / "rec.npz")
    assert tracked_rec.n_detected >= 0.95 * N_FRAMES
    assert f"{tracked_rec.n_detected} with the right hand" in lines[0]
    np.testing.assert_array_equal(rec.frames, tracked_rec.keypoints)
    assert sorted(p.name for p in directory.iterdir()) == ["overlay.mp4", "rec.npz"]


def test_the_overlay_has_every_frame(tracked):
    import cv2

    cap = cv2.VideoCapture(str(tracked[3] / "overlay.mp4"))
    assert cap.get(cv2.CAP_PROP_FRAME_COUNT) == N_FRAMES
    assert (cap.get(cv2.CAP_PROP_FRAME_WIDTH), cap.get(cv2.CAP_PROP_FRAME_HEIGHT)) == (1280, 720)


# ------------------------------------------------------------------------------ bad inputs


@pytest.fixture
def files(tmp_path):
    f = {"tmp": tmp_path}
    f["text"] = tmp_path / "notes.mp4"
    f["text"].write_text("not a video\n")
    f["bad_model"] = tmp_path / "model.task"
    f["bad_model"].write_text("not a model\n")
    return f


BAD = {  # name: (argv after "track", a fragment of the one-line message)
    "no input": (["--out", "{tmp}/r.npz"], "give one input"),
    "two inputs": (["--video", "{text}", "--camera", "0", "--out", "{tmp}/r.npz"], "not allowed"),
    "missing video": (["--video", "{tmp}/nope.mp4", "--out", "{tmp}/r.npz"], "not found"),
    "text as mp4": (["--video", "{text}", "--out", "{tmp}/r.npz"], "cannot read notes.mp4"),
    "out suffix": (["--video", "{text}", "--out", "{tmp}/r.csv"], "written as .npz"),
    "overlay suffix": (
        ["--video", "{text}", "--out", "{tmp}/r.npz", "--overlay", "{tmp}/o.avi"],
        "is an .mp4",
    ),
    "out is a dir": (["--video", "{text}", "--out", "{tmp}"], "written as .npz"),
    "smoothing": (["--video", "{text}", "--out", "{tmp}/r.npz", "--smoothing", "1"], "MIN_CUTOFF"),
    "smoothing text": (
        ["--video", "{text}", "--out", "{tmp}/r.npz", "--smoothing", "a,b"],
        "not a number",
    ),
    "both smoothings": (
        ["--video", "{text}", "--out", "{tmp}/r.npz", "--smoothing", "1,2", "--no-smoothing"],
        "not allowed",
    ),
    "min score": (["--video", "{text}", "--out", "{tmp}/r.npz", "--min-score", "2"], "0 to 1"),
    "camera index": (["--camera", "-1", "--out", "{tmp}/r.npz"], "camera index"),
    "hand": (["--video", "{text}", "--out", "{tmp}/r.npz", "--hand", "both"], "invalid choice"),
    "bad model": (
        ["--video", "{text}", "--out", "{tmp}/r.npz", "--hand-model", "{bad_model}"],
        "cannot read notes.mp4",  # the video is checked first
    ),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_inputs_are_one_line_and_exit_2(capsys, files, case):
    argv, fragment = BAD[case]
    argv = ["track", *(a.format(**files) for a in argv)]
    code, out, err = run(capsys, *argv)
    assert code == 2, err
    lines = error_lines(err)
    assert len(lines) == 1 and fragment in lines[0], err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert sorted(p.name for p in files["tmp"].iterdir()) == ["model.task", "notes.mp4"]


def test_a_bad_model_is_one_line(capsys, files):
    need_video()
    code, _, err = run(
        capsys,
        "track",
        "--video",
        VIDEO,
        "--out",
        files["tmp"] / "r.npz",
        "--hand-model",
        files["bad_model"],
    )
    assert code == 2 and len(error_lines(err)) == 1 and "not a MediaPipe model bundle" in err
    assert not (files["tmp"] / "r.npz").exists()


def test_no_model_anywhere_says_where_to_get_it(capsys, files, monkeypatch):
    need_video()
    monkeypatch.delenv(MODEL_ENV, raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(files["tmp"] / "cache"))
    code, _, err = run(capsys, "track", "--video", VIDEO, "--out", files["tmp"] / "r.npz")
    assert code == 2 and len(error_lines(err)) == 1
    assert MODEL_URL in err and "synergy_kin/hand_landmarker.task" in err and MODEL_ENV in err


def test_a_video_without_a_hand_is_one_line(capsys, files):
    need_video()
    blank = write_video(files["tmp"] / "blank.avi", [np.full((240, 320, 3), 128, np.uint8)] * 10)
    out = files["tmp"] / "r.npz"
    code, _, err = run(
        capsys,
        "track",
        "--video",
        blank,
        "--out",
        out,
        "--overlay",
        files["tmp"] / "o.mp4",
        "--hand-model",
        MODEL,
    )
    assert code == 2 and len(error_lines(err)) == 1
    assert "no right hand in its 10 frames" in err
    assert not out.exists() and not (files["tmp"] / "o.mp4").exists()


def test_a_camera_index_with_no_camera_is_one_line(capsys, files):
    need_video()
    code, _, err = run(
        capsys,
        "track",
        "--camera",
        "97",
        "--out",
        files["tmp"] / "r.npz",
        "--hand-model",
        MODEL,
        "--quiet",
    )
    assert code == 2 and len(error_lines(err)) == 1 and "no camera at index 97" in err
    assert not (files["tmp"] / "r.npz").exists()


def test_without_the_video_extra_the_command_names_it(capsys, files, monkeypatch):
    need_video()
    for name in list(sys.modules):
        if name == "mediapipe" or name.startswith("mediapipe."):
            monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.setitem(sys.modules, "mediapipe", None)
    code, _, err = run(
        capsys, "track", "--video", VIDEO, "--out", files["tmp"] / "r.npz", "--hand-model", MODEL
    )
    assert code == 2 and len(error_lines(err)) == 1
    assert "pip install 'synergy-kin[video]'" in err


CHECK_IMPORTS = """
import sys
from synergy_kin.cli import main
code = main(sys.argv[1:])
heavy = sorted(m for m in ("mediapipe", "cv2") if m in sys.modules)
print("heavy:", ",".join(heavy) or "none")
sys.exit(code)
"""


def test_argument_errors_import_neither_mediapipe_nor_opencv(tmp_path):
    for argv in (
        ["track", "--out", str(tmp_path / "r.npz")],
        ["track", "--video", "x.mp4", "--out", str(tmp_path / "r.csv")],
        ["track", "--video", "x.mp4", "--out", str(tmp_path / "r.npz"), "--smoothing", "0,1"],
        ["track", "--help"],
    ):
        proc = subprocess.run(
            [sys.executable, "-c", CHECK_IMPORTS, *argv],
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert proc.returncode in (0, 2), proc.stderr
        assert "heavy: none" in proc.stdout, proc.stdout
        assert "Traceback" not in proc.stderr


def test_a_real_process_prints_one_line_and_no_native_noise(tmp_path):
    need_video()
    from video_cases import clip

    short = write_video(tmp_path / "short.avi", [i.image for i in clip(15)])
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "synergy_kin.cli",
            "track",
            "--video",
            str(short),
            "--out",
            str(tmp_path / "r.npz"),
            "--hand-model",
            str(MODEL),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr  # MediaPipe's lines silenced
    assert proc.stdout.startswith("short.avi: 15 frames, 15 with the right hand (100.0 %)")
    text = tmp_path / "notes.mp4"
    text.write_text("not a video")
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "synergy_kin.cli",
            "track",
            "--video",
            str(text),
            "--out",
            str(tmp_path / "r.npz"),
            "--hand-model",
            str(MODEL),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.count("\n") == 1 and "cannot read notes.mp4" in proc.stderr
