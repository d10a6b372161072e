/* spherical_harmonics.c: see spherical_harmonics.h; each function mirrors its Python namesake. */
#include "numerics/numerics.h"

#include <stdlib.h>
#include <string.h>

#include "io/json.h"
#include "io/pyformat.h"
#include "io/resources.h"
#include "physics/spherical_harmonics.h"

double sh_normalization(int n, int m) {
    double q = (double)((2 * n + 1) * (m == 0 ? 1 : 2));
    for (int k = n - m + 1; k <= n + m; k++) q /= k;
    return sqrt(q);
}

void sh_solid_harmonics(const double r[3], double R, int n_max, double V[SH_DIM][SH_DIM], double W[SH_DIM][SH_DIM]) {
    double x = r[0], y = r[1], z = r[2];
    double r2 = x * x + y * y + z * z;
    double rho = R * R / r2;
    double x0 = x * R / r2, y0 = y * R / r2, z0 = z * R / r2;
    for (int n = 0; n <= n_max; n++)
        for (int m = 0; m <= n_max; m++) V[n][m] = W[n][m] = 0.0;
    V[0][0] = R / sqrt(r2);
    for (int m = 0; m <= n_max; m++) {
        if (m > 0) {                                                   /* the sectorial terms */
            V[m][m] = (2 * m - 1) * (x0 * V[m - 1][m - 1] - y0 * W[m - 1][m - 1]);
            W[m][m] = (2 * m - 1) * (x0 * W[m - 1][m - 1] + y0 * V[m - 1][m - 1]);
        }
        if (m + 1 <= n_max) {
            V[m + 1][m] = (2 * m + 1) * z0 * V[m][m];
            W[m + 1][m] = (2 * m + 1) * z0 * W[m][m];
        }
        for (int n = m + 2; n <= n_max; n++) {
            V[n][m] = ((2 * n - 1) * z0 * V[n - 1][m] - (n + m - 1) * rho * V[n - 2][m]) / (n - m);
            W[n][m] = ((2 * n - 1) * z0 * W[n - 1][m] - (n + m - 1) * rho * W[n - 2][m]) / (n - m);
        }
    }
}

/* one term of a derivative of V_nm or W_nm along an axis: factor times basis (kind, n, m); kind 0 V, 1 W */
typedef struct {
    double f;
    int kind, n, m;
} Term;

/* the derivative of (kind, n, m) along axis as degree n + 1 terms (Montenbruck & Gill Eq. 3.33) */
static int derivative(int kind, int n, int m, int axis, Term out[2]) {
    if (kind == 1 && m == 0) return 0;                                /* W_n0 is identically zero */
    int other = kind == 0 ? 1 : 0;
    if (axis == 2) {
        out[0] = (Term){-(n - m + 1.0), kind, n + 1, m};
        return 1;
    }
    if (m == 0) {
        out[0] = (Term){-1.0, axis == 0 ? 0 : 1, n + 1, 1};
        return 1;
    }
    double f = (n - m + 2.0) * (n - m + 1.0);
    if (axis == 0) {
        out[0] = (Term){-0.5, kind, n + 1, m + 1};
        out[1] = (Term){0.5 * f, kind, n + 1, m - 1};
        return 2;
    }
    double sign = kind == 0 ? -1.0 : 1.0;                             /* d/dy: V -> W, W -> -V (m > 0) */
    out[0] = (Term){0.5 * sign, other, n + 1, m + 1};
    out[1] = (Term){0.5 * f * sign, other, n + 1, m - 1};
    return 2;
}

/* The sums of Montenbruck & Gill Eq. 3.33 applied once (g) and twice (G_g) to every coefficient, in the loop
 * order of the Python twin (physics/spherical_harmonics.gravity): n, m, kind, axis i, first-derivative term,
 * then axis j >= i and second-derivative term. Each accumulator gets its products in that order, so laying
 * the products out once per field and summing them per evaluation gives the twin's bits. */
int sh_prepare(GravityField *field) {
    int N = field->degree, cap_g = 0, cap_G = 0;
    sh_release(field);
    for (int pass = 0; pass < 2; pass++) {
        int n_g = 0, n_G = 0;
        for (int n = 0; n <= N; n++) {
            for (int m = 0; m <= n; m++) {
                for (int kind = 0; kind < 2; kind++) {
                    double coef = kind == 0 ? field->C[n][m] : field->S[n][m];
                    if (coef == 0.0) continue;
                    for (int i = 0; i < 3; i++) {
                        Term t1[2];
                        int n1 = derivative(kind, n, m, i, t1);
                        for (int a = 0; a < n1; a++) {
                            double k1 = coef * t1[a].f;
                            if (pass == 1)
                                field->g_terms[n_g] = (ShTerm){k1, i, t1[a].kind * SH_DIM * SH_DIM +
                                                                       t1[a].n * SH_DIM + t1[a].m};
                            n_g++;
                            for (int j = i; j < 3; j++) {
                                Term t2[2];
                                int n2 = derivative(t1[a].kind, t1[a].n, t1[a].m, j, t2);
                                for (int b = 0; b < n2; b++) {
                                    if (pass == 1)
                                        field->G_terms[n_G] = (ShTerm){k1 * t2[b].f, 3 * i + j,
                                                                       t2[b].kind * SH_DIM * SH_DIM +
                                                                       t2[b].n * SH_DIM + t2[b].m};
                                    n_G++;
                                }
                            }
                        }
                    }
                }
            }
        }
        if (pass == 0) {
            cap_g = n_g;
            cap_G = n_G;
            field->g_terms = malloc(sizeof(ShTerm) * (size_t)(cap_g ? cap_g : 1));
            field->G_terms = malloc(sizeof(ShTerm) * (size_t)(cap_G ? cap_G : 1));
            if (!field->g_terms || !field->G_terms) {
                sh_release(field);
                return -1;
            }
        }
    }
    field->n_g = cap_g;
    field->n_G = cap_G;
    return 0;
}

void sh_release(GravityField *field) {
    free(field->g_terms);
    free(field->G_terms);
    field->g_terms = field->G_terms = NULL;
    field->n_g = field->n_G = 0;
}

void sh_gravity(const GravityField *field, const double r[3], double g[3], double G[3][3]) {
    int N = field->degree, hessian = G != NULL;
    double B[2][SH_DIM][SH_DIM];
    sh_solid_harmonics(r, field->R, hessian ? N + 2 : N + 1, B[0], B[1]);
    const double *basis = &B[0][0][0];
    double gg[3] = {0.0, 0.0, 0.0}, GG[9] = {0.0};
    for (int t = 0; t < field->n_g; t++) gg[field->g_terms[t].acc] += field->g_terms[t].k * basis[field->g_terms[t].offset];
    double scale = field->mu / field->R;
    for (int i = 0; i < 3; i++) g[i] = gg[i] * scale / field->R;
    if (!hessian) return;
    for (int t = 0; t < field->n_G; t++) GG[field->G_terms[t].acc] += field->G_terms[t].k * basis[field->G_terms[t].offset];
    double R2 = square(field->R);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) G[i][j] = (j >= i ? GG[3 * i + j] : GG[3 * j + i]) * scale / R2;
}

/* -- coefficient files ------------------------------------------------------------------------------- */

#define MAX_GRAVITY_BYTES (16u << 20)

static int is_number(const JsonValue *v) { return v && v->type == JSON_NUMBER; }   /* not a boolean */

int sh_load_field(const char *resource_dir, const char *name, double mu, int degree, GravityField *field,
                  char *why, size_t why_size) {
    char path[4096], reason[512], names[1024];
    resolve_data_file(resource_dir, "gravity", name, ".json", path, sizeof path);
    size_t length;
    char *text = read_text_file(path, MAX_GRAVITY_BYTES, &length, reason, sizeof reason);
    if (!text) {
        library_names(resource_dir, "gravity", ".json", "", names, sizeof names);
        text_set(why, why_size, "neither a library gravity field (%s) nor a readable file", names);
        return -1;
    }
    JsonValue *root = json_parse(text, reason, sizeof reason);
    free(text);
    if (!root) {
        text_set(why, why_size, "%s: not a gravity coefficient file (JSONDecodeError: %s); it needs reference_radius, "
                 "normalized, C and S (coulombfmu.physics.spherical_harmonics)", path, reason);
        return -1;
    }
    int rc = -1;
    const JsonValue *Rv = json_get(root, "reference_radius"), *nv = json_get(root, "normalized");
    const JsonValue *Cv = json_get(root, "C"), *Sv = json_get(root, "S");
    const char *missing = !Rv ? "reference_radius" : !nv ? "normalized" : !Cv ? "C" : !Sv ? "S" : NULL;
    char v[64];
    if (root->type != JSON_OBJECT || missing) {
        text_set(why, why_size, "%s: not a gravity coefficient file (KeyError: '%s'); it needs reference_radius, "
                 "normalized, C and S (coulombfmu.physics.spherical_harmonics)", path, missing ? missing : "C");
        goto done;
    }
    if (!(is_number(Rv) && Rv->number > 0 && isfinite(Rv->number))) {
        if (is_number(Rv)) py_repr_double(Rv->number, v, sizeof v);
        else text_set(v, sizeof v, "%s", json_type_name(Rv->type));
        text_set(why, why_size, "%s: reference_radius = %s is invalid: valid range is (0, inf) m", path, v);
        goto done;
    }
    int n_file = Cv->type == JSON_ARRAY ? Cv->n - 1 : -1;
    if (Cv->type != JSON_ARRAY || Sv->type != JSON_ARRAY || !(0 <= n_file && n_file <= SH_MAX_DEGREE) || Sv->n != Cv->n) {
        text_set(why, why_size, "%s: C and S must have the same 1 to %d rows (degree 0 to %d)", path, SH_MAX_DEGREE + 1,
                 SH_MAX_DEGREE);
        goto done;
    }
    const JsonValue *tables[2] = {Cv, Sv};
    for (int t = 0; t < 2; t++) {
        for (int n = 0; n <= n_file; n++) {
            const JsonValue *row = &tables[t]->items[n];
            int ok = row->type == JSON_ARRAY && row->n == n + 1;
            for (int m = 0; ok && m <= n; m++) ok = is_number(&row->items[m]) && isfinite(row->items[m].number);
            if (!ok) {
                text_set(why, why_size, "%s: row %d of %s must hold %d finite numbers (orders 0 to %d)", path, n,
                         t ? "S" : "C", n + 1, n);
                goto done;
            }
        }
    }
    if (degree < 0) degree = n_file;
    if (!(0 <= degree && degree <= n_file)) {
        text_set(why, why_size, "degree %d is invalid for %s: valid range is [0, %d]", degree, path, n_file);
        goto done;
    }
    memset(field, 0, sizeof *field);   /* (no terms yet: sh_prepare below) */
    field->mu = mu;
    field->R = Rv->number;
    field->degree = degree;
    int normalized = nv->type == JSON_BOOL ? nv->number != 0 : (nv->type == JSON_NUMBER ? nv->number != 0 :
                     nv->type == JSON_STRING ? nv->string[0] != '\0' : nv->type == JSON_ARRAY ? nv->n > 0 :
                     nv->type == JSON_OBJECT ? nv->n > 0 : 0);              /* Python truthiness */
    for (int n = 0; n <= degree; n++)
        for (int m = 0; m <= n; m++) {
            double c = Cv->items[n].items[m].number, s = Sv->items[n].items[m].number;
            if (normalized) {
                double N = sh_normalization(n, m);
                c = N * c;
                s = N * s;
            }
            field->C[n][m] = c;
            field->S[n][m] = s;
        }
    if (sh_prepare(field) != 0) {
        text_set(why, why_size, "%s: out of memory for degree %d", path, degree);
        goto done;
    }
    rc = 0;
done:
    json_free(root);
    return rc;
}
