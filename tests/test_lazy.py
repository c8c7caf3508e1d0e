"""The lazy package attributes: every exported name is the object its module defines (a function
named like its module included), and importing a package loads none of the heavy
dependencies."""

from __future__ import annotations

import importlib
import pkgutil
import subprocess
import sys
import types

import pytest
from conftest import ROOT

import synergy_kin

PACKAGES = ["synergy_kin"] + [
    f"synergy_kin.{m.name}" for m in pkgutil.iter_modules(synergy_kin.__path__) if m.ispkg
]


@pytest.mark.parametrize("name", PACKAGES)
def test_every_exported_name_is_its_module_s_object(name):
    package = importlib.import_module(name)
    for attr in getattr(package, "__all__", ()):
        value = getattr(package, attr)
        if isinstance(value, types.ModuleType):  # a subpackage, reachable as an attribute
            assert value.__name__ == f"{name}.{attr}"
            continue
        home = getattr(value, "__module__", None)
        if home and home.startswith("synergy_kin") and callable(value):
            assert getattr(importlib.import_module(home), attr, value) is value, (name, attr)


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
