# The package's names, one line each: type checkers read them here, and at run time
# lazy_loader.attach_stub (__init__.py) imports a name's module when the name is first used.
from .fingertip import Fingertip as Fingertip
from .joint_to_joint import JointToJoint as JointToJoint
from .joint_to_joint import joint_to_joint_matrix as joint_to_joint_matrix
from .mapper import Mapper as Mapper
from .method import MappingMethod as MappingMethod
from .method import method_class as method_class
from .method import method_names as method_names
from .method import register_method as register_method
from .object_mapping import EllipsoidMapping as EllipsoidMapping
from .object_mapping import ObjectMapping as ObjectMapping
from .object_mapping import SphereMapping as SphereMapping
from .state import MappingState as MappingState
from .trajectory import ARRAY_KEYS as ARRAY_KEYS
from .trajectory import FIELDS as FIELDS
from .trajectory import Trajectory as Trajectory
from .trajectory import field_shape as field_shape
