# The package's names, one line each: type checkers read them here, and at run time
# lazy_loader.attach_stub (__init__.py) imports a name's module when the name is first used.
from .hooks import RunHooks as RunHooks
from .items import Item as Item
from .plan import BatchPlan as BatchPlan
from .plan import plan_batch as plan_batch
from .run import BatchInterrupted as BatchInterrupted
from .run import retarget_many as retarget_many
from .run import run_plan as run_plan
from .setup import Detection as Detection
from .setup import WorkerSetup as WorkerSetup
from .summary import BatchSummary as BatchSummary
from .summary import PairResult as PairResult
from .summary import read_summary as read_summary
