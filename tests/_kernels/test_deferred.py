"""The deferred kernels (plain Python, as a first run after an install runs them) compute what
numba's machine code computes: every kernel on the calls its module declares and on edge inputs
(kernel_cases.py), both ways in one deferred process, bit for bit where both ways run the same
floating-point operations.

Two kernels run library code whose operations differ between the ways: ``gram_sigma`` (J J^T by
NumPy's BLAS or numba's, and a LAPACK eigensolver) and the iterative MVEE (LAPACK's inverse,
solve, Cholesky and log-determinant inside Newton steps). Their tolerances follow from those
operations' error bounds, below.
"""

from __future__ import annotations

import pickle
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from conftest import ROOT

HERE = Path(__file__).resolve().parent
EPS = np.finfo(float).eps
#: The ellipsoid fit's tolerance in the cases (kernel_cases._fit): both ways stop within it.
MVEE_TOL = 1e-6

SCRIPT = f"""
import pickle, sys, warnings
sys.path.insert(0, {str(HERE)!r})
warnings.simplefilter("ignore", RuntimeWarning)  # NumPy's word on the edge inputs' inf and NaN
from synergy_kin._kernels import jit
assert jit.defer()
import kernel_cases
cases = kernel_cases.cases()
assert all(type(k).__name__ == "DeferredKernel" and not k.compiled for _, k, _ in cases)
python = [kernel_cases.run(k, a) for _, k, a in cases]
jit.use_compiled()
assert all(k.compiled for _, k, _ in cases)
compiled = [kernel_cases.run(k, a) for _, k, a in cases]
kernels = [f"{{k.__module__.rsplit('.', 1)[1]}}.{{k.__name__}}" for _, k, _ in cases]
with open(sys.argv[1], "wb") as handle:
    pickle.dump([(n, k, p, c) for (n, _, _), k, p, c in
                 zip(cases, kernels, python, compiled)], handle)
"""


@pytest.fixture(scope="module")
def both_ways(tmp_path_factory: pytest.TempPathFactory) -> list[tuple[Any, ...]]:
    out = tmp_path_factory.mktemp("deferred") / "runs.pkl"
    proc = subprocess.run(
        [sys.executable, "-c", SCRIPT, str(out)], cwd=ROOT, capture_output=True, text=True,
        timeout=1500,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    with open(out, "rb") as handle:
        return pickle.load(handle)  # type: ignore[no-any-return]


def _exact(a: Any, b: Any, where: str) -> list[str]:
    """Where ``a`` and ``b`` differ: values bit for bit (NaN where NaN, the sign of zeros),
    types, shapes, dtypes."""
    if isinstance(a, tuple) or isinstance(b, tuple):
        if not (isinstance(a, tuple) and isinstance(b, tuple) and len(a) == len(b)):
            return [f"{where}: {a!r} against {b!r}"]
        pairs = enumerate(zip(a, b, strict=True))
        return [d for i, (x, y) in pairs for d in _exact(x, y, f"{where}[{i}]")]
    x, y = np.asarray(a), np.asarray(b)
    if x.shape != y.shape or x.dtype != y.dtype:
        return [f"{where}: {x.dtype}{x.shape} against {y.dtype}{y.shape}"]
    if x.dtype.kind != "f":
        return [] if np.array_equal(x, y) else [f"{where}: {x} against {y}"]
    nan = np.isnan(x) & np.isnan(y)
    same = (x == y) & (np.signbit(x) == np.signbit(y)) | nan
    if same.all():
        return []
    return [f"{where}: {int((~same).sum())} values differ, by up to {np.max(np.abs(x - y)[~same])}"]


def _within(a: np.ndarray, b: np.ndarray, bound: np.ndarray | float, where: str) -> list[str]:
    """Where |a - b| exceeds ``bound`` (equal infinities and NaN where NaN are the same)."""
    with np.errstate(invalid="ignore"):  # inf - inf: compared as equal infinities instead
        ok = (a == b) | (np.isnan(a) & np.isnan(b)) | (np.abs(a - b) <= bound)
    return [] if np.all(ok) else [f"{where}: differs by {np.max(np.abs(a - b))} > {bound}"]


def _gram_sigma(args: tuple[Any, ...], p: Any, c: Any, c_args: tuple[Any, ...]) -> list[str]:
    """J J^T (or J^T J) by two BLAS products, each within γ_k |J| |J|^T of the exact one entry by
    entry (Higham, Accuracy and Stability of Numerical Algorithms, 3.5; k the inner dimension,
    γ_k = k u / (1 - k u), u = eps / 2), so within twice that of each other; σ² = an eigenvalue
    of each: by Weyl's theorem the exact ones differ by at most ||ΔG||_2 <= ||ΔG||_F, and each
    LAPACK eigenvalue is within p(n) u ||G||_2 of its matrix's (backward stable, p(n) taken as
    n): so σ² within ||2 γ_k |J||J|^T||_F + 2 n u ||G||_F."""
    J = np.abs(args[0])
    small = J @ J.T if J.shape[0] <= J.shape[1] else J.T @ J
    k = max(J.shape)
    gamma = k * EPS / 2 / (1 - k * EPS / 2)
    bound = 2 * gamma * small
    n = small.shape[0]
    sigma2 = np.linalg.norm(bound) + n * EPS * np.linalg.norm(small)
    return _within(p[0], c[0], bound, "gram") + _within(
        np.float64(p[1]) ** 2, np.float64(c[1]) ** 2, sigma2, "σ²"
    )


def _mvee_fit(args: tuple[Any, ...], p: Any, c: Any, c_args: tuple[Any, ...]) -> list[str]:
    """The iterative MVEE stops once the gap is within ``tol``: each way's ellipsoid is then
    within ``tol`` of the same optimum (its semi-axes within a factor (1 + tol)^(1/2), its
    centre within tol of the size), so the two are within 2 tol of each other, as shapes: the
    centre and M = U diag(s) U^T (the axes of equal semi-axes, and the dual weights of a
    symmetric set, are not unique). The rank and the convergence flag are the same."""
    out_p, out_c = args[-1], c_args[-1]
    problems = _exact(p[0], c[0], "rank") + _exact(p[3], c[3], "converged")
    size = max(float(np.nanmax(np.abs(out_p[3:6]))), 1e-300)
    tol = 2 * MVEE_TOL * size

    def shape(buf: np.ndarray) -> np.ndarray:
        axes = buf[6:15].reshape(3, 3)
        return axes @ np.diag(buf[3:6]) @ axes.T

    problems += _within(out_p[:3], out_c[:3], tol, "centre")
    problems += _within(shape(out_p), shape(out_c), tol, "shape")
    return problems + _within(np.float64(p[2]), np.float64(c[2]), 2 * MVEE_TOL, "gap")


TOLERANT = {"solve.gram_sigma": _gram_sigma, "mvee.fit": _mvee_fit}


def test_every_kernel_computes_the_same_deferred_and_compiled(both_ways):
    differ = []
    for name, kernel, python, compiled in both_ways:
        if python[0] != compiled[0] or python[0] == "raised":
            if python[:2] != compiled[:2]:
                differ.append(f"{name}: {python[:2]} against {compiled[:2]}")
            continue
        if kernel in TOLERANT:  # the arguments after each run, and the results
            problems = TOLERANT[kernel](python[2], python[1], compiled[1], compiled[2])
        else:
            problems = _exact(python[1], compiled[1], "result")
            problems += _exact(python[2], compiled[2], "arguments after")
        differ += [f"{name}: {problem}" for problem in problems]
    assert not differ, "\n".join(differ)


def test_the_cases_cover_every_kernel_a_caller_calls(both_ways):
    """Every declared kernel, and those the library calls outside the runs' declared calls."""
    from synergy_kin._kernels import warmup

    covered = {kernel for _, kernel, _, _ in both_ways}
    declared = {f"{c.module.rsplit('.', 1)[1]}.{c.kernel.__name__}" for c in warmup.declarations()}
    others = {"mvee.fit", "mvee.hull", "sphere.meb", "objects.normal_rates", "linalg.svd_columns"}
    assert declared | others <= covered, sorted(declared | others - covered)
    # and every case ran without raising, either way (the edge inputs are within the domains)
    raised = [name for name, _, python, _ in both_ways if python[0] == "raised"]
    assert not raised, raised
