"""The parallel warm-up compiles, from the calls the kernel modules declare and importing nothing
above them, exactly the kernels a mapping and a retargeting ask for."""

from __future__ import annotations

import os
import subprocess
import sys

from conftest import ROOT

# In a fresh numba cache: precompile() loads the kernels and nothing else of the library (but
# what ``import synergy_kin`` loads, and the public module naming the warm-up), then records the
# name of every kernel numba compiles from there on.
PRELUDE = """
import sys
import numpy as np
import synergy_kin
before = set(sys.modules)
from synergy_kin import warmup
assert warmup.is_cold(GROUPS)
assert warmup.precompile(groups=GROUPS)
loaded = {m for m in set(sys.modules) - before if m.startswith("synergy_kin.")}
kernels = {m for m in loaded if m.split(".")[:2] == ["synergy_kin", "_kernels"]}
above = loaded - kernels - {"synergy_kin.warmup"}
assert not above, sorted(above)
assert "synergy_kin._kernels.kinematics" in loaded

from numba.core import event
compiled = []
class Listener(event.Listener):
    def on_start(self, ev):
        compiled.append(ev.data["dispatcher"].py_func.__qualname__)
    def on_end(self, ev):
        pass
event.register("numba:compile", Listener())
import synergy_kin as sk
"""

# A mapping after the warm-up must compile nothing (the declared calls are the run's), and
# precompile() again must find the cache warm.
MAPPING = """
human = sk.load_hand("paradigmatic")
for robot, method, solver in (("modular", "ellipsoid", "dls"), ("allegro_right", "ellipsoid", "qp"),
                              ("dlr_hit2", "sphere", "dls")):
    mapper = sk.Mapper(human, sk.load_hand(robot), method, solver)
    zdot = np.zeros(mapper.nz)
    zdot[:2] = [1.0, 0.5]
    mapper.run(zdot, duration=0.05, dt=0.01)
print("COMPILED", sorted(set(compiled)))
assert not warmup.is_cold() and not warmup.precompile()
"""

# The same for a retargeting run (both routes, keypoints and angles).
RETARGETING = """
from synergy_kin.human import synthetic_recording
keypoints, angles = synthetic_recording("synergies", seconds=0.5)
for robot in ("allegro_right", "dlr_hit2"):
    hand = sk.load_hand(robot)
    sk.Retargeter(hand, "object").run(keypoints.frames, t=keypoints.t)
    sk.Retargeter(hand, "synergies").run(keypoints.frames, t=keypoints.t)
    sk.Retargeter(hand, "synergies").run(angles.frames, t=angles.t)
print("COMPILED", sorted(set(compiled)))
assert not warmup.is_cold(warmup.RETARGETING)
"""


def _after_the_warm_up(groups: str, run: str, tmp_path) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"), SYNERGY_KIN_PRECOMPILE="1")
    script = PRELUDE.replace("GROUPS", f"warmup.{groups}") + run
    return subprocess.run(
        [sys.executable, "-c", script], env=env, cwd=ROOT, capture_output=True, text=True,
        timeout=900,
    )  # fmt: skip


def test_the_warm_up_loads_only_kernels_and_a_mapping_after_it_compiles_nothing(tmp_path):
    proc = _after_the_warm_up("MAPPING", MAPPING, tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "COMPILED []" in proc.stdout, proc.stdout


def test_the_warm_up_loads_only_kernels_and_a_retargeting_after_it_compiles_nothing(tmp_path):
    proc = _after_the_warm_up("RETARGETING", RETARGETING, tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "COMPILED []" in proc.stdout, proc.stdout
