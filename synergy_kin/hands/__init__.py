"""What a hand is: its description (URDF, xacro), its Pinocchio model with joint order, limits,
coupling and start, its reference points and fingertips, its named fingers, its config file, the
built-in hands."""

from typing import TYPE_CHECKING

from synergy_kin._lazy import lazy_attributes

if TYPE_CHECKING:
    from synergy_kin.hands.builtin import (
        BUILTIN_HANDS,
        builtin_config_path,
        example_robot_data_dir,
        package_dirs_for,
        resolve_source,
    )
    from synergy_kin.hands.config import (
        HandConfig,
        read_config,
    )
    from synergy_kin.hands.coupling import (
        JointCoupling,
        Mimic,
    )
    from synergy_kin.hands.description import (
        expand_xacro,
        read_description,
    )
    from synergy_kin.hands.fingers import (
        FINGER_NAMES,
        Finger,
        HandFingers,
        name_fingers,
    )
    from synergy_kin.hands.hand import (
        Hand,
    )
    from synergy_kin.hands.loading import (
        load_hand,
    )
    from synergy_kin.hands.reference import (
        ReferencePoint,
        ReferencePointLike,
    )

__getattr__, __dir__ = lazy_attributes(
    __name__,
    {
        "BUILTIN_HANDS": "synergy_kin.hands.builtin",
        "builtin_config_path": "synergy_kin.hands.builtin",
        "example_robot_data_dir": "synergy_kin.hands.builtin",
        "package_dirs_for": "synergy_kin.hands.builtin",
        "resolve_source": "synergy_kin.hands.builtin",
        "HandConfig": "synergy_kin.hands.config",
        "read_config": "synergy_kin.hands.config",
        "JointCoupling": "synergy_kin.hands.coupling",
        "Mimic": "synergy_kin.hands.coupling",
        "expand_xacro": "synergy_kin.hands.description",
        "read_description": "synergy_kin.hands.description",
        "FINGER_NAMES": "synergy_kin.hands.fingers",
        "Finger": "synergy_kin.hands.fingers",
        "HandFingers": "synergy_kin.hands.fingers",
        "name_fingers": "synergy_kin.hands.fingers",
        "Hand": "synergy_kin.hands.hand",
        "load_hand": "synergy_kin.hands.loading",
        "ReferencePoint": "synergy_kin.hands.reference",
        "ReferencePointLike": "synergy_kin.hands.reference",
    },
)

__all__ = [
    "BUILTIN_HANDS",
    "FINGER_NAMES",
    "Finger",
    "HandFingers",
    "Hand",
    "HandConfig",
    "JointCoupling",
    "Mimic",
    "ReferencePoint",
    "ReferencePointLike",
    "builtin_config_path",
    "example_robot_data_dir",
    "expand_xacro",
    "load_hand",
    "name_fingers",
    "package_dirs_for",
    "read_config",
    "read_description",
    "resolve_source",
]
