/*
 * A minimal FMI 2.0 Co-Simulation host in C, for tests/test_native_host.py, tests/test_sanitizers.py and
 * tests/test_platforms.py (which cross-compiles it for Windows and aarch64 Linux and runs it under wine
 * and qemu on those platforms' binaries).
 *
 * It proves that the FMUs work in a process that is not a Python program (the situation of C/C++ masters
 * such as the libcosim CLI or OMSimulator): a native FMU needs nothing but itself; a pythonfmu FMU needs
 * the libpython the test preloads. It follows the FMI 2.0 calling sequence: after fmi2Error it only frees
 * the instance (allowed in the error state), after fmi2Fatal it makes no call at all.
 *
 * usage: fmi2_host [--cycles N] [--state K] [--late SET] LIBRARY RESOURCE_URI GUID STEPS STEP_SIZE SET GET
 *   SET  comma-separated vr=value (Real), Ivr=value (Integer) or Bvr=0|1 (Boolean) start values set in
 *        initialization mode ("-" for none); a Real value may be written as x<16 hex digits>, its IEEE-754
 *        bits (what the tests pass, so no C library's decimal conversion enters), or nan
 *   GET  comma-separated Real value references printed after the last step
 *   --cycles N  run the whole sequence (instantiate ... free) N times, printing the resident set size
 *               after N/5 and after N cycles ("rss <cycle> <kB>"), the outputs of the last cycle only
 *   --state K   FMU state round trip: after step K get the state and serialize it, free it, run to the end
 *               and print the outputs; then deserialize, set the state, run steps K+1.. again and print
 *               the outputs as "again <vr> <value> <bits>"
 *   --late SET  Real inputs (as SET) set before the last step (a non-finite input: fmi2Discard)
 *   --me NX NZ  Model Exchange instead (NX states, NZ event indicators): the host integrates the states with
 *               fixed-step classical Runge-Kutta (4 stages, STEP_SIZE), handles time events at the step ends
 *               they fall in (the step shortened to end on them) and state events at the step ends where an
 *               indicator changed sign, each with the event iteration (fmi2NewDiscreteStates until nothing is
 *               needed) -- deterministic arithmetic, so that platforms can be compared bit for bit
 * prints "status <function> <code>" for every call (the first cycle), "log <status> <instance>: <message>",
 * "real <vr> <value> <bits>" (%.17g and the IEEE-754 bits in hex), "libpython <yes|no|n/a>" and "done".
 */
#if defined(_WIN32)
#define __USE_MINGW_ANSI_STDIO 1   /* C99 printf for the %.17g of the output lines */
#include <windows.h>
#else
#include <dlfcn.h>
#endif
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2_api.h"
#include "host_util.h"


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

/* -- the process (Linux only; elsewhere "n/a") --------------------------------------------------------- */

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

static Fmi2Api api;
static Fmi2MeApi me_api;

/* a call's status: printed; on fmi2Error the instance is freed, on fmi2Fatal abandoned */
#define CHECK(call, expr) do { \
        int s_ = (expr); \
        if (verbose) printf("status %s %d\n", call, s_); \
        if (s_ == 3) { api.free_instance(c); if (verbose) printf("freed\n"); free(buffer); return 1; } \
        if (s_ > 3) { free(buffer); return 1; } \
    } while (0)

/* set the items of a SET argument; returns the first status that is not fmi2OK, 0 if all were */
static int set_values(fmi2Component c, const char *arg, int *failed)
{
    char items[65536];
    if (strcmp(arg, "-") == 0) return 0;
    snprintf(items, sizeof items, "%s", arg);
    for (char *item = strtok(items, ","); item; item = strtok(NULL, ",")) {
        unsigned vr; double value; int integer, s;
        char *eq = strchr(item, '=');
        if (!eq) { printf("bad SET item %s\n", item); exit(2); }
        *eq = '\0';
        if (item[0] == 'I' && sscanf(item + 1, "%u", &vr) == 1 && sscanf(eq + 1, "%d", &integer) == 1) {
            s = api.set_integer(c, &vr, 1, &integer);
            if (verbose) printf("status fmi2SetInteger %d\n", s);
        } else if (item[0] == 'B' && sscanf(item + 1, "%u", &vr) == 1 && sscanf(eq + 1, "%d", &integer) == 1) {
            s = api.set_boolean(c, &vr, 1, &integer);
            if (verbose) printf("status fmi2SetBoolean %d\n", s);
        } else if (sscanf(item, "%u", &vr) == 1 && parse_real(eq + 1, &value)) {
            s = api.set_real(c, &vr, 1, &value);
            if (verbose) printf("status fmi2SetReal %d\n", s);
        } else { printf("bad SET item %s=%s\n", item, eq + 1); exit(2); }
        if (s != 0) { *failed = s; return s; }
    }
    return 0;
}

/* setup, the start values of SET in initialization mode, exit: 1 if a call failed (the instance then freed) */
static int initialize(fmi2Component c, const char *set_arg)
{
    char *buffer = NULL;
    int failed = 0;
    CHECK("fmi2SetupExperiment", api.setup(c, 0, 0.0, 0.0, 0, 0.0));
    CHECK("fmi2EnterInitializationMode", api.enter(c));
    CHECK("start values", set_values(c, set_arg, &failed));
    CHECK("fmi2ExitInitializationMode", api.leave(c));
    return 0;
}

static int print_outputs(fmi2Component c, const char *get_arg, const char *tag)
{
    char items[65536];
    if (strcmp(get_arg, "-") == 0) return 0;
    snprintf(items, sizeof items, "%s", get_arg);
    for (char *item = strtok(items, ","); item; item = strtok(NULL, ",")) {
        unsigned vr = (unsigned)strtoul(item, NULL, 10);
        double value;
        int s = api.get_real(c, &vr, 1, &value);
        if (verbose) printf("status fmi2GetReal %d\n", s);
        if (s > 1) return s;
        if (verbose) print_real(tag, vr, value);
    }
    return 0;
}

static int run_once(const char *uri, const char *guid, int steps, double h, const char *set_arg, const char *get_arg,
                    int state_at, const char *late_arg)
{
    static fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    char *buffer = NULL;
    size_t size = 0;
    int failed = 0;
    fmi2Component c = api.instantiate("native", 1 /* fmi2CoSimulation */, guid, uri, &callbacks, 0, verbose);
    if (!c) { printf("status fmi2Instantiate 4\n"); return 1; }
    if (initialize(c, set_arg)) return 1;
    for (int k = 0; k < steps; ++k) {
        if (k == steps - 1 && late_arg) CHECK("late inputs", set_values(c, late_arg, &failed));
        CHECK("fmi2DoStep", api.do_step(c, k * h, h, 1));
        if (k + 1 == state_at) {
            fmi2FMUstate state = NULL;
            CHECK("fmi2GetFMUstate", api.get_state(c, &state));
            CHECK("fmi2SerializedFMUstateSize", api.state_size(c, state, &size));
            buffer = malloc(size);
            if (!buffer) { printf("out of memory\n"); exit(3); }
            CHECK("fmi2SerializeFMUstate", api.serialize(c, state, buffer, size));
            CHECK("fmi2FreeFMUstate", api.free_state(c, &state));
            if (verbose) printf("state %lu bytes\n", (unsigned long)size);
        }
    }
    CHECK("outputs", print_outputs(c, get_arg, "real"));
    if (buffer) {
        fmi2FMUstate state = NULL;
        CHECK("fmi2DeSerializeFMUstate", api.deserialize(c, buffer, size, &state));
        CHECK("fmi2SetFMUstate", api.set_state(c, state));
        CHECK("fmi2FreeFMUstate", api.free_state(c, &state));
        for (int k = state_at; k < steps; ++k)
            CHECK("fmi2DoStep", api.do_step(c, k * h, h, 1));
        CHECK("outputs (again)", print_outputs(c, get_arg, "again"));
    }
    CHECK("fmi2Terminate", api.terminate(c));
    api.free_instance(c);
    free(buffer);
    return 0;
}

#define ME_MAX 64

/* the event iteration at the present time and states; 2 if the FMU ended the simulation, 1 if a call failed
 * (the instance then freed, as CHECK does) */
static int event_iteration(fmi2Component c, double *next_time, int *time_defined, char *buffer)
{
    fmi2EventInfo info;
    do {
        memset(&info, 0, sizeof info);
        CHECK("fmi2NewDiscreteStates", me_api.new_discrete_states(c, &info));
        if (info.terminateSimulation) { if (verbose) printf("terminated\n"); return 2; }
    } while (info.newDiscreteStatesNeeded);
    *time_defined = info.nextEventTimeDefined;
    *next_time = info.nextEventTime;
    return 0;
}

/* x' = f(x) at time t into dx */
static int derivatives(fmi2Component c, double t, const double *x, size_t nx, double *dx, char *buffer)
{
    CHECK("fmi2SetTime", me_api.set_time(c, t));
    CHECK("fmi2SetContinuousStates", me_api.set_states(c, x, nx));
    CHECK("fmi2GetDerivatives", me_api.get_derivatives(c, dx, nx));
    return 0;
}

static int run_model_exchange(const char *uri, const char *guid, int steps, double h, const char *set_arg,
                              const char *get_arg, size_t nx, size_t nz)
{
    static fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    char *buffer = NULL;
    int time_defined = 0, events = 0;
    double x[ME_MAX], k1[ME_MAX], k2[ME_MAX], k3[ME_MAX], k4[ME_MAX], y[ME_MAX], z[ME_MAX], z_new[ME_MAX];
    double next_time = 0.0, t = 0.0, t_end = steps * h;
    if (nx > ME_MAX || nz > ME_MAX) { printf("too many states or indicators\n"); return 1; }
    fmi2Component c = api.instantiate("native", 0 /* fmi2ModelExchange */, guid, uri, &callbacks, 0, verbose);
    if (!c) { printf("status fmi2Instantiate 4\n"); return 1; }
    if (initialize(c, set_arg)) return 1;
    int r = event_iteration(c, &next_time, &time_defined, buffer);
    if (r == 1) return 1;
    if (r == 2) goto done;
    CHECK("fmi2EnterContinuousTimeMode", me_api.enter_continuous_time_mode(c));
    CHECK("fmi2GetContinuousStates", me_api.get_states(c, x, nx));
    CHECK("fmi2GetEventIndicators", me_api.get_indicators(c, z, nz));
    for (int k = 0; t < t_end; ) {
        double t1 = (k + 1) * h, step;
        if (time_defined && next_time < t1) t1 = next_time;       /* end the step on the time event */
        step = t1 - t;
        if (derivatives(c, t, x, nx, k1, buffer)) return 1;
        for (size_t i = 0; i < nx; i++) y[i] = x[i] + 0.5 * step * k1[i];
        if (derivatives(c, t + 0.5 * step, y, nx, k2, buffer)) return 1;
        for (size_t i = 0; i < nx; i++) y[i] = x[i] + 0.5 * step * k2[i];
        if (derivatives(c, t + 0.5 * step, y, nx, k3, buffer)) return 1;
        for (size_t i = 0; i < nx; i++) y[i] = x[i] + step * k3[i];
        if (derivatives(c, t1, y, nx, k4, buffer)) return 1;
        for (size_t i = 0; i < nx; i++) x[i] = x[i] + step / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        t = t1;
        if (t1 == (k + 1) * h) k++;
        CHECK("fmi2SetTime", me_api.set_time(c, t));
        CHECK("fmi2SetContinuousStates", me_api.set_states(c, x, nx));
        int enter = 0, terminate = 0, crossed = 0;
        CHECK("fmi2CompletedIntegratorStep", me_api.completed_step(c, 1, &enter, &terminate));
        if (terminate) break;
        CHECK("fmi2GetEventIndicators", me_api.get_indicators(c, z_new, nz));
        for (size_t i = 0; i < nz; i++) crossed |= (z[i] > 0) != (z_new[i] > 0);
        if (enter || crossed || (time_defined && t >= next_time)) {
            events++;
            CHECK("fmi2EnterEventMode", me_api.enter_event_mode(c));
            r = event_iteration(c, &next_time, &time_defined, buffer);
            if (r == 1) return 1;
            if (r == 2) break;
            CHECK("fmi2EnterContinuousTimeMode", me_api.enter_continuous_time_mode(c));
            CHECK("fmi2GetContinuousStates", me_api.get_states(c, x, nx));
            CHECK("fmi2GetEventIndicators", me_api.get_indicators(c, z_new, nz));
        }
        memcpy(z, z_new, nz * sizeof(double));
    }
done:
    if (verbose) printf("events %d\n", events);
    CHECK("outputs", print_outputs(c, get_arg, "real"));
    CHECK("fmi2Terminate", api.terminate(c));
    api.free_instance(c);
    return 0;
}

int main(int argc, char **argv)
{
    long cycles = 1;
    int state_at = 0, model_exchange = 0;
    size_t nx = 0, nz = 0;
    const char *late = NULL;
    while (argc > 2 && strncmp(argv[1], "--", 2) == 0) {
        if (strcmp(argv[1], "--cycles") == 0) cycles = atol(argv[2]);
        else if (strcmp(argv[1], "--state") == 0) state_at = atoi(argv[2]);
        else if (strcmp(argv[1], "--late") == 0) late = argv[2];
        else if (strcmp(argv[1], "--me") == 0 && argc > 3) {
            model_exchange = 1;
            nx = (size_t)strtoul(argv[2], NULL, 10);
            nz = (size_t)strtoul(argv[3], NULL, 10);
            argv += 1;
            argc -= 1;
        }
        else break;
        argv += 2;
        argc -= 2;
    }
    if (argc != 8 || cycles < 1) {
        fprintf(stderr, "usage: %s [--cycles N] [--state K] [--late SET] LIBRARY RESOURCE_URI GUID STEPS STEP_SIZE "
                        "SET GET\n", argv[0]);
        return 2;
    }
    void *lib = open_library(argv[1]);
    if (!lib) { printf("dlopen %s\n", library_error()); return 3; }
    fmi2_api_load(&api, lib, symbol);
    if (model_exchange) fmi2_me_api_load(&me_api, lib, symbol);

    int steps = atoi(argv[4]);
    double h;
    if (!parse_real(argv[5], &h)) { fprintf(stderr, "bad STEP_SIZE %s\n", argv[5]); return 2; }
    for (long n = 1; n <= cycles; n++) {
        verbose = n == 1 || n == cycles;
        if (model_exchange) {
            if (run_model_exchange(argv[2], argv[3], steps, h, argv[6], argv[7], nx, nz) != 0) return 1;
            continue;
        }
        if (run_once(argv[2], argv[3], steps, h, argv[6], argv[7], state_at, late) != 0 && cycles > 1) {
            printf("cycle %ld failed\n", n);
            return 1;
        }
        if (cycles > 1 && (n == cycles / 5 || n == cycles)) printf("rss %ld %ld\n", n, resident_kb());
    }
    int py = libpython_mapped();
    printf("libpython %s\n", py < 0 ? "n/a" : (py ? "yes" : "no"));
    printf("done\n");
    fflush(stdout);
    return 0;
}
