# The package's names, one line each: type checkers read them here, and at run time
# lazy_loader.attach_stub (__init__.py) imports a name's module when the name is first used.
from .collision import CollisionStep as CollisionStep
from .collision import SelfCollisionLimit as SelfCollisionLimit
from .joint import JointLimits as JointLimits
from .limit import Limit as Limit
from .limit import LimitStep as LimitStep
