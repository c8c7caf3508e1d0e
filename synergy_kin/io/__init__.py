"""Outputs: atomic files and directories that replace only synergy_kin's own outputs, the
mapping run's directory, plots."""

from synergy_kin.io.atomic import (
    MARKER,
    FileKind,
    atomic_directory,
    file_head,
    prepare_output_dir,
    prepare_output_file,
    read_marker,
    write_atomic,
)

__all__ = [
    "MARKER",
    "FileKind",
    "atomic_directory",
    "file_head",
    "prepare_output_dir",
    "prepare_output_file",
    "read_marker",
    "write_atomic",
]
