"""The output directory of a retargeting run, written atomically.

``DIR/trajectory.npz``
    the run's arrays (:meth:`synergy_kin.Retargeter.run`): ``t``, ``q_r``, ``robot_joints``, the
    input frames (``keypoints`` or ``angles``), the objects; for the synergies route also ``q_h``
    and ``z``.
``DIR/retarget.json``
    settings (the :class:`~synergy_kin.human.config.RetargetConfig`), versions, the frame rate
    used and where it came from (``--fps`` or the file's ``t`` column), frames, frames held,
    median and p90 time per frame [µs], the steps whose self-collision rows could not be met
    within the joint limits (``infeasible_steps``), the calibration (the robot's start and
    calibration posture, the hands' scale, the point pairs), the fidelity measures (aperture and
    spread r, jerk, the pinch, the deepest penetration: :mod:`synergy_kin.human.fidelity`), how
    often each joint was at a position or velocity limit, for the synergies route the synergy
    reconstruction error.
``DIR/keypoints.npz``
    for a video or camera input, the tracked recording (``synergy-kin track``'s format).
``DIR/trajectory.png``
    aperture and spread of both hands and the robot's joints against time (unless ``plot`` is
    False: a dataset run writes it only when asked).

Everything is written into a temporary sibling directory swapped onto DIR at the end, so a failed
run leaves no half-written output; an existing DIR is replaced only when it is empty or an earlier
``retarget`` output (any synergy_kin output with ``force``): :mod:`synergy_kin.io.atomic`.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from synergy_kin._version import versions
from synergy_kin.human import Recording, Retargeter
from synergy_kin.human.fidelity import (
    fidelity,
    limit_binding,
    penetration,
    pinch_closure,
    thumb_and_index,
)
from synergy_kin.io.atomic import atomic_directory, prepare_output_dir
from synergy_kin.mapping import Trajectory
from synergy_kin.outputs.plots import plot_retarget

__all__ = ["retarget_record", "write_retarget_directory", "retarget_to_directory"]


def _json_ready(value: Any) -> Any:
    """``value`` with NaN and inf as null (strict JSON has no NaN)."""
    if isinstance(value, dict):
        return {k: _json_ready(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_json_ready(v) for v in value]
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


def retarget_record(
    retargeter: Retargeter,
    recording: Recording,
    traj: Trajectory,
    inputs: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """What ``retarget.json`` holds for the run ``traj`` of ``retargeter`` on ``recording``: the
    settings, the calibration, the times, the fidelity measures and the limits that bound."""
    robot = retargeter.robot
    thumb, index = thumb_and_index(robot)
    solved = ~traj.held
    # the human the measures compare with: the person's keypoints when the input has them (the
    # synergies route's rebuilt hand is what the robot followed, not what the person did)
    human = traj.keypoints if "keypoints" in traj.arrays else traj.landmarks
    us = traj.ns[solved] / 1e3 if solved.any() else np.zeros(1)
    record: dict[str, Any] = {
        "inputs": inputs or {},
        "settings": retargeter.config.as_dict(),
        "versions": versions(),
        "route": retargeter.route,
        "method": retargeter.method,
        "solver": retargeter.solver.name,
        "calibration": traj.meta["calibration"],
        "robot": {
            "name": robot.name,
            "joints": list(robot.joint_names),
            "points": list(robot.point_names),
            "start": retargeter.start_q.tolist(),
            "q0": retargeter.robot_q0.tolist(),
            "scale": retargeter.scale,
            "point_pairs": {r: list(p) for r, p in retargeter.point_pairs.items()},
        },  # fmt: skip
        "input": {"kind": recording.kind, "source": recording.source},
        # the rate the run used (a file's t column wins over an fps that agrees with it)
        "frame_rate": {"fps": recording.frame_rate, "from": recording.time_source},
        "frames": len(traj),
        "frames_held": int(traj.held.sum()),
        # steps whose self-collision rows could not be met within the joint limits (each kept
        # the limits alone; the step's collision check still shortened it)
        "infeasible_steps": int(traj.meta.get("infeasible_steps", 0)),
        "us_per_frame": {"median": float(np.median(us)), "p90": float(np.percentile(us, 90))},
        "fidelity": {
            **fidelity(human, traj.p_r, traj.q_r, thumb, index),
            "robot_thumb": robot.point_names[thumb],
            "robot_index": robot.point_names[index],
        },
        "within_limits": bool(
            np.all((traj.q_r >= robot.lower - 1e-9) & (traj.q_r <= robot.upper + 1e-9))
        ),
        "limits": limit_binding(robot, traj.q_r, traj.t, retargeter.tracker.joint_limits.velocity),
        "notes": list(retargeter.notes),
    }
    if robot.has_geometry():
        record["fidelity"]["pinch"] = pinch_closure(robot, traj.q_r, human, thumb, index)
        record["fidelity"]["penetration_m"] = penetration(robot, traj.q_r)
    if retargeter.route == "synergies":
        error = traj.reconstruction_error[solved]
        record["synergies_k"] = int(retargeter.S_k.shape[1])
        record["reconstruction_error_rad"] = {
            "median": float(np.median(error)) if error.size else float("nan"),
            "max": float(np.max(error)) if error.size else float("nan"),
        }
    return record


def write_retarget_directory(
    out: str | Path,
    traj: Trajectory,
    record: dict[str, Any],
    *,
    extra: Mapping[str, bytes] | None = None,
    force: bool = False,
    plot: bool = True,
) -> Path:
    """Write a retargeting run's directory (see the module docstring), ``extra`` files (name ->
    contents) too, atomically; returns the directory. ``plot``: draw ``trajectory.png``."""
    robot_points = traj.robot_points
    thumb = robot_points.index(record["fidelity"]["robot_thumb"])
    index = robot_points.index(record["fidelity"]["robot_index"])
    with atomic_directory(out, "retarget", force=force) as tmp:
        (tmp / "retarget.json").write_text(json.dumps(_json_ready(record), indent=2))
        traj.save_npz(tmp / "trajectory.npz")
        for name, data in (extra or {}).items():
            (tmp / name).write_bytes(data)
        if plot:
            title = (
                f"{record['input']['source']} -> {record['robot']['name']} ({record['route']}, "
                f"{record['solver']})"
            )
            plot_retarget(traj, thumb, index, tmp / "trajectory.png", title=title)
    return Path(out)


def retarget_to_directory(
    retargeter: Retargeter,
    recording: Recording,
    out: str | Path,
    inputs: dict[str, Any] | None = None,
    progress: Callable[[int, int], None] | None = None,
    *,
    force: bool = False,
    extra: Mapping[str, bytes] | None = None,
    plot: bool = True,
) -> tuple[Path, Trajectory, dict[str, Any]]:
    """Run ``retargeter`` on ``recording`` from the start and write the run's directory.

    Parameters
    ----------
    retargeter
        The retargeting, reset first.
    recording
        Keypoints or joint angles with their times.
    out
        The output directory, written atomically. An existing one is replaced only when it is
        empty or an earlier ``retarget`` output (see :mod:`synergy_kin.io.atomic`).
    inputs
        The run's inputs as the caller names them, stored as they are in retarget.json.
    progress
        Called with (frames done, frames) along the run.
    force
        Let an earlier output of another command be replaced.
    extra
        More files to write into the directory (name -> contents).
    plot
        Draw ``trajectory.png`` (a dataset run leaves it out unless asked: it costs more than
        the rest of the directory).

    Returns
    -------
    (Path, Trajectory, dict)
        The directory, the trajectory and the record written to retarget.json.
    """
    prepare_output_dir(out, "retarget", force=force)  # fail before the run, not after it
    traj = retargeter.run(recording.frames, t=recording.t, progress=progress)
    record = retarget_record(retargeter, recording, traj, inputs)
    written = write_retarget_directory(out, traj, record, extra=extra, force=force, plot=plot)
    return written, traj, record
