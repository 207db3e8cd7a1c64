/* A small JSON reader for the suite's scorer: enough for rollsim trace's
 * summary.json (objects, arrays, strings without \u escapes beyond ASCII,
 * numbers, true/false/null). Values live in one caller-owned arena. */
#ifndef TRUTH_JSON_H
#define TRUTH_JSON_H

#include <stdbool.h>
#include <stddef.h>

typedef enum { JSON_NULL, JSON_BOOL, JSON_NUMBER, JSON_STRING, JSON_ARRAY, JSON_OBJECT } json_kind;

typedef struct json_value json_value;
struct json_value {
    json_kind kind;
    double number;      /* JSON_NUMBER; JSON_BOOL: 0 or 1 */
    char *string;       /* JSON_STRING; the key of an object member */
    char *key;
    json_value *child;  /* first element / member */
    json_value *next;   /* next sibling */
};

/* Parses text (modified in place: strings are cut out of it). Returns the
 * root, or NULL with *error_at set to the offset of the first bad byte.
 * The returned tree is freed by json_free. */
json_value *json_parse(char *text, size_t *error_at);
void json_free(json_value *v);

/* The member key of an object (NULL when absent or v is not an object). */
const json_value *json_member(const json_value *v, const char *key);
/* The number or string of a value; NAN / NULL when it is not one. */
double json_number(const json_value *v);
const char *json_string(const json_value *v);

#endif
