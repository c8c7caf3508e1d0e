"""The output directory of a mapping run, written atomically.

``DIR/mapping.json``
    inputs (hands, method, solver, synergies, start configurations, dt, duration, ż), versions,
    what the method chose (``method_choices``: the fingertip baseline's point pairs),
    k_sc, both virtual objects at the start, ``S_r`` at the start as a list of rows (robot joint
    order), and a summary of the run.
``DIR/trajectory.npz``
    the recorded arrays (keys in :mod:`synergy_kin.mapping.trajectory`).
``DIR/trajectory.png``
    the virtual-object centre, human scaled by k_sc against robot; ``DIR/joints.png`` the joints.

Everything is written into a temporary sibling directory that is swapped onto DIR at the end
(:func:`synergy_kin.io.atomic.atomic_directory`), so a failed run leaves no half-written output;
its marker ``DIR/.synergy_kin_output`` (written last) names the command, and an existing DIR is
replaced only when it is empty or such an output (of the same command, or with ``force``).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from synergy_kin._version import versions
from synergy_kin.io.atomic import atomic_directory, prepare_output_dir
from synergy_kin.mapping import Mapper, Trajectory
from synergy_kin.objects import VirtualObject
from synergy_kin.outputs.plots import plot_joints, plot_object_centres

__all__ = ["map_to_directory"]


def _object_json(obj: VirtualObject) -> dict[str, Any]:
    return {
        "kind": obj.kind,
        "center": obj.center.tolist(),
        "semi_axes": obj.semi_axes.tolist(),
        "axes": obj.axes.tolist(),
        "enclosing_sphere_radius": obj.radius,
        "observable_strains": obj.observable.tolist(),
    }


def map_to_directory(
    mapper: Mapper,
    zdot: np.ndarray,
    duration: float | None,
    dt: float,
    out: str | Path,
    inputs: dict[str, Any] | None = None,
    progress: Callable[[int, int], None] | None = None,
    *,
    command: str = "map",
    force: bool = False,
) -> tuple[Path, Trajectory]:
    """Run ``mapper`` from its start and write mapping.json, trajectory.npz and the plots.

    Parameters
    ----------
    mapper
        The mapping, reset to its start configurations first.
    zdot, duration, dt
        As :meth:`synergy_kin.Mapper.run`.
    out
        The output directory, written atomically. An existing one is replaced only when it is
        empty or an earlier output of ``command`` (any command's with ``force``); see
        :mod:`synergy_kin.io.atomic`.
    inputs
        The run's inputs as the caller names them, stored as they are in mapping.json.
    progress
        Passed to :meth:`synergy_kin.Mapper.run`.
    command
        What the output's marker records as its writer (``"map"``, ``"view"``).
    force
        Let an earlier output of another command be replaced.

    Returns
    -------
    (Path, Trajectory)
    """
    prepare_output_dir(out, command, force=force)  # fail before the run, not after it
    mapper.reset()
    start = mapper.state()
    S_r = mapper.synergy_matrix()
    traj = mapper.run(zdot, duration, dt, progress=progress)
    with atomic_directory(out, command, force=force) as tmp:
        human, robot = mapper.human, mapper.robot
        record = {
            "inputs": inputs or {},
            "versions": versions(),
            "human": {
                "name": human.name,
                "joints": list(human.joint_names),
                "points": list(human.point_names),
                "q0": start.q_h.tolist(),
            },
            "robot": {
                "name": robot.name,
                "joints": list(robot.joint_names),
                "points": list(robot.point_names),
                "q0": start.q_r.tolist(),
            },
            "method": mapper.method.name,
            "method_choices": mapper.method.choices(),  # e.g. the fingertip baseline's pairs
            "solver": mapper.solver.name,
            "k_sc": start.k_sc,
            "virtual_object_human": _object_json(start.object_h),
            "virtual_object_robot": _object_json(start.object_r),
            "S_r": S_r.tolist(),
            "S_r_rows": list(robot.joint_names),
            "summary": traj.summary(),
        }
        (tmp / "mapping.json").write_text(json.dumps(record, indent=2))
        traj.save_npz(tmp / "trajectory.npz")
        title = f"{human.name} -> {robot.name}, {mapper.method.name} + {mapper.solver.name}"
        plot_object_centres(traj, tmp / "trajectory.png", title=title + ": virtual-object centre")
        plot_joints(traj, tmp / "joints.png", title=title)
    return Path(out), traj
