"""Outputs: atomic files and directories, the mapping run's directory, plots."""

from typing import TYPE_CHECKING

from synergy_kin._lazy import lazy_attributes

if TYPE_CHECKING:
    from synergy_kin.io.atomic import (
        atomic_directory,
        prepare_output_dir,
        prepare_output_file,
        write_atomic,
    )

__getattr__, __dir__ = lazy_attributes(
    __name__,
    {
        "atomic_directory": "synergy_kin.io.atomic",
        "prepare_output_dir": "synergy_kin.io.atomic",
        "prepare_output_file": "synergy_kin.io.atomic",
        "write_atomic": "synergy_kin.io.atomic",
    },
)

__all__ = ["atomic_directory", "prepare_output_dir", "prepare_output_file", "write_atomic"]
