/*
 * A minimal FMI 2.0 Co-Simulation host in C, for tests/test_native_host.py and tests/test_sanitizers.py.
 *
 * It proves that the FMUs work in a process that is not a Python program (the situation of C/C++ masters
 * such as the libcosim CLI or OMSimulator): a native FMU needs nothing but itself; a pythonfmu FMU needs
 * the libpython the test preloads. It follows the FMI 2.0 calling sequence: after fmi2Error it only frees
 * the instance (allowed in the error state), after fmi2Fatal it makes no call at all.
 *
 * usage: fmi2_host [--cycles N] LIBRARY RESOURCE_URI GUID STEPS STEP_SIZE SET GET
 *   SET  comma-separated vr=value (Real), Ivr=value (Integer) or Bvr=0|1 (Boolean) start values set in
 *        initialization mode ("-" for none)
 *   GET  comma-separated Real value references printed after the last step
 *   --cycles N  run the whole sequence (instantiate ... free) N times, printing the resident set size
 *               after N/5 and after N cycles ("rss <cycle> <kB>"), the outputs of the last cycle only
 * prints "status <function> <code>" for every call (the first cycle), "real <vr> <value>" (%.17g),
 * "libpython <yes|no>" (whether a libpython is mapped into this process) and "done".
 */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi2Component;
typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void *stepFinished;
    void *componentEnvironment;
} fmi2CallbackFunctions;

static int verbose = 1;

/* the message is a printf format with its arguments (FMI 2.0 §2.1.5) */
static void logger(void *env, const char *instance, int status, const char *category, const char *message, ...)
{
    char text[8192];
    va_list args;
    (void)env; (void)category;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    if (verbose) printf("log %d %s: %s\n", status, instance, text);
}

static void *symbol(void *lib, const char *name)
{
    void *f = dlsym(lib, name);
    if (!f) { printf("missing %s\n", name); exit(3); }
    return f;
}

static long resident_kb(void)
{
    long pages = 0, resident = 0;
    FILE *f = fopen("/proc/self/statm", "r");
    if (!f) return -1;
    if (fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = -1;
    fclose(f);
    return resident < 0 ? -1 : resident * 4;
}

static int libpython_mapped(void)
{
    char line[4096];
    int found = 0;
    FILE *f = fopen("/proc/self/maps", "r");
    if (!f) return -1;
    while (fgets(line, sizeof line, f))
        if (strstr(line, "libpython")) found = 1;
    fclose(f);
    return found;
}

static struct {
    fmi2Component (*instantiate)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *, int, int);
    int (*setup)(fmi2Component, int, double, double, int, double);
    int (*enter)(fmi2Component);
    int (*leave)(fmi2Component);
    int (*set_real)(fmi2Component, const unsigned *, size_t, const double *);
    int (*set_integer)(fmi2Component, const unsigned *, size_t, const int *);
    int (*set_boolean)(fmi2Component, const unsigned *, size_t, const int *);
    int (*get_real)(fmi2Component, const unsigned *, size_t, double *);
    int (*do_step)(fmi2Component, double, double, int);
    int (*terminate)(fmi2Component);
    void (*free_instance)(fmi2Component);
} api;

/* a call's status: printed; on fmi2Error the instance is freed, on fmi2Fatal abandoned */
#define CHECK(call, expr) do { \
        int s_ = (expr); \
        if (verbose) printf("status %s %d\n", call, s_); \
        if (s_ == 3) { api.free_instance(c); if (verbose) printf("freed\n"); return 1; } \
        if (s_ > 3) return 1; \
    } while (0)

static int run_once(const char *uri, const char *guid, int steps, double h, const char *set_arg, const char *get_arg)
{
    static fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    char items[65536];
    fmi2Component c = api.instantiate("native", 1 /* fmi2CoSimulation */, guid, uri, &callbacks, 0, verbose);
    if (!c) { printf("status fmi2Instantiate 4\n"); return 1; }
    CHECK("fmi2SetupExperiment", api.setup(c, 0, 0.0, 0.0, 0, 0.0));
    CHECK("fmi2EnterInitializationMode", api.enter(c));
    if (strcmp(set_arg, "-") != 0) {
        snprintf(items, sizeof items, "%s", set_arg);
        for (char *item = strtok(items, ","); item; item = strtok(NULL, ",")) {
            unsigned vr; double value; int integer;
            if (sscanf(item, "I%u=%d", &vr, &integer) == 2)
                CHECK("fmi2SetInteger", api.set_integer(c, &vr, 1, &integer));
            else if (sscanf(item, "B%u=%d", &vr, &integer) == 2)
                CHECK("fmi2SetBoolean", api.set_boolean(c, &vr, 1, &integer));
            else if (sscanf(item, "%u=%lf", &vr, &value) == 2)
                CHECK("fmi2SetReal", api.set_real(c, &vr, 1, &value));
            else { printf("bad SET item %s\n", item); exit(2); }
        }
    }
    CHECK("fmi2ExitInitializationMode", api.leave(c));
    for (int k = 0; k < steps; ++k)
        CHECK("fmi2DoStep", api.do_step(c, k * h, h, 1));
    if (strcmp(get_arg, "-") != 0) {
        snprintf(items, sizeof items, "%s", get_arg);
        for (char *item = strtok(items, ","); item; item = strtok(NULL, ",")) {
            unsigned vr = (unsigned)strtoul(item, NULL, 10);
            double value;
            CHECK("fmi2GetReal", api.get_real(c, &vr, 1, &value));
            if (verbose) printf("real %u %.17g\n", vr, value);
        }
    }
    CHECK("fmi2Terminate", api.terminate(c));
    api.free_instance(c);
    return 0;
}

int main(int argc, char **argv)
{
    long cycles = 1;
    if (argc > 2 && strcmp(argv[1], "--cycles") == 0) {
        cycles = atol(argv[2]);
        argv += 2;
        argc -= 2;
    }
    if (argc != 8 || cycles < 1) {
        fprintf(stderr, "usage: %s [--cycles N] LIBRARY RESOURCE_URI GUID STEPS STEP_SIZE SET GET\n", argv[0]);
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { printf("dlopen %s\n", dlerror()); return 3; }
    api.instantiate = symbol(lib, "fmi2Instantiate");
    api.setup = symbol(lib, "fmi2SetupExperiment");
    api.enter = symbol(lib, "fmi2EnterInitializationMode");
    api.leave = symbol(lib, "fmi2ExitInitializationMode");
    api.set_real = symbol(lib, "fmi2SetReal");
    api.set_integer = symbol(lib, "fmi2SetInteger");
    api.set_boolean = symbol(lib, "fmi2SetBoolean");
    api.get_real = symbol(lib, "fmi2GetReal");
    api.do_step = symbol(lib, "fmi2DoStep");
    api.terminate = symbol(lib, "fmi2Terminate");
    api.free_instance = symbol(lib, "fmi2FreeInstance");

    int steps = atoi(argv[4]);
    double h = atof(argv[5]);
    for (long n = 1; n <= cycles; n++) {
        verbose = n == 1 || n == cycles;
        if (run_once(argv[2], argv[3], steps, h, argv[6], argv[7]) != 0 && cycles > 1) {
            printf("cycle %ld failed\n", n);
            return 1;
        }
        if (cycles > 1 && (n == cycles / 5 || n == cycles)) printf("rss %ld %ld\n", n, resident_kb());
    }
    printf("libpython %s\n", libpython_mapped() ? "yes" : "no");
    printf("done\n");
    fflush(stdout);
    return 0;
}
