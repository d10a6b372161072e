/*
 * Instances of one FMU stepped concurrently, one per thread (as libcosim and OMSimulator --numProcs do),
 * for tests/test_threads.py, which builds the FMU and this host with -fsanitize=thread.
 *
 * Each thread runs the same case on its own instance: instantiate, set the start values in initialization
 * mode, STEPS steps of STEP_SIZE, the Real outputs read after every step, an FMU state taken and restored
 * half-way, terminate and free. The case is run once alone first; every concurrent run must give its
 * outputs bit for bit (memcmp). Nothing is shared between the threads but the library.
 *
 * usage: threads_host LIBRARY RESOURCE_URI GUID STEPS STEP_SIZE SET GET THREADS ROUNDS
 *   SET, GET as tests/native_host/fmi2_host.c (Reals as x<16 hex digits>, their IEEE-754 bits)
 * prints "threads <THREADS> rounds <ROUNDS> equal" and exits 0, or says what differed or failed and exits 1.
 */
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2_api.h"


static Fmi2Api api;

/* the case, parsed once in main and only read by the threads */
enum { MAX_ITEMS = 512 };
static struct { char kind; unsigned vr; double real; int integer; } set_items[MAX_ITEMS];
static int n_set, n_get, steps;
static unsigned get_vr[MAX_ITEMS];
static double step_size;
static const char *uri, *guid;

static void quiet(void *env, const char *instance, int status, const char *category, const char *message, ...)
{
    (void)env; (void)instance; (void)status; (void)category; (void)message;
}

static void *symbol(void *lib, const char *name)
{
    void *f = dlsym(lib, name);
    if (!f) { printf("missing %s\n", name); exit(3); }
    return f;
}

static double bits_to_double(const char *text)
{
    unsigned long long bits = strtoull(text + 1, NULL, 16);
    double x;
    memcpy(&x, &bits, sizeof x);          /* little-endian hosts, as the other host */
    return x;
}

static void parse_case(char *set_arg, char *get_arg)
{
    char *save;
    if (strcmp(set_arg, "-") != 0)
        for (char *item = strtok_r(set_arg, ",", &save); item && n_set < MAX_ITEMS; item = strtok_r(NULL, ",", &save)) {
            char *eq = strchr(item, '=');
            if (!eq) { printf("bad SET item %s\n", item); exit(2); }
            *eq = '\0';
            char kind = (item[0] == 'I' || item[0] == 'B') ? item[0] : 'R';
            set_items[n_set].kind = kind;
            set_items[n_set].vr = (unsigned)strtoul(kind == 'R' ? item : item + 1, NULL, 10);
            if (kind == 'R') set_items[n_set].real = bits_to_double(eq + 1);
            else set_items[n_set].integer = atoi(eq + 1);
            n_set++;
        }
    if (strcmp(get_arg, "-") != 0)
        for (char *item = strtok_r(get_arg, ",", &save); item && n_get < MAX_ITEMS; item = strtok_r(NULL, ",", &save))
            get_vr[n_get++] = (unsigned)strtoul(item, NULL, 10);
}

/* the case on a new instance; outputs[steps * n_get]; 0, or the first status that was not fmi2OK */
static int run_case(const char *name, double *outputs)
{
    fmi2CallbackFunctions callbacks = {quiet, calloc, free, NULL, NULL};
    fmi2Component c = api.instantiate(name, 1 /* fmi2CoSimulation */, guid, uri, &callbacks, 0, 0);
    if (!c) return 4;
    int s = api.setup(c, 0, 0.0, 0.0, 0, 0.0);
    if (!s) s = api.enter(c);
    for (int i = 0; i < n_set && !s; i++) {
        if (set_items[i].kind == 'R') s = api.set_real(c, &set_items[i].vr, 1, &set_items[i].real);
        else if (set_items[i].kind == 'I') s = api.set_integer(c, &set_items[i].vr, 1, &set_items[i].integer);
        else s = api.set_boolean(c, &set_items[i].vr, 1, &set_items[i].integer);
    }
    if (!s) s = api.leave(c);
    fmi2FMUstate half = NULL;
    for (int k = 0; k < steps && !s; k++) {
        if (k == steps / 2) {                 /* a state round trip half-way: taken, stepped, restored */
            s = api.get_state(c, &half);
            if (!s) s = api.do_step(c, k * step_size, step_size, 1);
            if (!s) s = api.set_state(c, half);
            if (!s) s = api.free_state(c, &half);
        }
        if (!s) s = api.do_step(c, k * step_size, step_size, 1);
        if (!s && n_get) s = api.get_real(c, get_vr, (size_t)n_get, outputs + (size_t)k * (size_t)n_get);
    }
    if (!s) s = api.terminate(c);
    api.free_instance(c);
    return s;
}

typedef struct {
    char name[32];
    double *outputs;
    int status;
} Job;

static void *worker(void *arg)
{
    Job *job = arg;
    job->status = run_case(job->name, job->outputs);
    return NULL;
}

int main(int argc, char **argv)
{
    if (argc != 10) {
        printf("usage: threads_host LIBRARY RESOURCE_URI GUID STEPS STEP_SIZE SET GET THREADS ROUNDS\n");
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { printf("cannot load %s: %s\n", argv[1], dlerror()); return 3; }
    fmi2_api_load(&api, lib, symbol);
    uri = argv[2];
    guid = argv[3];
    steps = atoi(argv[4]);
    step_size = bits_to_double(argv[5]);
    parse_case(argv[6], argv[7]);
    int threads = atoi(argv[8]), rounds = atoi(argv[9]);
    size_t n = (size_t)steps * (size_t)(n_get ? n_get : 1);
    double *alone = calloc(n, sizeof(double));
    Job *jobs = calloc((size_t)threads, sizeof(Job));
    pthread_t *ids = calloc((size_t)threads, sizeof(pthread_t));
    if (!alone || !jobs || !ids) return 3;
    int s = run_case("alone", alone);
    if (s) { printf("the case alone failed with status %d\n", s); return 1; }
    for (int r = 0; r < rounds; r++) {
        for (int i = 0; i < threads; i++) {
            snprintf(jobs[i].name, sizeof jobs[i].name, "thread%d", i);
            jobs[i].outputs = calloc(n, sizeof(double));
            if (!jobs[i].outputs || pthread_create(&ids[i], NULL, worker, &jobs[i]) != 0) return 3;
        }
        for (int i = 0; i < threads; i++) pthread_join(ids[i], NULL);
        for (int i = 0; i < threads; i++) {
            if (jobs[i].status) { printf("round %d thread %d: status %d\n", r, i, jobs[i].status); return 1; }
            if (memcmp(jobs[i].outputs, alone, n * sizeof(double)) != 0) {
                printf("round %d thread %d: outputs differ from the run alone\n", r, i);
                return 1;
            }
            free(jobs[i].outputs);
        }
    }
    printf("threads %d rounds %d equal\n", threads, rounds);
    free(alone);
    free(jobs);
    free(ids);
    return 0;
}
