/*
 * A minimal FMI 2.0 Co-Simulation host in C, for tests/test_native_host.py.
 *
 * It proves that the FMUs work in a process that is not a Python program (the
 * situation of C/C++ masters such as the libcosim CLI or OMSimulator): the
 * libpython the FMU needs is preloaded, nothing else. It follows the FMI 2.0
 * calling sequence and makes no call on an instance after fmi2Error/fmi2Fatal.
 *
 * usage: fmi2_host LIBRARY RESOURCE_URI GUID STEPS STEP_SIZE SET GET
 *   SET  comma-separated vr=value (Real) or Ivr=value (Integer) start values set in
 *        initialization mode ("-" for none)
 *   GET  comma-separated Real value references printed after the last step
 * prints "status <function> <code>" for every call and "real <vr> <value>" (%.17g).
 */
#include <dlfcn.h>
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

static void logger(void *env, const char *instance, int status, const char *category, const char *message, ...)
{
    (void)env; (void)category;
    printf("log %d %s: %s\n", status, instance, message);
}

static void *symbol(void *lib, const char *name)
{
    void *f = dlsym(lib, name);
    if (!f) { printf("missing %s\n", name); exit(3); }
    return f;
}

#define CHECK(call, expr) do { int s_ = (expr); printf("status %s %d\n", call, s_); if (s_ > 1) return 0; } while (0)

int main(int argc, char **argv)
{
    if (argc != 8) { fprintf(stderr, "usage: %s LIBRARY RESOURCE_URI GUID STEPS STEP_SIZE SET GET\n", argv[0]); return 2; }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { printf("dlopen %s\n", dlerror()); return 3; }
    fmi2Component (*instantiate)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *, int, int)
        = symbol(lib, "fmi2Instantiate");
    int (*setup)(fmi2Component, int, double, double, int, double) = symbol(lib, "fmi2SetupExperiment");
    int (*enter)(fmi2Component) = symbol(lib, "fmi2EnterInitializationMode");
    int (*leave)(fmi2Component) = symbol(lib, "fmi2ExitInitializationMode");
    int (*set_real)(fmi2Component, const unsigned *, size_t, const double *) = symbol(lib, "fmi2SetReal");
    int (*set_integer)(fmi2Component, const unsigned *, size_t, const int *) = symbol(lib, "fmi2SetInteger");
    int (*get_real)(fmi2Component, const unsigned *, size_t, double *) = symbol(lib, "fmi2GetReal");
    int (*do_step)(fmi2Component, double, double, int) = symbol(lib, "fmi2DoStep");
    int (*terminate)(fmi2Component) = symbol(lib, "fmi2Terminate");
    void (*free_instance)(fmi2Component) = symbol(lib, "fmi2FreeInstance");

    static fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c = instantiate("native", 1 /* fmi2CoSimulation */, argv[3], argv[2], &callbacks, 0, 1);
    if (!c) { printf("status fmi2Instantiate 4\n"); return 0; }
    int steps = atoi(argv[4]);
    double h = atof(argv[5]);

    CHECK("fmi2SetupExperiment", setup(c, 0, 0.0, 0.0, 0, 0.0));
    CHECK("fmi2EnterInitializationMode", enter(c));
    if (strcmp(argv[6], "-") != 0) {
        for (char *item = strtok(argv[6], ","); item; item = strtok(NULL, ",")) {
            unsigned vr; double value; int integer;
            if (sscanf(item, "I%u=%d", &vr, &integer) == 2)
                CHECK("fmi2SetInteger", set_integer(c, &vr, 1, &integer));
            else if (sscanf(item, "%u=%lf", &vr, &value) == 2)
                CHECK("fmi2SetReal", set_real(c, &vr, 1, &value));
            else { printf("bad SET item %s\n", item); return 2; }
        }
    }
    CHECK("fmi2ExitInitializationMode", leave(c));
    for (int k = 0; k < steps; ++k)
        CHECK("fmi2DoStep", do_step(c, k * h, h, 1));
    if (strcmp(argv[7], "-") != 0) {
        for (char *item = strtok(argv[7], ","); item; item = strtok(NULL, ",")) {
            unsigned vr = (unsigned)strtoul(item, NULL, 10);
            double value;
            CHECK("fmi2GetReal", get_real(c, &vr, 1, &value));
            printf("real %u %.17g\n", vr, value);
        }
    }
    CHECK("fmi2Terminate", terminate(c));
    free_instance(c);
    printf("done\n");
    return 0;
}
