/* libFuzzer target: a body-model file (physics/body_models.c load_body_model: ElectrostaticForce's
 * body[k].geometry, FieldForce's geometry) */
#include "fuzz_file.h"
#include "physics/body_models.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    char path[512], why[4096];
    if (!fuzz_file(data, size, ".json", path, sizeof path)) return 0;
    BodyModel m;
    memset(&m, 0, sizeof m);
    if (load_body_model(NULL, path, &m, why, sizeof why) == 0) body_model_free(&m);
    return 0;
}
