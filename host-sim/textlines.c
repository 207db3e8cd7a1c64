/* Line splitting, trimming and message excerpts for the host readers. */
#include "textlines.h"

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
