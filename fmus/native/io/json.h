/* json.h: a small JSON reader for the data files the FMUs read (body models, environments).
 *
 * It accepts what Python's json.loads accepts (including NaN, Infinity and -Infinity, which the
 * readers then refuse as non-finite values), nests at most JSON_MAX_DEPTH levels, and reports a
 * syntax error as json.loads words it: "Expecting ',' delimiter: line 3 column 5 (char 20)".
 */
#ifndef COULOMBFMU_JSON_H
#define COULOMBFMU_JSON_H

#include <stddef.h>

#define JSON_MAX_DEPTH 64

typedef enum { JSON_NULL, JSON_BOOL, JSON_NUMBER, JSON_STRING, JSON_ARRAY, JSON_OBJECT } JsonType;

typedef struct JsonValue {
    JsonType type;
    double number;             /* JSON_NUMBER; JSON_BOOL: 0 or 1 */
    char *string;              /* JSON_STRING (UTF-8) */
    int n;                     /* JSON_ARRAY, JSON_OBJECT: number of items */
    struct JsonValue *items;   /* their values */
    char **keys;               /* JSON_OBJECT: their keys */
    int line;                  /* where the value starts (1-based), for messages */
} JsonValue;

/* parse text; NULL with the reason in why on a syntax error or when out of memory */
JsonValue *json_parse(const char *text, char *why, size_t why_size);

void json_free(JsonValue *v);

/* the member `key` of an object (the last one if repeated, as Python), or NULL */
const JsonValue *json_get(const JsonValue *object, const char *key);

const char *json_type_name(JsonType t);

#endif
