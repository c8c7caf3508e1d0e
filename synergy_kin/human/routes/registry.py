"""The routes by name (light: what the command line and the settings check names against)."""

from __future__ import annotations

import importlib
from typing import Any

from synergy_kin.errors import MappingError

__all__ = ["BUILTIN_ROUTES", "ROUTES", "route_names", "route_class", "add_route"]

#: The built-in routes and the modules that register them, imported on first use.
BUILTIN_ROUTES: dict[str, str] = {
    "object": "synergy_kin.human.routes.object",
    "synergies": "synergy_kin.human.routes.synergies",
}
#: The built-in routes' names.
ROUTES: tuple[str, ...] = tuple(BUILTIN_ROUTES)
_REGISTRY: dict[str, Any] = {}


def add_route(name: str, cls: Any) -> None:
    """Register the route class ``cls`` as ``name`` (:func:`synergy_kin.human.routes.route.
    register_route` checks it first)."""
    _REGISTRY[name] = cls


def route_names() -> tuple[str, ...]:
    """The route names: the built-in ones, then those registered, in registration order."""
    return tuple(dict.fromkeys([*BUILTIN_ROUTES, *_REGISTRY]))


def route_class(name: str) -> Any:
    """The route class registered as ``name`` (a built-in one imported on first use)."""
    if name not in _REGISTRY and name in BUILTIN_ROUTES:
        importlib.import_module(BUILTIN_ROUTES[name])
    cls = _REGISTRY.get(name)
    if cls is None:
        raise MappingError(f"unknown route {name!r}; choose one of {', '.join(route_names())}")
    return cls
