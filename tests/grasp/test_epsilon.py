"""Ferrari–Canny ε against an independent computation: the facets found by enumerating every
hyperplane through 6 of the primitive wrenches (no Qhull), and the support function sampled
over random directions (an upper bound)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from synergy_kin.grasp.epsilon import ferrari_canny, primitive_wrenches

R = 0.03  # sphere radius [m]


def _on_sphere(directions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Contacts on a sphere of radius R about the origin at unit ``directions``, normals inward."""
    u = directions / np.linalg.norm(directions, axis=1, keepdims=True)
    return R * u, -u


def _axes() -> np.ndarray:
    return np.vstack([np.eye(3), -np.eye(3)])


def _tetrahedron() -> np.ndarray:
    return np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)


def _depth_by_enumeration(w: np.ndarray) -> float:
    """Distance from the origin to the boundary of conv(w) by brute force: every hyperplane
    through 6 affinely independent rows that has all rows on one side is a facet's; the depth is
    the least offset of those, 0 if the origin is on the wrong side of one."""
    subsets = np.array(list(itertools.combinations(range(len(w)), 6)))
    X = w[subsets]  # (N, 6, 6)
    A = np.concatenate([X, -np.ones((len(X), 6, 1))], axis=2)  # a . x - b = 0 for each row
    _, s, vt = np.linalg.svd(A)
    full = s[:, -1] > 1e-9 * s[:, 0]  # 6 affinely independent points: a 1-D null space
    ab = vt[full, -1, :]
    a, b = ab[:, :6], ab[:, 6]
    norm = np.linalg.norm(a, axis=1)
    keep = norm > 1e-12
    a, b = a[keep] / norm[keep, None], b[keep] / norm[keep]
    side = w @ a.T - b  # (rows, planes)
    scale = np.abs(w).max()
    below = np.all(side <= 1e-9 * scale, axis=0)
    above = np.all(side >= -1e-9 * scale, axis=0)
    offsets = np.concatenate([b[below], -b[above]])  # oriented so the hull is on a . x <= b
    assert offsets.size, "no facet found: the set is degenerate"
    return max(float(offsets.min()), 0.0)


def _sampled_support_minimum(w: np.ndarray, n: int, rng: np.random.Generator) -> float:
    """min over n random unit directions u of max_i u . w_i: >= ε (ε is its minimum)."""
    u = rng.normal(size=(n, 6))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    return float((u @ w.T).max(axis=1).min())


@pytest.mark.parametrize(
    ("directions", "edges"), [(_tetrahedron(), 4), (_axes(), 3), (_tetrahedron(), 5)]
)
def test_epsilon_equals_the_enumerated_facets(directions, edges, rng):
    p, n = _on_sphere(directions)
    q = ferrari_canny(p, n, np.zeros(3), mu=0.5, edges=edges, length=R)
    oracle = _depth_by_enumeration(q.wrenches)
    assert q.force_closure and oracle > 0
    # both are the offsets of the same planes, computed from 6 points each: round-off only
    assert q.epsilon == pytest.approx(oracle, rel=1e-9, abs=1e-12)
    # the support function's minimum over the sphere is ε: a sample of it bounds ε from above
    assert q.epsilon <= _sampled_support_minimum(q.wrenches, 20_000, rng) + 1e-12


def test_six_contacts_on_the_axes_with_eight_edges():
    p, n = _on_sphere(_axes())
    q = ferrari_canny(p, n, np.zeros(3), mu=0.5, edges=8)
    assert q.length == pytest.approx(R)  # the default torque scale: the contacts' radius
    assert q.force_closure and q.epsilon > 0
    # the pyramid of 8 edges holds the one of 4 (every other edge): ε can only grow
    q4 = ferrari_canny(p, n, np.zeros(3), mu=0.5, edges=4)
    assert q.epsilon >= q4.epsilon - 1e-12


def test_two_contacts_on_one_side_are_not_force_closure():
    p, n = _on_sphere(np.array([[1.0, 0.0, 0.0], [0.8, 0.6, 0.0]]))
    q = ferrari_canny(p, n, np.zeros(3))
    assert q.epsilon == 0.0 and not q.force_closure


def test_two_opposite_contacts_cannot_resist_a_torque_about_their_axis():
    # hard-finger contacts transmit no torque: the line through them is a free axis
    p, n = _on_sphere(np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]))
    assert ferrari_canny(p, n, np.zeros(3)).epsilon == 0.0


def test_degenerate_sets_give_zero():
    p, n = _on_sphere(np.array([[1.0, 0.0, 0.0]]))
    assert ferrari_canny(p, n, np.zeros(3), edges=3).epsilon == 0.0  # 3 wrenches < 7
    # frictionless: all wrenches of a contact coincide, the hull is flat in 6-D
    p, n = _on_sphere(_axes())
    assert ferrari_canny(p, n, np.zeros(3), mu=0.0).epsilon == 0.0


def test_epsilon_is_invariant_to_the_order_of_the_contacts(rng):
    p, n = _on_sphere(rng.normal(size=(5, 3)))
    q = ferrari_canny(p, n, np.zeros(3))
    for _ in range(3):
        k = rng.permutation(len(p))
        other = ferrari_canny(p[k], n[k], np.zeros(3))
        assert other.epsilon == pytest.approx(q.epsilon, rel=1e-9, abs=1e-12)


def test_wrenches_are_the_cone_edges_with_unit_normal_component():
    p, n = _on_sphere(_axes())
    w = primitive_wrenches(p, n, np.zeros(3), mu=0.5, edges=8, length=R)
    f = w[:, :3].reshape(6, 8, 3)
    normal = np.einsum("cej,cj->ce", f, n)
    np.testing.assert_allclose(normal, 1.0, atol=1e-12)
    tangential = np.linalg.norm(f - normal[..., None] * n[:, None, :], axis=2)
    np.testing.assert_allclose(tangential, 0.5, atol=1e-12)
    # torques about the centre of radial contacts: (p x f) / R, orthogonal to the normal
    np.testing.assert_allclose(np.einsum("cej,cj->ce", w[:, 3:].reshape(6, 8, 3), n), 0, atol=1e-12)
