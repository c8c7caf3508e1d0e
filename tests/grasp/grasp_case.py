"""The SynGrasp grasp case shared by the tests of synergy_kin.grasp: constants and helpers.

Reference: grasp_paradigmatic_qm_4tips.json (SynGrasp 2.2 in Octave; millimetres, unit stiffness).
The parity tests run in SI: positions and J are converted mm -> m at the edge, and SynGrasp's unit
stiffnesses (1 N/mm, 1 N mm/rad) become Ks = 1e3 N/m, Kq = Kz = 1e-3 N m/rad, with which the
contact-force map P (N per synergy unit) is the same in both unit systems. Forces, E, y and costs
are unit-free across the conversion and are compared as they are.

The fixtures on this case are in grasp_fixtures.py; the constants and helpers are here.
"""

from __future__ import annotations

import numpy as np

from synergy_kin import grasp as gr

CASE_FILE = "grasp_paradigmatic_qm_4tips.json"
TIPS = ["thumb_tip", "index_tip", "middle_tip", "ring_tip"]
KS_SI, KQ_SI, KZ_SI = 1e3, 1e-3, 1e-3  # SynGrasp's 1 N/mm and 1 N mm/rad in SI
SUBSETS = range(5)  # indices into the reference's results: {1}, {1,2}, {1,2,3}, {1..4}, {1..7}
EPS = float(np.finfo(float).eps)


def result(case, i: int) -> dict:
    return case["results"][i]


def subset_columns(res: dict) -> list[int]:
    return [int(s) - 1 for s in np.atleast_1d(res["subset"])]  # SynGrasp's 1-based to 0-based


def ref_matrix(res: dict, key: str, rows: int = 12) -> np.ndarray:
    return np.asarray(res[key], dtype=float).reshape(rows, -1)


def ref_normals(case) -> np.ndarray:
    return np.asarray(case["normals"], dtype=float).T  # SynGrasp stores 3 x n


def rel_err(a, b) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.abs(a - b).max() / np.abs(b).max())


def gamma(n: int) -> float:
    """Higham's gamma_n = n u / (1 - n u), u = eps / 2: a computed product of inner dimension n
    obeys |fl(A B) - A B| <= gamma_n |A| |B| elementwise, whatever the BLAS kernel's order of the
    sums and its use of FMA."""
    u = EPS / 2
    return n * u / (1 - n * u)


def range_basis_wrench_bound(G, P, E) -> float:
    """The largest |G @ E| that rounding allows for E, the SVD basis of range(P), when G P ~ 0.

    E = (P + dP) V_r / sigma_r exactly for the SVD's backward error dP, ||dP||_2 <= p eps ||P||_2
    (LAPACK; p = max(m, n) here), up to a departure from orthonormality of the same order, so
    ||G E||_2 <= (||G P||_2 + p eps ||G||_2 ||P||_2) / sigma_r(P) + p eps ||G||_2. ||G P||_2 is
    taken from the computed product plus its rounding (gamma), and the test's own product G @ E
    adds gamma |G| |E|. A basis that leaves range(P) (a wrong column, a lost direction) gives
    |G E| of order ||G||, decades above; a P that leaves null(G) is caught by |G P| itself.
    """
    sv = np.linalg.svd(P, compute_uv=False)
    r = E.shape[1]
    p = max(P.shape)
    g2 = np.linalg.norm(G, 2)
    gp = np.linalg.norm(G @ P, 2) + gamma(G.shape[1]) * np.linalg.norm(np.abs(G) @ np.abs(P), 2)
    ge = (gp + p * EPS * g2 * sv[0]) / sv[r - 1] + p * EPS * g2
    return float(ge + (gamma(G.shape[1]) * (np.abs(G) @ np.abs(E))).max())


def analyse(hand_grasp, santello, cols, **kw):
    pos, jac = hand_grasp
    return gr.analyse_grasp(
        jac, pos, None, None, santello, cols, Ks=KS_SI, Kq=KQ_SI, Kz=KZ_SI, **kw
    )


def random_grasp(rng, n: int = 4, nq: int = 9):
    pts = rng.uniform(-0.05, 0.05, size=(n, 3))
    jac = 0.05 * rng.standard_normal((3 * n, nq))
    return pts, jac


def random_spd(rng, size: int, scale: float) -> np.ndarray:
    a = rng.standard_normal((size, size))
    return scale * (a @ a.T / size + np.eye(size))
