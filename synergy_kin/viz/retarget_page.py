"""What the static page of a retargeting run shows over the scene: the time of the frame shown,
a legend, and how many of the run's frames the page keeps.

The overlay is HTML put after meshcat's viewer in the page (:func:`overlay_html`). Its script
reads the scene's clock on every browser frame: the x position of the node
``/meshcat/synergy_kin/clock``, which the animation moves from 0 to F - 1 over the F frames
(:mod:`.retarget_scene`), so it follows meshcat's animation clock whether the animation plays,
is paused, or is scrubbed or seeked (``viewer.animator.seek``), and needs nothing of meshcat's
internals beyond its scene tree. It writes the recording's time of the nearest frame [s], the
frame's number (1 to T), and "hand lost" when the tracker had lost the hand at it; and it keeps
them in ``window.synergyKinView`` (``frame``: the sample's index from 0, ``time`` [s], ``lost``,
``text``) for a script or a test to read.
"""

from __future__ import annotations

import html
import json
from typing import TYPE_CHECKING

import numpy as np

from synergy_kin.viz.style import (
    HUMAN_COLOR,
    OBJECT_COLOR,
    OBJECT_OPACITY,
    PATH_COLOR,
    POINT_COLOR,
    ROBOT_COLOR,
)

if TYPE_CHECKING:
    from synergy_kin.viz.retarget_info import RetargetSceneInfo

__all__ = ["overlay_html", "frames_note"]

_STYLE = """
#synergy-kin-overlay { position: fixed; top: 8px; left: 8px; z-index: 10; max-width: 26em;
  padding: 6px 10px; background: rgba(255, 255, 255, 0.85); border-radius: 4px;
  font: 13px/1.35 system-ui, sans-serif; color: #222; pointer-events: none; }
#synergy-kin-time { font: 600 20px/1.3 ui-monospace, monospace; white-space: pre; }
#synergy-kin-lost { color: #b00; font-weight: 600; }
#synergy-kin-overlay ul { margin: 4px 0 0; padding: 0; list-style: none; }
#synergy-kin-overlay li span { display: inline-block; width: 0.9em; height: 0.9em;
  margin-right: 0.4em; vertical-align: -0.1em; border-radius: 2px; }
#synergy-kin-note { margin-top: 4px; color: #555; }
"""

# Reads the clock node's x (the animation frame, interpolated between keys) on every browser
# frame; the nearest frame is the one shown.
_SCRIPT = """
(() => {
  const data = JSON.parse(document.getElementById("synergy-kin-data").textContent);
  const timeEl = document.getElementById("synergy-kin-time");
  const lostEl = document.getElementById("synergy-kin-lost");
  const width = String(data.n).length;
  let last = -1;
  function show(j) {
    const k = data.samples === null ? j : data.samples[j];
    const t = data.t[j], lost = data.lost[j] === "1";
    const text = "t = " + t.toFixed(2) + " s   frame " + String(k + 1).padStart(width) +
      " of " + data.n;
    timeEl.textContent = text;
    lostEl.hidden = !lost;
    window.synergyKinView = {frame: k, time: t, lost: lost, text: text};
  }
  function tick() {
    requestAnimationFrame(tick);
    if (typeof viewer === "undefined" || !viewer.scene_tree) return;
    const x = viewer.scene_tree.find(data.clock).object.position.x;
    const j = Math.min(data.t.length - 1, Math.max(0, Math.round(x)));
    if (j !== last) { last = j; show(j); }
  }
  show(0);
  tick();
})();
"""


def _css(rgb: tuple[float, float, float] | np.ndarray, alpha: float = 1.0) -> str:
    r, g, b = (int(round(255 * float(c))) for c in rgb[:3])
    return f"rgba({r}, {g}, {b}, {alpha:g})"


def frames_note(info: RetargetSceneInfo) -> str:
    """What the page says about the frames it keeps: every one, or how many of how many."""
    if info.every_frame:
        return f"every frame of the recording ({info.n_samples})"
    step = (info.n_samples - 1) / max(info.n_frames - 1, 1)
    return (
        f"{info.n_frames} of the recording's {info.n_samples} frames, about one in "
        f"{step:.3g}: the view keeps at most {info.n_frames}"
    )


def _legend(info: RetargetSceneInfo, robot_name: str) -> str:
    human = info.labels.get("human", "human")
    if "synergy" in human:
        what = (
            "skeleton: the paradigmatic hand fitted to the tracked keypoints, rebuilt from its "
            "first synergies (what the robot follows)"
        )
    else:
        what = "skeleton: the tracked keypoints (what the robot follows)"
    items = [
        (_css(HUMAN_COLOR), what),
        (_css(POINT_COLOR["human"]), "its landmarks"),
        (_css(OBJECT_COLOR["human"], OBJECT_OPACITY + 0.3), "human virtual object"),
        (_css(ROBOT_COLOR), f"robot: {robot_name}"),
        (_css(POINT_COLOR["robot"]), "its reference points"),
        (_css(OBJECT_COLOR["robot"], OBJECT_OPACITY + 0.3), "robot virtual object"),
        (_css(PATH_COLOR["human"]), "paths of the objects' centres"),
    ]
    rows = "".join(
        f'<li><span style="background: {color}"></span>{html.escape(text)}</li>'
        for color, text in items
    )
    return f"<ul>{rows}</ul>"


def overlay_html(info: RetargetSceneInfo, t: np.ndarray, robot_name: str) -> str:
    """The overlay of a retargeting page: the time display, the legend and the frames note.

    Parameters
    ----------
    info
        What :func:`~synergy_kin.viz.build_retarget_scene` loaded.
    t
        (T,) the run's times [s].
    robot_name
        The robot, for the legend.
    """
    idx = info.frame_indices
    data = {
        "clock": [p for p in info.clock.split("/") if p],
        "t": [round(float(v), 6) for v in np.asarray(t, dtype=float)[idx]],
        "lost": "".join("1" if h else "0" for h in np.asarray(info.held)[idx]),
        "samples": None if info.every_frame else [int(k) for k in idx],
        "n": info.n_samples,
    }
    # JSON inside <script>: "</" must not close the element
    payload = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    return (
        f"<style>{_STYLE}</style>"
        '<div id="synergy-kin-overlay">'
        '<div id="synergy-kin-time"></div>'
        '<div id="synergy-kin-lost" hidden>hand lost: the last tracked frame is shown</div>'
        f"{_legend(info, robot_name)}"
        f'<div id="synergy-kin-note">{html.escape(frames_note(info))}</div>'
        "</div>"
        f'<script id="synergy-kin-data" type="application/json">{payload}</script>'
        f"<script>{_SCRIPT}</script>"
    )
