/* Line splitting, trimming and message excerpts for the host readers. */
#include "textlines.h"

#include <stdio.h>
#include <string.h>

int text_next_line(const char *text, size_t len, size_t *pos, const char **line,
                   size_t *line_len)
{
    if (*pos >= len) {
        return 0;
    }
    const char *start = text + *pos;
    const char *nl = memchr(start, '\n', len - *pos);
    size_t n = nl != NULL ? (size_t)(nl - start) : len - *pos;
    *pos += n + (nl != NULL);
    if (n > 0 && start[n - 1] == '\r') {
        --n;
    }
    *line = start;
    *line_len = n;
    return 1;
}

static int is_blank(char c)
{
    return c == ' ' || c == '\t';
}

void text_trim(const char **s, size_t *len)
{
    while (*len > 0 && is_blank(**s)) {
        ++*s;
        --*len;
    }
    while (*len > 0 && is_blank((*s)[*len - 1])) {
        --*len;
    }
}

int text_equals(const char *s, size_t len, const char *word)
{
    return strlen(word) == len && memcmp(s, word, len) == 0;
}

const char *text_excerpt(const char *s, size_t len, char out[TEXT_EXCERPT_LEN])
{
    const size_t n = len > 32 ? 32 : len;
    /* cppcheck's whole-program pass follows only a call with len 0. */
    /* cppcheck-suppress knownConditionTrueFalse */
    for (size_t i = 0; i < n; ++i) {
        const unsigned char c = (unsigned char)s[i];
        out[i] = (c >= 0x20 && c < 0x7f) ? (char)c : '?';
    }
    /* cppcheck-suppress knownConditionTrueFalse */
    if (len > n) {
        memcpy(out + n, "...", 4);
    } else {
        out[n] = '\0';
    }
    return out;
}

void text_vdiag(char *err, size_t cap, const char *name, size_t line, const char *fmt, va_list ap)
{
    if (cap == 0u) {
        return;
    }
    char reason[1024];
    const size_t reason_cap = cap / 2u < sizeof reason ? cap / 2u : sizeof reason;
    vsnprintf(reason, reason_cap, fmt, ap);
    char where[32] = "";
    if (line > 0u) {
        snprintf(where, sizeof where, ":%zu", line);
    }
    const size_t fixed = strlen(where) + 2u + strlen(reason); /* where ": " reason */
    const size_t name_len = strlen(name);
    if (name_len + fixed < cap) {
        snprintf(err, cap, "%s%s: %s", name, where, reason);
        return;
    }
    /* Keep the start and the end (the file's own name) of a long path. */
    const size_t room = cap - 1u - fixed - 3u;
    const size_t head = room / 3u, tail = room - head;
    snprintf(err, cap, "%.*s...%s%s: %s", (int)head, name, name + name_len - tail, where, reason);
}

void text_diag(char *err, size_t cap, const char *name, size_t line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    text_vdiag(err, cap, name, line, fmt, ap);
    va_end(ap);
}
