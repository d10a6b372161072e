/* interaction.c: see interaction.h; the same operations in the same order as the Python twins. */
#include "numerics/numerics.h"

#include <string.h>

#include "physics/electrostatics.h"
#include "physics/interaction.h"
#include "numerics/linalg.h"
#include "io/pyformat.h"

void separation_message(int a, int b, double d, double limit, const char *reason, char *why, size_t why_size) {
    char g1[FMT_G_SIZE], g2[FMT_G_SIZE];
    text_set(why, why_size, "bodies %d and %d are %s m apart, which is not more than the sum of their bounding radii "
             "(%s m): %s", a, b, fmt_g(g1, d, 6), fmt_g(g2, limit, 6), reason && reason[0] ? reason : "they overlap");
}

int check_separation(const BodyModel *models, int n, const double *r, char *why, size_t why_size) {
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            double x = r[3 * j] - r[3 * i], y = r[3 * j + 1] - r[3 * i + 1], z = r[3 * j + 2] - r[3 * i + 2];
            double d = sqrt(x * x + y * y + z * z);
            double limit = models[i].bounding_radius + models[j].bounding_radius;
            if (!(d > limit)) {
                separation_message(i + 1, j + 1, d, limit, EXPANSION_LIMIT, why, why_size);
                return -1;
            }
        }
    return 0;
}

int point_charges_evaluate(const double *C_S, int n, int mutual, const double *r, const double *V, double debye,
                           int law, double (*F)[3], double *Q, char *why, size_t why_size) {
    if (!mutual) {
        for (int b = 0; b < n; b++) Q[b] = C_S[b] * V[b];
    } else {
        double S[64], rhs[8];
        int piv[8];
        for (int i = 0; i < n; i++) {
            rhs[i] = V[i];
            for (int j = 0; j < n; j++) {
                if (i == j) {
                    S[i * n + j] = 1.0 / C_S[i];
                    continue;
                }
                double x = r[3 * i] - r[3 * j], y = r[3 * i + 1] - r[3 * j + 1], z = r[3 * i + 2] - r[3 * j + 2];
                S[i * n + j] = shielded_elastance(sqrt(x * x + y * y + z * z), debye);
            }
        }
        double L[64];
        memcpy(L, S, sizeof(double) * (size_t)(n * n));
        if (cholesky_factor(L, n) == 0) {
            cholesky_solve(L, n, rhs, Q);
        } else if (lu_factor(S, n, piv) == 0) {
            lu_solve(S, n, piv, rhs, Q);
        } else {
            text_set(why, why_size, "the one-sphere-per-body elastance is singular for this geometry");
            return -1;
        }
    }
    for (int b = 0; b < n; b++) F[b][0] = F[b][1] = F[b][2] = 0.0;
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            double rij[3] = {r[3 * j] - r[3 * i], r[3 * j + 1] - r[3 * i + 1], r[3 * j + 2] - r[3 * i + 2]};
            double d = sqrt(rij[0] * rij[0] + rij[1] * rij[1] + rij[2] * rij[2]);
            if (!(d > 0.0)) {
                text_set(why, why_size, "two point charges at the same position: the force is singular");
                return -1;
            }
            double w = pair_force_weight(Q[i], Q[j], d, debye, law);
            for (int k = 0; k < 3; k++) {
                double f = w * rij[k];
                F[j][k] += f;
                F[i][k] -= f;
            }
        }
    return 0;
}
