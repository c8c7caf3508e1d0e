"""Outputs: atomic files and directories, the mapping run's directory, plots."""

from synergy_kin.io.atomic import (
    atomic_directory,
    prepare_output_dir,
    prepare_output_file,
    write_atomic,
)

__all__ = ["atomic_directory", "prepare_output_dir", "prepare_output_file", "write_atomic"]
