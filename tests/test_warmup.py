"""The parallel warm-up compiles exactly the kernels a mapping step asks for."""

from __future__ import annotations

import os
import subprocess
import sys

from conftest import ROOT

# Records the name of every kernel numba compiles from here on.
LISTEN = """
from numba.core import event
compiled = []
class Listener(event.Listener):
    def on_start(self, ev):
        compiled.append(ev.data["dispatcher"].py_func.__qualname__)
    def on_end(self, ev):
        pass
event.register("numba:compile", Listener())
"""

# A mapping after precompile() in a fresh numba cache: it must compile nothing (the warm-up's
# signatures are the run's), and precompile() again must find the cache warm.
SCRIPT = """
import numpy as np
from synergy_kin import warmup
assert warmup.is_cold()
assert warmup.precompile()
{listen}import synergy_kin as sk
human = sk.load_hand("paradigmatic")
for robot, method, solver in (("modular", "ellipsoid", "dls"), ("allegro_right", "ellipsoid", "qp"),
                              ("dlr_hit2", "sphere", "dls")):
    mapper = sk.Mapper(human, sk.load_hand(robot), method, solver)
    zdot = np.zeros(mapper.nz)
    zdot[:2] = [1.0, 0.5]
    mapper.run(zdot, duration=0.05, dt=0.01)
print("COMPILED", sorted(set(compiled)))
assert not warmup.is_cold() and not warmup.precompile()
""".replace("{listen}", LISTEN)


def test_a_mapping_after_the_warm_up_compiles_nothing(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"), SYNERGY_KIN_PRECOMPILE="1")
    proc = subprocess.run(
        [sys.executable, "-c", SCRIPT], env=env, cwd=ROOT, capture_output=True, text=True,
        timeout=600,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "COMPILED []" in proc.stdout, proc.stdout


# The same for a retargeting run (both routes, keypoints and angles) after precompile(RETARGETING).
RETARGET_SCRIPT = """
from synergy_kin import warmup
assert warmup.is_cold(warmup.RETARGETING)
assert warmup.precompile(groups=warmup.RETARGETING)
{listen}import synergy_kin as sk
from synergy_kin.human import synthetic_recording
keypoints, angles = synthetic_recording("synergies", seconds=0.5)
for robot in ("allegro_right", "dlr_hit2"):
    hand = sk.load_hand(robot)
    sk.Retargeter(hand, "object").run(keypoints.frames, t=keypoints.t)
    sk.Retargeter(hand, "synergies").run(keypoints.frames, t=keypoints.t)
    sk.Retargeter(hand, "synergies").run(angles.frames, t=angles.t)
print("COMPILED", sorted(set(compiled)))
assert not warmup.is_cold(warmup.RETARGETING)
""".replace("{listen}", LISTEN)


def test_a_retargeting_after_the_warm_up_compiles_nothing(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"), SYNERGY_KIN_PRECOMPILE="1")
    proc = subprocess.run(
        [sys.executable, "-c", RETARGET_SCRIPT], env=env, cwd=ROOT, capture_output=True,
        text=True, timeout=900,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "COMPILED []" in proc.stdout, proc.stdout
