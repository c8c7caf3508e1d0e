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
