# The package's names, one line each: type checkers read them here, and at run time
# lazy_loader.attach_stub (__init__.py) imports a name's module when the name is first used.
from .builtin import BUILTIN_HANDS as BUILTIN_HANDS
from .builtin import builtin_config_path as builtin_config_path
from .builtin import example_robot_data_dir as example_robot_data_dir
from .builtin import package_dirs_for as package_dirs_for
from .builtin import resolve_source as resolve_source
from .config import HandConfig as HandConfig
from .config import read_config as read_config
from .coupling import JointCoupling as JointCoupling
from .coupling import Mimic as Mimic
from .description import expand_xacro as expand_xacro
from .description import read_description as read_description
from .fingers import FINGER_NAMES as FINGER_NAMES
from .fingers import Finger as Finger
from .fingers import HandFingers as HandFingers
from .fingers import name_fingers as name_fingers
from .hand import Hand as Hand
from .loading import load_hand as load_hand
from .reference import ReferencePoint as ReferencePoint
from .reference import ReferencePointLike as ReferencePointLike
