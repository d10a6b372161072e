/* libFuzzer target: the JSON reader every data file goes through (io/json.c json_parse), on any bytes */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "io/json.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    char *text = malloc(size + 1);
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    char why[4096];
    JsonValue *v = json_parse(text, why, sizeof why);
    if (v) {
        json_get(v, "spheres");
        json_free(v);
    }
    free(text);
    return 0;
}
