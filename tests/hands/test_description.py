"""Reading a hand's description (synergy_kin.hands.description, loading): xacro sources and
arguments, and every malformed file as one error."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROOT

import synergy_kin as sk


def test_xacro_source_loads_like_the_urdf(tmp_path):
    from_xacro = sk.load_hand(
        ROOT / "xacro" / "modular.urdf.xacro", start=sk.load_hand("modular").start
    )
    from_urdf = sk.load_hand(ROOT / "urdf" / "modular.urdf")
    q = from_xacro.start
    assert from_xacro.joint_names == from_urdf.joint_names
    assert np.allclose(from_xacro.positions(q), from_urdf.positions(q), atol=0)


def test_xacro_arguments(tmp_path):
    src = tmp_path / "one.urdf.xacro"
    src.write_text(
        '<robot name="one" xmlns:xacro="http://www.ros.org/wiki/xacro">'
        '<xacro:arg name="length" default="0.1"/>'
        '<link name="base"/><link name="tip"/>'
        '<joint name="j" type="revolute"><parent link="base"/><child link="tip"/>'
        '<origin xyz="$(arg length) 0 0"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>'
    )
    assert np.allclose(sk.load_hand(src).positions([0.0]), [[0.1, 0, 0]])
    assert np.allclose(
        sk.load_hand(src, xacro_args={"length": "0.25"}).positions([0.0]), [[0.25, 0, 0]]
    )


# ----------------------------------------------------------------------------------- errors


def _write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_missing_file_raises(tmp_path):
    with pytest.raises(sk.HandError, match="not found"):
        sk.load_hand(tmp_path / "nope.urdf")
    with pytest.raises(sk.HandError, match="not a built-in name"):
        sk.load_hand("allegro")


def test_malformed_xml_raises(tmp_path):
    with pytest.raises(sk.HandError, match="not well-formed XML"):
        sk.load_hand(_write(tmp_path, "bad.urdf", "<robot name='x'><link name='a'></robot>"))


def test_xml_that_is_not_urdf_raises(tmp_path):
    with pytest.raises(sk.HandError, match="not a URDF"):
        sk.load_hand(_write(tmp_path, "page.urdf", "<html><body/></html>"))


def test_urdf_without_movable_joints_raises(tmp_path):
    text = (
        "<robot name='x'><link name='a'/><link name='b'/><joint name='f' type='fixed'>"
        "<parent link='a'/><child link='b'/></joint></robot>"
    )
    with pytest.raises(sk.HandError, match="no movable joints"):
        sk.load_hand(_write(tmp_path, "fixed.urdf", text))


def test_xacro_missing_argument_raises(tmp_path):
    src = _write(
        tmp_path,
        "needs.urdf.xacro",
        '<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro">'
        '<link name="$(arg side)_palm"/></robot>',
    )
    with pytest.raises(sk.HandError, match="side"):
        sk.load_hand(src)


def test_xacro_arguments_for_a_plain_urdf_raise(tmp_path):
    urdf = ROOT / "urdf" / "modular.urdf"
    with pytest.raises(sk.HandError, match="not a .xacro file.*side.*drop them"):
        sk.load_hand(urdf, xacro_args={"side": "right"})
    cfg = tmp_path / "hand.toml"
    cfg.write_text(f'urdf = "{urdf}"\nxacro_args = {{ side = "right" }}\n')
    with pytest.raises(sk.HandError, match="not a .xacro file"):
        sk.load_hand(cfg)


MESHY = (ROOT / "urdf" / "modular.urdf").read_text().replace(
    '<sphere radius="0.008"/>', '<mesh filename="package://my_pkg/meshes/f.stl"/>', 1
)


def test_package_dirs_of_load_hand_and_of_a_config(tmp_path):
    """package://my_pkg/... resolves as DIR/my_pkg/... for a directory given to load_hand or in
    a config (relative to the config file); else it is warned about once, naming the ways."""
    import warnings

    urdf = tmp_path / "robot" / "hand.urdf"
    urdf.parent.mkdir()
    urdf.write_text(MESHY)
    mesh = tmp_path / "ws" / "my_pkg" / "meshes" / "f.stl"
    mesh.parent.mkdir(parents=True)
    mesh.write_text("solid f\nendsolid f\n")
    with pytest.warns(sk.HandWarning, match="meshes not found") as caught:
        hand = sk.load_hand(urdf)
    assert len(caught) == 1 and hand.missing_meshes == ["package://my_pkg/meshes/f.stl"]
    ways = ("--package-dir DIR", "package_dirs in the hand's config", "load_hand(package_dirs")
    assert all(way in str(caught[0].message) for way in ways)
    cfg = tmp_path / "configs" / "hand.toml"
    cfg.parent.mkdir()
    cfg.write_text('urdf = "../robot/hand.urdf"\npackage_dirs = ["../ws"]\n')
    with warnings.catch_warnings():
        warnings.simplefilter("error", sk.HandWarning)
        assert sk.load_hand(urdf, package_dirs=[tmp_path / "ws"]).missing_meshes == []
        assert sk.load_hand(cfg).missing_meshes == []
        assert sk.load_hand(cfg).package_dirs[0] == str(tmp_path / "ws")
    cfg.write_text('urdf = "../robot/hand.urdf"\npackage_dirs = "../ws"\n')
    with pytest.raises(sk.HandError, match="package_dirs must be a list"):
        sk.load_hand(cfg)


def _one_mesh_warning(urdf, **kwargs) -> str:
    with pytest.warns(sk.HandWarning, match="meshes not found") as caught:
        sk.load_hand(urdf, **kwargs)
    assert len(caught) == 1
    message = str(caught[0].message)
    assert "\n" not in message
    return message


def test_the_missing_meshes_warning_follows_the_urdfs_mesh_paths(tmp_path):
    """A plain relative mesh path is said to be resolved against the URDF's directory, where it
    was looked for and what to do, with no word of packages; an absolute one is named as such;
    a package:// one names its package, the directories looked in and --package-dir."""
    urdf = tmp_path / "robot" / "hand.urdf"
    urdf.parent.mkdir()
    urdf.write_text(MESHY.replace("package://my_pkg/meshes/f.stl", "meshes/f.stl"))
    message = _one_mesh_warning(urdf)
    looked = urdf.parent / "meshes" / "f.stl"
    assert f"meshes/f.stl was resolved against the URDF's directory, as {looked}" in message
    assert "put the meshes there, or fix the mesh paths in the URDF" in message
    assert "package" not in message and "--package-dir" not in message
    absolute = tmp_path / "gone" / "f.stl"
    urdf.write_text(MESHY.replace("package://my_pkg/meshes/f.stl", str(absolute)))
    message = _one_mesh_warning(urdf)
    assert f"{absolute} is an absolute path, not a file" in message and "package" not in message
    urdf.write_text(MESHY)
    message = _one_mesh_warning(urdf, package_dirs=[tmp_path / "ws"])
    assert "holds my_pkg (package://my_pkg/... is DIR/my_pkg/...; looked for in " in message
    assert f"looked for in {tmp_path / 'ws'}, " in message and "--package-dir DIR" in message
    assert "resolved against the URDF's directory" not in message
