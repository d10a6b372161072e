/* linalg.c: see linalg.h. The factorizations work on contiguous rows (four partial sums in the dot
 * products, four-by-four tiles in the Cholesky update), which is what makes the 400 x 400 MSM solve of two
 * 200-sphere bodies cost a few milliseconds. */
#include "numerics/numerics.h"

#include <stddef.h>

#include "numerics/linalg.h"

static double dot(const double *a, const double *b, int n) {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    int k = 0;
    for (; k + 4 <= n; k += 4) {
        s0 += a[k] * b[k];
        s1 += a[k + 1] * b[k + 1];
        s2 += a[k + 2] * b[k + 2];
        s3 += a[k + 3] * b[k + 3];
    }
    for (; k < n; k++) s0 += a[k] * b[k];
    return (s0 + s1) + (s2 + s3);
}

/* A = L L^T in place (L in the lower triangle), left-looking by blocks of four columns: the update of a block
 * column by the columns already factored is done four rows by four columns at a time (16 sums, each in
 * increasing k), which reads each row once per four columns instead of once per column. */
#define CHOL_B 4
int cholesky_factor(double *A, int n) {
    for (int J = 0; J < n; J += CHOL_B) {
        int w = n - J < CHOL_B ? n - J : CHOL_B;
        const double *Lc[CHOL_B];
        for (int c = 0; c < w; c++) Lc[c] = A + (size_t)(J + c) * n;
        /* the block column J..J+w-1, rows J..n-1, minus the products of the columns 0..J-1 */
        for (int I = J; I < n; I += CHOL_B) {
            int h = n - I < CHOL_B ? n - I : CHOL_B;
            double acc[CHOL_B][CHOL_B] = {{0.0}};
            const double *Lr[CHOL_B];
            for (int r = 0; r < h; r++) Lr[r] = A + (size_t)(I + r) * n;
            if (h == CHOL_B && w == CHOL_B) {
                for (int k = 0; k < J; k++) {
                    double a0 = Lr[0][k], a1 = Lr[1][k], a2 = Lr[2][k], a3 = Lr[3][k];
                    double b0 = Lc[0][k], b1 = Lc[1][k], b2 = Lc[2][k], b3 = Lc[3][k];
                    acc[0][0] += a0 * b0; acc[0][1] += a0 * b1; acc[0][2] += a0 * b2; acc[0][3] += a0 * b3;
                    acc[1][0] += a1 * b0; acc[1][1] += a1 * b1; acc[1][2] += a1 * b2; acc[1][3] += a1 * b3;
                    acc[2][0] += a2 * b0; acc[2][1] += a2 * b1; acc[2][2] += a2 * b2; acc[2][3] += a2 * b3;
                    acc[3][0] += a3 * b0; acc[3][1] += a3 * b1; acc[3][2] += a3 * b2; acc[3][3] += a3 * b3;
                }
            } else {
                for (int k = 0; k < J; k++)
                    for (int r = 0; r < h; r++)
                        for (int c = 0; c < w; c++) acc[r][c] += Lr[r][k] * Lc[c][k];
            }
            for (int r = 0; r < h; r++)
                for (int c = 0; c < w; c++)
                    if (I + r >= J + c) A[(size_t)(I + r) * n + J + c] -= acc[r][c];
        }
        /* factor the block column: its own columns' products, then the square root and the division */
        for (int c = 0; c < w; c++) {
            int j = J + c;
            double *Lj = A + (size_t)j * n;
            double d = Lj[j];
            for (int k = J; k < j; k++) d -= Lj[k] * Lj[k];
            if (!(d > 0.0)) return -1;
            double ljj = sqrt(d), inv = 1.0 / ljj;           /* LAPACK's dpotrf scales by 1/l_jj too */
            Lj[j] = ljj;
            for (int i = j + 1; i < n; i++) {
                double *Li = A + (size_t)i * n, s = Li[j];
                for (int k = J; k < j; k++) s -= Li[k] * Lj[k];
                Li[j] = s * inv;
            }
        }
    }
    return 0;
}

void cholesky_solve(const double *L, int n, const double *b, double *x) {
    for (int i = 0; i < n; i++) {                      /* L y = b */
        const double *Li = L + (size_t)i * n;
        x[i] = (b[i] - dot(Li, x, i)) / Li[i];
    }
    for (int i = n - 1; i >= 0; i--) {                 /* L^T x = y */
        double s = x[i];
        for (int k = i + 1; k < n; k++) s -= L[(size_t)k * n + i] * x[k];
        x[i] = s / L[(size_t)i * n + i];
    }
}

int lu_factor(double *A, int n, int *piv) {
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)
            if (fabs(A[(size_t)i * n + k]) > fabs(A[(size_t)p * n + k])) p = i;
        piv[k] = p;
        if (A[(size_t)p * n + k] == 0.0) return -1;
        if (p != k)
            for (int j = 0; j < n; j++) {
                double t = A[(size_t)k * n + j];
                A[(size_t)k * n + j] = A[(size_t)p * n + j];
                A[(size_t)p * n + j] = t;
            }
        double *Ak = A + (size_t)k * n;
        for (int i = k + 1; i < n; i++) {
            double *Ai = A + (size_t)i * n;
            double m = Ai[k] / Ak[k];
            Ai[k] = m;
            for (int j = k + 1; j < n; j++) Ai[j] -= m * Ak[j];
        }
    }
    return 0;
}

void lu_solve(const double *LU, int n, const int *piv, const double *b, double *x) {
    if (x != b)
        for (int i = 0; i < n; i++) x[i] = b[i];
    for (int k = 0; k < n; k++) {
        int p = piv[k];
        if (p != k) { double t = x[k]; x[k] = x[p]; x[p] = t; }
    }
    for (int i = 0; i < n; i++) x[i] -= dot(LU + (size_t)i * n, x, i);
    for (int i = n - 1; i >= 0; i--) {
        const double *r = LU + (size_t)i * n;
        x[i] = (x[i] - dot(r + i + 1, x + i + 1, n - i - 1)) / r[i];
    }
}

int solve3(const double M[3][3], const double b[3], double x[3]) {
    double A[3][4];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) A[i][j] = M[i][j];
        A[i][3] = b[i];
    }
    for (int k = 0; k < 3; k++) {
        int p = k;
        for (int i = k + 1; i < 3; i++)
            if (fabs(A[i][k]) > fabs(A[p][k])) p = i;
        if (p != k)
            for (int j = 0; j < 4; j++) { double t = A[k][j]; A[k][j] = A[p][j]; A[p][j] = t; }
        if (A[k][k] == 0.0) return -1;
        for (int i = k + 1; i < 3; i++) {
            double m = A[i][k] / A[k][k];
            for (int j = k; j < 4; j++) A[i][j] -= m * A[k][j];
        }
    }
    for (int i = 2; i >= 0; i--) {
        double acc = A[i][3];
        for (int j = i + 1; j < 3; j++) acc -= A[i][j] * x[j];
        x[i] = acc / A[i][i];
    }
    return 0;
}
