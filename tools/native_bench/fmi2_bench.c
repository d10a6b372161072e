/*
 * The project's own C host for timing native FMUs without FMPy (tools/bench_native.py builds and runs it).
 *
 * usage: fmi2_bench LIBRARY RESOURCE_URI GUID STEP_SIZE SET [MIN_SECONDS]
 *   SET  comma-separated vr=value (Real), Ivr=value (Integer), Bvr=0|1 (Boolean) or Svr=text (String) start values ("-" for none)
 * Instantiates and initializes the FMU, warms it up with 20 steps, then times fmi2DoStep alone in batches
 * (clock_gettime(CLOCK_MONOTONIC) around each batch) until MIN_SECONDS (default 0.5) have passed, and
 * prints "us_per_step <median over batches>" and "steps <count>". Every status must be fmi2OK.
 */
#define _POSIX_C_SOURCE 199309L
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef void *fmi2Component;
typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void *stepFinished;
    void *componentEnvironment;
} fmi2CallbackFunctions;

static void logger(void *env, const char *instance, int status, const char *category, const char *message, ...)
{
    (void)env; (void)category;
    if (status > 0) fprintf(stderr, "log %d %s: %s\n", status, instance, message);
}

static void *symbol(void *lib, const char *name)
{
    void *f = dlsym(lib, name);
    if (!f) { fprintf(stderr, "missing %s\n", name); exit(3); }
    return f;
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int compare(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

#define BATCHES 4096

int main(int argc, char **argv)
{
    if (argc < 6) { fprintf(stderr, "usage: %s LIBRARY RESOURCE_URI GUID STEP_SIZE SET [MIN_SECONDS]\n", argv[0]); return 2; }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "dlopen %s\n", dlerror()); return 3; }
    fmi2Component (*instantiate)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *, int, int)
        = symbol(lib, "fmi2Instantiate");
    int (*setup)(fmi2Component, int, double, double, int, double) = symbol(lib, "fmi2SetupExperiment");
    int (*enter)(fmi2Component) = symbol(lib, "fmi2EnterInitializationMode");
    int (*leave)(fmi2Component) = symbol(lib, "fmi2ExitInitializationMode");
    int (*set_real)(fmi2Component, const unsigned *, size_t, const double *) = symbol(lib, "fmi2SetReal");
    int (*set_integer)(fmi2Component, const unsigned *, size_t, const int *) = symbol(lib, "fmi2SetInteger");
    int (*set_boolean)(fmi2Component, const unsigned *, size_t, const int *) = symbol(lib, "fmi2SetBoolean");
    int (*set_string)(fmi2Component, const unsigned *, size_t, const char *const *) = symbol(lib, "fmi2SetString");
    int (*do_step)(fmi2Component, double, double, int) = symbol(lib, "fmi2DoStep");
    void (*free_instance)(fmi2Component) = symbol(lib, "fmi2FreeInstance");

    static fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c = instantiate("bench", 1, argv[3], argv[2], &callbacks, 0, 0);
    if (!c) { fprintf(stderr, "instantiate failed\n"); return 1; }
    double h = atof(argv[4]), budget = argc > 6 ? atof(argv[6]) : 0.5;
    if (setup(c, 0, 0.0, 0.0, 0, 0.0) || enter(c)) return 1;
    if (strcmp(argv[5], "-") != 0) {
        for (char *item = strtok(argv[5], ","); item; item = strtok(NULL, ",")) {
            unsigned vr; double value; int integer, at = 0;
            const char *text;
            int s = sscanf(item, "S%u=%n", &vr, &at) == 1 && at > 0 ? (text = item + at, set_string(c, &vr, 1, &text))
                  : sscanf(item, "I%u=%d", &vr, &integer) == 2 ? set_integer(c, &vr, 1, &integer)
                  : sscanf(item, "B%u=%d", &vr, &integer) == 2 ? set_boolean(c, &vr, 1, &integer)
                  : sscanf(item, "%u=%lf", &vr, &value) == 2 ? set_real(c, &vr, 1, &value) : 99;
            if (s) { fprintf(stderr, "setting %s: status %d\n", item, s); return 1; }
        }
    }
    if (leave(c)) { fprintf(stderr, "exitInitializationMode failed\n"); return 1; }
    long k = 0;
    for (; k < 20; k++)
        if (do_step(c, k * h, h, 1)) { fprintf(stderr, "doStep failed at step %ld\n", k); return 1; }
    /* batches of n steps, n doubled until a batch takes 1 ms, so that the clock's cost is negligible */
    long n = 1;
    double per[BATCHES];
    int batches = 0;
    double start = now();
    while (batches < BATCHES && (now() - start < budget || batches < 5)) {
        double t0 = now();
        for (long i = 0; i < n; i++, k++)
            if (do_step(c, k * h, h, 1)) { fprintf(stderr, "doStep failed at step %ld\n", k); return 1; }
        double dt = now() - t0;
        if (dt < 1e-3 && batches == 0) { n *= 2; continue; }
        per[batches++] = dt / n;
    }
    qsort(per, batches, sizeof per[0], compare);
    printf("us_per_step %.6g\nsteps %ld\n", 1e6 * per[batches / 2], k);
    free_instance(c);
    return 0;
}
