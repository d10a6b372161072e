"""Rigid-body attitude dynamics and gravity-gradient torque.

- Euler's equation ``J w' = L - w x J w`` (seed 002 Eq. 4.22), w = w_BN in B,
  J the inertia tensor about the centre of mass in B (full, symmetric,
  positive definite, with tensor entries ``J[i, j] = -int x_i x_j dm`` off the
  diagonal).
- Gravity-gradient tensor of a point mass, ``G = mu/R^3 (3 R_hat R_hat^T - I)``,
  and the torque ``T = int rho x (G rho) dm`` (seed 002 Eq. 4.42-4.44), which for
  any symmetric G depends on the body through its second moment
  ``P = int rho rho^T dm = tr(J)/2 I - J``: ``T_i = eps_ijk (G P)_kj``.
  Seed 002 Eq. 4.44 is this sum written out with products of inertia defined
  positive (``I_xy = +int x y dm``), i.e. ``I_xy = -J[0, 1]``; with that
  mapping the two agree term by term. For a point-mass field it equals
  ``3 mu/R^5 R x (J R)``.
"""

from __future__ import annotations

import numpy as np

from .rotations import quaternion_rate


def angular_acceleration(J: np.ndarray, J_inv: np.ndarray, omega: np.ndarray, torque: np.ndarray) -> np.ndarray:
    """w' [rad/s^2] from Euler's equation (seed 002 Eq. 4.22)."""
    h = J @ omega
    w = omega
    # w x (J w), written out: numpy.cross costs ~50x more on 3-vectors and this runs in the RHS
    gyro = np.array([w[1] * h[2] - w[2] * h[1], w[2] * h[0] - w[0] * h[2], w[0] * h[1] - w[1] * h[0]])
    return J_inv @ (torque - gyro)


def attitude_rhs(q: np.ndarray, omega: np.ndarray, J: np.ndarray, J_inv: np.ndarray,
                 torque: np.ndarray) -> np.ndarray:
    """Derivative of the attitude state [q_BN, w_BN_B] (seed 002 Eq. 4.22-4.23)."""
    return np.concatenate((quaternion_rate(q, omega), angular_acceleration(J, J_inv, omega, torque)))


def gravity_gradient_tensor(R_B: np.ndarray, mu: float) -> np.ndarray:
    """Gradient of the point-mass gravity field at R (from the attracting centre), in B [1/s^2]."""
    R = np.asarray(R_B, dtype=float)
    r = float(np.linalg.norm(R))
    u = R / r
    return mu / r**3 * (3.0 * np.outer(u, u) - np.eye(3))


def gravity_gradient_torque(G: np.ndarray, J: np.ndarray) -> np.ndarray:
    """Torque about the centre of mass [N m] from gravity gradient G and inertia J (seed 002 Eq. 4.44)."""
    P = 0.5 * np.trace(J) * np.eye(3) - J
    M = G @ P
    return np.array([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]])


def validate_inertia(J: np.ndarray) -> str | None:
    """Return None if J is a physical inertia tensor, else a sentence saying why not.

    Physical means symmetric (to 1e-12 relative), positive definite, and
    satisfying the triangle inequalities of the principal moments.
    """
    J = np.asarray(J, dtype=float)
    if not np.all(np.isfinite(J)):
        return "has non-finite entries"
    scale = float(np.max(np.abs(J)))
    if scale == 0.0:
        return "is zero"
    if np.max(np.abs(J - J.T)) > 1e-12 * scale:
        return "is not symmetric"
    w = np.linalg.eigvalsh(J)
    if w[0] <= 0.0:
        return f"is not positive definite (principal moments {w.tolist()} kg m2)"
    if w[2] > w[0] + w[1] + 1e-12 * scale:
        return f"violates the triangle inequality of principal moments ({w.tolist()} kg m2)"
    return None
