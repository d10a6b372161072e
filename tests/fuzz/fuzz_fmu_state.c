/* libFuzzer target: fmi2DeSerializeFMUstate of one FMU (compiled with that FMU's sources/), then
 * fmi2SetFMUstate and a short fmi2DoStep from what it accepted.
 *
 * A serialized state ends with an FNV-1a checksum of the rest (runtime/fmu_state.c): the harness appends
 * it to the fuzzer's bytes, so that the mutations reach the checks behind it (sizes, phase, parameters,
 * the model's model_state_problem) instead of all stopping at the checksum. The instance is set up once,
 * from the FMU's start values (resources from $COULOMBFMU_FUZZ_RESOURCES, a file: URI), and put back into
 * its initial state after every input. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2/fmi2Functions.h"
#include "runtime/model.h"

static fmi2Component instance;
static fmi2FMUstate initial;

static void quiet(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                  fmi2String message, ...) {
    (void)env; (void)name; (void)status; (void)category; (void)message;
}

static uint64_t fnv1a(const uint8_t *p, size_t n) {
    uint64_t h = 14695981039346656037u;
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= 1099511628211u;
    }
    return h;
}

int LLVMFuzzerInitialize(int *argc, char ***argv) {
    (void)argc; (void)argv;
    static fmi2CallbackFunctions callbacks = {quiet, calloc, free, NULL, NULL};
    instance = fmi2Instantiate("fuzz", fmi2CoSimulation, model_info.guid, getenv("COULOMBFMU_FUZZ_RESOURCES"),
                               &callbacks, fmi2False, fmi2False);
    if (!instance) abort();
    fmi2SetupExperiment(instance, fmi2False, 0.0, 0.0, fmi2False, 0.0);
    fmi2EnterInitializationMode(instance);
    fmi2ExitInitializationMode(instance);     /* an error leaves the error state: deserialization still runs */
    if (fmi2GetFMUstate(instance, &initial) != fmi2OK) abort();
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    uint8_t *bytes = malloc(size + 8);
    if (!bytes) return 0;
    memcpy(bytes, data, size);
    uint64_t h = fnv1a(data, size);
    memcpy(bytes + size, &h, 8);              /* the checksum as the FMU writes it (little-endian hosts) */
    fmi2FMUstate state = NULL;
    if (fmi2DeSerializeFMUstate(instance, (const fmi2Byte *)bytes, size + 8, &state) == fmi2OK) {
        if (fmi2SetFMUstate(instance, state) == fmi2OK) {
            fmi2Real t = 0.0;
            if (fmi2GetRealStatus(instance, fmi2LastSuccessfulTime, &t) == fmi2OK)
                fmi2DoStep(instance, t, 1e-3, fmi2True);
        }
        fmi2FreeFMUstate(instance, &state);
        if (fmi2SetFMUstate(instance, initial) != fmi2OK) abort();
    }
    free(bytes);
    return 0;
}
