"""Decode + detect (+ smoothing) on the shared 720p video, each stage timed, on this machine.

    python scripts/bench_video.py [--video FILE] [--model FILE] [--frames N] [--skip live,...]

The issue's goal is decode + detect + retarget >= 30 frames per second on 2 cores (the shared
video's 621 frames in <= 21 s of wall time after start-up). Reported, each as frames per second
of its own time and CPU milliseconds a frame (all threads):

- ``sequential``: decode (OpenCV), colour conversion + MediaPipe (HandDetector.detect, VIDEO
  mode), alignment and smoothing in one thread, as ``synergy-kin track`` runs;
- ``threaded``: the same with decoding in a second thread (a queue of 4 images);
- ``max_hands=2``: the detector told to look for two hands (one in view);
- ``half-size``: the images halved (640 x 360) before MediaPipe, which crops and scales them to
  its own inputs anyway;
- ``camera``: the video replayed at 30 fps through :class:`Camera` (the grab thread, drops
  counted) and the VIDEO-mode detector, with the latency from grab to frame;
- ``live``: the same replay into MediaPipe's LIVE_STREAM mode (``detect_async``, results by
  callback; MediaPipe drops what it has no time for).

The machine's load average is printed before and after: on shared cores the wall times include
whatever else runs.
"""

from __future__ import annotations

import argparse
import itertools
import os
import queue
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SHARED = Path(os.environ.get("SYNERGY_KIN_SHARED", ROOT.parent / "shared")) / "video"


class Clock:
    """Wall and CPU time of a block, summed over its uses."""

    def __init__(self) -> None:
        self.wall = self.cpu = 0.0

    def __enter__(self) -> Clock:
        self._w, self._c = time.perf_counter(), time.process_time()
        return self

    def __exit__(self, *exc: object) -> None:
        self.wall += time.perf_counter() - self._w
        self.cpu += time.process_time() - self._c


class GrabClock:
    """time.monotonic, remembering its first reading: a camera's image at t [s] was grabbed at
    ``first + t``."""

    def __init__(self) -> None:
        self.first: float | None = None

    def __call__(self) -> float:
        now = time.monotonic()
        if self.first is None:
            self.first = now
        return now


def report(name: str, n: int, wall: float, cpu: float | None = None, extra: str = "") -> None:
    cpu_ms = f", {1000 * cpu / n:5.1f} ms CPU a frame" if cpu is not None and n else ""
    print(f"  {name:<26s} {n:4d} frames {wall:6.2f} s  {n / wall:6.1f} frames/s{cpu_ms}{extra}")


def images(video: Path, limit: int | None) -> Iterator:
    from synergy_kin.human.sources.video import VideoFile

    return itertools.islice(VideoFile(video), limit)


def sequential(video: Path, model: Path, limit: int | None, **options) -> None:
    from synergy_kin.human.detection import HandDetector
    from synergy_kin.human.smoothing import OneEuroFilter

    decode, detect, smooth, total = Clock(), Clock(), Clock(), Clock()
    scale = options.pop("scale", 1.0)
    name = options.pop("name", "sequential")
    start = time.perf_counter()
    with HandDetector(model, smoothing=None, **options) as det:
        startup = time.perf_counter() - start
        f = OneEuroFilter()
        it = images(video, limit)
        n = detected = 0
        with total:
            while True:
                with decode:
                    item = next(it, None)
                if item is None:
                    break
                with detect:
                    image = item.image
                    if scale != 1.0:
                        import cv2

                        image = cv2.resize(
                            image, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA
                        )
                    frame = det.detect(image, item.t, bgr=True, index=item.index)
                with smooth:
                    f.frame(frame)
                n += 1
                detected += frame.detected
    print(f"{name} (start-up {startup:.2f} s; {detected}/{n} frames with the hand):")
    report("decode", n, decode.wall, decode.cpu)
    report("detect (+ colour, align)", n, detect.wall, detect.cpu)
    report("  of it inside MediaPipe", n, det.stats.seconds)
    report("smoothing", n, smooth.wall, smooth.cpu)
    report("total", n, total.wall, total.cpu)


def threaded(video: Path, model: Path, limit: int | None) -> None:
    from synergy_kin.human.detection import HandDetector

    q: queue.Queue = queue.Queue(maxsize=4)

    def decoder() -> None:
        for item in images(video, limit):
            q.put(item)
        q.put(None)

    with HandDetector(model) as det:
        total = Clock()
        n = 0
        with total:
            thread = threading.Thread(target=decoder, daemon=True)
            thread.start()
            while (item := q.get()) is not None:
                det.detect(item.image, item.t, bgr=True, index=item.index)
                n += 1
            thread.join()
    print("threaded (decode in a second thread, smoothing on):")
    report("total", n, total.wall, total.cpu)


def camera(video: Path, model: Path, limit: int | None) -> None:
    from synergy_kin.human.detection import HandDetector
    from synergy_kin.human.sources.camera import Camera, ReplayCapture

    clock = GrabClock()
    cam = Camera(capture=lambda: ReplayCapture(video, fps=30.0), clock=clock)
    with HandDetector(model) as det:
        total = Clock()
        latency = []
        n = 0
        with total:
            for item in itertools.islice(cam, limit):
                det.detect(item.image, item.t, bgr=True, index=item.index)
                assert clock.first is not None
                latency.append(time.monotonic() - clock.first - item.t)
                n += 1
    lat = np.array(latency) * 1000
    print("camera (the video replayed at 30 fps through Camera, VIDEO mode):")
    report(
        "frames detected",
        n,
        total.wall,
        total.cpu,
        f"; {cam.dropped} of {cam.grabbed} dropped, latency median {np.median(lat):.0f} ms, "
        f"p90 {np.percentile(lat, 90):.0f} ms",
    )


def live(video: Path, model: Path, limit: int | None) -> None:
    from synergy_kin._optional import import_cv2, import_mediapipe
    from synergy_kin.human.sources.camera import Camera, ReplayCapture

    mp = import_mediapipe()
    cv2 = import_cv2()
    vision = mp.tasks.vision
    done: list[float] = []
    sent: dict[int, float] = {}

    def on_result(result, image, timestamp_ms: int) -> None:
        done.append(time.monotonic() - sent[timestamp_ms])

    options = vision.HandLandmarkerOptions(
        base_options=mp.tasks.BaseOptions(model_asset_path=str(model)),
        running_mode=vision.RunningMode.LIVE_STREAM,
        num_hands=1,
        result_callback=on_result,
    )
    clock = GrabClock()
    cam = Camera(capture=lambda: ReplayCapture(video, fps=30.0), clock=clock)
    total = Clock()
    n = 0
    with vision.HandLandmarker.create_from_options(options) as landmarker, total:
        last = -1
        for item in itertools.islice(cam, limit):
            ms = max(int(round(item.t * 1000)), last + 1)
            last = ms
            assert clock.first is not None
            sent[ms] = clock.first + item.t  # from the grab, as for the camera stage
            rgb = cv2.cvtColor(item.image, cv2.COLOR_BGR2RGB)
            landmarker.detect_async(mp.Image(image_format=mp.ImageFormat.SRGB, data=rgb), ms)
            n += 1
        time.sleep(0.5)  # the last results
    lat = np.array(done) * 1000
    print("live (the same replay, LIVE_STREAM mode, detect_async):")
    report(
        "results",
        len(done),
        total.wall,
        total.cpu,
        f"; {n} images sent, {cam.dropped} dropped by the camera, {n - len(done)} by MediaPipe, "
        f"latency median {np.median(lat):.0f} ms, p90 {np.percentile(lat, 90):.0f} ms",
    )


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--video", type=Path, default=SHARED / "human_hand_video.mp4")
    p.add_argument("--model", type=Path, default=SHARED / "hand_landmarker.task")
    p.add_argument("--frames", type=int, default=None, help="only the first N frames")
    p.add_argument("--skip", default="", help="stages to skip, comma list")
    args = p.parse_args(argv)
    if not (args.video.is_file() and args.model.is_file()):
        print(f"no video or model at {args.video}, {args.model}", file=sys.stderr)
        return 2
    skip = {s.strip() for s in args.skip.split(",") if s.strip()}
    print(f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} (1 min)")
    stages = {
        "sequential": lambda: sequential(args.video, args.model, args.frames),
        "threaded": lambda: threaded(args.video, args.model, args.frames),
        "two-hands": lambda: sequential(
            args.video, args.model, args.frames, max_hands=2, name="max_hands=2"
        ),
        "half-size": lambda: sequential(
            args.video, args.model, args.frames, scale=0.5, name="half-size (640 x 360)"
        ),
        "camera": lambda: camera(args.video, args.model, args.frames),
        "live": lambda: live(args.video, args.model, args.frames),
    }
    for name, stage in stages.items():
        if name not in skip:
            stage()
            print(f"  (load average now {os.getloadavg()[0]:.2f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
