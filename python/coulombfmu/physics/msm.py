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


class BlockElastance:
    """MSM for several rigid bodies, exploiting the block structure of [S] (seed 000 Eq. 33-35).

    The self block S_b of each body depends only on its sphere model, not on
    the relative pose, so it is built and Cholesky-factored once here. Per
    evaluation, only the mutual blocks S_bc are formed. ``exact=True`` solves the
    full coupled system; ``exact=False`` uses the first-order block inverse of
    seed 000 Eq. 35, generalized to N bodies:
    ``q_b = C_b (V_b 1 - sum_{c != b} S_bc C_c V_c 1)`` with ``C_b = S_b^-1``,
    whose error is second order in the mutual elastances (sphere size over separation).
    """

    def __init__(self, body_spheres: list[tuple[np.ndarray, np.ndarray]], debye_length: float = np.inf):
        self.models = [(np.asarray(p, dtype=float), np.asarray(r, dtype=float)) for p, r in body_spheres]
        self.debye_length = debye_length
        self.self_blocks = [elastance_matrix(p, r, debye_length) for p, r in self.models]
        self.factors = [cho_factor(S) for S in self.self_blocks]
        # C_b 1: the charge distribution of body b alone at 1 V, also pose-independent
        self.unit_charges = [cho_solve(f, np.ones(len(r))) for f, (_, r) in zip(self.factors, self.models)]
        self.slices = []
        start = 0
        for _, r in self.models:
            self.slices.append(slice(start, start + len(r)))
            start += len(r)

    def _mutual(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        d = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=-1)
        S = K_COULOMB / d
        if np.isfinite(self.debye_length):
            S *= np.exp(-d / self.debye_length)
        return S

    def sphere_centres(self, positions: np.ndarray, dcms_BN: list[np.ndarray]) -> np.ndarray:
        """Sphere centres in the common frame: r_b + [BN]^T p for each body's body-frame centres p."""
        return np.vstack([np.asarray(r) + p @ np.asarray(C) for (p, _), r, C in zip(self.models, positions, dcms_BN)])

    def charges(self, centres: np.ndarray, potentials: np.ndarray, exact: bool = True) -> np.ndarray:
        """Sphere charges [C] for common-frame sphere centres and body potentials [V]."""
        V = np.asarray(potentials, dtype=float)
        sl = self.slices
        n = len(self.models)
        if exact:
            M = sl[-1].stop
            S = np.empty((M, M))
            rhs = np.empty(M)
            for b in range(n):
                S[sl[b], sl[b]] = self.self_blocks[b]
                rhs[sl[b]] = V[b]
                for c in range(b + 1, n):
                    S[sl[b], sl[c]] = self._mutual(centres[sl[b]], centres[sl[c]])
                    S[sl[c], sl[b]] = S[sl[b], sl[c]].T
            return solve_charges(S, rhs)
        q = np.empty(sl[-1].stop)
        for b in range(n):
            coupling = np.zeros(len(self.unit_charges[b]))
            for c in range(n):
                if c != b:
                    coupling += self._mutual(centres[sl[b]], centres[sl[c]]) @ (V[c] * self.unit_charges[c])
            q[sl[b]] = V[b] * self.unit_charges[b] - cho_solve(self.factors[b], coupling)
        return q
