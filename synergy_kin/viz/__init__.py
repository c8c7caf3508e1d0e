"""Browser view of a mapping run: both hands and their virtual objects, played in meshcat.

Two ways to look at it:

* :func:`export_html` writes one self-contained HTML file (meshcat's JavaScript and every mesh are
  embedded; no server, no network) that opens from ``file://``;
* :func:`show` starts a meshcat server on the loopback interface and returns a :class:`LiveView`
  whose ``url`` a browser opens.

:func:`build_scene` loads the scene into any ``meshcat.Visualizer``; :mod:`.scene` describes what
it draws and its node tree.

A retargeting run (a robot hand driven by a tracked human hand) has a view of its own:
:func:`export_retarget_html` writes it as one HTML file and :func:`build_retarget_scene` loads it
into a viewer (the human's 21 keypoints as a skeleton beside the robot hand, labelled, every
frame, the time of the frame shown over the page; :mod:`.retarget_scene`). A camera's
retargeting is shown as it comes by :class:`LiveRetargetView` (:mod:`.live_retarget`).

A closed grasp (:func:`synergy_kin.close_hand`) has one too: :func:`export_grasp_html` writes the
hand at its closed configuration, the object, the contacts and their friction cones as one HTML
file, and :func:`build_grasp_scene` loads them into a viewer (:mod:`.grasp_scene`).
"""

from typing import TYPE_CHECKING

from synergy_kin._lazy import lazy_attributes

if TYPE_CHECKING:
    from synergy_kin.viz.grasp_scene import (
        GraspSceneInfo,
        build_grasp_scene,
        export_grasp_html,
    )
    from synergy_kin.viz.html_export import (
        export_html,
    )
    from synergy_kin.viz.live import (
        LiveView,
        show,
    )
    from synergy_kin.viz.live_retarget import (
        LiveRetargetView,
    )
    from synergy_kin.viz.retarget_scene import (
        MAX_FRAMES,
        RetargetSceneInfo,
        build_retarget_scene,
        export_retarget_html,
    )
    from synergy_kin.viz.scene import SceneInfo, build_scene
    from synergy_kin.viz.scene_parts import frame_indices
    from synergy_kin.viz.style import (
        HUMAN_COLOR,
        ROBOT_COLOR,
        SCENE_ROOT,
    )

__getattr__, __dir__ = lazy_attributes(
    __name__,
    {
        "GraspSceneInfo": "synergy_kin.viz.grasp_scene",
        "build_grasp_scene": "synergy_kin.viz.grasp_scene",
        "export_grasp_html": "synergy_kin.viz.grasp_scene",
        "export_html": "synergy_kin.viz.html_export",
        "LiveView": "synergy_kin.viz.live",
        "show": "synergy_kin.viz.live",
        "LiveRetargetView": "synergy_kin.viz.live_retarget",
        "MAX_FRAMES": "synergy_kin.viz.retarget_scene",
        "RetargetSceneInfo": "synergy_kin.viz.retarget_scene",
        "build_retarget_scene": "synergy_kin.viz.retarget_scene",
        "export_retarget_html": "synergy_kin.viz.retarget_scene",
        "SceneInfo": "synergy_kin.viz.scene",
        "build_scene": "synergy_kin.viz.scene",
        "frame_indices": "synergy_kin.viz.scene",
        "HUMAN_COLOR": "synergy_kin.viz.style",
        "ROBOT_COLOR": "synergy_kin.viz.style",
        "SCENE_ROOT": "synergy_kin.viz.style",
    },
)

__all__ = [
    "HUMAN_COLOR",
    "ROBOT_COLOR",
    "SCENE_ROOT",
    "SceneInfo",
    "RetargetSceneInfo",
    "GraspSceneInfo",
    "LiveView",
    "LiveRetargetView",
    "MAX_FRAMES",
    "build_scene",
    "build_retarget_scene",
    "build_grasp_scene",
    "export_html",
    "export_grasp_html",
    "export_retarget_html",
    "show",
    "frame_indices",
]
