"""The command line's errors: one line on stderr, exit code 2, no traceback, nothing left behind."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from cli_cases import GOOD_URDF, error_lines, run


def test_errors_have_no_traceback_in_a_real_process(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot><link name='a'>")
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "synergy_kin.cli",
            "map",
            "--robot",
            str(bad),
            "--out",
            str(tmp_path / "o"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert len(error_lines(proc.stderr)) == 1 and "not well-formed XML" in proc.stderr
    assert not (tmp_path / "o").exists()


# ------------------------------------------------------------------------------- bad inputs


def _files(tmp_path):
    f = {}
    f["not_xml"] = tmp_path / "hello.urdf"
    f["not_xml"].write_text("hello, I am not XML")
    f["html"] = tmp_path / "page.urdf"
    f["html"].write_text("<html><body>no robot</body></html>")
    f["fixed"] = tmp_path / "fixed.urdf"
    f["fixed"].write_text(
        "<robot name='f'><link name='a'/><link name='b'/><joint name='j' "
        "type='fixed'><parent link='a'/><child link='b'/></joint></robot>"
    )
    f["xacro"] = tmp_path / "needs_arg.urdf.xacro"
    f["xacro"].write_text(
        '<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro">'
        '<link name="$(arg side)_palm"/></robot>'
    )
    f["file_out"] = tmp_path / "taken"
    f["file_out"].write_text("a file")
    S = np.random.default_rng(0).normal(size=(19, 3))
    f["short_S"] = tmp_path / "short.csv"
    np.savetxt(f["short_S"], S, delimiter=",")
    S = np.random.default_rng(0).normal(size=(20, 3))
    S[4, 1] = np.nan
    f["nan_S"] = tmp_path / "nan.csv"
    np.savetxt(f["nan_S"], S, delimiter=",")
    return f


BAD = {  # name: (extra argv, a fragment of the one-line message)
    "missing file": (["--robot", "{tmp}/nope.urdf"], "not found"),
    "not XML": (["--robot", "{not_xml}"], "not well-formed XML"),
    "XML not URDF": (["--robot", "{html}"], "not a URDF"),
    "no movable joints": (["--robot", "{fixed}"], "no movable joints"),
    "xacro missing arg": (["--robot", "{xacro}"], "side"),
    "unknown frame": (["--robot", "modular", "--robot-points", "f1_tip,f9_tip"], "no frame"),
    "duplicate frame": (["--robot", "modular", "--robot-points", "f1_tip,f1_tip"], "duplicate"),
    "one point": (["--robot", "modular", "--robot-points", "f1_tip"], "at least 2"),
    "q0 length": (["--robot", "modular", "--robot-q0", "0.1,0.2"], "expected (9,)"),
    "q0 nan": (["--robot", "modular", "--robot-q0", ",".join(["nan"] * 9)], "NaN"),
    "q0 limits": (["--robot", "modular", "--robot-q0", ",".join(["3"] * 9)], "outside"),
    "synergies shape": (["--robot", "modular", "--synergies", "{short_S}"], "19"),
    "synergies nan": (["--robot", "modular", "--synergies", "{nan_S}"], "NaN"),
    "dt zero": (["--robot", "modular", "--dt", "0"], "dt"),
    "duration negative": (["--robot", "modular", "--duration", "-1"], "duration"),
    "unknown method": (["--robot", "modular", "--method", "cartesian"], "invalid choice"),
    "unknown solver": (["--robot", "modular", "--solver", "lsq"], "invalid choice"),
    "unknown hand": (["--robot", "shadow"], "not a built-in name"),
    "zdot not numbers": (["--robot", "modular", "--zdot", "fast,slow"], "comma list"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_input_gives_one_line_and_exit_2(capsys, tmp_path, case):
    files = _files(tmp_path)
    extra, fragment = BAD[case]
    argv = ["map", *[a.format(tmp=tmp_path, **files) for a in extra], "--out", tmp_path / "out"]
    code, _, err = run(capsys, *argv)
    assert code == 2
    lines = error_lines(err)
    assert len(lines) == 1 and fragment in lines[0], err
    assert "Traceback" not in err
    assert not (tmp_path / "out").exists()
    leftovers = [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]
    assert leftovers == []


def test_output_path_that_is_a_file(capsys, tmp_path):
    files = _files(tmp_path)
    code, _, err = run(capsys, "map", "--robot", "modular", "--out", files["file_out"])
    assert code == 2 and "is a file" in err
    assert files["file_out"].read_text() == "a file"


def test_unresolvable_mesh_warns_and_the_view_draws_the_kinematics(capsys, tmp_path):
    """A URDF copied out of its ROS package (meshes not found) maps, and its view is drawn from
    its kinematics with a warning, instead of being refused."""
    text = GOOD_URDF.read_text().replace(
        '<sphere radius="0.008"/>', '<mesh filename="package://no_such_pkg/meshes/f.stl"/>', 1
    )
    urdf = tmp_path / "meshy.urdf"
    urdf.write_text(text)
    code, _, err = run(
        capsys, "map", "--robot", urdf, "--out", tmp_path / "ok", "--duration", "0.05"
    )
    assert code == 0
    warned = [ln for ln in err.splitlines() if "warning:" in ln]
    assert len(warned) == 1 and "meshes not found" in warned[0]
    assert "--package-dir DIR" in warned[0]  # the option that exists
    code, _, err = run(
        capsys,
        "view",
        "--robot",
        urdf,
        "--out",
        tmp_path / "v",
        "--html",
        tmp_path / "v.html",
        "--duration",
        "0.05",
    )
    assert code == 0, err
    warned = [ln for ln in err.splitlines() if "warning:" in ln]
    assert len(warned) == 1, err  # once: when the hand loads, not again for the view
    assert "from its kinematics" in warned[0] and "no_such_pkg" in warned[0]
    assert "Traceback" not in err
    assert (tmp_path / "v.html").is_file() and (tmp_path / "v" / "mapping.json").is_file()
    code, _, err = run(capsys, "map", "--robot", urdf, "--out", tmp_path / "q",
                       "--duration", "0.05", "--quiet")  # fmt: skip
    assert code == 0 and err == ""


def test_package_dir_finds_the_meshes(capsys, tmp_path):
    """--package-dir DIR resolves package://NAME/... as DIR/NAME/... (no warning then), for every
    command that loads a hand."""
    text = GOOD_URDF.read_text().replace(
        '<sphere radius="0.008"/>', '<mesh filename="package://my_pkg/meshes/f.stl"/>', 1
    )
    urdf = tmp_path / "urdf" / "meshy.urdf"
    urdf.parent.mkdir()
    urdf.write_text(text)
    mesh = tmp_path / "ws" / "my_pkg" / "meshes" / "f.stl"
    mesh.parent.mkdir(parents=True)
    mesh.write_text(_TETRAHEDRON)
    ws = tmp_path / "ws"
    map_argv = ["map", "--robot", urdf, "--duration", "0.05", "--out"]
    for without, given in (
        ([*map_argv, tmp_path / "m1"], [*map_argv, tmp_path / "m2", "--package-dir", ws]),
        (["inspect", urdf], ["inspect", urdf, "--package-dir", tmp_path, "--package-dir", ws]),
        (["hands", urdf], ["hands", urdf, "--package-dir", ws]),
    ):
        code, _, err = run(capsys, *without)
        assert code == 0 and "meshes not found" in err, err
        code, _, err = run(capsys, *given)
        assert code == 0 and "warning" not in err, err


_TETRAHEDRON = """solid t
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0.01 0 0
  vertex 0 0.01 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 0 0 0.01
  vertex 0.01 0 0
 endloop
endfacet
endsolid t
"""


def test_xacro_args_go_to_the_robot_and_a_plain_urdf_refuses_them(capsys, tmp_path):
    xacro = tmp_path / "hand.urdf.xacro"
    xacro.write_text(
        GOOD_URDF.read_text()
        .replace('<robot name="modular"', '<robot xmlns:xacro="http://www.ros.org/wiki/xacro" '
                 'name="$(arg side)_modular"', 1)  # fmt: skip
    )
    assert "$(arg side)" in xacro.read_text()
    code, stdout, err = run(capsys, "map", "--robot", xacro, "--xacro-arg", "side=right",
                            "--duration", "0.05", "--out", tmp_path / "m", "--quiet")  # fmt: skip
    assert code == 0, err
    for argv in (["map", "--robot", "modular", "--out", tmp_path / "n"], ["inspect", GOOD_URDF]):
        code, _, err = run(capsys, *argv, "--xacro-arg", "side=right")
        lines = error_lines(err)
        assert code == 2 and len(lines) == 1, err
        assert "not a .xacro file" in lines[0] and "side" in lines[0] and "--xacro-arg" in lines[0]
    assert not (tmp_path / "n").exists()


def test_a_negative_value_after_a_space_names_the_fix(capsys, tmp_path):
    code, _, err = run(capsys, "map", "--robot", "modular", "--robot-q0", "-0.1,0",
                       "--out", str(tmp_path / "o"))  # fmt: skip
    assert code == 2 and len(error_lines(err)) == 1
    assert "--robot-q0" in err and "--option=VALUE" in err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("command", ["map", "retarget"])
def test_robot_and_config_together_are_refused(capsys, tmp_path, command):
    cfg = tmp_path / "hand.toml"
    code, _, err = run(capsys, "inspect", "modular", "--write-config", str(cfg))
    assert code == 0, err
    out = tmp_path / "o"
    argv = [command, "--robot", "modular", "--config", str(cfg), "--out", str(out)]
    if command == "retarget":  # its input is checked first
        argv += ["--keypoints", str(tmp_path / "k.npy")]
    code, _, err = run(capsys, *argv)
    assert code == 2 and len(error_lines(err)) == 1 and "not both" in err
    assert not out.exists()
