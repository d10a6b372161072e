/* body_models.c: see body_models.h. */
#include "numerics/numerics.h"

#include <stdlib.h>
#include <string.h>

#include "physics/body_models.h"
#include "io/json.h"
#include "io/pyformat.h"
#include "io/resources.h"

#define MAX_BODY_BYTES (64u << 20)

void body_model_free(BodyModel *m) {
    free(m->positions);
    free(m->radii);
    memset(m, 0, sizeof *m);
}

static int json_number(const JsonValue *v, double *x) {
    if (v && (v->type == JSON_NUMBER || v->type == JSON_BOOL)) {
        *x = v->number;
        return 1;
    }
    if (v && v->type == JSON_STRING) {            /* np.array(..., dtype=float) reads numeric strings */
        char *end;
        *x = parse_double(v->string, &end);
        return end != v->string && *end == '\0';
    }
    return 0;
}

static int from_json(const JsonValue *root, const char *source, BodyModel *m, char *why, size_t why_size) {
    static const char *shape = "expected {'name': ..., 'spheres': [{'position': [x, y, z], 'radius': R}, ...]}";
    const JsonValue *spheres = json_get(root, "spheres");
    if (root->type != JSON_OBJECT || !spheres || spheres->type != JSON_ARRAY) {
        text_set(why, why_size, "body model %s: %s (KeyError('spheres') missing or malformed)", source, shape);
        return -1;
    }
    for (int i = 0; i < spheres->n; i++) {
        const JsonValue *s = &spheres->items[i];
        if (s->type != JSON_OBJECT || !json_get(s, "position") || !json_get(s, "radius")) {
            text_set(why, why_size, "body model %s: %s (KeyError('%s') missing or malformed)", source, shape,
                     s->type == JSON_OBJECT && json_get(s, "position") ? "radius" : "position");
            return -1;
        }
    }
    for (int i = 0; i < spheres->n; i++) {
        const JsonValue *p = json_get(&spheres->items[i], "position");
        if (p->type != JSON_ARRAY || p->n != 3) {
            text_set(why, why_size, "body model %s: every sphere position needs 3 coordinates", source);
            return -1;
        }
    }
    if (spheres->n > MAX_SPHERES) {
        text_set(why, why_size, "body model %s: %d spheres, more than the %d a body may have (the MSM solve grows as "
                 "the cube of the sphere count: use fewer, larger spheres)", source, spheres->n, MAX_SPHERES);
        return -1;
    }
    const JsonValue *nm = json_get(root, "name");
    char name[600];
    py_repr_string(nm && nm->type == JSON_STRING ? nm->string : source, name, sizeof name);
    int n = spheres->n;
    if (n == 0) {
        text_set(why, why_size, "body model %s: needs as many sphere radii as positions (got 0 positions, 0 radii)", name);
        return -1;
    }
    m->n = n;
    m->positions = malloc(sizeof(double) * 3 * (size_t)n);
    m->radii = malloc(sizeof(double) * (size_t)n);
    if (!m->positions || !m->radii) {
        text_set(why, why_size, "body model %s: out of memory", name);
        return -1;
    }
    for (int i = 0; i < n; i++) {
        const JsonValue *s = &spheres->items[i], *p = json_get(s, "position");
        int ok = json_number(json_get(s, "radius"), &m->radii[i]);
        for (int k = 0; k < 3; k++) ok = ok && json_number(&p->items[k], &m->positions[3 * i + k]);
        if (!ok) {
            text_set(why, why_size, "body model %s: sphere %d: its position and radius must be numbers", source, i + 1);
            return -1;
        }
    }
    for (int i = 0; i < 3 * n; i++)
        if (!isfinite(m->positions[i])) goto not_finite;
    for (int i = 0; i < n; i++)
        if (!isfinite(m->radii[i])) goto not_finite;
    int smallest = 0;
    for (int i = 1; i < n; i++)
        if (m->radii[i] < m->radii[smallest]) smallest = i;
    if (m->radii[smallest] <= 0) {
        char v[64];
        py_repr_double(m->radii[smallest], v, sizeof v);
        text_set(why, why_size, "body model %s: sphere radius = %s m is invalid: valid range is (0, inf)", name, v);
        return -1;
    }
    m->bounding_radius = 0.0;
    for (int i = 0; i < n; i++) {
        const double *p = &m->positions[3 * i];
        double b = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) + m->radii[i];
        if (b > m->bounding_radius || i == 0) m->bounding_radius = b;
    }
    return 0;
not_finite:
    text_set(why, why_size, "body model %s: sphere positions and radii must be finite", name);
    return -1;
}

int load_body_model(const char *resource_dir, const char *name, BodyModel *m, char *why, size_t why_size) {
    memset(m, 0, sizeof *m);
    char path[4096], reason[512];
    resolve_data_file(resource_dir, "bodies", name, ".json", path, sizeof path);
    size_t length;
    char *text = read_text_file(path, MAX_BODY_BYTES, &length, reason, sizeof reason);
    if (!text) {
        char names[2048], quoted[4200];
        library_names(resource_dir, "bodies", ".json", "", names, sizeof names);
        py_repr_string(name, quoted, sizeof quoted);
        text_set(why, why_size, "geometry = %s is neither a library body model (%s) nor a readable file (%s)", quoted,
                 names, reason);
        return -1;
    }
    JsonValue *root = json_parse(text, reason, sizeof reason);
    free(text);
    if (!root) {
        text_set(why, why_size, "body model file %s: invalid JSON (%s)", path, reason);
        return -1;
    }
    int rc = from_json(root, path, m, why, why_size);
    json_free(root);
    if (rc != 0) body_model_free(m);
    return rc;
}
