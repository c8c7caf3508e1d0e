"""The package's version (``synergy_kin.__version__``) and the versions every output records.

At the bottom of the layers: an output's marker, a synergy file, a page's generator tag and the
command line's ``--version`` read it here, below the package that re-exports it.
"""

from __future__ import annotations

import functools
import platform
from importlib import metadata

__all__ = ["__version__", "versions"]

try:
    __version__ = metadata.version("synergy_kin")
except metadata.PackageNotFoundError:  # a source tree that was never installed
    __version__ = "0+unknown"


@functools.cache
def _package_versions() -> tuple[tuple[str, str], ...]:
    # read once per process: the metadata lookups cost ~20 ms, a dataset's pair reads them each
    out = []
    for dist in ("synergy_kin", "pin", "numpy", "scipy", "qpsolvers", "daqp", "proxsuite"):
        try:
            out.append((dist, metadata.version(dist)))
        except metadata.PackageNotFoundError:
            out.append((dist, "not installed"))
    return tuple(out)


def versions() -> dict[str, str]:
    """Versions of Python and of the packages that shape the results, and how the compiled
    kernels ran (a first run's are plain Python until numba's cache is filled)."""
    from synergy_kin._kernels import jit

    return {
        "python": platform.python_version(), "kernels": jit.describe(), **dict(_package_versions())
    }
