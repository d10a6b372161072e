"""Plain-float 3-vector helpers, each written in one fixed order of operations.

The native twins (``fmus/native/numerics/numerics.h``) evaluate the same expressions in the same order, so a
kernel gives the Python twin's bits. ``math.dist`` and ``math.hypot`` are not used where that matters:
CPython computes them with a scaled, compensated algorithm that C's ``sqrt(x*x + y*y + z*z)`` does not
reproduce bit for bit.
"""

from __future__ import annotations

import math


def norm3(v) -> float:
    return math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])


def distance3(a, b) -> float:
    """|b - a| with the difference taken first (b - a, componentwise)."""
    x, y, z = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    return math.sqrt(x * x + y * y + z * z)


def dot3(a, b) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross3(a, b) -> list[float]:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def matvec3(M, v) -> list[float]:
    """M v, each row summed left to right."""
    return [M[0][0] * v[0] + M[0][1] * v[1] + M[0][2] * v[2], M[1][0] * v[0] + M[1][1] * v[1] + M[1][2] * v[2],
            M[2][0] * v[0] + M[2][1] * v[1] + M[2][2] * v[2]]


def matmul3(A, B) -> list[list[float]]:
    """A B of 3x3 matrices, each entry summed left to right."""
    return [[A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j] for j in range(3)] for i in range(3)]


def solve3(M, b) -> list[float]:
    """M x = b for a 3x3 M by Gaussian elimination with partial pivoting (the first largest pivot), in a fixed
    order; ZeroDivisionError if M is singular."""
    A = [list(M[0]) + [b[0]], list(M[1]) + [b[1]], list(M[2]) + [b[2]]]
    for k in range(3):
        p = k
        for i in range(k + 1, 3):
            if abs(A[i][k]) > abs(A[p][k]):
                p = i
        A[k], A[p] = A[p], A[k]
        if A[k][k] == 0.0:
            raise ZeroDivisionError("singular 3x3 matrix")
        for i in range(k + 1, 3):
            m = A[i][k] / A[k][k]
            for j in range(k, 4):
                A[i][j] -= m * A[k][j]
    x = [0.0, 0.0, 0.0]
    for i in (2, 1, 0):
        acc = A[i][3]
        for j in range(i + 1, 3):
            acc -= A[i][j] * x[j]
        x[i] = acc / A[i][i]
    return x


def mat_t_vec3(M, v) -> list[float]:
    """M^T v."""
    return [M[0][0] * v[0] + M[1][0] * v[1] + M[2][0] * v[2], M[0][1] * v[0] + M[1][1] * v[1] + M[2][1] * v[2],
            M[0][2] * v[0] + M[1][2] * v[1] + M[2][2] * v[2]]
