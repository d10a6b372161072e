/* visibility.h: included first, directly or through numerics/numerics.h, by every source file of the
 * native runtime and of every model.
 *
 * An FMU's binary exports its standard's functions (the 44 fmi2* or the 75 fmi3*) and nothing else, whoever
 * compiles sources/ and with
 * whatever flags (`coulombfmu build` passes -fvisibility=hidden; the by-hand recipe of fmus/native/README.md
 * and fmpy.build.build_platform_binary do not). Otherwise a host that loads two FMUs with RTLD_GLOBAL
 * binds one FMU's model_info, json_parse, ... to the other's, and ChargeController's fmi2Instantiate then
 * checks Attitude's GUID. So: the C library's headers first, then every declaration hidden; the fmi2 and
 * fmi3 functions stay exported because the standards' headers declare them visibility("default")
 * (FMI2_Export, FMI3_Export). Windows exports only what is dllexport anyway.
 *
 * Every C library header the runtime uses is included here: one included after the pragma would declare
 * libc's functions hidden, and the link would fail ("hidden symbol ... isn't defined") -- add it here.
 */
#ifndef COULOMBFMU_VISIBILITY_H
#define COULOMBFMU_VISIBILITY_H

#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if (defined(__GNUC__) || defined(__clang__)) && !defined(_WIN32)
#pragma GCC visibility push(hidden)
#endif

#endif
