/* json.c: a recursive-descent JSON reader (see json.h). */
#include "base/visibility.h"     /* first: see there */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/json.h"
#include "io/pyformat.h"

typedef struct {
    const char *text, *p;
    char *why;
    size_t why_size;
    int failed;
    /* lines counted so far: `line` is the line of `counted` and `line_start` where that line starts. The
     * parser asks for positions moving forward, so counting on from the last one keeps reading O(size)
     * (counting from the start every time made a 2.4 MB file take 72 s) */
    const char *counted, *line_start;
    int line;
} Parser;

static void position(Parser *ps, const char *at, int *line, int *column) {
    if (at < ps->counted) {                 /* behind the last position (an error message): count again */
        ps->counted = ps->line_start = ps->text;
        ps->line = 1;
    }
    for (const char *c = ps->counted; c < at; c++)
        if (*c == '\n') { ps->line++; ps->line_start = c + 1; }
    ps->counted = at;
    *line = ps->line;
    *column = (int)(at - ps->line_start) + 1;
}

static int fail(Parser *ps, const char *what, const char *at) {
    if (ps->failed) return 0;
    int line, column;
    position(ps, at, &line, &column);
    text_set(ps->why, ps->why_size, "%s: line %d column %d (char %ld)", what, line, column, (long)(at - ps->text));
    ps->failed = 1;
    return 0;
}

static void skip_space(Parser *ps) {
    while (*ps->p == ' ' || *ps->p == '\t' || *ps->p == '\n' || *ps->p == '\r') ps->p++;
}

static int parse_value(Parser *ps, JsonValue *v, int depth);

static int line_of(Parser *ps, const char *at) {
    int line, column;
    position(ps, at, &line, &column);
    return line;
}

static void put_utf8(char *out, size_t *k, unsigned cp) {
    if (cp < 0x80) out[(*k)++] = (char)cp;
    else if (cp < 0x800) { out[(*k)++] = (char)(0xC0 | (cp >> 6)); out[(*k)++] = (char)(0x80 | (cp & 0x3F)); }
    else if (cp < 0x10000) {
        out[(*k)++] = (char)(0xE0 | (cp >> 12));
        out[(*k)++] = (char)(0x80 | ((cp >> 6) & 0x3F));
        out[(*k)++] = (char)(0x80 | (cp & 0x3F));
    } else {
        out[(*k)++] = (char)(0xF0 | (cp >> 18));
        out[(*k)++] = (char)(0x80 | ((cp >> 12) & 0x3F));
        out[(*k)++] = (char)(0x80 | ((cp >> 6) & 0x3F));
        out[(*k)++] = (char)(0x80 | (cp & 0x3F));
    }
}

static int hex4(const char *p, unsigned *out) {
    unsigned v = 0;
    for (int i = 0; i < 4; i++) {
        char c = p[i];
        int d = (c >= '0' && c <= '9') ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : (c >= 'A' && c <= 'F') ? c - 'A' + 10 : -1;
        if (d < 0) return 0;
        v = v * 16 + (unsigned)d;
    }
    *out = v;
    return 1;
}

/* a string at ps->p (the opening quote) into a malloc'ed buffer */
static char *parse_string(Parser *ps) {
    const char *start = ps->p++;
    /* the decoded string is never longer than its source (an escape decodes to fewer bytes) */
    const char *c = ps->p;
    while (*c && *c != '"') c += (*c == '\\' && c[1]) ? 2 : 1;
    char *out = malloc((size_t)(c - ps->p) + 8);
    if (!out) { fail(ps, "out of memory", start); return NULL; }
    size_t k = 0;
    for (;;) {
        char c = *ps->p;
        if (c == '\0') { free(out); fail(ps, "Unterminated string starting at", start); return NULL; }
        if (c == '"') { ps->p++; break; }
        if ((unsigned char)c < 0x20) { free(out); fail(ps, "Invalid control character at", ps->p); return NULL; }
        if (c != '\\') { out[k++] = c; ps->p++; continue; }
        char e = ps->p[1];
        const char *map = strchr("\"\"\\\\//b\bf\fn\nr\rt\t", e);
        if (e && map && ((map - "\"\"\\\\//b\bf\fn\nr\rt\t") % 2 == 0)) {
            out[k++] = map[1];
            ps->p += 2;
        } else if (e == 'u') {
            unsigned cp;
            if (!hex4(ps->p + 2, &cp)) { free(out); fail(ps, "Invalid \\uXXXX escape", ps->p); return NULL; }
            ps->p += 6;
            if (cp >= 0xD800 && cp < 0xDC00 && ps->p[0] == '\\' && ps->p[1] == 'u') {
                unsigned lo;
                if (hex4(ps->p + 2, &lo) && lo >= 0xDC00 && lo < 0xE000) {
                    cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
                    ps->p += 6;
                }
            }
            put_utf8(out, &k, cp);
        } else {
            free(out);
            fail(ps, "Invalid \\escape", ps->p);
            return NULL;
        }
    }
    out[k] = '\0';
    return out;
}

static int parse_number(Parser *ps, JsonValue *v) {
    const char *s = ps->p, *c = s;
    if (*c == '-') c++;
    if (strncmp(c, "Infinity", 8) == 0) {
        v->type = JSON_NUMBER;
        v->number = *s == '-' ? -INFINITY : INFINITY;
        ps->p = c + 8;
        return 1;
    }
    if (!(*c >= '0' && *c <= '9')) return fail(ps, "Expecting value", s);
    if (*c == '0') c++;
    else while (*c >= '0' && *c <= '9') c++;
    if (*c == '.' && c[1] >= '0' && c[1] <= '9') {   /* as json: "1." is the number 1 and a stray '.' */
        c++;
        while (*c >= '0' && *c <= '9') c++;
    }
    if (*c == 'e' || *c == 'E') {
        const char *e = c++;
        if (*c == '+' || *c == '-') c++;
        if (!(*c >= '0' && *c <= '9')) c = e;   /* as json: the number ends before the 'e' */
        else while (*c >= '0' && *c <= '9') c++;
    }
    char buf[400];
    size_t n = (size_t)(c - s);
    if (n >= sizeof buf) return fail(ps, "Number too long", s);
    memcpy(buf, s, n);
    buf[n] = '\0';
    v->type = JSON_NUMBER;
    char *end;
    v->number = parse_double(buf, &end);
    if (end != buf + n) return fail(ps, "Invalid number", s);    /* the grammar above: cannot happen */
    ps->p = c;
    return 1;
}

static int add_item(Parser *ps, JsonValue *v, int *cap, const char *at) {
    if (v->n < *cap) return 1;
    int grown = *cap ? *cap * 2 : 4;
    JsonValue *items = realloc(v->items, sizeof(JsonValue) * (size_t)grown);
    if (!items) return fail(ps, "out of memory", at);
    v->items = items;
    if (v->type == JSON_OBJECT) {
        char **keys = realloc(v->keys, sizeof(char *) * (size_t)grown);
        if (!keys) return fail(ps, "out of memory", at);
        v->keys = keys;
    }
    *cap = grown;
    return 1;
}

static int parse_container(Parser *ps, JsonValue *v, int depth, int object) {
    const char *open = ps->p++;
    int cap = 0;
    v->type = object ? JSON_OBJECT : JSON_ARRAY;
    skip_space(ps);
    if (*ps->p == (object ? '}' : ']')) { ps->p++; return 1; }
    for (;;) {
        skip_space(ps);
        if (!add_item(ps, v, &cap, ps->p)) return 0;
        JsonValue *item = &v->items[v->n];
        memset(item, 0, sizeof *item);
        if (object) {
            if (*ps->p != '"') return fail(ps, "Expecting property name enclosed in double quotes", ps->p);
            char *key = parse_string(ps);
            if (!key) return 0;
            v->keys[v->n] = key;
            skip_space(ps);
            if (*ps->p != ':') { v->n++; return fail(ps, "Expecting ':' delimiter", ps->p); }
            ps->p++;
            skip_space(ps);
        }
        v->n++;
        if (!parse_value(ps, item, depth + 1)) return 0;
        skip_space(ps);
        if (*ps->p == ',') { ps->p++; continue; }
        if (*ps->p == (object ? '}' : ']')) { ps->p++; return 1; }
        (void)open;
        return fail(ps, "Expecting ',' delimiter", ps->p);
    }
}

static int parse_value(Parser *ps, JsonValue *v, int depth) {
    skip_space(ps);
    v->line = line_of(ps, ps->p);
    if (depth > JSON_MAX_DEPTH) return fail(ps, "Nested too deeply", ps->p);
    char c = *ps->p;
    if (c == '{' || c == '[') return parse_container(ps, v, depth, c == '{');
    if (c == '"') {
        v->type = JSON_STRING;
        v->string = parse_string(ps);
        return v->string != NULL;
    }
    if (strncmp(ps->p, "true", 4) == 0) { v->type = JSON_BOOL; v->number = 1; ps->p += 4; return 1; }
    if (strncmp(ps->p, "false", 5) == 0) { v->type = JSON_BOOL; v->number = 0; ps->p += 5; return 1; }
    if (strncmp(ps->p, "null", 4) == 0) { v->type = JSON_NULL; ps->p += 4; return 1; }
    if (strncmp(ps->p, "NaN", 3) == 0) { v->type = JSON_NUMBER; v->number = NAN; ps->p += 3; return 1; }
    return parse_number(ps, v);
}

static void free_members(JsonValue *v) {
    if (!v) return;
    free(v->string);
    for (int i = 0; i < v->n; i++) {
        free_members(&v->items[i]);
        if (v->keys) free(v->keys[i]);
    }
    free(v->items);
    free(v->keys);
}

void json_free(JsonValue *v) {
    if (!v) return;
    free_members(v);
    free(v);
}

JsonValue *json_parse(const char *text, char *why, size_t why_size) {
    Parser ps = {text, text, why, why_size, 0, text, text, 1};
    JsonValue *v = calloc(1, sizeof *v);
    if (!v) { text_set(why, why_size, "out of memory"); return NULL; }
    if (parse_value(&ps, v, 0)) {
        skip_space(&ps);
        if (*ps.p == '\0') return v;
        fail(&ps, "Extra data", ps.p);
    }
    json_free(v);
    return NULL;
}

const JsonValue *json_get(const JsonValue *object, const char *key) {
    if (!object || object->type != JSON_OBJECT) return NULL;
    for (int i = object->n - 1; i >= 0; i--)
        if (object->keys[i] && strcmp(object->keys[i], key) == 0) return &object->items[i];
    return NULL;
}

const char *json_type_name(JsonType t) {
    switch (t) {
    case JSON_NULL: return "null";
    case JSON_BOOL: return "a boolean";
    case JSON_NUMBER: return "a number";
    case JSON_STRING: return "a string";
    case JSON_ARRAY: return "a list";
    default: return "an object";
    }
}
