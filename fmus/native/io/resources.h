/* resources.h: the FMU's resources/ folder and the data files the models read.
 *
 * The library data of python/coulombfmu/data/ (body models, environments, ...) ship in the native FMU
 * as resources/<kind>/<name>.json; a parameter naming a file is a library entry when one of that name
 * exists, else a path (absolute, or relative to the host's working directory), as
 * coulombfmu.library.resolve does.
 */
#ifndef COULOMBFMU_RESOURCES_H
#define COULOMBFMU_RESOURCES_H

#include <stddef.h>

/* "file:///a/b%20c/resources" (also file:/..., file://localhost/...) -> "/a/b c/resources" (malloc'ed);
 * NULL for a missing or non-file URI */
char *resource_path_from_uri(const char *uri);

/* the library file <resource_dir>/<kind>/<name><suffix> if it exists, else name itself as a path:
 * written into path (size bytes); returns 1 if it is a library entry */
int resolve_data_file(const char *resource_dir, const char *kind, const char *name, const char *suffix,
                      char *path, size_t size);

/* the names of the library entries of a kind, comma-separated and sorted, into buf (for messages) */
void library_names(const char *resource_dir, const char *kind, const char *suffix, const char *extra,
                   char *buf, size_t size);

/* the whole file as a NUL-terminated malloc'ed buffer (its length in *length); NULL with a reason in
 * why (why_size bytes) if it cannot be read or is larger than max_bytes */
char *read_text_file(const char *path, size_t max_bytes, size_t *length, char *why, size_t why_size);

#endif
