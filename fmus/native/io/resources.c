/* resources.c: resource URI, library lookup and bounded file reading (see resources.h).
 *
 * C99 has no directory listing: the build writes resources/<kind>/index.txt, one library name per
 * line, which library_names reads for the messages that list the choices.
 */
#include "base/visibility.h"     /* first: see there */

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/pyformat.h"
#include "io/resources.h"

static int hex_value(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

/* does text start with prefix, ASCII letters compared without case (URI schemes and host names are
 * case-insensitive, RFC 3986 §3.1 and §3.2.2; strncasecmp is POSIX, not C99) */
static int starts_with_nocase(const char *text, const char *prefix) {
    for (; *prefix; text++, prefix++) {
        char a = *text, b = *prefix;
        if (a >= 'A' && a <= 'Z') a = (char)(a - 'A' + 'a');
        if (a != b) return 0;
    }
    return 1;
}

char *resource_path_from_uri(const char *uri) {
    if (!uri || !starts_with_nocase(uri, "file:")) return NULL;
    const char *p = uri + 5;
    if (strncmp(p, "//", 2) == 0) {          /* file://host/path: only an empty host or localhost */
        p += 2;
        if (starts_with_nocase(p, "localhost")) p += 9;
        if (*p != '/') return NULL;
    }
    size_t n = strlen(p);
    char *out = malloc(n + 1);
    if (!out) return NULL;
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        int hi, lo;
        if (p[i] == '%' && i + 2 < n + 1 && (hi = hex_value(p[i + 1])) >= 0 && (lo = hex_value(p[i + 2])) >= 0) {
            out[k++] = (char)(hi * 16 + lo);
            i += 2;
        } else {
            out[k++] = p[i];
        }
    }
    while (k > 1 && out[k - 1] == '/') k--;  /* no trailing slash */
    out[k] = '\0';
#ifdef _WIN32
    /* file:///C:/x -> C:/x */
    if (k > 2 && out[0] == '/' && out[2] == ':') memmove(out, out + 1, k);
#endif
    return out;
}

static int is_plain_name(const char *name) {
    if (!name[0]) return 0;
    for (const char *c = name; *c; c++)
        if (*c == '/' || *c == '\\') return 0;
    return strcmp(name, ".") && strcmp(name, "..");
}

int resolve_data_file(const char *resource_dir, const char *kind, const char *name, const char *suffix,
                      char *path, size_t size) {
    if (resource_dir && is_plain_name(name)) {
        text_set(path, size, "%s/%s/%s%s", resource_dir, kind, name, suffix);
        FILE *f = fopen(path, "rb");
        if (f) {
            fclose(f);
            return 1;
        }
    }
    text_set(path, size, "%s", name);
    return 0;
}

void library_names(const char *resource_dir, const char *kind, const char *suffix, const char *extra,
                   char *buf, size_t size) {
    (void)suffix;
    char path[4096], why[256];
    size_t len;
    buf[0] = '\0';
    char *text = NULL;
    if (resource_dir) {
        text_set(path, sizeof path, "%s/%s/index.txt", resource_dir, kind);
        text = read_text_file(path, 1 << 20, &len, why, sizeof why);
    }
    /* index.txt is sorted; an extra name (solar_wind) is merged in order. (No strtok: it keeps
     * static state, and instances may run in several threads of one host.) */
    int first = 1, extra_done = !(extra && extra[0]);
    for (char *line = text; line && *line;) {
        char *next = line + strcspn(line, "\r\n");
        char saved = *next;
        *next = '\0';
        if (line[0]) {
            if (!extra_done && strcmp(extra, line) < 0) {
                text_append(buf, size, "%s%s", first ? "" : ", ", extra);
                first = 0;
                extra_done = 1;
            }
            text_append(buf, size, "%s%s", first ? "" : ", ", line);
            first = 0;
        }
        line = saved ? next + 1 : next;
    }
    if (!extra_done) text_append(buf, size, "%s%s", first ? "" : ", ", extra);
    free(text);
}

char *read_text_file(const char *path, size_t max_bytes, size_t *length, char *why, size_t why_size) {
    FILE *f = fopen(path, "rb");
    if (!f) {
        text_set(why, why_size, "cannot be opened (%s)", strerror(errno));
        return NULL;
    }
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap + 1);
    if (!buf) {
        fclose(f);
        text_set(why, why_size, "out of memory");
        return NULL;
    }
    for (;;) {
        if (n == cap) {
            /* exactly max_bytes is allowed: refused only if a byte follows */
            if (cap >= max_bytes && fgetc(f) == EOF) break;
            if (cap >= max_bytes) {
                free(buf);
                fclose(f);
                text_set(why, why_size, "is larger than %zu bytes, the most this FMU reads", max_bytes);
                return NULL;
            }
            cap = cap * 2 > max_bytes ? max_bytes : cap * 2;
            char *grown = realloc(buf, cap + 1);
            if (!grown) {
                free(buf);
                fclose(f);
                text_set(why, why_size, "out of memory");
                return NULL;
            }
            buf = grown;
        }
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (got == 0) break;
    }
    int failed = ferror(f);
    fclose(f);
    if (failed) {
        free(buf);
        text_set(why, why_size, "could not be read");
        return NULL;
    }
    if (n > max_bytes) {
        free(buf);
        text_set(why, why_size, "is larger than %zu bytes, the most this FMU reads", max_bytes);
        return NULL;
    }
    buf[n] = '\0';
    if (length) *length = n;
    return buf;
}
