/* fuzz_file.h: what the reader targets share: libFuzzer's bytes as a file the reader opens by path (the
 * readers take a library name or a path, as the FMU's parameters give them). One file per process,
 * rewritten for every input. */
#ifndef COULOMBFMU_FUZZ_FILE_H
#define COULOMBFMU_FUZZ_FILE_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* the input written to a file named with `suffix`: its path in path[], 0 if it could not be written */
static int fuzz_file(const uint8_t *data, size_t size, const char *suffix, char *path, size_t path_size) {
    const char *dir = getenv("TMPDIR");
    snprintf(path, path_size, "%s/coulombfmu-fuzz-%ld%s", dir && dir[0] ? dir : "/tmp", (long)getpid(), suffix);
    FILE *f = fopen(path, "wb");
    if (!f) return 0;
    size_t written = size ? fwrite(data, 1, size, f) : 0;
    return fclose(f) == 0 && written == size;
}

#endif
