/* fmi2_api.h: the FMI 2.0 Co-Simulation functions the test hosts call (fmi2_host.c, threads_host.c), as
 * plain function pointers looked up by name, with the types they need and no FMI header. */
#ifndef COULOMBFMU_TEST_FMI2_API_H
#define COULOMBFMU_TEST_FMI2_API_H

#include <stddef.h>

typedef void *fmi2Component;
typedef void *fmi2FMUstate;
typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void *stepFinished;
    void *componentEnvironment;
} fmi2CallbackFunctions;

typedef struct {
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
    int (*get_state)(fmi2Component, fmi2FMUstate *);
    int (*set_state)(fmi2Component, fmi2FMUstate);
    int (*free_state)(fmi2Component, fmi2FMUstate *);
    int (*state_size)(fmi2Component, fmi2FMUstate, size_t *);
    int (*serialize)(fmi2Component, fmi2FMUstate, char *, size_t);
    int (*deserialize)(fmi2Component, const char *, size_t, fmi2FMUstate *);
} Fmi2Api;

/* Model Exchange (FMI 2.0 §3): loaded only for a Model Exchange run (a pythonfmu FMU has none of them) */
typedef struct {
    int newDiscreteStatesNeeded, terminateSimulation, nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged, nextEventTimeDefined;
    double nextEventTime;
} fmi2EventInfo;

typedef struct {
    int (*set_time)(fmi2Component, double);
    int (*set_states)(fmi2Component, const double *, size_t);
    int (*get_states)(fmi2Component, double *, size_t);
    int (*get_derivatives)(fmi2Component, double *, size_t);
    int (*get_indicators)(fmi2Component, double *, size_t);
    int (*enter_event_mode)(fmi2Component);
    int (*new_discrete_states)(fmi2Component, fmi2EventInfo *);
    int (*enter_continuous_time_mode)(fmi2Component);
    int (*completed_step)(fmi2Component, int, int *, int *);
} Fmi2MeApi;

static inline void fmi2_me_api_load(Fmi2MeApi *api, void *lib, void *(*symbol)(void *, const char *))
{
    api->set_time = symbol(lib, "fmi2SetTime");
    api->set_states = symbol(lib, "fmi2SetContinuousStates");
    api->get_states = symbol(lib, "fmi2GetContinuousStates");
    api->get_derivatives = symbol(lib, "fmi2GetDerivatives");
    api->get_indicators = symbol(lib, "fmi2GetEventIndicators");
    api->enter_event_mode = symbol(lib, "fmi2EnterEventMode");
    api->new_discrete_states = symbol(lib, "fmi2NewDiscreteStates");
    api->enter_continuous_time_mode = symbol(lib, "fmi2EnterContinuousTimeMode");
    api->completed_step = symbol(lib, "fmi2CompletedIntegratorStep");
}

/* every function of the library, by `symbol` (which exits when one is missing) */
static void fmi2_api_load(Fmi2Api *api, void *lib, void *(*symbol)(void *, const char *))
{
    api->instantiate = symbol(lib, "fmi2Instantiate");
    api->setup = symbol(lib, "fmi2SetupExperiment");
    api->enter = symbol(lib, "fmi2EnterInitializationMode");
    api->leave = symbol(lib, "fmi2ExitInitializationMode");
    api->set_real = symbol(lib, "fmi2SetReal");
    api->set_integer = symbol(lib, "fmi2SetInteger");
    api->set_boolean = symbol(lib, "fmi2SetBoolean");
    api->get_real = symbol(lib, "fmi2GetReal");
    api->do_step = symbol(lib, "fmi2DoStep");
    api->terminate = symbol(lib, "fmi2Terminate");
    api->free_instance = symbol(lib, "fmi2FreeInstance");
    api->get_state = symbol(lib, "fmi2GetFMUstate");
    api->set_state = symbol(lib, "fmi2SetFMUstate");
    api->free_state = symbol(lib, "fmi2FreeFMUstate");
    api->state_size = symbol(lib, "fmi2SerializedFMUstateSize");
    api->serialize = symbol(lib, "fmi2SerializeFMUstate");
    api->deserialize = symbol(lib, "fmi2DeSerializeFMUstate");
}

#endif
