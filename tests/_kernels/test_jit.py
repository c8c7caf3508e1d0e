"""Deferred kernels: plain Python with numba's semantics until they are swapped for machine code,
everywhere at once, with the same results."""

from __future__ import annotations

import math
import os
import subprocess
import sys

from conftest import ROOT

from synergy_kin._kernels import jit


def test_numba_math_gives_numba_s_results_where_python_raises():
    from numba import njit

    @njit
    def compiled(x, y, z):
        return math.sqrt(x), math.log(y), math.acos(z), math.asin(z)

    m = jit.NUMBA_MATH
    for x, y, z in ((-1.0, 0.0, 2.0), (4.0, 2.0, 0.5), (0.0, 1e-300, -1.0)):
        ours = (m.sqrt(x), m.log(y), m.acos(z), m.asin(z))
        theirs = compiled(x, y, z)
        for a, b in zip(ours, theirs, strict=True):
            assert a == b or (math.isnan(a) and math.isnan(b))
    assert m.hypot is math.hypot and m.inf == math.inf  # the rest of math as it is


def test_a_process_that_imported_kernels_cannot_defer_them():
    import synergy_kin._kernels.linalg  # noqa: F401  (compiled here: the test process's kernels)

    assert not jit.defer() and not jit.is_deferred()
    assert jit.describe() == "compiled (numba)"
    assert "synergy_kin._kernels.linalg:cholesky_factor" in jit.kernels()


# In a fresh process: deferred kernels are Python functions with NUMBA_MATH, every holder of one
# gets the dispatcher after use_compiled(), and both give the same mapping and retargeting.
SCRIPT = """
import numpy as np
from synergy_kin._kernels import jit
assert jit.defer()
import synergy_kin as sk
from synergy_kin.human import synthetic_recording
from synergy_kin._kernels import linalg, mvee
import synergy_kin.hands.hand as hand_module

assert type(linalg.cholesky_factor).__name__ == "function" and linalg.math is jit.NUMBA_MATH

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
assert jit.describe().startswith("plain Python")
jit.use_compiled(after_python=True)
import math
for holder, name in ((linalg, "cholesky_factor"), (mvee, "svd_columns"),
                     (hand_module, "point_kinematics")):
    assert hasattr(getattr(holder, name), "py_func"), (holder, name)
assert linalg.math is math and "then compiled" in jit.describe()
compiled = runs()
for key, q in python.items():
    np.testing.assert_allclose(q, compiled[key], rtol=0, atol=TOL, err_msg=key)
print("SAME", len(python))
"""
# The two paths run the same float64 operations; they may round differently only inside the
# numpy calls a kernel makes (numpy's BLAS or numba's), and the iterative ellipsoid fit then stops
# within its tolerance (synergy_kin.objects.virtual_object._MVEE_TOL, 1e-6 relative) of the same
# fit: 1e-6 rad bounds what that moves a joint; a kernel whose Python semantics differed (a
# branch, a NaN, an index) moves it by far more.
TOL = 1e-6


def test_deferred_kernels_compute_what_the_compiled_ones_do():
    proc = subprocess.run(
        [sys.executable, "-c", SCRIPT.replace("TOL", repr(TOL))], cwd=ROOT,
        capture_output=True, text=True, timeout=1200,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "SAME 5" in proc.stdout


# A cold cache: the background compilation starts (one notice) and the kernels switch to machine
# code once it has filled the cache.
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
print("SWITCHED")
"""


def test_a_background_compilation_fills_the_cache_and_the_kernels_switch(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    env.pop("SYNERGY_KIN_PRECOMPILE", None)
    proc = subprocess.run(
        [sys.executable, "-c", BACKGROUND], env=env, cwd=ROOT, capture_output=True, text=True,
        timeout=1200,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "SWITCHED" in proc.stdout
    # the cache is warm now: a new deferred process switches at once, nothing started
    warm = subprocess.run(
        [sys.executable, "-c", "from synergy_kin._kernels import jit; jit.defer()\n"
         "from synergy_kin import warmup\nb = warmup.BackgroundCompile(warmup.MAPPING)\n"
         "assert b.compiled and not b.started\nprint('WARM')"],
        env=env, cwd=ROOT, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert warm.returncode == 0 and "WARM" in warm.stdout, warm.stderr[-2000:]


LOCKED = """
import fcntl, subprocess, sys
from pathlib import Path
from numba.core.caching import FunctionCache
from synergy_kin import warmup
entry = warmup._entry_points(warmup.MAPPING)[0]
folder = Path(FunctionCache(entry.py_func)._cache_path)
folder.mkdir(parents=True, exist_ok=True)
with open(folder / "synergy_kin-warmup.lock", "w") as handle:
    fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
    worker = subprocess.run([sys.executable, "-m", "synergy_kin.warmup", "--background",
                             *warmup.MAPPING], timeout=300)
assert worker.returncode == 0 and warmup.is_cold(warmup.MAPPING)
print("WAITED FOR NONE")
"""


def test_a_second_background_compilation_leaves_it_to_the_first(tmp_path):
    """While another process holds the cache's compile lock, a background worker exits at once
    without compiling (the cache stays cold)."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    proc = subprocess.run(
        [sys.executable, "-c", LOCKED], env=env, cwd=ROOT, capture_output=True, text=True,
        timeout=600,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "WAITED FOR NONE" in proc.stdout
