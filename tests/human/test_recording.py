"""Reading recordings of a human hand (synergy_kin.human.recording): keypoints and joint angles
from .npy, .npz and .csv, their times, and the errors of files that are wrong."""

from __future__ import annotations

import pathlib
import pickle

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.human import read_joint_angles, read_keypoints
from synergy_kin.human.frames import hand_size
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.recording import check_angles, check_keypoints

T = 6


@pytest.fixture(scope="module")
def joint_names() -> tuple[str, ...]:
    return tuple(HandFit().hand.joint_names)


@pytest.fixture
def keypoints(rng) -> np.ndarray:
    """T frames of a hand about 9 cm from wrist to middle MCP, with noise."""
    fit = HandFit()
    base = fit.hand.positions(fit.hand.start) @ fit.frame.T
    return base[None] + rng.normal(scale=0.002, size=(T, 21, 3))


@pytest.fixture
def angles(rng, joint_names) -> np.ndarray:
    return rng.uniform(-0.3, 1.0, size=(T, len(joint_names)))


def _raises(match: str, fn, *args, **kwargs) -> str:
    """The one-line message of the ConfigurationError that ``fn`` raises."""
    with pytest.raises(sk.ConfigurationError, match=match) as info:
        fn(*args, **kwargs)
    message = str(info.value)
    assert "\n" not in message
    assert isinstance(info.value, sk.SynergyKinError)
    return message


def _write_csv(path: pathlib.Path, rows: np.ndarray, header: list[str] | None = None) -> None:
    lines = [",".join(header)] if header is not None else []
    lines += [",".join(repr(float(v)) for v in row) for row in rows]
    path.write_text("\n".join(lines) + "\n")


# ------------------------------------------------------------------------------ keypoints


def test_keypoints_from_npy(tmp_path, keypoints):
    path = tmp_path / "kp.npy"
    np.save(path, keypoints)
    rec = read_keypoints(path, fps=30.0)
    assert rec.kind == "keypoints" and len(rec) == T
    assert np.array_equal(rec.frames, keypoints)
    assert np.allclose(rec.t, np.arange(T) / 30.0)
    assert rec.source == "kp.npy"


def test_keypoints_from_a_flat_npy(tmp_path, keypoints):
    path = tmp_path / "kp.npy"
    np.save(path, keypoints.reshape(T, 63))
    assert np.array_equal(read_keypoints(str(path), fps=10.0).frames, keypoints)


def test_keypoints_from_npz_with_and_without_t(tmp_path, keypoints):
    t = np.array([0.0, 0.03, 0.07, 0.1, 0.2, 0.25])
    np.savez(tmp_path / "with_t.npz", keypoints=keypoints, t=t)
    for fps in (None, 25.0, 25.2):  # none, or one that agrees with the times' median rate
        rec = read_keypoints(tmp_path / "with_t.npz", fps=fps)
        assert np.array_equal(rec.frames, keypoints)
        assert np.array_equal(rec.t, t)
        assert rec.time_source == "the t array of with_t.npz" and rec.frame_rate == 25.0
    message = _raises("drop fps", read_keypoints, tmp_path / "with_t.npz", fps=30.0)
    assert "25 frames/s" in message and "fps 30" in message
    np.savez(tmp_path / "no_t.npz", keypoints=keypoints)
    rec = read_keypoints(tmp_path / "no_t.npz", fps=25.0)
    assert np.allclose(rec.t, np.arange(T) / 25.0)
    assert rec.time_source == "fps" and rec.frame_rate == 25.0
    _raises("fps", read_keypoints, tmp_path / "no_t.npz")


def test_keypoints_npz_without_the_key(tmp_path, keypoints):
    np.savez(tmp_path / "kp.npz", points=keypoints)
    message = _raises("no array keypoints", read_keypoints, tmp_path / "kp.npz", fps=30.0)
    assert "points" in message


@pytest.mark.parametrize("with_header", [False, True])
@pytest.mark.parametrize("with_t", [False, True])
def test_keypoints_from_csv(tmp_path, keypoints, with_header, with_t):
    t = np.linspace(0.5, 1.0, T)
    rows = keypoints.reshape(T, 63)
    header = [f"{c}{i}" for i in range(21) for c in "xyz"]
    if with_t:
        rows = np.column_stack([t, rows])
        header = ["t", *header]
    path = tmp_path / "kp.csv"
    _write_csv(path, rows, header if with_header else None)
    rec = read_keypoints(path, fps=None if with_t else 50.0)
    assert np.allclose(rec.frames, keypoints, atol=1e-15)
    assert np.allclose(rec.t, t if with_t else np.arange(T) / 50.0)


def test_keypoints_csv_comments_and_txt(tmp_path, keypoints):
    path = tmp_path / "kp.txt"
    _write_csv(path, keypoints.reshape(T, 63))
    path.write_text("# from a tracker\n" + path.read_text())
    assert np.allclose(read_keypoints(path, fps=30.0).frames, keypoints)


def test_keypoints_keep_nan_frames(tmp_path, keypoints):
    keypoints[2] = np.nan
    np.save(tmp_path / "kp.npy", keypoints)
    rec = read_keypoints(tmp_path / "kp.npy", fps=30.0)
    assert np.isnan(rec.frames[2]).all() and np.isfinite(rec.frames[[0, 1, 3]]).all()


def test_keypoints_of_the_wrong_shape(tmp_path, keypoints):
    np.save(tmp_path / "kp.npy", keypoints[:, :20])
    message = _raises("shape", read_keypoints, tmp_path / "kp.npy", fps=30.0)
    assert "(6, 20, 3)" in message and "(T, 21, 3)" in message
    _write_csv(tmp_path / "kp.csv", keypoints.reshape(T, 63)[:, :60])
    _raises("60 values per row", read_keypoints, tmp_path / "kp.csv", fps=30.0)


@pytest.mark.parametrize(("factor", "hint"), [(1000.0, "millimetres"), (1.0 / 0.09, "other units"),
                                              (0.01, "other units")])  # fmt: skip
def test_keypoints_in_other_units(tmp_path, keypoints, factor, hint):
    """A hand 1000 times too large (mm), 1 m from wrist to knuckle (no unit of
    OTHER_UNITS makes a hand of it), or 1 mm."""
    np.save(tmp_path / "kp.npy", keypoints * factor)
    message = _raises(hint, read_keypoints, tmp_path / "kp.npy", fps=30.0)
    assert "wrist to middle knuckle" in message


# a child's, an adult's and a large hand, wrist to middle MCP [m] (hands ~0.12-0.25 m long)
@pytest.mark.parametrize("size", [0.055, 0.09, 0.13])
@pytest.mark.parametrize(("per_m", "units"), [(100.0, "centimetres"), (1000.0, "millimetres")])
def test_centimetres_are_told_from_millimetres(tmp_path, keypoints, size, per_m, units):
    """The units are read from the hand's size: a hand in cm is called cm and divided by 100,
    in mm by 1000, each file written as a user would."""
    kp = keypoints * (size / float(np.median(hand_size(keypoints))))
    np.save(tmp_path / "kp.npy", kp * per_m)
    message = _raises(units, read_keypoints, tmp_path / "kp.npy", fps=30.0)
    assert f"divide by {per_m:g}" in message
    other = "millimetres" if units == "centimetres" else "centimetres"
    assert other not in message
    # dividing as told gives back a hand in metres, which reads
    np.save(tmp_path / "fixed.npy", np.load(tmp_path / "kp.npy") / per_m)
    assert read_keypoints(tmp_path / "fixed.npy", fps=30.0).frames.shape == kp.shape


def test_one_frame_in_other_units_is_named_when_read(tmp_path, keypoints):
    """The recording's median hand is in metres, one frame is in millimetres: reading it names
    the frame, as retargeting it would."""
    mixed = keypoints.copy()
    mixed[2] *= 1000.0
    np.save(tmp_path / "kp.npy", mixed)
    message = _raises("millimetres", read_keypoints, tmp_path / "kp.npy", fps=30.0)
    assert "kp.npy frame 2" in message


def test_keypoints_with_inf_or_all_nan():
    bad = np.zeros((2, 21, 3))
    bad[:, 9, 2] = 0.09
    bad[1, 3, 0] = np.inf
    _raises("inf", check_keypoints, bad)
    _raises("every frame is NaN", check_keypoints, np.full((3, 21, 3), np.nan))
    _raises("not numbers", check_keypoints, [["a"] * 3] * 21)


@pytest.mark.parametrize("t", [[0.0, 0.1, 0.1, 0.2, 0.3, 0.4], [0.0, 0.1, 0.05, 0.2, 0.3, 0.4],
                               [0.0, 0.1, np.nan, 0.2, 0.3, 0.4], [0.0, 0.1, 0.2]])  # fmt: skip
def test_keypoint_times_must_increase(tmp_path, keypoints, t):
    np.savez(tmp_path / "kp.npz", keypoints=keypoints, t=np.array(t))
    _raises("strictly increasing", read_keypoints, tmp_path / "kp.npz")


@pytest.mark.parametrize("fps", [0.0, -30.0, float("nan"), float("inf")])
def test_bad_frame_rate(tmp_path, keypoints, fps):
    np.save(tmp_path / "kp.npy", keypoints)
    _raises("fps must be a positive", read_keypoints, tmp_path / "kp.npy", fps=fps)


def _payload(marker: pathlib.Path) -> np.ndarray:
    """An object array whose unpickling would create ``marker`` (pickle runs Path.touch)."""

    class Payload:
        def __reduce__(self):
            return (pathlib.Path.touch, (marker,))

    arr = np.empty(1, dtype=object)
    arr[0] = Payload()
    return arr


def test_the_payload_runs_code_when_unpickled(tmp_path):
    marker = tmp_path / "was_unpickled"
    np.save(tmp_path / "x.npy", _payload(marker), allow_pickle=True)
    np.load(tmp_path / "x.npy", allow_pickle=True)
    assert marker.exists()


def test_a_pickled_npy_is_refused_not_loaded(tmp_path):
    marker = tmp_path / "was_unpickled"
    np.save(tmp_path / "kp.npy", _payload(marker), allow_pickle=True)
    message = _raises("cannot read kp.npy", read_keypoints, tmp_path / "kp.npy", fps=30.0)
    assert "Python objects" in message and "allow_pickle" not in message
    np.save(tmp_path / "q.npy", _payload(marker), allow_pickle=True)
    _raises("cannot read q.npy", read_joint_angles, tmp_path / "q.npy", ["a", "b"], fps=30.0)
    assert not marker.exists()


def test_a_pickled_npz_is_refused_not_loaded(tmp_path):
    marker = tmp_path / "was_unpickled"
    np.savez(tmp_path / "kp.npz", keypoints=_payload(marker))
    message = _raises("as .npz", read_keypoints, tmp_path / "kp.npz", fps=30.0)
    assert "Python objects" in message and "allow_pickle" not in message
    np.savez(tmp_path / "q.npz", t=_payload(marker), angles=np.zeros((2, 2)))
    _raises("as .npz", read_joint_angles, tmp_path / "q.npz", ["a", "b"])
    assert not marker.exists()


@pytest.mark.parametrize(
    ("content", "what"),
    [
        (b"0.1,0.2,0.3\n0.4,0.5,0.6\n", "it looks like text: '0.1,0.2,0.3'"),
        (b"", "it is empty"),
        (pickle.dumps([1.0, 2.0]), "Python pickle, which is never read"),
        (b"\x00\x01\xfe\xff" * 8, "binary data of another format"),
    ],
)
@pytest.mark.parametrize("suffix", [".npy", ".npz"])
def test_a_file_that_is_not_numpy_says_what_it_is(tmp_path, content, what, suffix):
    """A file named .npy or .npz that numpy did not write: one line saying what it is not, what
    it looks like and what to give, never numpy's advice to unpickle it."""
    path = tmp_path / f"kp{suffix}"
    path.write_bytes(content)
    kind = "a NumPy .npy array file" if suffix == ".npy" else "a NumPy .npz archive"
    for read in (
        lambda: read_keypoints(path, fps=30.0),
        lambda: read_joint_angles(path, ["a", "b"], fps=30.0),
    ):
        message = _raises(f"cannot read kp{suffix}: it is not {kind}", read)
        assert what in message and "or a .csv" in message
        assert "allow_pickle" not in message


def test_npy_and_npz_swapped_are_named(tmp_path, keypoints):
    with open(tmp_path / "kp.npy", "wb") as fh:  # a file handle keeps the name as it is given
        np.savez(fh, keypoints=keypoints)
    message = _raises("not a NumPy .npy array file", read_keypoints, tmp_path / "kp.npy", fps=30)
    assert "it is a NumPy .npz archive: name it kp.npz" in message
    with open(tmp_path / "kp.npz", "wb") as fh:
        np.save(fh, keypoints)
    message = _raises("not a NumPy .npz archive", read_keypoints, tmp_path / "kp.npz", fps=30)
    assert "it is a NumPy .npy array file: name it kp.npy" in message


@pytest.mark.parametrize("suffix", [".pkl", ".pickle", ".pt"])
def test_pickle_suffixes_are_refused(tmp_path, keypoints, suffix):
    path = tmp_path / f"kp{suffix}"
    path.write_bytes(pickle.dumps(keypoints))
    _raises("pickled files are not read", read_keypoints, path, fps=30.0)


@pytest.mark.parametrize("name", ["kp.json", "kp.h5", "kp"])
def test_unknown_suffix(tmp_path, name):
    path = tmp_path / name
    path.write_text("{}")
    _raises("cannot read keypoints from a", read_keypoints, path, fps=30.0)


def test_missing_file(tmp_path, joint_names):
    _raises("not found", read_keypoints, tmp_path / "nowhere.npy", fps=30.0)
    _raises("not found", read_joint_angles, tmp_path / "nowhere.csv", joint_names, fps=30.0)


def test_a_csv_with_text_in_a_row(tmp_path):
    (tmp_path / "kp.csv").write_text("x0,y0\n0.1,0.2\n0.3,abc\n")
    _raises("not a number", read_keypoints, tmp_path / "kp.csv", fps=30.0)


# --------------------------------------------------------------------------- joint angles


def test_angles_from_npy_and_npz(tmp_path, angles, joint_names):
    np.save(tmp_path / "q.npy", angles)
    rec = read_joint_angles(tmp_path / "q.npy", joint_names, fps=20.0)
    assert rec.kind == "angles"
    assert np.array_equal(rec.frames, angles)
    assert np.allclose(rec.t, np.arange(T) / 20.0)
    t = np.cumsum(np.full(T, 0.04))
    np.savez(tmp_path / "q.npz", angles=angles, t=t)
    rec = read_joint_angles(tmp_path / "q.npz", joint_names)
    assert np.array_equal(rec.frames, angles) and np.array_equal(rec.t, t)
    np.savez(tmp_path / "q2.npz", q=angles)  # the other key the docstring's reader accepts
    assert np.array_equal(read_joint_angles(tmp_path / "q2.npz", joint_names, 30.0).frames, angles)


def test_angles_csv_header_in_any_order_is_read_by_name(tmp_path, rng, angles, joint_names):
    order = rng.permutation(len(joint_names))
    t = np.arange(T) * 0.1 + 2.0
    header = ["t", *[joint_names[i] for i in order]]
    rows = np.column_stack([t, angles[:, order]])
    # t among the joints, not first
    header.insert(5, header.pop(0))
    rows = np.column_stack([rows[:, 1:6], rows[:, 0], rows[:, 6:]])
    _write_csv(tmp_path / "q.csv", rows, header)
    rec = read_joint_angles(tmp_path / "q.csv", joint_names, fps=10.0)  # agrees with t
    assert np.allclose(rec.frames, angles, atol=1e-15)
    assert np.allclose(rec.t, t)


@pytest.mark.parametrize("with_t", [False, True])
def test_angles_csv_without_header(tmp_path, angles, joint_names, with_t):
    t = np.arange(T) * 0.02
    rows = np.column_stack([t, angles]) if with_t else angles
    _write_csv(tmp_path / "q.csv", rows)
    rec = read_joint_angles(tmp_path / "q.csv", joint_names, fps=None if with_t else 10.0)
    assert np.allclose(rec.frames, angles, atol=1e-15)
    assert np.allclose(rec.t, t if with_t else np.arange(T) / 10.0)


def test_angles_csv_with_an_unknown_or_missing_column(tmp_path, angles, joint_names):
    header = list(joint_names)
    header[3] = "thumb_j9"
    _write_csv(tmp_path / "q.csv", angles, header)
    message = _raises("unknown columns thumb_j9", read_joint_angles, tmp_path / "q.csv",
                      joint_names, fps=30.0)  # fmt: skip
    assert joint_names[3] in message  # and names the joint it lacks
    _write_csv(tmp_path / "q2.csv", angles[:, :-1], list(joint_names[:-1]))
    message = _raises("lacks joints", read_joint_angles, tmp_path / "q2.csv", joint_names, 30.0)
    assert joint_names[-1] in message


def test_angles_of_the_wrong_shape_or_in_degrees(tmp_path, angles, joint_names):
    np.save(tmp_path / "q.npy", angles[:, :19])
    message = _raises("shape", read_joint_angles, tmp_path / "q.npy", joint_names, fps=30.0)
    assert "(T, 20)" in message
    np.save(tmp_path / "deg.npy", np.degrees(angles))
    _raises("degrees", read_joint_angles, tmp_path / "deg.npy", joint_names, fps=30.0)
    _raises("inf", check_angles, np.full((2, 3), np.inf), 3)
    _raises("every frame has NaN", check_angles, np.full((2, 3), np.nan), 3)


def test_angles_npz_without_the_key(tmp_path, angles, joint_names):
    np.savez(tmp_path / "q.npz", joints=angles)
    _raises("no array angles or q", read_joint_angles, tmp_path / "q.npz", joint_names, 30.0)


def test_one_frame_is_a_recording(joint_names):
    assert check_angles(np.zeros(len(joint_names)), len(joint_names)).shape == (1, 20)
    kp = np.zeros((21, 3))
    kp[9] = [0.0, 0.0, 0.08]
    assert check_keypoints(kp).shape == (1, 21, 3)
