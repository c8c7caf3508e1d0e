"""What a hand is: its description (URDF, xacro), its Pinocchio model with joint order, limits,
coupling and start, its reference points and fingertips, its named fingers, its config file, the
built-in hands."""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
