"""Point-charge and MSM electrostatics (physics/electrostatics.py, physics/msm.py)."""

import math

import numpy as np
import pytest

from coulombfmu.constants import K_COULOMB
from coulombfmu.physics import electrostatics as es
from coulombfmu.physics import msm

RNG = np.random.default_rng(11)


def test_gradient_law_is_minus_q_grad_phi():
    # Truth: central finite difference of seed 004 Eq. 2 times the test charge.
    qi, qj, lam = 2e-6, -3e-6, 80.0
    rj = np.array([12.0, -5.0, 3.0])
    h = 1e-5
    grad = np.array([(es.shielded_potential(qi, np.linalg.norm(rj + h * e), lam)
                      - es.shielded_potential(qi, np.linalg.norm(rj - h * e), lam)) / (2 * h) for e in np.eye(3)])
    assert np.allclose(es.pair_force(qi, qj, rj, lam), -qj * grad, rtol=1e-7)


def test_king_law_differs_by_the_gradient_factor():
    r, lam = 25.0, 1000.0
    f_grad = es.pair_force(1e-6, 1e-6, np.array([r, 0, 0]), lam)
    f_king = es.pair_force(1e-6, 1e-6, np.array([r, 0, 0]), lam, law="king")
    assert math.isclose(f_grad[0] / f_king[0], 1 + r / lam, rel_tol=1e-14)


@pytest.mark.parametrize("n", [2, 3, 7])
def test_newtons_third_law_point_charges(n):
    F = es.point_charge_forces(RNG.normal(size=(n, 3)) * 20, RNG.normal(size=n) * 1e-6, 150.0)
    assert np.linalg.norm(F.sum(axis=0)) <= 1e-15 * np.abs(F).max() * n


def test_msm_forces_and_torques_cancel_across_bodies():
    # Three bodies of 1-3 spheres each at random poses: total force zero, and
    # total torque about a common point (body torques + r_com x F) zero.
    centres = RNG.normal(size=(6, 3)) + np.repeat(np.array([[0, 0, 0], [15, 0, 0], [0, 12, 3]]), [1, 2, 3], axis=0)
    body = np.array([0, 1, 1, 2, 2, 2])
    com = np.array([centres[body == k].mean(axis=0) for k in range(3)])
    S = msm.elastance_matrix(centres, np.full(6, 0.4))
    q = msm.solve_charges(S, np.array([20e3, -10e3, -10e3, 5e3, 5e3, 5e3]))
    F, L = msm.body_forces_torques(centres, q, body, com)
    scale = np.abs(F).max()
    assert np.linalg.norm(F.sum(axis=0)) < 1e-14 * scale
    total_torque = L.sum(axis=0) + np.cross(com, F).sum(axis=0)
    assert np.linalg.norm(total_torque) < 1e-13 * scale * np.abs(centres).max()


def test_msm_one_sphere_per_body_tends_to_isolated_point_charges():
    # Without mutual capacitance (q = R V / k_c, seed 004 Eq. 1) MSM and the
    # point-charge law differ only through the coupling terms, which vanish
    # like R/d: the relative difference must fall ~10x per decade of distance.
    R, V = 1.0, np.array([25e3, -15e3])
    errs = []
    for d in (10.0, 100.0, 1000.0):
        c = np.array([[0, 0, 0], [d, 0, 0]])
        q_msm = msm.solve_charges(msm.elastance_matrix(c, [R, R]), V)
        F_msm, _ = msm.body_forces_torques(c, q_msm, np.array([0, 1]), c)
        F_pc = es.point_charge_forces(c, es.sphere_charge(V, R), np.inf)
        errs.append(np.linalg.norm(F_msm - F_pc) / np.linalg.norm(F_pc))
    assert errs[0] > errs[1] > errs[2] and errs[2] < 3e-3 and 5 < errs[1] / errs[2] < 20


def exact_two_sphere_capacitance(a, d, terms=60):
    """Smythe's series for two equal spheres (radius a, centre distance d):
    c11 = 4 pi e0 a sinh(b) sum_{n>=0} 1/sinh((2n+1) b), c12 = -4 pi e0 a sinh(b) sum_{n>=1} 1/sinh(2 n b),
    cosh(b) = d / (2a). Returns (c11, c12) in farads."""
    b = math.acosh(d / (2 * a))
    four_pi_e0 = 1 / K_COULOMB
    # terms decay like e^{-2 n b}; 60 terms reach round-off for d >= 3a (b >= 0.96)
    c11 = four_pi_e0 * a * math.sinh(b) * sum(1 / math.sinh((2 * n + 1) * b) for n in range(terms))
    c12 = -four_pi_e0 * a * math.sinh(b) * sum(1 / math.sinh(2 * n * b) for n in range(1, terms))
    return c11, c12


@pytest.mark.parametrize("d_over_a, max_err", [(3, 0.02), (5, 2e-3), (10, 1.2e-4), (20, 8e-6)])
def test_msm_two_unit_spheres_against_image_series(d_over_a, max_err):
    # One sphere per body: the MSM capacitance matrix S^-1 against the exact
    # image-series coefficients. Measured errors (c11, c12): 3 radii 1.9 %, 3.6 %;
    # 5 radii 0.18 %, 0.36 %; 10 radii 1.0e-4, 2.1e-4; 20 radii 6.3e-6, 1.3e-5
    # (bounds set just above; the error falls like (a/d)^4).
    a = 1.0
    c = np.array([[0, 0, 0], [d_over_a * a, 0, 0]])
    C = np.linalg.inv(msm.elastance_matrix(c, [a, a]))
    c11, c12 = exact_two_sphere_capacitance(a, d_over_a * a)
    assert abs(C[0, 0] / c11 - 1) < max_err
    assert abs(C[0, 1] / c12 - 1) < 2 * max_err


def three_sphere_rod(length=3.0, radius=0.5):
    return np.array([[-length / 3, 0, 0], [0, 0, 0], [length / 3, 0, 0]]), np.full(3, radius)


def test_block_solver_exact_equals_full_system_and_first_order_converges():
    # Exact path: the same charges as assembling and solving the whole [S].
    # First-order path (seed 000 Eq. 35): its error is second order in R/d, so a
    # doubling of the separation must cut it by about 4 or more.
    rod = three_sphere_rod()
    sphere = (np.zeros((1, 3)), np.array([1.0]))
    blocks = msm.BlockElastance([rod, sphere])
    V = np.array([20e3, -5e3])
    errs = []
    for d in (10.0, 20.0, 40.0):
        centres = blocks.sphere_centres([np.zeros(3), np.array([0.0, d, 0.0])], [np.eye(3), np.eye(3)])
        full = msm.solve_charges(msm.elastance_matrix(centres, np.concatenate((rod[1], sphere[1]))),
                                 np.array([V[0]] * 3 + [V[1]]))
        exact = blocks.charges(centres, V)
        assert np.allclose(exact, full, rtol=1e-12)
        approx = blocks.charges(centres, V, exact=False)
        errs.append(np.linalg.norm(approx - exact) / np.linalg.norm(exact))
    assert errs[0] < 0.02 and errs[0] / errs[1] > 3.5 and errs[1] / errs[2] > 3.5
