"""A dataset run's plan: its pairs, what every worker is given, and every check that can fail
before a pair runs.

Whatever is wrong with the run as a whole — no recording found, an unknown robot hand, settings
that do not hold, a solver no worker could know, an output folder that is not a batch's, a video
without the video extra or its model, Ray not installed — is an error here, before anything is
written. Whatever is wrong with one recording (corrupt, wrong shape, millimetres, no hand) is
found by its pair, which fails alone.

Settings, last wins: :class:`~synergy_kin.human.config.RetargetConfig`'s defaults, the batch's
``config`` (``--settings FILE`` and the options of the command line), a manifest row's
``settings`` file, the row's settings columns.
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from synergy_kin.datasets.items import (
    HAND_SIDES,
    Item,
    check_names,
    find_recordings,
    robot_name,
    robot_source,
)
from synergy_kin.datasets.manifest import ManifestRow, read_manifest, settings_file
from synergy_kin.datasets.reading import KINDS, VIDEO_SUFFIXES
from synergy_kin.datasets.root import check_root
from synergy_kin.datasets.setup import Detection, WorkerSetup
from synergy_kin.errors import MappingError, UsageError
from synergy_kin.human.config import RetargetConfig

if TYPE_CHECKING:
    from synergy_kin.solvers import Solver

__all__ = ["BatchPlan", "plan_batch"]


@dataclass(frozen=True)
class BatchPlan:
    """A checked dataset run (:func:`plan_batch`).

    Attributes
    ----------
    items
        The pairs, recordings then robots.
    setup
        What every worker is given.
    workers
        Worker processes (or Ray actors; None: one per CPU of the cluster).
    ray
        The Ray address (``"local"``, ``"auto"``, ``ray://...``), or None for the local pool.
    """

    items: tuple[Item, ...]
    setup: WorkerSetup
    workers: int | None
    ray: str | None = None

    @property
    def out(self) -> Path:
        """The batch's output folder."""
        return self.setup.out


def _row_items(
    row: ManifestRow,
    manifest: Path,
    robots: Sequence[str],
    config: RetargetConfig,
    fps: float | None,
    hand: str,
) -> list[Item]:
    where = row.where
    try:
        row_config = config
        if row.settings is not None:
            row_config = row_config.replace(**settings_file(row.settings, where))
        row_config = _absolute_synergies(row_config.replace(**row.options), manifest.parent)
    except MappingError as exc:
        raise UsageError(f"{where}: {exc}") from None
    if row.kind is not None and row.kind not in KINDS:
        raise UsageError(f"{where}: kind {row.kind!r}; give one of {', '.join(KINDS)}")
    side = row.hand or ("left" if row_config.left else hand)
    if side not in HAND_SIDES:
        raise UsageError(f"{where}: hand {row.hand!r}; give right or left")
    chosen = [robot_source(row.robot, manifest.parent)] if row.robot is not None else robots
    if not chosen:
        raise UsageError(f"{where} names no robot and no --robot (robots=) is given; give one")
    base = manifest.resolve().parent
    if row.name is not None:
        name = row.name
    elif row.recording.is_relative_to(base):
        name = row.recording.relative_to(base).with_suffix("").as_posix()
    else:
        name = row.recording.stem
    return [
        Item(row.recording, name, r, robot_name(r), row_config, row.kind,
             row.fps if row.fps is not None else fps, side, where)  # fmt: skip
        for r in chosen
    ]


def _absolute_synergies(config: RetargetConfig, base: Path) -> RetargetConfig:
    """A synergy basis file named relative to ``base`` made absolute (a worker may run
    elsewhere)."""
    if config.synergies is None or Path(config.synergies).is_absolute():
        return config
    path = base / config.synergies
    return config.replace(synergies=str(path.resolve())) if path.is_file() else config


def _solver_classes(items: Sequence[Item]) -> tuple[type[Solver], ...]:
    """The classes of the solvers the pairs name that are not built in (for the workers), each
    known here or an error."""
    from synergy_kin.solvers.solver import BUILTIN_SOLVERS, solver_class, solver_names

    classes: list[type[Solver]] = []
    for name in sorted({item.config.solver for item in items}):
        cls = solver_class(name)
        if cls is None:
            raise UsageError(
                f"unknown solver {name!r}; choose one of {', '.join(solver_names())}, or import "
                "the module that registers it (--import MODULE, imports=[...])"
            )
        if name not in BUILTIN_SOLVERS:
            classes.append(cls)
    return tuple(classes)


def _check_videos(items: Sequence[Item], detection: Detection) -> None:
    videos = [i for i in items if i.kind == "video" or (
        i.kind is None and i.recording.suffix.lower() in VIDEO_SUFFIXES)]  # fmt: skip
    if not videos:
        return
    from synergy_kin._optional import import_cv2, import_mediapipe
    from synergy_kin.human.landmark_model import resolve_model

    import_cv2()
    import_mediapipe()
    resolve_model(detection.model)


def plan_batch(
    recordings: str | os.PathLike[str] | Sequence[str | os.PathLike[str]] | None,
    robots: str | Sequence[str] | None,
    out: str | os.PathLike[str],
    *,
    manifest: str | os.PathLike[str] | None = None,
    config: RetargetConfig | None = None,
    fps: float | None = None,
    hand: str = "right",
    plots: bool = False,
    workers: int | None = None,
    ray: str | bool | None = None,
    detection: Detection | None = None,
    imports: Sequence[str] = (),
    package_dirs: Sequence[str] | None = None,
) -> BatchPlan:
    """Check a dataset run and list its pairs (the parameters of
    :func:`synergy_kin.retarget_many`).

    Raises
    ------
    SynergyKinError
        Anything wrong with the run as a whole (see the module docstring); nothing is written.
    """
    out = Path(out)
    config = _absolute_synergies(config or RetargetConfig(), Path.cwd())
    detection = detection or Detection()
    if workers is not None and (isinstance(workers, bool) or int(workers) != workers
                                or workers < 1):  # fmt: skip
        raise UsageError(f"workers {workers!r}; give a number of processes >= 1")
    if hand not in HAND_SIDES:
        raise UsageError(f"hand {hand!r}; give right or left")
    if fps is not None and not (fps > 0):
        raise UsageError(f"fps {fps!r}; give a frame rate > 0 [1/s]")
    check_root(out)
    for module in imports:
        try:
            importlib.import_module(module)
        except ImportError as exc:
            raise UsageError(f"cannot import {module!r} ({exc}); check --import") from None
    given = [robots] if isinstance(robots, str) else list(robots or [])
    sources = list(dict.fromkeys(robot_source(r) for r in given))
    side = "left" if config.left else hand
    items: list[Item] = []
    if manifest is not None:
        path = Path(manifest)
        for row in read_manifest(path):
            items += _row_items(row, path, sources, config, fps, side)
    if recordings is not None:
        inputs = [recordings] if isinstance(recordings, str | os.PathLike) else list(recordings)
        if not sources and inputs:
            raise UsageError("no robot hand given; pass --robot NAME|PATH (robots=[...])")
        for path, name in find_recordings(inputs, exclude=[out]):
            items += [Item(path, name, r, robot_name(r), config, None, fps, side) for r in sources]
    if not items:
        raise UsageError("no recording given; pass folders, files or globs, or --manifest FILE")
    check_names(items)
    solvers = _solver_classes(items)
    from synergy_kin.hands import load_hand

    for source in dict.fromkeys(item.robot for item in items):  # each loads, or exit 2 now
        load_hand(source, package_dirs=list(package_dirs or []) or None)
    _check_videos(items, detection)
    address: str | None = None
    if ray is not None and ray is not False:
        from synergy_kin.datasets.ray_backend import import_ray

        import_ray()
        address = "local" if ray is True else str(ray)
    setup = WorkerSetup(
        out=out.resolve(), plots=plots, detection=detection, imports=tuple(imports),
        solvers=solvers, package_dirs=tuple(package_dirs or ()),
    )  # fmt: skip
    if workers is None and address is None:
        from synergy_kin.datasets.pool import default_workers

        workers = default_workers()
    return BatchPlan(tuple(items), setup, workers, address)
