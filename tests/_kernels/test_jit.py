"""How the kernels run: numba's dispatchers themselves in a normal process; in a deferred one,
plain Python until they switch to the machine code, with no module's namespace touched, the same
results, and one background compilation at a time that fills the cache for every run."""

from __future__ import annotations

import os
import subprocess
import sys

from conftest import ROOT

from synergy_kin._kernels import jit


def test_a_kernel_of_a_normal_process_is_numba_s_dispatcher_itself():
    from numba.core.registry import CPUDispatcher

    import synergy_kin.hands.model as hand_module
    from synergy_kin._kernels import kinematics, solve, tracking

    assert not jit.defer() and not jit.is_deferred()  # kernels imported: too late to defer
    assert jit.describe() == "compiled (numba)" and jit.python_seconds() is None
    for k in (solve.dls, tracking.usable_points, kinematics.point_kinematics):
        assert type(k) is CPUDispatcher, k  # called directly: no wrapper in between
    assert hand_module.point_kinematics is kinematics.point_kinematics
    assert jit.kernels()["synergy_kin._kernels.linalg:cholesky_factor"].__name__ == (
        "cholesky_factor"
    )


# In a fresh process: deferred kernels are plain Python; switching touches no module's namespace
# (a holder keeps the very object it imported, and ``math`` is math), and both ways give the same
# mapping and retargeting.
SCRIPT = """
import math, sys
import numpy as np
from synergy_kin._kernels import jit
assert jit.defer()
import synergy_kin as sk
from synergy_kin.human import synthetic_recording
from synergy_kin._kernels import linalg, mvee, tracking
import synergy_kin.hands.model as hand_module
import synergy_kin.human.routes.object as retargeter_module

holders = ((hand_module, "point_kinematics"), (retargeter_module, "usable_points"),
           (tracking, "usable_points"), (mvee, "svd_columns"), (linalg, "cholesky_factor"))
kernel = hand_module.point_kinematics
assert type(kernel).__name__ == "DeferredKernel" and not kernel.compiled
assert linalg.math is math

def runs():
    out = {}
    human = sk.load_hand("paradigmatic")
    for robot, method, solver in (("modular", "ellipsoid", "dls"),
                                  ("allegro_right", "ellipsoid", "qp"),
                                  ("dlr_hit2", "sphere", "dls")):
        mapper = sk.Mapper(human, sk.load_hand(robot), method, solver)
        zdot = np.zeros(mapper.nz)
        zdot[:2] = [1.0, 0.5]
        out["map " + robot] = mapper.run(zdot, duration=0.2, dt=0.01).q_r
    keypoints, _ = synthetic_recording("pinch", seconds=0.5)
    hand = sk.load_hand("allegro_right")
    for route in ("object", "synergies"):
        out[route] = sk.Retargeter(hand, route).run(keypoints.frames, t=keypoints.t).q_r
    return out

python = runs()
assert jit.describe().startswith("plain Python") and jit.python_seconds() > 0
namespaces = {name: dict(vars(m)) for name, m in sys.modules.items()  # jit's own state aside
              if name.startswith("synergy_kin") and name != jit.__name__ and m is not None}
jit.use_compiled(after_python=True)
for name, before in namespaces.items():
    after = vars(sys.modules[name])
    changed = [k for k, v in before.items() if after.get(k) is not v]
    assert not changed, (name, changed)
for holder, name in holders:
    assert getattr(holder, name).compiled, (holder, name)
assert "then compiled" in jit.describe()
compiled = runs()
for key, q in python.items():
    np.testing.assert_allclose(q, compiled[key], rtol=0, atol=TOL, err_msg=key)
print("SAME", len(python))
"""
# The two ways run the same float64 operations (tests/_kernels/test_deferred.py: bit for bit but
# in the iterative ellipsoid fit, whose LAPACK calls round differently; it stops within its
# tolerance, synergy_kin.objects.virtual_object._MVEE_TOL, 1e-6 relative, of the same fit): 1e-6
# rad bounds what that moves a joint; a kernel whose Python semantics differed (a branch, a NaN,
# an index) moves it by far more.
TOL = 1e-6


def test_deferred_kernels_switch_in_place_and_compute_what_the_compiled_ones_do():
    proc = subprocess.run(
        [sys.executable, "-c", SCRIPT.replace("TOL", repr(TOL))], cwd=ROOT,
        capture_output=True, text=True, timeout=1200,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "SAME 5" in proc.stdout


# A cold cache: the background compilation starts (one notice), the kernels switch to machine code
# once it has filled the cache for this run, and it goes on to fill it for every run.
BACKGROUND = """
import time
from synergy_kin._kernels import jit
assert jit.defer()
from synergy_kin import warmup
said = []
first = warmup.BackgroundCompile(warmup.MAPPING, notify=said.append)
assert first.started and not first.compiled and len(said) == 1, said
assert said[0].startswith("first run after an install") and "background" in said[0]
deadline = time.monotonic() + 900
while not first.poll():
    assert time.monotonic() < deadline, "the background compilation never filled the cache"
    time.sleep(0.5)
assert not jit.is_deferred() and not warmup.is_cold(warmup.MAPPING)
while warmup.is_cold(warmup.RETARGETING):  # a mapping's first run fills a retargeting's too
    assert time.monotonic() < deadline, "the background compilation stopped at the mapping"
    time.sleep(0.5)
print("SWITCHED")
"""


def test_a_background_compilation_fills_the_cache_for_every_run_and_the_kernels_switch(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    env.pop("SYNERGY_KIN_PRECOMPILE", None)
    proc = subprocess.run(
        [sys.executable, "-c", BACKGROUND], env=env, cwd=ROOT, capture_output=True, text=True,
        timeout=1200,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "SWITCHED" in proc.stdout
    # the cache is warm now: a new process does not defer (the command line's way), and a
    # deferred one switches at once, nothing started
    warm = subprocess.run(
        [sys.executable, "-c", "from synergy_kin._kernels import jit, warmup\n"
         "assert not warmup.defer_if_cold() and not jit.is_deferred()\n"
         "jit.defer()\nb = warmup.BackgroundCompile(warmup.RETARGETING)\n"
         "assert b.compiled and not b.started\nprint('WARM')"],
        env=env, cwd=ROOT, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert warm.returncode == 0 and "WARM" in warm.stdout, warm.stderr[-2000:]


# While one process holds the cache's compile lock (a background compilation runs), a command
# started meanwhile starts none and says nothing; a worker started anyway exits at once.
LOCKED = """
import subprocess, sys
from synergy_kin._kernels import cache, jit
assert jit.defer()
from synergy_kin._kernels import warmup
assert warmup.is_cold(warmup.GROUPS)
with cache.compile_lock() as lock:
    assert lock.mine and lock.handle is not None
    said = []
    second = warmup.BackgroundCompile(warmup.MAPPING, notify=said.append)
    assert not second.started and not second.compiled and said == [], said
    worker = subprocess.run([sys.executable, "-m", "synergy_kin._kernels.warmup", "--background",
                             "--groups", "mapping"], timeout=300)
assert worker.returncode == 0 and warmup.is_cold(warmup.MAPPING)
print("LEFT TO THE FIRST")
"""


def test_a_second_command_during_a_background_compilation_leaves_it_to_the_first(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    env.pop("SYNERGY_KIN_PRECOMPILE", None)
    proc = subprocess.run(
        [sys.executable, "-c", LOCKED], env=env, cwd=ROOT, capture_output=True, text=True,
        timeout=600,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "LEFT TO THE FIRST" in proc.stdout


# numba compiling a kernel that calls others, in a deferred process switched to machine code:
# the callees are deferred kernels in the caller's globals, typed as their dispatchers; the
# machine code is numba's usual, cached for a normal process to load.
CALLER = """
import numpy as np
from synergy_kin._kernels import jit
assert jit.defer()
from synergy_kin._kernels import solve
assert type(solve.gram_rows).__name__ == "DeferredKernel"  # a callee of dls, in its globals
J, rhs = np.arange(12.0).reshape(3, 4), np.ones(3)
python = solve.dls(J, rhs, 3, 0.1, 0.0, -1.0)
jit.use_compiled()
compiled = solve.dls(J, rhs, 3, 0.1, 0.0, -1.0)  # a fresh cache: compiled here
assert np.array_equal(python[0], compiled[0]) and python[1] == compiled[1], (python, compiled)
print("COMPILED HERE")
"""
LOADS = """
import numpy as np
from numba.core import event
compiled = []
class Listener(event.Listener):
    def on_start(self, ev):
        compiled.append(ev.data["dispatcher"].py_func.__qualname__)
    def on_end(self, ev):
        pass
event.register("numba:compile", Listener())
from synergy_kin._kernels import solve
solve.dls(np.arange(12.0).reshape(3, 4), np.ones(3), 3, 0.1, 0.0, -1.0)
print("COMPILED", compiled)
"""


def test_a_kernel_calling_others_compiles_in_a_deferred_process_and_is_cached(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    for script, expected in ((CALLER, "COMPILED HERE"), (LOADS, "COMPILED []")):
        proc = subprocess.run(
            [sys.executable, "-c", script], env=env, cwd=ROOT, capture_output=True, text=True,
            timeout=600,
        )  # fmt: skip
        assert proc.returncode == 0, proc.stderr[-2000:]
        assert expected in proc.stdout, proc.stdout
