"""Every setting of a retargeting, in one frozen object that reads and writes TOML.

The :class:`~synergy_kin.Retargeter`, the command line and a dataset run share it: the command
line parses into it, ``retarget.json`` records it, a batch gives one per row.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np

from synergy_kin.errors import MappingError
from synergy_kin.human.calibrations import CALIBRATIONS
from synergy_kin.human.routes.registry import route_names

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["TRACKING_DAMPING", "RetargetConfig"]

#: The damping [m] of a damped solver given by name: the tracking follows the keypoints' noise
#: less (chosen on the synthetic benchmark: the jerk falls 4.5 times from 1e-3, the aperture and
#: spread r stay).
TRACKING_DAMPING = 0.3


@dataclass(frozen=True)
class RetargetConfig:
    """The settings of a retargeting (see :class:`synergy_kin.Retargeter` for their meaning).

    Attributes
    ----------
    route
        ``"object"`` or ``"synergies"``.
    solver, damping, backend
        The joint solve (``"qp"`` keeps the limits), its damping [m] (None:
        :data:`TRACKING_DAMPING`) and QP backend (None: daqp).
    method
        The virtual object: ``"ellipsoid"`` or ``"sphere"``.
    human_keypoints
        The landmarks whose object is tracked; None: the fingertips of the robot's fingers,
        paired finger by finger with its reference points.
    calibration
        ``"reference"``, ``"first"``, ``"open"`` or a frame number.
    robot_q0
        The robot's posture at the calibration [rad]; None: the posture whose points best match
        the human's calibration points at the hands' scale (``"open"``: the robot open).
    scale
        The robot's size against the human's; None: the ratio of their finger lengths.
    tip_weight
        How much of each tip's own motion, beyond what the object carries, the robot's paired
        point follows (0: the paper's object alone; 1: all of it).
    center_weight, pad, gain
        The tracking's (:class:`synergy_kin.human.tracking.ObjectTracker`).
    synergies, synergies_k, feed_forward
        The synergies route's basis file (None: the default basis), synergies kept (checked
        against the basis), and the rate map's feed-forward.
    rotation
        The 3 x 3 rotation (row by row) from the keypoints' frame to the keypoint frame, or None.
    left
        The keypoints are a left hand's (mirrored into a right one).
    collisions
        Keep the fingers apart (self-collision rows; a solver that enforces limits only).
    pinch
        Close the robot's thumb and index fingertips where the human's pinch.
    velocity_scale
        The robot's joint velocity limits times this (0: none; the position limits always hold).
    fps
        The frame rate of :meth:`synergy_kin.Retargeter.step` [1/s].
    """

    route: str = "object"
    solver: str = "qp"
    damping: float | None = None
    backend: str | None = None
    method: str = "ellipsoid"
    human_keypoints: tuple[int, ...] | None = None
    calibration: str | int = "reference"
    robot_q0: tuple[float, ...] | None = None
    scale: float | None = None
    tip_weight: float = 1.0
    center_weight: float = 0.3
    pad: float = 0.3
    gain: float = 1.0
    synergies: str | None = None
    synergies_k: int = 5
    feed_forward: bool = False
    rotation: tuple[float, ...] | None = None
    left: bool = False
    collisions: bool = True
    pinch: bool = True
    velocity_scale: float = 1.0
    fps: float = 30.0

    def __post_init__(self) -> None:
        for key in ("human_keypoints", "robot_q0", "rotation"):  # plain numbers, TOML-able
            value = getattr(self, key)
            if value is not None:
                cast = int if key == "human_keypoints" else float
                object.__setattr__(self, key, tuple(cast(v) for v in value))
        if self.route not in route_names():
            raise MappingError(
                f"unknown route {self.route!r}; choose one of {', '.join(route_names())}"
            )
        if self.method not in ("ellipsoid", "sphere"):
            raise MappingError(
                f"unknown virtual object {self.method!r}; choose ellipsoid or sphere"
            )
        cal = self.calibration
        if isinstance(cal, bool) or not (
            cal in CALIBRATIONS or (isinstance(cal, int) and cal >= 0)
        ):
            raise MappingError(
                f"unknown calibration {cal!r}; choose one of {', '.join(CALIBRATIONS)} or a "
                "frame number"
            )
        for name, low, high in (
            ("tip_weight", 0.0, 1.0),
            ("gain", 1e-12, 1.0),
            ("velocity_scale", 0.0, math.inf),
            ("pad", 0.0, math.inf),
        ):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and low <= value <= high):
                raise MappingError(f"{name} must be a number in [{low:g}, {high:g}], got {value!r}")
        for name in ("center_weight",):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise MappingError(f"{name} must be a finite number > 0, got {value!r}")
        if self.scale is not None and not (math.isfinite(self.scale) and self.scale > 0):
            raise MappingError(f"scale must be a number > 0, got {self.scale!r}")
        if self.damping is not None and not (math.isfinite(self.damping) and self.damping >= 0):
            raise MappingError(f"damping must be a number >= 0 [m], got {self.damping!r}")
        if self.rotation is not None and len(self.rotation) != 9:
            raise MappingError(
                "the keypoint rotation must be a 3 x 3 rotation matrix (9 numbers, row by row), "
                f"got {len(self.rotation)}"
            )

    # --------------------------------------------------------------------------------- changes
    def replace(self, **changes: Any) -> RetargetConfig:
        """A copy with ``changes`` (checked)."""
        return dataclasses.replace(self, **_coerced(changes))

    def with_arguments(
        self, options: dict[str, Any], **given: Any
    ) -> tuple[RetargetConfig, dict[str, Any]]:
        """A copy with the settings among ``options`` and the arguments ``given`` that are not
        None (the Retargeter's: a route, a solver name, a calibration name or number, a basis
        file, a posture), and the options that are no setting (a solver's)."""
        known = {f.name for f in fields(self)}
        settings = {k: v for k, v in options.items() if k in known}
        settings.update({k: v for k, v in given.items() if v is not None})
        rest = {k: v for k, v in options.items() if k not in known}
        return self.replace(**settings), rest

    @classmethod
    def from_options(cls, **options: Any) -> RetargetConfig:
        """A config from keyword options (lists become tuples), unknown names refused."""
        return cls(**_coerced(options))

    # ------------------------------------------------------------------------------------ TOML
    def as_dict(self) -> dict[str, Any]:
        """The settings, JSON- and TOML-ready (None values left out for TOML)."""
        out: dict[str, Any] = {}
        for f in fields(self):
            if f.name.startswith("_"):
                continue
            value = getattr(self, f.name)
            out[f.name] = list(value) if isinstance(value, tuple) else value
        return out

    def to_toml(self) -> str:
        """The settings as a TOML table (None values left out: they are the defaults)."""
        lines = ["# synergy_kin retargeting settings (synergy_kin.human.config.RetargetConfig)"]
        for key, value in self.as_dict().items():
            if value is not None:
                lines.append(f"{key} = {_toml_value(value)}")
        return "\n".join(lines) + "\n"

    @classmethod
    def from_toml(cls, text_or_path: str | Path) -> RetargetConfig:
        """Read settings written by :meth:`to_toml` (or by hand): a TOML file's path or text."""
        text = str(text_or_path)
        path = Path(text)
        if "\n" not in text and path.suffix == ".toml":
            if not path.is_file():
                raise MappingError(f"retargeting settings {text!r} not found; check the path")
            text = path.read_text()
        try:
            raw = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise MappingError(f"retargeting settings are not valid TOML ({exc})") from None
        return cls.from_options(**raw)


def _coerced(options: Mapping[str, Any]) -> dict[str, Any]:
    known = {f.name for f in fields(RetargetConfig) if not f.name.startswith("_")}
    unknown = sorted(set(options) - known)
    if unknown:
        raise MappingError(
            f"unknown retargeting settings {', '.join(unknown)}; known: {', '.join(sorted(known))}"
        )
    out = dict(options)
    k: Any = out.get("synergies_k")
    integral = isinstance(k, float | int) and float(k).is_integer()
    if not isinstance(k, bool) and (integral or getattr(getattr(k, "dtype", None), "kind", "")
                                    in ("i", "u")):  # fmt: skip
        out["synergies_k"] = int(k)
    for key in ("human_keypoints", "robot_q0", "rotation"):
        value = out.get(key)
        if value is not None and not isinstance(value, tuple):
            try:
                if key == "human_keypoints" and (isinstance(value, str) or np.ndim(value) != 1):
                    raise ValueError(value)
                out[key] = tuple(
                    (int(v) if key == "human_keypoints" else float(v)) for v in _flat(value)
                )
            except (TypeError, ValueError):
                if key == "human_keypoints":
                    raise MappingError(
                        f"human keypoints {value!r} must be two or more landmark indices 0-20"
                    ) from None
                raise MappingError(f"{key} must be a list of numbers, got {value!r}") from None
    return out


def _flat(value: Any) -> list[Any]:
    return list(np.asarray(value).reshape(-1).tolist())


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, float):
        return repr(value)
    return str(value)
