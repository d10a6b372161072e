/*
 * A minimal FMI 3.0 Co-Simulation host in C, the FMI 3.0 twin of fmi2_host.c: tests/test_platforms.py
 * cross-compiles it for Windows and aarch64 Linux and runs it under wine and qemu on the FMI 3.0 FMUs' binaries
 * of those platforms (where no FMI 3.0 tool runs). It follows the FMI 3.0 calling sequence: after fmi3Error
 * it only frees the instance, after fmi3Fatal it makes no call at all.
 *
 * usage: fmi3_host [--state K] [--late SET] LIBRARY RESOURCE_PATH TOKEN STEPS STEP_SIZE SET GET
 *   SET  comma-separated vr=value[/value...] (Float64, an array's every element, row-major), Ivr=value (Int32)
 *        or Bvr=0|1 (Boolean) set in initialization mode ("-" for none); a Float64 value may be written as
 *        x<16 hex digits>, its IEEE-754 bits, or nan
 *   GET  comma-separated vr:n, a Float64 variable of n elements, printed after the last step
 *   --state K   FMU state round trip after step K, as fmi2_host.c's ("again" lines)
 *   --late SET  values set before the last step (a non-finite input: fmi3Discard)
 * prints "status <function> <code>" for every call, "log <status> <instance>: <message>", "real <vr+i> <value>
 * <bits>" for element i of variable vr (the native FMUs' element value references: FMI 2.0's), and "done".
 */
#if defined(_WIN32)
#define __USE_MINGW_ANSI_STDIO 1   /* C99 printf for the %.17g of the output lines */
#endif
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host_util.h"

typedef void (*Logger)(void *env, int status, const char *category, const char *message);
typedef void *(*InstantiateCS)(const char *, const char *, const char *, bool, bool, bool, bool, const uint32_t *,
                               size_t, void *, Logger, void *);
typedef int (*EnterInit)(void *, bool, double, double, bool, double);
typedef int (*Call)(void *);
typedef void (*Free)(void *);
typedef int (*GetF64)(void *, const uint32_t *, size_t, double *, size_t);
typedef int (*SetF64)(void *, const uint32_t *, size_t, const double *, size_t);
typedef int (*SetI32)(void *, const uint32_t *, size_t, const int32_t *, size_t);
typedef int (*SetBool)(void *, const uint32_t *, size_t, const bool *, size_t);
typedef int (*DoStep)(void *, double, double, bool, bool *, bool *, bool *, double *);
typedef int (*GetState)(void *, void **);
typedef int (*SetState)(void *, void *);
typedef int (*StateSize)(void *, void *, size_t *);
typedef int (*Serialize)(void *, void *, unsigned char *, size_t);
typedef int (*Deserialize)(void *, const unsigned char *, size_t, void **);

static struct {
    InstantiateCS instantiate;
    EnterInit enter;
    Call leave, terminate;
    Free free_instance;
    GetF64 get_f64;
    SetF64 set_f64;
    SetI32 set_i32;
    SetBool set_bool;
    DoStep do_step;
    GetState get_state;
    SetState set_state;
    GetState free_state;
    StateSize state_size;
    Serialize serialize;
    Deserialize deserialize;
} api;

/* a function pointer from the library's void * (POSIX dlsym's convention; memcpy keeps ISO C quiet) */
#define LOAD(field, name) do { void *p_ = symbol(lib, name); memcpy(&api.field, &p_, sizeof p_); } while (0)

static void load(void *lib)
{
    LOAD(instantiate, "fmi3InstantiateCoSimulation");
    LOAD(enter, "fmi3EnterInitializationMode");
    LOAD(leave, "fmi3ExitInitializationMode");
    LOAD(terminate, "fmi3Terminate");
    LOAD(free_instance, "fmi3FreeInstance");
    LOAD(get_f64, "fmi3GetFloat64");
    LOAD(set_f64, "fmi3SetFloat64");
    LOAD(set_i32, "fmi3SetInt32");
    LOAD(set_bool, "fmi3SetBoolean");
    LOAD(do_step, "fmi3DoStep");
    LOAD(get_state, "fmi3GetFMUState");
    LOAD(set_state, "fmi3SetFMUState");
    LOAD(free_state, "fmi3FreeFMUState");
    LOAD(state_size, "fmi3SerializedFMUStateSize");
    LOAD(serialize, "fmi3SerializeFMUState");
    LOAD(deserialize, "fmi3DeserializeFMUState");
}

/* FMI 3.0's logger takes the message as it is */
static void logger(void *env, int status, const char *category, const char *message)
{
    (void)env; (void)category;
    printf("log %d native: %s\n", status, message);
}

#define MAX_VALUES 4096

/* a call's status: printed; on fmi3Error the instance is freed, on fmi3Fatal abandoned */
#define CHECK(call, expr) do { \
        int s_ = (expr); \
        printf("status %s %d\n", call, s_); \
        if (s_ == 3) { api.free_instance(c); printf("freed\n"); free(buffer); return 1; } \
        if (s_ > 3) { free(buffer); return 1; } \
    } while (0)

/* set the items of a SET argument; returns the first status that is not fmi3OK, 0 if all were */
static int set_values(void *c, const char *arg)
{
    static char items[65536];
    static double values[MAX_VALUES];
    if (strcmp(arg, "-") == 0) return 0;
    snprintf(items, sizeof items, "%s", arg);
    for (char *item = strtok(items, ","); item; item = strtok(NULL, ",")) {
        uint32_t vr; int integer, s;
        char *eq = strchr(item, '=');
        if (!eq) { printf("bad SET item %s\n", item); exit(2); }
        *eq = '\0';
        if (item[0] == 'I' && sscanf(item + 1, "%u", &vr) == 1 && sscanf(eq + 1, "%d", &integer) == 1) {
            int32_t v = integer;
            s = api.set_i32(c, &vr, 1, &v, 1);
            printf("status fmi3SetInt32 %d\n", s);
        } else if (item[0] == 'B' && sscanf(item + 1, "%u", &vr) == 1 && sscanf(eq + 1, "%d", &integer) == 1) {
            bool v = integer != 0;
            s = api.set_bool(c, &vr, 1, &v, 1);
            printf("status fmi3SetBoolean %d\n", s);
        } else if (sscanf(item, "%u", &vr) == 1) {
            size_t n = 0;
            for (char *text = eq + 1; text && n < MAX_VALUES; n++) {
                char *slash = strchr(text, '/');
                if (slash) *slash = '\0';
                if (!parse_real(text, &values[n])) { printf("bad SET value %s\n", text); exit(2); }
                text = slash ? slash + 1 : NULL;
            }
            s = api.set_f64(c, &vr, 1, values, n);
            printf("status fmi3SetFloat64 %d\n", s);
        } else { printf("bad SET item %s=%s\n", item, eq + 1); exit(2); }
        if (s != 0) return s;
    }
    return 0;
}

static int print_outputs(void *c, const char *get_arg, const char *tag)
{
    static char items[65536];
    static double values[MAX_VALUES];
    if (strcmp(get_arg, "-") == 0) return 0;
    snprintf(items, sizeof items, "%s", get_arg);
    for (char *item = strtok(items, ","); item; item = strtok(NULL, ",")) {
        unsigned vr, n;
        if (sscanf(item, "%u:%u", &vr, &n) != 2 || n > MAX_VALUES) { printf("bad GET item %s\n", item); exit(2); }
        uint32_t ref = vr;
        int s = api.get_f64(c, &ref, 1, values, n);
        printf("status fmi3GetFloat64 %d\n", s);
        if (s > 1) return s;
        for (unsigned i = 0; i < n; i++) print_real(tag, vr + i, values[i]);
    }
    return 0;
}

static int step(void *c, double t, double h)
{
    bool event = false, terminate = false, early = false;
    double last = 0.0;
    return api.do_step(c, t, h, true, &event, &terminate, &early, &last);
}

static int run(const char *resources, const char *token, int steps, double h, const char *set_arg,
               const char *get_arg, int state_at, const char *late_arg)
{
    unsigned char *buffer = NULL;
    size_t size = 0;
    void *c = api.instantiate("native", token, resources, false, true, false, false, NULL, 0, NULL, logger, NULL);
    if (!c) { printf("status fmi3InstantiateCoSimulation 4\n"); return 1; }
    CHECK("fmi3EnterInitializationMode", api.enter(c, false, 0.0, 0.0, false, 0.0));
    CHECK("start values", set_values(c, set_arg));
    CHECK("fmi3ExitInitializationMode", api.leave(c));
    for (int k = 0; k < steps; ++k) {
        if (k == steps - 1 && late_arg) CHECK("late inputs", set_values(c, late_arg));
        CHECK("fmi3DoStep", step(c, k * h, h));
        if (k + 1 == state_at) {
            void *state = NULL;
            CHECK("fmi3GetFMUState", api.get_state(c, &state));
            CHECK("fmi3SerializedFMUStateSize", api.state_size(c, state, &size));
            buffer = malloc(size);
            if (!buffer) { printf("out of memory\n"); exit(3); }
            CHECK("fmi3SerializeFMUState", api.serialize(c, state, buffer, size));
            CHECK("fmi3FreeFMUState", api.free_state(c, &state));
            printf("state %lu bytes\n", (unsigned long)size);
        }
    }
    CHECK("outputs", print_outputs(c, get_arg, "real"));
    if (buffer) {
        void *state = NULL;
        CHECK("fmi3DeserializeFMUState", api.deserialize(c, buffer, size, &state));
        CHECK("fmi3SetFMUState", api.set_state(c, state));
        CHECK("fmi3FreeFMUState", api.free_state(c, &state));
        for (int k = state_at; k < steps; ++k) CHECK("fmi3DoStep", step(c, k * h, h));
        CHECK("outputs (again)", print_outputs(c, get_arg, "again"));
    }
    CHECK("fmi3Terminate", api.terminate(c));
    api.free_instance(c);
    free(buffer);
    return 0;
}

int main(int argc, char **argv)
{
    int state_at = 0;
    const char *late = NULL;
    while (argc > 2 && strncmp(argv[1], "--", 2) == 0) {
        if (strcmp(argv[1], "--state") == 0) state_at = atoi(argv[2]);
        else if (strcmp(argv[1], "--late") == 0) late = argv[2];
        else break;
        argv += 2;
        argc -= 2;
    }
    if (argc != 8) {
        fprintf(stderr, "usage: %s [--state K] [--late SET] LIBRARY RESOURCE_PATH TOKEN STEPS STEP_SIZE SET GET\n",
                argv[0]);
        return 2;
    }
    void *lib = open_library(argv[1]);
    if (!lib) { printf("dlopen %s\n", library_error()); return 3; }
    load(lib);
    int steps = atoi(argv[4]);
    double h;
    if (!parse_real(argv[5], &h)) { fprintf(stderr, "bad STEP_SIZE %s\n", argv[5]); return 2; }
    run(argv[2], argv[3], steps, h, argv[6], argv[7], state_at, late);
    printf("done\n");
    fflush(stdout);
    return 0;
}
