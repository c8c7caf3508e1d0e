"""Exception types of synergy_kin.

Every message names the problem and the fix, on one line, so that the CLI can print it as it is.
"""

from __future__ import annotations

__all__ = [
    "SynergyKinError",
    "HandError",
    "FrameError",
    "ConfigurationError",
    "SynergyError",
    "GeometryError",
    "MappingError",
    "SolverError",
    "OutputError",
    "UsageError",
    "SynergyKinWarning",
    "HandWarning",
    "SynergyWarning",
]


class SynergyKinError(ValueError):
    """Base class of every error raised on purpose by synergy_kin."""


class HandError(SynergyKinError):
    """A hand description (URDF, xacro, built-in name, config) cannot be loaded."""


class FrameError(SynergyKinError):
    """A frame or reference point name is unknown, duplicated, or too few were given."""


class ConfigurationError(SynergyKinError):
    """A joint configuration has the wrong length, is not finite, or lies outside the limits."""


class SynergyError(SynergyKinError):
    """A synergy basis is malformed or does not fit the hand it is used with."""


class GeometryError(SynergyKinError):
    """A point set given to a geometric routine is malformed (wrong shape, non-finite)."""


class MappingError(SynergyKinError):
    """A mapping cannot be built or run with the given inputs."""


class SolverError(SynergyKinError):
    """A joint-velocity solve failed or was asked for an unknown solver or backend."""


class OutputError(SynergyKinError):
    """An output path cannot be used (a file where a directory goes, not writable, ...)."""


class UsageError(SynergyKinError):
    """A command line is malformed: an option's value cannot be read, or options conflict."""


class SynergyKinWarning(UserWarning):
    """Base class of synergy_kin's warnings: something was changed or left out, work goes on."""


class HandWarning(SynergyKinWarning):
    """A hand loads for kinematics, but something (e.g. a mesh) is missing."""


class SynergyWarning(SynergyKinWarning):
    """Something was changed while reading a synergy basis (e.g. SynGrasp's virtual wrist)."""
