"""The lazy package attributes: every package's names are declared once, in its ``__init__.pyi``
(lazy_loader's stub, what type checkers read), every exported name is the object its module
defines (a function named like its module included, whichever was imported first), and
importing a package loads none of the heavy dependencies."""

from __future__ import annotations

import ast
import importlib
import subprocess
import sys
import types
from pathlib import Path

import pytest
from conftest import ROOT

PACKAGE = ROOT / "synergy_kin"
#: Every package of synergy_kin (an ``__init__.py``), by dotted name.
PACKAGES = sorted(
    ".".join(p.relative_to(ROOT).parts[:-1]) for p in PACKAGE.rglob("__init__.py")
)
#: The one line of a package's ``__init__.py`` after its docstring.
ATTACH = "__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)"


def _init(name: str) -> Path:
    return ROOT.joinpath(*name.split("."), "__init__.py")


def _declared(name: str) -> list[tuple[str, str | None]]:
    """(name, module relative to the package or None for a subpackage) of each declaration of
    the package's stub, in order."""
    stub = _init(name).with_suffix(".pyi")
    out = []
    for node in ast.parse(stub.read_text()).body:
        assert isinstance(node, ast.ImportFrom) and node.level == 1, (
            f"{stub.name} of {name}: only 'from .module import name as name' lines, not "
            f"{ast.unparse(node)!r}"
        )
        for alias in node.names:
            assert alias.asname == alias.name, f"{name}: declare {alias.name} as {alias.name}"
            out.append((alias.name, node.module))
    return out


def _stubbed() -> list[str]:
    return [n for n in PACKAGES if _init(n).with_suffix(".pyi").is_file()]


@pytest.mark.parametrize("name", PACKAGES)
def test_a_package_init_is_its_docstring_and_the_stub_s_names(name):
    """No name is written in an ``__init__.py``: it holds its docstring, and, when the package
    has names, the one line that attaches its stub."""
    body = ast.parse(_init(name).read_text()).body
    if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
        body = body[1:]
    code = [ast.unparse(node) for node in body]
    stub = _init(name).with_suffix(".pyi").is_file()
    assert code == (["import lazy_loader", ATTACH] if stub else []), name


@pytest.mark.parametrize("name", _stubbed())
def test_each_name_is_declared_once(name):
    declared = [n for n, _ in _declared(name)]
    twice = sorted({n for n in declared if declared.count(n) > 1})
    assert not twice, f"{name} declares {twice} more than once"
    assert sorted(declared) == sorted(importlib.import_module(name).__all__)


@pytest.mark.parametrize("name", _stubbed())
def test_every_exported_name_is_its_module_s_object(name):
    package = importlib.import_module(name)
    for attr, module in _declared(name):
        value = getattr(package, attr)
        if module is None:  # a subpackage, reachable as an attribute
            assert isinstance(value, types.ModuleType) and value.__name__ == f"{name}.{attr}"
            continue
        home = importlib.import_module(f"{name}.{module}")
        assert not isinstance(value, types.ModuleType), (name, attr)
        assert getattr(home, attr) is value, (name, attr)


def test_a_function_named_like_its_module_stays_the_function():
    """``synergy_kin.solvers.solve`` is the function after the module ``solvers/solve.py`` was
    imported by another one (the import machinery binds the module to the package's attribute
    of its name): checked in a fresh process, each such module imported first."""
    shadowed = [
        (name, module, attr)
        for name in _stubbed()
        for attr, module in _declared(name)
        if module is not None and module.split(".")[0] == attr
    ]
    assert shadowed, "no function shares its module's name: drop this test"
    code = "import importlib, types\n" + "".join(
        f"importlib.import_module({f'{n}.{m}'!r})\n"
        f"v = getattr(importlib.import_module({n!r}), {a!r})\n"
        f"assert not isinstance(v, types.ModuleType), {f'{n}.{a} is a module'!r}\n"
        for n, m, a in shadowed
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         timeout=120)  # fmt: skip
    assert out.returncode == 0, out.stderr


def test_importing_the_packages_loads_no_heavy_dependency():
    code = (
        "import sys, synergy_kin, synergy_kin.cli\n"
        + "".join(f"import {p}\n" for p in PACKAGES)
        + "heavy = [m for m in ('pinocchio', 'numba', 'scipy', 'matplotlib', 'yourdfpy', "
        "'trimesh', 'qpsolvers', 'meshcat', 'coal', 'mediapipe', 'cv2') if m in sys.modules]\n"
        "print(heavy)\n"
    )
    # kernels deferred as the executable does (compiled ones import numba by design)
    code = "from synergy_kin._kernels import jit; jit.defer()\n" + code
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         timeout=120)  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]", out.stdout
