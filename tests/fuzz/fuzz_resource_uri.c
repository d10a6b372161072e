/* libFuzzer target: fmi2Instantiate's fmuResourceLocation (io/resources.c resource_path_from_uri) */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "io/resources.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    char *uri = malloc(size + 1);
    if (!uri) return 0;
    memcpy(uri, data, size);
    uri[size] = '\0';
    free(resource_path_from_uri(uri));
    free(uri);
    return 0;
}
