"""A wheel built from the checkout works without it: the README's own-hand commands and Python
examples, run from a temporary directory with only the wheel installed (its dependencies from
the test's environment).

The wheel's own environment has no numba cache: its first runs would compile the kernels (about
40 s of a core each time the suite runs), which the first-run tests (``tests/cli/``,
``tests/_kernels/``) cover. Here the kernels run as plain Python (the same functions, see
:mod:`synergy_kin._kernels.jit`), which proves the same thing: the wheel's code runs them."""

from __future__ import annotations

import os
import shutil
import site
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT
from test_readme import _run_commands, python_blocks, shell_blocks

#: The wheel's processes: the kernels as plain Python, no compilation started in the background.
PLAIN_PYTHON = {"NUMBA_DISABLE_JIT": "1", "SYNERGY_KIN_PRECOMPILE": "0"}


@pytest.fixture(scope="module")
def wheel_python(tmp_path_factory) -> str:
    tmp = tmp_path_factory.mktemp("wheel")
    build = [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp / "dist")]
    subprocess.run([*build, str(ROOT)], check=True, capture_output=True, timeout=600)
    (wheel,) = (tmp / "dist").glob("synergy_kin-*.whl")
    # no pip of its own (installing one takes longer than the rest): this environment's pip
    # installs the wheel into it
    venv = [sys.executable, "-m", "venv", "--without-pip", str(tmp / "venv")]
    subprocess.run(venv, check=True, timeout=300)
    python = tmp / "venv" / "bin" / "python"
    # the dependencies from this environment, their own .pth files included (pin's put it on the
    # path); the wheel, installed into the venv's own site-packages, comes first on sys.path
    target = Path(
        subprocess.run(
            [python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
            check=True, capture_output=True, text=True,
        ).stdout.strip()
    )  # fmt: skip
    lines = [f"import site; site.addsitedir({d!r})" for d in site.getsitepackages()]
    (target / "zz_deps.pth").write_text("\n".join(lines) + "\n")
    subprocess.run(
        [sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "-q",
         str(wheel)],
        check=True, capture_output=True, timeout=600,
    )  # fmt: skip
    return str(python)


def _env() -> dict[str, str]:
    return {**os.environ, **PLAIN_PYTHON}


def test_the_wheel_is_imported_not_the_checkout(wheel_python, tmp_path):
    out = subprocess.run(
        [wheel_python, "-c", "import synergy_kin, sys; print(synergy_kin.__file__)"],
        cwd=tmp_path, check=True, capture_output=True, text=True,
    ).stdout  # fmt: skip
    assert "site-packages" in out and str(ROOT) not in out


def test_builtin_hands_and_maps_run_from_the_wheel(wheel_python, tmp_path):
    # the installed executable itself once (the console script of the wheel's entry point)
    executable = Path(wheel_python).parent / "synergy-kin"
    cli = [wheel_python, "-m", "synergy_kin.cli"]
    for command in (
        [str(executable), "hands"],
        [*cli, "map", "--robot", "modular", "--out", "m"],
        [*cli, "map", "--robot", "dlr_hit2", "--out", "d"],
        [*cli, "--version"],
    ):
        proc = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, env=_env())
        assert proc.returncode == 0, f"{command}: {proc.stderr}"
    assert (tmp_path / "m" / "mapping.json").is_file() and (tmp_path / "d" / "joints.png").is_file()


def test_readme_examples_run_from_the_wheel(wheel_python, tmp_path):
    from synergy_kin.hands import example_robot_data_dir

    allegro = (
        example_robot_data_dir()
        / "example-robot-data/robots/allegro_hand_description/urdf/allegro_right_hand.urdf"
    )
    shutil.copy(allegro, tmp_path / "my_hand.urdf")
    block = next(b for b in shell_blocks() if "my_hand.urdf" in b)
    _run_commands(block, tmp_path, python=wheel_python, env=PLAIN_PYTHON)
    assert (tmp_path / "my_hand_run" / "trajectory.npz").is_file()
    for i, code in enumerate(python_blocks()):
        script = tmp_path / f"example_{i}.py"
        script.write_text(code)
        proc = subprocess.run(
            [wheel_python, str(script)], cwd=tmp_path, capture_output=True, text=True,
            timeout=600, env=_env(),
        )  # fmt: skip
        assert proc.returncode == 0, f"README Python example {i}:\n{proc.stderr}"
