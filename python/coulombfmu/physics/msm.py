"""Multi-Sphere Method: charges and forces of conductors modelled as sets of spheres.

Each body is an equipotential conductor represented by spheres of given
centres and radii (body frame, about the centre of mass). For all M spheres of
all bodies, the potentials and charges are related by the elastance matrix
(seed 000 Eq. 31-32):

    V_i = k_c q_i / R_i + sum_{j != i} k_c q_j / r_ij,      V = [S] q

optionally with the mutual terms Debye-shielded, ``k_c e^{-r_ij/lambda_D}/r_ij``.
Prescribing each body's potential on all its spheres and solving ``S q = V``
gives the sphere charges (the coupled system, seed 000 Eq. 33). The force on
each body is the sum of the Coulomb forces on its spheres from the spheres of
the other bodies (intra-body pairs cancel in force and torque), and the torque
is taken about the body's centre of mass.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import cho_factor, cho_solve, lu_factor, lu_solve

from ..constants import K_COULOMB
from .electrostatics import pair_force


def elastance_matrix(centres: np.ndarray, radii: np.ndarray, debye_length: float = np.inf) -> np.ndarray:
    """[S] of seed 000 Eq. 32 [V/C] for sphere centres (M x 3) [m] and radii (M,) [m]."""
    c = np.asarray(centres, dtype=float)
    R = np.asarray(radii, dtype=float)
    d = np.linalg.norm(c[:, None, :] - c[None, :, :], axis=-1)
    np.fill_diagonal(d, 1.0)
    S = K_COULOMB / d
    if np.isfinite(debye_length):
        S *= np.exp(-d / debye_length)
    np.fill_diagonal(S, K_COULOMB / R)
    return S


def solve_charges(S: np.ndarray, sphere_potentials: np.ndarray) -> np.ndarray:
    """Sphere charges [C] from ``S q = V``; Cholesky when S is symmetric positive definite."""
    try:
        return cho_solve(cho_factor(S), sphere_potentials)
    except np.linalg.LinAlgError:
        return lu_solve(lu_factor(S), sphere_potentials)


def body_forces_torques(centres: np.ndarray, charges: np.ndarray, body_of_sphere: np.ndarray,
                        body_com: np.ndarray, debye_length: float = np.inf) -> tuple[np.ndarray, np.ndarray]:
    """Force [N] on each body and torque [N m] about each body's centre of mass, in the common frame."""
    c = np.asarray(centres, dtype=float)
    q = np.asarray(charges, dtype=float)
    b = np.asarray(body_of_sphere)
    n_bodies = len(body_com)
    F = np.zeros((n_bodies, 3))
    L = np.zeros((n_bodies, 3))
    for i in range(len(q)):
        for j in range(i + 1, len(q)):
            if b[i] == b[j]:
                continue
            f = pair_force(q[i], q[j], c[j] - c[i], debye_length)  # on sphere j
            F[b[j]] += f
            F[b[i]] -= f
            L[b[j]] += np.cross(c[j] - body_com[b[j]], f)
            L[b[i]] -= np.cross(c[i] - body_com[b[i]], f)
    return F, L
