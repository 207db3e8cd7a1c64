#include "console_reply.h"

#include <string.h>

/* The next word (printable, no space, up to stop) at text[*at..len) into
 * out (terminated); false when there is none, it is too long, or it holds
 * another byte. */
static bool take_word(const char *text, size_t len, size_t *at, char *out, char stop)
{
    size_t i = *at;
    const size_t begin = i;
    while (i < len && text[i] != ' ' && text[i] != stop) {
        if ((unsigned char)text[i] < 0x21u || (unsigned char)text[i] > 0x7Eu) {
            return false; /* the board writes printable ASCII only */
        }
        ++i;
    }
    const size_t n = i - begin;
    if (n == 0u || n > CONSOLE_REPLY_WORD_MAX) {
        return false;
    }
    memcpy(out, text + begin, n);
    out[n] = '\0';
    *at = i;
    return true;
}

static int hex_value(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    return -1;
}

/* "0x" and 8 lower-case hex digits, the whole of word. */
static bool parse_bits(const char *word, uint32_t *bits)
{
    if (strlen(word) != 10u || word[0] != '0' || word[1] != 'x') {
        return false;
    }
    uint32_t v = 0u;
    for (size_t i = 2u; i < 10u; ++i) {
        const int d = hex_value(word[i]);
        if (d < 0) {
            return false;
        }
        v = (v << 4) | (uint32_t)d;
    }
    *bits = v;
    return true;
}

static int parse_ok(const char *text, size_t len, size_t at, console_reply *r)
{
    r->ok = true;
    if (!take_word(text, len, &at, r->name, ' ')) {
        return -1;
    }
    if (strcmp(r->name, "param") != 0) {
        return 0;
    }
    char word[CONSOLE_REPLY_WORD_MAX + 1];
    if (at >= len || text[at] != ' ') {
        return -1;
    }
    ++at;
    if (!take_word(text, len, &at, r->key, ' ') || at >= len || text[at] != ' ') {
        return -1;
    }
    ++at;
    if (!take_word(text, len, &at, word, ' ') || at != len || !parse_bits(word, &r->bits)) {
        return -1;
    }
    r->has_param = true;
    return 0;
}

/* "-" and 1..3 digits. */
static bool parse_code(const char *word, int *code)
{
    const size_t n = strlen(word);
    if (n < 2u || n > 4u || word[0] != '-') {
        return false;
    }
    int v = 0;
    for (size_t i = 1u; i < n; ++i) {
        if (word[i] < '0' || word[i] > '9') {
            return false;
        }
        v = v * 10 + (word[i] - '0');
    }
    *code = -v;
    return v != 0;
}

static int parse_err(const char *text, size_t len, size_t at, console_reply *r)
{
    char word[CONSOLE_REPLY_WORD_MAX + 1];
    if (!take_word(text, len, &at, word, ' ') || !parse_code(word, &r->code)) {
        return -1;
    }
    if (at >= len || text[at] != ' ') {
        return -1;
    }
    ++at;
    if (!take_word(text, len, &at, r->name, ':') || at >= len || text[at] != ':') {
        return -1;
    }
    for (size_t i = at; i + 3u <= len; ++i) {
        if (memcmp(text + i, " | ", 3u) == 0) {
            r->refused = text + i + 3u;
            r->refused_len = len - (i + 3u);
            break;
        }
    }
    return 0;
}

int console_reply_parse(const char *text, size_t len, console_reply *r)
{
    memset(r, 0, sizeof *r);
    if (len >= 3u && memcmp(text, "ok ", 3u) == 0) {
        return parse_ok(text, len, 3u, r);
    }
    if (len >= 4u && memcmp(text, "err ", 4u) == 0) {
        return parse_err(text, len, 4u, r);
    }
    return -1;
}
