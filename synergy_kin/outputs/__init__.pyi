# The package's names, one line each: type checkers read them here, and at run time
# lazy_loader.attach_stub (__init__.py) imports a name's module when the name is first used.
from .grasp import grasp_record as grasp_record
from .grasp import write_grasp_directory as write_grasp_directory
from .mapping import map_to_directory as map_to_directory
from .overlay import OverlayWriter as OverlayWriter
from .retarget import retarget_to_directory as retarget_to_directory
