"""Grasp analysis: SynGrasp parity (G, J, P, range(P), SGVcost, optimum, verdicts) and identities.

Reference: grasp_paradigmatic_qm_4tips.json (SynGrasp 2.2 in Octave; millimetres, unit stiffness).
The parity tests run in SI: positions and J are converted mm -> m at the edge, and SynGrasp's unit
stiffnesses (1 N/mm, 1 N mm/rad) become Ks = 1e3 N/m, Kq = Kz = 1e-3 N m/rad, with which the
contact-force map P (N per synergy unit) is the same in both unit systems. Forces, E, y and costs
are unit-free across the conversion and are compared as they are.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SYNGRASP, mm, syngrasp_json

import synergy_kin as sk
from synergy_kin.errors import GeometryError, MappingError, SynergyError
from synergy_kin.grasp import analysis as gr

CASE_FILE = "grasp_paradigmatic_qm_4tips.json"
TIPS = ["thumb_tip", "index_tip", "middle_tip", "ring_tip"]
KS_SI, KQ_SI, KZ_SI = 1e3, 1e-3, 1e-3  # SynGrasp's 1 N/mm and 1 N mm/rad in SI
SUBSETS = range(5)  # indices into the reference's results: {1}, {1,2}, {1,2,3}, {1..4}, {1..7}


# ------------------------------------------------------------------------------------ fixtures
@pytest.fixture(scope="module")
def ref() -> dict:
    return syngrasp_json(CASE_FILE)


@pytest.fixture(scope="module")
def case(ref) -> dict:
    return ref["case"]


@pytest.fixture(scope="module")
def params(ref) -> dict:
    p = ref["meta"]["parameters"]
    assert p["kq"] == p["kc"] == p["kz"] == 1 and not any(p["w"])
    return {"mu": p["mu"], "fmin": p["fmin"], "fmax": p["fmax"], "k": p["k"]}


@pytest.fixture(scope="module")
def santello() -> np.ndarray:
    path = SYNGRASP / "santello_synergies.csv"
    if not path.is_file():
        pytest.skip(f"Santello synergies not found at {path}")
    s = np.loadtxt(path, delimiter=",", comments="#")
    assert s.shape == (20, 15)
    return s


@pytest.fixture(scope="module")
def hand_grasp(case):
    """Fingertip positions [m] and contact Jacobian [m/rad] of the paradigmatic hand at q."""
    assert case["contact_fingers"] == [1, 2, 3, 4]
    hand = sk.load_hand("paradigmatic", reference_points=TIPS)
    pos, jst = hand.kinematics(np.asarray(case["q"]))
    return pos, gr.contact_jacobian(jst)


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


def analyse(hand_grasp, santello, cols, **kw):
    pos, jac = hand_grasp
    return gr.analyse_grasp(
        jac, pos, None, None, santello, cols, Ks=KS_SI, Kq=KQ_SI, Kz=KZ_SI, **kw
    )


# ------------------------------------------------------------------------- SynGrasp parity
def test_contacts_and_grasp_matrix_match_syngrasp(case, hand_grasp):
    pos, _ = hand_grasp
    contacts_mm = np.asarray(case["contacts"]).T
    assert np.abs(pos - mm(contacts_mm)).max() < 1e-12

    c = gr.hard_finger_contacts(pos)  # SGmakeObject defaults
    assert np.abs(c.center - mm(case["object_center"])).max() < 1e-12
    assert np.abs(c.normals - ref_normals(case)).max() < 1e-9

    g_ref = np.asarray(case["G"])
    g_mm = gr.grasp_matrix(contacts_mm, np.asarray(case["object_center"]))
    assert np.abs(g_mm - g_ref).max() < 1e-9  # same sign of the skew block as SynGrasp
    g_si = gr.grasp_matrix(c.points, c.center)
    assert np.array_equal(g_si[:3], g_ref[:3])
    assert np.abs(g_si[3:] - mm(g_ref[3:])).max() < 1e-12  # moment rows scale with length


def test_contact_jacobian_matches_syngrasp(case, hand_grasp):
    _, jac = hand_grasp
    j_ref = mm(case["J"])
    assert jac.shape == j_ref.shape == (12, 20)
    assert np.abs(jac - j_ref).max() < 1e-12


@pytest.mark.parametrize("i", SUBSETS)
def test_contact_force_map_matches_syngrasp(case, hand_grasp, santello, i):
    res = result(case, i)
    cols = subset_columns(res)
    p_ref = ref_matrix(res, "P")
    pos, jac = hand_grasp
    c = gr.hard_finger_contacts(pos)
    g = gr.grasp_matrix(c.points, c.center)
    maps = gr.quasistatic_maps(g, jac, santello[:, cols], KS_SI, KQ_SI, KZ_SI)
    assert rel_err(maps.P, p_ref) < 1e-9

    # The same maps fed with SynGrasp's own mm-valued G and J and unit stiffnesses.
    maps_mm = gr.quasistatic_maps(np.asarray(case["G"]), np.asarray(case["J"]), santello[:, cols])
    assert rel_err(maps_mm.P, p_ref) < 1e-9
    # Unit stiffnesses in metres are a different (much stiffer-jointed) hand: P differs.
    assert rel_err(gr.quasistatic_maps(g, jac, santello[:, cols]).P, p_ref) > 1e-2

    sv = np.linalg.svd(maps.P, compute_uv=False)
    rank = ref_matrix(res, "E").shape[1]
    assert np.allclose(sv[:rank], np.atleast_1d(res["svd_P"])[:rank], rtol=1e-9, atol=0)


@pytest.mark.parametrize("i", SUBSETS)
def test_internal_force_space_matches_syngrasp(case, hand_grasp, santello, i):
    res = result(case, i)
    a = analyse(hand_grasp, santello, subset_columns(res))
    e_ref = ref_matrix(res, "E")
    assert a.E.shape == e_ref.shape  # rank 6 for 7 synergies: range(P) lies in null(G)
    assert np.abs(a.E @ a.E.T - e_ref @ e_ref.T).max() < 1e-9
    cosines = np.linalg.svd(a.E.T @ e_ref, compute_uv=False)  # principal angles ~ 0
    assert np.allclose(cosines, 1.0, atol=1e-9)


@pytest.mark.parametrize("i", SUBSETS)
def test_cost_at_syngrasp_points_matches(case, params, i):
    res = result(case, i)
    e_ref = ref_matrix(res, "E")
    nrm = ref_normals(case)
    y = np.atleast_1d(res["yopt"])
    assert gr.force_closure_cost(y, e_ref, nrm, **params) == pytest.approx(res["cost"], rel=1e-9)
    lam = gr.contact_forces(y, e_ref)
    assert np.abs(lam - np.asarray(res["lambda"])).max() < 1e-9
    sigma = gr.contact_constraints(
        lam, nrm, mu=params["mu"], fmin=params["fmin"], fmax=params["fmax"]
    )
    assert np.abs(sigma - np.asarray(res["sigma"])).max() < 1e-9
    probes = np.asarray(res["y_probe"], dtype=float).reshape(e_ref.shape[1], -1).T
    for y_p, cost_p in zip(probes, res["cost_at_probe"], strict=True):
        assert gr.force_closure_cost(y_p, e_ref, nrm, **params) == pytest.approx(cost_p, rel=1e-9)


@pytest.mark.parametrize("i", SUBSETS)
def test_optimal_cost_and_force_closure_match_syngrasp(case, hand_grasp, santello, params, i):
    res = result(case, i)
    a = analyse(hand_grasp, santello, subset_columns(res), **params)
    opt = a.optimum
    assert opt.converged
    assert opt.cost == pytest.approx(res["cost"], rel=1e-6)
    assert opt.force_closure is bool(res["force_closure"]) is a.force_closure
    assert opt.force_closure == bool(np.all(opt.sigma < -params["k"]))
    # The optimum is unique (strictly convex cost): the forces agree with SynGrasp's too.
    lam_ref = np.asarray(res["lambda"])
    assert np.abs(opt.forces - lam_ref).max() < 1e-4 * np.abs(lam_ref).max()
    assert np.abs(a.G @ opt.forces).max() < 1e-9  # no external load: internal forces only


@pytest.mark.parametrize("i", [0, 3, 4])
def test_optimum_does_not_depend_on_start(case, params, rng, i):
    res = result(case, i)
    e_ref = ref_matrix(res, "E")
    nrm = ref_normals(case)
    for y0 in [np.zeros(e_ref.shape[1]), 40.0 * rng.standard_normal(e_ref.shape[1])]:
        opt = gr.optimise_internal_forces(e_ref, nrm, y0=y0, **params)
        assert opt.converged
        assert opt.cost == pytest.approx(res["cost"], rel=1e-6)


# ------------------------------------------------------------------------------ identities
def random_grasp(rng, n: int = 4, nq: int = 9):
    pts = rng.uniform(-0.05, 0.05, size=(n, 3))
    jac = 0.05 * rng.standard_normal((3 * n, nq))
    return pts, jac


def random_spd(rng, size: int, scale: float) -> np.ndarray:
    a = rng.standard_normal((size, size))
    return scale * (a @ a.T / size + np.eye(size))


def test_grasp_matrix_moment_is_cross_product(rng):
    pts = rng.normal(size=(3, 3))
    o = rng.normal(size=3)
    f = rng.normal(size=(3, 3))
    wrench = gr.grasp_matrix(pts, o) @ f.reshape(-1)
    assert np.allclose(wrench[:3], f.sum(axis=0))
    assert np.allclose(wrench[3:], np.cross(pts - o, f).sum(axis=0))
    v = rng.normal(size=3)
    assert np.allclose(gr.skew(v) @ f[0], np.cross(v, f[0]))


def test_grasp_inverse_is_right_inverse(rng, case):
    g_ref = np.asarray(case["G"])
    pts, _ = random_grasp(rng)
    g_rand = gr.grasp_matrix(pts, pts.mean(axis=0))
    for g in (g_ref, g_rand):
        ks = random_spd(rng, g.shape[1], 1e3)
        for gp in (gr.grasp_pinv(g), gr.grasp_pinv(g, ks)):
            assert np.abs(g @ gp - np.eye(6)).max() < 1e-9
        assert np.allclose(gr.grasp_pinv(g), np.linalg.pinv(g))


@pytest.mark.parametrize("i", SUBSETS)
def test_internal_forces_exert_no_wrench(hand_grasp, santello, case, i):
    a = analyse(hand_grasp, santello, subset_columns(result(case, i)))
    assert np.abs(a.G @ a.E).max() < 1e-12
    assert np.abs(a.E.T @ a.E - np.eye(a.E.shape[1])).max() < 1e-12
    assert np.abs(a.G @ a.maps.P).max() < 1e-12 * np.abs(a.maps.P).max() * 1e3


def test_quasistatic_equilibria_with_general_stiffness(rng):
    """The maps satisfy the grasp's equilibria for any SPD Ks, Kq, Kz (catches misplaced Ks)."""
    pts, jac = random_grasp(rng, n=4, nq=9)
    c = gr.hard_finger_contacts(pts)
    g = gr.grasp_matrix(c.points, c.center)
    s = rng.standard_normal((9, 3))
    ks, kq, kz = random_spd(rng, 12, 1e3), random_spd(rng, 9, 1e-2), random_spd(rng, 3, 1e-2)
    m = gr.quasistatic_maps(g, jac, s, ks, kq, kz)
    # contact forces from contact deformation: dlambda = Ks (J dq - G^T du)
    assert np.allclose(m.P, ks @ (jac @ m.Q - g.T @ m.V), rtol=0, atol=1e-12 * np.abs(m.P).max())
    assert np.allclose(g @ m.P, 0, atol=1e-12 * np.abs(m.P).max() * 10)  # object in equilibrium
    assert np.allclose(m.T, jac.T @ m.P)  # torques balance the contact forces
    assert np.allclose(m.T, kq @ (s @ m.Y - m.Q))  # joint compliance: tau = Kq (S z - q)
    assert np.allclose(s.T @ m.T, kz @ (np.eye(3) - m.Y))  # synergy compliance
    assert np.allclose(m.Q, m.X @ s @ m.Y) and np.allclose(m.V, m.Vq @ m.X @ s @ m.Y)
    with pytest.raises(ValueError, match="read-only"):
        m.P[0, 0] = 1.0


def test_geometric_terms_enter_like_syngrasp(rng):
    pts, jac = random_grasp(rng)
    c = gr.hard_finger_contacts(pts)
    g = gr.grasp_matrix(c.points, c.center)
    s = rng.standard_normal((9, 2))
    kjq, kju, ksz = 1e-3 * random_spd(rng, 9, 1.0), 1e-3 * rng.normal(size=(9, 6)), 1e-3 * np.eye(2)
    m0 = gr.quasistatic_maps(g, jac, s, 1e3, 1e-2, 1e-2)
    m = gr.quasistatic_maps(g, jac, s, 1e3, 1e-2, 1e-2, Kjq=kjq, Kju=kju, Ksz=ksz)
    assert np.allclose(m.Uq, m0.Uq + kjq + kju @ m0.Vq)
    assert np.allclose(m.Z, s.T @ m.Uq @ m.X @ s + ksz)


def test_rigid_body_motions(hand_grasp, santello, case):
    for i in SUBSETS:
        a = analyse(hand_grasp, santello, subset_columns(result(case, i)))
        rb = a.rigid_body
        nz = len(a.synergies)
        assert rb.dz.shape == (nz, nz - a.E.shape[1])  # 7 synergies: one force-free direction
        if rb.dz.shape[1] == 0:
            continue
        assert np.abs(rb.dz.T @ rb.dz - np.eye(rb.dz.shape[1])).max() < 1e-12
        assert np.abs(a.maps.P @ rb.dz).max() < 1e-12
        assert np.abs(rb.object_motion).max() > 1e-6  # the object does move
        # hand and object move together: no contact deformation
        contact = a.J @ rb.joint_motion
        assert np.abs(contact - a.G.T @ rb.object_motion).max() < 1e-9 * np.abs(contact).max()
        assert np.allclose(rb.synergy_motion, a.maps.Y @ rb.dz)


# ---------------------------------------------------------------------- the cost function
def test_penalty_is_sgvcost_function():
    k = 0.01
    a, b, c = 3 / (2 * k**4), 4 / k**3, 3 / k**2
    s = np.array([-5.0, -0.5, -0.010001, -0.01, 0.0, 0.3, 2.0])
    expected = [1 / (2 * x**2) if x < -k else a * x**2 + b * x + c for x in s]
    assert np.allclose(gr.penalty(s, k), expected, rtol=1e-14)
    # C2 at the margin: value, slope and curvature of both branches agree at s = -k
    h = 1e-7
    lo, mid, hi = gr.penalty(np.array([-k - h, -k, -k + h]), k)
    assert mid == pytest.approx(1 / (2 * k**2), rel=1e-12)
    assert (hi - lo) / (2 * h) == pytest.approx(1 / k**3, rel=1e-6)
    assert (hi - 2 * mid + lo) / h**2 == pytest.approx(3 / k**4, rel=1e-3)


@pytest.mark.parametrize("i", [0, 2, 3, 4])
def test_cost_is_convex_along_random_lines(case, params, rng, i):
    res = result(case, i)
    e_ref = ref_matrix(res, "E")
    nrm = ref_normals(case)
    y_opt = np.atleast_1d(res["yopt"])

    def f(y):
        return gr.force_closure_cost(y, e_ref, nrm, **params)

    for _ in range(200):
        spread = rng.choice([0.3, 3.0, 30.0])
        y1 = y_opt + spread * rng.standard_normal(y_opt.shape)
        y2 = y_opt + spread * rng.standard_normal(y_opt.shape)
        mid = f(0.5 * (y1 + y2))
        assert mid <= 0.5 * (f(y1) + f(y2)) * (1 + 1e-12)


@pytest.mark.parametrize("i", [1, 4])
def test_cost_derivatives_match_finite_differences(case, params, rng, i):
    res = result(case, i)
    e_ref = ref_matrix(res, "E")
    nrm = ref_normals(case)
    n, h = nrm.shape[0], e_ref.shape[1]
    args = (e_ref.reshape(n, 3, h), np.zeros((n, 3)), nrm, tuple(params.values()))
    for _ in range(5):
        y = np.atleast_1d(res["yopt"]) + 2.0 * rng.standard_normal(h)
        c, g, hs = gr._cost_derivatives(y, *args, order=2)
        step = 1e-6
        for j in range(h):
            dy = np.zeros(h)
            dy[j] = step
            cp, gp, _ = gr._cost_derivatives(y + dy, *args, order=1)
            cm, gm, _ = gr._cost_derivatives(y - dy, *args, order=1)
            assert (cp - cm) / (2 * step) == pytest.approx(g[j], rel=1e-5, abs=1e-9 * abs(c))
            assert np.allclose((gp - gm) / (2 * step), hs[:, j], rtol=1e-5, atol=1e-8 * abs(c))


def test_symmetric_three_finger_grasp_is_force_closure():
    """Three contacts 120 degrees apart on a 3 cm circle, all internal forces controllable."""
    ang = np.deg2rad([90.0, 210.0, 330.0])
    pts = 0.03 * np.column_stack([np.cos(ang), np.sin(ang), np.zeros(3)])
    c = gr.hard_finger_contacts(pts)
    g = gr.grasp_matrix(c.points, c.center)
    e = np.linalg.svd(g)[2][6:].T  # null(G): the 3 internal forces
    opt = gr.optimise_internal_forces(e, c.normals)
    assert opt.force_closure and opt.converged and opt.cost < 1.0
    normal = np.einsum("ij,ij->i", opt.forces.reshape(3, 3), c.normals)
    assert np.allclose(normal, normal[0]) and normal[0] > 1.0  # symmetric squeeze
    # With a load it must also balance the wrench: G lambda = -w.
    w = np.array([0.0, 0.0, -2.0, 0.0, 0.0, 0.0])
    opt_w = gr.optimise_internal_forces(e, c.normals, w=w, G_pinv=gr.grasp_pinv(g))
    assert np.allclose(g @ opt_w.forces, -w)
    # Force bounds 0.015 N apart: every constraint can hold (sigma < 0), but not with margin k.
    tight = gr.optimise_internal_forces(e, c.normals, fmin=1.0, fmax=1.015, k=0.01)
    assert np.all(tight.sigma < 0) and not tight.force_closure
    assert np.allclose(tight.sigma[:, :2], -0.0075, atol=1e-6)
    # A basis with no internal forces leaves nothing to optimise.
    opt_0 = gr.optimise_internal_forces(np.zeros((9, 0)), c.normals)
    assert opt_0.y.shape == (0,) and not opt_0.force_closure


def test_internal_force_basis_rank_tolerance(rng):
    u = np.linalg.qr(rng.standard_normal((12, 3)))[0]
    p = np.column_stack([u[:, 0], 0.1 * u[:, 1], 1e-14 * u[:, 2], 2 * u[:, 0]])
    assert gr.internal_force_basis(p).shape == (12, 2)
    assert gr.internal_force_basis(p, rtol=1e-15).shape == (12, 3)
    assert gr.internal_force_basis(p, max_rank=1).shape == (12, 1)
    assert gr.internal_force_basis(np.zeros((12, 2))).shape == (12, 0)


# --------------------------------------------------------------------------------- errors
def test_errors_are_one_line_and_typed(rng):
    pts, jac = random_grasp(rng)
    c = gr.hard_finger_contacts(pts)
    g = gr.grasp_matrix(c.points, c.center)
    s = rng.standard_normal((9, 2))
    collinear = np.outer(np.linspace(0, 1, 4), [1.0, 2.0, 3.0])
    cases = [
        (
            MappingError,
            lambda: gr.quasistatic_maps(gr.grasp_matrix(collinear, np.zeros(3)), jac, s),
        ),
        (MappingError, lambda: gr.quasistatic_maps(g, jac[:-1], s)),
        (SynergyError, lambda: gr.quasistatic_maps(g, jac, s[:-1])),
        (MappingError, lambda: gr.quasistatic_maps(g, jac, s, Ks=-1.0)),
        (MappingError, lambda: gr.quasistatic_maps(g, jac, s, Kq=np.ones((9, 9)))),
        (MappingError, lambda: gr.quasistatic_maps(g, jac, s, Kz=np.ones(3))),
        (GeometryError, lambda: gr.hard_finger_contacts(pts, center=pts[0])),
        (GeometryError, lambda: gr.hard_finger_contacts(pts[:, :2])),
        (GeometryError, lambda: gr.grasp_matrix(pts, [0.0, np.nan, 0.0])),
        (MappingError, lambda: gr.contact_jacobian(jac[:-1])),
        (MappingError, lambda: gr.contact_jacobian(jac, [0, 7])),
        (MappingError, lambda: gr.force_closure_cost([1.0], np.ones((12, 2)), c.normals)),
        (MappingError, lambda: gr.optimise_internal_forces(np.ones((12, 1)), c.normals, fmax=0.5)),
        (MappingError, lambda: gr.contact_forces([1.0], np.ones((12, 1)), w=np.ones(6))),
        (SynergyError, lambda: gr.analyse_grasp(jac, pts, None, None, s, [0, 2])),
    ]
    for exc, call in cases:
        with pytest.raises(exc) as info:
            call()
        msg = str(info.value)
        assert "\n" not in msg and len(msg) > 20, msg
