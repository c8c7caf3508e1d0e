"""Files at the bottom of the layers: atomic files and directories that replace only
synergy_kin's own outputs, their markers and file heads. It imports nothing but the errors and
the version; the writers of a run's outputs are :mod:`synergy_kin.outputs`, above the library."""

from typing import TYPE_CHECKING

from synergy_kin._lazy import lazy_attributes

if TYPE_CHECKING:
    from synergy_kin.io.atomic import (
        MARKER,
        FileKind,
        atomic_directory,
        file_head,
        npz_has_array,
        prepare_output_dir,
        prepare_output_file,
        read_marker,
        write_atomic,
    )

__getattr__, __dir__ = lazy_attributes(
    __name__,
    {
        "MARKER": "synergy_kin.io.atomic",
        "FileKind": "synergy_kin.io.atomic",
        "atomic_directory": "synergy_kin.io.atomic",
        "file_head": "synergy_kin.io.atomic",
        "npz_has_array": "synergy_kin.io.atomic",
        "prepare_output_dir": "synergy_kin.io.atomic",
        "prepare_output_file": "synergy_kin.io.atomic",
        "read_marker": "synergy_kin.io.atomic",
        "write_atomic": "synergy_kin.io.atomic",
    },
)

__all__ = [
    "MARKER",
    "FileKind",
    "atomic_directory",
    "file_head",
    "npz_has_array",
    "prepare_output_dir",
    "prepare_output_file",
    "read_marker",
    "write_atomic",
]
