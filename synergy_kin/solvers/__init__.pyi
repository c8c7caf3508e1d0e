# The package's names, one line each: type checkers read them here, and at run time
# lazy_loader.attach_stub (__init__.py) imports a name's module when the name is first used.
from .damping import Damping as Damping
from .damping import smallest_singular_value as smallest_singular_value
from .dls import DlsSolver as DlsSolver
from .limits.collision import SelfCollisionLimit as SelfCollisionLimit
from .limits.joint import JointLimits as JointLimits
from .limits.limit import Limit as Limit
from .pinv import PinvSolver as PinvSolver
from .qp import QP_BACKENDS as QP_BACKENDS
from .qp import QpSolver as QpSolver
from .qp import qp_backends as qp_backends
from .solve import Solution as Solution
from .solve import solve as solve
from .solver import Solver as Solver
from .solver import make_solver as make_solver
from .solver import register_solver as register_solver
from .solver import solver_names as solver_names
from .tasks.task import Task as Task
