# The package's names, one line each: type checkers read them here, and at run time
# lazy_loader.attach_stub (__init__.py) imports a name's module when the name is first used.
from .registry import BUILTIN_ROUTES as BUILTIN_ROUTES
from .registry import ROUTES as ROUTES
from .registry import route_class as route_class
from .registry import route_names as route_names
