# The package's names, one line each: type checkers read them here, and at run time
# lazy_loader.attach_stub (__init__.py) imports a name's module when the name is first used.
from .atomic import MARKER as MARKER
from .atomic import FileKind as FileKind
from .atomic import atomic_directory as atomic_directory
from .atomic import file_head as file_head
from .atomic import npz_has_array as npz_has_array
from .atomic import prepare_output_dir as prepare_output_dir
from .atomic import prepare_output_file as prepare_output_file
from .atomic import read_marker as read_marker
from .atomic import write_atomic as write_atomic
