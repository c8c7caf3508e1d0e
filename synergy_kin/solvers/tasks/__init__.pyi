# The package's names, one line each: type checkers read them here, and at run time
# lazy_loader.attach_stub (__init__.py) imports a name's module when the name is first used.
from .pinch import PinchTask as PinchTask
from .points import PointsTask as PointsTask
from .points import ShapeTask as ShapeTask
from .posture import DampingTask as DampingTask
from .posture import PostureTask as PostureTask
from .task import Task as Task
from .tracking import TrackingTask as TrackingTask
from .velocity import VelocityTask as VelocityTask
