/* numerics.h: included first by every source file of the native runtime above io/ (it includes
 * base/visibility.h first).
 *
 * The kernels are twins of python/coulombfmu/physics/ and evaluate the same expressions in the same
 * order, so that on one machine they give the Python twin's bits where it works on plain floats.
 * That needs every a * b + c rounded twice, as Python does: no fused multiply-add contraction,
 * which GCC enables by default outside strict ISO mode (e.g. CMake's -std=gnu99) on targets that
 * have FMA instructions (arm64). The pragmas turn it off; x86-64 without -march has no FMA anyway.
 */
#ifndef COULOMBFMU_NUMERICS_H
#define COULOMBFMU_NUMERICS_H

#include "base/visibility.h"     /* first: see there */

#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

#include <math.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* constants.py, one place: the same literals and the same derivations */
#define MU_EARTH 3.986004418e14
#define R_GEO 42164137.0
#define SPEED_OF_LIGHT 299792458.0
#define SOLAR_FLUX_1AU 1372.5398
#define ELEMENTARY_CHARGE 1.602176634e-19
#define EPSILON_0 8.8541878128e-12
#define K_COULOMB (1.0 / (4.0 * M_PI * EPSILON_0))
#define BOLTZMANN 1.380649e-23
#define ELECTRON_MASS 9.1093837015e-31
#define PROTON_MASS 1.67262192369e-27
#define STANDARD_GRAVITY 9.80665

static inline double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static inline void cross3(const double *a, const double *b, double *out) {
    double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

/* sqrt of the sum of squares in that order (physics.floats.norm3; not math.dist, which CPython computes otherwise) */
/* x^2 as one rounded product. Not pow(x, 2.0): GCC folds that into x * x, another compiler or libm need
 * not, and the Python twin writes x * x too (its x**2 calls libm's pow, which is not correctly rounded). */
static inline double square(double x) { return x * x; }

static inline double norm3(const double *a) { return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

/* M v for a row-major 3x3 M */
static inline void matvec3(const double M[3][3], const double *v, double *out) {
    double x = M[0][0] * v[0] + M[0][1] * v[1] + M[0][2] * v[2];
    double y = M[1][0] * v[0] + M[1][1] * v[1] + M[1][2] * v[2];
    double z = M[2][0] * v[0] + M[2][1] * v[1] + M[2][2] * v[2];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

/* M^T v */
static inline void matTvec3(const double M[3][3], const double *v, double *out) {
    double x = M[0][0] * v[0] + M[1][0] * v[1] + M[2][0] * v[2];
    double y = M[0][1] * v[0] + M[1][1] * v[1] + M[2][1] * v[2];
    double z = M[0][2] * v[0] + M[1][2] * v[1] + M[2][2] * v[2];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

#endif
