/* pyformat.h: numbers and strings in messages written as the Python twin writes them.
 *
 * The pythonfmu flavor's messages use repr() (`mass = -1.0 kg is invalid`, `geometry = 'x'`); the
 * native flavor's must read the same, so that a user (and a test) sees one message for one fault.
 * Output and input are locale-independent ('.' as the decimal point whatever LC_NUMERIC the host set):
 * no decimal point passes through printf or strtod (pyformat.c says how).
 */
#ifndef COULOMBFMU_PYFORMAT_H
#define COULOMBFMU_PYFORMAT_H

#include <stddef.h>

/* repr(float): the shortest digits that read back to x, fixed notation for 1e-4 <= |x| < 1e16
 * ("1.0", "0.001", "123456.5"), else exponent notation ("1e-05", "1.5e+16"); "inf", "-inf", "nan". */
void py_repr_double(double x, char *buf, size_t size);

/* repr(list of floats): "[1.0, 0.0, 0.0]" */
void py_repr_vector(const double *x, int n, char *buf, size_t size);

/* repr(str) for the usual strings: single quotes, backslash escapes for \, ', \n, \t, \r */
void py_repr_string(const char *s, char *buf, size_t size);

/* printf's "%.{precision}g" of x into buf (FMT_G_SIZE bytes), with '.' whatever the host's locale; returns
 * buf. Messages format numbers with it (or py_repr_double), never with printf's %g / %f / %e. */
#define FMT_G_SIZE 40
char *fmt_g(char *buf, double x, int precision);

/* append printf-formatted text to buf (size total), always terminated; returns the new length */
size_t text_append(char *buf, size_t size, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* a malloc'ed copy of s (strdup is POSIX, not C99); NULL if out of memory */
char *text_copy(const char *s);

/* set buf to printf-formatted text (a message: truncated to size, always terminated) */
void text_set(char *buf, size_t size, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* strtod that reads '.' as the decimal point whatever the locale (also multibyte points), and inf,
 * infinity, nan in any case; *end past the number's last character (text if none), as strtod's. Callers
 * check that the whole token was read. */
double parse_double(const char *text, char **end);

#endif
