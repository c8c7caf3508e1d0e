"""The run plots' reading of a virtual object's centre: its jumps."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.outputs.plots import JUMP_MIN, centre_jumps


def test_centre_jumps_finds_a_jump_and_nothing_in_a_smooth_path():
    t = np.linspace(0.0, 1.0, 101)
    smooth = np.column_stack([0.02 * t, 0.01 * np.sin(3 * t), 0.005 * t**2])
    assert centre_jumps(smooth).size == 0
    jumped = smooth.copy()
    jumped[40:, 0] += 0.017  # 17 mm, as the demo's human object at t = 0.4
    assert centre_jumps(jumped).tolist() == [40]
    still = np.zeros((50, 3))
    still[25:] += 0.5 * JUMP_MIN  # below the floor: noise of a still object is no jump
    assert centre_jumps(still).size == 0


def test_the_demo_s_human_ellipsoid_jumps_where_its_tips_pass_near_a_plane():
    """The demo (the default synergies 1, 0.5 onto Allegro): the human object's centre jumps
    once, where the five tips are nearest to coplanar."""
    human, robot = sk.load_hand("paradigmatic"), sk.load_hand("allegro_right")
    mapper = sk.Mapper(human, robot, "ellipsoid", "dls")
    zdot = np.zeros(mapper.nz)
    zdot[:2] = [1.0, 0.5]
    traj = mapper.run(zdot, duration=1.0, dt=0.01)
    jumps = centre_jumps(traj.center_h)
    assert jumps.size >= 1
    # the tips' flatness: their third singular value about their mean, smallest near the jump
    flat = np.array([np.linalg.svd(p - p.mean(axis=0), compute_uv=False)[2] for p in traj.p_h])
    assert abs(int(np.argmin(flat)) - int(jumps[0])) <= 3


@pytest.mark.parametrize("n", [9, 16, 20, 45])
def test_every_joint_of_joints_png_has_its_own_colour_and_line_style(tmp_path, monkeypatch, n):
    """16-20 joints (the paradigmatic hand, DLR/HIT II) and more: no two joint lines of a
    plot share their (colour, line style), so each legend entry names one line."""
    from matplotlib.colors import to_rgba

    from synergy_kin.outputs import plots

    figures = []
    monkeypatch.setattr(plots.plt, "close", figures.append)  # keep the figure to read it
    t = np.linspace(0.0, 1.0, 5)
    q = np.outer(t, np.arange(n) + 1.0)
    names = tuple(f"j{i}" for i in range(n))
    traj = sk.Trajectory({"t": t, "q_h": q, "q_r": q}, human_joints=names, robot_joints=names)
    plots.plot_joints(traj, tmp_path / "joints.png")
    (fig,) = figures
    for ax in fig.axes:
        styles = [(to_rgba(line.get_color()), line.get_linestyle()) for line in ax.get_lines()]
        assert len(styles) == n and len(set(styles)) == n
    assert (tmp_path / "joints.png").stat().st_size > 0
