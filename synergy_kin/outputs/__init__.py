"""The outputs of a run: the directories of a mapping (``mapping``), a retargeting (``retarget``)
and a grasp (``grasp``), their plots (``plots``, ``grasp_plot``) and the overlay video of a
tracked hand (``overlay``). Each is written atomically through :mod:`synergy_kin.io`."""

from typing import TYPE_CHECKING

from synergy_kin._lazy import lazy_attributes

if TYPE_CHECKING:
    from synergy_kin.outputs.grasp import grasp_record, write_grasp_directory
    from synergy_kin.outputs.mapping import map_to_directory
    from synergy_kin.outputs.overlay import OverlayWriter
    from synergy_kin.outputs.retarget import retarget_to_directory

__getattr__, __dir__ = lazy_attributes(
    __name__,
    {
        "grasp_record": "synergy_kin.outputs.grasp",
        "write_grasp_directory": "synergy_kin.outputs.grasp",
        "map_to_directory": "synergy_kin.outputs.mapping",
        "OverlayWriter": "synergy_kin.outputs.overlay",
        "retarget_to_directory": "synergy_kin.outputs.retarget",
    },
)

__all__ = [
    "OverlayWriter",
    "grasp_record",
    "map_to_directory",
    "retarget_to_directory",
    "write_grasp_directory",
]
