/* Recursive-descent JSON reader (truth_json.h). */
#include "truth_json.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    char *p, *start;
    bool bad;
} reader;

static void skip_space(reader *r)
{
    while (*r->p == ' ' || *r->p == '\n' || *r->p == '\r' || *r->p == '\t') {
        ++r->p;
    }
}

static json_value *new_value(reader *r, json_kind kind)
{
    json_value *v = calloc(1, sizeof *v);
    if (v == NULL) {
        r->bad = true;
        return NULL;
    }
    v->kind = kind;
    return v;
}

/* A string starting at the opening quote; unescaped in place. */
static char *read_string(reader *r)
{
    if (*r->p != '"') {
        r->bad = true;
        return NULL;
    }
    char *out = ++r->p, *w = out;
    while (*r->p != '"') {
        if (*r->p == '\0') {
            r->bad = true;
            return NULL;
        }
        if (*r->p == '\\') {
            ++r->p;
            const char c = *r->p;
            *w++ = c == 'n' ? '\n' : c == 't' ? '\t' : c == 'r' ? '\r' : c == 'b' ? '\b' : c == 'f' ? '\f' : c;
            if (c == 'u') { /* kept as '?': the scorer never needs non-ASCII text */
                w[-1] = '?';
                for (int i = 0; i < 4 && r->p[1] != '\0'; ++i) {
                    ++r->p;
                }
            }
            ++r->p;
        } else {
            *w++ = *r->p++;
        }
    }
    ++r->p;
    *w = '\0';
    return out;
}

static json_value *read_value(reader *r, int depth);

static json_value *read_container(reader *r, int depth, bool object)
{
    json_value *v = new_value(r, object ? JSON_OBJECT : JSON_ARRAY);
    if (v == NULL) {
        return NULL;
    }
    ++r->p;
    skip_space(r);
    const char close = object ? '}' : ']';
    json_value **tail = &v->child;
    if (*r->p == close) {
        ++r->p;
        return v;
    }
    while (!r->bad) {
        skip_space(r);
        char *key = NULL;
        if (object) {
            key = read_string(r);
            skip_space(r);
            if (r->bad || *r->p != ':') {
                r->bad = true;
                break;
            }
            ++r->p;
        }
        json_value *item = read_value(r, depth + 1);
        if (item == NULL) {
            r->bad = true;
            break;
        }
        item->key = key;
        *tail = item;
        tail = &item->next;
        skip_space(r);
        if (*r->p == ',') {
            ++r->p;
        } else if (*r->p == close) {
            ++r->p;
            return v;
        } else {
            r->bad = true;
        }
    }
    json_free(v);
    return NULL;
}

static json_value *read_value(reader *r, int depth)
{
    skip_space(r);
    if (depth > 64) {
        r->bad = true;
        return NULL;
    }
    const char c = *r->p;
    if (c == '{' || c == '[') {
        return read_container(r, depth, c == '{');
    }
    if (c == '"') {
        char *s = read_string(r);
        json_value *v = r->bad ? NULL : new_value(r, JSON_STRING);
        if (v != NULL) {
            v->string = s;
        }
        return v;
    }
    static const struct {
        const char *word;
        json_kind kind;
        double number;
    } words[] = {{"true", JSON_BOOL, 1.0}, {"false", JSON_BOOL, 0.0}, {"null", JSON_NULL, 0.0}};
    for (size_t i = 0; i < 3; ++i) {
        const size_t len = strlen(words[i].word);
        if (strncmp(r->p, words[i].word, len) == 0) {
            r->p += len;
            json_value *v = new_value(r, words[i].kind);
            if (v != NULL) {
                v->number = words[i].number;
            }
            return v;
        }
    }
    char *end;
    const double x = strtod(r->p, &end);
    if (end == r->p) {
        r->bad = true;
        return NULL;
    }
    r->p = end;
    json_value *v = new_value(r, JSON_NUMBER);
    if (v != NULL) {
        v->number = x;
    }
    return v;
}

json_value *json_parse(char *text, size_t *error_at)
{
    reader r = {text, text, false};
    json_value *root = read_value(&r, 0);
    if (root != NULL) {
        skip_space(&r);
        if (*r.p != '\0') {
            r.bad = true;
        }
    }
    if (r.bad) {
        json_free(root);
        *error_at = (size_t)(r.p - r.start);
        return NULL;
    }
    return root;
}

void json_free(json_value *v)
{
    while (v != NULL) {
        json_value *next = v->next;
        json_free(v->child);
        free(v);
        v = next;
    }
}

const json_value *json_member(const json_value *v, const char *key)
{
    if (v == NULL || v->kind != JSON_OBJECT) {
        return NULL;
    }
    for (const json_value *m = v->child; m != NULL; m = m->next) {
        if (strcmp(m->key, key) == 0) {
            return m;
        }
    }
    return NULL;
}

double json_number(const json_value *v) { return v != NULL && v->kind == JSON_NUMBER ? v->number : (double)NAN; }

const char *json_string(const json_value *v) { return v != NULL && v->kind == JSON_STRING ? v->string : NULL; }
