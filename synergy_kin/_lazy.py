"""Lazy package attributes (PEP 562): a package names what it offers and imports each module only
when one of its names is first used, so that ``import synergy_kin`` (and the command line's
argument checks) need none of the heavy dependencies."""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["lazy_attributes"]


def lazy_attributes(
    package: str, exports: Mapping[str, str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``__getattr__`` and ``__dir__`` for ``package`` whose name ``n`` comes from module
    ``exports[n]``; a name whose module is ``package.n`` and holds no ``n`` is that module (a
    subpackage), as ``synergy_kin.viz``, while ``grasp_matrix`` of
    ``synergy_kin.grasp.grasp_matrix`` is the function."""
    namespace = importlib.import_module(package).__dict__

    def __getattr__(name: str) -> Any:
        module = exports.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        imported = importlib.import_module(module)
        subpackage = module == f"{package}.{name}" and not hasattr(imported, name)
        value = imported if subpackage else getattr(imported, name)
        namespace[name] = value  # imported once: later look-ups are plain attributes
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(exports))

    return __getattr__, __dir__
