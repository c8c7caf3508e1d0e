"""synergy_kin: map the postural synergies of a human hand onto robotic hands of any kinematics.

The method is the object-based mapping of Gioioso, Salvietti, Malvezzi and Prattichizzo: a virtual
object defined by reference points on the paradigmatic human hand moves and strains along the
synergies, and the robot hand's virtual object is made to do the same, scaled.

Each package's names are declared once, in its ``__init__.pyi`` (what type checkers read), and
imported on first use (scientific-python's lazy_loader, SPEC 1): ``import synergy_kin`` loads none
of the heavy dependencies (Pinocchio, numba, SciPy, matplotlib) until a name that needs them is
used.
"""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
