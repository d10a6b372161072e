/* host_util.h: what the C test hosts (fmi2_host.c, fmi3_host.c) share: loading the FMU's library and its
 * functions, and Real values as their IEEE-754 bits (so that no C library's decimal conversion enters a
 * comparison between platforms). */
#ifndef HOST_UTIL_H
#define HOST_UTIL_H

#if defined(_WIN32)
#include <windows.h>
#else
#include <dlfcn.h>
#endif
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* -- the shared library ---------------------------------------------------------------------------------- */

#if defined(_WIN32)
static inline void *open_library(const char *path) { return (void *)LoadLibraryA(path); }
static inline void *library_symbol(void *lib, const char *name)
{
    FARPROC f = GetProcAddress((HMODULE)lib, name);
    void *p;
    memcpy(&p, &f, sizeof p);
    return p;
}
static inline const char *library_error(void) { return "LoadLibrary failed"; }
#else
static inline void *open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static inline void *library_symbol(void *lib, const char *name) { return dlsym(lib, name); }
static inline const char *library_error(void) { return dlerror(); }
#endif

static inline void *symbol(void *lib, const char *name)
{
    void *f = library_symbol(lib, name);
    if (!f) { printf("missing %s\n", name); exit(3); }
    return f;
}

/* -- values -------------------------------------------------------------------------------------------- */

static inline void print_real(const char *tag, unsigned vr, double value)
{
    unsigned char bytes[8];
    char hex[17];
    unsigned long long bits = 0;
    memcpy(bytes, &value, 8);
    for (int i = 7; i >= 0; i--) bits = (bits << 8) | bytes[i];     /* little-endian targets only */
    for (int i = 15; i >= 0; i--, bits >>= 4) hex[i] = "0123456789abcdef"[bits & 15];
    hex[16] = '\0';
    printf("%s %u %.17g %s\n", tag, vr, value, hex);
}

/* "x3ff0000000000000" (IEEE-754 bits), "nan", or a decimal */
static inline int parse_real(const char *text, double *value)
{
    if (text[0] == 'x' && strlen(text) == 17) {
        unsigned long long bits = 0;
        for (int i = 1; i <= 16; i++) {
            char c = text[i];
            int d = c >= '0' && c <= '9' ? c - '0' : (c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1);
            if (d < 0) return 0;
            bits = (bits << 4) | (unsigned)d;
        }
        unsigned char bytes[8];
        for (int i = 0; i < 8; i++, bits >>= 8) bytes[i] = (unsigned char)(bits & 255);
        memcpy(value, bytes, 8);
        return 1;
    }
    if (strcmp(text, "nan") == 0) { *value = NAN; return 1; }
    char *end;
    *value = strtod(text, &end);
    return end != text && *end == '\0';
}

#endif
