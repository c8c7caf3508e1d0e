# The package's names, one line each: type checkers read them here, and at run time
# lazy_loader.attach_stub (__init__.py) imports a name's module when the name is first used.
from .command import entry as entry
from .command import main as main
from .parser import build_parser as build_parser
from .signals import INTERRUPTED as INTERRUPTED
