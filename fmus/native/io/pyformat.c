/* pyformat.c: Python's repr() of floats and strings, in C (see pyformat.h). */
#include "base/visibility.h"     /* first: see there */

#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/pyformat.h"

static char locale_point(void) {
    const struct lconv *lc = localeconv();
    return (lc && lc->decimal_point && lc->decimal_point[0]) ? lc->decimal_point[0] : '.';
}

void py_fix_decimal_point(char *text) {
    char p = locale_point();
    if (p == '.') return;
    for (char *c = text; *c; c++)
        if (*c == p) *c = '.';
}

double parse_double(const char *text, char **end) {
    char p = locale_point();
    if (p == '.') return strtod(text, end);
    /* copy the number's characters with the locale's point, then parse that */
    char buf[512];
    size_t n = 0;
    while (text[n] && n < sizeof buf - 1 && strchr("0123456789+-.eEinfatyINFATY", text[n])) {
        buf[n] = text[n] == '.' ? p : text[n];
        n++;
    }
    buf[n] = '\0';
    char *e;
    double x = strtod(buf, &e);
    if (end) *end = (char *)text + (e - buf);
    return x;
}

char *text_copy(const char *s) {
    size_t n = strlen(s ? s : "");
    char *c = malloc(n + 1);
    if (c) memcpy(c, s ? s : "", n + 1);
    return c;
}

void text_set(char *buf, size_t size, const char *fmt, ...) {
    if (size == 0) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, size, fmt, ap);
    va_end(ap);
    py_fix_decimal_point(buf);
}

size_t text_append(char *buf, size_t size, const char *fmt, ...) {
    size_t len = strlen(buf);
    if (len + 1 >= size) return len;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf + len, size - len, fmt, ap);
    va_end(ap);
    py_fix_decimal_point(buf + len);
    return strlen(buf);
}

/* the shortest %.{p}e that reads back exactly: digits (no point) and decimal exponent */
static void shortest_digits(double x, char *digits, int *exponent) {
    char tmp[40];
    for (int p = 0; p < 17; p++) {
        snprintf(tmp, sizeof tmp, "%.*e", p, x);
        if (parse_double(tmp, NULL) == x || p == 16) break;
    }
    /* tmp is [-]d[.ddd]e[+-]xx in the locale's notation */
    const char *c = tmp;
    if (*c == '-') c++;
    int n = 0;
    for (; *c && *c != 'e' && *c != 'E'; c++)
        if (*c >= '0' && *c <= '9') digits[n++] = *c;
    while (n > 1 && digits[n - 1] == '0') n--;    /* %.{p}e may pad: keep the significant digits */
    digits[n] = '\0';
    *exponent = atoi(c + 1);
}

void py_repr_double(double x, char *buf, size_t size) {
    if (isnan(x)) { snprintf(buf, size, "nan"); return; }
    if (isinf(x)) { snprintf(buf, size, x < 0 ? "-inf" : "inf"); return; }
    if (x == 0.0) { snprintf(buf, size, signbit(x) ? "-0.0" : "0.0"); return; }
    char digits[40], out[64];
    int exp10, k = 0;
    shortest_digits(x, digits, &exp10);
    int nd = (int)strlen(digits);
    if (x < 0) out[k++] = '-';
    if (exp10 >= -4 && exp10 < 16) {       /* Python's 'r' format: fixed for -4 <= exp < 16 */
        if (exp10 < 0) {
            out[k++] = '0';
            out[k++] = '.';
            for (int i = 0; i < -exp10 - 1; i++) out[k++] = '0';
            for (int i = 0; i < nd; i++) out[k++] = digits[i];
        } else {
            for (int i = 0; i <= exp10; i++) out[k++] = i < nd ? digits[i] : '0';
            out[k++] = '.';
            if (nd > exp10 + 1)
                for (int i = exp10 + 1; i < nd; i++) out[k++] = digits[i];
            else
                out[k++] = '0';
        }
        out[k] = '\0';
        snprintf(buf, size, "%s", out);
        return;
    }
    out[k++] = digits[0];
    if (nd > 1) {
        out[k++] = '.';
        for (int i = 1; i < nd; i++) out[k++] = digits[i];
    }
    out[k] = '\0';
    snprintf(buf, size, "%se%c%02d", out, exp10 < 0 ? '-' : '+', exp10 < 0 ? -exp10 : exp10);
}

void py_repr_vector(const double *x, int n, char *buf, size_t size) {
    char one[40];
    if (size == 0) return;
    buf[0] = '\0';
    text_append(buf, size, "[");
    for (int i = 0; i < n; i++) {
        py_repr_double(x[i], one, sizeof one);
        text_append(buf, size, "%s%s", i ? ", " : "", one);
    }
    text_append(buf, size, "]");
}

void py_repr_string(const char *s, char *buf, size_t size) {
    size_t k = 0;
    if (size < 3) { if (size) buf[0] = '\0'; return; }
    buf[k++] = '\'';
    for (const char *c = s ? s : ""; *c && k + 4 < size; c++) {
        const char *esc = NULL;
        switch (*c) {
        case '\\': esc = "\\\\"; break;
        case '\'': esc = "\\'"; break;
        case '\n': esc = "\\n"; break;
        case '\t': esc = "\\t"; break;
        case '\r': esc = "\\r"; break;
        default: break;
        }
        if (esc) { buf[k++] = esc[0]; buf[k++] = esc[1]; }
        else buf[k++] = *c;
    }
    buf[k++] = '\'';
    buf[k] = '\0';
}
