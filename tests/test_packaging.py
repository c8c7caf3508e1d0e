"""The build lists every subpackage, and packages the hands' sources from urdf/ and xacro/."""

from __future__ import annotations

import sys

from conftest import ROOT

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


def test_every_subpackage_is_listed_for_the_build():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(config["packages"])
    found = {
        ".".join(p.relative_to(ROOT).parts[:-1])
        for p in (ROOT / "synergy_kin").rglob("__init__.py")
    }
    assert found <= listed, f"add {sorted(found - listed)} to [tool.setuptools] packages"
    mapped = config["package-dir"]
    assert mapped == {"synergy_kin.urdf": "urdf", "synergy_kin.xacro": "xacro"}
    for package, directory in mapped.items():
        assert (ROOT / directory).is_dir() and package in listed


def test_the_installed_hand_sources_are_the_checkouts():
    from synergy_kin.hands.builtin import project_sources

    for kind, pattern in (("urdf", "*.urdf"), ("xacro", "*.xacro")):
        names = {p.name for p in project_sources(kind).glob(pattern)}
        assert names == {p.name for p in (ROOT / kind).glob(pattern)} and names


def test_the_license_is_an_spdx_expression():
    """A TOML table as project.license is deprecated by setuptools (a warning on every build,
    an error from 2027-02-18); the SPDX string needs setuptools 77."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert config["project"]["license"] == "BSD-3-Clause"
    (setuptools,) = [r for r in config["build-system"]["requires"] if r.startswith("setuptools")]
    assert setuptools == "setuptools>=77"
    assert not any("License ::" in c for c in config["project"].get("classifiers", []))


def test_the_readme_builds_the_projects_wheel_alone():
    text = (ROOT / "README.md").read_text()
    assert "pip wheel --no-deps ." in text and "`pip wheel .`" not in text
