/* libFuzzer target: a plasma-environment file (physics/plasma.c load_environment: PlasmaEnvironment's
 * environment) */
#include "fuzz_file.h"
#include "physics/plasma.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    char path[512], why[4096];
    if (!fuzz_file(data, size, ".json", path, sizeof path)) return 0;
    Environment env;
    memset(&env, 0, sizeof env);
    load_environment(NULL, path, 1.0, &env, why, sizeof why);
    return 0;
}
