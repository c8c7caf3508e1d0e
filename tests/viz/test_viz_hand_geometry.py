"""The geometry a hand is drawn with: a missing mesh is a one-line HandError, a hand without
visuals gets a skeleton."""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest
import viz_cases as cases  # tests/viz/viz_cases.py
from viz_cases import recording_visualizer

import synergy_kin as sk
from synergy_kin import viz
from synergy_kin.errors import HandError


@pytest.fixture(scope="module")
def hands() -> tuple[sk.Hand, sk.Hand]:
    return cases.hands()


MISSING_MESH_URDF = """<robot name="meshless">
  <link name="base"><visual><geometry>
    <mesh filename="package://no_such_package/meshes/palm.stl"/></geometry></visual></link>
  <link name="f1"><visual><geometry><sphere radius="0.01"/></geometry></visual></link>
  <link name="f2"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="f1"/>
    <origin xyz="0 0.05 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="base"/><child link="f2"/>
    <origin xyz="0.02 0.05 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/></joint>
</robot>"""


def test_missing_meshes_are_drawn_from_the_kinematics_with_a_warning(hands, tmp_path):
    """Warned about once, when the hand loads (saying what the view will do); the view draws
    the links as sticks without saying it again."""
    human, _ = hands
    with pytest.warns(sk.HandWarning) as caught:
        robot = sk.Hand(MISSING_MESH_URDF, name="meshless")
    assert len(caught) == 1
    msg = str(caught[0].message)
    assert "\n" not in msg
    assert "no_such_package" in msg and "from its kinematics" in msg and "--package-dir" in msg
    S = np.linalg.qr(np.random.default_rng(2).normal(size=(human.nq, 2)))[0]
    traj = sk.Mapper(human, robot, synergies=S).run([0.3, 0.2], duration=0.05, dt=0.01)
    vis, _ = recording_visualizer()
    with warnings.catch_warnings():
        warnings.simplefilter("error", sk.HandWarning)
        info = viz.build_scene(vis, traj, human, robot)
        out = tmp_path / "scene.html"
        viz.export_html(traj, human, robot, out)
    assert any("/robot/visuals/link_" in p for p in info.paths)  # the links, as sticks
    with pytest.raises(HandError, match="--package-dir"):  # the hand's own geometry says it
        robot.geometry_model("visual")
    assert out.is_file() and [p.name for p in tmp_path.iterdir()] == ["scene.html"]


def test_hand_without_visuals_gets_a_skeleton(hands):
    human, _ = hands
    urdf = re.sub(r"<visual>.*?</visual>", "", MISSING_MESH_URDF, flags=re.S)
    robot = sk.Hand(urdf, name="bare")
    S = np.linalg.qr(np.random.default_rng(3).normal(size=(human.nq, 2)))[0]
    traj = sk.Mapper(human, robot, synergies=S).run([0.3, 0.2], duration=0.05, dt=0.01)
    vis, window = recording_visualizer()
    info = viz.build_scene(vis, traj, human, robot)
    assert any("/robot/visuals/link_" in p for p in info.paths)
