"""Browser view of a mapping run: both hands and their virtual objects, played in meshcat.

Two ways to look at it:

* :func:`export_html` writes one self-contained HTML file (meshcat's JavaScript and every mesh are
  embedded; no server, no network) that opens from ``file://``;
* :func:`show` starts a meshcat server on the loopback interface and returns a :class:`LiveView`
  whose ``url`` a browser opens.

:func:`build_scene` loads the scene into any ``meshcat.Visualizer``; :mod:`.scene` describes what
it draws and its node tree.
"""

from synergy_kin.viz.html_export import export_html
from synergy_kin.viz.live import LiveView, show
from synergy_kin.viz.scene import SceneInfo, build_scene, frame_indices
from synergy_kin.viz.style import HUMAN_COLOR, ROBOT_COLOR, SCENE_ROOT

__all__ = [
    "HUMAN_COLOR",
    "ROBOT_COLOR",
    "SCENE_ROOT",
    "SceneInfo",
    "LiveView",
    "build_scene",
    "export_html",
    "show",
    "frame_indices",
]
