"""The package's layers, read from its source: every import (at module level, type-only or in a
function) goes to a layer below its own or within its own package without a circle; no module
imports a private name of another package, nor ``signal`` outside the command line; no module
grows past 600 lines."""

from __future__ import annotations

import ast
from collections import defaultdict
from pathlib import Path

import pytest
from conftest import ROOT

PACKAGE = ROOT / "synergy_kin"
#: The layers, bottom first: a module imports only from its own layer or those before it.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("_kernels",),
    ("errors", "_math", "_files", "_optional", "_text", "_version", "warmup"),
    ("io",),
    ("objects",),
    ("hands",),
    ("synergies",),
    ("solvers",),
    ("mapping",),
    ("human",),
    ("grasp",),
    ("paper",),
    ("outputs",),
    ("datasets",),
    ("viz",),
    ("cli",),
    ("__init__",),
)
LAYER = {name: i for i, names in enumerate(LAYERS) for name in names}
MAX_LINES = 600


def _modules() -> dict[str, Path]:
    out = {}
    for path in PACKAGE.rglob("*.py"):
        parts = list(path.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _target(name: str) -> str | None:
    """The module of ``name`` (a module, or a name in one)."""
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def _imports(path: Path) -> list[tuple[str, str]]:
    """Every (imported module, name) of a module's source; name "" for a plain import."""
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out += [(node.module, a.name) for a in node.names]
        elif isinstance(node, ast.Import):
            out += [(a.name, "") for a in node.names]
    return out


def _layer(module: str) -> int:
    parts = module.split(".")
    return LAYER["__init__"] if len(parts) == 1 else LAYER.get(parts[1], -1)


def _package(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def _stub(package: str) -> dict[str, str]:
    """The module of each name a package declares in its ``__init__.pyi`` (lazy_loader's stub:
    ``from .mod import name as name``), so that an import of the name is an edge to its module
    (the package's ``__init__.py`` imports nothing)."""
    path = MODULES[package].with_suffix(".pyi")
    out = {}
    if path.is_file():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level == 1:
                for a in node.names:
                    module = f"{package}.{node.module}" if node.module else f"{package}.{a.name}"
                    out[a.asname or a.name] = module
    return out


def _graph() -> dict[str, set[str]]:
    edges: dict[str, set[str]] = defaultdict(set)
    for module, path in MODULES.items():
        for imported, name in _imports(path):
            if not imported.startswith("synergy_kin"):
                continue
            full = f"{imported}.{name}" if name else imported
            target = _target(full) if full in MODULES else _target(imported)
            targets = {target}
            declared = _stub(imported) if full not in MODULES and imported in MODULES else {}
            if name in declared:  # a name of a lazy package: its module too
                targets.add(_target(declared[name]))
            edges[module] |= {t for t in targets if t and t != module}
    return edges


def test_every_module_is_in_a_layer():
    unknown = sorted(
        {_package(m) for m in MODULES if len(m.split(".")) > 1 and _package(m) not in LAYER}
    )
    assert not unknown, f"packages in no layer: {unknown}; add them to LAYERS"


def test_imports_go_down_the_layers():
    upward = [
        f"{a} -> {b}"
        for a, targets in _graph().items()
        for b in targets
        if _package(b) != _package(a) and _layer(b) > _layer(a)
    ]
    assert not upward, "\n".join(sorted(upward))


def test_no_circle_of_imports():
    edges = _graph()
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    circles: list[list[str]] = []

    def visit(v: str) -> None:  # Tarjan's strongly connected components
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in edges.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                circles.append(sorted(component))

    for module in MODULES:
        if module not in index:
            visit(module)
    assert not circles, "\n".join(" <-> ".join(c) for c in circles)


def test_no_private_name_of_another_package_is_imported():
    private = [
        f"{module}: {imported}.{name}"
        for module, path in MODULES.items()
        for imported, name in _imports(path)
        if imported.startswith("synergy_kin")
        and name.startswith("_")
        and not name.startswith("__")
        and _package(imported) != _package(module)
    ]
    assert not private, "\n".join(private)


def test_signals_are_the_command_lines_alone():
    users = [
        module
        for module, path in MODULES.items()
        if _package(module) != "cli" and any(i == "signal" for i, _ in _imports(path))
    ]
    assert not users, f"signal handled outside synergy_kin.cli: {users}"


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_module_is_over_600_lines(module):
    lines = MODULES[module].read_text().count("\n")
    assert lines <= MAX_LINES, f"{module} has {lines} lines"
