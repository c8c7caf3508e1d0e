"""The summary of a dataset run: one row per (recording, robot) pair, ``OUT/summary.csv``.

Columns (:data:`COLUMNS`): ``recording``, ``robot``, ``status`` (``ok``: retargeted and written
now; ``skipped``: its complete output from an earlier run is kept; ``failed``: see ``error``),
``frames``, ``held`` (frames whose last target was held: tracking lost), ``us_per_frame``
(median time per frame [µs]), ``aperture_r`` and ``spread_r`` (the fidelity measures of
``retarget.json``), ``error`` (one line: what went wrong and what to do), ``kind``
(``keypoints``, ``angles``, ``video``), ``route``, ``seconds`` (the pair's time in its worker,
reading and writing included [s]), ``solve_seconds`` (its frames' time [s]), ``worker`` (host and
process id), ``worker_peak_mb`` (that worker's peak resident memory so far [MB]), ``output`` (the
pair's directory, relative to OUT), ``source`` (the recording file) and ``notes`` (warnings,
``;`` apart). An empty cell is a value that does not apply (a failed pair's frames) or is undefined
(an r of a motion without variance). Rows are in the order of the pairs (recordings, then robots),
not in the order they finished.

What is said of a robot hand (its warnings on loading, such as meshes not found, and what the
retargeting leaves out for it) is in the ``notes`` of the first row of that robot only, after the
pair's own: it is the same for every pair of the robot, and a column that repeats one long
sentence in every row buries the pairs' own notes. :attr:`PairResult.robot_notes` has it for
every row.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

from synergy_kin.io.atomic import FileKind, file_head, write_atomic

__all__ = [
    "STATUSES",
    "COLUMNS",
    "SUMMARY_FILE",
    "PairResult",
    "BatchSummary",
    "summary_csv",
    "write_summary",
    "read_summary",
]

#: What became of a pair.
STATUSES = ("ok", "failed", "skipped")


@dataclass(frozen=True)
class PairResult:
    """What became of one (recording, robot) pair (the columns of the module docstring)."""

    recording: str
    robot: str
    status: str
    frames: int | None = None
    held: int | None = None
    us_per_frame: float | None = None
    aperture_r: float | None = None
    spread_r: float | None = None
    error: str = ""
    kind: str = ""
    route: str = ""
    seconds: float | None = None
    solve_seconds: float | None = None
    worker: str = ""
    worker_peak_mb: float | None = None
    output: str = ""
    source: str = ""
    #: the pair's own warnings
    notes: tuple[str, ...] = ()
    #: what is said of the robot hand (the same for each pair of it; not a column of its own)
    robot_notes: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"status {self.status!r}; one of {', '.join(STATUSES)}")


#: The columns of ``summary.csv``.
COLUMNS: tuple[str, ...] = tuple(f.name for f in fields(PairResult) if f.name != "robot_notes")
_HEADER = ",".join(COLUMNS)
#: The summary file: recognised by its header row.
SUMMARY_FILE = FileKind(
    "batch summary",
    f"a summary is recognised by its header row {_HEADER[:40]}...",
    lambda path: file_head(path, len(_HEADER) + 2).decode("utf-8", "replace").splitlines()[:1]
    == [_HEADER],
)
_DIGITS = {"us_per_frame": 1, "aperture_r": 6, "spread_r": 6, "seconds": 4, "solve_seconds": 4,
           "worker_peak_mb": 1}  # fmt: skip


def _cell(name: str, value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        if not math.isfinite(value):
            return ""
        return f"{value:.{_DIGITS.get(name, 6)}f}"
    return " ".join(str(value).split())  # one line


def summary_csv(rows: Sequence[PairResult]) -> str:
    """The text of ``summary.csv`` for ``rows`` (a robot's notes in its first row only)."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(COLUMNS)
    said: dict[str, set[str]] = {}
    for row in rows:
        values = asdict(row)
        of_robot = said.setdefault(row.robot, set())
        robot_notes = [n for n in row.robot_notes if n not in of_robot]
        of_robot.update(robot_notes)
        values["notes"] = "; ".join(dict.fromkeys([*row.notes, *robot_notes]))
        writer.writerow([_cell(c, values[c]) for c in COLUMNS])
    return buffer.getvalue()


def write_summary(path: str | Path, rows: Sequence[PairResult]) -> Path:
    """Write ``summary.csv`` atomically (an existing file is replaced only when it is a summary
    synergy_kin wrote); returns the path."""
    return write_atomic(path, summary_csv(rows), SUMMARY_FILE)


def read_summary(path: str | Path) -> list[dict[str, str]]:
    """The rows of a ``summary.csv`` as text (column -> cell)."""
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


@dataclass(frozen=True)
class BatchSummary:
    """A dataset run's result: every pair's row and the totals.

    Attributes
    ----------
    rows
        One :class:`PairResult` per pair, in the pairs' order (an interrupted run: the pairs
        that finished).
    pairs
        How many pairs the run had.
    wall_seconds
        The run's wall time [s] (from the start of the workers).
    path
        ``OUT/summary.csv``, or None if it could not be written.
    """

    rows: tuple[PairResult, ...]
    pairs: int
    wall_seconds: float
    path: Path | None = None

    def count(self, status: str) -> int:
        """How many pairs have ``status``."""
        return sum(1 for r in self.rows if r.status == status)

    @property
    def failed(self) -> tuple[PairResult, ...]:
        """The rows of the pairs that failed."""
        return tuple(r for r in self.rows if r.status == "failed")

    @property
    def frames(self) -> int:
        """Frames retargeted by this run (its ``ok`` pairs)."""
        return sum(r.frames or 0 for r in self.rows if r.status == "ok")

    @property
    def frames_per_second(self) -> float:
        """Frames retargeted per second of wall time."""
        return self.frames / self.wall_seconds if self.wall_seconds > 0 else float("nan")

    @property
    def complete(self) -> bool:
        """Every pair has a row (the run was not interrupted)."""
        return len(self.rows) == self.pairs

    def totals(self) -> str:
        """One line: pairs done, failed, skipped, frames, wall time, frames per second."""
        left = self.pairs - len(self.rows)
        rest = f", {left} not run (interrupted)" if left else ""
        return (
            f"{self.pairs} pairs: {self.count('ok')} done, {self.count('failed')} failed, "
            f"{self.count('skipped')} skipped{rest}; {self.frames} frames in "
            f"{self.wall_seconds:.1f} s, {self.frames_per_second:.0f} frames/s"
        )
