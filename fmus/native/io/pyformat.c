/* pyformat.c: Python's repr() of floats and strings, in C (see pyformat.h). */
#include "base/visibility.h"     /* first: see there */

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/pyformat.h"

/* -- numbers without the locale ----------------------------------------------------------------------
 *
 * A host may call setlocale(LC_ALL, "") (GUI toolkits do): then printf writes, and strtod reads, the
 * locale's decimal point, which may be ',' or a multibyte character (U+066B in ps_AF). Nothing here
 * formats or parses a decimal point through the C library: printf's "%.*e" gives the digits and the
 * exponent (ASCII in every locale), and strtod is given digits and an exponent only ("15e-1" for
 * "1.5"), which it reads the same in every locale and, being correctly rounded, to the same double. */

/* d.ddd of a digit string and a decimal exponent: sign, digits (no point), exponent of the first digit */
static void decimal_digits(double x, int precision, char *digits, int *exponent) {
    char tmp[64];
    snprintf(tmp, sizeof tmp, "%.*e", precision - 1, x);
    const char *c = tmp;
    int n = 0;
    if (*c == '-') c++;
    for (; *c && *c != 'e' && *c != 'E'; c++)
        if (*c >= '0' && *c <= '9' && n < 40) digits[n++] = *c;
    digits[n] = '\0';
    *exponent = (*c == 'e' || *c == 'E') ? atoi(c + 1) : 0;
}

double parse_double(const char *text, char **end) {
    const char *c = text;
    char buf[900];
    size_t n = 0;
    int sign = 0;
    if (end) *end = (char *)text;
    while (*c == ' ' || (*c >= '\t' && *c <= '\r')) c++;     /* as strtod */
    if (*c == '+' || *c == '-') sign = *c++;
    /* inf, infinity, nan (any case), as float() reads them */
    static const char *const words[] = {"infinity", "inf", "nan"};
    for (int w = 0; w < 3; w++) {
        size_t k = 0;
        while (words[w][k] && (c[k] | 0x20) == words[w][k]) k++;
        if (!words[w][k]) {
            if (end) *end = (char *)c + k;
            double v = w < 2 ? HUGE_VAL : NAN;
            return sign == '-' ? -v : v;
        }
    }
    if (sign) buf[n++] = (char)sign;
    long shift = 0;          /* the exponent correction for the digits after the point */
    int digits = 0, kept = 0, sticky = 0;
    for (int part = 0; part < 2; part++) {
        for (; *c >= '0' && *c <= '9'; c++, digits++) {
            if (kept == 0 && *c == '0') { if (part) shift--; continue; }   /* leading zeros */
            if (kept < 800) { buf[n++] = *c; kept++; if (part) shift--; }
            else { sticky |= *c != '0'; if (!part) shift++; }            /* beyond double's reach */
        }
        if (part == 0) {
            if (*c != '.') break;
            c++;
        }
    }
    if (!digits) return 0.0;
    if (sticky) buf[n++] = '1';              /* a nonzero digit far below the last kept one: rounds right */
    if (kept == 0) buf[n++] = '0';
    if (*c == 'e' || *c == 'E') {
        const char *e = c + 1;
        int esign = 1;
        if (*e == '+' || *e == '-') esign = *e++ == '-' ? -1 : 1;
        if (*e >= '0' && *e <= '9') {
            long x = 0;
            for (; *e >= '0' && *e <= '9'; e++) if (x < 100000) x = 10 * x + (*e - '0');
            shift += esign * x;
            c = e;
        }
    }
    if (sticky) shift--;
    if (shift > 100000) shift = 100000;
    if (shift < -100000) shift = -100000;
    snprintf(buf + n, sizeof buf - n, "e%ld", shift);
    if (end) *end = (char *)c;
    return strtod(buf, NULL);
}

/* nd significant digits, the first at 10^exp10, as text into buf: d.ddde+XX (exponent_form; at least two
 * exponent digits, as printf and Python), or fixed; a whole number keeps ".0" when point_zero (Python's
 * repr), not otherwise (printf's %g). What fmt_g and py_repr_double share. */
static void place_digits(const char *digits, int nd, int exp10, int negative, int exponent_form, int point_zero,
                         char *buf, size_t size) {
    char out[96];
    int k = 0;
    if (negative) out[k++] = '-';
    if (exponent_form) {
        int e = exp10 < 0 ? -exp10 : exp10;
        out[k++] = digits[0];
        if (nd > 1) {
            out[k++] = '.';
            for (int i = 1; i < nd; i++) out[k++] = digits[i];
        }
        out[k++] = 'e';
        out[k++] = exp10 < 0 ? '-' : '+';
        if (e >= 100) out[k++] = (char)('0' + e / 100);
        out[k++] = (char)('0' + e / 10 % 10);
        out[k++] = (char)('0' + e % 10);
    } else if (exp10 < 0) {
        out[k++] = '0';
        out[k++] = '.';
        for (int i = 0; i < -exp10 - 1; i++) out[k++] = '0';
        for (int i = 0; i < nd; i++) out[k++] = digits[i];
    } else {
        for (int i = 0; i <= exp10; i++) out[k++] = i < nd ? digits[i] : '0';
        if (nd > exp10 + 1) {
            out[k++] = '.';
            for (int i = exp10 + 1; i < nd; i++) out[k++] = digits[i];
        } else if (point_zero) {
            out[k++] = '.';
            out[k++] = '0';
        }
    }
    if (size == 0) return;
    size_t n = (size_t)k < size ? (size_t)k : size - 1;
    memcpy(buf, out, n);
    buf[n] = '\0';
}

char *fmt_g(char *buf, double x, int precision) {
    /* printf's %.{precision}g: exponent notation below 1e-4 or at 10^precision and above, trailing
     * zeros dropped; "inf", "-inf", "nan" */
    if (precision < 1) precision = 1;
    if (precision > 17) precision = 17;
    if (isnan(x)) { snprintf(buf, FMT_G_SIZE, "nan"); return buf; }
    if (isinf(x)) { snprintf(buf, FMT_G_SIZE, x < 0 ? "-inf" : "inf"); return buf; }
    char digits[48];
    int exp10;
    decimal_digits(x, precision, digits, &exp10);
    int nd = (int)strlen(digits);
    while (nd > 1 && digits[nd - 1] == '0') nd--;
    if (x == 0.0) exp10 = 0;
    place_digits(digits, nd, exp10, signbit(x) != 0, exp10 < -4 || exp10 >= precision, 0, buf, FMT_G_SIZE);
    return buf;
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
}

size_t text_append(char *buf, size_t size, const char *fmt, ...) {
    size_t len = strlen(buf);
    if (len + 1 >= size) return len;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf + len, size - len, fmt, ap);
    va_end(ap);
    return strlen(buf);
}

/* the shortest digits that read back exactly, and the decimal exponent of the first */
static void shortest_digits(double x, char *digits, int *exponent) {
    for (int p = 1; p <= 17; p++) {
        decimal_digits(x, p, digits, exponent);
        char back[64];
        snprintf(back, sizeof back, "%s%se%d", x < 0 ? "-" : "", digits, *exponent - (int)strlen(digits) + 1);
        if (parse_double(back, NULL) == x) break;
    }
    int n = (int)strlen(digits);
    while (n > 1 && digits[n - 1] == '0') n--;    /* %.{p}e may pad: keep the significant digits */
    digits[n] = '\0';
}

void py_repr_double(double x, char *buf, size_t size) {
    if (isnan(x)) { snprintf(buf, size, "nan"); return; }
    if (isinf(x)) { snprintf(buf, size, x < 0 ? "-inf" : "inf"); return; }
    if (x == 0.0) { snprintf(buf, size, signbit(x) ? "-0.0" : "0.0"); return; }
    char digits[40];
    int exp10;
    shortest_digits(x, digits, &exp10);
    /* Python's 'r' format: fixed for -4 <= exp < 16, a whole number with ".0" */
    place_digits(digits, (int)strlen(digits), exp10, x < 0, !(exp10 >= -4 && exp10 < 16), 1, buf, size);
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
