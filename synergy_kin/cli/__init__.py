"""Command-line interface ``synergy-kin``: parses arguments and calls the library, nothing more.

Every error the library raises on purpose is printed as one line on stderr and exits with code 2;
an interrupted command (Ctrl-C) prints one line and exits with 130, its outputs left as they were.
The parser and the argument checks import none of the heavy dependencies, so that a mistyped
command fails at once; each command imports what it uses.
"""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
