"""The output options of the commands that write (``--out``, ``--html``, ``--force``), checked
before any work: a refused path costs the user nothing but a one-line error
(:mod:`synergy_kin.io.atomic` says what may be replaced)."""

from __future__ import annotations

import argparse
from pathlib import Path

from synergy_kin.errors import UsageError

__all__ = ["add_force_option", "check_run_outputs"]


def add_force_option(p: argparse.ArgumentParser) -> None:
    """``--force``: what it lets an output replace, and what never."""
    p.add_argument(
        "--force",
        action="store_true",
        help="let an output replace an earlier synergy-kin output of another command, or "
        "overwrite a file synergy-kin did not write (a directory that is not a synergy-kin "
        "output is never replaced)",
    )


def check_run_outputs(out: str | None, html: str | None, command: str, force: bool) -> None:
    """Check a run's output directory ``out`` and its HTML view ``html`` (either may be None)."""
    from synergy_kin.io import prepare_output_dir, prepare_output_file

    if out is not None:
        prepare_output_dir(out, command, force=force)
    if html is None:
        return
    if out is not None and Path(html).resolve().is_relative_to(Path(out).resolve()):
        # the directory is swapped as a whole: the view would be lost, or refuse the next run
        raise UsageError(
            f"--html {html} is inside --out {out}, which is replaced as a whole; write the view "
            f"outside it (e.g. {Path(out).name}.html)"
        )
    from synergy_kin.viz.html_export import HTML_VIEW

    prepare_output_file(html, HTML_VIEW, force=force)
