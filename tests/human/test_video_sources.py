"""Video and camera sources (synergy_kin.human.sources): a file's images and times, the errors of
files that are not videos or are cut short, and a camera fed a video file through the code a
camera runs (images dropped rather than lagging, counted; stop() ends it cleanly)."""

from __future__ import annotations

import itertools
import signal
import time

import numpy as np
import pytest
from video_cases import FPS, N_FRAMES, SIZE, VIDEO, need_video, write_video

import synergy_kin as sk

cv2 = pytest.importorskip("cv2")

from synergy_kin.human.sources.camera import Camera, ReplayCapture  # noqa: E402
from synergy_kin.human.sources.video import VideoFile  # noqa: E402


def _one_line(match: str, fn) -> str:
    with pytest.raises(sk.ConfigurationError, match=match) as info:
        fn()
    assert "\n" not in str(info.value)
    return str(info.value)


def _images(n: int, size=(96, 64)) -> list[np.ndarray]:
    """n images, each a different flat grey with its number in it (distinct after MJPG)."""
    w, h = size
    out = []
    for i in range(n):
        img = np.full((h, w, 3), 40 + 5 * i, np.uint8)
        cv2.putText(img, str(i), (5, h - 10), cv2.FONT_HERSHEY_SIMPLEX, 1.0, (255, 255, 255), 2)
        out.append(img)
    return out


@pytest.fixture
def avi(tmp_path):
    return write_video(tmp_path / "clip.avi", _images(40), fps=20.0)


# ----------------------------------------------------------------------------- video files


def test_the_shared_video_has_its_frames_and_times():
    need_video()
    video = VideoFile(VIDEO)
    assert (video.fps, video.frame_count, video.size, len(video)) == (FPS, N_FRAMES, SIZE, N_FRAMES)
    t = [item.t for item in itertools.islice(video, 90)]
    np.testing.assert_allclose(t, np.arange(90) / FPS, atol=1e-9)  # the decoder's timestamps


def test_an_avi_a_mov_and_a_gif_take_their_times_from_the_file(tmp_path, avi):
    from PIL import Image

    items = list(VideoFile(avi))
    assert [i.index for i in items] == list(range(40)) and items[0].size == (96, 64)
    np.testing.assert_allclose([i.t for i in items], np.arange(40) / 20.0, atol=1e-9)
    assert items[0].image.dtype == np.uint8 and items[0].image.shape == (64, 96, 3)
    mov = write_video(tmp_path / "clip.mov", _images(25), fps=25.0, fourcc="mp4v")
    items = list(VideoFile(mov))
    assert len(items) == 25 and VideoFile(mov).fps == pytest.approx(25.0)
    np.testing.assert_allclose([i.t for i in items], np.arange(25) / 25.0, atol=1e-6)
    gif = tmp_path / "clip.gif"
    frames = [Image.fromarray(im[..., ::-1]) for im in _images(12)]
    frames[0].save(gif, save_all=True, append_images=frames[1:], duration=100, loop=0)
    items = list(VideoFile(gif))
    assert len(items) == 12
    np.testing.assert_allclose([i.t for i in items], np.arange(12) * 0.1, atol=1e-6)


def test_files_that_are_not_videos_are_one_line(tmp_path):
    text = tmp_path / "notes.mp4"
    text.write_text("I am not a video\n")
    _one_line("cannot read notes.mp4 as a video", lambda: VideoFile(text))
    _one_line("not found", lambda: VideoFile(tmp_path / "nope.mp4"))
    if VIDEO.is_file():  # an mp4 cut before its index (moov) cannot be opened at all
        cut = tmp_path / "cut.mp4"
        cut.write_bytes(VIDEO.read_bytes()[: VIDEO.stat().st_size // 2])
        _one_line("cannot read cut.mp4 as a video", lambda: VideoFile(cut))


def test_a_truncated_video_is_an_error_when_its_frames_run_out(tmp_path, avi):
    cut = tmp_path / "cut.avi"
    data = avi.read_bytes()
    cut.write_bytes(data[: len(data) // 2])  # the header still promises 40 frames
    video = VideoFile(cut)
    assert video.frame_count == 40
    read = []
    message = _one_line("truncated", lambda: read.extend(video))
    assert "of the 40 frames" in message and 0 < len(read) < 40


# --------------------------------------------------------------------------------- cameras


def test_a_camera_index_with_no_camera_is_one_line():
    _one_line("no camera at index 97", lambda: list(Camera(97)))
    _one_line("no camera at index 97", Camera(97).check)
    _one_line("camera index", lambda: Camera(-1))


class _Clock:
    """The times of the grabs, as a camera at ``fps`` would stamp them (one step a call)."""

    def __init__(self, fps: float) -> None:
        self.n, self.fps = -1, fps

    def __call__(self) -> float:
        self.n += 1
        return self.n / self.fps


def test_a_camera_fed_a_file_gives_the_files_images(avi):
    file_images = [i.image for i in VideoFile(avi)]
    camera = Camera(capture=lambda: ReplayCapture(avi, fps=200.0), clock=_Clock(20.0))
    got = list(camera)
    assert camera.grabbed == 40 and len(got) + camera.dropped == 40
    indices = [i.index for i in got]
    assert indices == sorted(set(indices))
    for item in got:  # the same decoded pixels, under the same numbers and times
        np.testing.assert_array_equal(item.image, file_images[item.index])
        assert item.t == pytest.approx(item.index / 20.0)


def test_a_slow_consumer_gets_the_newest_image_and_the_rest_are_dropped_and_counted(avi):
    camera = Camera(capture=ReplayCapture(avi, fps=100.0))  # an image every 10 ms
    got = []
    for item in camera:
        got.append(item.index)
        time.sleep(0.045)  # a detector at about 20 images a second
    assert camera.grabbed == 40
    assert camera.dropped > 0 and len(got) + camera.dropped == 40
    assert got == sorted(got) and len(got) < 30
    assert max(np.diff(got)) <= 10  # never a queue of old images: the newest each time


def test_stop_ends_a_camera_cleanly_and_is_never_lost(avi):
    """stop() ends the iteration after the current image (the command line's Ctrl-C calls it);
    one called before an iteration ends that one at its start, and the next runs again."""
    camera = Camera(capture=lambda: ReplayCapture(avi, fps=100.0))
    got = []
    for item in camera:
        got.append(item.index)
        if len(got) == 3:
            camera.stop()
    assert len(got) == 3
    camera.stop()
    assert list(camera) == []
    assert len(list(camera)) > 0


def test_the_camera_source_touches_no_signal_handler(avi):
    """Signals are the command line's (synergy_kin.cli): the library's camera neither imports
    the signal module nor changes SIGINT's handler while it runs."""
    import ast
    import inspect

    from synergy_kin.human.sources import camera as module

    tree = ast.parse(inspect.getsource(module))
    imported = {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    imported |= {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    assert "signal" not in imported
    before = signal.getsignal(signal.SIGINT)
    for _ in Camera(capture=ReplayCapture(avi, fps=0.0, speed=0.0)):
        assert signal.getsignal(signal.SIGINT) is before


def test_check_reads_an_image_and_the_iteration_goes_on_with_that_capture(avi):
    opened = []

    def capture():
        opened.append(ReplayCapture(avi, fps=0.0, speed=0.0))
        return opened[-1]

    camera = Camera(capture=capture)
    camera.check()
    camera.check()  # once open, it stays open
    assert len(opened) == 1 and opened[0].delivered == 1
    got = list(camera)
    assert len(opened) == 1 and len(got) + camera.dropped == 39  # the rest of the 40
    camera.close()  # nothing left open: a no-op
    assert not opened[0].isOpened()


def test_the_camera_frames_through_the_detector_are_the_files(tmp_path):
    need_video()
    from video_cases import MODEL, clip

    from synergy_kin.human.detection import HandDetector

    images = clip(45)
    path = write_video(tmp_path / "hand.avi", [i.image for i in images], fps=FPS)
    with HandDetector(MODEL, smoothing=None) as det:
        from_file = list(det.frames(path))
        camera = Camera(capture=lambda: ReplayCapture(path, fps=FPS), clock=_Clock(FPS))
        from_camera = list(det.frames(camera))
    assert len(from_camera) + camera.dropped == len(from_file) == 45
    by_index = {f.index: f for f in from_file}
    for f in from_camera:
        g = by_index[f.index]
        assert f.detected == g.detected and f.t == pytest.approx(g.t)
        if camera.dropped == 0:  # the same images at the same times: the same keypoints
            np.testing.assert_array_equal(f.keypoints, g.keypoints)
        else:  # MediaPipe tracks across the gaps: close, not equal
            assert np.nanmax(np.abs(f.keypoints - g.keypoints)) < 0.02
