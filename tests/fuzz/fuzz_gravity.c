/* libFuzzer target: a spherical-harmonics coefficient file (physics/spherical_harmonics.c sh_load_field:
 * OrbitalPropagator's body_gravity_file, AirlessBody's gravity_file), to the degree the file gives */
#include "fuzz_file.h"
#include "physics/spherical_harmonics.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    char path[512], why[4096];
    if (!fuzz_file(data, size, ".json", path, sizeof path)) return 0;
    GravityField field;
    memset(&field, 0, sizeof field);
    if (sh_load_field(NULL, path, 1.0, -1, &field, why, sizeof why) == 0) {
        double r[3] = {3.0 * field.R, 0.5 * field.R, -0.25 * field.R}, g[3], G[3][3];
        sh_gravity(&field, r, g, G);
        sh_release(&field);
    }
    return 0;
}
