/* libFuzzer target: a sheath-field grid file (physics/field_grid.c field_grid_load: FieldForce's and
 * AirlessBody's field_file), evaluated once where it loads */
#include "fuzz_file.h"
#include "physics/field_grid.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    char path[512], why[4096];
    if (!fuzz_file(data, size, ".txt", path, sizeof path)) return 0;
    FieldGrid g;
    memset(&g, 0, sizeof g);
    if (field_grid_load(NULL, path, 10.0, &g, why, sizeof why) == 0) {
        double p[3] = {1.0, 2.0, 0.5}, phi, E[3], G[3][3];
        field_grid_evaluate(&g, p, &phi, E, G);
        field_grid_free(&g);
    }
    return 0;
}
