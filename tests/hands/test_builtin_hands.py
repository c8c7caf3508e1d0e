"""The built-in hands (synergy_kin.hands.builtin): limits, starts, geometry, committed URDFs that
match their xacro sources, meshes found through ``package://``."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROOT

import synergy_kin as sk


def test_limits_start_and_geometry_of_builtins():
    for name in sk.BUILTIN_HANDS:
        hand = sk.load_hand(name)
        assert np.all(hand.lower < hand.upper)
        assert np.all((hand.start >= hand.lower) & (hand.start <= hand.upper))
        assert np.all(hand.velocity_limit > 0)
    import xml.etree.ElementTree as ET

    for name in ("paradigmatic", "modular", "dlr_hit2"):
        root = ET.parse(ROOT / "urdf" / f"{name}.urdf").getroot()
        for link in root.iter("link"):
            assert link.find("visual") is not None, f"{name}:{link.get('name')} has no visual"
            assert link.find("collision") is not None, f"{name}:{link.get('name')} has no collision"


def test_committed_urdf_matches_xacro_sources():
    import importlib.util

    spec = importlib.util.spec_from_file_location("build_urdf", ROOT / "scripts" / "build_urdf.py")
    build = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(build)
    for name in build.HANDS:
        committed = (ROOT / "urdf" / f"{name}.urdf").read_text()
        assert committed == build.render(name), (
            f"urdf/{name}.urdf is stale: run scripts/build_urdf.py"
        )


@pytest.mark.parametrize("name", ["allegro_right", "allegro_left"])
def test_allegro_meshes_resolve_from_package_uris(name):
    hand = sk.load_hand(name)
    assert "package://" in hand.urdf_xml
    geom = hand.geometry_model("visual")
    meshes = [g.meshPath for g in geom.geometryObjects if g.meshPath]
    assert len(meshes) >= 16
    from pathlib import Path

    assert all(Path(m).is_file() and m.endswith(".STL") for m in meshes)


def test_own_hands_have_primitive_geometry():
    geom = sk.load_hand("paradigmatic").geometry_model("collision")
    assert geom.ngeoms >= 5 * 4 * 2 + 1
