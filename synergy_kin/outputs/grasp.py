"""The output directory of ``synergy-kin grasp``: ``grasp.json`` and ``grasp.png``, written
atomically (a temporary sibling directory swapped onto DIR at the end: :mod:`.atomic`).

``grasp.json`` holds the closed configuration ``q`` in the hand's joint order with the ``joints``,
the ``contacts`` (``points`` (n, 3) [m, hand base frame], ``normals`` (n, 3) into the object,
``links``, ``geometries``, ``fingers``, ``distances_m``), the Ferrari–Canny ``epsilon`` (L1, with
its parameters) and ``force_closure`` (ε > 0), the synergy grasp analysis (``cost``, the paper's
force-closure cost over the controllable internal forces, and its verdict; null with the reason
when it cannot run), the ``object`` with its pose, and the run's inputs and versions.
``grasp.png`` draws the hand at ``q``, the object, the contacts and their normals
(:func:`synergy_kin.outputs.grasp_plot.plot_grasp`).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from synergy_kin._version import versions
from synergy_kin.io.atomic import atomic_directory

if TYPE_CHECKING:
    from synergy_kin.grasp.analysis import GraspAnalysis
    from synergy_kin.grasp.closing import Closure
    from synergy_kin.grasp.epsilon import EpsilonQuality
    from synergy_kin.hands.hand import Hand

__all__ = ["GRASP_JSON", "GRASP_PNG", "grasp_record", "write_grasp_directory"]

#: The file of the run's results.
GRASP_JSON = "grasp.json"
#: The file of the run's figure.
GRASP_PNG = "grasp.png"


def _finite_or_none(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


def grasp_record(
    hand: Hand,
    closure: Closure,
    quality: EpsilonQuality | None,
    analysis: GraspAnalysis | None,
    inputs: dict[str, Any],
    *,
    analysis_note: str = "",
) -> dict[str, Any]:
    """What ``grasp.json`` holds (see the module documentation); ``quality`` None: no contact;
    ``analysis`` None: the analysis could not run, ``analysis_note`` says why."""
    c = closure.contacts
    record: dict[str, Any] = {
        "hand": hand.name,
        "joints": list(closure.joints),
        "q": closure.q.tolist(),
        "formed": closure.formed,
        "steps": closure.steps,
        "tolerance_m": closure.tolerance,
        "touched": dict(zip(hand.tip_frames, closure.touched, strict=True)),
        "contacts": {
            "n": c.n,
            "points": c.points.tolist(),
            "normals": c.normals.tolist(),
            "links": list(c.links),
            "geometries": list(c.geometries),
            "fingers": list(c.fingers),
            "distances_m": c.distances.tolist(),
        },
        "epsilon": 0.0 if quality is None else quality.epsilon,
        "force_closure": False if quality is None else quality.force_closure,
        "cost": None if analysis is None else _finite_or_none(analysis.cost),
        "synergy_force_closure": None if analysis is None else analysis.force_closure,
        "internal_forces": None if analysis is None else int(analysis.E.shape[1]),
        "object": closure.object.as_dict(),
        "inputs": inputs,
        "versions": versions(),
    }
    if analysis is None:
        record["analysis_note"] = analysis_note
    return record


def _json_ready(value: Any) -> Any:
    """``value`` with NaN and inf as null (strict JSON has no NaN), numpy scalars as numbers."""
    if isinstance(value, dict):
        return {k: _json_ready(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_ready(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def write_grasp_directory(
    out: str | Path,
    record: dict[str, Any],
    *,
    force: bool = False,
    hand: Hand | None = None,
    closure: Closure | None = None,
) -> Path:
    """Write a grasp's output directory atomically.

    Parameters
    ----------
    out
        The directory; an existing one is replaced only when empty or an earlier ``grasp``
        output (any synergy_kin output with ``force``).
    record
        What ``grasp.json`` holds (:func:`grasp_record`).
    force
        Let an earlier output of another command be replaced.
    hand, closure
        The hand and its closure: given both, ``grasp.png`` is drawn too (its title's ε is
        ``record["epsilon"]``).

    Returns
    -------
    Path
        ``out``.
    """
    with atomic_directory(out, "grasp", force=force) as tmp:
        (tmp / GRASP_JSON).write_text(json.dumps(_json_ready(record), indent=2))
        if hand is not None and closure is not None:
            # drawn inside the temporary directory: a failed figure leaves no half output
            from synergy_kin.outputs.grasp_plot import plot_grasp

            plot_grasp(hand, closure, tmp / GRASP_PNG, epsilon=float(record["epsilon"]))
    return Path(out)
