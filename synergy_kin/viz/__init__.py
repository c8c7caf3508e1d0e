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

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
