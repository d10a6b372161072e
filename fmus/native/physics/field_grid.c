/* field_grid.c: see field_grid.h; the same operations in the same order as physics/field_grid.py. */
#include "numerics/numerics.h"

#include <stdlib.h>
#include <string.h>

#include "physics/field_grid.h"
#include "io/pyformat.h"
#include "io/resources.h"

#define MAX_FIELD_BYTES (256u << 20)

void field_grid_free(FieldGrid *g) {
    free(g->x);
    free(g->r);
    bicubic_spline_free(&g->spline);
    memset(g, 0, sizeof *g);
}

static int compare_doubles(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

/* sorted unique values of v (n of them) into out; returns their count */
static int unique(const double *v, int n, double *out) {
    memcpy(out, v, sizeof(double) * (size_t)n);
    qsort(out, (size_t)n, sizeof(double), compare_doubles);
    int m = 0;
    for (int i = 0; i < n; i++)
        if (m == 0 || out[i] != out[m - 1]) out[m++] = out[i];
    return m;
}

static int index_of(const double *sorted, int n, double v) {
    int lo = 0, hi = n - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        if (sorted[mid] < v) lo = mid + 1;
        else if (sorted[mid] > v) hi = mid - 1;
        else return mid;
    }
    return -1;
}

/* a copy of the line for the message (Python's repr of the comment-stripped line) */
static void quote_line(const char *start, size_t len, char *out, size_t size) {
    char buf[512];
    size_t n = len < sizeof buf - 1 ? len : sizeof buf - 1;
    memcpy(buf, start, n);
    buf[n] = '\0';
    py_repr_string(buf, out, size);
}

/* the data rows (x r phi E_x E_r) of the text; NULL with the message */
static double *read_rows(char *text, const char *source, int *n_rows, char *why, size_t why_size) {
    size_t cap = 1024;
    int n = 0;
    double *rows = malloc(sizeof(double) * 5 * cap);
    if (!rows) {
        text_set(why, why_size, "%s: out of memory", source);
        return NULL;
    }
    int number = 0;
    for (char *line = text; line && *line;) {
        char *end = line + strcspn(line, "\n");
        char saved = *end;
        *end = '\0';
        number++;
        char *hash = strchr(line, '#');
        if (hash) *hash = '\0';
        for (char *c = line; *c; c++)
            if (*c == ',' || *c == '\t' || *c == '\r') *c = ' ';
        char *p = line;
        while (*p == ' ') p++;
        size_t len = strlen(p);
        while (len > 0 && p[len - 1] == ' ') len--;
        if (len > 0) {
            double v[5];
            int count = 0, bad = 0;
            char *q = p, *stop = p + len;
            while (q < stop) {
                while (q < stop && *q == ' ') q++;
                if (q >= stop) break;
                char *tok = q;
                while (q < stop && *q != ' ') q++;
                char saved_tok = *q;
                *q = '\0';
                char *e;
                double x = parse_double(tok, &e);
                if (e == tok || *e != '\0') bad = 1;
                if (count < 5) v[count] = x;
                count++;
                *q = saved_tok;
            }
            char quoted[600];
            if (count != 5) {
                text_set(why, why_size, "%s, line %d: expected 5 columns (x r phi E_x E_r), found %d", source, number,
                         count);
                free(rows);
                return NULL;
            }
            if (bad) {
                quote_line(p, len, quoted, sizeof quoted);
                text_set(why, why_size, "%s, line %d: not a number in %s", source, number, quoted);
                free(rows);
                return NULL;
            }
            for (int k = 0; k < 5; k++)
                if (!isfinite(v[k])) {
                    quote_line(p, len, quoted, sizeof quoted);
                    text_set(why, why_size, "%s, line %d: non-finite value in %s", source, number, quoted);
                    free(rows);
                    return NULL;
                }
            if ((size_t)n == cap) {
                cap *= 2;
                double *grown = realloc(rows, sizeof(double) * 5 * cap);
                if (!grown) {
                    free(rows);
                    text_set(why, why_size, "%s: out of memory", source);
                    return NULL;
                }
                rows = grown;
            }
            memcpy(rows + 5 * (size_t)n, v, sizeof v);
            n++;
        }
        *end = saved;
        line = saved ? end + 1 : end;
    }
    if (n == 0) {
        text_set(why, why_size, "%s: no data lines", source);
        free(rows);
        return NULL;
    }
    *n_rows = n;
    return rows;
}

static int parse(char *text, const char *source, double decay, FieldGrid *g, char *why, size_t why_size) {
    int n;
    double *rows = read_rows(text, source, &n, why, why_size);
    if (!rows) return -1;
    double *col = malloc(sizeof(double) * (size_t)n), *xs = malloc(sizeof(double) * (size_t)n),
           *rs = malloc(sizeof(double) * (size_t)n);
    double *phi = NULL, *phi_m = NULL, *r_m = NULL;
    int rc = -1;
    char v[64];
    if (!col || !xs || !rs) {
        text_set(why, why_size, "%s: out of memory", source);
        goto done;
    }
    double rmin = INFINITY;
    for (int i = 0; i < n; i++) rmin = fmin(rmin, rows[5 * i + 1]);
    if (rmin < 0) {
        py_repr_double(rmin, v, sizeof v);
        text_set(why, why_size, "%s: r must be >= 0 (found %s)", source, v);
        goto done;
    }
    for (int i = 0; i < n; i++) col[i] = rows[5 * i];
    int nx = unique(col, n, xs);
    for (int i = 0; i < n; i++) col[i] = rows[5 * i + 1];
    int nr = unique(col, n, rs);
    if ((long)n != (long)nx * nr) {
        text_set(why, why_size, "%s: %d nodes do not form a complete grid of %d x values and %d r values (or a node "
                 "is repeated)", source, n, nx, nr);
        goto done;
    }
    phi = malloc(sizeof(double) * (size_t)nx * nr);
    char *seen = calloc((size_t)nx * nr, 1);
    if (!phi || !seen) {
        free(seen);
        text_set(why, why_size, "%s: out of memory", source);
        goto done;
    }
    for (int i = 0; i < n; i++) {
        int ix = index_of(xs, nx, rows[5 * i]), ir = index_of(rs, nr, rows[5 * i + 1]);
        phi[(size_t)ix * nr + ir] = rows[5 * i + 2];
        seen[(size_t)ix * nr + ir] = 1;
    }
    for (long k = 0; k < (long)nx * nr; k++)
        if (!seen[k]) {
            free(seen);
            text_set(why, why_size, "%s: a grid node is repeated and another is missing", source);
            goto done;
        }
    free(seen);
    if (nx < 4 || nr < 3) {
        text_set(why, why_size, "%s: a bicubic grid needs at least 4 x and 3 r values (has %d x %d)", source, nx, nr);
        goto done;
    }
    if (!(rs[0] == 0.0)) {
        py_repr_double(rs[0], v, sizeof v);
        text_set(why, why_size, "%s: the axis r = 0 must be on the grid (smallest r is %s)", source, v);
        goto done;
    }
    if (!(decay > 0 && isfinite(decay))) {
        py_repr_double(decay, v, sizeof v);
        text_set(why, why_size, "decay_length = %s m is invalid: valid range is (0, inf)", v);
        goto done;
    }
    /* mirrored to r < 0: phi is even in r (axisymmetry), so the spline has phi_r = 0 on the axis */
    int nm = 2 * nr - 1;
    r_m = malloc(sizeof(double) * (size_t)nm);
    phi_m = malloc(sizeof(double) * (size_t)nx * nm);
    if (!r_m || !phi_m) {
        text_set(why, why_size, "%s: out of memory", source);
        goto done;
    }
    for (int j = 0; j < nr - 1; j++) r_m[j] = -rs[nr - 1 - j];
    for (int j = 0; j < nr; j++) r_m[nr - 1 + j] = rs[j];
    for (int i = 0; i < nx; i++) {
        for (int j = 0; j < nr - 1; j++) phi_m[(size_t)i * nm + j] = phi[(size_t)i * nr + (nr - 1 - j)];
        for (int j = 0; j < nr; j++) phi_m[(size_t)i * nm + nr - 1 + j] = phi[(size_t)i * nr + j];
    }
    memset(g, 0, sizeof *g);
    if (bicubic_spline_build(&g->spline, xs, nx, r_m, nm, phi_m) != 0) {
        text_set(why, why_size, "%s: out of memory", source);
        goto done;
    }
    g->nx = nx;
    g->nr = nr;
    g->x = malloc(sizeof(double) * (size_t)nx);
    g->r = malloc(sizeof(double) * (size_t)nr);
    if (!g->x || !g->r) {
        field_grid_free(g);
        text_set(why, why_size, "%s: out of memory", source);
        goto done;
    }
    memcpy(g->x, xs, sizeof(double) * (size_t)nx);
    memcpy(g->r, rs, sizeof(double) * (size_t)nr);
    g->decay_length = decay;
    rc = 0;
done:
    free(rows);
    free(col);
    free(xs);
    free(rs);
    free(phi);
    free(phi_m);
    free(r_m);
    return rc;
}

int field_grid_load(const char *resource_dir, const char *name, double decay_length, FieldGrid *g, char *why,
                    size_t why_size) {
    char path[4096], reason[512];
    resolve_data_file(resource_dir, "fields", name, ".txt", path, sizeof path);
    size_t length;
    char *text = read_text_file(path, MAX_FIELD_BYTES, &length, reason, sizeof reason);
    if (!text) {
        char names[1024];
        library_names(resource_dir, "fields", ".txt", "", names, sizeof names);
        text_set(why, why_size, "%s: cannot read the field file (%s); the shipped fields are %s", path, reason, names);
        return -1;
    }
    int rc = parse(text, path, decay_length, g, why, why_size);
    free(text);
    return rc;
}

void field_grid_evaluate(const FieldGrid *g, const double p[3], double *phi, double E[3], double G[3][3]) {
    double px = p[0], py = p[1], pz = p[2];
    double rho = sqrt(py * py + pz * pz);
    double xc = fmin(fmax(px, g->x[0]), g->x[g->nx - 1]);
    double rc = fmin(rho, g->r[g->nr - 1]);
    double ox = px - xc, orr = rho - rc;
    double outside = sqrt(ox * ox + orr * orr);
    double f[6];
    bicubic_spline_evaluate(&g->spline, xc, rc, f);
    double fx = f[1], fr = f[2], fxx = f[3], fxr = f[4], frr = f[5], u[2], f_over_rho;
    if (rho > 0.0) {
        u[0] = py / rho;
        u[1] = pz / rho;
        f_over_rho = rc > 1e-9 * fmax(g->r[g->nr - 1], 1.0) ? fr / rc : frr;   /* the query's own radial direction */
    } else {
        u[0] = 1.0;
        u[1] = 0.0;
        f_over_rho = frr;
    }
    double H[3][3];
    H[0][0] = fxx;
    H[0][1] = H[1][0] = fxr * u[0];
    H[0][2] = H[2][0] = fxr * u[1];
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++) {
            double uu = u[a] * u[b];
            H[1 + a][1 + b] = frr * uu + f_over_rho * ((a == b ? 1.0 : 0.0) - uu);
        }
    double scale = outside > 0.0 ? exp(-outside / g->decay_length) : 1.0;
    *phi = f[0] * scale;
    E[0] = -fx * scale;
    E[1] = -(fr * u[0]) * scale;
    E[2] = -(fr * u[1]) * scale;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) G[a][b] = -H[a][b] * scale;
}

void field_grid_field(const FieldGrid *g, const double p[3], double E[3]) {
    double px = p[0], py = p[1], pz = p[2];
    double rho = sqrt(py * py + pz * pz);
    double xc = fmin(fmax(px, g->x[0]), g->x[g->nx - 1]), rc = fmin(rho, g->r[g->nr - 1]);
    double f[6];
    bicubic_spline_evaluate(&g->spline, xc, rc, f);
    double u0 = rho > 0.0 ? py / rho : 1.0, u1 = rho > 0.0 ? pz / rho : 0.0;
    double ox = px - xc, orr = rho - rc;
    double outside = sqrt(ox * ox + orr * orr);
    double scale = outside > 0.0 ? exp(-outside / g->decay_length) : 1.0;
    E[0] = -scale * f[1];
    E[1] = -scale * (f[2] * u0);
    E[2] = -scale * (f[2] * u1);
}
